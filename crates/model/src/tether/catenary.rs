//! Numerically safe pieces shared by the catenary models.

use tetherlyap_numerics::Scalar;

/// `ln(sinh v)` for `v > 0`, without overflow for large `v`.
#[inline]
pub(crate) fn ln_sinh<T: Scalar>(v: T) -> T {
    if v.re() > 20.0 {
        // sinh v = e^v (1 - e^{-2v}) / 2; the last factor is 1 to double precision.
        v - std::f64::consts::LN_2
    } else {
        v.sinh().ln()
    }
}

/// `coth v`.
#[inline]
pub(crate) fn coth(v: f64) -> f64 {
    if v > 20.0 { 1.0 } else { 1.0 / v.tanh() }
}
