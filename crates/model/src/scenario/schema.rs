//! The scenario file format: every key, its unit and its default (the paper preset).

use crate::vehicle::{Environment, Vehicle};
use serde::Deserialize;

/// A whole scenario file.
#[derive(Debug, Clone, Deserialize)]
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
    /// `[rotors]`.
    pub rotors: RotorsFile,
    /// `[initial]`.
    pub initial: InitialFile,
    /// `[sim]`.
    pub sim: SimFile,
    /// `[[phase]]` tables.
    #[serde(default)]
    pub phase: Vec<PhaseFile>,
}

/// `[tether]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TetherFile {
    /// `none`, `paper-catenary`, `constant-tension`, `fixed-length` or `lumped-mass`.
    pub model: String,
    /// Cable density ρ (kg/m³).
    pub density: f64,
    /// Cable cross-section s (m²).
    pub section_area: f64,
    /// Tension held at the drone (N), `constant-tension`.
    pub tension: Option<f64>,
    /// Paid-out length (m), `fixed-length` and `lumped-mass`.
    pub length: Option<f64>,
    /// Axial stiffness EA (N), `fixed-length` and `lumped-mass`.
    pub stiffness: Option<f64>,
    /// Number of nodes, `lumped-mass`.
    pub nodes: Option<usize>,
    /// Damping ratio of a segment's axial mode, `lumped-mass` (default 0.3).
    pub damping_ratio: Option<f64>,
}

/// `[wind]`.
#[derive(Debug, Clone, Deserialize)]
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
    pub gust: Option<GustFile>,
    /// `[wind.dryden]`: Dryden turbulence.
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
#[derive(Debug, Clone, Deserialize)]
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
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DrydenFile {
    /// Wind speed at 20 ft (m/s): 7.7 light, 15.4 moderate, 23 severe.
    pub w20: f64,
    /// Altitude for the scale lengths (m).
    #[serde(default = "hundred")]
    pub altitude: f64,
    /// Speed advecting the turbulence (m/s); default: the steady wind speed, at least 1.
    pub airspeed: Option<f64>,
}

fn hundred() -> f64 {
    100.0
}

/// `[rotors]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotorsFile {
    /// Rows `[t (s), rpm1, rpm2, rpm3, rpm4]`, linear between rows, held after the last.
    pub schedule: Vec<Vec<f64>>,
}

/// `[initial]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialFile {
    /// `[x y z φ θ ψ u v w p q r]` (m, rad, m/s, rad/s).
    pub state: Vec<f64>,
}

/// `[sim]`.
#[derive(Debug, Clone, Deserialize)]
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
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseFile {
    /// Name.
    pub name: String,
    /// Start (s).
    pub start: f64,
    /// End (s).
    pub end: f64,
}
