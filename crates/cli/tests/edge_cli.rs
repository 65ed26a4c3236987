//! The first flights a new user tries, end to end (issue 9; the physics is tested in
//! `crates/model/tests/edge_envelope.rs`). What broke:
//! 1. `simulate --set wind.steady=[6,6,0]` (the README's example) stopped at lift-off with
//!    "trajectory escaped";
//! 3. a constant-tension winch printed thousands of lift-off/touchdown events;
//! 4. `analyze --set sim.duration=50` reported a touchdown at 100 m;
//! 6. `simulate --set sim.duration=50` refused the preset's phases;
//! 9. fixed-length's cable length was the unstretched one;
//! 10. `lyap --dt` reported a step it did not take;
//! 11. `--detect-phases` found a landing in a flight that never lands.

mod common;

use common::{json, run};

#[test]
fn wind_from_the_ground_readme_example_flies() {
    let v = json(&["simulate", "--set", "wind.steady=[6,6,0]", "--json"]);
    assert_eq!(v["complete"], true, "{v}");
    let events = v["events"].as_array().unwrap();
    assert_eq!(events.len(), 2, "{events:?}");
    assert_eq!(events[0]["event"], "lift-off");
    assert_eq!(events[1]["event"], "touchdown");
    let x = v["final_state"]["x"].as_f64().unwrap();
    assert!(x > 10.0, "drifted {x} m");
}

#[test]
fn constant_tension_that_cannot_lift_says_so_once() {
    let args = [
        "simulate",
        "--set",
        "tether.model=\"constant-tension\"",
        "--set",
        "tether.tension=14",
    ];
    let out = run(&args);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.matches("never lifted").count(), 1, "{text}");
    assert!(!text.contains("lift-off"), "{text}");
    let mut with_json = args.to_vec();
    with_json.push("--json");
    let v = json(&with_json);
    assert_eq!(v["events"].as_array().unwrap().len(), 0);
    assert_eq!(v["never_lifted_off"], true);
    assert!(v["ground_margin"].as_f64().unwrap() < 0.0);
    let out = run(&[
        "analyze",
        "--set",
        "tether.model=\"constant-tension\"",
        "--set",
        "tether.tension=14",
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("never leaves the ground"), "{err}");
}

#[test]
fn end_of_simulation_is_reported_as_such() {
    let v = json(&["analyze", "--set", "sim.duration=50", "--json"]);
    let a = &v["airborne"];
    assert_eq!(a["end_reason"], "end of simulation", "{a}");
    assert!(a["touchdown"].is_null(), "{a}");
    assert_eq!(a["end"], 50.0);
    // The phases beyond the run are named in the notes.
    let notes = v["notes"].as_array().unwrap();
    assert!(
        notes
            .iter()
            .any(|n| n.as_str().unwrap().contains("`landing`")),
        "{notes:?}"
    );
    let out = run(&["analyze", "--set", "sim.duration=50"]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("(end of simulation)") && !text.contains("(touchdown)"),
        "{text}"
    );
}

#[test]
fn shortened_run_clips_its_phases_with_a_note() {
    let out = run(&["simulate", "--set", "sim.duration=50"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("`takeoff`") && err.contains("clipped to 0..50 s"),
        "{err}"
    );
    assert!(err.contains("`hover`") && err.contains("dropped"), "{err}");
}

#[test]
fn fixed_length_reports_stretched_and_unstretched_lengths() {
    let sets = [
        "--set",
        "tether.model=\"fixed-length\"",
        "--set",
        "tether.length=100.0",
        "--set",
        "tether.stiffness=2e4",
    ];
    let mut args = vec!["trim", "--altitude", "100", "--json"];
    args.extend(sets);
    let v = json(&args);
    assert_eq!(v["cable_unstretched"], 100.0);
    assert!(v["cable_length"].as_f64().unwrap() > 100.0, "{v}");
    let mut args = vec![
        "simulate",
        "--json",
        "--set",
        "sim.duration=5",
        "--set",
        "phase=[]",
    ];
    args.extend(sets);
    assert_eq!(json(&args)["cable_unstretched"], 100.0);
}

#[test]
fn lyap_reports_the_step_it_takes() {
    let out = run(&["lyap", "lorenz", "--dt", "0.03", "--time", "100", "--json"]);
    assert!(out.status.success());
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("the step used is 0.025"), "{err}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!((v["dt"].as_f64().unwrap() - 0.025).abs() < 1e-15, "{v}");
    assert_eq!(v["dt_requested"], 0.03);
    assert!(v["method"].as_str().unwrap().contains("dt = 0.025"));
    // A step longer than tau is tau; one that divides it is reported unchanged.
    let v = json(&["lyap", "lorenz", "--dt", "1", "--time", "100", "--json"]);
    assert!((v["dt"].as_f64().unwrap() - 0.1).abs() < 1e-15, "{v}");
    let v = json(&["lyap", "lorenz", "--dt", "0.02", "--time", "100", "--json"]);
    assert!((v["dt"].as_f64().unwrap() - 0.02).abs() < 1e-15 && v["dt_requested"].is_null());
}

#[test]
fn detect_phases_finds_nothing_in_a_flight_that_never_lands() {
    let p = common::root().join("../shared/data/ulog/quadrotor_local.ulg");
    if !p.exists() {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "{} is missing under CI",
            p.display()
        );
        eprintln!("skipped: {} is absent", p.display());
        return;
    }
    let out = run(&[
        "flightlog",
        p.to_str().unwrap(),
        "--detect-phases",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("not a takeoff–hover–landing flight"), "{err}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let names: Vec<&str> = v["phases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["all"]);
}
