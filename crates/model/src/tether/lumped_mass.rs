//! A dynamic tether: `N` point masses joined by `N + 1` spring-dampers from the winch (fixed
//! at the origin) to the drone, with gravity, aerodynamic drag and ground contact on the
//! nodes. It adds `6N` states (node positions and velocities in E) after the vehicle's.
//!
//! Segment `j` joins node `j − 1` to node `j` (node 0 the winch, node `N + 1` the drone),
//! rest length `l_s = L0/(N + 1)`; its tension is `EA (ℓ − l_s)/l_s + c ℓ̇` when stretched
//! and zero when slack (a cable does not push). Each node carries `ρ s L0/(N + 1)`; drag is
//! `½ ρ_a C_d D l_s |v_rel| v_rel` (isotropic, `C_d = 1.2`, `D` the cable diameter); below
//! `z = 0` a node meets a ground spring-damper. Its static equilibrium (solved by shooting
//! on the drone-end tension) converges to the elastic catenary as `N` grows.

use super::{FixedLength, TetherLoad};
use tetherlyap_numerics::Scalar;

/// Drag coefficient of a cylinder in cross-flow.
const CABLE_CD: f64 = 1.2;

/// Lumped-mass tether.
#[derive(Debug, Clone)]
pub struct LumpedMass {
    /// Weight per unstretched metre `λ` (N/m).
    pub lambda: f64,
    /// Unstretched length `L0` (m).
    pub length: f64,
    /// Axial stiffness `EA` (N).
    pub stiffness: f64,
    /// Number of nodes `N`.
    pub nodes: usize,
    /// Damping ratio of one segment's axial mode.
    pub damping_ratio: f64,
    /// Gravitational acceleration (m/s²).
    pub gravity: f64,
    /// Air density (kg/m³).
    pub air_density: f64,
    /// Cable diameter (m).
    pub diameter: f64,
}

impl LumpedMass {
    /// Rest length of a segment (m).
    pub fn segment(&self) -> f64 {
        self.length / (self.nodes + 1) as f64
    }

    /// Mass of a node (kg).
    pub fn node_mass(&self) -> f64 {
        self.lambda / self.gravity * self.segment()
    }

    fn spring(&self) -> f64 {
        self.stiffness / self.segment()
    }

    fn damper(&self) -> f64 {
        2.0 * self.damping_ratio * (self.spring() * self.node_mass()).sqrt()
    }

    /// Number of states added.
    pub fn states(&self) -> usize {
        6 * self.nodes
    }

    /// Tension vector of a segment from `a` to `b` (pulling `a` towards `b`), with the
    /// relative velocity `vb − va` for the damping.
    #[inline]
    fn segment_force<T: Scalar>(
        &self,
        a: [T; 3],
        b: [T; 3],
        va: [T; 3],
        vb: [T; 3],
    ) -> ([T; 3], T) {
        let ls = self.segment();
        let dp = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let l = (dp[0] * dp[0] + dp[1] * dp[1] + dp[2] * dp[2] + 1e-18).sqrt();
        if l.re() <= ls {
            let z = T::from(0.0);
            return ([z; 3], z);
        }
        let e = [dp[0] / l, dp[1] / l, dp[2] / l];
        let rate = (vb[0] - va[0]) * e[0] + (vb[1] - va[1]) * e[1] + (vb[2] - va[2]) * e[2];
        let t = (l - ls) * self.spring() + rate * self.damper();
        let t = if t.re() > 0.0 { t } else { T::from(0.0) };
        ([e[0] * t, e[1] * t, e[2] * t], t)
    }

    /// Node derivatives into `dn` (positions then velocities, 6N values) from the node
    /// states `nodes` and the drone's position and velocity in E; returns the load on the
    /// drone.
    pub fn dynamics<T: Scalar>(
        &self,
        drone: [T; 3],
        drone_vel: [T; 3],
        nodes: &[T],
        wind: [f64; 3],
        dn: &mut [T],
    ) -> TetherLoad<T> {
        let n = self.nodes;
        let z = T::from(0.0);
        let pos = |i: usize| -> [T; 3] {
            if i == 0 {
                [z; 3]
            } else if i == n + 1 {
                drone
            } else {
                [
                    nodes[3 * (i - 1)],
                    nodes[3 * (i - 1) + 1],
                    nodes[3 * (i - 1) + 2],
                ]
            }
        };
        let vel = |i: usize| -> [T; 3] {
            if i == 0 {
                [z; 3]
            } else if i == n + 1 {
                drone_vel
            } else {
                let o = 3 * n + 3 * (i - 1);
                [nodes[o], nodes[o + 1], nodes[o + 2]]
            }
        };
        let m = self.node_mass();
        let drag = 0.5 * self.air_density * CABLE_CD * self.diameter * self.segment();
        let k_ground = m * (2.0 * std::f64::consts::PI * 20.0).powi(2);
        let c_ground = 2.0 * (k_ground * m).sqrt();
        // Segment 1 (winch → node 1) pulls node 1 back.
        let (mut below, _) = self.segment_force(pos(0), pos(1), vel(0), vel(1));
        let mut last_t = z;
        for i in 1..=n {
            let (above, t) = self.segment_force(pos(i), pos(i + 1), vel(i), vel(i + 1));
            let v = vel(i);
            let p = pos(i);
            let rel = [v[0] - wind[0], v[1] - wind[1], v[2] - wind[2]];
            let speed = (rel[0] * rel[0] + rel[1] * rel[1] + rel[2] * rel[2] + 1e-18).sqrt();
            let o = 3 * (i - 1);
            for k in 0..3 {
                let mut f = above[k] - below[k] - rel[k] * speed * drag;
                if k == 2 {
                    f -= T::from(m * self.gravity);
                    if p[2].re() < 0.0 {
                        f += -p[2] * k_ground - v[2] * c_ground;
                    }
                }
                dn[o + k] = v[k];
                dn[3 * n + o + k] = f / m;
            }
            below = above;
            last_t = t;
        }
        if n == 0 {
            let (f, t) = self.segment_force(pos(0), pos(1), vel(0), vel(1));
            below = f;
            last_t = t;
        }
        // `below` is now the top segment's pull on the last node, towards the drone: the
        // drone feels the opposite, plus the weight of the half segment next to it (the
        // consistent lumping: each end carries half a segment; the winch's is irrelevant).
        let horizontal = (below[0] * below[0] + below[1] * below[1] + 1e-30).sqrt();
        TetherLoad {
            force: [-below[0], -below[1], -below[2] - 0.5 * m * self.gravity],
            tension: last_t,
            horizontal,
            length: T::from(self.length),
        }
    }

    /// Static node positions for the drone at `drone` (E, m), by shooting on the
    /// drone-end tension from the elastic-catenary solution; `None` if it does not
    /// converge (then a slack layout is used by the caller).
    pub fn static_nodes(&self, drone: [f64; 3]) -> Option<(Vec<[f64; 3]>, [f64; 2])> {
        let d = (drone[0] * drone[0] + drone[1] * drone[1]).sqrt();
        let h = drone[2];
        if h <= 0.0 || d + h <= 0.0 {
            return None;
        }
        let eh = if d > 0.0 {
            [drone[0] / d, drone[1] / d]
        } else {
            [1.0, 0.0]
        };
        let cat = FixedLength::new(self.lambda, self.length, self.stiffness);
        let l = cat.load([drone[0], drone[1], drone[2]]);
        let mut hv = [l.horizontal, -l.force[2]];
        if !(hv[0].is_finite() && hv[1].is_finite()) {
            return None;
        }
        let w = self.node_mass() * self.gravity;
        let ls = self.segment();
        let n = self.nodes;
        // March from the drone down to the winch; return the winch's miss (horizontal, vertical).
        let shoot = |hv: [f64; 2], out: Option<&mut Vec<[f64; 3]>>| -> [f64; 2] {
            let (mut r, mut zc) = (d, h);
            let mut pts = Vec::with_capacity(n);
            let mut v = hv[1];
            for j in (1..=n + 1).rev() {
                let t = (hv[0] * hv[0] + v * v).sqrt().max(1e-300);
                let len = ls * (1.0 + t / self.stiffness);
                r -= len * hv[0] / t;
                zc -= len * v / t;
                if j > 1 {
                    pts.push([r * eh[0], r * eh[1], zc]);
                }
                v -= w;
            }
            if let Some(o) = out {
                pts.reverse();
                *o = pts;
            }
            [r, zc]
        };
        let size = |m: [f64; 2]| m[0].abs() + m[1].abs();
        for _ in 0..100 {
            let miss = shoot(hv, None);
            if miss[0].abs() + miss[1].abs() < 1e-10 * (self.length + 1.0) {
                let mut pts = Vec::new();
                shoot(hv, Some(&mut pts));
                // The drone also carries the half segment next to it (see `dynamics`).
                return Some((pts, [hv[0], hv[1] + 0.5 * w]));
            }
            let eps = [1e-7 * hv[0].abs().max(1e-6), 1e-7 * hv[1].abs().max(1e-6)];
            let a = shoot([hv[0] + eps[0], hv[1]], None);
            let b = shoot([hv[0], hv[1] + eps[1]], None);
            let j = [
                [(a[0] - miss[0]) / eps[0], (b[0] - miss[0]) / eps[1]],
                [(a[1] - miss[1]) / eps[0], (b[1] - miss[1]) / eps[1]],
            ];
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            if det == 0.0 || !det.is_finite() {
                return None;
            }
            let dh = (j[1][1] * miss[0] - j[0][1] * miss[1]) / det;
            let dv = (-j[1][0] * miss[0] + j[0][0] * miss[1]) / det;
            // Damped step: H stays positive (at least halved) and the miss falls.
            let mut step = 1.0;
            loop {
                let cand = [(hv[0] - step * dh).max(0.5 * hv[0]), hv[1] - step * dv];
                if size(shoot(cand, None)) < size(miss) {
                    hv = cand;
                    break;
                }
                step *= 0.5;
                if step < 1e-10 {
                    return None;
                }
            }
        }
        None
    }

    /// The static load at the drone (f64 only; used for trim and reporting).
    pub fn static_load<T: Scalar>(&self, pos: [T; 3]) -> TetherLoad<T> {
        let drone = [pos[0].re(), pos[1].re(), pos[2].re()];
        match self.static_nodes(drone) {
            Some((_, hv)) => {
                let d = (drone[0] * drone[0] + drone[1] * drone[1]).sqrt();
                let (ex, ey) = if d > 0.0 {
                    (drone[0] / d, drone[1] / d)
                } else {
                    (0.0, 0.0)
                };
                TetherLoad {
                    force: [T::from(-hv[0] * ex), T::from(-hv[0] * ey), T::from(-hv[1])],
                    tension: T::from(hv[0].hypot(hv[1])),
                    horizontal: T::from(hv[0]),
                    length: T::from(self.length),
                }
            }
            None => TetherLoad::slack(self.length),
        }
    }

    /// Initial node states (positions, then zero velocities) for the drone at `drone`:
    /// the static equilibrium, or, if there is none (drone on the ground), the nodes
    /// evenly along the straight line from the winch, slack.
    pub fn initial_nodes(&self, drone: [f64; 3]) -> Vec<f64> {
        let n = self.nodes;
        let pts = match self.static_nodes(drone) {
            Some((p, _)) => p,
            None => (1..=n)
                .map(|i| {
                    let f = i as f64 / (n + 1) as f64;
                    [drone[0] * f, drone[1] * f, (drone[2] * f).max(0.0)]
                })
                .collect(),
        };
        let mut x: Vec<f64> = pts.iter().flatten().copied().collect();
        x.extend(std::iter::repeat_n(0.0, 3 * n));
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tether(n: usize) -> LumpedMass {
        LumpedMass {
            lambda: 0.14,
            length: 120.0,
            stiffness: 2e4,
            nodes: n,
            damping_ratio: 0.3,
            gravity: 9.81,
            air_density: 1.225,
            diameter: 3e-3,
        }
    }

    #[test]
    fn static_equilibrium_converges_to_the_elastic_catenary() {
        let drone = [40.0, 30.0, 90.0];
        let cat = FixedLength::new(0.14, 120.0, 2e4).load(drone);
        let (h_ref, v_ref) = (cat.horizontal, -cat.force[2]);
        let mut errors = Vec::new();
        for n in [4, 8, 16, 32, 64] {
            let (_, hv) = tether(n).static_nodes(drone).expect("static solution");
            let err = ((hv[0] - h_ref).powi(2) + (hv[1] - v_ref).powi(2)).sqrt();
            eprintln!("N = {n:3}: drone-end tension error {err:.3e} N");
            errors.push(err);
        }
        // The error falls with N (like 1/N², each doubling dividing it by about 4), to
        // well under 0.1 %.
        assert!(errors.windows(2).all(|w| w[1] < 0.35 * w[0]), "{errors:?}");
        assert!(*errors.last().unwrap() < 1e-3 * v_ref.max(h_ref));
    }

    #[test]
    fn static_nodes_are_an_equilibrium_of_the_dynamics() {
        // A cable short enough not to dip below the winch (the ground would push it).
        let lm = LumpedMass {
            length: 100.0,
            ..tether(10)
        };
        let drone = [20.0, -10.0, 95.0];
        assert!(lm.static_nodes(drone).is_some(), "static solution");
        let x = lm.initial_nodes(drone);
        let mut dn = vec![0.0; lm.states()];
        let load = lm.dynamics(drone, [0.0; 3], &x, [0.0; 3], &mut dn);
        let acc = dn[30..].iter().map(|a| a.abs()).fold(0.0, f64::max);
        assert!(acc < 1e-6, "residual acceleration {acc} m/s²");
        let (_, hv) = lm.static_nodes(drone).unwrap();
        assert!((load.horizontal - hv[0]).abs() < 1e-6 * hv[0]);
        assert!((-load.force[2] - hv[1]).abs() < 1e-6 * hv[1].abs());
        // Moving the drone off the static point makes the nodes accelerate.
        lm.dynamics([22.0, -10.0, 95.0], [0.0; 3], &x, [0.0; 3], &mut dn);
        assert!(dn[30..].iter().any(|a| a.abs() > 1e-2));
    }
}
