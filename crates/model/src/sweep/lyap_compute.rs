//! Sweep points on a system (`compute = "lyap"`): keys under `lyap.` set the run
//! (`lyap.time`, `lyap.transient`, `lyap.dt`, `lyap.tau`; the system's defaults
//! otherwise), every other key is a parameter of the system (a built-in or a TOML file,
//! loaded as `tetherlyap lyap` loads it, with RK4 steps ending on every
//! re-orthonormalisation as there).

use super::{Compute, SweepError};
use crate::scenario::overrides::Override;
use tetherlyap_numerics::expr::SystemKind;
use tetherlyap_numerics::integrate::step_within;
use tetherlyap_numerics::system_file::{self as systems, LoadedSystem};
use tetherlyap_numerics::{IntegratorConfig, SpectrumConfig};

/// The run settings a sweep key may set.
const SETTINGS: [&str; 4] = ["lyap.time", "lyap.transient", "lyap.dt", "lyap.tau"];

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

impl Compute for LyapCompute {
    fn columns(&self) -> Vec<String> {
        let mut c: Vec<String> = (1..=self.dim).map(|i| format!("lambda{i}")).collect();
        c.push("sum".into());
        c
    }

    fn run(&self, overrides: &[Override]) -> Result<Vec<f64>, String> {
        let (sys, settings) = self.split(overrides)?;
        let d = sys.defaults;
        let get = |k: &str, or: f64| {
            settings
                .iter()
                .find(|(n, _)| n == k)
                .map_or(or, |(_, v)| *v)
        };
        let cfg = SpectrumConfig {
            transient: get("lyap.transient", d.transient),
            time: get("lyap.time", d.time),
            tau: get("lyap.tau", d.tau),
            ..Default::default()
        };
        let dt = get("lyap.dt", d.dt);
        if !(dt > 0.0 && cfg.time > 0.0 && cfg.tau > 0.0) {
            return Err("lyap.dt, lyap.time and lyap.tau must be positive".into());
        }
        let integ = if sys.kind == SystemKind::Flow {
            // As `lyap` does: equal steps ending on every re-orthonormalisation.
            let intervals = (cfg.time / cfg.tau).round().max(1.0);
            IntegratorConfig::Rk4 {
                dt: step_within(dt, cfg.time / intervals),
            }
        } else {
            IntegratorConfig::Rk4 { dt }
        };
        let s = sys
            .spectrum(&cfg, &integ, &sys.x0, &mut ())
            .map_err(|f| f.error.to_string())?;
        let mut q = s.exponents.clone();
        q.push(s.sum);
        Ok(q)
    }
}
