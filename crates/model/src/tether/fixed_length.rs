//! A fixed paid-out length: the elastic catenary (Irvine, *Cable Structures*, 1981)
//! through the winch `(0, 0)` and the drone `(d, h)`, of unstretched length `L0`, weight
//! `λ` per unstretched metre and axial stiffness `EA`. Slack, it is the inextensible
//! catenary of that length (to `T/EA`); taut, the line stretches elastically.
//!
//! With `H` the horizontal tension and `V` the vertical component at the drone,
//! ```text
//! d = H L0/EA + (H/λ) [asinh(V/H) − asinh((V − λL0)/H)]
//! h = (V L0 − λ L0²/2)/EA + (H/λ) [√(1 + (V/H)²) − √(1 + ((V − λL0)/H)²)]
//! ```
//! solved by Newton in `(H, V)` from the inextensible solution (cold) or the previous one
//! (warm). The horizontal distance is regularised as `√(x² + y² + ε²)`, `ε = 1e-6 L0`, so
//! that the load is smooth over the winch and its stiffness there is the limit `H/d`.
//! Contact of the cable with the ground is not modelled.

use super::{TetherError, TetherLoad};
use std::cell::Cell;
use tetherlyap_numerics::Scalar;

/// Elastic catenary of fixed unstretched length.
#[derive(Debug, Clone)]
pub struct FixedLength {
    /// Weight per unstretched metre `λ` (N/m).
    pub lambda: f64,
    /// Unstretched paid-out length `L0` (m).
    pub length: f64,
    /// Axial stiffness `EA` (N).
    pub stiffness: f64,
    warm: Cell<Option<(f64, f64)>>,
    error: Cell<Option<TetherError>>,
}

/// Residuals and their Jacobian in `(H, V)` at `(d, h)`.
struct Eval {
    r: [f64; 2],
    j: [[f64; 2]; 2],
}

impl FixedLength {
    /// A cable of weight `lambda` (N/m), length `length` (m) and stiffness `stiffness` (N).
    pub fn new(lambda: f64, length: f64, stiffness: f64) -> Self {
        Self {
            lambda,
            length,
            stiffness,
            warm: Cell::new(None),
            error: Cell::new(None),
        }
    }

    /// The first failure since the last call, cleared.
    pub fn take_error(&self) -> Option<TetherError> {
        self.error.take()
    }

    /// The residuals in any scalar type (used once in dual numbers at the root), written
    /// without cancellation: with `δ = a1 − a0 = λL0/H`, `√(1+a1²) − √(1+a0²) =
    /// δ (a1 + a0)/(q1 + q0)` and, for `a1 a0 > 0`, `asinh a1 − asinh a0 =
    /// asinh(δ (a1 + a0)/(a1 q0 + a0 q1))`.
    fn residual<T: Scalar>(&self, h_t: T, v: T, d: T, h: T) -> [T; 2] {
        let (lam, l0, ea) = (self.lambda, self.length, self.stiffness);
        let a1 = v / h_t;
        let a0 = (v - lam * l0) / h_t;
        let (q1, q0) = ((a1 * a1 + 1.0).sqrt(), (a0 * a0 + 1.0).sqrt());
        let delta = T::from(lam * l0) / h_t;
        let s = if a1.re() * a0.re() > 0.0 {
            (delta * (a1 + a0) / (a1 * q0 + a0 * q1)).asinh()
        } else {
            a1.asinh() - a0.asinh()
        };
        let r1 = h_t * (l0 / ea) + h_t / lam * s - d;
        let r2 = (v * l0 - lam * l0 * l0 * 0.5) / ea + (a1 + a0) / (q1 + q0) * l0 - h;
        [r1, r2]
    }

    fn eval(&self, hh: f64, v: f64, d: f64, h: f64) -> Eval {
        let (lam, l0, ea) = (self.lambda, self.length, self.stiffness);
        let r = self.residual(hh, v, d, h);
        let a1 = v / hh;
        let a0 = (v - lam * l0) / hh;
        let (q1, q0) = ((1.0 + a1 * a1).sqrt(), (1.0 + a0 * a0).sqrt());
        let delta = lam * l0 / hh;
        let (s, cross) = if a1 * a0 > 0.0 {
            let c = delta * (a1 + a0) / (a1 * q0 + a0 * q1); // a1 q0 − a0 q1
            (c.asinh(), c)
        } else {
            (a1.asinh() - a0.asinh(), a1 * q0 - a0 * q1)
        };
        let p = cross / (q0 * q1); // a1/q1 − a0/q0
        let off = -(l0 / hh) * (a1 + a0) / ((q1 + q0) * q0 * q1); // (1/q1 − 1/q0)/λ
        let j = [[l0 / ea + (s - p) / lam, off], [off, l0 / ea + p / lam]];
        Eval { r, j }
    }

    /// A cold start: the inextensible catenary of length `L0` (or a straight stretched
    /// line when the chord is longer than `L0`).
    fn cold_start(&self, d: f64, h: f64) -> (f64, f64) {
        let (lam, l0, ea) = (self.lambda, self.length, self.stiffness);
        let chord = (d * d + h * h).sqrt();
        if chord >= l0 * 0.999 {
            let t = (ea * (chord / l0 - 1.0)).max(lam * l0);
            return (t * d / chord, t * h / chord + 0.5 * lam * l0);
        }
        // Inextensible: √(L0² − h²) = 2a sinh(d / 2a); solve for a (monotone in a).
        let target = (l0 * l0 - h * h).sqrt();
        let mut a = d / 2.0;
        for _ in 0..100 {
            let x = d / (2.0 * a);
            let f = 2.0 * a * x.sinh() - target;
            let df = 2.0 * x.sinh() - 2.0 * x * x.cosh();
            let next = a - f / df;
            let next = if next <= 0.0 { 0.5 * a } else { next };
            if (next - a).abs() < 1e-14 * a {
                a = next;
                break;
            }
            a = next;
        }
        let mu = d / (2.0 * a);
        let m = (h / (2.0 * a * mu.sinh())).asinh();
        (lam * a, lam * a * (mu + m).sinh())
    }

    fn solve(&self, d: f64, h: f64) -> Option<(f64, f64)> {
        let (mut hh, mut v) = self.warm.get().unwrap_or_else(|| self.cold_start(d, h));
        for iter in 0..80 {
            let e = self.eval(hh, v, d, h);
            let norm = e.r[0].abs() + e.r[1].abs();
            if !norm.is_finite() {
                if iter == 0 {
                    let (a, b) = self.cold_start(d, h);
                    hh = a;
                    v = b;
                    continue;
                }
                return None;
            }
            if norm < 1e-12 * (d + h + self.length) {
                self.warm.set(Some((hh, v)));
                return Some((hh, v));
            }
            let det = e.j[0][0] * e.j[1][1] - e.j[0][1] * e.j[1][0];
            let dh = (e.j[1][1] * e.r[0] - e.j[0][1] * e.r[1]) / det;
            let dv = (-e.j[1][0] * e.r[0] + e.j[0][0] * e.r[1]) / det;
            // Damped step: keep H positive and the residual falling.
            let mut step = 1.0;
            loop {
                let (nh, nv) = (hh - step * dh, v - step * dv);
                if nh > 0.0 {
                    let ne = self.eval(nh, nv, d, h);
                    let nn = ne.r[0].abs() + ne.r[1].abs();
                    if nn.is_finite() && (nn < norm || step < 1e-6) {
                        hh = nh;
                        v = nv;
                        break;
                    }
                }
                step *= 0.5;
                if step < 1e-9 {
                    return None;
                }
            }
        }
        None
    }

    /// The load at drone position `pos` (E, m).
    pub fn load<T: Scalar>(&self, pos: [T; 3]) -> TetherLoad<T> {
        let h = pos[2];
        let eps = 1e-6 * self.length;
        let d = (pos[0] * pos[0] + pos[1] * pos[1] + eps * eps).sqrt();
        let Some((hs, vs)) = self.solve(d.re(), h.re()) else {
            if self.error.get().is_none() {
                self.error.set(Some(TetherError::NoConvergence {
                    model: "fixed-length",
                    d: d.re(),
                    h: h.re(),
                }));
            }
            let n = T::from(f64::NAN);
            return TetherLoad {
                force: [n; 3],
                tension: n,
                horizontal: n,
                length: n,
            };
        };
        // One Newton step in T at the root: exact first derivatives of (H, V)(d, h).
        let e = self.eval(hs, vs, d.re(), h.re());
        let r = self.residual(T::from(hs), T::from(vs), d, h);
        let det = e.j[0][0] * e.j[1][1] - e.j[0][1] * e.j[1][0];
        let hz = T::from(hs) - (r[0] * e.j[1][1] - r[1] * e.j[0][1]) / det;
        let v = T::from(vs) - (r[1] * e.j[0][0] - r[0] * e.j[1][0]) / det;
        TetherLoad {
            force: [-(pos[0] / d) * hz, -(pos[1] / d) * hz, -v],
            tension: (hz * hz + v * v).sqrt(),
            horizontal: hz,
            length: T::from(self.length),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inextensible_limit_matches_the_catenary_of_given_length() {
        let lam = 0.15;
        for &(a, r0, d) in &[
            (40.0, -10.0, 30.0),
            (20.0, 5.0, 25.0),
            (200.0, -150.0, 10.0),
        ] {
            let z = |r: f64| a * (((r - r0) / a).cosh() - (r0 / a).cosh());
            let h = z(d);
            let length = a * (((d - r0) / a).sinh() - (-r0 / a).sinh());
            let c = FixedLength::new(lam, length, 1e12);
            let l = c.load([d, 0.0, h]);
            assert!(
                (l.horizontal - lam * a).abs() < 1e-5 * lam * a,
                "{a}: {l:?}"
            );
            let v = lam * a * ((d - r0) / a).sinh();
            assert!((-l.force[2] - v).abs() < 1e-5 * v.max(1.0), "{a}: {l:?}");
        }
    }

    #[test]
    fn symmetric_span_between_equal_heights() {
        // Ends at the same height: L0 = 2a sinh(d/2a), H = λa, each end carries λL0/2.
        let (lam, a, d) = (0.2, 30.0, 40.0);
        let l0 = 2.0 * a * (d / (2.0 * a)).sinh();
        let l = FixedLength::new(lam, l0, 1e12).load([0.0, d, 0.0]);
        assert!((l.horizontal - lam * a).abs() < 1e-6 * lam * a, "{l:?}");
        assert!(
            (-l.force[2] - lam * l0 / 2.0).abs() < 1e-6 * lam * l0,
            "{l:?}"
        );
    }

    #[test]
    fn taut_weightless_line_is_a_spring() {
        // λ → 0 (1e-7 N/m: the sag correction is below 1e-9): a spring of stiffness EA/L0.
        let c = FixedLength::new(1e-7, 100.0, 2e4);
        let (d, h) = (60.0, 80.3); // chord 100.24 m: stretched by 0.24 m
        let l = c.load([d, 0.0, h]);
        let chord = (d * d + h * h).sqrt();
        let t = 2e4 * (chord - 100.0) / 100.0;
        assert!((l.tension - t).abs() < 1e-6 * t, "{l:?} vs {t}");
        assert!((l.horizontal - t * d / chord).abs() < 1e-6 * t);
    }

    #[test]
    fn smooth_over_the_winch() {
        let c = FixedLength::new(0.14, 120.0, 2e5);
        let above = c.load([0.0, 0.0, 100.0]);
        let near = c.load([1e-3, 0.0, 100.0]);
        assert!(above.force[0].abs() < 1e-12);
        assert!((near.force[2] - above.force[2]).abs() < 1e-6);
        assert!(near.force[0] < 0.0);
    }
}
