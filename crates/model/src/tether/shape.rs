//! The cable's shape, for pictures: from the winch at the origin to the drone. A
//! quasi-static cable hangs as the catenary of its horizontal tension `H` (N) and weight
//! `λ` (N/m) that leaves the drone at the slope `V/H` of the load there (elastic stretch,
//! a fraction of a percent, is not drawn); where that curve would dip below the ground the
//! cable lies on it. A lumped-mass cable is its nodes; SITL's straight line is straight.

use super::{Tether, TetherLoad};

impl Tether {
    /// Weight per unit length `λ` (N/m); `None` without a cable.
    pub fn weight_per_length(&self) -> Option<f64> {
        match self {
            Tether::None => None,
            Tether::PaperCatenary(c) => Some(c.lambda),
            Tether::ConstantTension(c) => Some(c.lambda),
            Tether::FixedLength(c) => Some(c.lambda),
            Tether::LumpedMass(c) => Some(c.lambda),
            Tether::StraightLine(c) => Some(c.lambda),
        }
    }

    /// Points along the cable (E, m) from the winch to the drone at `drone`, for the load
    /// `load` there and, for a lumped-mass cable, its node states `states` (positions
    /// first); `n` points for a quasi-static cable. Empty without a cable.
    pub fn shape(
        &self,
        drone: [f64; 3],
        load: &TetherLoad<f64>,
        states: &[f64],
        n: usize,
    ) -> Vec<[f64; 3]> {
        let Some(lambda) = self.weight_per_length() else {
            return Vec::new();
        };
        if let Tether::LumpedMass(c) = self {
            let mut pts = vec![[0.0; 3]];
            pts.extend((0..c.nodes).map(|i| [states[3 * i], states[3 * i + 1], states[3 * i + 2]]));
            pts.push(drone);
            return pts;
        }
        if let Tether::StraightLine(_) = self {
            let n = n.max(2);
            return (0..n)
                .map(|i| drone.map(|p| p * i as f64 / (n - 1) as f64))
                .collect();
        }
        catenary_points(drone, load.horizontal, -load.force[2], lambda, n.max(2))
    }
}

/// The catenary from the drone at `drone` with horizontal tension `h` (N) and vertical
/// pull `v` (N, downward on the drone positive) back to the winch, `n` points from the
/// winch; clamped to the ground (`z ≥ 0`).
fn catenary_points(drone: [f64; 3], h: f64, v: f64, lambda: f64, n: usize) -> Vec<[f64; 3]> {
    let d = drone[0].hypot(drone[1]);
    let (ex, ey) = if d > 0.0 {
        (drone[0] / d, drone[1] / d)
    } else {
        (1.0, 0.0)
    };
    let at = |rho: f64, z: f64| [ex * rho, ey * rho, z.max(0.0)];
    if !(h > 1e-9 && h.is_finite() && v.is_finite() && lambda > 0.0) || d == 0.0 {
        if v > 0.0 && v.is_finite() {
            // No horizontal tension: the cable hangs straight down from the drone, the rest
            // lies slack on the ground.
            let half = n / 2;
            return (0..n)
                .map(|i| {
                    if i < half {
                        at(d * i as f64 / half as f64, 0.0)
                    } else {
                        let f = (i - half) as f64 / (n - 1 - half).max(1) as f64;
                        at(d, f * drone[2])
                    }
                })
                .collect();
        }
        // No cable load at all: straight from the winch.
        return (0..n)
            .map(|i| {
                let f = i as f64 / (n - 1) as f64;
                at(f * d, f * drone[2])
            })
            .collect();
    }
    let a = h / lambda;
    // The vertex lies where the slope is zero: sinh((d − ρ_v)/a) = V/H at the drone.
    let rho_v = d - a * (v / h).asinh();
    let cosh = |u: f64| u.clamp(-700.0, 700.0).cosh();
    let z = |rho: f64| drone[2] + a * (cosh((rho - rho_v) / a) - cosh((d - rho_v) / a));
    // A free catenary passes through the winch; otherwise the cable lies on the ground from
    // the winch to its touchdown at the vertex.
    let free = z(0.0).abs() <= 1e-3 * drone[2].abs().max(d) + 1e-2;
    (0..n)
        .map(|i| {
            let rho = d * i as f64 / (n - 1) as f64;
            let height = if free || rho >= rho_v { z(rho) } else { 0.0 };
            at(rho, height.min(drone[2].max(0.0)))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::super::{FixedLength, PaperCatenary};
    use super::*;

    #[test]
    fn the_shape_joins_winch_and_drone_and_hangs_as_the_catenary() {
        let lambda = 0.14;
        let drone = [30.0, 40.0, 80.0];
        for t in [
            Tether::PaperCatenary(PaperCatenary::new(lambda)),
            Tether::FixedLength(FixedLength::new(lambda, 110.0, 2e5)),
        ] {
            let load = t.load(drone).unwrap();
            let pts = t.shape(drone, &load, &[], 41);
            let (first, last) = (pts[0], pts[40]);
            // At the winch, to the cable's elastic stretch (not drawn): 1e-4 of the chord.
            let chord = (drone[0] * drone[0] + drone[1] * drone[1] + drone[2] * drone[2]).sqrt();
            assert!(
                first.iter().all(|c| c.abs() < 1e-4 * chord),
                "{}: {first:?}",
                t.name()
            );
            for k in 0..3 {
                assert!((last[k] - drone[k]).abs() < 1e-6, "{}: {last:?}", t.name());
            }
            // Sag: below the straight chord between the ends.
            let mid = pts[20];
            assert!(mid[2] < 0.5 * drone[2], "{}: {mid:?}", t.name());
            // The paper's catenary has its vertex at the winch: zero slope there.
            if matches!(t, Tether::PaperCatenary(_)) {
                assert!(pts[1][2] < 0.05 * drone[2], "{pts:?}");
            }
        }
        assert!(
            Tether::None
                .shape(drone, &TetherLoad::slack(0.0), &[], 10)
                .is_empty()
        );
        // Low and far, with ground contact: part of the cable lies on the ground, and no
        // point rises above the drone.
        let t = Tether::FixedLength(FixedLength::new(lambda, 120.0, 2e5).with_ground(true));
        let low = [100.0, 0.0, 8.0];
        let pts = t.shape(low, &t.load(low).unwrap(), &[], 41);
        assert!(
            pts.iter().all(|p| p[2] >= 0.0 && p[2] <= 8.0 + 1e-9),
            "{pts:?}"
        );
        assert!(pts[5][2] == 0.0, "{pts:?}");
    }
}
