//! A lumped-mass cable paid out by a winch (docs/model.md §4.5): the paid-out length `L`
//! is a state, and every segment's rest length is `L/(N + 1)` (the chain scales; no node
//! is added or removed, so the state's dimension, and with it the tangent space, is
//! fixed). The node masses scale with it, `m = λ L/(g (N + 1))`: the cable paid out is
//! the cable in the air, its mass `λ L/g` at every instant.
//!
//! The equations are the Lagrangian of the scaled chain, with `L` a coordinate: the
//! kinetic energy `Σ ½ m(L) |v_i|² + ½ (J/r²) L̇²`, the potential energy of gravity
//! `Σ m(L) g z_i + ½ m(L) g z_d` (the drone carries half a segment) and of the segments
//! `Σ ½ (EA/l_s) δ_j²`, `δ_j = ℓ_j − l_s`. So:
//! ```text
//! m v̇_i = F_i − ṁ v_i                                      (the mass paid out enters at rest)
//! P = (1/(N+1)) Σ_j [T_j (1 + T_j/(2EA)) + d_j]
//!     − (λ/(N+1)) (Σ_i z_i + ½ z_d) + (λ/(2g(N+1))) Σ_i |v_i|²
//! ```
//! with `T_j = (EA/l_s) δ_j` a segment's spring, `d_j` its damper on the stretch rate
//! `δ̇_j = ℓ̇_j − L̇/(N + 1)` (paying out does not dissipate), and `P` the cable's pull on
//! the drum, the generalised force on `L`. The energy balance is then exact. At rest the
//! pull is the tension at the winch, `T_1 (1 + T_1/(2EA))`, to `O(1/N)` (the envelope
//! theorem: `dV/dL` along equilibria is the boundary term at the winch), as the
//! catenary's is; the load cell at the winch reads the first segment's tension `T_1`.
//! The ground's spring and damper keep the node mass of the configured length, so that
//! they carry no term in `P`.

use super::TetherLoad;
use tetherlyap_numerics::Scalar;

/// A lumped-mass cable's rest state at one instant, in the scalar type.
#[derive(Debug, Clone, Copy)]
pub struct Rest<T> {
    /// Paid-out unstretched length `L` (m).
    pub length: T,
    /// Segment rest length `l_s = L/(N + 1)` (m).
    pub segment: T,
    /// Its rate `L̇/(N + 1)` (m/s).
    pub segment_rate: T,
    /// Segment spring `EA/l_s` (N/m).
    pub spring: T,
    /// Node mass `λ l_s/g` (kg).
    pub mass: T,
    /// Its rate `λ L̇/(g (N + 1))` (kg/s).
    pub mass_rate: T,
    /// Whether a winch pays the cable out (the pull on the drum is wanted).
    pub paid_out: bool,
}

/// What a paid-out cable does at one instant: the load on the drone, the tension the load
/// cell at the winch reads, and the cable's pull on the drum.
#[derive(Debug, Clone, Copy)]
pub struct PaidOut<T> {
    /// The load on the drone.
    pub load: TetherLoad<T>,
    /// Tension where the cable leaves the drum (N).
    pub winch_tension: T,
    /// Generalised force of the cable on the paid-out length `P` (N, positive paying out).
    pub pull: T,
}

/// The sums the drum's pull is made of, gathered along the chain.
#[derive(Debug, Clone, Copy)]
pub(super) struct DrumSums<T> {
    /// `Σ_j T_j (1 + T_j/(2EA)) + d_j` (N).
    segments: T,
    /// `Σ_i z_i` (m).
    heights: T,
    /// `Σ_i |v_i|²` (m²/s²).
    speeds: T,
}

impl<T: Scalar> DrumSums<T> {
    /// Nothing gathered.
    pub(super) fn new() -> Self {
        let z = T::from(0.0);
        Self {
            segments: z,
            heights: z,
            speeds: z,
        }
    }

    /// A segment with spring tension `elastic` and damper `damping` (N) of a cable of
    /// axial stiffness `ea` (N).
    #[inline]
    pub(super) fn segment(&mut self, elastic: T, damping: T, ea: f64) {
        self.segments += elastic * (elastic / (2.0 * ea) + 1.0) + damping;
    }

    /// A node at height `z` (m) moving at `v` (m/s).
    #[inline]
    pub(super) fn node(&mut self, z: T, v: [T; 3]) {
        self.heights += z;
        self.speeds += v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    }

    /// The pull on the drum (N) for `nodes` nodes of a cable weighing `lambda` (N/m) under
    /// gravity `g` (m/s²), with the drone at height `drone_z` (m).
    pub(super) fn pull(self, nodes: usize, lambda: f64, g: f64, drone_z: T) -> T {
        let n1 = (nodes + 1) as f64;
        self.segments / n1 - (self.heights + drone_z * 0.5) * (lambda / n1)
            + self.speeds * (lambda / (2.0 * g * n1))
    }
}
