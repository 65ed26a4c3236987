//! `preset`, `simulate` and `trim` end to end.

use crate::common;

use common::{json as ok_json, run};
use std::path::PathBuf;

fn tmp(name: &str) -> PathBuf {
    common::scratch("model-cli").join(name)
}

#[test]
fn preset_round_trips_through_simulate() {
    let out = run(&["preset", "paper"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("thrust_coefficient") && text.contains("derived"));
    let file = tmp("paper.toml");
    std::fs::write(&file, &text).unwrap();
    let a = ok_json(&["simulate", file.to_str().unwrap(), "--json"]);
    let b = ok_json(&["simulate", "--json"]);
    assert_eq!(a["final_state"], b["final_state"]);
    assert_eq!(a["max_tension"], b["max_tension"]);
    let events = b["events"].as_array().unwrap();
    assert_eq!(events[0]["event"], "lift-off");
    assert_eq!(events[1]["event"], "touchdown");
}

#[test]
fn simulate_writes_the_promised_csv_and_plots() {
    let csv = tmp("traj.csv");
    for ext in ["svg", "png"] {
        let plot = tmp(&format!("traj.{ext}"));
        let out = run(&[
            "simulate",
            "--set",
            "sim.duration=30",
            "--set",
            "phase=[]",
            "--out",
            csv.to_str().unwrap(),
            "--plot",
            plot.to_str().unwrap(),
            "--quiet",
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(std::fs::metadata(&plot).unwrap().len() > 1000);
    }
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert!(lines.next().unwrap().starts_with(
        "t,x,y,z,phi,theta,psi,u,v,w,p,q,r,rpm1,rpm2,rpm3,rpm4,tension,tension_horizontal,cable_length,wind_x,wind_y,wind_z"
    ));
    let first: Vec<f64> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(first[0], 0.0);
    // 30 s at output_dt 0.05: 601 rows with the initial state.
    assert_eq!(text.lines().count(), 1 + 601);
}

#[test]
fn trim_both_ways() {
    let v = ok_json(&["trim", "--altitude", "100", "--json"]);
    assert!((v["rpm"].as_f64().unwrap() - 10_800.0).abs() < 1e-6);
    let v = ok_json(&["trim", "--rpm", "10800", "--json"]);
    assert!((v["altitude"].as_f64().unwrap() - 100.0).abs() < 1e-6);
    let out = run(&["trim", "--rpm", "10800", "--set", "tether.model=\"none\""]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no equilibrium altitude"));
}

#[test]
fn bad_scenarios_fail_cleanly() {
    let out = run(&["simulate", "--set", "vehicle.mass=-2"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        err.contains("vehicle.mass") && !err.contains("panicked"),
        "{err}"
    );
    let out = run(&["simulate", "missing.toml"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot read scenario missing.toml"));
    let bad = tmp("bad.toml");
    std::fs::write(&bad, "[vehicle]\nmass = 1.0\n").unwrap();
    let out = run(&["simulate", bad.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.toml") && err.contains("missing field"),
        "{err}"
    );
    let out = run(&["preset", "nope"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown preset"));
}

#[test]
fn a_tether_failure_is_an_error_with_time_and_state_and_keeps_the_rows() {
    // 20 N cannot hold more than 20/λ ≈ 144 m of cable: the climb past it must fail.
    let csv = tmp("fail.csv");
    let out = run(&[
        "simulate",
        "--set",
        "tether.model=\"constant-tension\"",
        "--set",
        "tether.tension=14.0",
        "--set",
        "rotors.schedule=[[0.0, 11000, 11000, 11000, 11000]]",
        "--set",
        "initial.state=[0,0,99,0,0,0,0,0,0,0,0,0]",
        "--out",
        csv.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("cannot hold") && err.contains("t = ") && err.contains("state"),
        "{err}"
    );
    assert!(std::fs::read_to_string(&csv).unwrap().lines().count() > 2);
}

/// `--help` shows every default (issue 12): lyap's run settings, the presets, ULog input.
#[test]
fn help_shows_the_defaults_and_the_inputs() {
    let out = run(&["lyap", "--help"]);
    let text = String::from_utf8_lossy(&out.stdout);
    for flag in ["--transient", "--time", "--dt", "--tau"] {
        let at = text
            .find(&format!("{flag} <"))
            .unwrap_or_else(|| panic!("{flag}"));
        let entry = &text[at..];
        let entry = &entry[..entry[2..].find("\n      --").map_or(entry.len(), |e| e + 2)];
        assert!(
            entry.contains("[default:"),
            "{flag} shows no default: {entry}"
        );
    }
    let out = run(&["--help"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("paper-flight") && text.contains("ULog"),
        "{text}"
    );
}

/// Numbers for people are rounded to their precision (issue 12): the CSV's time column
/// reads 19.9, not 19.900000000000002; JSON counts are integers.
#[test]
fn times_and_counts_are_printed_at_their_precision() {
    let csv = tmp("rounded.csv");
    let out = run(&[
        "simulate",
        "--set",
        "sim.duration=19.9",
        "--set",
        "phase=[]",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("simulated     19.9 s at dt = 0.002 s"),
        "{text}"
    );
    let table = std::fs::read_to_string(&csv).unwrap();
    let last = table.lines().last().unwrap();
    assert!(last.starts_with("19.9,"), "{last}");
    for row in table.lines().skip(1) {
        let t = row.split(',').next().unwrap();
        assert!(t.len() <= 8, "time cell `{t}`");
    }
    let v = ok_json(&[
        "simulate",
        "--set",
        "sim.duration=19.9",
        "--set",
        "phase=[]",
        "--json",
    ]);
    assert_eq!(v["steps"].as_u64(), Some(9950), "{}", v["steps"]);
}

/// Shell completions and the man page come from the same definitions as `--help`.
#[test]
fn completions_and_man_page() {
    for shell in ["bash", "zsh", "fish"] {
        let out = run(&["completions", shell]);
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{shell}");
        assert!(
            text.contains("lyap-series") && text.contains("flightlog"),
            "{shell}"
        );
    }
    let out = run(&["man"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains(".TH tetherlyap 1"));
    // roff escapes the hyphens of options.
    assert!(text.contains(".TH tetherlyap-flightlog 1") && text.contains(r"\-\-time\-column"));
    assert!(!run(&["completions", "nushell-9"]).status.success());
}

#[test]
fn item_11_the_top_view_is_labelled_east_and_north_and_a_still_flight_has_none() {
    let d = common::scratch("top-view");
    let plot = d.join("traj.svg");
    let out = common::run(&[
        "simulate",
        "--set",
        "wind.steady=[2,1,0]",
        "--set",
        "sim.duration=30",
        "--plot",
        plot.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let top = std::fs::read_to_string(d.join("traj_top.svg")).unwrap();
    // ENU: x is east and y north (right-handed seen from above).
    assert!(
        top.contains("x, east (m)") && top.contains("y, north (m)"),
        "labels"
    );
    assert!(
        !top.contains("x, north") && !top.contains("y, east"),
        "left-handed labels"
    );
    // Straight up and down: no empty top view, and the note says why.
    let still = d.join("still.svg");
    let out = common::run(&[
        "simulate",
        "--set",
        "sim.duration=30",
        "--plot",
        still.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    assert!(!d.join("still_top.svg").exists());
    assert!(String::from_utf8_lossy(&out.stderr).contains("no horizontal motion"));
    let side = std::fs::read_to_string(d.join("still_side.svg")).unwrap();
    assert!(side.contains("no horizontal motion"));
    // The sweep example's comments say the same frame.
    let example =
        std::fs::read_to_string(common::root().join("examples/sweeps/tension_wind.toml")).unwrap();
    assert!(!example.contains("towards north") && example.contains("east component"));
}
