//! The ground under a lumped-mass cable (docs/model.md §4.4), the seabed model of the
//! mooring-line codes: a normal spring with critical damping (a 20 Hz contact mode of each
//! node) and regularised Coulomb friction in the ground's plane, split along and across
//! the cable as MoorDyn v2 splits its seabed friction: below the transition speed `v_c`
//! the friction rises linearly with the sliding speed (`μ F_n v / v_c`), above it is
//! `μ F_n` against the sliding, so that a resting cable holds still (to creep at `v_c`
//! per unit of the force ratio) instead of sliding on a frictionless ground.

use tetherlyap_numerics::Scalar;

/// Stiffness of the ground under a node per unit node mass (1/s²): a 20 Hz contact mode.
pub(crate) const GROUND_RATE: f64 =
    (2.0 * std::f64::consts::PI * 20.0) * (2.0 * std::f64::consts::PI * 20.0);

/// Coulomb friction of the ground on a cable lying on it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundFriction {
    /// Friction coefficient across the cable `μ_T` (–).
    pub transverse: f64,
    /// Friction coefficient along the cable `μ_A` (–).
    pub axial: f64,
    /// Transition speed `v_c` below which the friction is a linear ramp (m/s).
    pub speed: f64,
}

impl GroundFriction {
    /// A frictionless ground (the nodes slide freely; the ground only pushes).
    pub const NONE: Self = Self {
        transverse: 0.0,
        axial: 0.0,
        speed: 0.01,
    };

    /// A jacketed cable on grass: `μ` = 0.35 both ways, `v_c` = 1 cm/s.
    pub const GRASS: Self = Self {
        transverse: 0.35,
        axial: 0.35,
        speed: 0.01,
    };

    /// A jacketed cable on concrete: `μ` = 0.6 both ways, `v_c` = 1 cm/s.
    pub const CONCRETE: Self = Self {
        transverse: 0.6,
        axial: 0.6,
        speed: 0.01,
    };

    /// The scenario's default: frictionless ([`Self::NONE`]), as before friction was
    /// modelled. Friction is opt-in: it does not make the flight's λ1 converge in N (the
    /// pick-up does not; docs/model.md §4.4).
    pub const DEFAULT: Self = Self::NONE;

    /// Whether the ground pulls anything sideways.
    pub fn is_none(&self) -> bool {
        self.transverse == 0.0 && self.axial == 0.0
    }

    /// The friction force (N, horizontal in E: `[x, y]`) on a node pressed down with
    /// `normal` (N) sliding at `v` (m/s, horizontal) with the cable's horizontal tangent
    /// `q` (unit, or zero where the cable stands vertical: then `μ_T` every way).
    #[inline]
    pub fn force<T: Scalar>(&self, normal: T, v: [T; 2], q: [T; 2]) -> [T; 2] {
        let along = v[0] * q[0] + v[1] * q[1];
        let va = [q[0] * along, q[1] * along];
        let vt = [v[0] - va[0], v[1] - va[1]];
        let part = |w: [T; 2], mu: f64| -> [T; 2] {
            if mu == 0.0 {
                return [T::from(0.0); 2];
            }
            let s2 = w[0] * w[0] + w[1] * w[1];
            let limit = normal * mu;
            if s2.re() < self.speed * self.speed {
                // The ramp: μ F_n w / v_c.
                let k = limit / self.speed;
                [-(w[0] * k), -(w[1] * k)]
            } else {
                let s = s2.sqrt();
                [-(w[0] / s * limit), -(w[1] / s * limit)]
            }
        };
        let (a, t) = (part(va, self.axial), part(vt, self.transverse));
        [a[0] + t[0], a[1] + t[1]]
    }

    /// The friction's fastest rate per unit node mass (1/s): the ramp's slope
    /// `μ g / v_c` for a node resting under its own weight.
    pub fn rate(&self, gravity: f64) -> f64 {
        self.transverse.max(self.axial) * gravity / self.speed
    }
}

/// Depth (m) over which the ground's damping fades in below `z = 0`.
pub(crate) const GROUND_RAMP: f64 = 5e-4;

/// The ground's upward push (N) on a node `depth` (m) below `z = 0` moving up at `vz`
/// (m/s): the spring `k depth` and the damper `−c vz`, the damper faded in over the first
/// [`GROUND_RAMP`] of depth, the sum never pulling. So the force is continuous in the
/// state (a damper switched on at `z = 0` would jump there, and an implicit step could
/// then find no solution as a node lifts off); a resting node (`vz = 0`) feels the
/// spring alone.
#[inline]
pub(crate) fn ground_reaction<T: Scalar>(depth: T, vz: T, k: f64, c: f64) -> T {
    let fade = if depth.re() < GROUND_RAMP {
        depth / GROUND_RAMP
    } else {
        T::from(1.0)
    };
    let f = depth * k - vz * c * fade;
    if f.re() > 0.0 { f } else { T::from(0.0) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ground_reaction_is_continuous_and_never_pulls() {
        let (k, c) = (1.0e3, 50.0);
        // Continuous at the surface whatever the velocity, and in depth across the ramp.
        for vz in [-2.0, 0.0, 2.0] {
            assert_eq!(ground_reaction(0.0, vz, k, c), 0.0);
            let below = ground_reaction(1e-12, vz, k, c);
            assert!(below.abs() < 1e-6, "{below}");
            let (a, b) = (
                ground_reaction(GROUND_RAMP * (1.0 - 1e-9), vz, k, c),
                ground_reaction(GROUND_RAMP * (1.0 + 1e-9), vz, k, c),
            );
            assert!((a - b).abs() < 1e-6, "{a} vs {b}");
        }
        // Full spring-damper deeper down; at rest the spring alone.
        assert_eq!(ground_reaction(0.01, -1.0, k, c), 0.01 * k + c);
        assert_eq!(ground_reaction(0.01, 0.0, k, c), 0.01 * k);
        // Rising fast out of the ground: the damper would pull, the ground does not.
        assert_eq!(ground_reaction(0.01, 5.0, k, c), 0.0);
    }

    #[test]
    fn the_friction_ramps_to_coulomb_and_splits_along_and_across() {
        let f = GroundFriction {
            transverse: 0.8,
            axial: 0.4,
            speed: 0.01,
        };
        let q = [1.0, 0.0];
        // Sliding fast along the cable: μ_A F_n against it; across: μ_T F_n.
        assert_eq!(f.force(10.0, [2.0, 0.0], q), [-4.0, 0.0]);
        assert_eq!(f.force(10.0, [0.0, -3.0], q), [0.0, 8.0]);
        // Below v_c a linear ramp, continuous at v_c.
        let slow = f.force(10.0, [0.005, 0.0], q);
        assert!((slow[0] + 2.0).abs() < 1e-12);
        let (a, b) = (
            f.force(10.0, [0.01 * (1.0 - 1e-9), 0.0], q),
            f.force(10.0, [0.01 * (1.0 + 1e-9), 0.0], q),
        );
        assert!((a[0] - b[0]).abs() < 1e-6);
        // At rest nothing; each part at most its μ F_n, so the whole at most
        // √(μ_A² + μ_T²) F_n (the parts are independent, as in MoorDyn), whatever the
        // direction.
        assert_eq!(f.force(10.0, [0.0, 0.0], q), [0.0, 0.0]);
        for k in 0..16 {
            let ang = k as f64 * 0.4;
            let v = [3.0 * ang.cos(), 3.0 * ang.sin()];
            let g = f.force(10.0, v, q);
            assert!(g[0].hypot(g[1]) <= 4.0f64.hypot(8.0) + 1e-12);
            // Friction opposes the sliding.
            assert!(g[0] * v[0] + g[1] * v[1] < 0.0);
        }
        assert!(GroundFriction::NONE.is_none());
        assert_eq!(GroundFriction::NONE.force(10.0, [1.0, 1.0], q), [0.0, 0.0]);
    }
}
