//! Vehicle and environment parameters, documented with units. These structs are also
//! the scenario's `[vehicle]` and `[environment]` tables (every key required).

use serde::{Deserialize, Serialize};

/// The airframe, rotors and motors.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Vehicle {
    /// Mass `m` (kg).
    pub mass: f64,
    /// Principal inertias `[Ixx, Iyy, Izz]` about the body axes (kg·m²).
    pub inertia: [f64; 3],
    /// Hub-to-centre-of-mass distance `L` (m).
    pub arm_length: f64,
    /// Propeller radius `R` (m).
    pub rotor_radius: f64,
    /// Thrust coefficient `C_T` of eq. 9 (dimensionless).
    pub thrust_coefficient: f64,
    /// Moment coefficient `C_M` of eq. 9 (dimensionless).
    pub moment_coefficient: f64,
    /// Linear airframe drag per body axis (N·s/m).
    pub drag_linear: [f64; 3],
    /// Quadratic airframe drag per body axis (N·s²/m²).
    pub drag_quadratic: [f64; 3],
    /// Rotational drag per body axis (N·m·s/rad).
    pub drag_rotational: [f64; 3],
    /// Motor time constant `τ_m` (s); 0 means the rotors follow their command at once.
    pub motor_time_constant: f64,
    /// Lowest rotor speed (rpm).
    pub rpm_min: f64,
    /// Highest rotor speed (rpm).
    pub rpm_max: f64,
}

/// Gravity, air and ground.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Environment {
    /// Gravitational acceleration `g` (m/s²).
    pub gravity: f64,
    /// Air density `ρ_a` (kg/m³).
    pub air_density: f64,
    /// Ground contact at `z = 0`: the vehicle rests on it and never falls through.
    pub ground: bool,
}
