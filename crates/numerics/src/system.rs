//! What a dynamical system implements: a continuous [`Flow`] or a discrete [`Map`].
//!
//! The right-hand side is written once, generic over [`Scalar`]; the engine evaluates it
//! in `f64` for the trajectory and in dual numbers for the exact Jacobian.

use crate::error::RhsError;
use crate::integrate::{Rk4Kernel, Stages};
use crate::scalar::Scalar;
use crate::sparse::Sparsity;

/// A continuous-time system `dx/dt = f(x, t)` of dimension [`Flow::dim`].
pub trait Flow {
    /// Number of state variables.
    fn dim(&self) -> usize;
    /// Writes `f(x, t)` into `dx` (`x.len() == dx.len() == dim`). `t` is the time. A
    /// system that can fail (a solve inside it) returns its error; the engine stops with
    /// [`NumericalError::System`](crate::NumericalError::System), the time and the state.
    fn rhs<T: Scalar>(&self, t: f64, x: &[T], dx: &mut [T]) -> Result<(), RhsError>;
    /// Which entries of `∂f/∂x` can be non-zero, at any state and time, with an order of
    /// the states in which the matrix is banded; `None` (the default) for dense. The
    /// implicit stepper then forms the Jacobian in coloured passes and factors its Newton
    /// matrix as a band. Every non-zero must be in the pattern: the stepper checks this
    /// at its first state, and a system's tests should check it at many.
    fn sparsity(&self) -> Option<Sparsity> {
        None
    }
    /// Native code for a span of RK4 steps of the state with a full frame of tangent
    /// vectors (compiled equation systems have it); `None` (the default): the fixed-size
    /// path calls [`Flow::rhs`] at every stage.
    fn rk4_kernel(&self, stages: Stages) -> Option<Rk4Kernel<'_>> {
        let _ = stages;
        None
    }
}

/// A discrete-time system `x_{n+1} = g(x_n, n)` of dimension [`Map::dim`].
pub trait Map {
    /// Number of state variables.
    fn dim(&self) -> usize;
    /// Writes `g(x, n)` into `next` (`x.len() == next.len() == dim`). `n` is the iteration.
    fn next<T: Scalar>(&self, n: u64, x: &[T], next: &mut [T]);
}

/// A vector function `F(s, x)` of a real parameter `s` and a state: what the Jacobian code
/// differentiates. Implemented for every [`Flow`] (`s = t`) and, through [`AsFunction`],
/// for every [`Map`] (`s = n`).
pub trait VectorFunction {
    /// Number of inputs and outputs.
    fn dim(&self) -> usize;
    /// Writes `F(s, x)` into `out`, or returns the system's error.
    fn eval<T: Scalar>(&self, s: f64, x: &[T], out: &mut [T]) -> Result<(), RhsError>;
}

impl<F: Flow + ?Sized> VectorFunction for F {
    fn dim(&self) -> usize {
        Flow::dim(self)
    }
    #[inline]
    fn eval<T: Scalar>(&self, s: f64, x: &[T], out: &mut [T]) -> Result<(), RhsError> {
        self.rhs(s, x, out)
    }
}

/// Views a [`Map`] as a [`VectorFunction`] of the iteration index.
pub struct AsFunction<'a, M: ?Sized>(pub &'a M);

impl<M: Map + ?Sized> VectorFunction for AsFunction<'_, M> {
    fn dim(&self) -> usize {
        self.0.dim()
    }
    #[inline]
    fn eval<T: Scalar>(&self, s: f64, x: &[T], out: &mut [T]) -> Result<(), RhsError> {
        self.0.next(s as u64, x, out);
        Ok(())
    }
}
