//! A winch that holds a constant tension `T_d` at the drone (the paper's Fig. 12 sweeps
//! "cable tension"): the catenary through the winch `(0, 0)` and the drone `(d, h)` whose
//! tension at the drone is `T_d`.
//!
//! With catenary parameter `a = H/λ` (H the horizontal tension) and `μ = d/(2a)`, the
//! curve through both ends has `sinh m = h / (2a sinh μ)` and the tension at the upper end
//! `T = λ a cosh(μ + m)`. Newton on `a cosh(μ + m(a)) = T_d/λ` from the straight-line
//! guess finds the taut branch. Then `H = λa`, `V = λ a sinh(μ + m)`, length
//! `l = √(h² + (2a sinh μ)²)`. Near the vertical (`d → 0`) the exact small-angle limit
//! `H = λ d / ln(T_d / (T_d − λh))` is used, so the horizontal stiffness stays finite.
//!
//! With ground contact (the winch at ground level), a cable whose free catenary would dip
//! below the ground lies on it instead (the mooring line on the seabed, friction
//! neglected): the hanging part is a catenary whose vertex is where it leaves the ground,
//! so `T_d = H + λh`, i.e. `a = T_d/λ − h`, and it spans `r_g = a acosh(1 + h/a)`
//! horizontally. When `d ≥ r_g` the cable touches down `d − r_g` from the winch:
//! `H = λa`, `V = λ √(h² + 2ah)`, paid-out length `d − r_g + V/λ`; the grounded part
//! carries `H` to the winch and no weight to the drone. At `d = r_g` both solutions have
//! their vertex at the winch, where they join with a continuous first derivative.

use super::{TetherError, TetherLoad, horizontal};
use tetherlyap_numerics::Scalar;

/// Constant-tension winch.
#[derive(Debug, Clone)]
pub struct ConstantTension {
    /// Weight per unit length `λ` (N/m).
    pub lambda: f64,
    /// Tension held at the drone `T_d` (N).
    pub tension: f64,
    /// Whether the cable can lie on the ground (z = 0) instead of dipping below it.
    pub ground: bool,
}

/// Below `d/h` of this the small-angle (near-vertical) solution is used.
const NEAR_VERTICAL: f64 = 1e-6;

impl ConstantTension {
    /// A cable of weight `lambda` (N/m) held at tension `tension` (N) at the drone.
    pub fn new(lambda: f64, tension: f64) -> Self {
        Self {
            lambda,
            tension,
            ground: false,
        }
    }

    /// The same winch with the cable lying on the ground where it would dip below it.
    pub fn with_ground(mut self, ground: bool) -> Self {
        self.ground = ground;
        self
    }

    /// `s(a) − s_target` and its derivative in `a`, for the taut-branch solve.
    fn residual(a: f64, d: f64, h: f64, s: f64) -> (f64, f64) {
        let mu = d / (2.0 * a);
        let sh = mu.sinh();
        let q = h / (2.0 * a * sh);
        let m = q.asinh();
        let f = a * (mu + m).cosh() - s;
        // Derivatives: dμ/da = −μ/a; dq/da = −q/a − q coth(μ) dμ/da; dm/da = dq/da / √(1+q²).
        let dmu = -mu / a;
        let dq = -q / a - q * (mu.cosh() / sh) * dmu;
        let dm = dq / (1.0 + q * q).sqrt();
        let df = (mu + m).cosh() + a * (mu + m).sinh() * (dmu + dm);
        (f, df)
    }

    /// The catenary parameter `a` (m) of the taut branch, from the straight-line guess
    /// (a pure function of `(d, h, s)`: no warm start).
    fn solve_a(d: f64, h: f64, s: f64) -> Option<f64> {
        let chord = (d * d + h * h).sqrt();
        let straight = s * d / chord; // the tension's horizontal share along the chord
        let mut a = straight;
        for _ in 0..100 {
            let (f, df) = Self::residual(a, d, h, s);
            if !f.is_finite() || !df.is_finite() || df == 0.0 {
                a = 0.5 * (a + straight);
                continue;
            }
            let mut next = a - f / df;
            if next <= 0.0 || next > 2.0 * straight + 1e-12 {
                next = 0.5 * (a + straight.min(next.max(0.5 * a)));
            }
            if (next - a).abs() <= 1e-14 * a {
                return Some(next);
            }
            a = next;
        }
        let (f, _) = Self::residual(a, d, h, s);
        (f.abs() < 1e-9 * s).then_some(a)
    }

    /// The load at drone position `pos` (E, m), or why the cable cannot reach it.
    #[inline]
    pub fn load<T: Scalar>(&self, pos: [T; 3]) -> Result<TetherLoad<T>, TetherError> {
        let lam = self.lambda;
        let mut h = pos[2];
        if h.re() <= 0.0 {
            if !self.ground {
                return Ok(TetherLoad::slack(horizontal(pos).re()));
            }
            // On the ground (or an integrator stage just below it): the cable lies flat.
            h = T::from(0.0);
        }
        let s = self.tension / lam;
        if s <= h.re() {
            return Err(TetherError::TensionTooLow {
                tension: self.tension,
                h: h.re(),
                weight: lam * h.re(),
            });
        }
        let dre = horizontal(pos).re();
        if self.ground
            && let Some(load) = self.grounded(pos, h, s, dre)
        {
            return Ok(load);
        }
        if dre <= NEAR_VERTICAL * h.re() {
            // Small-angle limit: H = λ d / ln(s / (s − h)), written as H e_h = λ (x, y) / ln(…).
            let k = (T::from(s) / (-h + s)).ln();
            let hx = pos[0] * lam / k;
            let hy = pos[1] * lam / k;
            let v = T::from(self.tension);
            return Ok(TetherLoad {
                force: [-hx, -hy, -v],
                tension: v,
                horizontal: (hx * hx + hy * hy).sqrt(),
                length: h,
            });
        }
        let a_star = Self::solve_a(dre, h.re(), s).ok_or(TetherError::NoConvergence {
            model: "constant-tension",
            d: dre,
            h: h.re(),
        })?;
        let d = horizontal(pos);
        // One Newton step in T at the root carries the derivatives of a(d, h).
        let f_t = |a: T| {
            let mu = d / (a * 2.0);
            let m = (h / (a * 2.0 * mu.sinh())).asinh();
            (a * (mu + m).cosh() - s, mu, m)
        };
        let (_, df) = Self::residual(a_star, dre, h.re(), s);
        let (f, _, _) = f_t(T::from(a_star));
        let a = T::from(a_star) - f / df;
        let (_, mu, m) = f_t(a);
        let hz = a * lam;
        let v = a * (mu + m).sinh() * lam;
        let span = a * 2.0 * mu.sinh();
        Ok(TetherLoad {
            force: [-(pos[0] / d) * hz, -(pos[1] / d) * hz, -v],
            tension: (hz * hz + v * v).sqrt(),
            horizontal: hz,
            length: (h * h + span * span).sqrt(),
        })
    }
}

impl ConstantTension {
    /// The cable partly on the ground, if the drone at horizontal distance `dre` (m) and
    /// height `h` (m) is far enough out for it (`d ≥ r_g`); `s = T_d/λ` (m).
    #[inline]
    fn grounded<T: Scalar>(&self, pos: [T; 3], h: T, s: f64, dre: f64) -> Option<TetherLoad<T>> {
        let lam = self.lambda;
        if dre == 0.0 {
            if h.re() > 0.0 {
                return None;
            }
            // Resting on the winch itself: the cable pulls straight down.
            let z = T::from(0.0);
            let t = T::from(self.tension);
            return Some(TetherLoad {
                force: [z, z, -t],
                tension: t,
                horizontal: z,
                length: z,
            });
        }
        // r_g = a acosh(1 + h/a), written as a asinh(√(x (2 + x))), x = h/a, for accuracy.
        let (hr, ar) = (h.re(), s - h.re());
        let x = hr / ar;
        let r_g = ar * (x * (2.0 + x)).sqrt().asinh();
        if dre < r_g {
            return None;
        }
        let d = horizontal(pos);
        let a = -h + s;
        let hz = a * lam;
        let v = if hr > 0.0 {
            (h * (h + a * 2.0)).sqrt() * lam
        } else {
            T::from(0.0)
        };
        Some(TetherLoad {
            force: [-(pos[0] / d) * hz, -(pos[1] / d) * hz, -v],
            tension: hz + h * lam,
            horizontal: hz,
            length: d - r_g + v / lam,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn catenary_with_given_end_tension() {
        // Build a catenary with known parameters, read off the drone-end tension, and
        // check that the solve recovers the curve.
        let lam = 0.3;
        for &(a, r0, d) in &[(40.0, -10.0, 30.0), (100.0, -50.0, 20.0), (15.0, 2.0, 25.0)] {
            let z = |r: f64| a * (((r - r0) / a).cosh() - (r0 / a).cosh());
            let h = z(d);
            let td = lam * a * ((d - r0) / a).cosh();
            let c = ConstantTension::new(lam, td);
            let l = c.load([0.0, d, h]).unwrap();
            assert!(
                (l.horizontal - lam * a).abs() < 1e-7 * lam * a,
                "{a} {r0}: {l:?}"
            );
            let v = lam * a * ((d - r0) / a).sinh();
            assert!((l.force[2] + v).abs() < 1e-7 * td);
            assert!((l.tension - td).abs() < 1e-9 * td);
            let arc = a * (((d - r0) / a).sinh() - (-r0 / a).sinh());
            assert!((l.length - arc).abs() < 1e-7 * arc);
        }
    }

    #[test]
    fn near_vertical_limit_is_continuous() {
        let c = ConstantTension::new(0.2, 50.0);
        let h = 100.0;
        let k = (50.0f64 / (50.0 - 20.0)).ln();
        for d in [1e-4, 1e-3, 1e-2] {
            let l = c.load([d, 0.0, h]).unwrap();
            let expect = 0.2 * d / k;
            assert!(
                (l.horizontal - expect).abs() < 1e-3 * expect,
                "d = {d}: {l:?}"
            );
        }
        let l = c.load([1e-8, 0.0, h]).unwrap();
        assert!((l.horizontal - 0.2e-8 / k).abs() < 1e-12);
        assert!(matches!(
            ConstantTension::new(0.2, 10.0).load([1.0, 0.0, h]),
            Err(TetherError::TensionTooLow { .. })
        ));
    }
}
