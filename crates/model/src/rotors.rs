//! Rotors and the X mixer (eq. 8–9, docs/model.md §3).
//!
//! Rotor `i` gives thrust `F_i = k_F Ω_i²` and drag moment `M_i = k_M Ω_i²` with
//! `k_F = ρ_a C_T A R²`, `k_M = ρ_a C_M A R³`, `A = π R²`, `Ω` in rad/s. Layout in
//! `(x_B, y_B)`, with `a = L √2 / 2`: rotor 1 at `(−a, +a)`, 2 at `(−a, −a)`, 3 at
//! `(+a, −a)`, 4 at `(+a, +a)`; rotors 1 and 3 spin one way, 2 and 4 the other.

use tetherlyap_numerics::Scalar;

/// Converts rpm to rad/s.
pub const RPM_TO_RAD_S: f64 = std::f64::consts::PI / 30.0;

/// Rotor aerodynamics and arm geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorSet {
    /// Thrust per rotor per (rad/s)², `k_F` (N·s²).
    pub k_f: f64,
    /// Drag moment per rotor per (rad/s)², `k_M` (N·m·s²).
    pub k_m: f64,
    /// Hub-to-centre-of-mass distance `L` (m).
    pub arm: f64,
}

impl RotorSet {
    /// From the coefficients of eq. 9: radius `R` (m), air density `ρ_a` (kg/m³), `C_T`,
    /// `C_M` (dimensionless), arm `L` (m).
    pub fn from_coefficients(radius: f64, air_density: f64, c_t: f64, c_m: f64, arm: f64) -> Self {
        let area = std::f64::consts::PI * radius * radius;
        Self {
            k_f: air_density * c_t * area * radius * radius,
            k_m: air_density * c_m * area * radius.powi(3),
            arm,
        }
    }

    /// `[U1, U2, U3, U4]` (N, N·m, N·m, N·m) from the four rotor speeds (rad/s): total
    /// thrust, roll, pitch and yaw moments.
    #[inline]
    pub fn mix<T: Scalar>(&self, omega: [T; 4]) -> [T; 4] {
        let a = self.arm * std::f64::consts::FRAC_1_SQRT_2;
        let f = omega.map(|w| w * w * self.k_f);
        let m = omega.map(|w| w * w * self.k_m);
        [
            f[0] + f[1] + f[2] + f[3],
            (f[0] - f[1] - f[2] + f[3]) * a,
            (f[0] + f[1] - f[2] - f[3]) * a,
            m[1] + m[3] - m[0] - m[2],
        ]
    }

    /// Total thrust (N) of four equal rotors at speed `omega` (rad/s): `4 k_F ω²`.
    pub fn total_thrust(&self, omega: f64) -> f64 {
        4.0 * self.k_f * omega * omega
    }

    /// The rotor speed (rad/s) at which four equal rotors give total thrust `thrust` (N).
    pub fn hover_speed(&self, thrust: f64) -> f64 {
        (thrust.max(0.0) / (4.0 * self.k_f)).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mixer_matches_the_layout() {
        let r = RotorSet {
            k_f: 2.0,
            k_m: 0.1,
            arm: 0.3,
        };
        let a = 0.3 / 2f64.sqrt();
        // Only rotor 4 at (+a, +a): positive roll moment (y > 0 pushes up → +x rotation)
        // and negative pitch moment (x > 0 pushes up → −y rotation); it spins so that its
        // reaction moment is +z.
        let u = r.mix([0.0, 0.0, 0.0, 1.0]);
        let want = [2.0, 2.0 * a, -2.0 * a, 0.1];
        assert!(
            u.iter().zip(want).all(|(g, w)| (g - w).abs() < 1e-15),
            "{u:?}"
        );
        // The moment r × F with r = (−a, +a, 0), F = (0, 0, F1) for rotor 1.
        let u = r.mix([1.0, 0.0, 0.0, 0.0]);
        assert!((u[1] - a * 2.0).abs() < 1e-15 && (u[2] - a * 2.0).abs() < 1e-15);
        assert_eq!(u[3], -0.1);
        // Equal speeds: pure thrust.
        let u = r.mix([3.0; 4]);
        assert_eq!(&u[1..], &[0.0, 0.0, 0.0]);
        assert!((r.hover_speed(u[0]) - 3.0).abs() < 1e-12);
    }

    #[test]
    fn total_thrust_is_the_mixers_thrust_and_inverts_hover_speed() {
        let r = RotorSet::from_coefficients(0.226, 1.225, 0.0114, 0.001, 0.32);
        let w = 1130.0;
        let u = r.mix([w; 4]);
        assert!((r.total_thrust(w) - u[0]).abs() <= 1e-12 * u[0]);
        assert!((r.hover_speed(r.total_thrust(w)) - w).abs() < 1e-9);
    }
}
