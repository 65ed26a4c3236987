//! ArduPilot SITL's tether (`libraries/SITL/SIM_Tether.cpp`), for comparing our flights
//! with SITL's and its logs' `TETH` records: a straight line from the winch at the origin
//! to the drone at `r` (length `ℓ = |r|`, direction `û = r/ℓ`), pulling the drone towards
//! the winch with
//! ```text
//! F = −û [λ ℓ + (ℓ > L ? k (ℓ − L) + c ℓ̇ : 0)]        ℓ̇ = û · v
//! ```
//! the weight of the straight line's length `λ ℓ` (N) acting *along the line*, not down
//! (SITL's simplification), and a spring `k` (N/m) with a damper `c` (N·s/m) once the line
//! is longer than its length `L` (m). SITL's parameters map as `SIM_TETH_DENSITY` =
//! `tether.density × tether.section_area` (kg/m; the weight uses `environment.gravity`),
//! `SIM_TETH_LINELEN` = `tether.length`, `SIM_TETH_SPGCNST` = `tether.spring_constant`,
//! `SIM_TETH_DMPCNST` = `tether.damping_constant`, with SITL's defaults (100 N/m, 10 N·s/m).
//!
//! The one difference: SITL takes the stretch rate as a backward difference over its
//! update step, and keeps the last taut step's stretch while the line is slack (so the
//! first taut step after a slack spell sees a jump); we take the exact rate `û · v`, so
//! that the load is a function of the state. As in SITL, the damper may push while the
//! line shortens fast (`c ℓ̇ < −k (ℓ − L)`), and a stuck tether (`SIM_TETH_STUCK`) is not
//! modelled. At the winch (`ℓ = 0`) the weight term is `−λ r`, smooth.

use super::TetherLoad;
use tetherlyap_numerics::Scalar;

/// SITL's straight-line tether.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StraightLine {
    /// Weight per metre of line `λ` (N/m).
    pub lambda: f64,
    /// The line's length `L` beyond which the spring acts (m).
    pub length: f64,
    /// Spring constant `k` beyond the length (N/m).
    pub spring: f64,
    /// Damping constant `c` on the stretch rate (N·s/m).
    pub damping: f64,
}

/// SITL's default spring constant `SIM_TETH_SPGCNST` (N/m).
pub const SITL_SPRING: f64 = 100.0;

/// SITL's default damping constant `SIM_TETH_DMPCNST` (N·s/m).
pub const SITL_DAMPING: f64 = 10.0;

impl StraightLine {
    /// The load on the drone at `pos` (E, m) moving at `vel` (E, m/s).
    #[inline]
    pub fn load<T: Scalar>(&self, pos: [T; 3], vel: [T; 3]) -> TetherLoad<T> {
        let l2 = pos[0] * pos[0] + pos[1] * pos[1] + pos[2] * pos[2];
        let mut force = pos.map(|p| -(p * self.lambda));
        let length = if l2.re() > 0.0 {
            l2.sqrt()
        } else {
            T::from(0.0)
        };
        if length.re() > self.length {
            let u = pos.map(|p| p / length);
            let rate = u[0] * vel[0] + u[1] * vel[1] + u[2] * vel[2];
            let pull = (length - self.length) * self.spring + rate * self.damping;
            for k in 0..3 {
                force[k] -= u[k] * pull;
            }
        }
        let h2 = force[0] * force[0] + force[1] * force[1];
        let t2 = h2 + force[2] * force[2];
        let root = |x: T| if x.re() > 0.0 { x.sqrt() } else { T::from(0.0) };
        TetherLoad {
            force,
            tension: root(t2),
            horizontal: root(h2),
            length,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The forces SITL's `update_tether_force` gives, written out for three states: slack
    /// (the line's weight along it), taut and lengthening, taut and shortening fast (the
    /// damper pushes).
    #[test]
    fn sitls_forces_at_three_states() {
        let c = StraightLine {
            lambda: 0.0167 * 9.80665,
            length: 100.0,
            spring: SITL_SPRING,
            damping: SITL_DAMPING,
        };
        // Slack: 50 m up and 30 m out, ℓ = 58.31 m.
        let l = c.load([30.0, 0.0, 50.0], [1.0, 0.0, 0.0]);
        let len = (30.0f64 * 30.0 + 50.0 * 50.0).sqrt();
        let w = 0.0167 * 9.80665 * len;
        assert!((l.tension - w).abs() < 1e-12 * w);
        assert!((l.force[0] + w * 30.0 / len).abs() < 1e-12);
        assert!((l.length - len).abs() < 1e-12);
        // Taut: 100.5 m straight up, rising at 0.2 m/s: 100 × 0.5 + 10 × 0.2 = 52 N more.
        let l = c.load([0.0, 0.0, 100.5], [0.0, 0.0, 0.2]);
        let want = 0.0167 * 9.80665 * 100.5 + 52.0;
        assert!((l.force[2] + want).abs() < 1e-9, "{l:?}");
        // Shortening at 10 m/s: 50 − 100 = −50 N; the damper pushes (as in SITL).
        let l = c.load([0.0, 0.0, 100.5], [0.0, 0.0, -10.0]);
        let want = 0.0167 * 9.80665 * 100.5 - 50.0;
        assert!((l.force[2] + want).abs() < 1e-9, "{l:?}");
        // At the winch: nothing, and no NaN.
        let l = c.load([0.0; 3], [0.0; 3]);
        assert_eq!(l.force, [0.0; 3]);
        assert_eq!(l.tension, 0.0);
    }
}
