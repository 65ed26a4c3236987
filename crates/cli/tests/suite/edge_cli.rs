//! The first flights a new user tries, end to end (issue 9; the physics is tested in
//! `crates/model/tests/suite/edge_envelope.rs`). What broke:
//! 1. `simulate --set wind.steady=[6,6,0]` (docs/cli/simulate.md's example) stopped at lift-off with
//!    "trajectory escaped";
//! 3. a constant-tension winch printed thousands of lift-off/touchdown events;
//! 4. `analyze --set sim.duration=50` reported a touchdown at 100 m;
//! 6. `simulate --set sim.duration=50` refused the preset's phases;
//! 9. fixed-length's cable length was the unstretched one;
//! 10. `lyap --dt` reported a step it did not take;
//! 11. `--detect-phases` found a landing in a flight that never lands.

use crate::common;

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
    let Some(p) = common::shared_data("ulog/quadrotor_local.ulg") else {
        return;
    };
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

/// A lumped-mass cable of `nodes` nodes on the paper's 120 m, EA = 1e5 N.
fn cable(nodes: usize) -> Vec<String> {
    [
        "tether.model=\"lumped-mass\"".to_string(),
        format!("tether.nodes={nodes}"),
        "tether.length=120".into(),
        "tether.stiffness=1e5".into(),
    ]
    .into_iter()
    .flat_map(|s| ["--set".to_string(), s])
    .collect()
}

fn with<'a>(head: &[&'a str], tail: &'a [String]) -> Vec<&'a str> {
    head.iter()
        .copied()
        .chain(tail.iter().map(String::as_str))
        .collect()
}

#[test]
fn item_9_rk4_where_the_cable_makes_it_unstable_is_refused_with_the_fix() {
    let forty = cable(40);
    for command in ["simulate", "analyze"] {
        let out = run(&with(&[command], &forty));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{command}: {err}");
        assert!(
            err.contains("sim.dt: RK4 at sim.dt = 0.002 s is unstable for this cable")
                && err.contains("|λ| = 1816/s")
                && err.contains("--integrator sdirk2")
                && err.contains("sim.dt ≤ 0.00144 s"),
            "{command}: {err}"
        );
    }
    // Either fix runs (one second of it here).
    let v = json(&with(
        &[
            "simulate",
            "--integrator",
            "sdirk2",
            "--set",
            "sim.duration=1",
            "--json",
        ],
        &forty,
    ));
    assert_eq!(v["complete"], true);
    let v = json(&with(
        &[
            "simulate",
            "--set",
            "sim.dt=0.00125",
            "--set",
            "sim.output_dt=0.05",
            "--set",
            "sim.duration=1",
            "--json",
        ],
        &forty,
    ));
    assert_eq!(v["complete"], true);
    // Twenty nodes are stable at 2 ms: no change.
    assert_eq!(
        json(&with(
            &["simulate", "--set", "sim.duration=1", "--json"],
            &cable(20)
        ))["complete"],
        true
    );
}

#[test]
fn item_9_a_step_beyond_sdirk2s_newton_scale_is_advised_and_absurd_cables_refused() {
    let v = json(&with(
        &[
            "simulate",
            "--integrator",
            "sdirk2",
            "--set",
            "sim.duration=0.2",
            "--json",
        ],
        &cable(200),
    ));
    let notes = v["notes"].as_array().unwrap();
    assert!(
        notes.iter().any(|n| n
            .as_str()
            .unwrap()
            .contains("17.8 times the cable's fastest time scale")
            && n.as_str().unwrap().contains("sim.dt ≤ 0.00112 s")),
        "{notes:?}"
    );
    let mut stiff = cable(10);
    stiff[7] = "tether.stiffness=1e30".into();
    let out = run(&with(&["simulate"], &stiff));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success()
            && err.contains("tether.stiffness: EA = 1e30 N")
            && err.contains("fixed-length"),
        "{err}"
    );
    let mut short = cable(10);
    short[5] = "tether.length=1e-9".into();
    let out = run(&with(&["simulate"], &short));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("tether.length") && err.contains("diameter"),
        "{err}"
    );
    let out = run(&[
        "simulate",
        "--set",
        "tether.model=\"fixed-length\"",
        "--set",
        "tether.length=1e-9",
        "--set",
        "tether.stiffness=1e5",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("tether.length") && err.contains("diameter"),
        "{err}"
    );
}

#[test]
fn item_9_a_failing_cable_flight_shows_the_vehicle_and_summarises_the_rest() {
    // A pitch flip (the rear pair far faster than the front) with a 10-node cable.
    let mut args = vec![
        "simulate".to_string(),
        "--set".into(),
        "rotors.schedule=[[0,0,0,0,0],[5,11000,11000,11000,11000],[8,11500,11500,10500,10500]]"
            .into(),
        "--set".into(),
        "sim.duration=30".into(),
        "--set".into(),
        "phase=[]".into(),
    ];
    args.extend(cable(10));
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    let out = run(&refs);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{err}");
    assert!(err.contains("… and 60 more: largest |x["), "{err}");
    assert!(err.len() < 1500, "{} bytes: {err}", err.len());
    let mut json_args = refs.clone();
    json_args.push("--json");
    let out = run(&json_args);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["complete"], false);
    assert_eq!(v["error_state"].as_array().unwrap().len(), 72, "{v}");
    assert!(v["error_t"].as_f64().unwrap() > 5.0);
}
