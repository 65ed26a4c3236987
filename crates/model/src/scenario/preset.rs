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

/// The full, commented scenario file of the paper's Case 1 flight.
pub fn paper() -> String {
    let ct = thrust_coefficient();
    let cm = moment_coefficient();
    let [ixx, iyy, izz] = INERTIA;
    format!(
        r#"# tetherlyap scenario: the `paper` preset — Case 1 of the paper: takeoff with the rotors
# ramped 0 → 10,800 rpm, hover at the open-loop equilibrium of 100 m, landing.
# Units are SI, angles in radians, rotor speeds in rpm. Each value names its source:
#   paper   printed in the paper
#   assumed lost with the paper's empty Table 2; a plausible value for a ~450 mm
#           tethered quadrotor with a power tether
#   derived computed from the others (docs/model.md §10)

[environment]
gravity = {GRAVITY}            # m/s²     assumed: standard gravity
air_density = {AIR_DENSITY}       # kg/m³    assumed: ISA sea level
ground = true              # ground contact at z = 0: rest until the thrust lifts off

[vehicle]
mass = {MASS}                 # kg       assumed: X450 class (Table 1's rows imply 1.6–4.4 kg)
inertia = [{ixx}, {iyy}, {izz}]   # kg·m²  paper: Table 1 (Ixx, Iyy, Izz)
arm_length = {ARM}          # m        assumed: 450 mm motor-to-motor diagonal
rotor_radius = {RADIUS}        # m        paper: Case 3, scenario 1
thrust_coefficient = {ct:e}   # –   derived: 4 ρ_a C_T π R⁴ Ω² = m g + λ h at 10,800 rpm, 100 m
moment_coefficient = {cm:e}   # –   assumed: k_M/k_F = {MOMENT_ARM} m
drag_linear = [0.25, 0.25, 0.5]        # N·s/m     assumed (body x, y, z)
drag_quadratic = [0.05, 0.05, 0.1]     # N·s²/m²   assumed
drag_rotational = [0.01, 0.01, 0.02]   # N·m·s/rad assumed
motor_time_constant = 0.0  # s        0 = rotors follow their command (as in the paper)
rpm_min = 0.0              # rpm
rpm_max = 12000.0          # rpm      assumed

[tether]
model = "paper-catenary"   # none | paper-catenary | constant-tension | fixed-length | lumped-mass
density = {CABLE_DENSITY}          # kg/m³    assumed (the paper's ρ)
section_area = {CABLE_SECTION:e}   # m²  assumed: 3 mm diameter (the paper's s)
# tension = 50.0           # N        constant-tension: tension held at the drone
# length = 120.0           # m        fixed-length / lumped-mass: paid-out length
# stiffness = 2.0e5        # N        fixed-length / lumped-mass: axial stiffness EA
# nodes = 10               #          lumped-mass: number of point masses

[wind]                     # W = diag(k) (steady + gust + turbulence), E frame
steady = [0.0, 0.0, 0.0]   # m/s
k = [1.0, 1.0, 1.0]        # –        eq. 31 gains
seed = 1                   #          turbulence seed
# [wind.gust]              # discrete 1-cosine gust
# start = 60.0             # s
# duration = 4.0           # s
# amplitude = [6.0, 6.0, 0.0]   # m/s, peak
# [wind.dryden]            # MIL-F-8785C low-altitude Dryden turbulence
# w20 = 7.7                # m/s      wind at 20 ft: 7.7 light, 15.4 moderate, 23 severe
# altitude = 100.0         # m        for the scale lengths
# airspeed = 5.0           # m/s      speed advecting the turbulence

[rotors]                   # [t (s), rpm1, rpm2, rpm3, rpm4]: linear between rows, held after
schedule = [
  [0.0, 0.0, 0.0, 0.0, 0.0],
  [20.0, 10800.0, 10800.0, 10800.0, 10800.0],
  [90.0, 10800.0, 10800.0, 10800.0, 10800.0],
  [110.0, 7600.0, 7600.0, 7600.0, 7600.0],
  [130.0, 0.0, 0.0, 0.0, 0.0],
]

[initial]                  # [x y z φ θ ψ u v w p q r]: on the ground above the winch
state = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]

[sim]
duration = 140.0           # s
dt = 0.002                 # s        RK4 step
output_dt = 0.05           # s        output interval (a multiple of dt)

[[phase]]
name = "takeoff"
start = 0.0
end = 60.0

[[phase]]
name = "hover"
start = 60.0
end = 90.0

[[phase]]
name = "landing"
start = 90.0
end = 140.0
"#
    )
}

/// The `paper-flight` preset: the paper's flight tests (section 5.3, Tests 1–2) flown by
/// the cascade PID — takeoff to 100 m in 20 s, hover, a yaw turn at 46–55 s, landing at
/// 93–113 s — in light Dryden turbulence with sensor noise; vehicle, tether and air as in
/// `paper`.
pub fn paper_flight() -> String {
    let base = paper();
    let start = base.find("[environment]").expect("preset layout");
    let end = base.find("[rotors]").expect("preset layout");
    let body = base[start..end].replace(
        "# [wind.dryden]            # MIL-F-8785C low-altitude Dryden turbulence\n# w20 = 7.7 ",
        "[wind.dryden]              # MIL-F-8785C low-altitude Dryden turbulence\nw20 = 7.7   ",
    );
    let body = body
        .replace("# altitude = 100.0 ", "altitude = 100.0   ")
        .replace("# airspeed = 5.0 ", "airspeed = 5.0   ");
    format!(
        r#"# tetherlyap scenario: the `paper-flight` preset — the paper's flight tests (section 5.3)
# flown by the cascade PID of Fig. 16: takeoff to 100 m in 20 s (Test 1), hover with a yaw
# turn at 46–55 s (Test 2), landing at 93–113 s; light Dryden turbulence, sensor noise.
# Vehicle, tether and air as in the `paper` preset (see `tetherlyap preset paper`).

{body}[controller]                 # cascade PID; gains per unit mass and inertia
# rows [t (s), x, y, z (m), ψ (rad)]: linear between rows, held after the last; the landing
# descends at 7 m/s to 8 m, slows to 1.6 m/s by 1.6 m and touches down at under 0.5 m/s
setpoints = [
  [0.0, 0.0, 0.0, 0.0, 0.0],
  [20.0, 0.0, 0.0, 100.0, 0.0],
  [46.0, 0.0, 0.0, 100.0, 0.0],
  [55.0, 0.0, 0.0, 100.0, 1.0],
  [93.0, 0.0, 0.0, 100.0, 1.0],
  [106.0, 0.0, 0.0, 8.0, 1.0],
  [110.0, 0.0, 0.0, 1.6, 1.0],
  [114.5, 0.0, 0.0, -0.5, 1.0],
]
smoothing = 2.0                  # s        moving average of the schedule: corners flown
                                 #          at constant acceleration, fed forward
position_kp = [1.0, 1.0, 2.0]    # 1/s²     acceleration per m of position error
position_ki = [0.2, 0.2, 1.0]    # 1/s³     takes up the cable weight during the climb
position_kd = [2.0, 2.0, 3.0]    # 1/s      acceleration per m/s of velocity error
integral_limit = [20.0, 20.0, 20.0]  # m·s  anti-windup bound on each position integral
attitude_kp = [36.0, 36.0, 9.0]  # 1/s²     angular acceleration per rad of attitude error
attitude_ki = [0.0, 0.0, 0.0]    # 1/s³     0: no attitude integrator states
attitude_kd = [12.0, 12.0, 6.0]  # 1/s      angular acceleration per rad/s of body rate
max_tilt = 0.35                  # rad      largest commanded roll or pitch

[sensors]                        # what the controller sees and the flight log records
position_noise = 0.02            # m        1σ per coordinate (RTK-class GNSS)
attitude_noise = 0.002           # rad      1σ per Euler angle
rate = 50.0                      # Hz       a new sample every 20 ms, held in between
seed = 7

[initial]                  # [x y z φ θ ψ u v w p q r]: on the ground above the winch
state = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]

[sim]
duration = 120.0           # s
dt = 0.002                 # s        RK4 step
output_dt = 0.02           # s        output interval: the 50 Hz of the sensors

[[phase]]
name = "takeoff"
start = 0.0
end = 20.0

[[phase]]
name = "hover"
start = 25.0
end = 45.0

[[phase]]
name = "yaw"
start = 46.0
end = 55.0

[[phase]]
name = "landing"
start = 93.0
end = 113.0
"#
    )
}

/// Names of the built-in presets.
pub const NAMES: [&str; 2] = ["paper", "paper-flight"];

/// A preset's scenario text by name.
pub fn by_name(name: &str) -> Option<String> {
    match name {
        "paper" => Some(paper()),
        "paper-flight" => Some(paper_flight()),
        _ => None,
    }
}
