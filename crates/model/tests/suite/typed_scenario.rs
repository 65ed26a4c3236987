//! Scenarios from typed Rust: the presets as values, checked like files, round-tripping
//! through TOML to the same model (issue 11).

use tetherlyap_model::scenario::{
    FixedLengthFile, LumpedMassFile, Scenario, ScenarioFile, TetherFile,
};
use tetherlyap_model::simulate::simulate;

/// The final state after `seconds` of simulation.
fn end_state(s: &Scenario) -> Vec<f64> {
    simulate(&s.model, &s.x0, &s.sim, &mut ())
        .unwrap()
        .states
        .pop()
        .unwrap()
}

#[test]
fn presets_round_trip_through_toml_to_the_same_flight() {
    for name in ["paper", "paper-flight"] {
        let mut f = ScenarioFile::preset(name).unwrap();
        f.sim.duration = 20.0;
        let text = f.to_toml();
        let back: ScenarioFile = toml::from_str(&text).unwrap();
        assert_eq!(back, f, "{name}");
        let a = f.build("typed").unwrap();
        let b = Scenario::from_toml(&text, "text").unwrap();
        assert_eq!(a.x0, b.x0);
        assert_eq!(end_state(&a), end_state(&b), "{name}");
    }
}

#[test]
fn the_default_scenario_is_the_papers() {
    assert_eq!(ScenarioFile::default(), ScenarioFile::paper());
    let s = ScenarioFile::default().build("default").unwrap();
    assert_eq!(s.model.tether.name(), "paper-catenary");
    assert_eq!(s.sim.duration, 140.0);
}

#[test]
fn typed_values_are_checked_with_the_key_named() {
    let mut f = ScenarioFile::paper();
    f.vehicle.mass = -1.0;
    let e = f.build("my code").unwrap_err();
    assert_eq!(e.key, "vehicle.mass");
    assert_eq!(e.source_name, "my code");
    assert!(e.message.contains("positive"), "{e}");
    let mut f = ScenarioFile::paper();
    let cable = *f.tether.cable().unwrap();
    f.tether = TetherFile::FixedLength(FixedLengthFile {
        cable,
        length: 0.0,
        stiffness: 2e5,
    });
    let e = f.build("my code").unwrap_err();
    assert_eq!(e.key, "tether.length", "{e}");
    assert!(
        ScenarioFile::preset("nope")
            .unwrap_err()
            .message
            .contains("known: paper")
    );
}

/// Every tether model round-trips through TOML as its own variant with its own keys; a
/// key of another model is refused by name (and, in a file, with its line).
#[test]
fn tether_models_are_variants_with_their_own_keys() {
    let mut f = ScenarioFile::paper();
    let cable = *f.tether.cable().unwrap();
    let variants = [
        TetherFile::None,
        TetherFile::PaperCatenary(cable),
        TetherFile::ConstantTension(tetherlyap_model::scenario::ConstantTensionFile {
            cable,
            tension: 30.0,
        }),
        TetherFile::FixedLength(FixedLengthFile {
            cable,
            length: 120.0,
            stiffness: 2e5,
        }),
        TetherFile::LumpedMass(LumpedMassFile {
            cable,
            length: 120.0,
            stiffness: 2e5,
            nodes: 8,
            damping_ratio: 0.3,
            cd_normal: 1.1,
            cd_tangential: 0.01,
            slack_damping: true,
            ground_friction: 0.35,
            ground_friction_axial: 0.3,
            ground_friction_speed: 0.02,
        }),
        TetherFile::StraightLine(tetherlyap_model::scenario::StraightLineFile {
            cable,
            length: 100.0,
            spring_constant: 120.0,
            damping_constant: 8.0,
        }),
    ];
    for t in variants {
        f.tether = t.clone();
        let text = f.to_toml();
        assert!(
            text.contains(&format!("model = \"{}\"", t.model_name())),
            "{text}"
        );
        let back: ScenarioFile = toml::from_str(&text).unwrap();
        assert_eq!(back.tether, t);
        let s = back.build("round trip").unwrap();
        assert_eq!(s.model.tether.name(), t.model_name());
    }
    // A key of another model, in a file: the key, the model and the table's line.
    f.tether = TetherFile::PaperCatenary(cable);
    let text = f.to_toml().replace(
        "model = \"paper-catenary\"",
        "model = \"paper-catenary\"\nnodes = 4",
    );
    let line = 1 + text.lines().position(|l| l == "[tether]").unwrap();
    let e = Scenario::from_toml(&text, "cable.toml").unwrap_err();
    assert_eq!(e.key, "tether.nodes", "{e}");
    assert!(
        e.message
            .contains("does not apply to tether.model = \"paper-catenary\""),
        "{e}"
    );
    assert!(e.message.contains(&format!("line {line}")), "{e}");
    // A model's missing key.
    let text = f
        .to_toml()
        .replace("model = \"paper-catenary\"", "model = \"lumped-mass\"");
    let e = Scenario::from_toml(&text, "cable.toml").unwrap_err();
    assert_eq!(e.key, "tether.length", "{e}");
    assert!(e.message.contains("required by lumped-mass"), "{e}");
    // Switching the cable off keeps its material in the file without complaint.
    let text = f
        .to_toml()
        .replace("model = \"paper-catenary\"", "model = \"none\"");
    let s = Scenario::from_toml(&text, "cable.toml").unwrap();
    assert_eq!(s.model.tether.name(), "none");
}

/// Results are data (issue 11): an analysis serialises, with the field names of the
/// `--json` outputs where they overlap.
#[test]
fn results_serialise() {
    let mut f = ScenarioFile::paper();
    f.sim.duration = 30.0;
    f.phase.clear();
    let s = f.build("typed").unwrap();
    let an = tetherlyap_model::analysis::analyze(
        &s,
        &tetherlyap_model::analysis::AnalysisSettings {
            tau: 0.1,
            ..Default::default()
        },
        &mut (),
    )
    .unwrap();
    let v = serde_json::to_value(&an.flight).unwrap();
    assert_eq!(v["spectrum"].as_array().unwrap().len(), 12);
    assert_eq!(
        v["sum"].as_f64(),
        Some(an.flight.spectrum.as_ref().unwrap().sum)
    );
    assert_eq!(
        v["channels"]["theta"].as_f64(),
        Some(an.flight.channels().unwrap()[4])
    );
    let whole = serde_json::to_value(&an).unwrap();
    assert_eq!(whole["airborne"]["end_reason"], "end of simulation");
    assert!(whole["airborne"]["touchdown"].is_null());
    assert!(whole.get("trajectory").is_none());
    assert_eq!(
        serde_json::to_value(an.airborne_end).unwrap(),
        "end of simulation"
    );
}

/// The paper preset with a fixed-length cable, as TOML: the base for a lumped-mass key
/// written into the wrong model.
fn fixed_length_toml() -> String {
    let mut f = ScenarioFile::paper();
    let cable = *f.tether.cable().unwrap();
    f.tether = TetherFile::FixedLength(tetherlyap_model::scenario::FixedLengthFile {
        cable,
        length: 120.0,
        stiffness: 2e5,
    });
    f.to_toml()
}

#[test]
fn cable_drag_coefficients_are_lumped_mass_keys_checked_by_name() {
    let text = fixed_length_toml().replace(
        "model = \"fixed-length\"",
        "model = \"fixed-length\"\ncd_normal = 1.0",
    );
    let e = Scenario::from_toml(&text, "cable.toml").unwrap_err();
    assert_eq!(e.key, "tether.cd_normal", "{e}");
    assert!(e.message.contains("does not apply"), "{e}");
    let text = text
        .replace(
            "model = \"fixed-length\"",
            "model = \"lumped-mass\"\nnodes = 3",
        )
        .replace("cd_normal = 1.0", "cd_tangential = -0.1");
    let e = Scenario::from_toml(&text, "cable.toml").unwrap_err();
    assert_eq!(e.key, "tether.cd_tangential", "{e}");
    // Defaults when absent.
    let text = text.replace("cd_tangential = -0.1\n", "");
    let s = Scenario::from_toml(&text, "cable.toml").unwrap();
    match &s.model.tether {
        tetherlyap_model::tether::Tether::LumpedMass(lm) => {
            assert_eq!((lm.cd_normal, lm.cd_tangential), (1.2, 0.008));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn slack_damping_is_a_lumped_mass_key() {
    let text = fixed_length_toml().replace(
        "model = \"fixed-length\"",
        "model = \"fixed-length\"\nslack_damping = true",
    );
    let e = Scenario::from_toml(&text, "cable.toml").unwrap_err();
    assert_eq!(e.key, "tether.slack_damping", "{e}");
    let text = text.replace(
        "model = \"fixed-length\"",
        "model = \"lumped-mass\"\nnodes = 3",
    );
    let s = Scenario::from_toml(&text, "cable.toml").unwrap();
    match &s.model.tether {
        tetherlyap_model::tether::Tether::LumpedMass(lm) => assert!(lm.slack_damping),
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_integrator_is_a_sim_key_checked_by_name() {
    use tetherlyap_numerics::FixedStep;
    let text = ScenarioFile::paper().to_toml();
    // The default is left out of a written scenario, and parsed back as RK4.
    assert!(!text.contains("integrator"), "{text}");
    let s = Scenario::from_toml(&text, "a.toml").unwrap();
    assert_eq!(s.sim.integrator, FixedStep::Rk4);
    let with = text.replace("[sim]\n", "[sim]\nintegrator = \"sdirk2\"\n");
    assert_ne!(with, text);
    let s = Scenario::from_toml(&with, "a.toml").unwrap();
    assert_eq!(s.sim.integrator, FixedStep::Sdirk2);
    let bad = text.replace("[sim]\n", "[sim]\nintegrator = \"euler\"\n");
    let e = Scenario::from_toml(&bad, "a.toml").unwrap_err();
    assert!(e.to_string().contains("integrator"), "{e}");
    assert!(e.to_string().contains("sdirk2"), "{e}");
}
