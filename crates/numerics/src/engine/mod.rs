//! The Lyapunov engine: one executor per kind of system that owns the loop (transient,
//! integration, re-orthonormalisation, accumulation, diagnostics, progress).
//!
//! - [`flow_spectrum`] / [`map_spectrum`]: the first `k` exponents by the discrete QR
//!   method of Benettin et al. (1980).
//! - [`flow_max_exponent`] / [`map_max_exponent`]: the maximal exponent by the
//!   two-trajectory method, an independent check that uses no Jacobian.

pub(crate) mod accumulate;
pub(crate) mod flow;
mod frame;
pub(crate) mod map;
mod refine;
mod two_trajectory;
mod windows;

pub use accumulate::{History, kaplan_yorke};
pub use flow::flow_spectrum;
pub use frame::{
    DEFAULT_FRAME_SEED, FrameUsed, InitialFrame, gaussians, identity_frame, random_frame,
};
pub use map::map_spectrum;
pub use two_trajectory::{flow_max_exponent, map_max_exponent};
pub use windows::{Window, WindowsFailure, flow_windows};

use crate::error::NumericalError;
pub use crate::integrate::Tangents;

/// Settings of a spectrum run. Times are in the system's time units; for a map every time
/// counts iterations.
#[derive(Debug, Clone, PartialEq)]
pub struct SpectrumConfig {
    /// Time integrated before exponents are accumulated (default 100).
    pub transient: f64,
    /// Length of the accumulation window (default 1e4).
    pub time: f64,
    /// Re-orthonormalisation interval (default 0.1; 1 for maps). Rounded so that the
    /// window holds a whole number of intervals.
    pub tau: f64,
    /// Number of exponents `k` (`None`: all `n`).
    pub exponents: Option<usize>,
    /// Batches for the batch-means standard error (default 20).
    pub batches: usize,
    /// Most rows kept in the convergence history (default 1000).
    pub history_points: usize,
    /// A state component larger than this in magnitude counts as escape (default 1e12).
    pub escape_radius: f64,
    /// Evolve and re-orthonormalise the tangent frame during the transient too, so it is
    /// aligned with the Lyapunov vectors when accumulation starts (default `true`). With
    /// `false` the frame is the initial frame at the start of the window.
    pub align_during_transient: bool,
    /// Initial tangent frame (default [`InitialFrame::Auto`]: the identity for a full
    /// spectrum, a seeded random orthonormal frame for fewer exponents, whose first `k`
    /// unit vectors may lie in invariant subspaces and miss the largest exponents).
    pub initial_frame: InitialFrame,
    /// Initial separation of the two-trajectory method, relative to `max(1, |x|)`
    /// (default 1e-8).
    pub separation: f64,
    /// How a flow's tangent vectors are propagated (default [`Tangents::Auto`]: the
    /// Jacobian for a full spectrum, directional derivatives for fewer exponents). Maps
    /// always use the Jacobian.
    pub tangents: Tangents,
}

impl Default for SpectrumConfig {
    fn default() -> Self {
        Self {
            transient: 100.0,
            time: 1e4,
            tau: 0.1,
            exponents: None,
            batches: 20,
            history_points: 1000,
            escape_radius: 1e12,
            align_during_transient: true,
            initial_frame: InitialFrame::default(),
            separation: 1e-8,
            tangents: Tangents::Auto,
        }
    }
}

impl SpectrumConfig {
    /// Checks the settings against a system of dimension `n` with initial state `x0`;
    /// returns `k`.
    pub(crate) fn validate(&self, n: usize, x0: &[f64]) -> Result<usize, NumericalError> {
        let setting = |name, expected, value| {
            Err(NumericalError::Setting {
                name,
                expected,
                value,
            })
        };
        if x0.len() != n {
            return Err(NumericalError::StateLength {
                got: x0.len(),
                expected: n,
            });
        }
        if let Some(index) = x0.iter().position(|v| !v.is_finite()) {
            return Err(NumericalError::NonFiniteInitial { index });
        }
        let k = self.exponents.unwrap_or(n);
        if k == 0 || k > n {
            return Err(NumericalError::ExponentCount { k, n });
        }
        if !(self.tau > 0.0 && self.tau.is_finite()) {
            return setting("tau", "positive", self.tau);
        }
        if self.batches < 2 {
            return setting(
                "batches",
                "at least 2 (a batch-means standard error needs two batches)",
                self.batches as f64,
            );
        }
        if !(self.time >= self.tau && self.time.is_finite()) {
            return Err(NumericalError::TimeTooShort {
                time: self.time,
                tau: self.tau,
            });
        }
        if !(self.transient >= 0.0 && self.transient.is_finite()) {
            return setting("transient", "non-negative", self.transient);
        }
        // Each interval is a QR at least: refuse runs of hours before starting them.
        crate::limits::check_steps(
            (self.time + self.transient) / self.tau,
            &format!(
                "a window of {} plus a transient of {} at tau = {}",
                crate::limits::show(self.time),
                crate::limits::show(self.transient),
                crate::limits::show(self.tau)
            ),
        )
        .map_err(NumericalError::WorkLimit)?;
        if let InitialFrame::Given(f) = &self.initial_frame
            && f.len() != n * k
        {
            return Err(NumericalError::FrameLength {
                got: f.len(),
                expected: n * k,
            });
        }
        if !(self.separation > 0.0 && self.separation < 1e-2) {
            return setting("separation", "in (0, 1e-2)", self.separation);
        }
        Ok(k)
    }

    pub(crate) fn frame(&self, n: usize, k: usize) -> Vec<f64> {
        self.initial_frame.build(n, k)
    }
}

/// Receives progress reports from a long run (about a thousand per run).
pub trait Observer {
    /// `done` of `total` units of work (time or iterations, transient included) are finished.
    fn progress(&mut self, _done: f64, _total: f64) {}
    /// Whether the caller asks the run to stop (asked right after each progress report;
    /// the run then ends with [`NumericalError::Interrupted`], keeping what it finished).
    fn interrupted(&mut self) -> bool {
        false
    }
}

impl Observer for () {}

/// The result of a spectrum run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Spectrum {
    /// Exponents, sorted descending (1/time unit, or per iteration for a map).
    pub exponents: Vec<f64>,
    /// The same exponents in Gram–Schmidt order: entry `i` belongs to column `i` of the
    /// frame. With the identity as initial frame and no aligning transient these are the
    /// basis-dependent "channel exponents".
    pub unsorted: Vec<f64>,
    /// Batch-means standard error of each sorted exponent (NaN with fewer than 2 batches).
    pub stderr: Vec<f64>,
    /// The same standard errors in Gram–Schmidt order (those of `unsorted`).
    pub unsorted_stderr: Vec<f64>,
    /// Sum of the computed exponents.
    pub sum: f64,
    /// Batch-means standard error of the sum (from the batches' sums, so that correlated
    /// exponents are not counted as independent).
    pub sum_stderr: f64,
    /// Time average of `trace J` along the same trajectory (for a map: the mean of
    /// `ln |det Dg|`; 1/time unit). Equals `sum` for a full spectrum. `None` when the
    /// tangents were propagated by directional derivatives, which never form `J`.
    pub mean_trace: Option<f64>,
    /// `sum - mean_trace`, for a full spectrum (`k = n`) with `trace J` tracked only.
    pub residual: Option<f64>,
    /// How the tangent vectors were propagated (resolved: `jacobian` or `directional`).
    pub tangents: Tangents,
    /// The initial frame the run started from (`identity`, `random (seed S)`, `given`).
    pub frame: FrameUsed,
    /// Kaplan–Yorke (Lyapunov) dimension, when the computed exponents determine it.
    pub kaplan_yorke: Option<f64>,
    /// Length of the accumulation window actually covered.
    pub time: f64,
    /// Integration steps (or iterations) in the accumulation window.
    pub steps: u64,
    /// Integration steps (or iterations) of the transient.
    pub transient_steps: u64,
    /// Re-orthonormalisations in the accumulation window.
    pub intervals: u64,
    /// The most pieces an interval was cut into, each re-orthonormalised, because its
    /// frame spread past rounding over a whole interval (1 when none was; docs/numerics.md).
    pub pieces: u64,
    /// Running estimates against time (Gram–Schmidt order); not serialised (long: a
    /// caller writes it as a table).
    #[serde(skip_serializing)]
    pub history: History,
    /// Time (or iteration) at the end.
    pub final_time: f64,
    /// State at the end.
    pub final_state: Vec<f64>,
}

/// A run that stopped early: the error, and what was finished before it.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// Why it stopped.
    pub error: NumericalError,
    /// The estimates over the intervals completed before the failure, if any.
    pub partial: Option<Box<Spectrum>>,
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.error)?;
        if let Some(p) = &self.partial {
            write!(
                f,
                " (partial result over {} of the accumulation window kept)",
                p.time
            )?;
        }
        Ok(())
    }
}

impl std::error::Error for Failure {}

impl From<NumericalError> for Failure {
    fn from(error: NumericalError) -> Self {
        Failure {
            error,
            partial: None,
        }
    }
}

/// The result of a two-trajectory run (serialised without its history, which the CLI
/// writes as its own table).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MaxExponent {
    /// Maximal exponent (1/time unit, or per iteration).
    pub value: f64,
    /// Batch-means standard error.
    pub stderr: f64,
    /// Length of the accumulation window.
    pub time: f64,
    /// Integration steps (or iterations) in the window.
    pub steps: u64,
    /// Running estimate against time.
    #[serde(skip)]
    pub history: History,
}

/// Calls the observer about a thousand times over a run.
pub(crate) struct Throttle {
    next: f64,
    step: f64,
    total: f64,
}

impl Throttle {
    pub(crate) fn new(total: f64) -> Self {
        Self {
            next: 0.0,
            step: total / 1000.0,
            total,
        }
    }
    #[inline]
    pub(crate) fn tick(&mut self, done: f64, obs: &mut dyn Observer) -> Result<(), NumericalError> {
        if done >= self.next {
            obs.progress(done.min(self.total), self.total);
            self.next = done + self.step;
            if obs.interrupted() {
                return Err(NumericalError::Interrupted { done });
            }
        }
        Ok(())
    }
}
