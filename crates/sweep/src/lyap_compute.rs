//! Sweep points on a system (`compute = "lyap"`): keys under `lyap.` set the run
//! (`lyap.time`, `lyap.transient`, `lyap.dt`, `lyap.tau`, `lyap.exponents`,
//! `lyap.integrator` = `"rk4"`, `"sdirk2"` or `"dopri5"` with `lyap.rtol`, `lyap.atol`; the
//! system's defaults otherwise), every other key is a parameter of the system (a built-in
//! or a TOML file, loaded as `tetherlyap lyap` loads it). The run is planned by
//! [`tetherlyap_numerics::system_file::plan`], as `lyap` and Python plan it, so a point
//! gives their numbers bit for bit: the `dt` column is the fixed step taken, and
//! [`Compute::step_note`] says where it is not the one asked for.

use super::{Compute, SweepError};
use tetherlyap_model::scenario::overrides::Override;
use tetherlyap_numerics::system_file::{
    self as systems, LoadedSystem, Method, RunPlan, RunRequest,
};

/// The run settings a sweep key may set.
const SETTINGS: [&str; 8] = [
    "lyap.time",
    "lyap.transient",
    "lyap.dt",
    "lyap.tau",
    "lyap.exponents",
    "lyap.integrator",
    "lyap.rtol",
    "lyap.atol",
];

/// Dormand–Prince tolerances when a sweep names none (as `lyap --rtol/--atol`).
const DEFAULT_TOLERANCES: (f64, f64) = (1e-8, 1e-10);

/// The run settings at a point: the numbers by key, and the integrator's name.
struct Settings {
    numbers: Vec<(String, f64)>,
    integrator: Option<String>,
}

/// A system's spectrum at each point.
pub struct LyapCompute {
    spec: String,
    /// A TOML system's text, read once: each point parses it with its parameters, and
    /// its equations are compiled once in the process (parameters are run-time values).
    text: Option<String>,
    dim: usize,
}

impl LyapCompute {
    /// The computation of `sweep`'s system, checked on its first point.
    pub fn new(sweep: &super::Sweep) -> Result<Self, SweepError> {
        let super::BaseSource::System { spec, .. } = &sweep.base else {
            return Err(SweepError::new(
                &sweep.source_name,
                "base",
                "compute = \"lyap\" needs base.system",
            ));
        };
        let err = |m: String| SweepError::new(&sweep.source_name, "base.system", m);
        let dim = systems::load(spec, &[])
            .map_err(|e| err(e.to_string()))?
            .vars
            .len();
        let text = if systems::BUILTINS.contains(&spec.as_str()) {
            None
        } else {
            Some(std::fs::read_to_string(spec).map_err(|e| err(format!("{spec}: {e}")))?)
        };
        let c = Self {
            spec: spec.to_string(),
            text,
            dim,
        };
        c.split(&sweep.overrides(0))
            .map_err(|m| SweepError::new(&sweep.source_name, "first point", m))?;
        Ok(c)
    }

    /// The system with the parameters among `overrides`, and the run settings.
    fn split(&self, overrides: &[Override]) -> Result<(LoadedSystem, Settings), String> {
        let mut params = Vec::new();
        let mut settings = Settings {
            numbers: Vec::new(),
            integrator: None,
        };
        for o in overrides {
            if o.key == "lyap.integrator" {
                let name = o.value.as_str().ok_or_else(|| {
                    format!(
                        "lyap.integrator: expected \"rk4\", \"sdirk2\" or \"dopri5\", got {}",
                        o.value
                    )
                })?;
                settings.integrator = Some(name.to_string());
                continue;
            }
            let v = o.number()?;
            if o.key.starts_with("lyap.") {
                if !SETTINGS.contains(&o.key.as_str()) {
                    return Err(format!(
                        "{}: unknown run setting (known: {})",
                        o.key,
                        SETTINGS.join(", ")
                    ));
                }
                settings.numbers.push((o.key.clone(), v));
            } else {
                params.push((o.key.clone(), v));
            }
        }
        let sys = match &self.text {
            Some(text) => systems::load_text(text, &self.spec, &params),
            None => systems::load(&self.spec, &params),
        }
        .map_err(|e| e.to_string())?;
        Ok((sys, settings))
    }
}

impl LyapCompute {
    /// The run at a point: the settings given, the system's defaults otherwise.
    fn plan(&self, sys: &LoadedSystem, settings: &Settings) -> Result<RunPlan, String> {
        let get = |k: &str| {
            settings
                .numbers
                .iter()
                .find(|(n, _)| n == k)
                .map(|(_, v)| *v)
        };
        let exponents = match get("lyap.exponents") {
            None => None,
            Some(k) if k.fract() == 0.0 && k >= 1.0 && k <= self.dim as f64 => Some(k as usize),
            Some(k) => {
                return Err(format!(
                    "lyap.exponents = {k}: expected a whole number from 1 to {} (the system's variables)",
                    self.dim
                ));
            }
        };
        let (rtol, atol) = (
            get("lyap.rtol").unwrap_or(DEFAULT_TOLERANCES.0),
            get("lyap.atol").unwrap_or(DEFAULT_TOLERANCES.1),
        );
        let method = match settings.integrator.as_deref() {
            None | Some("rk4") => Method::Rk4,
            Some("sdirk2") => Method::Sdirk2,
            Some("dopri5") => Method::Dopri5 { rtol, atol },
            Some(other) => {
                return Err(format!(
                    "lyap.integrator = {other:?}: expected \"rk4\", \"sdirk2\" or \"dopri5\""
                ));
            }
        };
        let request = RunRequest {
            transient: get("lyap.transient"),
            time: get("lyap.time"),
            tau: get("lyap.tau"),
            dt: get("lyap.dt"),
            exponents,
            method,
        };
        let p = systems::plan(sys.kind, &sys.defaults, &request)
            .map_err(|e| format!("lyap.integrator: {e}"))?;
        let fixed = !matches!(method, Method::Dopri5 { .. });
        if !(p.cfg.time > 0.0 && p.cfg.tau > 0.0 && (!fixed || p.asked_dt > 0.0)) {
            return Err("lyap.dt, lyap.time and lyap.tau must be positive".into());
        }
        Ok(p)
    }
}

impl Compute for LyapCompute {
    fn columns(&self) -> Vec<String> {
        let mut c = Vec::new();
        for i in 1..=self.dim {
            c.push(format!("lambda{i}"));
            c.push(format!("lambda{i}_stderr"));
        }
        c.extend(["sum", "sum_stderr", "dt"].map(String::from));
        c
    }

    fn run(&self, overrides: &[Override]) -> Result<Vec<f64>, String> {
        let (sys, settings) = self.split(overrides)?;
        let p = self.plan(&sys, &settings)?;
        let s = sys
            .spectrum(&p.cfg, &p.integ, &sys.x0, &mut ())
            .map_err(|f| f.error.to_string())?;
        let mut q = Vec::with_capacity(2 * self.dim + 3);
        for i in 0..self.dim {
            q.push(s.exponents.get(i).copied().unwrap_or(f64::NAN));
            q.push(s.stderr.get(i).copied().unwrap_or(f64::NAN));
        }
        // A map is iterated and Dormand–Prince adapts: no fixed step (NaN).
        q.extend([s.sum, s.sum_stderr, p.dt]);
        Ok(q)
    }

    fn step_note(&self, overrides: &[Override]) -> Option<String> {
        let (sys, settings) = self.split(overrides).ok()?;
        let p = self.plan(&sys, &settings).ok()?;
        let show = tetherlyap_numerics::limits::show;
        p.step_shortened().then(|| {
            format!(
                "lyap.dt = {} runs at {}: the fixed steps end on every re-orthonormalisation ({} time units), so the step is shortened to divide it (the `dt` column is the step taken)",
                show(p.asked_dt),
                show(p.dt),
                show(p.interval())
            )
        })
    }
}
