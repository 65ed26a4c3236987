//! The cascade PID flight controller (paper Fig. 16): an outer position loop gives the
//! desired acceleration, hence the collective thrust and the desired roll and pitch; an
//! inner attitude loop gives the moments; the inverse X mixer gives the rotor speeds,
//! saturated at the rotor limits. Written over [`Scalar`] like the plant, so the
//! closed loop's Jacobian (saturation included) comes from automatic differentiation.
//!
//! Gains are per unit mass and inertia: the position loop commands an acceleration
//! (m/s²), the attitude loop an angular acceleration (rad/s²), which the controller scales
//! by the vehicle's mass and inertias. The controller sees the position and attitude
//! through the sensors (with their noise, if any) and the velocities and body rates as
//! the state estimator would give them (noise-free).

mod noise;
mod setpoints;

pub use noise::SensorNoise;
pub use setpoints::{Reference, Setpoints, Waypoint};

use crate::frames::{body_to_earth, mul};
use crate::rotors::{RPM_TO_RAD_S, RotorSet};
use crate::vehicle::Vehicle;
use tetherlyap_numerics::Scalar;

/// Gains and limits of the cascade.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    /// Position proportional gain per axis `[x, y, z]` (1/s²).
    pub position_kp: [f64; 3],
    /// Position integral gain per axis (1/s³).
    pub position_ki: [f64; 3],
    /// Velocity (derivative) gain per axis (1/s).
    pub position_kd: [f64; 3],
    /// Bound on each position integral (m·s): anti-windup.
    pub integral_limit: [f64; 3],
    /// Attitude proportional gain `[φ, θ, ψ]` (1/s²).
    pub attitude_kp: [f64; 3],
    /// Attitude integral gain (1/s³); all zero: no attitude integrator states.
    pub attitude_ki: [f64; 3],
    /// Body-rate (derivative) gain `[p, q, r]` (1/s).
    pub attitude_kd: [f64; 3],
    /// Largest commanded roll or pitch (rad).
    pub max_tilt: f64,
}

impl Default for Gains {
    /// Defaults that fly the paper preset: attitude loop at 6 rad/s critically damped, the
    /// position loop about six times slower, integral action strong enough to take up the
    /// weight of 100 m of cable during the climb.
    fn default() -> Self {
        Self {
            position_kp: [1.0, 1.0, 2.0],
            position_ki: [0.2, 0.2, 1.0],
            position_kd: [2.0, 2.0, 3.0],
            integral_limit: [20.0, 20.0, 20.0],
            attitude_kp: [36.0, 36.0, 9.0],
            attitude_ki: [0.0; 3],
            attitude_kd: [12.0, 12.0, 6.0],
            max_tilt: 0.35,
        }
    }
}

/// The controller: gains and setpoints.
#[derive(Debug, Clone, PartialEq)]
pub struct CascadePid {
    /// Gains.
    pub gains: Gains,
    /// The reference.
    pub setpoints: Setpoints,
}

/// What the plant gives the controller.
#[derive(Debug, Clone, Copy)]
pub struct Plant<'a> {
    /// Vehicle parameters.
    pub vehicle: &'a Vehicle,
    /// Rotor constants.
    pub rotors: &'a RotorSet,
    /// Gravity (m/s²).
    pub gravity: f64,
}

impl CascadePid {
    /// Number of controller states: position integrals, then attitude integrals if used.
    pub fn states(&self) -> usize {
        if self.gains.attitude_ki.iter().any(|k| *k != 0.0) {
            6
        } else {
            3
        }
    }

    /// Commanded rotor speeds (rad/s) from the measured `[x y z φ θ ψ]`, the state `s`
    /// (velocities and rates) and the controller states `c`; writes the controller
    /// state rates into `dc`.
    pub fn command<T: Scalar>(
        &self,
        t: f64,
        measured: [T; 6],
        s: &[T],
        c: &[T],
        dc: &mut [T],
        plant: Plant<'_>,
    ) -> [T; 4] {
        let g = &self.gains;
        let veh = plant.vehicle;
        let reference = self.setpoints.at(t);
        let r1 = body_to_earth(s[3], s[4], s[5]);
        let vel = mul(&r1, [s[6], s[7], s[8]]);

        // Outer loop: desired acceleration in E, the integrals clamped (anti-windup).
        let mut acc = [T::from(0.0); 3];
        for k in 0..3 {
            let e = T::from(reference.position[k]) - measured[k];
            let lim = g.integral_limit[k];
            let held = (c[k].re() >= lim && e.re() > 0.0) || (c[k].re() <= -lim && e.re() < 0.0);
            dc[k] = if held { T::from(0.0) } else { e };
            acc[k] = e * g.position_kp[k]
                + c[k] * g.position_ki[k]
                + (T::from(reference.velocity[k]) - vel[k]) * g.position_kd[k]
                + reference.acceleration[k];
        }
        // The thrust vector it takes, tilted at most max_tilt.
        let f = [
            acc[0] * veh.mass,
            acc[1] * veh.mass,
            ((acc[2] + plant.gravity) * veh.mass).max(T::from(0.0)),
        ];
        let psi = measured[5];
        let (sp, cp) = psi.sin_cos();
        let norm = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt() + 1e-9;
        let tilt = T::from(g.max_tilt);
        let phi_d = ((f[0] * sp - f[1] * cp) / norm).asin().max(-tilt).min(tilt);
        let theta_d = (f[0] * cp + f[1] * sp).atan2(f[2]).max(-tilt).min(tilt);
        // Collective: the thrust vector's share along the current body z axis.
        let u1 = (f[0] * r1[0][2] + f[1] * r1[1][2] + f[2] * r1[2][2]).max(T::from(0.0));

        // Inner loop: moments from the attitude errors and the body rates.
        let desired = [phi_d, theta_d, T::from(reference.yaw)];
        let mut u = [u1, T::from(0.0), T::from(0.0), T::from(0.0)];
        let integrate = c.len() > 3;
        for k in 0..3 {
            let e = desired[k] - measured[3 + k];
            let mut alpha = e * g.attitude_kp[k] - s[9 + k] * g.attitude_kd[k];
            if integrate {
                dc[3 + k] = e;
                alpha += c[3 + k] * g.attitude_ki[k];
            }
            u[k + 1] = alpha * veh.inertia[k];
        }
        unmix(plant.rotors, veh, u)
    }
}

/// Rotor speeds (rad/s) for `[U1, U2, U3, U4]` by the inverse of the X mixer, each rotor's
/// thrust clamped to its speed limits (the yaw moment is dropped if `k_M = 0`).
pub fn unmix<T: Scalar>(rotors: &RotorSet, veh: &Vehicle, u: [T; 4]) -> [T; 4] {
    let a = rotors.arm * std::f64::consts::FRAC_1_SQRT_2;
    let c = rotors.k_m / rotors.k_f;
    let (t, r, p) = (u[0] * 0.25, u[1] / (4.0 * a), u[2] / (4.0 * a));
    let y = if c > 0.0 {
        u[3] / (4.0 * c)
    } else {
        T::from(0.0)
    };
    let f = [t + r + p - y, t - r + p + y, t - r - p - y, t + r - p + y];
    // A floor of 1e-3 rad/s keeps √ differentiable at a rotor stopped by its limit.
    let lo = (veh.rpm_min * RPM_TO_RAD_S).max(1e-3);
    let hi = veh.rpm_max * RPM_TO_RAD_S;
    f.map(|fi| {
        (fi / rotors.k_f)
            .max(T::from(lo * lo))
            .min(T::from(hi * hi))
            .sqrt()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unmix_inverts_the_mixer_inside_the_limits() {
        let veh = crate::scenario::Scenario::paper().unwrap().model.vehicle;
        let rotors = RotorSet::from_coefficients(
            veh.rotor_radius,
            1.225,
            veh.thrust_coefficient,
            veh.moment_coefficient,
            veh.arm_length,
        );
        let u = [30.0, 0.4, -0.3, 0.05];
        let back = rotors.mix(unmix(&rotors, &veh, u));
        assert!(
            u.iter().zip(back).all(|(a, b)| (a - b).abs() < 1e-9),
            "{back:?}"
        );
        // Beyond the limits every rotor saturates.
        let w = unmix(&rotors, &veh, [1e6, 0.0, 0.0, 0.0]);
        assert!(
            w.iter()
                .all(|x| (x - veh.rpm_max * RPM_TO_RAD_S).abs() < 1e-9)
        );
    }
}
