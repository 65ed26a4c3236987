//! The flat systems the steppers integrate: state only, state plus tangent vectors, and a
//! pair of trajectories.

use crate::error::RhsError;
use crate::jacobian::JacobianWorkspace;
use crate::linalg::tangent_product;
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
}

/// The state of a [`Flow`] alone: `y = x`.
pub struct StateOnly<'a, S: Flow + ?Sized> {
    sys: &'a S,
}

impl<'a, S: Flow + ?Sized> StateOnly<'a, S> {
    /// Wraps a flow.
    pub fn new(sys: &'a S) -> Self {
        Self { sys }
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
}

/// The state with `k` tangent vectors: `y = [x, q_1, …, q_k]`, `dq_j/dt = J(x, t) q_j`.
pub struct WithTangent<'a, S: Flow + ?Sized> {
    sys: &'a S,
    n: usize,
    k: usize,
    jac: Vec<f64>,
    ws: JacobianWorkspace,
}

impl<'a, S: Flow + ?Sized> WithTangent<'a, S> {
    /// Wraps a flow with `k` tangent vectors.
    pub fn new(sys: &'a S, k: usize) -> Self {
        let n = sys.dim();
        Self {
            sys,
            n,
            k,
            jac: vec![0.0; n * n],
            ws: JacobianWorkspace::new(n),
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
        let trace = self.ws.eval(self.sys, t, x, dx, &mut self.jac)?;
        tangent_product(n, &self.jac, q, dq);
        Ok(trace)
    }
}

/// Two copies of the state, `y = [x, x']`, for the two-trajectory method.
pub struct Pair<'a, S: Flow + ?Sized> {
    sys: &'a S,
}

impl<'a, S: Flow + ?Sized> Pair<'a, S> {
    /// Wraps a flow.
    pub fn new(sys: &'a S) -> Self {
        Self { sys }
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
}
