//! Sweep points on a system (`compute = "lyap"`): keys under `lyap.` set the run
//! (`lyap.time`, `lyap.transient`, `lyap.dt`, `lyap.tau`, `lyap.exponents`; the system's
//! defaults otherwise), every other key is a parameter of the system (a built-in or a TOML
//! file, loaded as `tetherlyap lyap` loads it, with RK4 steps ending on every
//! re-orthonormalisation as there: the `dt` column is the step taken, and
//! [`Compute::step_note`] says where it is not the one asked for).

use super::{Compute, SweepError};
use crate::scenario::overrides::Override;
use tetherlyap_numerics::expr::SystemKind;
use tetherlyap_numerics::integrate::step_within;
use tetherlyap_numerics::system_file::{self as systems, LoadedSystem};
use tetherlyap_numerics::{IntegratorConfig, SpectrumConfig};

/// The run settings a sweep key may set.
const SETTINGS: [&str; 5] = [
    "lyap.time",
    "lyap.transient",
    "lyap.dt",
    "lyap.tau",
    "lyap.exponents",
];

/// A run's settings at one point: the spectrum's, the step asked for and the one taken.
struct Planned {
    cfg: SpectrumConfig,
    asked: f64,
    dt: f64,
}

/// A system's spectrum at each point.
pub struct LyapCompute {
    spec: String,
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
        let c = Self {
            spec: spec.to_string(),
            dim: systems::load(spec, &[])
                .map_err(|e| err(e.to_string()))?
                .vars
                .len(),
        };
        c.split(&sweep.overrides(0))
            .map_err(|m| SweepError::new(&sweep.source_name, "first point", m))?;
        Ok(c)
    }

    /// The system with the parameters among `overrides`, and the run settings.
    fn split(&self, overrides: &[Override]) -> Result<(LoadedSystem, Vec<(String, f64)>), String> {
        let mut params = Vec::new();
        let mut settings = Vec::new();
        for o in overrides {
            let v = o.number()?;
            if o.key.starts_with("lyap.") {
                if !SETTINGS.contains(&o.key.as_str()) {
                    return Err(format!(
                        "{}: unknown run setting (known: {})",
                        o.key,
                        SETTINGS.join(", ")
                    ));
                }
                settings.push((o.key.clone(), v));
            } else {
                params.push((o.key.clone(), v));
            }
        }
        let sys = systems::load(&self.spec, &params).map_err(|e| e.to_string())?;
        Ok((sys, settings))
    }
}

impl LyapCompute {
    /// The run at a point: the settings given, the system's defaults otherwise.
    fn plan(&self, sys: &LoadedSystem, settings: &[(String, f64)]) -> Result<Planned, String> {
        let d = sys.defaults;
        let get = |k: &str, or: f64| {
            settings
                .iter()
                .find(|(n, _)| n == k)
                .map_or(or, |(_, v)| *v)
        };
        let exponents = match settings.iter().find(|(n, _)| n == "lyap.exponents") {
            None => None,
            Some((_, k)) if k.fract() == 0.0 && *k >= 1.0 && *k <= self.dim as f64 => {
                Some(*k as usize)
            }
            Some((_, k)) => {
                return Err(format!(
                    "lyap.exponents = {k}: expected a whole number from 1 to {} (the system's variables)",
                    self.dim
                ));
            }
        };
        let cfg = SpectrumConfig {
            transient: get("lyap.transient", d.transient),
            time: get("lyap.time", d.time),
            tau: get("lyap.tau", d.tau),
            exponents,
            ..Default::default()
        };
        let asked = get("lyap.dt", d.dt);
        if !(asked > 0.0 && cfg.time > 0.0 && cfg.tau > 0.0) {
            return Err("lyap.dt, lyap.time and lyap.tau must be positive".into());
        }
        // As `lyap` does: equal steps ending on every re-orthonormalisation.
        let dt = if sys.kind == SystemKind::Flow {
            let intervals = (cfg.time / cfg.tau).round().max(1.0);
            step_within(asked, cfg.time / intervals)
        } else {
            asked
        };
        Ok(Planned { cfg, asked, dt })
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
            .spectrum(
                &p.cfg,
                &IntegratorConfig::Rk4 { dt: p.dt },
                &sys.x0,
                &mut (),
            )
            .map_err(|f| f.error.to_string())?;
        let mut q = Vec::with_capacity(2 * self.dim + 3);
        for i in 0..self.dim {
            q.push(s.exponents.get(i).copied().unwrap_or(f64::NAN));
            q.push(s.stderr.get(i).copied().unwrap_or(f64::NAN));
        }
        // A map is iterated: no step.
        let dt = if sys.kind == SystemKind::Flow {
            p.dt
        } else {
            f64::NAN
        };
        q.extend([s.sum, s.sum_stderr, dt]);
        Ok(q)
    }

    fn step_note(&self, overrides: &[Override]) -> Option<String> {
        let (sys, settings) = self.split(overrides).ok()?;
        let p = self.plan(&sys, &settings).ok()?;
        let show = tetherlyap_numerics::limits::show;
        ((p.dt - p.asked).abs() > 1e-12 * p.asked).then(|| {
            format!(
                "lyap.dt = {} runs at {}: RK4's equal steps end on every re-orthonormalisation ({} time units), so the step is shortened to divide it (the `dt` column is the step taken)",
                show(p.asked),
                show(p.dt),
                show(p.cfg.time / (p.cfg.time / p.cfg.tau).round().max(1.0))
            )
        })
    }
}
