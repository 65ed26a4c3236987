//! The scalar type that dynamics are written over: `f64` for values, [`Jet`] (a forward-
//! mode dual number carrying several directional derivatives) for exact Jacobians.
//!
//! [`Scalar`] names exactly the operations a right-hand side needs. Mixed arithmetic takes
//! the `f64` on the right (`x * 2.0`, `x - 1.0`); write `T::from(c)` for a constant on the
//! left. Compare scalars through [`Scalar::re`].

use std::fmt::Debug;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// A number a right-hand side is written over: `f64`, or [`Jet`] when the engine wants
/// derivatives.
pub trait Scalar:
    Copy
    + Debug
    + From<f64>
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
    + 'static
{
    /// The value, without derivatives.
    fn re(self) -> f64;
    /// Sine (argument in radians).
    fn sin(self) -> Self;
    /// Cosine (argument in radians).
    fn cos(self) -> Self;
    /// Sine and cosine together.
    fn sin_cos(self) -> (Self, Self) {
        (self.sin(), self.cos())
    }
    /// Tangent.
    fn tan(self) -> Self;
    /// Arcsine (radians).
    fn asin(self) -> Self;
    /// Arccosine (radians).
    fn acos(self) -> Self;
    /// Arctangent (radians).
    fn atan(self) -> Self;
    /// Four-quadrant arctangent of `self / other` (radians).
    fn atan2(self, other: Self) -> Self;
    /// Hyperbolic sine.
    fn sinh(self) -> Self;
    /// Hyperbolic cosine.
    fn cosh(self) -> Self;
    /// Hyperbolic tangent.
    fn tanh(self) -> Self;
    /// Inverse hyperbolic sine.
    fn asinh(self) -> Self;
    /// Exponential.
    fn exp(self) -> Self;
    /// Natural logarithm.
    fn ln(self) -> Self;
    /// Base-10 logarithm.
    fn log10(self) -> Self;
    /// Square root.
    fn sqrt(self) -> Self;
    /// Cube root.
    fn cbrt(self) -> Self;
    /// Absolute value (derivative `sign(x)`, 0 at 0).
    fn abs(self) -> Self;
    /// Integer power.
    fn powi(self, n: i32) -> Self;
    /// Real power with a constant exponent.
    fn powf(self, p: f64) -> Self;
    /// Real power with a variable exponent, `exp(p ln x)`.
    fn powd(self, p: Self) -> Self {
        (self.ln() * p).exp()
    }
    /// Reciprocal.
    fn recip(self) -> Self {
        Self::from(1.0) / self
    }
    /// `self` if its value is the smaller, else `other`.
    fn min(self, other: Self) -> Self {
        if self.re() <= other.re() { self } else { other }
    }
    /// `self` if its value is the larger, else `other`.
    fn max(self, other: Self) -> Self {
        if self.re() >= other.re() { self } else { other }
    }
}

impl Scalar for f64 {
    #[inline]
    fn re(self) -> f64 {
        self
    }
    #[inline]
    fn sin(self) -> Self {
        f64::sin(self)
    }
    #[inline]
    fn cos(self) -> Self {
        f64::cos(self)
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        f64::sin_cos(self)
    }
    #[inline]
    fn tan(self) -> Self {
        f64::tan(self)
    }
    #[inline]
    fn asin(self) -> Self {
        f64::asin(self)
    }
    #[inline]
    fn acos(self) -> Self {
        f64::acos(self)
    }
    #[inline]
    fn atan(self) -> Self {
        f64::atan(self)
    }
    #[inline]
    fn atan2(self, other: Self) -> Self {
        f64::atan2(self, other)
    }
    #[inline]
    fn sinh(self) -> Self {
        f64::sinh(self)
    }
    #[inline]
    fn cosh(self) -> Self {
        f64::cosh(self)
    }
    #[inline]
    fn tanh(self) -> Self {
        f64::tanh(self)
    }
    #[inline]
    fn asinh(self) -> Self {
        f64::asinh(self)
    }
    #[inline]
    fn exp(self) -> Self {
        f64::exp(self)
    }
    #[inline]
    fn ln(self) -> Self {
        f64::ln(self)
    }
    #[inline]
    fn log10(self) -> Self {
        f64::log10(self)
    }
    #[inline]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline]
    fn cbrt(self) -> Self {
        f64::cbrt(self)
    }
    #[inline]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline]
    fn powi(self, n: i32) -> Self {
        f64::powi(self, n)
    }
    #[inline]
    fn powf(self, p: f64) -> Self {
        f64::powf(self, p)
    }
    #[inline]
    fn powd(self, p: Self) -> Self {
        f64::powf(self, p)
    }
    #[inline]
    fn recip(self) -> Self {
        1.0 / self
    }
}

/// A forward-mode dual number: a value and `L` directional derivatives (laid out as
/// `L + 1` doubles, the value first: compiled systems read and write it so).
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C)]
pub struct Jet<const L: usize> {
    /// The value.
    pub re: f64,
    /// The derivatives along the `L` seed directions.
    pub du: [f64; L],
}

impl<const L: usize> Jet<L> {
    /// A value with the given derivatives.
    #[inline]
    pub fn new(re: f64, du: [f64; L]) -> Self {
        Self { re, du }
    }

    /// Chain rule: `g(self)` given `g(re) = v` and `g'(re) = d`.
    #[inline(always)]
    fn chain(self, v: f64, d: f64) -> Self {
        let mut du = self.du;
        for x in du.iter_mut() {
            *x *= d;
        }
        Self { re: v, du }
    }
}

impl<const L: usize> From<f64> for Jet<L> {
    #[inline]
    fn from(re: f64) -> Self {
        Self { re, du: [0.0; L] }
    }
}

impl<const L: usize> Add for Jet<L> {
    type Output = Self;
    #[inline(always)]
    fn add(mut self, o: Self) -> Self {
        self.re += o.re;
        for (a, b) in self.du.iter_mut().zip(o.du) {
            *a += b;
        }
        self
    }
}

impl<const L: usize> Sub for Jet<L> {
    type Output = Self;
    #[inline(always)]
    fn sub(mut self, o: Self) -> Self {
        self.re -= o.re;
        for (a, b) in self.du.iter_mut().zip(o.du) {
            *a -= b;
        }
        self
    }
}

impl<const L: usize> Mul for Jet<L> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        let mut du = [0.0; L];
        for i in 0..L {
            du[i] = self.du[i] * o.re + o.du[i] * self.re;
        }
        Self {
            re: self.re * o.re,
            du,
        }
    }
}

impl<const L: usize> Div for Jet<L> {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        let inv = 1.0 / o.re;
        let q = self.re * inv;
        let mut du = [0.0; L];
        for i in 0..L {
            du[i] = (self.du[i] - q * o.du[i]) * inv;
        }
        Self { re: q, du }
    }
}

impl<const L: usize> Neg for Jet<L> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        self.chain(-self.re, -1.0)
    }
}

impl<const L: usize> Add<f64> for Jet<L> {
    type Output = Self;
    #[inline(always)]
    fn add(mut self, o: f64) -> Self {
        self.re += o;
        self
    }
}

impl<const L: usize> Sub<f64> for Jet<L> {
    type Output = Self;
    #[inline(always)]
    fn sub(mut self, o: f64) -> Self {
        self.re -= o;
        self
    }
}

impl<const L: usize> Mul<f64> for Jet<L> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: f64) -> Self {
        self.chain(self.re * o, o)
    }
}

impl<const L: usize> Div<f64> for Jet<L> {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: f64) -> Self {
        let inv = 1.0 / o;
        self.chain(self.re * inv, inv)
    }
}

macro_rules! assign_ops {
    ($($tr:ident $m:ident $op:tt),*) => {$(
        impl<const L: usize> $tr for Jet<L> {
            #[inline(always)]
            fn $m(&mut self, o: Self) {
                *self = *self $op o;
            }
        }
    )*};
}
assign_ops!(AddAssign add_assign +, SubAssign sub_assign -, MulAssign mul_assign *, DivAssign div_assign /);

impl<const L: usize> Scalar for Jet<L> {
    #[inline(always)]
    fn re(self) -> f64 {
        self.re
    }
    #[inline]
    fn sin(self) -> Self {
        let (s, c) = self.re.sin_cos();
        self.chain(s, c)
    }
    #[inline]
    fn cos(self) -> Self {
        let (s, c) = self.re.sin_cos();
        self.chain(c, -s)
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.re.sin_cos();
        (self.chain(s, c), self.chain(c, -s))
    }
    #[inline]
    fn tan(self) -> Self {
        let t = self.re.tan();
        self.chain(t, 1.0 + t * t)
    }
    #[inline]
    fn asin(self) -> Self {
        self.chain(self.re.asin(), 1.0 / (1.0 - self.re * self.re).sqrt())
    }
    #[inline]
    fn acos(self) -> Self {
        self.chain(self.re.acos(), -1.0 / (1.0 - self.re * self.re).sqrt())
    }
    #[inline]
    fn atan(self) -> Self {
        self.chain(self.re.atan(), 1.0 / (1.0 + self.re * self.re))
    }
    #[inline]
    fn atan2(self, o: Self) -> Self {
        // d atan2(y, x) = (x dy - y dx) / (x² + y²)
        let r2 = self.re * self.re + o.re * o.re;
        let mut du = [0.0; L];
        for i in 0..L {
            du[i] = (o.re * self.du[i] - self.re * o.du[i]) / r2;
        }
        Self {
            re: self.re.atan2(o.re),
            du,
        }
    }
    #[inline]
    fn sinh(self) -> Self {
        self.chain(self.re.sinh(), self.re.cosh())
    }
    #[inline]
    fn cosh(self) -> Self {
        self.chain(self.re.cosh(), self.re.sinh())
    }
    #[inline]
    fn tanh(self) -> Self {
        let t = self.re.tanh();
        self.chain(t, 1.0 - t * t)
    }
    #[inline]
    fn asinh(self) -> Self {
        self.chain(self.re.asinh(), 1.0 / (self.re * self.re + 1.0).sqrt())
    }
    #[inline]
    fn exp(self) -> Self {
        let e = self.re.exp();
        self.chain(e, e)
    }
    #[inline]
    fn ln(self) -> Self {
        self.chain(self.re.ln(), 1.0 / self.re)
    }
    #[inline]
    fn log10(self) -> Self {
        self.chain(self.re.log10(), 1.0 / (self.re * std::f64::consts::LN_10))
    }
    #[inline]
    fn sqrt(self) -> Self {
        let s = self.re.sqrt();
        self.chain(s, 0.5 / s)
    }
    #[inline]
    fn cbrt(self) -> Self {
        let c = self.re.cbrt();
        self.chain(c, 1.0 / (3.0 * c * c))
    }
    #[inline]
    fn abs(self) -> Self {
        let s = if self.re > 0.0 {
            1.0
        } else if self.re < 0.0 {
            -1.0
        } else {
            0.0
        };
        self.chain(self.re.abs(), s)
    }
    #[inline]
    fn powi(self, n: i32) -> Self {
        match n {
            0 => Self::from(1.0),
            1 => self,
            2 => self.chain(self.re * self.re, 2.0 * self.re),
            _ => {
                let p = self.re.powi(n - 1);
                self.chain(p * self.re, f64::from(n) * p)
            }
        }
    }
    #[inline]
    fn powf(self, p: f64) -> Self {
        if p == 0.0 {
            return Self::from(1.0);
        }
        let v = self.re.powf(p - 1.0);
        self.chain(v * self.re, p * v)
    }
    #[inline]
    fn powd(self, p: Self) -> Self {
        // d x^p = p x^(p-1) dx + x^p ln x dp
        let v = self.re.powf(p.re);
        let dx = if self.re == 0.0 {
            0.0
        } else {
            p.re * v / self.re
        };
        let dp = if v == 0.0 { 0.0 } else { v * self.re.ln() };
        let mut du = [0.0; L];
        for i in 0..L {
            du[i] = dx * self.du[i] + dp * p.du[i];
        }
        Self { re: v, du }
    }
}

#[cfg(test)]
mod tests {
    //! `Jet` against num-dual's `Dual64` (an independent implementation) on every function.
    use super::*;
    use num_dual::{Dual64, DualNum};

    fn num_traits_abs(d: Dual64) -> Dual64 {
        if d.re < 0.0 { -d } else { d }
    }

    fn j(x: f64, d0: f64, d1: f64) -> Jet<2> {
        Jet::new(x, [d0, d1])
    }

    fn agree(name: &str, ours: Jet<2>, oracle: Dual64, lane: usize) {
        let tol = 1e-12 * (1.0 + oracle.re.abs() + oracle.eps.abs());
        assert!(
            (ours.re - oracle.re).abs() <= tol,
            "{name} value: {ours:?} vs {oracle}"
        );
        assert!(
            (ours.du[lane] - oracle.eps).abs() <= tol,
            "{name} derivative: {ours:?} vs {oracle}"
        );
    }

    #[test]
    fn unary_functions_match_num_dual() {
        for &x in &[0.3, -0.45, 0.9, 1.7, -2.2] {
            let a = j(x, 1.0, 0.0);
            let d = Dual64::new(x, 1.0);
            agree("sin", a.sin(), d.sin(), 0);
            agree("cos", a.cos(), d.cos(), 0);
            agree("tan", a.tan(), d.tan(), 0);
            agree("atan", a.atan(), d.atan(), 0);
            agree("sinh", a.sinh(), d.sinh(), 0);
            agree("cosh", a.cosh(), d.cosh(), 0);
            agree("tanh", a.tanh(), d.tanh(), 0);
            agree("asinh", a.asinh(), d.asinh(), 0);
            agree("exp", a.exp(), d.exp(), 0);
            agree("cbrt", a.cbrt(), d.cbrt(), 0);
            agree("abs", a.abs(), num_traits_abs(d), 0);
            agree("neg", -a, -d, 0);
            agree("recip", a.recip(), d.recip(), 0);
            for n in [-3, 0, 1, 2, 5] {
                agree("powi", a.powi(n), d.powi(n), 0);
            }
            agree("x*3", a * 3.0, d * 3.0, 0);
            agree("x/3", a / 3.0, d / 3.0, 0);
            agree("x+3", a + 3.0, d + 3.0, 0);
            agree("x-3", a - 3.0, d - 3.0, 0);
            if x.abs() < 1.0 {
                agree("asin", a.asin(), d.asin(), 0);
                agree("acos", a.acos(), d.acos(), 0);
            }
            if x > 0.0 {
                agree("ln", a.ln(), d.ln(), 0);
                agree("log10", a.log10(), d.log10(), 0);
                agree("sqrt", a.sqrt(), d.sqrt(), 0);
                agree("powf", a.powf(2.7), d.powf(2.7), 0);
                agree("powf", a.powf(-0.3), d.powf(-0.3), 0);
            }
        }
    }

    #[test]
    fn binary_operations_match_num_dual() {
        for &(x, y) in &[(0.3, 1.2), (-0.7, 0.4), (2.5, -1.5)] {
            // Seed x in lane 0 and y in lane 1; compare each partial derivative.
            let a = j(x, 1.0, 0.0);
            let b = j(y, 0.0, 1.0);
            let (dx, cy) = (Dual64::new(x, 1.0), Dual64::from(y));
            let (cx, dy) = (Dual64::from(x), Dual64::new(y, 1.0));
            agree("+", a + b, dx + cy, 0);
            agree("+", a + b, cx + dy, 1);
            agree("-", a - b, dx - cy, 0);
            agree("-", a - b, cx - dy, 1);
            agree("*", a * b, dx * cy, 0);
            agree("*", a * b, cx * dy, 1);
            agree("/", a / b, dx / cy, 0);
            agree("/", a / b, cx / dy, 1);
            agree("atan2", a.atan2(b), dx.atan2(cy), 0);
            agree("atan2", a.atan2(b), cx.atan2(dy), 1);
            if x > 0.0 {
                agree("powd", a.powd(b), dx.powd(cy), 0);
                agree("powd", a.powd(b), cx.powd(dy), 1);
            }
        }
    }
}
