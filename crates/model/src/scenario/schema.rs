//! The scenario file format: every key, its unit and its default (the paper preset).

use crate::tether::GroundFriction;
use crate::vehicle::{Environment, Vehicle};
use serde::{Deserialize, Serialize};
use tetherlyap_numerics::FixedStep;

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
    /// `[winch]`: a motorised drum pays the cable out under a tension controller.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub winch: Option<WinchFile>,
    /// `[initial]`.
    pub initial: InitialFile,
    /// `[sim]`.
    pub sim: SimFile,
    /// `[[phase]]` tables.
    #[serde(default)]
    pub phase: Vec<PhaseFile>,
}

/// `[tether]`: `model = "…"` selects the cable model, each with its own keys
/// (docs/model.md §4). A key another model needs is refused with the model's name.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(tag = "model", rename_all = "kebab-case", try_from = "TetherTable")]
pub enum TetherFile {
    /// `none`: no cable.
    None,
    /// `paper-catenary`: the paper's catenary, vertex at the winch (eq. 17–20).
    PaperCatenary(CableFile),
    /// `constant-tension`: a winch holding a constant tension at the drone.
    ConstantTension(ConstantTensionFile),
    /// `fixed-length`: a fixed paid-out length, the elastic catenary through both ends.
    FixedLength(FixedLengthFile),
    /// `lumped-mass`: a dynamic chain of point masses (adds 6 states per node).
    LumpedMass(LumpedMassFile),
    /// `straight-line`: ArduPilot SITL's tether (a straight line, a spring–damper beyond
    /// its length).
    StraightLine(StraightLineFile),
}

impl TetherFile {
    /// The model's name, as `model = "…"` spells it.
    pub fn model_name(&self) -> &'static str {
        match self {
            TetherFile::None => "none",
            TetherFile::PaperCatenary(_) => "paper-catenary",
            TetherFile::ConstantTension(_) => "constant-tension",
            TetherFile::FixedLength(_) => "fixed-length",
            TetherFile::LumpedMass(_) => "lumped-mass",
            TetherFile::StraightLine(_) => "straight-line",
        }
    }

    /// The cable's material, if there is a cable.
    pub fn cable(&self) -> Option<&CableFile> {
        match self {
            TetherFile::None => None,
            TetherFile::PaperCatenary(c) => Some(c),
            TetherFile::ConstantTension(c) => Some(&c.cable),
            TetherFile::FixedLength(c) => Some(&c.cable),
            TetherFile::LumpedMass(c) => Some(&c.cable),
            TetherFile::StraightLine(c) => Some(&c.cable),
        }
    }
}

/// The cable's material: its weight per metre is `λ = ρ s g`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CableFile {
    /// Cable density ρ (kg/m³).
    pub density: f64,
    /// Cable cross-section s (m²).
    pub section_area: f64,
}

/// `model = "constant-tension"`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ConstantTensionFile {
    /// The cable's material.
    #[serde(flatten)]
    pub cable: CableFile,
    /// Tension held at the drone (N).
    pub tension: f64,
}

/// `model = "fixed-length"`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FixedLengthFile {
    /// The cable's material.
    #[serde(flatten)]
    pub cable: CableFile,
    /// Unstretched paid-out length L0 (m).
    pub length: f64,
    /// Axial stiffness EA (N).
    pub stiffness: f64,
}

/// `model = "straight-line"`: ArduPilot SITL's `SIM_TETH_*` (docs/model.md §4.6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StraightLineFile {
    /// The cable's material (`SIM_TETH_DENSITY` = density × section area, kg/m).
    #[serde(flatten)]
    pub cable: CableFile,
    /// The line's length beyond which the spring acts (m; `SIM_TETH_LINELEN`).
    pub length: f64,
    /// Spring constant beyond the length (N/m; `SIM_TETH_SPGCNST`, default 100).
    pub spring_constant: f64,
    /// Damping constant on the stretch rate (N·s/m; `SIM_TETH_DMPCNST`, default 10).
    pub damping_constant: f64,
}

/// `model = "lumped-mass"`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LumpedMassFile {
    /// The cable's material.
    #[serde(flatten)]
    pub cable: CableFile,
    /// Unstretched paid-out length L0 (m).
    pub length: f64,
    /// Axial stiffness EA (N).
    pub stiffness: f64,
    /// Number of point masses.
    pub nodes: usize,
    /// Damping ratio of a segment's axial mode (default 0.3).
    pub damping_ratio: f64,
    /// Drag coefficient normal to the cable, on the projected area `D l` (default 1.2).
    pub cd_normal: f64,
    /// Drag coefficient along the cable, on the wetted area `π D l` (default 0.008).
    pub cd_tangential: f64,
    /// Whether the axial damper also acts in a slack segment and may push (MoorDyn's
    /// convention; default false: a slack segment carries no force, none ever pushes).
    pub slack_damping: bool,
    /// Coulomb friction coefficient of the ground across the cable (default 0: none;
    /// 0.35 on grass, 0.6 on concrete).
    pub ground_friction: f64,
    /// Coulomb friction coefficient of the ground along the cable (default 0).
    pub ground_friction_axial: f64,
    /// Transition speed of the ground friction's ramp (m/s; default 0.01).
    pub ground_friction_speed: f64,
}

impl LumpedMassFile {
    /// A chain of `nodes` point masses of `cable`, `length` (m) and `stiffness` (N), with
    /// the default damping ratio and drag coefficients, slack segments carrying nothing.
    pub fn new(cable: CableFile, length: f64, stiffness: f64, nodes: usize) -> Self {
        Self {
            cable,
            length,
            stiffness,
            nodes,
            damping_ratio: LUMPED_DAMPING_RATIO,
            cd_normal: CABLE_CD_NORMAL,
            cd_tangential: CABLE_CD_TANGENTIAL,
            slack_damping: false,
            ground_friction: GroundFriction::DEFAULT.transverse,
            ground_friction_axial: GroundFriction::DEFAULT.axial,
            ground_friction_speed: GroundFriction::DEFAULT.speed,
        }
    }
}

/// Default damping ratio of a lumped-mass segment.
pub const LUMPED_DAMPING_RATIO: f64 = 0.3;

/// Default normal drag coefficient of a cable (a cylinder in cross-flow).
pub const CABLE_CD_NORMAL: f64 = 1.2;

/// Default tangential (skin-friction) drag coefficient of a cable.
pub const CABLE_CD_TANGENTIAL: f64 = 0.008;

/// `[tether]` as written, every key optional: what the file says before the model's
/// variant is chosen (the serde layer only; its errors name the key and the model).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TetherTable {
    model: String,
    density: Option<f64>,
    section_area: Option<f64>,
    tension: Option<f64>,
    length: Option<f64>,
    stiffness: Option<f64>,
    nodes: Option<usize>,
    damping_ratio: Option<f64>,
    cd_normal: Option<f64>,
    cd_tangential: Option<f64>,
    slack_damping: Option<bool>,
    spring_constant: Option<f64>,
    damping_constant: Option<f64>,
    ground_friction: Option<f64>,
    ground_friction_axial: Option<f64>,
    ground_friction_speed: Option<f64>,
}

/// A `[tether]` table that names no model or mixes two models' keys: the dotted key and
/// what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{key}: {message}")]
pub struct TetherKeyError {
    /// Dotted key (`tether.tension`).
    pub key: String,
    /// What is wrong.
    pub message: String,
}

impl TryFrom<TetherTable> for TetherFile {
    type Error = TetherKeyError;

    fn try_from(t: TetherTable) -> Result<Self, TetherKeyError> {
        let model = t.model.as_str();
        let fail = |key: &str, message: String| TetherKeyError {
            key: format!("tether.{key}"),
            message,
        };
        let known =
            "none, paper-catenary, constant-tension, fixed-length, lumped-mass, straight-line";
        let required: &[&str] = match model {
            "none" => &[],
            "paper-catenary" => &["density", "section_area"],
            "constant-tension" => &["density", "section_area", "tension"],
            "fixed-length" | "lumped-mass" => &["density", "section_area", "length", "stiffness"],
            "straight-line" => &["density", "section_area", "length"],
            other => {
                return Err(fail(
                    "model",
                    format!("unknown model `{other}` (expected one of: {known})"),
                ));
            }
        };
        let optional: &[&str] = match model {
            // The cable's material may stay in the file when the cable is switched off.
            "none" => &["density", "section_area"],
            "lumped-mass" => &[
                "nodes",
                "damping_ratio",
                "cd_normal",
                "cd_tangential",
                "slack_damping",
                "ground_friction",
                "ground_friction_axial",
                "ground_friction_speed",
            ],
            "straight-line" => &["spring_constant", "damping_constant"],
            _ => &[],
        };
        let keys = [
            ("density", t.density.is_some()),
            ("section_area", t.section_area.is_some()),
            ("tension", t.tension.is_some()),
            ("length", t.length.is_some()),
            ("stiffness", t.stiffness.is_some()),
            ("nodes", t.nodes.is_some()),
            ("damping_ratio", t.damping_ratio.is_some()),
            ("cd_normal", t.cd_normal.is_some()),
            ("cd_tangential", t.cd_tangential.is_some()),
            ("slack_damping", t.slack_damping.is_some()),
            ("spring_constant", t.spring_constant.is_some()),
            ("damping_constant", t.damping_constant.is_some()),
            ("ground_friction", t.ground_friction.is_some()),
            ("ground_friction_axial", t.ground_friction_axial.is_some()),
            ("ground_friction_speed", t.ground_friction_speed.is_some()),
        ];
        for (key, present) in keys {
            if !present && required.contains(&key) {
                let what = match key {
                    "density" => "cable density ρ, kg/m³",
                    "section_area" => "cable cross-section s, m²",
                    "tension" => "tension held at the drone, N",
                    "length" => "paid-out length, m",
                    _ => "axial stiffness EA, N",
                };
                return Err(fail(key, format!("required by {model} ({what})")));
            }
            if present && !required.contains(&key) && !optional.contains(&key) {
                return Err(fail(
                    key,
                    format!("does not apply to tether.model = \"{model}\""),
                ));
            }
        }
        if model == "lumped-mass" && t.nodes.is_none() {
            return Err(fail(
                "nodes",
                "required by lumped-mass (number of point masses)".into(),
            ));
        }
        let cable = || CableFile {
            density: t.density.unwrap_or_default(),
            section_area: t.section_area.unwrap_or_default(),
        };
        let num = |v: Option<f64>| v.unwrap_or_default();
        Ok(match model {
            "none" => TetherFile::None,
            "paper-catenary" => TetherFile::PaperCatenary(cable()),
            "constant-tension" => TetherFile::ConstantTension(ConstantTensionFile {
                cable: cable(),
                tension: num(t.tension),
            }),
            "fixed-length" => TetherFile::FixedLength(FixedLengthFile {
                cable: cable(),
                length: num(t.length),
                stiffness: num(t.stiffness),
            }),
            "straight-line" => TetherFile::StraightLine(StraightLineFile {
                cable: cable(),
                length: num(t.length),
                spring_constant: t.spring_constant.unwrap_or(crate::tether::SITL_SPRING),
                damping_constant: t.damping_constant.unwrap_or(crate::tether::SITL_DAMPING),
            }),
            _ => TetherFile::LumpedMass(LumpedMassFile {
                cable: cable(),
                length: num(t.length),
                stiffness: num(t.stiffness),
                nodes: t.nodes.unwrap_or_default(),
                damping_ratio: t.damping_ratio.unwrap_or(LUMPED_DAMPING_RATIO),
                cd_normal: t.cd_normal.unwrap_or(CABLE_CD_NORMAL),
                cd_tangential: t.cd_tangential.unwrap_or(CABLE_CD_TANGENTIAL),
                slack_damping: t.slack_damping.unwrap_or(false),
                ground_friction: t
                    .ground_friction
                    .unwrap_or(GroundFriction::DEFAULT.transverse),
                ground_friction_axial: t
                    .ground_friction_axial
                    .unwrap_or(GroundFriction::DEFAULT.axial),
                ground_friction_speed: t
                    .ground_friction_speed
                    .unwrap_or(GroundFriction::DEFAULT.speed),
            }),
        })
    }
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

/// `[winch]`: the drum, its motor and its tension controller (docs/model.md §4.5); every
/// key but `tension` has a default ([`WinchFile::new`]).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct WinchFile {
    /// The tension setpoint: a number (N) or rows `[t (s), T (N)]`, linear between rows.
    pub tension: WinchSetpoint,
    /// Where the tension is measured: `winch` or `drone`.
    #[serde(default = "winch_sensor")]
    pub sensor: crate::winch::TensionSensor,
    /// Drum radius (m).
    #[serde(default = "winch_radius")]
    pub radius: f64,
    /// Inertia of the drum, wound cable and motor at the drum (kg·m²).
    #[serde(default = "winch_inertia")]
    pub inertia: f64,
    /// Motor torque limit (N·m).
    #[serde(default = "winch_torque_max")]
    pub torque_max: f64,
    /// The motor's no-load speed at the drum (rad/s).
    #[serde(default = "winch_speed_max")]
    pub speed_max: f64,
    /// Viscous friction (N·m·s/rad).
    #[serde(default = "winch_viscous")]
    pub viscous: f64,
    /// Coulomb friction (N·m).
    #[serde(default = "winch_coulomb")]
    pub coulomb: f64,
    /// Regularisation speed of the Coulomb friction (rad/s).
    #[serde(default = "winch_coulomb_speed")]
    pub coulomb_speed: f64,
    /// Shortest paid-out length, the cable's end at the drum (m).
    #[serde(default = "winch_length_min")]
    pub length_min: f64,
    /// Longest paid-out length, an empty drum (m).
    #[serde(default = "winch_length_max")]
    pub length_max: f64,
    /// Proportional gain (N per N).
    #[serde(default = "winch_kp")]
    pub kp: f64,
    /// Integral gain (1/s).
    #[serde(default = "winch_ki")]
    pub ki: f64,
    /// Derivative gain (s); 0 = no derivative term.
    #[serde(default = "winch_kd")]
    pub kd: f64,
    /// Time constant of the derivative's filter (s).
    #[serde(default = "winch_derivative_filter")]
    pub derivative_filter: f64,
    /// Whether the setpoint is fed forward.
    #[serde(default = "yes")]
    pub feedforward: bool,
    /// A locked drum (brake on): the length stays at `tether.length`.
    #[serde(default)]
    pub locked: bool,
}

/// `winch.tension`: constant or scheduled.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(untagged)]
pub enum WinchSetpoint {
    /// A constant setpoint (N).
    Constant(f64),
    /// Rows `[t (s), T (N)]`, linear between rows, held beyond.
    Schedule(Vec<Vec<f64>>),
}

impl WinchFile {
    /// A winch holding `tension` (N) at its load cell, every other key at its default.
    pub fn new(tension: f64) -> Self {
        Self {
            tension: WinchSetpoint::Constant(tension),
            sensor: winch_sensor(),
            radius: winch_radius(),
            inertia: winch_inertia(),
            torque_max: winch_torque_max(),
            speed_max: winch_speed_max(),
            viscous: winch_viscous(),
            coulomb: winch_coulomb(),
            coulomb_speed: winch_coulomb_speed(),
            length_min: winch_length_min(),
            length_max: winch_length_max(),
            kp: winch_kp(),
            ki: winch_ki(),
            kd: winch_kd(),
            derivative_filter: winch_derivative_filter(),
            feedforward: true,
            locked: false,
        }
    }
}

fn winch_sensor() -> crate::winch::TensionSensor {
    crate::winch::TensionSensor::Winch
}
fn winch_radius() -> f64 {
    0.05
}
fn winch_inertia() -> f64 {
    0.005
}
fn winch_torque_max() -> f64 {
    5.0
}
fn winch_speed_max() -> f64 {
    200.0
}
fn winch_viscous() -> f64 {
    0.002
}
fn winch_coulomb() -> f64 {
    0.02
}
fn winch_coulomb_speed() -> f64 {
    0.05
}
fn winch_length_min() -> f64 {
    0.5
}
fn winch_length_max() -> f64 {
    200.0
}
fn winch_kp() -> f64 {
    2.0
}
fn winch_ki() -> f64 {
    10.0
}
fn winch_kd() -> f64 {
    0.05
}
fn winch_derivative_filter() -> f64 {
    0.01
}
fn yes() -> bool {
    true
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
    /// Integration step (s).
    pub dt: f64,
    /// Output interval (s), a multiple of `dt`.
    pub output_dt: f64,
    /// The fixed-step integrator (`rk4`, the default, or `sdirk2` for a stiff cable).
    #[serde(default, skip_serializing_if = "FixedStep::is_default")]
    pub integrator: FixedStep,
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
