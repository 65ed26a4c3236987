//! Scenarios from typed Rust: the presets as values, checked like files, round-tripping
//! through TOML to the same model (issue 11).

use tetherlyap_model::scenario::{Scenario, ScenarioFile, TetherFile};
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
        let b = Scenario::from_toml(&text, "text", &[]).unwrap();
        // The same preset through the string path, as the CLI builds it.
        let c = Scenario::preset(name, &[("sim.duration".into(), "20.0".into())]).unwrap();
        assert_eq!(a.x0, c.x0);
        assert_eq!(end_state(&a), end_state(&b), "{name}");
        assert_eq!(end_state(&a), end_state(&c), "{name}");
    }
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
    f.tether = TetherFile {
        model: "fixed-length".into(),
        length: None,
        ..f.tether.clone()
    };
    let e = f.build("my code").unwrap_err();
    assert!(e.key.starts_with("tether"), "{e}");
    assert!(
        ScenarioFile::preset("nope")
            .unwrap_err()
            .message
            .contains("known: paper")
    );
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
        &tetherlyap_model::analysis::AnalysisSettings { tau: 0.1 },
        &mut (),
    )
    .unwrap();
    let v = serde_json::to_value(&an.flight).unwrap();
    let sp = &v["spectrum"];
    assert_eq!(sp["exponents"].as_array().unwrap().len(), 12);
    assert_eq!(
        sp["sum"].as_f64(),
        Some(an.flight.spectrum.as_ref().unwrap().sum)
    );
    assert_eq!(
        serde_json::to_value(an.airborne_end).unwrap(),
        "end of simulation"
    );
}
