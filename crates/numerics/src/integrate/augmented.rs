//! The flat systems the steppers integrate: state only, state plus tangent vectors, and a
//! pair of trajectories.

use super::Rk4Span;
use crate::error::{NumericalError, RhsError};
use crate::jacobian::{JacobianWorkspace, LANES, Lane};
use crate::linalg::tangent_product;
use crate::sparse::{ColouredJacobian, Diagonals, Sparsity};
use crate::system::Flow;

/// A first-order system `dy/dt = F(t, y)` on a flat vector, as the steppers see it.
pub trait Augmented {
    /// Length of `y`.
    fn len(&self) -> usize;
    /// Whether `y` is empty (never, for a real system).
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Length of the leading physical state inside `y` (checked for escape).
    fn state_len(&self) -> usize;
    /// Writes `F(t, y)` into `dy`; returns `trace J` at the state (0 when not tracked), or
    /// the system's error.
    fn eval(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<f64, RhsError>;
    /// `f(t, x)` of the leading state alone (its `state_len` values), without the tangent
    /// vectors: what an implicit stepper iterates on. Whatever follows the state in `y`
    /// is tangent vectors, `dq/dt = ∂f/∂x · q`.
    fn state_rhs(&mut self, t: f64, x: &[f64], f: &mut [f64]) -> Result<(), RhsError>;
    /// `f(t, x)` and its row-major Jacobian `∂f/∂x` (`state_len²` values) for the leading
    /// state; returns the Jacobian's trace.
    fn state_jacobian(
        &mut self,
        t: f64,
        x: &[f64],
        f: &mut [f64],
        jac: &mut [f64],
    ) -> Result<f64, RhsError>;
    /// `f(t, x)` of the leading state in dual numbers (for a coloured Jacobian).
    fn state_lanes(&mut self, t: f64, x: &[Lane], f: &mut [Lane]) -> Result<(), RhsError>;
    /// The leading state's Jacobian sparsity, if the system declares one.
    fn state_sparsity(&self) -> Option<Sparsity> {
        None
    }
    /// Takes `run.steps` classical RK4 steps of `y` in place on a path of the system's own
    /// (stack arrays of constant length), with the generic loop's arithmetic on the state
    /// in its order (the same state to the last bit; tangents and trace may be evaluated
    /// otherwise, to the same order); `y` holds the last completed step if a step fails.
    /// `None` (the default) leaves them to [`super::Rk4`].
    fn rk4_steps(
        &mut self,
        _run: &Rk4Span,
        _y: &mut [f64],
        _trace_integral: &mut f64,
    ) -> Option<Result<(), NumericalError>> {
        None
    }
}

/// The Jacobian scratch an implicit stepper asks for, made on first use.
pub(crate) fn workspace(ws: &mut Option<JacobianWorkspace>, n: usize) -> &mut JacobianWorkspace {
    ws.get_or_insert_with(|| JacobianWorkspace::new(n))
}

/// The state of a [`Flow`] alone: `y = x`.
pub struct StateOnly<'a, S: Flow + ?Sized> {
    sys: &'a S,
    ws: Option<JacobianWorkspace>,
}

impl<'a, S: Flow + ?Sized> StateOnly<'a, S> {
    /// Wraps a flow.
    pub fn new(sys: &'a S) -> Self {
        Self { sys, ws: None }
    }
}

impl<S: Flow + ?Sized> Augmented for StateOnly<'_, S> {
    fn len(&self) -> usize {
        self.sys.dim()
    }
    fn state_len(&self) -> usize {
        self.sys.dim()
    }
    #[inline]
    fn eval(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<f64, RhsError> {
        self.sys.rhs(t, y, dy)?;
        Ok(0.0)
    }
    fn state_rhs(&mut self, t: f64, x: &[f64], f: &mut [f64]) -> Result<(), RhsError> {
        self.sys.rhs(t, x, f)
    }
    fn state_lanes(&mut self, t: f64, x: &[Lane], f: &mut [Lane]) -> Result<(), RhsError> {
        self.sys.rhs(t, x, f)
    }
    fn state_sparsity(&self) -> Option<Sparsity> {
        self.sys.sparsity()
    }
    fn state_jacobian(
        &mut self,
        t: f64,
        x: &[f64],
        f: &mut [f64],
        jac: &mut [f64],
    ) -> Result<f64, RhsError> {
        workspace(&mut self.ws, x.len()).eval(self.sys, t, x, f, jac)
    }
}

/// How the tangent vectors are propagated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Tangents {
    /// The Jacobian when the whole frame is wanted (`k = n`), directional derivatives when
    /// fewer exponents are (`k < n`).
    #[default]
    Auto,
    /// Form the `n × n` Jacobian at every stage (`⌈n/8⌉` dual passes) and multiply it into
    /// the frame; tracks `trace J` (the sum rule's other side). A system that declares a
    /// sparse pattern (at most a quarter of `n²`) gets only its non-zeros, by coloured
    /// passes, and the product over them; the pattern is checked at the first state. RK4 on the fixed-size path
    /// forms it at the step points only, the other stages directional, and integrates the
    /// trace by Simpson's rule over the step points ([`super::FixedTangent`]).
    Jacobian,
    /// Matrix-free: seed the dual numbers with the tangent vectors themselves, so that one
    /// pass gives `J q` for eight of them (`⌈k/8⌉` passes of `O(n)`, no matrix); `trace J`
    /// is not tracked.
    Directional,
}

impl Tangents {
    /// The mode used for `k` of `n` tangent vectors (`Auto` resolved).
    pub fn resolve(self, k: usize, n: usize) -> Tangents {
        match self {
            Tangents::Auto if k < n => Tangents::Directional,
            Tangents::Auto => Tangents::Jacobian,
            m => m,
        }
    }

    /// Whether `trace J` is tracked in this (resolved) mode.
    pub fn tracks_trace(self) -> bool {
        self == Tangents::Jacobian
    }

    /// As written in settings (`auto`, `jacobian`, `directional`).
    pub fn as_str(self) -> &'static str {
        match self {
            Tangents::Auto => "auto",
            Tangents::Jacobian => "jacobian",
            Tangents::Directional => "directional",
        }
    }
}

impl std::str::FromStr for Tangents {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "auto" => Ok(Tangents::Auto),
            "jacobian" => Ok(Tangents::Jacobian),
            "directional" => Ok(Tangents::Directional),
            _ => Err(format!(
                "unknown tangent propagation `{s}`: expected auto, jacobian or directional"
            )),
        }
    }
}

/// Scratch of one propagation mode (allocated once).
enum TangentScratch {
    Jacobian {
        jac: Vec<f64>,
        ws: JacobianWorkspace,
    },
    Directional {
        xd: Vec<Lane>,
        fd: Vec<Lane>,
    },
    /// The Jacobian's non-zeros by coloured passes, and `J · Q` over them; the pattern is
    /// checked against the dense Jacobian at the first state.
    Sparse {
        sparsity: Box<Sparsity>,
        coloured: Box<ColouredJacobian>,
        values: Vec<f64>,
        checked: bool,
        /// Scratch of the product by rows (many tangent vectors).
        rows: (Vec<f64>, Vec<f64>),
        /// The product by diagonals, where the pattern's rows form runs (a band).
        diagonals: Option<Box<Diagonals>>,
    },
}

/// From this many tangent vectors on, `J · Q` is formed by rows through two transposes
/// ([`crate::sparse::Pattern::product_rows`]: contiguous, vectorised), below by gathers.
const ROWS_FROM: usize = 8;

/// A declared pattern with at most this share of `n²` non-zeros makes the `Jacobian`
/// tangents sparse (coloured passes and a product over the non-zeros).
const SPARSE_SHARE: f64 = 0.25;

/// The system's declared pattern if it is sparse enough for the sparse tangents.
pub(crate) fn sparse_pattern<S: Flow + ?Sized>(sys: &S) -> Option<Sparsity> {
    let n = sys.dim();
    sys.sparsity()
        .filter(|s| s.pattern.dim() == n && s.pattern.nnz() as f64 <= SPARSE_SHARE * (n * n) as f64)
}

/// The pattern's first-state check: every non-zero of the dense Jacobian is in it.
#[derive(Debug)]
struct PatternMisses {
    i: usize,
    j: usize,
    value: f64,
}

impl std::fmt::Display for PatternMisses {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "the system's Jacobian pattern misses ∂f{}/∂x{} = {:e} (the sparse tangents need every non-zero)",
            self.i, self.j, self.value
        )
    }
}

impl std::error::Error for PatternMisses {}

/// The state with `k` tangent vectors: `y = [x, q_1, …, q_k]`, `dq_j/dt = J(x, t) q_j`.
pub struct WithTangent<'a, S: Flow + ?Sized> {
    sys: &'a S,
    n: usize,
    k: usize,
    scratch: TangentScratch,
    ws: Option<JacobianWorkspace>,
}

impl<'a, S: Flow + ?Sized> WithTangent<'a, S> {
    /// Wraps a flow with `k` tangent vectors propagated as `mode` says (resolved for `k`).
    pub fn new(sys: &'a S, k: usize, mode: Tangents) -> Self {
        let n = sys.dim();
        let sparse = sparse_pattern(sys);
        let scratch = match (mode.resolve(k, n), sparse) {
            (Tangents::Directional, _) => TangentScratch::Directional {
                xd: vec![Lane::from(0.0); n],
                fd: vec![Lane::from(0.0); n],
            },
            (_, Some(sparsity)) => TangentScratch::Sparse {
                coloured: Box::new(ColouredJacobian::new(&sparsity.pattern)),
                diagonals: Diagonals::new(&sparsity.pattern).map(Box::new),
                values: vec![0.0; sparsity.pattern.nnz()],
                sparsity: Box::new(sparsity),
                checked: false,
                rows: (Vec::new(), Vec::new()),
            },
            _ => TangentScratch::Jacobian {
                jac: vec![0.0; n * n],
                ws: JacobianWorkspace::new(n),
            },
        };
        Self {
            sys,
            n,
            k,
            scratch,
            ws: None,
        }
    }
}

impl<S: Flow + ?Sized> Augmented for WithTangent<'_, S> {
    fn len(&self) -> usize {
        self.n * (1 + self.k)
    }
    fn state_len(&self) -> usize {
        self.n
    }
    #[inline]
    fn eval(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<f64, RhsError> {
        let n = self.n;
        let (x, q) = y.split_at(n);
        let (dx, dq) = dy.split_at_mut(n);
        match &mut self.scratch {
            TangentScratch::Jacobian { jac, ws } => {
                let trace = ws.eval(self.sys, t, x, dx, jac)?;
                tangent_product(n, jac, q, dq);
                Ok(trace)
            }
            TangentScratch::Directional { xd, fd } => {
                directional(self.sys, t, x, q, dx, dq, xd, fd)?;
                Ok(0.0)
            }
            TangentScratch::Sparse {
                sparsity,
                coloured,
                values,
                checked,
                rows,
                diagonals,
            } => {
                let sys = self.sys;
                let trace = coloured.eval(|xd, fd| sys.rhs(t, xd, fd), x, dx, values)?;
                if !*checked {
                    check_pattern(sys, t, x, &sparsity.pattern, &mut self.ws)?;
                    *checked = true;
                }
                if let Some(d) = diagonals {
                    d.product(&sparsity.pattern, values, q, dq);
                } else if self.k >= ROWS_FROM {
                    sparsity
                        .pattern
                        .product_rows(values, q, dq, &mut rows.0, &mut rows.1);
                } else {
                    sparsity.pattern.product(values, q, dq);
                }
                Ok(trace)
            }
        }
    }
    fn state_rhs(&mut self, t: f64, x: &[f64], f: &mut [f64]) -> Result<(), RhsError> {
        self.sys.rhs(t, x, f)
    }
    fn state_lanes(&mut self, t: f64, x: &[Lane], f: &mut [Lane]) -> Result<(), RhsError> {
        self.sys.rhs(t, x, f)
    }
    fn state_sparsity(&self) -> Option<Sparsity> {
        self.sys.sparsity()
    }
    fn state_jacobian(
        &mut self,
        t: f64,
        x: &[f64],
        f: &mut [f64],
        jac: &mut [f64],
    ) -> Result<f64, RhsError> {
        workspace(&mut self.ws, self.n).eval(self.sys, t, x, f, jac)
    }
}

/// `Err` naming the first non-zero of the dense Jacobian at `(t, x)` outside `pattern`.
fn check_pattern<S: Flow + ?Sized>(
    sys: &S,
    t: f64,
    x: &[f64],
    pattern: &crate::sparse::Pattern,
    ws: &mut Option<JacobianWorkspace>,
) -> Result<(), RhsError> {
    let n = x.len();
    let (mut f, mut jac) = (vec![0.0; n], vec![0.0; n * n]);
    workspace(ws, n).eval(sys, t, x, &mut f, &mut jac)?;
    for i in 0..n {
        for j in 0..n {
            let value = jac[i * n + j];
            if value != 0.0 && !pattern.contains(i, j) {
                return Err(RhsError::new(PatternMisses { i, j, value }));
            }
        }
    }
    Ok(())
}

/// `dx = f(t, x)` and `dq_j = J q_j` for the column-major frame `q` (`n × k`), by
/// `⌈k/LANES⌉` dual passes seeded with the frame's columns.
#[allow(clippy::too_many_arguments)]
#[inline]
fn directional<S: Flow + ?Sized>(
    sys: &S,
    t: f64,
    x: &[f64],
    q: &[f64],
    dx: &mut [f64],
    dq: &mut [f64],
    xd: &mut [Lane],
    fd: &mut [Lane],
) -> Result<(), RhsError> {
    let n = x.len();
    let k = q.len() / n.max(1);
    for c in 0..k.div_ceil(LANES) {
        let c0 = c * LANES;
        let width = LANES.min(k - c0);
        let cols = &q[c0 * n..(c0 + width) * n];
        for (i, (l, &xi)) in xd.iter_mut().zip(x).enumerate() {
            l.re = xi;
            for (lane, d) in l.du.iter_mut().enumerate() {
                *d = if lane < width {
                    cols[lane * n + i]
                } else {
                    0.0
                };
            }
        }
        sys.rhs(t, xd, fd)?;
        if c == 0 {
            for (v, f) in dx.iter_mut().zip(fd.iter()) {
                *v = f.re;
            }
        }
        let out = &mut dq[c0 * n..(c0 + width) * n];
        for (i, f) in fd.iter().enumerate() {
            for lane in 0..width {
                out[lane * n + i] = f.du[lane];
            }
        }
    }
    Ok(())
}

/// Two copies of the state, `y = [x, x']`, for the two-trajectory method.
pub struct Pair<'a, S: Flow + ?Sized> {
    sys: &'a S,
    ws: Option<JacobianWorkspace>,
    block: Vec<f64>,
}

impl<'a, S: Flow + ?Sized> Pair<'a, S> {
    /// Wraps a flow.
    pub fn new(sys: &'a S) -> Self {
        Self {
            sys,
            ws: None,
            block: Vec::new(),
        }
    }
}

impl<S: Flow + ?Sized> Augmented for Pair<'_, S> {
    fn len(&self) -> usize {
        2 * self.sys.dim()
    }
    fn state_len(&self) -> usize {
        2 * self.sys.dim()
    }
    #[inline]
    fn eval(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<f64, RhsError> {
        let n = self.sys.dim();
        let (a, b) = y.split_at(n);
        let (da, db) = dy.split_at_mut(n);
        self.sys.rhs(t, a, da)?;
        self.sys.rhs(t, b, db)?;
        Ok(0.0)
    }
    fn state_rhs(&mut self, t: f64, x: &[f64], f: &mut [f64]) -> Result<(), RhsError> {
        self.eval(t, x, f).map(|_| ())
    }
    fn state_lanes(&mut self, t: f64, x: &[Lane], f: &mut [Lane]) -> Result<(), RhsError> {
        let n = self.sys.dim();
        let (a, b) = x.split_at(n);
        let (fa, fb) = f.split_at_mut(n);
        self.sys.rhs(t, a, fa)?;
        self.sys.rhs(t, b, fb)
    }
    /// Block-diagonal: each copy's Jacobian.
    fn state_jacobian(
        &mut self,
        t: f64,
        x: &[f64],
        f: &mut [f64],
        jac: &mut [f64],
    ) -> Result<f64, RhsError> {
        let n = self.sys.dim();
        super::ensure_len(&mut self.block, n * n);
        jac[..4 * n * n].fill(0.0);
        let mut trace = 0.0;
        for copy in 0..2 {
            let o = copy * n;
            trace += workspace(&mut self.ws, n).eval(
                self.sys,
                t,
                &x[o..o + n],
                &mut f[o..o + n],
                &mut self.block,
            )?;
            for i in 0..n {
                let row = (o + i) * 2 * n + o;
                jac[row..row + n].copy_from_slice(&self.block[i * n..(i + 1) * n]);
            }
        }
        Ok(trace)
    }
}
