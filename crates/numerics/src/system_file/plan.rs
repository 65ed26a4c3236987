//! The run plan of a loaded system: the step, QR interval, largest step and integrator
//! decided once from a request and the system's defaults, for the CLI, Python and sweeps
//! alike (the same request gives the same numbers from each, bit for bit).
//!
//! - A flow's fixed step (RK4, SDIRK2) is the largest `dt' ≤ dt` that divides the
//!   re-orthonormalisation interval `time / round(time/τ)` — the step the engine takes;
//!   [`RunPlan::dt`] reports it and [`RunPlan::step_shortened`] says whether it differs.
//! - Dormand–Prince's largest step is the QR interval `τ`: the controller never proposes
//!   a step past the next re-orthonormalisation.
//! - A map is iterated: only `Method::Rk4` (the default, meaning "no integrator") applies.

use super::Defaults;
use crate::expr::SystemKind;
use crate::integrate::step_within;
use crate::{IntegratorConfig, SpectrumConfig};

/// How a flow is integrated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Fixed-step classical RK4 (the default; for a map, plain iteration).
    Rk4,
    /// Fixed-step L-stable SDIRK2 (stiff flows).
    Sdirk2,
    /// Adaptive Dormand–Prince 5(4) with relative and absolute tolerances.
    Dopri5 {
        /// Relative tolerance per component.
        rtol: f64,
        /// Absolute tolerance per component.
        atol: f64,
    },
}

impl Method {
    /// The method's name as the CLI and Python spell it.
    pub fn name(&self) -> &'static str {
        match self {
            Method::Rk4 => "rk4",
            Method::Sdirk2 => "sdirk2",
            Method::Dopri5 { .. } => "dopri5",
        }
    }
}

/// What a caller asks for; `None` takes the system's default.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunRequest {
    /// Transient (time units or iterations).
    pub transient: Option<f64>,
    /// Accumulation window (time units or iterations).
    pub time: Option<f64>,
    /// Re-orthonormalisation interval (time units or iterations).
    pub tau: Option<f64>,
    /// Nominal fixed step (time units).
    pub dt: Option<f64>,
    /// Number of exponents (all when `None`).
    pub exponents: Option<usize>,
    /// The integrator.
    pub method: Method,
}

impl Default for RunRequest {
    fn default() -> Self {
        Self {
            transient: None,
            time: None,
            tau: None,
            dt: None,
            exponents: None,
            method: Method::Rk4,
        }
    }
}

/// The settings a run uses.
#[derive(Debug, Clone, PartialEq)]
pub struct RunPlan {
    /// The spectrum's settings (batches, tangents and frame at their defaults: a caller
    /// that exposes them sets them).
    pub cfg: SpectrumConfig,
    /// The integrator with its step.
    pub integ: IntegratorConfig,
    /// The nominal step asked for (time units).
    pub asked_dt: f64,
    /// The fixed step taken (time units); NaN for Dormand–Prince and for a map.
    pub dt: f64,
}

impl RunPlan {
    /// Whether the fixed step taken is shorter than the one asked for.
    pub fn step_shortened(&self) -> bool {
        self.dt.is_finite() && (self.dt - self.asked_dt).abs() > 1e-12 * self.asked_dt
    }

    /// The re-orthonormalisation interval the engine uses: `time / round(time/τ)`.
    pub fn interval(&self) -> f64 {
        self.cfg.time / (self.cfg.time / self.cfg.tau).round().max(1.0)
    }
}

/// Why a request has no plan.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// An integrator was named for a map.
    #[error("integrator {method:?} does not apply to a map (a map is iterated)")]
    MapIntegrator {
        /// The method asked for.
        method: &'static str,
    },
}

/// The plan for a system of `kind` with `defaults`, as `request` asks.
pub fn plan(
    kind: SystemKind,
    defaults: &Defaults,
    request: &RunRequest,
) -> Result<RunPlan, PlanError> {
    let cfg = SpectrumConfig {
        transient: request.transient.unwrap_or(defaults.transient),
        time: request.time.unwrap_or(defaults.time),
        tau: request.tau.unwrap_or(defaults.tau),
        exponents: request.exponents,
        ..Default::default()
    };
    let asked = request.dt.unwrap_or(defaults.dt);
    if kind == SystemKind::Map {
        if request.method != Method::Rk4 {
            return Err(PlanError::MapIntegrator {
                method: request.method.name(),
            });
        }
        return Ok(RunPlan {
            cfg,
            integ: IntegratorConfig::Rk4 { dt: asked },
            asked_dt: asked,
            dt: f64::NAN,
        });
    }
    let fixed = || {
        // Equal steps ending on every re-orthonormalisation, where that is computable; a
        // nonsensical request goes to the engine as asked, which names what is wrong.
        let most = crate::limits::max_steps();
        let sane = asked > 0.0
            && cfg.time > 0.0
            && cfg.tau > 0.0
            && cfg.time / asked < most
            && cfg.time / cfg.tau < most;
        if sane {
            let intervals = (cfg.time / cfg.tau).round().max(1.0);
            step_within(asked, cfg.time / intervals)
        } else {
            asked
        }
    };
    let (integ, dt) = match request.method {
        Method::Rk4 => {
            let dt = fixed();
            (IntegratorConfig::Rk4 { dt }, dt)
        }
        Method::Sdirk2 => {
            let dt = fixed();
            (IntegratorConfig::Sdirk2 { dt }, dt)
        }
        Method::Dopri5 { rtol, atol } => (
            IntegratorConfig::Dopri5 {
                rtol,
                atol,
                h_max: cfg.tau,
            },
            f64::NAN,
        ),
    };
    Ok(RunPlan {
        cfg,
        integ,
        asked_dt: asked,
        dt,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fixed_step_divides_the_interval() {
        let req = RunRequest {
            time: Some(10.0),
            tau: Some(0.3),
            dt: Some(0.07),
            ..Default::default()
        };
        let p = plan(SystemKind::Flow, &Defaults::FLOW, &req).unwrap();
        // 10/33 per interval, 5 steps each.
        let span = 10.0 / 33.0;
        assert_eq!(p.interval(), span);
        assert_eq!(p.dt, span / 5.0);
        assert!(p.step_shortened());
        assert_eq!(p.integ, IntegratorConfig::Rk4 { dt: span / 5.0 });
    }

    #[test]
    fn dopri5_is_capped_at_the_interval_and_maps_refuse_integrators() {
        let req = RunRequest {
            method: Method::Dopri5 {
                rtol: 1e-9,
                atol: 1e-12,
            },
            ..Default::default()
        };
        let p = plan(SystemKind::Flow, &Defaults::FLOW, &req).unwrap();
        assert_eq!(
            p.integ,
            IntegratorConfig::Dopri5 {
                rtol: 1e-9,
                atol: 1e-12,
                h_max: Defaults::FLOW.tau
            }
        );
        assert!(!p.step_shortened());
        let e = plan(SystemKind::Map, &Defaults::MAP, &req).unwrap_err();
        assert_eq!(e, PlanError::MapIntegrator { method: "dopri5" });
    }
}
