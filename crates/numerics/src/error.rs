//! Errors of the numerical layer: every failure names the time (or iteration) and the state.

use std::fmt;

/// A state vector attached to an error, printed compactly.
#[derive(Debug, Clone, PartialEq)]
pub struct StateDump(pub Vec<f64>);

/// Components a message shows before it summarises the rest.
pub const SHOWN_STATE: usize = 12;

impl fmt::Display for StateDump {
    /// Up to 24 components whole; a longer state (a cable's nodes) as its first
    /// [`SHOWN_STATE`] (a vehicle's position, attitude and rates) and a summary of the rest:
    /// how many, the largest in magnitude and where, and how many are not finite. The whole
    /// state stays in the value (and in `--json` outputs).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let shown = if self.0.len() <= 2 * SHOWN_STATE {
            self.0.len()
        } else {
            SHOWN_STATE
        };
        write!(f, "[")?;
        for (i, v) in self.0[..shown].iter().enumerate() {
            if i > 0 {
                write!(f, ", ")?;
            }
            write!(f, "{v:.6e}")?;
        }
        let rest = &self.0[shown..];
        if !rest.is_empty() {
            let bad = rest.iter().filter(|v| !v.is_finite()).count();
            let (at, big) = rest.iter().enumerate().filter(|(_, v)| v.is_finite()).fold(
                (0, 0.0f64),
                |m, (i, v)| if v.abs() > m.1 { (i, v.abs()) } else { m },
            );
            write!(
                f,
                ", … and {} more: largest |x[{}]| = {big:.3e}, {bad} not finite",
                rest.len(),
                shown + at
            )?;
        }
        write!(f, "]")
    }
}

/// A state for a message, summarised as [`StateDump`] does.
pub fn show_state(state: &[f64]) -> String {
    StateDump(state.to_vec()).to_string()
}

/// A failure a system reports from its own right-hand side (a solve inside the model that
/// did not converge, a state outside the model's domain): the system's error, kept whole
/// (see [`RhsError::downcast_ref`]).
#[derive(Debug, Clone, thiserror::Error)]
#[error("{0}")]
pub struct RhsError(std::sync::Arc<dyn std::error::Error + Send + Sync + 'static>);

impl RhsError {
    /// Wraps a system's error.
    pub fn new(error: impl std::error::Error + Send + Sync + 'static) -> Self {
        Self(std::sync::Arc::new(error))
    }

    /// The system's error as its own type, if it is one.
    pub fn downcast_ref<E: std::error::Error + 'static>(&self) -> Option<&E> {
        self.0.downcast_ref::<E>()
    }
}

impl PartialEq for RhsError {
    fn eq(&self, other: &Self) -> bool {
        self.to_string() == other.to_string()
    }
}

/// Why a numerical run stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NumericalError {
    /// The system's right-hand side failed (its own error, at the last good state).
    #[error("the system failed at t = {t}: {error}; state = {state}")]
    System {
        /// Time of the evaluation that failed.
        t: f64,
        /// The system's error.
        error: RhsError,
        /// The state at the start of the failed step (the last good one).
        state: StateDump,
    },
    /// A state component became NaN or infinite.
    #[error("state is not finite at t = {t}: component {component} is {value}; state = {state}")]
    NonFinite {
        /// Time (or iteration index for a map) of the failure.
        t: f64,
        /// Index of the first offending component.
        component: usize,
        /// Its value.
        value: f64,
        /// The whole state at that time.
        state: StateDump,
    },
    /// The trajectory left the ball of radius `radius` (it escapes to infinity).
    #[error(
        "trajectory escaped at t = {t}: x[{component}] = {value:e}, beyond the escape radius {radius:e}; state = {state}"
    )]
    Escaped {
        /// Time (or iteration index for a map) of the failure.
        t: f64,
        /// Index of the first offending component.
        component: usize,
        /// Its value.
        value: f64,
        /// The escape radius in force.
        radius: f64,
        /// The whole state at that time.
        state: StateDump,
    },
    /// A tangent vector became NaN, infinite, or collapsed to zero length.
    #[error(
        "tangent vector {index} degenerated at t = {t} (length {length:e}): the Jacobian is singular or the re-orthonormalisation interval is too long; state = {state}"
    )]
    TangentDegenerate {
        /// Time (or iteration index for a map) of the failure.
        t: f64,
        /// Which tangent vector.
        index: usize,
        /// Its length before normalisation.
        length: f64,
        /// The state at that time.
        state: StateDump,
    },
    /// The implicit stepper's Newton iteration did not converge, or its matrix was singular.
    #[error("the implicit step from t = {t} failed: {reason} (try a smaller dt); state = {state}")]
    ImplicitStep {
        /// Time at the start of the failed step.
        t: f64,
        /// What failed (Newton residual and iterations, or the singular column).
        reason: String,
        /// The state at the start of the failed step (the last good one).
        state: StateDump,
    },
    /// The system's declared Jacobian structure (its sparsity or its second-order states)
    /// does not hold: a defect of the system, not of the step size.
    #[error(
        "the system's declared Jacobian structure does not hold at t = {t}: {reason}; state = {state}"
    )]
    Declaration {
        /// Time at which it was checked.
        t: f64,
        /// What does not hold.
        reason: String,
        /// The state it was checked at.
        state: StateDump,
    },
    /// The adaptive integrator could not meet its tolerance.
    #[error(
        "step size underflow at t = {t}: h = {h:e} cannot meet the tolerances; state = {state}"
    )]
    StepSizeUnderflow {
        /// Time of the failure.
        t: f64,
        /// The rejected step size.
        h: f64,
        /// The state at that time.
        state: StateDump,
    },
    /// A setting out of its range.
    #[error("invalid configuration: {name} must be {expected}, got {value}")]
    Setting {
        /// The setting.
        name: &'static str,
        /// Its range, in words.
        expected: &'static str,
        /// The value given.
        value: f64,
    },
    /// An initial state of the wrong length.
    #[error(
        "invalid configuration: initial state has {got} values, the system has {expected} variables"
    )]
    StateLength {
        /// Values given.
        got: usize,
        /// The system's dimension.
        expected: usize,
    },
    /// An initial state with a NaN or infinite component.
    #[error("invalid configuration: initial state component {index} is not finite")]
    NonFiniteInitial {
        /// The component.
        index: usize,
    },
    /// A number of exponents outside `1..=n`.
    #[error("invalid configuration: number of exponents must be between 1 and {n}, got {k}")]
    ExponentCount {
        /// Exponents asked for.
        k: usize,
        /// The system's dimension.
        n: usize,
    },
    /// A window shorter than one re-orthonormalisation interval (or not finite).
    #[error(
        "invalid configuration: time ({time}) must be finite and at least one interval tau ({tau})"
    )]
    TimeTooShort {
        /// The window (time units).
        time: f64,
        /// The interval (time units).
        tau: f64,
    },
    /// An initial tangent frame of the wrong size.
    #[error("invalid configuration: initial frame has {got} values, expected n*k = {expected}")]
    FrameLength {
        /// Values given.
        got: usize,
        /// `n · k`.
        expected: usize,
    },
    /// A relative tolerance tighter than f64 can meet.
    #[error(
        "invalid configuration: rtol {rtol:e} is below {min:e}: f64 carries about 16 digits, so tighter relative tolerances cannot be met (the steps would shrink without end)"
    )]
    RtolBelowPrecision {
        /// The tolerance given.
        rtol: f64,
        /// The smallest accepted.
        min: f64,
    },
    /// The caller asked the run to stop ([`crate::Observer::interrupted`]).
    #[error("interrupted after {done} units of work (time or iterations, transient included)")]
    Interrupted {
        /// Work finished when it stopped.
        done: f64,
    },
    /// A run beyond the step limit ([`crate::limits`]; its own message).
    #[error("invalid configuration: {0}")]
    WorkLimit(String),
}

impl NumericalError {
    /// The time and the whole state a failure carries, where it has them.
    pub fn time_and_state(&self) -> Option<(f64, &[f64])> {
        match self {
            NumericalError::System { t, state, .. }
            | NumericalError::NonFinite { t, state, .. }
            | NumericalError::Escaped { t, state, .. }
            | NumericalError::TangentDegenerate { t, state, .. }
            | NumericalError::ImplicitStep { t, state, .. }
            | NumericalError::Declaration { t, state, .. }
            | NumericalError::StepSizeUnderflow { t, state, .. } => Some((*t, &state.0)),
            _ => None,
        }
    }
}

/// The step from `(t, x)` failed inside the system: the error with the last good state.
pub(crate) fn system_failure(t: f64, x: &[f64], error: RhsError) -> NumericalError {
    NumericalError::System {
        t,
        error,
        state: StateDump(x.to_vec()),
    }
}

/// Checks that a state is finite and inside the escape radius.
#[inline]
pub(crate) fn check_state(t: f64, x: &[f64], radius: f64) -> Result<(), NumericalError> {
    // One comparison per component on the path taken every step (NaN and ±∞ fail it).
    let bound = radius.min(f64::MAX);
    if x.iter().all(|v| v.abs() <= bound) {
        return Ok(());
    }
    state_failure(t, x, radius)
}

/// [`check_state`]'s error: the first component that is not finite or is outside.
#[cold]
#[inline(never)]
fn state_failure(t: f64, x: &[f64], radius: f64) -> Result<(), NumericalError> {
    for (i, &v) in x.iter().enumerate() {
        if !v.is_finite() {
            return Err(NumericalError::NonFinite {
                t,
                component: i,
                value: v,
                state: StateDump(x.to_vec()),
            });
        }
        if v.abs() > radius {
            return Err(NumericalError::Escaped {
                t,
                component: i,
                value: v,
                radius,
                state: StateDump(x.to_vec()),
            });
        }
    }
    Ok(())
}
