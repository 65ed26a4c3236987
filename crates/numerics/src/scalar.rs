//! The scalar type that dynamics are written over: `f64` for values, a dual number for
//! exact derivatives (forward-mode automatic differentiation).

pub use num_dual::Dual64;
use num_dual::DualNum;

/// A number a right-hand side is written over: `f64`, or [`Dual64`] when the engine wants
/// the Jacobian. Write `T::from(c)` for a constant `c: f64`.
pub trait Scalar: DualNum<Primitive = f64> + Copy {}

impl<T: DualNum<Primitive = f64> + Copy> Scalar for T {}

/// Real part of a scalar (the value, without derivatives).
#[inline]
pub fn re<T: Scalar>(x: T) -> f64 {
    x.re()
}
