//! A dynamic tether: `N` point masses joined by `N + 1` spring-dampers from the winch (fixed
//! at the origin) to the drone, with gravity, aerodynamic drag and ground contact on the
//! nodes. It adds `6N` states (node positions and velocities in E) after the vehicle's.
//!
//! Segment `j` joins node `j − 1` to node `j` (node 0 the winch, node `N + 1` the drone),
//! rest length `l_s = L0/(N + 1)`; its tension is `k δ + clamp(c ℓ̇, −k δ, 100 k δ)` when
//! stretched by `δ = ℓ − l_s` (`k = EA/l_s`: never a push, and the damper's pull at most
//! a hundred times the spring's, so the tension is continuous where a segment turns taut,
//! as an implicit step needs), and zero when slack (a cable does not push). Each node carries `ρ s L0/(N + 1)`. Drag
//! acts at the nodes on the air-relative velocity `v_rel = v − w` (wind included), split
//! along the node's tangent `q` (the mean of its two segments' directions, as MoorDyn
//! does) into a normal part `−½ ρ_a C_dn D l_s |v_n| v_n` on the projected area and a
//! tangential part `−½ ρ_a C_dt π D l_s |v_t| v_t` on the wetted area (`D` the cable
//! diameter; `C_dn = 1.2`, `C_dt = 0.008` by default); below `z = 0` a node meets the
//! ground (with ground contact): a critically damped spring and regularised Coulomb
//! friction, the seabed of the mooring-line codes ([`super::ground_contact`]). The
//! drone carries the top segment's pull and the weight of the half segment next to it;
//! the reported tension at the drone is the magnitude of that force. Its static
//! equilibrium (Newton on the node forces, ground springs included, from the elastic
//! catenary with ground contact) converges to the elastic catenary like `1/N²`.

use super::ground_contact::{GROUND_RATE, GroundFriction, ground_reaction};
use super::pay_out::{DrumSums, PaidOut, Rest};
use super::{FixedLength, TetherError, TetherLoad};
use tetherlyap_numerics::Scalar;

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
    /// Drag coefficient normal to the cable, on the projected area `D l_s`.
    pub cd_normal: f64,
    /// Drag coefficient along the cable, on the wetted area `π D l_s`.
    pub cd_tangential: f64,
    /// Whether the axial damper also acts in a slack segment, where the segment may then
    /// push (MoorDyn's convention); otherwise a slack segment carries no force and a
    /// segment's force (spring plus damper) never pushes.
    pub slack_damping: bool,
    /// Gravitational acceleration (m/s²).
    pub gravity: f64,
    /// Air density (kg/m³).
    pub air_density: f64,
    /// Cable diameter (m).
    pub diameter: f64,
    /// Whether nodes meet the ground (z = 0).
    pub ground: bool,
    /// The ground's friction on nodes lying on it.
    pub friction: GroundFriction,
}

/// The largest `h |λ|` at which SDIRK2's Newton iteration has been seen to hold across a
/// cable's slack-taut switching: Case 1 with N = 80 at 2 ms (7.2) and N = 200 at 1 ms (8.9)
/// run, N = 200 at 2 ms (17.8) fails at 18.5 s. Beyond it a scenario gets a note advising
/// a step.
pub const SDIRK2_STEP_SCALE: f64 = 10.0;

/// The largest strain a cable may keep below under its own weight relative to its
/// length, `λ L / EA` (so `EA ≤ λ L × 10⁹`): below it the stretch is a difference of
/// positions that double precision resolves to too few digits.
pub const MIN_WEIGHT_STRAIN: f64 = 1e-9;

impl LumpedMass {
    /// The tests' reference cable of `nodes` nodes: 120 m of 3 mm line weighing 0.14 N/m
    /// (EA = 20 kN), axial damping ratio 0.3, drag coefficients 1.2 normal and 0.008
    /// along the cable, g = 9.81 m/s², ρ = 1.225 kg/m³, on the ground (z = 0). Defined
    /// once: a test that needs another cable changes the fields it needs.
    pub fn reference(nodes: usize) -> Self {
        Self {
            lambda: 0.14,
            length: 120.0,
            stiffness: 2e4,
            nodes,
            damping_ratio: 0.3,
            cd_normal: 1.2,
            cd_tangential: 0.008,
            slack_damping: false,
            gravity: 9.81,
            air_density: 1.225,
            diameter: 3e-3,
            ground: true,
            friction: GroundFriction::NONE,
        }
    }

    /// The eigenvalues (1/s, `(re, im)`) of the cable's fastest axial mode with every
    /// segment taut: the chain's highest mode, Laplacian eigenvalue
    /// `μ = 4 sin²(Nπ/(2(N + 1)))`, with `m λ² + c μ λ + k μ = 0` for the segment spring
    /// `k`, damper `c` and node mass `m` (slack segments, the ground's 20 Hz and the drag
    /// are slower).
    pub fn fastest_mode(&self) -> [(f64, f64); 2] {
        let n = self.nodes as f64;
        let mu = 4.0 * (n * std::f64::consts::PI / (2.0 * (n + 1.0))).sin().powi(2);
        let (k, m, c) = (self.spring(), self.node_mass(), self.damper());
        let (b, q) = (c * mu / (2.0 * m), k * mu / m);
        let d = b * b - q;
        if d >= 0.0 {
            [(-b + d.sqrt(), 0.0), (-b - d.sqrt(), 0.0)]
        } else {
            [(-b, (-d).sqrt()), (-b, -(-d).sqrt())]
        }
    }

    /// The largest step (s) at which classical RK4 is stable for [`Self::fastest_mode`]:
    /// `|R(hλ)| ≤ 1` for `R(z) = 1 + z + z²/2 + z³/6 + z⁴/24`.
    pub fn rk4_step_limit(&self) -> f64 {
        let modes = self.fastest_mode();
        let stable = |h: f64| {
            modes.iter().all(|&(re, im)| {
                let (zr, zi) = (h * re, h * im);
                // 1 + z(1 + z/2(1 + z/3(1 + z/4))) by Horner, in complex arithmetic.
                let (mut pr, mut pi) = (1.0, 0.0);
                for j in [4.0, 3.0, 2.0, 1.0] {
                    let (tr, ti) = (zr * pr - zi * pi, zr * pi + zi * pr);
                    (pr, pi) = (1.0 + tr / j, ti / j);
                }
                pr * pr + pi * pi <= 1.0 + 1e-12
            })
        };
        let speed = modes.iter().map(|(r, i)| r.hypot(*i)).fold(0.0, f64::max);
        // RK4's region reaches at most |z| ≈ 2.9 along any ray: bracket, then bisect.
        let (mut lo, mut hi) = (0.0, 3.5 / speed);
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            if stable(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    }

    /// `|λ|` of the fastest axial mode (1/s): the inverse of the cable's fastest time scale.
    pub fn fastest_rate(&self) -> f64 {
        self.fastest_mode()
            .iter()
            .map(|(r, i)| r.hypot(*i))
            .fold(0.0, f64::max)
    }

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

    /// The rest state with `length` (m) paid out at the rate `rate` (m/s); `paid_out`: a
    /// winch drives it (the drum's pull is gathered).
    pub fn rest_at<T: Scalar>(&self, length: T, rate: T, paid_out: bool) -> Rest<T> {
        let n1 = (self.nodes + 1) as f64;
        let segment = length / n1;
        let per_node = self.lambda / self.gravity;
        Rest {
            length,
            segment,
            segment_rate: rate / n1,
            spring: T::from(self.stiffness) / segment,
            mass: segment * per_node,
            mass_rate: rate * (per_node / n1),
            paid_out,
        }
    }

    /// The rest state of the configured cable: `L0` paid out, standing still.
    fn rest<T: Scalar>(&self) -> Rest<T> {
        self.rest_at(T::from(self.length), T::from(0.0), false)
    }

    /// A segment from `a` to `b` (pulling `a` towards `b`), with the relative velocity
    /// `vb − va` for the damping: its force vector, tension, spring part and damper part.
    #[inline]
    fn segment_force<T: Scalar>(
        &self,
        rest: &Rest<T>,
        a: [T; 3],
        b: [T; 3],
        va: [T; 3],
        vb: [T; 3],
    ) -> Segment<T> {
        let ls = rest.segment;
        let dp = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let l = (dp[0] * dp[0] + dp[1] * dp[1] + dp[2] * dp[2] + 1e-18).sqrt();
        let z = T::from(0.0);
        let taut = l.re() > ls.re();
        if !taut && !self.slack_damping {
            return Segment {
                force: [z; 3],
                tension: z,
                elastic: z,
                damping: z,
            };
        }
        let e = [dp[0] / l, dp[1] / l, dp[2] / l];
        // The stretch rate: the length's rate less the rest length's.
        let rate = (vb[0] - va[0]) * e[0] + (vb[1] - va[1]) * e[1] + (vb[2] - va[2]) * e[2]
            - rest.segment_rate;
        let elastic = if taut { (l - ls) * rest.spring } else { z };
        let damping = rate * self.damper();
        let damping = if self.slack_damping {
            damping
        } else {
            // Never a push, and a pull at most DAMPER_CAP times the spring's: the tension
            // goes to zero continuously (Lipschitz) as the segment turns slack.
            let cap = elastic * DAMPER_CAP;
            if damping.re() < -elastic.re() {
                -elastic
            } else if damping.re() > cap.re() {
                cap
            } else {
                damping
            }
        };
        let t = elastic + damping;
        Segment {
            force: [e[0] * t, e[1] * t, e[2] * t],
            tension: t,
            elastic,
            damping,
        }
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
        self.chain(&self.rest(), drone, drone_vel, nodes, wind, dn)
            .load
    }

    /// As [`LumpedMass::dynamics`], with `length` (m) paid out at the rate `rate` (m/s) by
    /// a winch ([`super::pay_out`]): also the tension at the winch and the pull on the drum.
    #[allow(clippy::too_many_arguments)]
    pub fn paid_out<T: Scalar>(
        &self,
        drone: [T; 3],
        drone_vel: [T; 3],
        nodes: &[T],
        length: T,
        rate: T,
        wind: [f64; 3],
        dn: &mut [T],
    ) -> PaidOut<T> {
        let rest = self.rest_at(length, rate, true);
        self.chain(&rest, drone, drone_vel, nodes, wind, dn)
    }

    /// The chain's node derivatives for the rest state `rest`.
    fn chain<T: Scalar>(
        &self,
        rest: &Rest<T>,
        drone: [T; 3],
        drone_vel: [T; 3],
        nodes: &[T],
        wind: [f64; 3],
        dn: &mut [T],
    ) -> PaidOut<T> {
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
        let m = rest.mass;
        let half_rho_d_l = rest.segment * (0.5 * self.air_density * self.diameter);
        let (drag_n, drag_t) = (
            half_rho_d_l * self.cd_normal,
            half_rho_d_l * self.cd_tangential * std::f64::consts::PI,
        );
        // The ground keeps the configured node mass (no term in the drum's pull).
        let m0 = self.node_mass();
        let k_ground = m0 * GROUND_RATE;
        let c_ground = 2.0 * (k_ground * m0).sqrt();
        let mut drum = DrumSums::new();
        // Segment 1 (winch → node 1) pulls node 1 back.
        let first = self.segment_force(rest, pos(0), pos(1), vel(0), vel(1));
        let winch_tension = first.tension;
        let mut below = first.force;
        if rest.paid_out {
            drum.segment(first.elastic, first.damping, self.stiffness);
        }
        for i in 1..=n {
            let seg = self.segment_force(rest, pos(i), pos(i + 1), vel(i), vel(i + 1));
            let above = seg.force;
            let v = vel(i);
            let p = pos(i);
            if rest.paid_out {
                drum.segment(seg.elastic, seg.damping, self.stiffness);
                drum.node(p[2], v);
            }
            let rel = [v[0] - wind[0], v[1] - wind[1], v[2] - wind[2]];
            let q = tangent(pos(i - 1), pos(i + 1));
            let drag = node_drag(q, rel, drag_n, drag_t);
            let mut contact = [z; 3];
            if self.ground && p[2].re() < 0.0 {
                contact[2] = ground_reaction(-p[2], v[2], k_ground, c_ground);
                if !self.friction.is_none() {
                    let h = q[0] * q[0] + q[1] * q[1];
                    let qh = if h.re() > 1e-12 {
                        let s = h.sqrt();
                        [q[0] / s, q[1] / s]
                    } else {
                        [z; 2]
                    };
                    let fr = self.friction.force(contact[2], [v[0], v[1]], qh);
                    contact[0] = fr[0];
                    contact[1] = fr[1];
                }
            }
            let o = 3 * (i - 1);
            for k in 0..3 {
                let mut f = above[k] - below[k] - drag[k] + contact[k];
                if k == 2 {
                    f -= m * self.gravity;
                }
                if rest.paid_out {
                    // The mass paid out joins the node at rest.
                    f -= rest.mass_rate * v[k];
                }
                dn[o + k] = v[k];
                dn[3 * n + o + k] = f / m;
            }
            below = above;
        }
        // `below` is now the top segment's pull on the last node, towards the drone.
        let load = self.load_from_top(rest, below, pos(n), drone, drone_vel, wind);
        let pull = if rest.paid_out {
            drum.pull(n, self.lambda, self.gravity, drone[2])
        } else {
            z
        };
        PaidOut {
            load,
            winch_tension,
            pull,
        }
    }

    /// The load on the drone from the top segment's pull `top` on the last node (at
    /// `last`): the drone feels the opposite, plus the weight and the air drag of the half
    /// segment next to it (the consistent lumping: each end carries half a segment, drag
    /// taken along the top segment; the winch's half is irrelevant).
    fn load_from_top<T: Scalar>(
        &self,
        rest: &Rest<T>,
        top: [T; 3],
        last: [T; 3],
        drone: [T; 3],
        drone_vel: [T; 3],
        wind: [f64; 3],
    ) -> TetherLoad<T> {
        let half = rest.segment * (0.25 * self.air_density * self.diameter);
        let rel = [
            drone_vel[0] - wind[0],
            drone_vel[1] - wind[1],
            drone_vel[2] - wind[2],
        ];
        let drag = node_drag(
            tangent(last, drone),
            rel,
            half * self.cd_normal,
            half * self.cd_tangential * std::f64::consts::PI,
        );
        let force = [
            -top[0] - drag[0],
            -top[1] - drag[1],
            -top[2] - drag[2] - rest.mass * (0.5 * self.gravity),
        ];
        let horizontal = (force[0] * force[0] + force[1] * force[1] + 1e-30).sqrt();
        TetherLoad {
            force,
            tension: (horizontal * horizontal + force[2] * force[2]).sqrt(),
            horizontal,
            length: rest.length,
        }
    }

    /// The load on the drone (as [`LumpedMass::dynamics`] returns it) from the top segment
    /// alone, in the wind `wind` (E, m/s): no node derivatives, no allocation.
    pub fn drone_load(
        &self,
        drone: [f64; 3],
        drone_vel: [f64; 3],
        nodes: &[f64],
        wind: [f64; 3],
    ) -> TetherLoad<f64> {
        let n = self.nodes;
        let (p, v) = (3 * (n - 1), 3 * n + 3 * (n - 1));
        let last = [nodes[p], nodes[p + 1], nodes[p + 2]];
        let last_vel = [nodes[v], nodes[v + 1], nodes[v + 2]];
        let rest = self.rest();
        let top = self
            .segment_force(&rest, last, drone, last_vel, drone_vel)
            .force;
        self.load_from_top(&rest, top, last, drone, drone_vel, wind)
    }

    /// Static node positions for the drone at `drone` (E, m) and the drone-end load
    /// `[horizontal, vertical]` (N, the vertical one upward positive as the drone feels it
    /// downward): Newton on the node forces (ground springs included) from the elastic
    /// catenary with the same ground contact; `None` if it does not converge.
    pub fn static_nodes(&self, drone: [f64; 3]) -> Option<(Vec<[f64; 3]>, [f64; 2])> {
        let n = self.nodes;
        let d = (drone[0] * drone[0] + drone[1] * drone[1]).sqrt();
        let h = drone[2];
        if !(h > 0.0 || self.ground && h == 0.0) || !d.is_finite() || !h.is_finite() {
            return None;
        }
        let eh = if d > 0.0 {
            [drone[0] / d, drone[1] / d]
        } else {
            [1.0, 0.0]
        };
        let cat =
            FixedLength::new(self.lambda, self.length, self.stiffness).with_ground(self.ground);
        let sink = if self.ground {
            -self.gravity / GROUND_RATE
        } else {
            0.0
        };
        let continuum = cat.load([d, 0.0, h]).ok()?;
        let top = [continuum.horizontal, -continuum.force[2]];
        if !(top[0].is_finite() && top[1].is_finite()) {
            return None;
        }
        // The discrete chain by shooting from the drone when the cable is taut; the
        // continuum shape (hanging straight down, slack on the ground) when it is not.
        let plane = match (top[0] > 0.0)
            .then(|| self.shoot_chain(d, h, top, sink))
            .flatten()
        {
            Some(p) => p,
            None => {
                let s: Vec<f64> = (1..=n).map(|i| i as f64 * self.segment()).collect();
                cat.profile(d, h, &s)?
            }
        };
        let mut x: Vec<[f64; 3]> = plane
            .iter()
            .map(|p| {
                let z = if self.ground && p[1] <= 0.0 {
                    sink
                } else {
                    p[1]
                };
                [p[0] * eh[0], p[0] * eh[1], z]
            })
            .collect();
        let mut scratch = StaticScratch::new(n);
        if !self.relax(drone, &mut x, &mut scratch) {
            return None;
        }
        let (top, _) = self.static_segment(x[n - 1], drone, false);
        let w = self.node_mass() * self.gravity;
        let hv = [top[0].hypot(top[1]), top[2] + 0.5 * w];
        Some((x, hv))
    }

    /// Node positions `(r, z)` of the discrete chain in the vertical plane, by shooting
    /// from the drone at `(d, h)` on its top-segment tension `(H, V)`, started at the
    /// continuum's `top` (N): marching down, each node takes a weight off `V`; with ground
    /// contact, once `V` is spent the rest lies on the ground (at `sink`, m) towards the
    /// winch. The misses (the chain's end at the winch; the touchdown at the ground) are
    /// zeroed by Newton with difference quotients.
    fn shoot_chain(&self, d: f64, h: f64, top: [f64; 2], sink: f64) -> Option<Vec<[f64; 2]>> {
        let n = self.nodes;
        let w = self.node_mass() * self.gravity;
        let ls = self.segment();
        let ea = self.stiffness;
        let march = |hv: [f64; 2], pts: &mut Vec<[f64; 2]>| -> [f64; 2] {
            pts.clear();
            let (mut r, mut z) = (d, h);
            let mut v = hv[1] - 0.5 * w; // the drone carries half a segment itself
            let mut touch: Option<f64> = None;
            for j in (1..=n + 1).rev() {
                if self.ground && touch.is_none() && v <= 0.0 {
                    touch = Some(z);
                }
                let vj = if touch.is_some() { 0.0 } else { v };
                let t = (hv[0] * hv[0] + vj * vj).sqrt().max(1e-300);
                let len = ls * (1.0 + t / ea);
                r -= len * hv[0] / t;
                if touch.is_none() {
                    z -= len * vj / t;
                }
                if j > 1 {
                    pts.push([r, z]);
                }
                v -= w;
            }
            pts.reverse();
            match touch {
                Some(zt) => [r, zt - sink],
                None => [r, z],
            }
        };
        let mut pts = Vec::with_capacity(n);
        let size = |m: [f64; 2]| m[0].abs() + m[1].abs();
        let mut hv = [top[0], top[1]];
        for _ in 0..100 {
            let miss = march(hv, &mut pts);
            if size(miss) < 1e-10 * (self.length + 1.0) {
                return Some(pts);
            }
            let eps = [1e-7 * hv[0].abs().max(1e-6), 1e-7 * hv[1].abs().max(1e-6)];
            let a = march([hv[0] + eps[0], hv[1]], &mut pts);
            let b = march([hv[0], hv[1] + eps[1]], &mut pts);
            let j = [
                [(a[0] - miss[0]) / eps[0], (b[0] - miss[0]) / eps[1]],
                [(a[1] - miss[1]) / eps[0], (b[1] - miss[1]) / eps[1]],
            ];
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            if det == 0.0 || !det.is_finite() {
                break;
            }
            let dh = (j[1][1] * miss[0] - j[0][1] * miss[1]) / det;
            let dv = (-j[1][0] * miss[0] + j[0][0] * miss[1]) / det;
            // Damped step: H stays positive (at least halved) and the miss falls.
            let mut step = 1.0;
            loop {
                let cand = [(hv[0] - step * dh).max(0.5 * hv[0]), hv[1] - step * dv];
                if size(march(cand, &mut pts)) < size(miss) {
                    hv = cand;
                    break;
                }
                step *= 0.5;
                if step < 1e-10 {
                    // Close enough for the Newton polish on the node forces to finish.
                    march(hv, &mut pts);
                    return (size(miss) < 1e-3 * (self.length + 1.0)).then_some(pts);
                }
            }
        }
        march(hv, &mut pts);
        Some(pts)
    }

    /// Tension vector (N) of the segment from `a` to `b` at rest (pulling `a` to `b`) and
    /// its stiffness `∂f/∂b` (N/m).
    fn static_segment(&self, a: [f64; 3], b: [f64; 3], far: bool) -> ([f64; 3], [[f64; 3]; 3]) {
        let dp = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let l = (dp[0] * dp[0] + dp[1] * dp[1] + dp[2] * dp[2] + 1e-18).sqrt();
        let ls = self.segment();
        let k = self.spring();
        let e = dp.map(|c| c / l);
        // A slack segment pulls nothing; far from the solution (`far`) its axial stiffness
        // is kept in the Newton matrix (a quasi-Newton step that pulls it taut instead of an
        // unbounded one), near it the matrix is exact.
        let (t, lateral, axial) = if l > ls {
            (k * (l - ls), 1.0 - ls / l, 1.0)
        } else {
            (0.0, 0.0, if far { 1.0 } else { 0.0 })
        };
        let mut kk = [[0.0; 3]; 3];
        for r in 0..3 {
            for c in 0..3 {
                let id = if r == c { 1.0 } else { 0.0 };
                kk[r][c] = k * (lateral * id + axial * (1.0 - lateral) * e[r] * e[c]);
            }
        }
        (e.map(|c| c * t), kk)
    }

    /// Net static force on every node (N) into `f`, and the blocks of `−∂f/∂x`: diagonal
    /// `diag`, and `off[i]` coupling node `i` to node `i + 1`.
    fn static_forces(
        &self,
        drone: [f64; 3],
        x: &[[f64; 3]],
        sc: &mut StaticScratch,
        far: bool,
    ) -> f64 {
        let n = self.nodes;
        let w = self.node_mass() * self.gravity;
        let kg = self.node_mass() * GROUND_RATE;
        let at = |i: usize| {
            if i == 0 {
                [0.0; 3]
            } else if i == n + 1 {
                drone
            } else {
                x[i - 1]
            }
        };
        let (mut below, mut kb) = self.static_segment(at(0), at(1), far);
        let mut worst: f64 = 0.0;
        for i in 1..=n {
            let (above, ka) = self.static_segment(at(i), at(i + 1), far);
            let mut f = [
                above[0] - below[0],
                above[1] - below[1],
                above[2] - below[2] - w,
            ];
            let mut dg = [[0.0; 3]; 3];
            for r in 0..3 {
                for c in 0..3 {
                    dg[r][c] = ka[r][c] + kb[r][c];
                }
            }
            if self.ground && x[i - 1][2] < 0.0 {
                f[2] -= kg * x[i - 1][2];
                dg[2][2] += kg;
            }
            worst = worst.max(f.iter().fold(0.0, |m, v| m.max(v.abs())));
            sc.f[i - 1] = f;
            sc.diag[i - 1] = dg;
            sc.off[i - 1] = ka.map(|row| row.map(|v| -v));
            below = above;
            kb = ka;
        }
        worst
    }

    /// Damped Newton (Levenberg–Marquardt on the symmetric block-tridiagonal stiffness)
    /// until every node force is below `1e-9` of a node's weight (or the rounding error of
    /// the spring forces, for stiff fine chains).
    fn relax(&self, drone: [f64; 3], x: &mut [[f64; 3]], sc: &mut StaticScratch) -> bool {
        let w = self.node_mass() * self.gravity;
        // 1e-9 of a node's weight, or the rounding of a spring force at this size.
        let scale = self.length + drone.iter().map(|c| c.abs()).sum::<f64>();
        let tol = (1e-9 * w).max(256.0 * f64::EPSILON * self.spring() * scale);
        let mut mu = 1e-9 * self.spring();
        let far = |worst: f64| worst > 1e-3 * w;
        let mut worst = self.static_forces(drone, x, sc, true);
        let mut before = x.to_vec();
        for _ in 0..200 {
            if worst < tol {
                return true;
            }
            if !worst.is_finite() {
                return false;
            }
            self.static_forces(drone, x, sc, far(worst));
            loop {
                sc.solve(mu);
                before.copy_from_slice(x);
                for (xi, di) in x.iter_mut().zip(&sc.step) {
                    for k in 0..3 {
                        xi[k] += di[k];
                    }
                }
                let next = self.static_forces(drone, x, sc, far(worst));
                if next.is_finite() && next < worst {
                    worst = next;
                    mu = (mu * 0.1).max(1e-15 * self.spring());
                    break;
                }
                x.copy_from_slice(&before);
                self.static_forces(drone, x, sc, far(worst));
                mu *= 10.0;
                if mu > 1e12 * self.spring() {
                    return worst < tol;
                }
            }
        }
        worst < tol
    }

    /// The static load at the drone (f64 only; used for trim and reporting): slack with
    /// the drone below the ground (or on it without ground contact), an error when the
    /// static solve does not converge.
    pub fn static_load<T: Scalar>(&self, pos: [T; 3]) -> Result<TetherLoad<T>, TetherError> {
        let drone = [pos[0].re(), pos[1].re(), pos[2].re()];
        let d = (drone[0] * drone[0] + drone[1] * drone[1]).sqrt();
        let h = drone[2];
        if h < 0.0 || (h == 0.0 && !self.ground) {
            return Ok(TetherLoad::slack(self.length));
        }
        let (_, hv) = self.static_nodes(drone).ok_or(TetherError::NoConvergence {
            model: "lumped-mass",
            d,
            h,
        })?;
        let (ex, ey) = if d > 0.0 {
            (drone[0] / d, drone[1] / d)
        } else {
            (0.0, 0.0)
        };
        Ok(TetherLoad {
            force: [T::from(-hv[0] * ex), T::from(-hv[0] * ey), T::from(-hv[1])],
            tension: T::from(hv[0].hypot(hv[1])),
            horizontal: T::from(hv[0]),
            length: T::from(self.length),
        })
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

/// Scratch of the static solve: node forces, stiffness blocks, the step.
struct StaticScratch {
    f: Vec<[f64; 3]>,
    diag: Vec<[[f64; 3]; 3]>,
    off: Vec<[[f64; 3]; 3]>,
    step: Vec<[f64; 3]>,
    c: Vec<[[f64; 3]; 3]>,
}

impl StaticScratch {
    fn new(n: usize) -> Self {
        Self {
            f: vec![[0.0; 3]; n],
            diag: vec![[[0.0; 3]; 3]; n],
            off: vec![[[0.0; 3]; 3]; n],
            step: vec![[0.0; 3]; n],
            c: vec![[[0.0; 3]; 3]; n],
        }
    }

    /// Solves `(K + μI) step = f` (K = −∂f/∂x, symmetric block tridiagonal with `diag`
    /// and `off`) by block elimination.
    fn solve(&mut self, mu: f64) {
        let n = self.f.len();
        let mut rhs = self.f.clone();
        // Forward sweep: D'_i = D_i + μI − B_{i−1}ᵀ D'_{i−1}⁻¹ B_{i−1}.
        for i in 0..n {
            let mut d = self.diag[i];
            for k in 0..3 {
                d[k][k] += mu;
            }
            if i > 0 {
                let b = self.off[i - 1];
                let ci = self.c[i - 1]; // D'_{i−1}⁻¹
                let cb = mat_mul(&ci, &b);
                let btcb = mat_mul(&transpose(&b), &cb);
                let rb = mat_vec(&transpose(&b), mat_vec(&ci, rhs[i - 1]));
                for r in 0..3 {
                    rhs[i][r] -= rb[r];
                    for c in 0..3 {
                        d[r][c] -= btcb[r][c];
                    }
                }
            }
            self.c[i] = invert(&d);
        }
        // Back substitution: x_i = D'_i⁻¹ (r_i − B_i x_{i+1}).
        for i in (0..n).rev() {
            let mut r = rhs[i];
            if i + 1 < n {
                let bx = mat_vec(&self.off[i], self.step[i + 1]);
                for k in 0..3 {
                    r[k] -= bx[k];
                }
            }
            self.step[i] = mat_vec(&self.c[i], r);
        }
    }
}

/// The largest pull of a segment's damper, relative to its spring's: it bites only where
/// a barely taut segment snaps taut fast, and keeps the tension continuous there (a
/// damper switched on at `ℓ = l_s` makes the tension jump, and an implicit step then has
/// no solution as the cable is picked up).
const DAMPER_CAP: f64 = 100.0;

/// A segment's force at one instant.
#[derive(Debug, Clone, Copy)]
struct Segment<T> {
    /// Its pull on its lower end, towards the upper (N).
    force: [T; 3],
    /// Its tension, spring plus damper (N).
    tension: T,
    /// The spring's part `(EA/l_s) δ` (N).
    elastic: T,
    /// The damper's part (N).
    damping: T,
}

/// The cable's unit tangent at a node: the direction from its lower to its upper
/// neighbour (the mean of its two segments' directions, for equal segments).
#[inline]
fn tangent<T: Scalar>(lower: [T; 3], upper: [T; 3]) -> [T; 3] {
    let d = [
        upper[0] - lower[0],
        upper[1] - lower[1],
        upper[2] - lower[2],
    ];
    let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] + 1e-18).sqrt();
    [d[0] / l, d[1] / l, d[2] / l]
}

/// The drag force opposing a node's air-relative velocity `rel` (N): normal part
/// `drag_n |v_n| v_n`, tangential part `drag_t |v_t| v_t` along the unit tangent `q`
/// (`drag_n = ½ ρ C_dn D l`, `drag_t = ½ ρ C_dt π D l`).
#[inline]
fn node_drag<T: Scalar>(q: [T; 3], rel: [T; 3], drag_n: T, drag_t: T) -> [T; 3] {
    let along = rel[0] * q[0] + rel[1] * q[1] + rel[2] * q[2];
    let vt = [q[0] * along, q[1] * along, q[2] * along];
    let vn = [rel[0] - vt[0], rel[1] - vt[1], rel[2] - vt[2]];
    let speed_n = (vn[0] * vn[0] + vn[1] * vn[1] + vn[2] * vn[2] + 1e-18).sqrt();
    let speed_t = (along * along + 1e-18).sqrt();
    let (kn, kt) = (speed_n * drag_n, speed_t * drag_t);
    [
        vn[0] * kn + vt[0] * kt,
        vn[1] * kn + vt[1] * kt,
        vn[2] * kn + vt[2] * kt,
    ]
}

fn mat_mul(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    std::array::from_fn(|r| std::array::from_fn(|c| (0..3).map(|k| a[r][k] * b[k][c]).sum()))
}

fn transpose(a: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    std::array::from_fn(|r| std::array::from_fn(|c| a[c][r]))
}

fn mat_vec(a: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|r| (0..3).map(|k| a[r][k] * v[k]).sum())
}

fn invert(a: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let c = |r: usize, s: usize| {
        let (r1, r2) = ((r + 1) % 3, (r + 2) % 3);
        let (s1, s2) = ((s + 1) % 3, (s + 2) % 3);
        a[r1][s1] * a[r2][s2] - a[r1][s2] * a[r2][s1]
    };
    let det = a[0][0] * c(0, 0) + a[0][1] * c(0, 1) + a[0][2] * c(0, 2);
    std::array::from_fn(|r| std::array::from_fn(|s| c(s, r) / det))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn tether(n: usize) -> LumpedMass {
        LumpedMass::reference(n)
    }

    #[test]
    fn a_slack_segment_pushes_only_with_slack_damping() {
        let lm = tether(4);
        let force = |c: &LumpedMass, a, b, va, vb| {
            let s = c.segment_force(&c.rest(), a, b, va, vb);
            (s.force, s.tension)
        };
        let ls = lm.segment();
        let c = 2.0 * 0.3 * (lm.stiffness / ls * lm.node_mass()).sqrt();
        // Slack (90 % of the rest length) and closing at 2 m/s along the segment.
        let (a, b) = ([0.0; 3], [0.0, 0.0, 0.9 * ls]);
        let (va, vb) = ([0.0; 3], [0.0, 0.0, -2.0]);
        let (f, t) = force(&lm, a, b, va, vb);
        assert_eq!((f, t), ([0.0; 3], 0.0));
        // Slack and opening: nothing either. Turning taut while opening, the tension is
        // continuous (the damper's pull is capped at DAMPER_CAP times the spring's), and
        // the full damper acts once the spring is enough.
        let opening = [0.0, 0.0, 2.0];
        assert_eq!(force(&lm, a, b, va, opening).1, 0.0);
        let at = |r: f64| force(&lm, a, [0.0, 0.0, r * ls], va, opening).1;
        let k = lm.stiffness / ls;
        assert!(at(1.0 - 1e-12) == 0.0);
        assert!(at(1.0 + 1e-12) <= (1.0 + DAMPER_CAP) * k * 1e-12 * ls * 1.0001);
        let stretch = 0.2 * c / k;
        let want = k * stretch + 2.0 * c;
        let got = at(1.0 + stretch / ls);
        assert!((got - want).abs() < 1e-9 * want, "{got} vs {want}");
        let md = LumpedMass {
            slack_damping: true,
            ..tether(4)
        };
        let (f, t) = force(&md, a, b, va, vb);
        assert!((t - c * -2.0).abs() < 1e-12, "{t} vs {}", -2.0 * c);
        assert!((f[2] - t).abs() < 1e-12 && f[0] == 0.0 && f[1] == 0.0);
        // Stretched 1 % and closing fast: the default clamps at zero, MoorDyn's pushes.
        let b = [0.0, 0.0, 1.01 * ls];
        let vb = [0.0, 0.0, -50.0];
        let want = lm.stiffness * 0.01 - 50.0 * c;
        assert!(want < 0.0);
        assert_eq!(force(&lm, a, b, va, vb).1, 0.0);
        assert!((force(&md, a, b, va, vb).1 - want).abs() < 1e-9);
    }

    #[test]
    fn static_equilibrium_converges_to_the_elastic_catenary() {
        // Without ground contact (the cable dips below the winch level).
        let drone = [40.0, 30.0, 90.0];
        let cat = FixedLength::new(0.14, 120.0, 2e4).load(drone).unwrap();
        let (h_ref, v_ref) = (cat.horizontal, -cat.force[2]);
        let mut errors = Vec::new();
        for n in [4, 8, 16, 32, 64] {
            let lm = LumpedMass {
                ground: false,
                ..tether(n)
            };
            let (_, hv) = lm.static_nodes(drone).expect("static solution");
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

    #[test]
    fn static_equilibrium_with_cable_on_the_ground() {
        // L0 = 120 m to (40, 30, 90): the free catenary would dip below the winch; with
        // ground contact part of it lies on the ground. The chain's equilibrium (ground
        // springs included) has zero net node force and approaches the grounded elastic
        // catenary.
        let drone = [40.0, 30.0, 90.0];
        let cat = FixedLength::new(0.14, 120.0, 2e4).with_ground(true);
        let load = cat.load(drone).unwrap();
        let on_ground = cat.grounded_length(drone);
        assert!(on_ground > 1.0, "grounded length {on_ground} m");
        let (h_ref, v_ref) = (load.horizontal, -load.force[2]);
        let mut last = f64::MAX;
        for n in [8, 32, 64] {
            let lm = tether(n);
            let (pts, hv) = lm.static_nodes(drone).expect("static solution");
            let x = lm.initial_nodes(drone);
            let mut dn = vec![0.0; lm.states()];
            lm.dynamics(drone, [0.0; 3], &x, [0.0; 3], &mut dn);
            let acc = dn[3 * n..].iter().map(|a| a.abs()).fold(0.0, f64::max);
            assert!(acc < 1e-6, "N = {n}: residual acceleration {acc} m/s²");
            let grounded = pts.iter().filter(|p| p[2] <= 0.0).count();
            assert!(grounded > 0, "N = {n}: no node on the ground");
            assert!(
                pts.iter().all(|p| p[2] > -1e-3),
                "N = {n}: a node underground"
            );
            let err = ((hv[0] - h_ref).powi(2) + (hv[1] - v_ref).powi(2)).sqrt();
            eprintln!("N = {n:3}: {grounded} nodes grounded, tension error {err:.3e} N");
            assert!(err < last);
            last = err;
        }
        assert!(last < 1e-3 * v_ref);
    }

    #[test]
    fn slack_cable_lies_on_the_ground() {
        // 120 m of cable for a drone 100 m above the winch: 20 m lie slack on the ground,
        // the rest hangs straight down (H = 0, V = λ × 100 m), a true equilibrium.
        let drone = [0.0, 0.0, 100.0];
        let lm = tether(12);
        let (pts, hv) = lm.static_nodes(drone).expect("static solution");
        assert!(hv[0].abs() < 1e-9, "{hv:?}");
        // Within one node's weight (the discrete chain's touchdown).
        let w = lm.node_mass() * lm.gravity;
        assert!((hv[1] - 0.14 * 100.0).abs() < w, "{hv:?}");
        assert!(pts.iter().all(|p| p[2] > -1e-3));
        let x = lm.initial_nodes(drone);
        let mut dn = vec![0.0; lm.states()];
        lm.dynamics(drone, [0.0; 3], &x, [0.0; 3], &mut dn);
        let acc = dn[36..].iter().map(|a| a.abs()).fold(0.0, f64::max);
        assert!(acc < 1e-6, "residual acceleration {acc} m/s²");
    }

    #[test]
    fn drone_load_is_the_load_the_dynamics_return() {
        let lm = tether(6);
        let mut nodes = lm.initial_nodes([30.0, -20.0, 80.0]);
        // Moving nodes, so that the damper term counts too.
        for (k, v) in nodes[18..].iter_mut().enumerate() {
            *v = 0.1 * (k as f64).sin();
        }
        let (drone, vel) = ([30.5, -20.2, 80.3], [1.0, -0.5, 0.2]);
        let mut dn = vec![0.0; lm.states()];
        let full = lm.dynamics(drone, vel, &nodes, [2.0, 0.0, 0.0], &mut dn);
        let top = lm.drone_load(drone, vel, &nodes, [2.0, 0.0, 0.0]);
        assert_eq!(full.force, top.force);
        assert_eq!(full.tension, top.tension);
    }

    #[test]
    fn drag_splits_into_normal_and_tangential_parts() {
        let q = [0.6, 0.0, 0.8];
        let (dn, dt) = (
            0.5 * 1.225 * 1.2 * 3e-3 * 10.0,
            0.5 * 1.225 * 0.008 * PI * 3e-3 * 10.0,
        );
        // Along the cable: only the tangential coefficient, on the wetted area.
        let f = node_drag(q, [1.2, 0.0, 1.6], dn, dt);
        let v2 = 4.0;
        for k in 0..3 {
            assert!((f[k] - dt * v2 * q[k]).abs() < 1e-12, "{f:?}");
        }
        // Across it: only the normal one, on the projected area.
        let f = node_drag(q, [0.0, 3.0, 0.0], dn, dt);
        assert!((f[1] - dn * 9.0).abs() < 1e-12 && f[0].abs() < 1e-15 && f[2].abs() < 1e-15);
        // Both: the two quadratic laws on the two components, added.
        let rel = [2.0, 1.0, 0.5];
        let along: f64 = rel.iter().zip(&q).map(|(a, b)| a * b).sum();
        let vn: Vec<f64> = (0..3).map(|k| rel[k] - along * q[k]).collect();
        let sn = vn.iter().map(|v| v * v).sum::<f64>().sqrt();
        let f = node_drag(q, rel, dn, dt);
        for k in 0..3 {
            let want = dn * sn * vn[k] + dt * along.abs() * along * q[k];
            assert!((f[k] - want).abs() < 1e-12, "{k}: {} vs {want}", f[k]);
        }
    }

    #[test]
    fn wind_across_a_resting_cable_pulls_each_node_by_the_normal_drag() {
        // A straight, unstretched vertical chain at rest (no tension), wind along x.
        let lm = LumpedMass {
            ground: false,
            ..tether(3)
        };
        let ls = lm.segment();
        let drone = [0.0, 0.0, 4.0 * ls];
        let mut nodes = vec![0.0; 18];
        for i in 0..3 {
            nodes[3 * i + 2] = (i + 1) as f64 * ls;
        }
        let (mut calm, mut windy) = (vec![0.0; 18], vec![0.0; 18]);
        lm.dynamics(drone, [0.0; 3], &nodes, [0.0; 3], &mut calm);
        let w = 7.0;
        lm.dynamics(drone, [0.0; 3], &nodes, [w, 0.0, 0.0], &mut windy);
        let want = 0.5 * lm.air_density * lm.cd_normal * lm.diameter * ls * w * w / lm.node_mass();
        for i in 0..3 {
            let a = 9 + 3 * i;
            assert!(
                (windy[a] - calm[a] - want).abs() < 1e-9 * want,
                "{} vs {want}",
                windy[a]
            );
            assert!((windy[a + 2] - calm[a + 2]).abs() < 1e-12);
        }
        // The same wind along the cable: the tangential law, 0.008π/1.2 of it.
        let mut along = vec![0.0; 18];
        lm.dynamics(drone, [0.0; 3], &nodes, [0.0, 0.0, w], &mut along);
        let want_t = want * lm.cd_tangential * PI / lm.cd_normal;
        for i in 0..3 {
            let a = 9 + 3 * i + 2;
            assert!(
                (along[a] - calm[a] - want_t).abs() < 1e-9 * want_t,
                "{}",
                along[a]
            );
        }
    }

    /// Nodes lying slack on the ground, sliding sideways at 1 m/s, stop as Coulomb's law
    /// says: decelerating at `μ g`, after `v₀/(μ g)` and `v₀²/(2 μ g)` (the ramp below
    /// `v_c` adds `v_c²/(2 μ g)`, 1e-5 m); without friction they slide on.
    #[test]
    fn nodes_sliding_on_the_ground_stop_at_the_coulomb_distance() {
        use crate::tether::GroundFriction;
        use crate::tether::driven::Driven;
        use tetherlyap_numerics::integrate::{Rk4, StateOnly, Stepper};
        let mu = 0.5;
        let base = LumpedMass {
            cd_normal: 0.0,
            cd_tangential: 0.0,
            friction: GroundFriction {
                transverse: mu,
                axial: mu,
                speed: 0.01,
            },
            ..tether(5)
        };
        let run = |c: &LumpedMass| {
            let n = c.nodes;
            let sink = -c.gravity / GROUND_RATE;
            // Along x every 2 m (segments of 20 m: all slack), moving in y at 1 m/s.
            let mut x = vec![0.0; 6 * n];
            for i in 0..n {
                x[3 * i] = 2.0 * (i + 1) as f64;
                x[3 * i + 2] = sink;
                x[3 * n + 3 * i + 1] = 1.0;
            }
            let drone = [2.0 * (n + 1) as f64, 0.0, 0.0];
            let path = |_t: f64| (drone, [0.0; 3]);
            let sys = Driven {
                cable: c,
                path: &path,
                wind: [0.0; 3],
            };
            // 0.5 s by RK4 at 0.1 ms.
            let (mut t, mut ignored) = (0.0, 0.0);
            Rk4::new(1e-4)
                .advance(
                    &mut StateOnly::new(&sys),
                    &mut t,
                    &mut x,
                    0.5,
                    &mut ignored,
                    1e9,
                )
                .unwrap();
            (0..n).map(|i| x[3 * i + 1]).collect::<Vec<f64>>()
        };
        let want = 1.0 / (2.0 * mu * base.gravity) + 0.01 * 0.01 / (2.0 * mu * base.gravity);
        for y in run(&base) {
            assert!(
                (y - want).abs() < 2e-4 * want,
                "slid {y} m, Coulomb {want} m"
            );
        }
        let free = LumpedMass {
            friction: GroundFriction::NONE,
            ..base
        };
        for y in run(&free) {
            assert!((y - 0.5).abs() < 1e-9, "frictionless: {y} m in 0.5 s");
        }
    }
}
