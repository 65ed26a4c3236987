//! The `paper` preset: every parameter with its source — `paper` (printed in the paper),
//! `assumed` (lost with the empty Table 2: plausible values for a ~450 mm tethered
//! quadrotor with a power tether), or `derived` (from the open-loop hover equilibrium at
//! 10,800 rpm and 100 m, docs/model.md §10).

use crate::rotors::RPM_TO_RAD_S;

/// Standard gravity (m/s²), assumed.
pub const GRAVITY: f64 = 9.81;
/// ISA sea-level air density (kg/m³), assumed.
pub const AIR_DENSITY: f64 = 1.225;
/// Vehicle mass (kg), assumed: an X450-class airframe with tether electronics; docs/model.md §10
/// notes that Table 1's rows imply 1.6–4.4 kg.
pub const MASS: f64 = 1.8;
/// Table 1 inertias (kg·m²), paper.
pub const INERTIA: [f64; 3] = [0.287, 0.314, 0.147];
/// Hub-to-centre distance (m), assumed: 450 mm motor-to-motor diagonal.
pub const ARM: f64 = 0.225;
/// Propeller radius (m), paper (Case 3 scenario 1).
pub const RADIUS: f64 = 0.226;
/// Hover rotor speed (rpm), paper (Case 1).
pub const HOVER_RPM: f64 = 10_800.0;
/// Hover altitude (m), paper (Case 1).
pub const HOVER_ALTITUDE: f64 = 100.0;
/// Yaw-moment to thrust ratio `k_M / k_F` (m), assumed: typical of fixed-pitch propellers.
pub const MOMENT_ARM: f64 = 0.02;
/// Cable density (kg/m³), assumed: copper cores, optical fibre, aramid braid and Teflon.
pub const CABLE_DENSITY: f64 = 2000.0;
/// Cable cross-section (m²), assumed: 3 mm outer diameter (two 0.75 mm² cores + fibre).
pub const CABLE_SECTION: f64 = std::f64::consts::PI * 1.5e-3 * 1.5e-3;

/// `C_T` such that four rotors at 10,800 rpm hold the vehicle and 100 m of hanging cable
/// (derived): `4 ρ_a C_T π R⁴ Ω² = m g + λ h`.
pub fn thrust_coefficient() -> f64 {
    let lambda = CABLE_DENSITY * CABLE_SECTION * GRAVITY;
    let w = HOVER_RPM * RPM_TO_RAD_S;
    (MASS * GRAVITY + lambda * HOVER_ALTITUDE)
        / (4.0 * AIR_DENSITY * std::f64::consts::PI * RADIUS.powi(4) * w * w)
}

/// `C_M` from `C_T` and the assumed moment arm: `k_M/k_F = R C_M / C_T`.
pub fn moment_coefficient() -> f64 {
    thrust_coefficient() * MOMENT_ARM / RADIUS
}

use super::{
    CableFile, ControllerFile, DrydenFile, FixedLengthFile, InitialFile, PhaseFile, RotorsFile,
    ScenarioFile, SensorsFile, SimFile, TetherFile, WinchFile, WindFile,
};
use crate::vehicle::{Environment, Vehicle};

/// A named window `start..end` (s).
fn phase(name: &str, start: f64, end: f64) -> PhaseFile {
    PhaseFile {
        name: name.into(),
        start,
        end,
    }
}

/// The paper's Case 1 flight: takeoff with the rotors ramped 0 → 10,800 rpm, hover at the
/// open-loop equilibrium of 100 m, landing.
pub fn paper() -> ScenarioFile {
    let hover = [HOVER_RPM; 4];
    let row = |t: f64, rpm: [f64; 4]| vec![t, rpm[0], rpm[1], rpm[2], rpm[3]];
    ScenarioFile {
        environment: Environment {
            gravity: GRAVITY,
            air_density: AIR_DENSITY,
            ground: true,
        },
        vehicle: Vehicle {
            mass: MASS,
            inertia: INERTIA,
            arm_length: ARM,
            rotor_radius: RADIUS,
            thrust_coefficient: thrust_coefficient(),
            moment_coefficient: moment_coefficient(),
            drag_linear: [0.25, 0.25, 0.5],
            drag_quadratic: [0.05, 0.05, 0.1],
            drag_rotational: [0.01, 0.01, 0.02],
            motor_time_constant: 0.0,
            rpm_min: 0.0,
            rpm_max: 12000.0,
        },
        tether: TetherFile::PaperCatenary(CableFile {
            density: CABLE_DENSITY,
            section_area: CABLE_SECTION,
        }),
        wind: WindFile::default(),
        rotors: Some(RotorsFile {
            schedule: vec![
                row(0.0, [0.0; 4]),
                row(20.0, hover),
                row(90.0, hover),
                row(110.0, [7600.0; 4]),
                row(130.0, [0.0; 4]),
            ],
        }),
        controller: None,
        sensors: None,
        winch: None,
        initial: InitialFile {
            state: vec![0.0; 12],
        },
        sim: SimFile {
            duration: 140.0,
            dt: 0.002,
            output_dt: 0.05,
            integrator: Default::default(),
        },
        phase: vec![
            phase("takeoff", 0.0, 60.0),
            phase("hover", 60.0, 90.0),
            phase("landing", 90.0, 140.0),
        ],
    }
}

/// The paper's flight tests (section 5.3, Tests 1–2) flown by the cascade PID of Fig. 16:
/// takeoff to 100 m in 20 s (Test 1), hover with a yaw turn at 46–55 s (Test 2), landing
/// at 93–113 s, in light Dryden turbulence with sensor noise; vehicle, tether and air as in
/// [`paper`].
pub fn paper_flight() -> ScenarioFile {
    let base = paper();
    ScenarioFile {
        wind: WindFile {
            dryden: Some(DrydenFile {
                w20: 7.7,
                altitude: 100.0,
                airspeed: Some(5.0),
            }),
            ..base.wind
        },
        rotors: None,
        controller: Some(ControllerFile {
            // The landing descends at 7 m/s to 8 m, slows to 1.6 m/s by 1.6 m and touches
            // down at under 0.5 m/s.
            setpoints: vec![
                vec![0.0, 0.0, 0.0, 0.0, 0.0],
                vec![20.0, 0.0, 0.0, 100.0, 0.0],
                vec![46.0, 0.0, 0.0, 100.0, 0.0],
                vec![55.0, 0.0, 0.0, 100.0, 1.0],
                vec![93.0, 0.0, 0.0, 100.0, 1.0],
                vec![106.0, 0.0, 0.0, 8.0, 1.0],
                vec![110.0, 0.0, 0.0, 1.6, 1.0],
                vec![114.5, 0.0, 0.0, -0.5, 1.0],
            ],
            smoothing: Some(2.0),
            position_kp: Some([1.0, 1.0, 2.0]),
            position_ki: Some([0.2, 0.2, 1.0]),
            position_kd: Some([2.0, 2.0, 3.0]),
            integral_limit: Some([20.0, 20.0, 20.0]),
            attitude_kp: Some([36.0, 36.0, 9.0]),
            attitude_ki: Some([0.0, 0.0, 0.0]),
            attitude_kd: Some([12.0, 12.0, 6.0]),
            max_tilt: Some(0.35),
        }),
        sensors: Some(SensorsFile {
            position_noise: 0.02,
            attitude_noise: 0.002,
            rate: 50.0,
            seed: 7,
        }),
        sim: SimFile {
            duration: 120.0,
            dt: 0.002,
            output_dt: 0.02,
            integrator: Default::default(),
        },
        phase: vec![
            phase("takeoff", 0.0, 20.0),
            phase("hover", 25.0, 45.0),
            phase("yaw", 46.0, 55.0),
            phase("landing", 93.0, 113.0),
        ],
        ..base
    }
}

/// How far the pad of `paper-flight-winch` is from the winch (m).
pub const WINCH_PAD: f64 = 3.0;

/// The tension `paper-flight-winch`'s winch holds at its load cell (N).
pub const WINCH_TENSION: f64 = 2.0;

/// [`paper_flight`] with the cable paid out by a winch (docs/model.md §4.5): the elastic
/// catenary (EA = 2e5 N) whose length is the drum's state, under a PID tension loop on
/// the winch's load cell holding 2 N. The pad is [`WINCH_PAD`] from the winch (a drone
/// standing on the winch would have it reel the cable in to its end), so the flight's
/// setpoints are shifted there; the cable starts lying straight on the ground at the
/// setpoint's tension (a slack cable would be reeled in and snap taut against the drone).
/// The drum (r = 5 cm, J = 0.005 kg·m²: 2 kg at the cable) and the default gains
/// (`k_p` = 2, `k_i` = 10 1/s, `k_d` = 0.05 s) give the loop at the hover, where the 2 N at
/// the winch leave the cable's lower part sagging (`k = −∂T_w/∂L` ≈ 105 N/m, not
/// `EA/L` = 2,000 N/m), the roots −89 ± 12i and −0.93 ± 2.37i 1/s (docs/model.md §4.5):
/// stable and damped (ζ = 0.37 on the slow pair, the integral's), the slow pair about
/// as fast as the vehicle's position loop. `examples/winch_gains.toml` sweeps the gains.
pub fn paper_flight_winch() -> ScenarioFile {
    let base = paper_flight();
    let mut controller = base
        .controller
        .clone()
        .expect("paper-flight has a controller");
    for row in &mut controller.setpoints {
        row[1] = WINCH_PAD;
    }
    let mut initial = base.initial.clone();
    initial.state[0] = WINCH_PAD;
    ScenarioFile {
        tether: TetherFile::FixedLength(FixedLengthFile {
            cable: CableFile {
                density: CABLE_DENSITY,
                section_area: CABLE_SECTION,
            },
            length: WINCH_PAD / (1.0 + WINCH_TENSION / 2e5),
            stiffness: 2e5,
        }),
        controller: Some(controller),
        winch: Some(WinchFile::new(WINCH_TENSION)),
        initial,
        ..base
    }
}

/// Where each value of the presets comes from, by dotted key.
pub const SOURCES: &[(&str, &str)] = &[
    ("environment.gravity", "assumed: standard gravity"),
    ("environment.air_density", "assumed: ISA sea level"),
    (
        "vehicle.mass",
        "assumed: X450 class (Table 1's rows imply 1.6–4.4 kg)",
    ),
    ("vehicle.inertia", "paper: Table 1"),
    (
        "vehicle.arm_length",
        "assumed: 450 mm motor-to-motor diagonal",
    ),
    ("vehicle.rotor_radius", "paper: Case 3, scenario 1"),
    (
        "vehicle.thrust_coefficient",
        "derived: 4 ρ_a C_T π R⁴ Ω² = m g + λ h at 10,800 rpm, 100 m",
    ),
    ("vehicle.moment_coefficient", "assumed: k_M/k_F = 0.02 m"),
    ("vehicle.drag_linear", "assumed"),
    ("vehicle.drag_quadratic", "assumed"),
    ("vehicle.drag_rotational", "assumed"),
    ("vehicle.motor_time_constant", "as in the paper"),
    ("vehicle.rpm_max", "assumed"),
    ("tether.density", "assumed (the paper's ρ)"),
    (
        "tether.section_area",
        "assumed: 3 mm diameter (the paper's s)",
    ),
    ("rotors.schedule", "paper: Case 1"),
    ("controller.setpoints", "paper: section 5.3, Tests 1–2"),
    ("sensors.position_noise", "assumed: RTK-class GNSS"),
    ("wind.dryden.w20", "assumed: light turbulence"),
];

/// The preset's introduction, printed above its keys.
fn header(name: &str) -> Option<&'static str> {
    match name {
        "paper" => Some(
            "tetherlyap scenario: the `paper` preset — Case 1 of the paper: takeoff with the rotors
ramped 0 → 10,800 rpm, hover at the open-loop equilibrium of 100 m, landing.",
        ),
        "paper-flight" => Some(
            "tetherlyap scenario: the `paper-flight` preset — the paper's flight tests (section 5.3)
flown by the cascade PID of Fig. 16: takeoff to 100 m in 20 s (Test 1), hover with a yaw
turn at 46–55 s (Test 2), landing at 93–113 s; light Dryden turbulence, sensor noise.
Vehicle, tether and air as in the `paper` preset (see `tetherlyap preset paper`).",
        ),
        "paper-flight-winch" => Some(
            "tetherlyap scenario: the `paper-flight-winch` preset — the `paper-flight` flight with the
cable paid out by a winch: the elastic catenary (EA = 2e5 N) whose length is the drum's
state, under a PID tension loop holding 2 N at the winch (docs/model.md §4.5). The pad
is 3 m from the winch; the cable starts straight on the ground at the setpoint's tension.",
        ),
        _ => None,
    }
}

/// What every commented scenario says about its units and sources.
pub const LEGEND: &str =
    "Units are SI, angles in radians, rotor speeds in rpm. Each value names its source:
  paper       printed in the paper
  assumed     lost with the paper's empty Table 2; a plausible value for a ~450 mm
              tethered quadrotor with a power tether
  derived     computed from the others (docs/model.md §10)
  identified  fitted to bench data (`tetherlyap identify`)";

/// Names of the built-in presets.
pub const NAMES: [&str; 3] = ["paper", "paper-flight", "paper-flight-winch"];

/// A preset by name as typed values.
pub fn by_name(name: &str) -> Option<ScenarioFile> {
    match name {
        "paper" => Some(paper()),
        "paper-flight" => Some(paper_flight()),
        "paper-flight-winch" => Some(paper_flight_winch()),
        _ => None,
    }
}

/// A preset by name as commented TOML: every key with its unit, meaning and source.
pub fn commented(name: &str) -> Option<String> {
    let file = by_name(name)?;
    let head = format!("{}\n{LEGEND}", header(name)?);
    Some(super::commented::commented_toml(&file, &head, SOURCES))
}
