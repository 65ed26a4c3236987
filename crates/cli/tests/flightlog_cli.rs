//! `flightlog` on a synthetic log written by `simulate` (Dryden turbulence): per phase and
//! channel an exponent (or the reason there is none) and the standard deviation.

mod common;

use common::run;
use serde_json::Value;

#[test]
fn phases_and_channels_from_a_simulated_log() {
    let dir = std::env::temp_dir().join(format!("tetherlyap-flightlog-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let log = dir.join("flight.csv");
    let out = run(&[
        "simulate",
        "--set",
        "wind.dryden={w20=15.4, altitude=100.0, airspeed=5.0}",
        "--out",
        log.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = run(&[
        "flightlog",
        log.to_str().unwrap(),
        "--phase",
        "takeoff=15:60",
        "--phase",
        "landing=90:113",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    for k in ["source", "start", "end", "samples", "phases"] {
        assert!(!v[k].is_null(), "{k} missing");
    }
    let phases = v["phases"].as_array().unwrap();
    assert_eq!(phases.len(), 2);
    for p in phases {
        for ch in ["x", "y", "z", "phi", "theta", "psi"] {
            let c = &p["channels"][ch];
            assert!(c["std"].is_number(), "{ch}: {c}");
            assert!(
                c["lyapunov"].is_number() || c["error"].is_string(),
                "{ch}: {c}"
            );
        }
        assert!(p["channels"]["z"]["lyapunov"].is_number(), "{p}");
    }
    // The whole log as one phase `all` by default.
    let out = run(&["flightlog", log.to_str().unwrap(), "--json"]);
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["phases"][0]["name"], "all");
    // Errors.
    let out = run(&["flightlog", log.to_str().unwrap(), "--phase", "bad=5:1"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("end must come after the start"));
    let ulg = dir.join("x.ulg");
    std::fs::write(&ulg, b"ULog").unwrap();
    let out = run(&["flightlog", ulg.to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("not read in this version"));
    std::fs::remove_dir_all(&dir).ok();
}
