//! The scenario file format: every key, its unit and its default (the paper preset).

use crate::vehicle::{Environment, Vehicle};
use serde::{Deserialize, Serialize};

/// A whole scenario file.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// `[environment]`.
    pub environment: Environment,
    /// `[vehicle]`.
    pub vehicle: Vehicle,
    /// `[tether]`.
    pub tether: TetherFile,
    /// `[wind]` (default: calm air).
    #[serde(default)]
    pub wind: WindFile,
    /// `[rotors]` (open loop; not with `[controller]`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rotors: Option<RotorsFile>,
    /// `[controller]`: the cascade PID flight controller closes the loop.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub controller: Option<ControllerFile>,
    /// `[sensors]`: noise on the measured position and attitude.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sensors: Option<SensorsFile>,
    /// `[initial]`.
    pub initial: InitialFile,
    /// `[sim]`.
    pub sim: SimFile,
    /// `[[phase]]` tables.
    #[serde(default)]
    pub phase: Vec<PhaseFile>,
}

/// `[tether]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TetherFile {
    /// `none`, `paper-catenary`, `constant-tension`, `fixed-length` or `lumped-mass`.
    pub model: String,
    /// Cable density ρ (kg/m³).
    pub density: f64,
    /// Cable cross-section s (m²).
    pub section_area: f64,
    /// Tension held at the drone (N), `constant-tension`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tension: Option<f64>,
    /// Paid-out length (m), `fixed-length` and `lumped-mass`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub length: Option<f64>,
    /// Axial stiffness EA (N), `fixed-length` and `lumped-mass`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<f64>,
    /// Number of nodes, `lumped-mass`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nodes: Option<usize>,
    /// Damping ratio of a segment's axial mode, `lumped-mass` (default 0.3).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damping_ratio: Option<f64>,
}

/// `[wind]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct WindFile {
    /// Steady wind in E (m/s).
    #[serde(default)]
    pub steady: [f64; 3],
    /// Per-axis gains `k` of eq. 31.
    #[serde(default = "ones")]
    pub k: [f64; 3],
    /// Seed of the turbulence.
    #[serde(default = "one_seed")]
    pub seed: u64,
    /// `[wind.gust]`: a discrete 1-cosine gust.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gust: Option<GustFile>,
    /// `[wind.dryden]`: Dryden turbulence.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dryden: Option<DrydenFile>,
}

impl Default for WindFile {
    fn default() -> Self {
        Self {
            steady: [0.0; 3],
            k: ones(),
            seed: one_seed(),
            gust: None,
            dryden: None,
        }
    }
}

fn ones() -> [f64; 3] {
    [1.0; 3]
}

fn one_seed() -> u64 {
    1
}

/// `[wind.gust]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct GustFile {
    /// Start (s).
    pub start: f64,
    /// Duration (s).
    pub duration: f64,
    /// Peak velocity in E (m/s).
    pub amplitude: [f64; 3],
}

/// `[wind.dryden]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DrydenFile {
    /// Wind speed at 20 ft (m/s): 7.7 light, 15.4 moderate, 23 severe.
    pub w20: f64,
    /// Altitude for the scale lengths (m).
    #[serde(default = "hundred")]
    pub altitude: f64,
    /// Speed advecting the turbulence (m/s); default: the steady wind speed, at least 1.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub airspeed: Option<f64>,
}

fn hundred() -> f64 {
    100.0
}

/// `[rotors]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RotorsFile {
    /// Rows `[t (s), rpm1, rpm2, rpm3, rpm4]`, linear between rows, held after the last.
    pub schedule: Vec<Vec<f64>>,
}

/// `[controller]`: gains per unit mass and inertia; each defaults to
/// [`crate::controller::Gains::default`].
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerFile {
    /// Rows `[t (s), x, y, z (m), ψ (rad)]`, linear between rows, held after the last.
    pub setpoints: Vec<Vec<f64>>,
    /// Position proportional gain `[x, y, z]` (1/s²).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub position_kp: Option<[f64; 3]>,
    /// Position integral gain (1/s³).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub position_ki: Option<[f64; 3]>,
    /// Velocity gain (1/s).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub position_kd: Option<[f64; 3]>,
    /// Bound on each position integral (m·s).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub integral_limit: Option<[f64; 3]>,
    /// Attitude proportional gain `[φ, θ, ψ]` (1/s²).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub attitude_kp: Option<[f64; 3]>,
    /// Attitude integral gain (1/s³).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub attitude_ki: Option<[f64; 3]>,
    /// Body-rate gain `[p, q, r]` (1/s).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub attitude_kd: Option<[f64; 3]>,
    /// Largest commanded roll or pitch (rad).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_tilt: Option<f64>,
    /// Moving-average window of the setpoint schedule (s); 0 or absent = linear.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub smoothing: Option<f64>,
}

/// `[sensors]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SensorsFile {
    /// Standard deviation of each measured position coordinate (m).
    #[serde(default)]
    pub position_noise: f64,
    /// Standard deviation of each measured Euler angle (rad).
    #[serde(default)]
    pub attitude_noise: f64,
    /// Sensor rate (Hz).
    #[serde(default = "fifty")]
    pub rate: f64,
    /// Seed of the noise.
    #[serde(default = "one_seed")]
    pub seed: u64,
}

fn fifty() -> f64 {
    50.0
}

/// `[initial]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct InitialFile {
    /// `[x y z φ θ ψ u v w p q r]` (m, rad, m/s, rad/s).
    pub state: Vec<f64>,
}

/// `[sim]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SimFile {
    /// Simulated time (s).
    pub duration: f64,
    /// RK4 step (s).
    pub dt: f64,
    /// Output interval (s), a multiple of `dt`.
    pub output_dt: f64,
}

/// `[[phase]]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseFile {
    /// Name.
    pub name: String,
    /// Start (s).
    pub start: f64,
    /// End (s).
    pub end: f64,
}
