//! Every class of bad scenario input, from a file or a `--set` override, gets an error
//! that names the source and the key.

use super::{from_toml, preset};

fn err(sets: &[(&str, &str)]) -> String {
    let sets: Vec<(String, String)> = sets
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    match preset("paper", &sets) {
        Ok(_) => panic!("{sets:?} was accepted"),
        Err(e) => e.to_string(),
    }
}

fn has(msg: &str, needles: &[&str]) {
    for n in needles {
        assert!(msg.contains(n), "`{n}` not in: {msg}");
    }
}

#[test]
fn values_out_of_range_name_the_key() {
    has(
        &err(&[("vehicle.mass", "-1.0")]),
        &["preset paper", "vehicle.mass", "positive"],
    );
    has(
        &err(&[("vehicle.inertia", "[0.1, 0.0, 0.1]")]),
        &["vehicle.inertia[1]", "positive"],
    );
    has(
        &err(&[("vehicle.drag_linear", "[0.1, -0.1, 0.1]")]),
        &["vehicle.drag_linear[1]", "≥ 0"],
    );
    has(&err(&[("vehicle.rpm_max", "0.0")]), &["vehicle.rpm_max"]);
    has(
        &err(&[("environment.air_density", "0")]),
        &["environment.air_density"],
    );
    has(&err(&[("tether.density", "-2")]), &["tether.density"]);
    has(&err(&[("sim.dt", "0")]), &["sim.dt"]);
    has(
        &err(&[("sim.output_dt", "0.003")]),
        &["sim.output_dt", "multiple of sim.dt"],
    );
    has(
        &err(&[(
            "wind.gust",
            "{ start = 1.0, duration = -2.0, amplitude = [1, 0, 0] }",
        )]),
        &["wind.gust.duration"],
    );
}

#[test]
fn structure_errors_name_the_key() {
    has(
        &err(&[("vehicle.colour", "\"red\"")]),
        &["unknown key `vehicle.colour`"],
    );
    has(
        &err(&[("vehicle.mass", "\"heavy\"")]),
        &["invalid type", "mass"],
    );
    has(&err(&[("vehicle.inertia", "[1.0, 2.0]")]), &["inertia"]);
    has(
        &err(&[("tether.model", "\"bungee\"")]),
        &["tether.model", "unknown model `bungee`", "paper-catenary"],
    );
    has(
        &err(&[("tether.model", "\"constant-tension\"")]),
        &["tether.tension", "required"],
    );
    has(
        &err(&[("tether.tension", "10.0")]),
        &["tether.tension", "does not apply"],
    );
    has(
        &err(&[("rotors.schedule", "[[0.0, 1.0, 2.0]]")]),
        &["rotors.schedule[0]", "expected 5 numbers"],
    );
    has(
        &err(&[("rotors.schedule", "[[1.0, 0, 0, 0, 0], [1.0, 5, 5, 5, 5]]")]),
        &["rotors.schedule[1]", "times must increase"],
    );
    has(
        &err(&[("rotors.schedule", "[[0.0, 0, -5, 0, 0]]")]),
        &["rotors.schedule[0][2]"],
    );
    has(
        &err(&[("initial.state", "[0.0, 0.0]")]),
        &["initial.state", "expected 12 values"],
    );
    has(
        &err(&[("initial.state", "[0,0,0, 0,1.6,0, 0,0,0, 0,0,0]")]),
        &["initial.state[4]", "singular"],
    );
    has(
        &err(&[("phase", "[{ name = \"a\", start = 5.0, end = 1.0 }]")]),
        &["phase[0]", "start < end"],
    );
    has(
        &err(&[(
            "phase",
            "[{ name = \"a\", start = 0.0, end = 1.0 }, { name = \"a\", start = 1.0, end = 2.0 }]",
        )]),
        &["phase[1]", "twice"],
    );
}

#[test]
fn override_errors_name_the_override() {
    has(
        &err(&[("vehicle.mass", "[oops")]),
        &["(--set)", "vehicle.mass", "not a TOML value"],
    );
    has(
        &err(&[("vehicle.mass.value", "1.0")]),
        &["(--set)", "`vehicle.mass` is not a table"],
    );
}

#[test]
fn file_syntax_errors_give_the_line() {
    let e = from_toml("[vehicle]\nmass = \n", "bad.toml", &[])
        .unwrap_err()
        .to_string();
    has(&e, &["bad.toml", "line 2"]);
    let mut text = tetherlyap_model::scenario::preset::commented("paper").unwrap();
    text = text.replace("mass = 1.8", "mass = 1.8\nmasss = 2.0");
    let line = 1 + text.lines().position(|l| l.starts_with("masss")).unwrap();
    let e = from_toml(&text, "typo.toml", &[]).unwrap_err().to_string();
    has(
        &e,
        &[
            "typo.toml",
            "unknown field `masss`",
            &format!("line {line}"),
        ],
    );
}

#[test]
fn controller_errors_name_the_key() {
    let flight = |sets: &[(&str, &str)]| {
        let sets: Vec<(String, String)> = sets
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        match preset("paper-flight", &sets) {
            Ok(_) => panic!("{sets:?} was accepted"),
            Err(e) => e.to_string(),
        }
    };
    has(
        &flight(&[("controller.setpoints", "[[0.0, 1.0, 2.0]]")]),
        &[
            "preset paper-flight",
            "controller.setpoints[0]",
            "expected 5 numbers",
        ],
    );
    has(
        &flight(&[(
            "controller.setpoints",
            "[[5.0, 0, 0, 1, 0], [5.0, 0, 0, 2, 0]]",
        )]),
        &["controller.setpoints[1]", "times must increase"],
    );
    has(
        &flight(&[("controller.position_kd", "[1.0, -1.0, 1.0]")]),
        &["controller.position_kd[1]", "≥ 0"],
    );
    has(
        &flight(&[("controller.max_tilt", "2.0")]),
        &["controller.max_tilt", "π/2"],
    );
    has(
        &flight(&[("sensors.rate", "0.0")]),
        &["sensors.rate", "positive"],
    );
    has(
        &flight(&[("rotors.schedule", "[[0.0, 1.0, 1.0, 1.0, 1.0]]")]),
        &["rotors", "not both"],
    );
    has(
        &flight(&[("controller.gain", "1.0")]),
        &["unknown key `controller.gain`"],
    );
    let e = preset("nope", &[]).unwrap_err().to_string();
    has(&e, &["unknown preset", "paper-flight"]);
}

#[test]
fn overrides_switch_the_tether_model_by_name() {
    let sets = |m: &str| vec![("tether.model".to_string(), format!("\"{m}\""))];
    let e = preset("paper", &sets("lumped-mass")).unwrap_err();
    assert_eq!(e.key, "tether.length", "{e}");
    assert!(e.message.contains("required by lumped-mass"), "{e}");
    // Switching the cable off keeps its material in the file without complaint.
    let s = preset("paper", &sets("none")).unwrap();
    assert_eq!(s.model.tether.name(), "none");
    // An override gives the same scenario as the typed change.
    let a = preset("paper", &[("sim.duration".into(), "20.0".into())]).unwrap();
    let mut f = tetherlyap_model::scenario::ScenarioFile::paper();
    f.sim.duration = 20.0;
    let b = f.build("typed").unwrap();
    assert_eq!(a.x0, b.x0);
    assert_eq!(a.sim.duration, b.sim.duration);
    assert_eq!(a.phases, b.phases);
}
