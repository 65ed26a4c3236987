//! Covariant Lyapunov vectors (CLVs) by the method of Ginelli et al. (PRL 99, 130601,
//! 2007; Kuptsov & Parlitz, J. Nonlinear Sci. 22, 727, 2012), for flows and maps.
//!
//! The forward pass is the engine's own discrete QR method: the frame `Q` is carried along
//! the trajectory and re-orthonormalised every `tau`, `Φ Q_{j-1} = Q_j R_j`. The frame
//! starts a *forward span* before the window so that it has turned towards the Oseledets
//! flag when the window begins, and the upper-triangular `R_j` are stored (`K (K + 1) / 2`
//! numbers each) over the window and a *backward span* after it. The backward pass starts
//! from a seeded random upper-triangular `C` at the end of the backward span and iterates
//! `C_{j-1} = R_j⁻¹ C_j` with unit columns; the CLVs are `V_j = Q_j C_j`. Everything that
//! does not need the state-space vectors (growth rates, angles) is computed in the
//! `K`-dimensional coordinates of `C`, since `Q_j` is an isometry.
//!
//! - The finite-time covariant exponent of `v_i` over the window is
//!   `(1/T) Σ ln |Φ v_i(t_{j-1})| = -(1/T) Σ ln |R_j⁻¹ c_i(t_j)|`.
//! - Angles: between each pair of CLVs, and the smallest principal angle between the
//!   expanding-plus-neutral subspace `span(v_1..v_m)` (which is the forward flag
//!   `span(q_1..q_m)`) and `span(v_{m+1}..v_K)`.
//! - The convergence check: the vectors at the window's start are recomputed with a second
//!   frame started twice as far before the window (from another random frame), and those
//!   at its end with a second backward pass from twice as far after it (from another
//!   random `C`); the angles they move are reported.

mod angles;
mod backward;
mod forward;
mod start_check;
mod upper;

pub use angles::{AngleSummary, Angles, Histogram, PairAngle};

use crate::Observer;
use crate::engine::{FrameUsed, SpectrumConfig, Tangents};
use crate::error::NumericalError;
use crate::integrate::IntegratorConfig;
use crate::system::{Flow, Map};

/// Default seed of the random upper-triangular start of the backward pass.
pub const DEFAULT_CLV_SEED: u64 = 7;

/// Settings of a CLV run. Times are in the system's time units; for a map they count
/// iterations.
#[derive(Debug, Clone, PartialEq)]
pub struct ClvConfig {
    /// The spectrum's settings: `transient` is the time before the window (the forward
    /// span included), `time` the window, `tau` the QR interval, `exponents` the number
    /// `K` of vectors, and `initial_frame`, `tangents`, `batches`, `escape_radius` as for a
    /// spectrum (`align_during_transient`, `history_points` and `separation` are unused).
    /// `initial_frame: Auto` is a random frame here even for `K = n`: the identity's
    /// columns may start in invariant coordinate subspaces and then never order themselves
    /// by exponent, which the backward pass needs.
    pub spectrum: SpectrumConfig,
    /// Forward span (time units): the frame starts this long before the window; `None`:
    /// half the transient, so that the convergence check's doubled span fits in it. At
    /// most the transient.
    pub forward: Option<f64>,
    /// Backward span (time units) integrated after the window; `None`: the forward span.
    pub backward: Option<f64>,
    /// Keep the vectors `V` at the output rows (`n K` numbers a row).
    pub vectors: bool,
    /// Output rows every `stride` QR times of the window (the last always; default 1).
    pub stride: usize,
    /// Seed of the backward pass's random start (default [`DEFAULT_CLV_SEED`]).
    pub seed: u64,
    /// Number `m` of expanding-plus-neutral vectors for the subspace angle; `None`: the
    /// Gram–Schmidt exponents of the window that are not below zero by three standard
    /// errors.
    pub split: Option<usize>,
}

impl Default for ClvConfig {
    fn default() -> Self {
        Self {
            spectrum: SpectrumConfig::default(),
            forward: None,
            backward: None,
            vectors: false,
            stride: 1,
            seed: DEFAULT_CLV_SEED,
            split: None,
        }
    }
}

/// Covariant Lyapunov vectors along a window, with their exponents, angles and a
/// convergence check.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Clv {
    /// State dimension `n`.
    pub n: usize,
    /// Number of vectors `K`.
    pub k: usize,
    /// The window `[start, end]` (time units, or iterations).
    pub window: [f64; 2],
    /// QR interval used (time units; the window holds a whole number of them).
    pub tau: f64,
    /// QR intervals in the window.
    pub intervals: u64,
    /// Forward span used (time units): where the frame started, before the window.
    pub forward_span: f64,
    /// Backward span used (time units) after the window.
    pub backward_span: f64,
    /// Finite-time covariant exponents over the window, `v_1 … v_K` (1/time unit).
    pub exponents: Vec<f64>,
    /// The Gram–Schmidt (QR) exponents of the same window, column order (1/time unit).
    pub gram_schmidt: Vec<f64>,
    /// Their batch-means standard errors (1/time unit).
    pub gram_schmidt_stderr: Vec<f64>,
    /// Angles between the vectors along the window.
    pub angles: Angles,
    /// How much the vectors at the window's edges move when both spans are doubled.
    pub convergence: Convergence,
    /// The forward frame's initial frame.
    pub frame: FrameUsed,
    /// How the tangent vectors were propagated.
    pub tangents: Tangents,
    /// Memory the run's storage took (bytes).
    pub memory_bytes: f64,
    /// Whether the whole window and both spans were computed (`false`: a partial result
    /// of a run that failed, over what it finished).
    pub complete: bool,
    /// The output rows (long: written as a table by the caller).
    #[serde(skip_serializing)]
    pub rows: Rows,
}

/// Rows along the window, at every `stride`-th QR time.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Rows {
    /// Time of each row (time units, or the iteration).
    pub t: Vec<f64>,
    /// The state at each row, row-major (`n` a row).
    pub states: Vec<f64>,
    /// The unit CLVs at each row: row `r`, vector `i`, component `c` at
    /// `r n K + i n + c` (empty unless asked for).
    pub vectors: Vec<f64>,
    /// `Σ ln |Φ v_i|` from the window's start to each row, row-major (`K` a row): the
    /// finite-time covariant exponent between rows `a` and `b` is the difference over the
    /// time between them.
    pub log_growth: Vec<f64>,
}

impl Rows {
    /// Number of rows.
    pub fn len(&self) -> usize {
        self.t.len()
    }
    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
}

/// The convergence check at the window's edges (radians, one per vector).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Convergence {
    /// Forward span of the check (time units): twice the run's, or what the transient
    /// allowed.
    pub forward_span: f64,
    /// Backward span of the check (time units): twice the run's, or what was finished.
    pub backward_span: f64,
    /// Angle each vector at the window's start moves with the check's forward frame
    /// (`None`: not computed, for `K > 64` beyond the first and last eight).
    pub start: Vec<Option<f64>>,
    /// Angle each vector at the window's end moves with the check's backward pass.
    pub end: Vec<f64>,
    /// The largest of all those angles (radians).
    pub worst: f64,
}

/// A CLV run that stopped early: the error, and the vectors over what it finished.
#[derive(Debug, Clone, PartialEq)]
pub struct ClvFailure {
    /// Why it stopped.
    pub error: NumericalError,
    /// The vectors over the finished part of the window, if any interval of it finished.
    pub partial: Option<Box<Clv>>,
}

impl std::fmt::Display for ClvFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.error)?;
        if let Some(p) = &self.partial {
            write!(
                f,
                " (vectors over [{}, {}] kept, backward span {})",
                p.window[0], p.window[1], p.backward_span
            )?;
        }
        Ok(())
    }
}

impl std::error::Error for ClvFailure {}

impl From<NumericalError> for ClvFailure {
    fn from(error: NumericalError) -> Self {
        ClvFailure {
            error,
            partial: None,
        }
    }
}

/// The covariant Lyapunov vectors of a flow from `(t0, x0)` over the window
/// `[t0 + transient, t0 + transient + time]`.
pub fn flow_clv<S: Flow + ?Sized>(
    sys: &S,
    t0: f64,
    x0: &[f64],
    cfg: &ClvConfig,
    integrator: &IntegratorConfig,
    obs: &mut dyn Observer,
) -> Result<Clv, ClvFailure> {
    let plan = forward::Plan::new(sys.dim(), x0, cfg, false)?;
    integrator.validate()?;
    integrator.check_work(plan.span())?;
    let (rec, failure) = forward::flow(sys, t0, x0, cfg, &plan, integrator, obs)?;
    backward::finish(rec, cfg, failure)
}

/// The covariant Lyapunov vectors of a map from `(n0, x0)` over the iterations
/// `[n0 + transient, n0 + transient + time]` (`tau` rounded to whole iterations).
pub fn map_clv<M: Map + ?Sized>(
    sys: &M,
    n0: u64,
    x0: &[f64],
    cfg: &ClvConfig,
    obs: &mut dyn Observer,
) -> Result<Clv, ClvFailure> {
    let plan = forward::Plan::new(sys.dim(), x0, cfg, true)?;
    let (rec, failure) = forward::map(sys, n0, x0, cfg, &plan, obs)?;
    backward::finish(rec, cfg, failure)
}
