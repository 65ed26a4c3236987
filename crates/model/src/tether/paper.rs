//! The paper's catenary (eq. 17–20, docs/model.md §4): the cable leaves the winch horizontally
//! (vertex at the winch), `z = D cosh(r/D) − D`; the drone at `(d, h)` fixes `D`.
//!
//! With `u = d/D`, the drone's position gives `h/d = (cosh u − 1)/u`, solved for `u` by
//! Newton on `ln(cosh u − 1) − ln u = ln(h/d)`. Then `T0 = λ d/u` (horizontal tension),
//! `V = λ d sinh(u)/u` (vertical pull), `T = T0 + λ h` (eq. 20), `l = V/λ`, and the force
//! on the drone `−T0 e_h − V e_z`, written as `(−λx/u, −λy/u, −V)` so that the limit above
//! the winch (`u → ∞`, horizontal stiffness → 0 like `1/ln(1/d)`) is never `0/0`.
//!
//! Near the ground the vertex-at-winch rule demands `T0 = λ d²/(2h) → ∞` as `h → 0` at
//! any `d > 0`. With ground contact we read the paper's winch as one that reels in slack
//! only while its horizontal pull does not exceed the weight of the hanging cable:
//! `T0 ≤ λh`, i.e. `D ≤ h`, which holds while `h/d ≥ 1/acosh 2 ≈ 0.759` (the drone seen
//! at least 37° above the ground from the winch; the cable meets it at 60° or steeper).
//! Below that the winch pays out: the cable lies on the ground from the winch and rises
//! from a touchdown point as the catenary of parameter `a = h` (vertex on the ground),
//! so `T0 = λh`, `V = √3 λh`, `T = 2λh`, paid-out length `d − h acosh 2 + √3 h`. Both
//! branches agree on the boundary, and the load goes to zero on the ground, where no
//! cable hangs.

use super::catenary::{coth, ln_sinh};
use super::{TetherLoad, horizontal};
use tetherlyap_numerics::Scalar;

/// The paper's catenary tether.
#[derive(Debug, Clone)]
pub struct PaperCatenary {
    /// Weight per unit length `λ = ρ s g` (N/m).
    pub lambda: f64,
    /// Whether the cable can lie on the ground (z = 0): the low-elevation branch above.
    pub ground: bool,
}

/// `1/acosh 2`: below `h/d` of this the paper's winch pays out (with ground contact).
const LOW_ELEVATION: f64 = 0.759_325_717_500_207;

/// Below this ratio `d/h` the cable is taken as hanging straight down (`u > 40`).
const VERTICAL: f64 = 1e-16;

impl PaperCatenary {
    /// A cable of weight `lambda` per metre (N/m).
    pub fn new(lambda: f64) -> Self {
        Self {
            lambda,
            ground: false,
        }
    }

    /// The same cable with the ground-contact branch below 37° elevation.
    pub fn with_ground(mut self, ground: bool) -> Self {
        self.ground = ground;
        self
    }

    /// `u = d/D` for `h/d = ratio`, by Newton (monotone: converges from any start above
    /// the root, and the start is put there). A pure function of the ratio: no warm start.
    fn solve_u(ln_ratio: f64) -> f64 {
        let phi = |u: f64| std::f64::consts::LN_2 + 2.0 * ln_sinh(0.5 * u) - u.ln() - ln_ratio;
        let dphi = |u: f64| coth(0.5 * u) - 1.0 / u;
        let guess = if ln_ratio < -1.0 {
            2.0 * ln_ratio.exp() // h/d small: (cosh u − 1)/u ≈ u/2
        } else {
            (2.0 * ln_ratio.exp()).ln().max(1.0) + 2.0
        };
        let mut u = guess;
        for _ in 0..60 {
            let step = phi(u) / dphi(u);
            let next = if u - step <= 0.0 { 0.5 * u } else { u - step };
            let done = (next - u).abs() <= 1e-15 * u;
            u = next;
            if done {
                break;
            }
        }
        u
    }

    /// The load at drone position `pos` (E, m).
    #[inline]
    pub fn load<T: Scalar>(&self, pos: [T; 3]) -> TetherLoad<T> {
        let lam = self.lambda;
        let h = pos[2];
        if h.re() <= 0.0 {
            return TetherLoad::slack(horizontal(pos).re());
        }
        let d = horizontal(pos);
        if self.ground && h.re() < LOW_ELEVATION * d.re() {
            // The winch pays out: vertex on the ground, a = h (see the module docs).
            let t0 = h * lam;
            let v = t0 * 3f64.sqrt();
            let c = 1.0 / LOW_ELEVATION; // acosh 2
            return TetherLoad {
                force: [-(pos[0] / d) * t0, -(pos[1] / d) * t0, -v],
                tension: t0 * 2.0,
                horizontal: t0,
                length: d - h * c + h * 3f64.sqrt(),
            };
        }
        if d.re() <= VERTICAL * h.re() {
            // Straight down: T0 = 0, V = λh, and the horizontal stiffness vanishes.
            let v = h * lam;
            let z = T::from(0.0);
            return TetherLoad {
                force: [z, z, -v],
                tension: v,
                horizontal: z,
                length: h,
            };
        }
        let ln_ratio = h.re().ln() - d.re().ln();
        let us = Self::solve_u(ln_ratio);
        // One Newton step in T at the root: exact first derivatives of u(d, h).
        let c = std::f64::consts::LN_2 + 2.0 * ln_sinh(0.5 * us) - us.ln();
        let u = T::from(us) - (d.ln() - h.ln() + c) / (coth(0.5 * us) - 1.0 / us);
        let t0 = d / u * lam;
        let v = if us > 700.0 {
            h * lam
        } else {
            d * u.sinh() / u * lam
        };
        TetherLoad {
            force: [-(pos[0] / u) * lam, -(pos[1] / u) * lam, -v],
            tension: t0 + h * lam,
            horizontal: t0,
            length: v / lam,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_form_catenary_through_the_drone() {
        // Pick D and d; h follows from the curve; the solve must return that D.
        let lam = 0.15;
        let c = PaperCatenary::new(lam);
        for &(dd, d) in &[(5.0, 3.0), (20.0, 40.0), (2.0, 0.1), (50.0, 1.0)] {
            let h = dd * ((d / dd).cosh() - 1.0);
            let l = c.load([d * 0.6, d * 0.8, h]);
            let t0 = lam * dd;
            assert!((l.horizontal - t0).abs() < 1e-9 * t0, "{dd} {d}: {l:?}");
            assert!((l.force[2] + t0 * (d / dd).sinh()).abs() < 1e-9 * t0.max(1.0));
            assert!((l.tension - (t0 + lam * h)).abs() < 1e-9 * l.tension);
            assert!((l.length - dd * (d / dd).sinh()).abs() < 1e-9 * l.length);
            // The horizontal force points back to the winch.
            assert!((l.force[0] / l.force[1] - 0.75).abs() < 1e-12);
        }
    }

    #[test]
    fn vertical_hang_is_the_limit() {
        let c = PaperCatenary::new(0.2);
        let top = c.load([0.0, 0.0, 100.0]);
        assert_eq!(top.force, [0.0, 0.0, -20.0]);
        assert_eq!(top.tension, 20.0);
        // Approaching the vertical, the load tends to the vertical hang continuously.
        let near = c.load([1e-9, 0.0, 100.0]);
        assert!((near.force[2] + 20.0).abs() < 1e-6);
        assert!(near.force[0].abs() < 1e-9);
        assert!((near.length - 100.0).abs() < 1e-6);
    }
}
