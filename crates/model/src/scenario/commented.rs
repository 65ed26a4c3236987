//! A scenario file as commented TOML: every key with its unit and meaning, and where a
//! value came from (`paper`, `assumed`, `derived`, `identified`), printed from the typed
//! [`ScenarioFile`] so that what is printed is what is run.

use super::ScenarioFile;

/// Every key a scenario file can hold: `(dotted key, unit, meaning)`. A table key as in
/// the file (`wind.dryden.w20`, `phase.name`).
pub const KEYS: &[(&str, &str, &str)] = &[
    ("environment.gravity", "m/s²", "gravity"),
    ("environment.air_density", "kg/m³", "air density ρ_a"),
    (
        "environment.ground",
        "",
        "ground contact at z = 0: rest until the thrust lifts off",
    ),
    ("vehicle.mass", "kg", "vehicle mass"),
    (
        "vehicle.inertia",
        "kg·m²",
        "principal inertias (Ixx, Iyy, Izz)",
    ),
    ("vehicle.arm_length", "m", "hub-to-centre distance"),
    ("vehicle.rotor_radius", "m", "propeller radius R"),
    ("vehicle.thrust_coefficient", "–", "C_T: k_F = ρ_a C_T π R⁴"),
    ("vehicle.moment_coefficient", "–", "C_M: k_M = ρ_a C_M π R⁵"),
    ("vehicle.drag_linear", "N·s/m", "linear drag (body x, y, z)"),
    (
        "vehicle.drag_quadratic",
        "N·s²/m²",
        "quadratic drag (body x, y, z)",
    ),
    (
        "vehicle.drag_rotational",
        "N·m·s/rad",
        "rotational drag (p, q, r)",
    ),
    (
        "vehicle.motor_time_constant",
        "s",
        "motor lag; 0 = rotors follow their command",
    ),
    ("vehicle.rpm_min", "rpm", "lowest rotor speed"),
    ("vehicle.rpm_max", "rpm", "highest rotor speed"),
    (
        "tether.model",
        "",
        "none | paper-catenary | constant-tension | fixed-length | lumped-mass | straight-line",
    ),
    ("tether.density", "kg/m³", "cable density ρ"),
    ("tether.section_area", "m²", "cable cross-section s"),
    ("tether.tension", "N", "tension held at the drone"),
    (
        "tether.length",
        "m",
        "unstretched paid-out length L0 (straight-line: the line's length)",
    ),
    ("tether.stiffness", "N", "axial stiffness EA"),
    ("tether.nodes", "", "number of point masses"),
    (
        "tether.damping_ratio",
        "–",
        "damping ratio of a segment's axial mode",
    ),
    (
        "tether.cd_normal",
        "–",
        "drag coefficient normal to the cable (on D l)",
    ),
    (
        "tether.cd_tangential",
        "–",
        "drag coefficient along the cable (on π D l)",
    ),
    (
        "tether.slack_damping",
        "",
        "axial damper also in slack segments, may push (MoorDyn's convention)",
    ),
    (
        "tether.ground_friction",
        "–",
        "ground's Coulomb friction across the cable: 0 none, 0.35 grass, 0.6 concrete",
    ),
    (
        "tether.ground_friction_axial",
        "–",
        "ground's Coulomb friction along the cable",
    ),
    (
        "tether.ground_friction_speed",
        "m/s",
        "speed below which the friction ramps up linearly (MoorDyn's 1/FricDamp)",
    ),
    (
        "tether.spring_constant",
        "N/m",
        "spring beyond the line's length (SITL's SIM_TETH_SPGCNST)",
    ),
    (
        "tether.damping_constant",
        "N·s/m",
        "damper on the stretch rate (SITL's SIM_TETH_DMPCNST)",
    ),
    ("wind.steady", "m/s", "steady wind in E"),
    (
        "wind.k",
        "–",
        "eq. 31 gains: W = diag(k) (steady + gust + turbulence)",
    ),
    ("wind.seed", "", "turbulence seed"),
    ("wind.gust.start", "s", "start of the 1-cosine gust"),
    ("wind.gust.duration", "s", "its duration"),
    ("wind.gust.amplitude", "m/s", "its peak velocity in E"),
    (
        "wind.dryden.w20",
        "m/s",
        "wind at 20 ft: 7.7 light, 15.4 moderate, 23 severe",
    ),
    (
        "wind.dryden.altitude",
        "m",
        "altitude for the scale lengths",
    ),
    (
        "wind.dryden.airspeed",
        "m/s",
        "speed advecting the turbulence",
    ),
    (
        "rotors.schedule",
        "",
        "rows [t (s), rpm1, rpm2, rpm3, rpm4]: linear between rows, held after the last",
    ),
    (
        "controller.setpoints",
        "",
        "rows [t (s), x, y, z (m), ψ (rad)]: linear between rows, held after the last",
    ),
    (
        "controller.smoothing",
        "s",
        "moving average of the setpoints: corners flown at constant acceleration, fed forward",
    ),
    (
        "controller.position_kp",
        "1/s²",
        "acceleration per m of position error",
    ),
    (
        "controller.position_ki",
        "1/s³",
        "acceleration per m·s of integrated error",
    ),
    (
        "controller.position_kd",
        "1/s",
        "acceleration per m/s of velocity error",
    ),
    (
        "controller.integral_limit",
        "m·s",
        "anti-windup bound on each position integral",
    ),
    (
        "controller.attitude_kp",
        "1/s²",
        "angular acceleration per rad of attitude error",
    ),
    (
        "controller.attitude_ki",
        "1/s³",
        "0: no attitude integrator states",
    ),
    (
        "controller.attitude_kd",
        "1/s",
        "angular acceleration per rad/s of body rate",
    ),
    (
        "controller.max_tilt",
        "rad",
        "largest commanded roll or pitch",
    ),
    ("sensors.position_noise", "m", "1σ per measured coordinate"),
    (
        "sensors.attitude_noise",
        "rad",
        "1σ per measured Euler angle",
    ),
    (
        "sensors.rate",
        "Hz",
        "a new sample every 1/rate, held in between",
    ),
    ("sensors.seed", "", "noise seed"),
    (
        "winch.tension",
        "N",
        "tension setpoint: a number, or rows [t (s), T (N)] linear between rows",
    ),
    (
        "winch.sensor",
        "",
        "where the tension is measured: winch (its load cell) | drone",
    ),
    ("winch.radius", "m", "drum radius r"),
    (
        "winch.inertia",
        "kg·m²",
        "drum, wound cable and motor at the drum J",
    ),
    ("winch.torque_max", "N·m", "motor torque limit"),
    (
        "winch.speed_max",
        "rad/s",
        "motor's no-load speed at the drum: less torque while driving faster",
    ),
    ("winch.viscous", "N·m·s/rad", "viscous friction"),
    (
        "winch.coulomb",
        "N·m",
        "Coulomb friction (tanh-regularised)",
    ),
    (
        "winch.coulomb_speed",
        "rad/s",
        "speed over which the Coulomb friction rises",
    ),
    (
        "winch.length_min",
        "m",
        "shortest paid-out length (the cable's end): an error, not a clamp",
    ),
    (
        "winch.length_max",
        "m",
        "longest paid-out length (an empty drum): an error, not a clamp",
    ),
    ("winch.kp", "N/N", "tension loop's proportional gain"),
    ("winch.ki", "1/s", "its integral gain"),
    (
        "winch.kd",
        "s",
        "its derivative gain (on the measurement); 0 = none",
    ),
    (
        "winch.derivative_filter",
        "s",
        "time constant of the derivative's filter",
    ),
    (
        "winch.feedforward",
        "",
        "the setpoint fed forward to the motor",
    ),
    (
        "winch.locked",
        "",
        "brake on: the length stays at tether.length",
    ),
    (
        "initial.state",
        "",
        "[x y z φ θ ψ u v w p q r] (m, rad, m/s, rad/s)",
    ),
    ("sim.duration", "s", "simulated time"),
    ("sim.dt", "s", "integration step"),
    (
        "sim.integrator",
        "",
        "rk4 (default) or sdirk2 (implicit, for a stiff cable)",
    ),
    ("sim.output_dt", "s", "output interval (a multiple of dt)"),
    ("phase.name", "", "a named window of the flight"),
    ("phase.start", "s", "start of the window"),
    (
        "phase.end",
        "s",
        "its end (a window past sim.duration is clipped, with a note)",
    ),
];

/// The keys a scenario file may leave out, with what they then are (TOML values where the
/// default is one; tested against the code's defaults). Every other key of a table that is
/// present is required; `wind`, `wind.gust`, `wind.dryden`, `sensors`, `winch` and `phase`
/// are optional tables, and a file has `rotors` or `controller`.
pub const DEFAULTS: &[(&str, &str)] = &[
    ("tether.damping_ratio", "0.3"),
    ("tether.cd_normal", "1.2"),
    ("tether.cd_tangential", "0.008"),
    ("tether.slack_damping", "false"),
    ("tether.ground_friction", "0.0"),
    ("tether.ground_friction_axial", "0.0"),
    ("tether.ground_friction_speed", "0.01"),
    ("tether.spring_constant", "100.0"),
    ("tether.damping_constant", "10.0"),
    ("wind.steady", "[0.0, 0.0, 0.0]"),
    ("wind.k", "[1.0, 1.0, 1.0]"),
    ("wind.seed", "1"),
    ("wind.dryden.altitude", "100.0"),
    (
        "wind.dryden.airspeed",
        "the steady wind speed, at least 1 m/s",
    ),
    ("controller.smoothing", "0.0"),
    ("controller.position_kp", "[1.0, 1.0, 2.0]"),
    ("controller.position_ki", "[0.2, 0.2, 1.0]"),
    ("controller.position_kd", "[2.0, 2.0, 3.0]"),
    ("controller.integral_limit", "[20.0, 20.0, 20.0]"),
    ("controller.attitude_kp", "[36.0, 36.0, 9.0]"),
    ("controller.attitude_ki", "[0.0, 0.0, 0.0]"),
    ("controller.attitude_kd", "[12.0, 12.0, 6.0]"),
    ("controller.max_tilt", "0.35"),
    ("sensors.position_noise", "0.0"),
    ("sensors.attitude_noise", "0.0"),
    ("sensors.rate", "50.0"),
    ("sensors.seed", "1"),
    ("winch.sensor", "\"winch\""),
    ("winch.radius", "0.05"),
    ("winch.inertia", "0.005"),
    ("winch.torque_max", "5.0"),
    ("winch.speed_max", "200.0"),
    ("winch.viscous", "0.002"),
    ("winch.coulomb", "0.02"),
    ("winch.coulomb_speed", "0.05"),
    ("winch.length_min", "0.5"),
    ("winch.length_max", "200.0"),
    ("winch.kp", "2.0"),
    ("winch.ki", "10.0"),
    ("winch.kd", "0.05"),
    ("winch.derivative_filter", "0.01"),
    ("winch.feedforward", "true"),
    ("winch.locked", "false"),
    ("sim.integrator", "\"rk4\""),
];

/// Which tether models read a `tether.*` key (the others refuse it, naming the model).
const TETHER_MODELS: &[(&str, &str)] = &[
    ("tether.density", "all but none"),
    ("tether.section_area", "all but none"),
    ("tether.tension", "constant-tension"),
    ("tether.length", "fixed-length, lumped-mass, straight-line"),
    ("tether.stiffness", "fixed-length, lumped-mass"),
    ("tether.nodes", "lumped-mass"),
    ("tether.damping_ratio", "lumped-mass"),
    ("tether.cd_normal", "lumped-mass"),
    ("tether.cd_tangential", "lumped-mass"),
    ("tether.slack_damping", "lumped-mass"),
    ("tether.ground_friction", "lumped-mass"),
    ("tether.ground_friction_axial", "lumped-mass"),
    ("tether.ground_friction_speed", "lumped-mass"),
    ("tether.spring_constant", "straight-line"),
    ("tether.damping_constant", "straight-line"),
];

/// A default of [`DEFAULTS`] as the TOML value it is, or `None` where it is words.
pub fn default_value(text: &str) -> Option<toml::Value> {
    let t: toml::Table = toml::from_str(&format!("v = {text}")).ok()?;
    t.get("v").cloned()
}

/// The scenario key table of docs/formats.md (Markdown), generated from [`KEYS`] and
/// [`DEFAULTS`]: one row per key, its unit, its default (or `required`) and its meaning.
pub fn key_table_markdown() -> String {
    let cell = |t: &str| t.replace('|', "\\|");
    let mut out = String::from("| key | unit | default | meaning |\n|---|---|---|---|\n");
    for (key, unit, meaning) in KEYS {
        let shown = match key.strip_prefix("phase.") {
            Some(k) => format!("`[[phase]]` `{k}`"),
            None => format!("`{key}`"),
        };
        let default = match DEFAULTS.iter().find(|d| d.0 == *key) {
            Some((_, d)) if default_value(d).is_some() => format!("`{d}`"),
            Some((_, d)) => d.to_string(),
            None => "required".into(),
        };
        let mut meaning = meaning.to_string();
        if let Some((_, models)) = TETHER_MODELS.iter().find(|m| m.0 == *key) {
            meaning = format!("{meaning} ({models})");
        }
        out.push_str(&format!(
            "| {shown} | {} | {} | {} |\n",
            if unit.is_empty() { "–" } else { unit },
            cell(&default),
            cell(&meaning)
        ));
    }
    out
}

/// Column at which the comments start.
const COMMENT_COLUMN: usize = 36;

/// `file` as TOML with `header` (comment lines, `# ` added) on top and, after every key,
/// `# unit  meaning`, then `(source)` where `sources` names one for the dotted key.
pub fn commented_toml(file: &ScenarioFile, header: &str, sources: &[(&str, &str)]) -> String {
    let mut out = String::new();
    for line in header.lines() {
        out.push_str(if line.is_empty() { "#" } else { "# " });
        out.push_str(line);
        out.push('\n');
    }
    let mut table = String::new();
    for line in file.to_toml().lines() {
        let trimmed = line.trim();
        if trimmed.starts_with('[') {
            table = trimmed.trim_matches(|c| c == '[' || c == ']').to_string();
            out.push('\n');
            out.push_str(trimmed);
            out.push('\n');
            if table == "tether" {
                out.push_str(TETHER_HINT);
            }
            continue;
        }
        let Some((key, value)) = trimmed.split_once(" = ") else {
            if !trimmed.is_empty() {
                out.push_str(line);
                out.push('\n');
            }
            continue;
        };
        let dotted = format!("{table}.{key}");
        let note = KEYS.iter().find(|k| k.0 == dotted);
        let source = sources.iter().find(|s| s.0 == dotted).map(|s| s.1);
        let mut comment = String::new();
        if let Some((_, unit, meaning)) = note {
            comment.push_str(&format!("{unit:<10}{meaning}"));
        }
        if let Some(s) = source {
            if !comment.is_empty() {
                comment.push_str("; ");
            }
            comment.push_str(s);
        }
        let value = rows_on_lines(value);
        let head = format!("{key} = {}", value.first);
        if comment.trim().is_empty() {
            out.push_str(&head);
        } else {
            let pad = COMMENT_COLUMN.saturating_sub(head.chars().count()).max(1);
            out.push_str(&format!(
                "{head}{}# {}",
                " ".repeat(pad),
                comment.trim_end()
            ));
        }
        out.push('\n');
        for row in value.rest {
            out.push_str(&row);
            out.push('\n');
        }
    }
    out
}

/// The other tether models and their keys, under `[tether]`.
const TETHER_HINT: &str = "\
# model = \"none\"                 no cable
# model = \"paper-catenary\"       density, section_area (the paper's eq. 17–20)
# model = \"constant-tension\"     + tension (N) held by the winch at the drone
# model = \"fixed-length\"         + length (m), stiffness EA (N): the elastic catenary
# model = \"lumped-mass\"          + length, stiffness, nodes, damping_ratio (default 0.3),
#                                  cd_normal (1.2), cd_tangential (0.008),
#                                  slack_damping (false; true is MoorDyn's convention),
#                                  ground_friction (0; 0.35 grass, 0.6 concrete),
#                                  ground_friction_axial (0),
#                                  ground_friction_speed (0.01 m/s)
# model = \"straight-line\"        + length (m), spring_constant (100 N/m), damping_constant
#                                  (10 N·s/m): ArduPilot SITL's SIM_Tether
";

/// A value split for printing: a table of rows (`[[…], […]]`) one row per line.
struct Split {
    first: String,
    rest: Vec<String>,
}

fn rows_on_lines(value: &str) -> Split {
    let v = value.trim();
    if !(v.starts_with("[[") && v.ends_with("]]")) {
        return Split {
            first: v.to_string(),
            rest: Vec::new(),
        };
    }
    let inner = &v[2..v.len() - 2];
    let mut rest: Vec<String> = inner.split("], [").map(|r| format!("  [{r}],")).collect();
    rest.push("]".into());
    Split {
        first: "[".into(),
        rest,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_commented_text_parses_back_to_the_same_file() {
        for name in super::super::preset::NAMES {
            let f = super::super::preset::by_name(name).unwrap();
            let text = commented_toml(&f, "a header\n\nline", &[("vehicle.mass", "assumed")]);
            let back: ScenarioFile = toml::from_str(&text).unwrap();
            assert_eq!(back, f, "{name}:\n{text}");
            assert!(text.starts_with("# a header\n#\n# line\n"));
            assert!(text.contains("# kg        vehicle mass; assumed"), "{text}");
        }
    }

    #[test]
    fn every_key_of_the_presets_is_documented() {
        for name in super::super::preset::NAMES {
            let f = super::super::preset::by_name(name).unwrap();
            let mut table = String::new();
            for line in f.to_toml().lines() {
                let l = line.trim();
                if l.starts_with('[') {
                    table = l.trim_matches(|c| c == '[' || c == ']').to_string();
                } else if let Some((k, _)) = l.split_once(" = ") {
                    let dotted = format!("{table}.{k}");
                    assert!(KEYS.iter().any(|e| e.0 == dotted), "{dotted} has no entry");
                }
            }
        }
    }
}
