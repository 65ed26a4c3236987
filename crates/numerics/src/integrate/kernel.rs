//! Compiled RK4 kernels: a system whose equations are compiled (a TOML system) can hand the
//! fixed-size path a native function that runs a span of RK4 steps of its state and frame,
//! the equations inlined into the loop (`expr::jit`), instead of one call per stage.

/// What a kernel's four stages differentiate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stages {
    /// The Jacobian at the first stage of each step (its trace kept), directional
    /// derivatives at the other three.
    StepPoints,
    /// Directional derivatives at every stage (no trace).
    Directional,
}

/// The entry point: `(t0, h, h/2, h/6, bound, from, to, x, q, slots, traces) → steps`.
pub(crate) type KernelEntry = unsafe extern "C" fn(
    f64,
    f64,
    f64,
    f64,
    f64,
    i64,
    i64,
    *mut f64,
    *mut f64,
    *const f64,
    *mut f64,
) -> i64;

/// A system's compiled RK4 steps for a state of `dim` variables with `dim` tangent vectors.
#[derive(Clone, Copy)]
pub struct Rk4Kernel<'a> {
    entry: KernelEntry,
    slots: &'a [f64],
    dim: usize,
}

impl std::fmt::Debug for Rk4Kernel<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Rk4Kernel(dim {})", self.dim)
    }
}

/// A run of steps for [`Rk4Kernel::steps`].
#[derive(Debug, Clone, Copy)]
pub(crate) struct KernelSpan {
    /// Time of step 0 (time units).
    pub t0: f64,
    /// Step (time units).
    pub h: f64,
    /// The largest magnitude a state component may reach (`escape` capped at `f64::MAX`).
    pub bound: f64,
    /// First step index to take.
    pub from: u64,
    /// One past the last step index.
    pub to: u64,
}

impl<'a> Rk4Kernel<'a> {
    /// Wraps `entry`.
    ///
    /// # Safety
    /// `entry` must be a kernel compiled (by `expr::jit::kernel`) for `dim` variables and
    /// `slots.len()` slots, alive for `'a`.
    pub(crate) unsafe fn new(entry: KernelEntry, slots: &'a [f64], dim: usize) -> Self {
        Self { entry, slots, dim }
    }

    /// The number of state variables.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Runs steps `span.from..span.to` on the state `x` and the frame by rows `q`,
    /// writing each step point's trace to `traces` (with [`Stages::StepPoints`]). Returns
    /// `span.to`, or the first step after which the state was outside the bound (the point
    /// as it left it); `None` (nothing run) where the lengths do not fit.
    pub(crate) fn steps(
        &self,
        span: &KernelSpan,
        x: &mut [f64],
        q: &mut [f64],
        traces: &mut [f64],
    ) -> Option<u64> {
        let count = span.to.checked_sub(span.from)?;
        if x.len() != self.dim
            || q.len() != self.dim * self.dim
            || (traces.len() as u64) < count
            || span.to > i64::MAX as u64
        {
            return None;
        }
        let (hh, h6) = (0.5 * span.h, span.h / 6.0);
        // SAFETY: the entry was compiled for `dim` variables and these slots (`new`); it
        // reads and writes `x` (`dim`) and `q` (`dim²`) and writes `traces` at indices
        // below `to − from`, all checked above.
        let done = unsafe {
            (self.entry)(
                span.t0,
                span.h,
                hh,
                h6,
                span.bound,
                span.from as i64,
                span.to as i64,
                x.as_mut_ptr(),
                q.as_mut_ptr(),
                self.slots.as_ptr(),
                traces.as_mut_ptr(),
            )
        };
        Some((done.max(span.from as i64) as u64).min(span.to))
    }
}
