//! `analyze` and `delta-gamma` end to end.

use crate::common;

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
    // The same as JSON: every channel 0 % (equal exponents).
    let v: serde_json::Value = serde_json::from_slice(
        &run(&[
            "delta-gamma",
            a.to_str().unwrap(),
            a.to_str().unwrap(),
            "--phase",
            "landing",
            "--json",
        ])
        .stdout,
    )
    .unwrap();
    let ch = v["channels_percent"].as_object().unwrap();
    assert!(
        ch.len() >= 6 && ch.values().all(|x| x.is_null() || x == 0.0),
        "{v}"
    );
    // A number and a file: the message names the one that is not a number.
    let out = run(&["delta-gamma", "0.1", a.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("γ_j") && err.contains("a.json"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn delta_gamma_of_two_numbers_as_json_and_its_misuse() {
    let v: serde_json::Value =
        serde_json::from_slice(&run(&["delta-gamma", "0.1", "0.05", "--json"]).stdout).unwrap();
    // eq. 30: |0.1 − 0.05| / |0.1 + 0.05| = 33.3 %.
    assert!((v["delta_gamma_percent"].as_f64().unwrap() - 100.0 / 3.0).abs() < 1e-9);
    let v: serde_json::Value =
        serde_json::from_slice(&run(&["delta-gamma", "0.1", "-0.1", "--json"]).stdout).unwrap();
    assert!(v["delta_gamma_percent"].is_null(), "undefined is null: {v}");
    let out = run(&["delta-gamma", "0.1", "0.2", "--phase", "hover"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--phase"));
}

#[test]
fn the_integrator_is_chosen_and_reported() {
    // A short flight of Case 1 (lift-off near 12 s): the window's note and the record say
    // which integrator the exponents came from; both agree to its second order here.
    let spectrum = |integrator: &str| {
        let out = run(&[
            "analyze",
            "--json",
            "--set",
            "sim.duration=20",
            "--exponents",
            "6",
            "--integrator",
            integrator,
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        let note = v["note"].as_str().unwrap().to_string();
        let label = if integrator == "sdirk2" {
            "SDIRK2"
        } else {
            "RK4"
        };
        assert!(note.contains(&format!("{label} at dt = 0.002 s")), "{note}");
        let s: Vec<f64> = v["spectrum"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        s
    };
    let (a, b) = (spectrum("rk4"), spectrum("sdirk2"));
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() < 0.02 * x.abs().max(1.0), "{x} vs {y}");
    }
    let out = run(&["analyze", "--integrator", "euler"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("expected rk4 or sdirk2"), "{err}");
}

#[test]
fn item_1_analyze_with_fewer_than_six_exponents_prints_and_draws_that_many_channels() {
    for k in ["1", "3", "5"] {
        let dir = common::scratch(&format!("analyze-k{k}"));
        let text = run(&["analyze", "--exponents", k, "--out", dir.to_str().unwrap()]);
        assert!(
            text.status.success(),
            "K = {k}: {}",
            String::from_utf8_lossy(&text.stderr)
        );
        let stdout = String::from_utf8_lossy(&text.stdout);
        assert!(stdout.contains("random (seed 1)"), "{stdout}");
        let k: usize = k.parse().unwrap();
        let v = common::json(&["analyze", "--exponents", &k.to_string(), "--json"]);
        assert_eq!(v["channels"].as_object().unwrap().len(), k);
        assert_eq!(v["frame"], "random (seed 1)");
        for d in v["delta_gamma"].as_array().unwrap() {
            assert_eq!(d["channels_percent"].as_object().unwrap().len(), k);
        }
        assert!(dir.join("channels.png").exists());
        let history = std::fs::read_to_string(dir.join("history_flight.csv")).unwrap();
        assert_eq!(history.lines().next().unwrap().split(',').count(), k + 1);
    }
}

#[test]
fn item_13_the_channel_figure_scales_the_comparison_not_the_first_seconds() {
    let dir = common::scratch("analyze-scale");
    let out = run(&["analyze", "--out", dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let svg = std::fs::read_to_string(dir.join("channels.svg")).unwrap();
    let texts: Vec<String> = svg
        .split("<text")
        .skip(1)
        .map(|p| {
            p.split('>')
                .nth(1)
                .unwrap_or("")
                .split('<')
                .next()
                .unwrap_or("")
                .trim()
                .to_string()
        })
        .collect();
    let title = texts[..2].join(" ");
    assert!(title.contains("y scaled from 12 s"), "{title}");
    // The φ and θ panels reached 7 1/s in the first second, flattening 0.107 against
    // 0.186: no y tick reaches 2 now (the x ticks are multiples of 5).
    for big in ["2", "4", "6"] {
        assert!(
            !texts.iter().any(|t| t == big),
            "a y scale reaches {big}: {texts:?}"
        );
    }
    // The final values stay legible in the legend.
    assert!(
        texts.iter().any(|t| t.contains("→ 0.1074"))
            && texts.iter().any(|t| t.contains("→ 0.1859"))
    );
}
