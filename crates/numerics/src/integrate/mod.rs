//! Integrators for a state together with its tangent vectors.
//!
//! Every stepper integrates a flat first-order system ([`Augmented`]): the state alone, the
//! state with `k` tangent vectors (the variational equation `dQ/dt = J(x, t) Q`, with `J·Q`
//! exact at every stage, from the Jacobian or from directional derivatives), or two copies of the state (the two-trajectory
//! method). Steppers implement one small trait, [`Stepper`]; the engine owns the loop.

mod augmented;
mod dopri5;
mod fixed;
mod kernel;
mod newton_matrix;
mod rk4;
mod sdirk2;

pub(crate) use augmented::sparse_pattern;
pub use augmented::{Augmented, Pair, StateOnly, Tangents, WithTangent};
pub use dopri5::Dopri5;
pub(crate) use fixed::with_fixed_dims;
pub use fixed::{FIXED_DIMS, FixedTangent};
pub(crate) use kernel::{KernelEntry, KernelSpan};
pub use kernel::{Rk4Kernel, Stages};
pub use rk4::{Rk4, Rk4Span, step_within, steps_within};
pub use sdirk2::Sdirk2;

use crate::error::NumericalError;

/// Which integrator to use, with its settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IntegratorConfig {
    /// Classical fixed-step fourth-order Runge–Kutta with step `dt` (time units).
    Rk4 {
        /// Step size (time units); the last step before a stop time is shortened to land on it.
        dt: f64,
    },
    /// Adaptive Dormand–Prince 5(4); the error control covers the tangent vectors too.
    Dopri5 {
        /// Relative tolerance per component.
        rtol: f64,
        /// Absolute tolerance per component.
        atol: f64,
        /// Largest step allowed (time units); `f64::INFINITY` for none.
        h_max: f64,
    },
    /// Fixed-step two-stage L-stable SDIRK of order 2 (implicit: for stiff systems), the
    /// tangent vectors carried exactly through its discrete step.
    Sdirk2 {
        /// Step size (time units); the last step before a stop time is shortened to land on it.
        dt: f64,
    },
}

/// A fixed-step integrator chosen by name: with a step it is an [`IntegratorConfig`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FixedStep {
    /// Explicit classical RK4 (non-stiff systems; the default).
    #[default]
    Rk4,
    /// Implicit L-stable SDIRK2 (stiff systems: a cable of many nodes).
    Sdirk2,
}

impl FixedStep {
    /// The integrator with step `dt` (time units).
    pub fn with_dt(self, dt: f64) -> IntegratorConfig {
        match self {
            FixedStep::Rk4 => IntegratorConfig::Rk4 { dt },
            FixedStep::Sdirk2 => IntegratorConfig::Sdirk2 { dt },
        }
    }

    /// As written in settings (`rk4`, `sdirk2`).
    pub fn as_str(self) -> &'static str {
        match self {
            FixedStep::Rk4 => "rk4",
            FixedStep::Sdirk2 => "sdirk2",
        }
    }

    /// As printed in reports (`RK4`, `SDIRK2`).
    pub fn label(self) -> &'static str {
        match self {
            FixedStep::Rk4 => "RK4",
            FixedStep::Sdirk2 => "SDIRK2",
        }
    }

    /// Whether this is the default (RK4): left out when a scenario is written.
    pub fn is_default(&self) -> bool {
        *self == FixedStep::Rk4
    }
}

impl std::str::FromStr for FixedStep {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "rk4" => Ok(FixedStep::Rk4),
            "sdirk2" => Ok(FixedStep::Sdirk2),
            _ => Err(format!(
                "unknown fixed-step integrator `{s}`: expected rk4 or sdirk2"
            )),
        }
    }
}

/// Tightest relative tolerance accepted by the adaptive integrator.
pub const MIN_RTOL: f64 = 1e-14;

impl IntegratorConfig {
    /// The number of steps a fixed-step integrator takes over `span` (time units); `None`
    /// for an adaptive one (its count depends on the solution).
    pub fn fixed_steps(&self, span: f64) -> Option<f64> {
        match *self {
            IntegratorConfig::Rk4 { dt } | IntegratorConfig::Sdirk2 { dt } => Some(span / dt),
            IntegratorConfig::Dopri5 { .. } => None,
        }
    }

    /// Checks that integrating over `span` stays within the step limit
    /// ([`crate::limits`]).
    pub fn check_work(&self, span: f64) -> Result<(), NumericalError> {
        match (self.fixed_steps(span), self) {
            (Some(steps), IntegratorConfig::Rk4 { dt } | IntegratorConfig::Sdirk2 { dt }) => {
                crate::limits::check_steps(
                    steps,
                    &format!(
                        "integrating {} time units at dt = {}",
                        crate::limits::show(span),
                        crate::limits::show(*dt)
                    ),
                )
                .map_err(NumericalError::WorkLimit)
            }
            _ => Ok(()),
        }
    }

    /// Checks the settings.
    pub fn validate(&self) -> Result<(), NumericalError> {
        match *self {
            IntegratorConfig::Rk4 { dt } | IntegratorConfig::Sdirk2 { dt }
                if !(dt > 0.0 && dt.is_finite()) =>
            {
                Err(NumericalError::Setting {
                    name: "dt",
                    expected: "positive and finite",
                    value: dt,
                })
            }
            IntegratorConfig::Dopri5 { rtol, atol, h_max } => {
                if !(rtol > 0.0 && rtol < 1.0) {
                    return Err(NumericalError::Setting {
                        name: "rtol",
                        expected: "in (0, 1)",
                        value: rtol,
                    });
                }
                if rtol < MIN_RTOL {
                    return Err(NumericalError::RtolBelowPrecision {
                        rtol,
                        min: MIN_RTOL,
                    });
                }
                if !(atol > 0.0 && atol.is_finite()) {
                    return Err(NumericalError::Setting {
                        name: "atol",
                        expected: "positive",
                        value: atol,
                    });
                }
                if h_max.is_nan() || h_max <= 0.0 {
                    return Err(NumericalError::Setting {
                        name: "h_max",
                        expected: "positive",
                        value: h_max,
                    });
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }

    /// A fresh stepper with these settings.
    pub fn build(&self) -> AnyStepper {
        match *self {
            IntegratorConfig::Rk4 { dt } => AnyStepper::Rk4(Rk4::new(dt)),
            IntegratorConfig::Dopri5 { rtol, atol, h_max } => {
                AnyStepper::Dopri5(Dopri5::new(rtol, atol, h_max))
            }
            IntegratorConfig::Sdirk2 { dt } => AnyStepper::Sdirk2(Sdirk2::new(dt)),
        }
    }
}

/// A one-step method that advances an [`Augmented`] system to a given time.
pub trait Stepper {
    /// Advances `(t, y)` to exactly `t_end`, adding `∫ trace J dt` over the interval to
    /// `trace_integral`. Stops with an error if the state (the first
    /// [`Augmented::state_len`] components) leaves `|x_i| ≤ escape` or anything becomes
    /// non-finite. Returns the number of accepted steps.
    fn advance<A: Augmented>(
        &mut self,
        sys: &mut A,
        t: &mut f64,
        y: &mut [f64],
        t_end: f64,
        trace_integral: &mut f64,
        escape: f64,
    ) -> Result<u64, NumericalError>;

    /// Tells the stepper that `y` was changed between calls (re-orthonormalisation), so
    /// derivatives it cached at the current point are stale.
    fn invalidate(&mut self);
}

/// Either built-in stepper, chosen at run time.
#[derive(Debug, Clone)]
pub enum AnyStepper {
    /// Fixed-step RK4.
    Rk4(Rk4),
    /// Adaptive Dormand–Prince 5(4).
    Dopri5(Dopri5),
    /// Fixed-step implicit SDIRK2.
    Sdirk2(Sdirk2),
}

impl Stepper for AnyStepper {
    fn advance<A: Augmented>(
        &mut self,
        sys: &mut A,
        t: &mut f64,
        y: &mut [f64],
        t_end: f64,
        trace_integral: &mut f64,
        escape: f64,
    ) -> Result<u64, NumericalError> {
        match self {
            AnyStepper::Rk4(s) => s.advance(sys, t, y, t_end, trace_integral, escape),
            AnyStepper::Dopri5(s) => s.advance(sys, t, y, t_end, trace_integral, escape),
            AnyStepper::Sdirk2(s) => s.advance(sys, t, y, t_end, trace_integral, escape),
        }
    }
    fn invalidate(&mut self) {
        match self {
            AnyStepper::Rk4(s) => s.invalidate(),
            AnyStepper::Dopri5(s) => s.invalidate(),
            AnyStepper::Sdirk2(s) => s.invalidate(),
        }
    }
}

/// Checks an augmented vector after a step: state finite and bounded, tangents finite.
pub(crate) fn check_augmented(
    t: f64,
    y: &[f64],
    state_len: usize,
    escape: f64,
) -> Result<(), NumericalError> {
    let (x, rest) = y.split_at(state_len);
    crate::error::check_state(t, x, escape)?;
    if let Some(i) = rest.iter().position(|v| !v.is_finite()) {
        return Err(NumericalError::TangentDegenerate {
            t,
            index: i / state_len.max(1),
            length: f64::NAN,
            state: crate::error::StateDump(x.to_vec()),
        });
    }
    Ok(())
}

/// Resizes a scratch buffer only when the length changes (never in steady state).
pub(crate) fn ensure_len(buf: &mut Vec<f64>, len: usize) {
    if buf.len() != len {
        buf.resize(len, 0.0);
    }
}
