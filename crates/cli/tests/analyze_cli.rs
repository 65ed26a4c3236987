//! `analyze` and `delta-gamma` end to end.

mod common;

use common::run;
use serde_json::Value;

#[test]
fn delta_gamma_prints_the_papers_check_value() {
    let out = run(&["delta-gamma", "0.0118", "-0.0166"]);
    assert!(out.status.success());
    assert_eq!(String::from_utf8_lossy(&out.stdout).trim(), "Δγ = 591.7 %");
}

#[test]
fn analyze_json_has_the_promised_fields_and_files() {
    let dir = std::env::temp_dir().join(format!("tetherlyap-analyze-{}", std::process::id()));
    let out = run(&["analyze", "--json", "--out", dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "spectrum",
        "stderr",
        "channels",
        "sum",
        "mean_trace",
        "phases",
        "wall_s",
        "airborne",
    ] {
        assert!(!v[key].is_null(), "{key} missing");
    }
    for ch in ["x", "y", "z", "phi", "theta", "psi"] {
        assert!(v["channels"][ch].is_number(), "channel {ch}");
    }
    let phases = v["phases"].as_array().unwrap();
    assert_eq!(phases.len(), 3);
    for p in phases {
        for key in ["name", "start", "end", "spectrum", "channels", "note"] {
            assert!(!p[key].is_null(), "phase {key} missing: {p}");
        }
    }
    assert!(phases[0]["note"].as_str().unwrap().contains("lift-off"));
    assert!(
        v["channel_note"]
            .as_str()
            .unwrap()
            .contains("basis-dependent")
    );
    for f in [
        "trajectory.csv",
        "history_flight.csv",
        "history_takeoff.csv",
        "channels.svg",
        "channels.png",
    ] {
        assert!(dir.join(f).exists(), "{f} not written");
    }
    // Δγ between two analyses, per channel.
    let a = dir.join("a.json");
    std::fs::write(&a, &out.stdout).unwrap();
    let out = run(&[
        "delta-gamma",
        a.to_str().unwrap(),
        a.to_str().unwrap(),
        "--phase",
        "landing",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("Δγ = 0.0 %"));
    std::fs::remove_dir_all(&dir).ok();
}
