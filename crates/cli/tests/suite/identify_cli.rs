//! `identify inertia` and `identify rotor` end to end, on synthetic bench data whose true
//! parameters are known.

use crate::common;

use common::{json, run};

fn dir() -> std::path::PathBuf {
    common::scratch("identify")
}

#[test]
fn inertia_from_numbers_from_a_recording_and_the_papers_table() {
    let v = json(&[
        "identify", "inertia", "--mass", "1.8", "--r", "0.25", "--a", "0.5", "--period", "1.5",
        "--json",
    ]);
    let w = 2.0 * std::f64::consts::PI / 1.5;
    let want = 1.8 * 9.81 * 0.0625 / (w * w * 0.5);
    assert!((v["inertia"].as_f64().unwrap() - want).abs() < 1e-12);
    // A recorded, decaying oscillation at 3.2 rad/s.
    let csv = dir().join("osc.csv");
    let mut text = String::from("t,angle\n");
    for i in 0..1200 {
        let t = i as f64 * 0.01;
        text += &format!("{t},{}\n", 0.08 * (-0.05 * t).exp() * (3.2 * t + 1.0).sin());
    }
    std::fs::write(&csv, text).unwrap();
    let v = json(&[
        "identify",
        "inertia",
        "--mass",
        "1.8",
        "--r",
        "0.25",
        "--a",
        "0.5",
        "--series",
        csv.to_str().unwrap(),
        "--json",
    ]);
    assert!((v["omega"].as_f64().unwrap() - 3.2).abs() < 1e-6, "{v}");
    assert!(v["inertia_sigma"].as_f64().unwrap() >= 0.0);
    let v = json(&["identify", "inertia", "--paper-table1", "--json"]);
    let masses: Vec<f64> = v["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["implied_mass"].as_f64().unwrap())
        .collect();
    assert!(masses[2] > 2.0 * masses[0], "{masses:?}");
}

#[test]
fn rotor_fit_writes_a_flyable_scenario() {
    let d = dir();
    let bench = d.join("bench.csv");
    let mut text = String::from("rpm,thrust,torque\n");
    for i in 0..30 {
        let rpm = 3000.0 + 300.0 * i as f64;
        let w2 = (rpm * std::f64::consts::PI / 30.0).powi(2);
        let wiggle = if i % 2 == 0 { 1.0 } else { -1.0 };
        text += &format!(
            "{rpm},{},{}\n",
            2.3e-5 * w2 + 0.03 * wiggle,
            3.1e-7 * w2 - 0.001 * wiggle
        );
    }
    std::fs::write(&bench, text).unwrap();
    let out_toml = d.join("fitted.toml");
    let plot = d.join("residuals.svg");
    let v = json(&[
        "identify",
        "rotor",
        bench.to_str().unwrap(),
        "--radius",
        "0.226",
        "--json",
        "--plot",
        plot.to_str().unwrap(),
        "--write-scenario",
        out_toml.to_str().unwrap(),
    ]);
    for k in [
        "k_f",
        "k_m",
        "ct",
        "cm",
        "r2_thrust",
        "r2_torque",
        "ci95_k_f",
        "ci95_ct",
    ] {
        assert!(!v[k].is_null(), "{k} missing");
    }
    let (lo, hi) = (
        v["ci95_k_f"][0].as_f64().unwrap(),
        v["ci95_k_f"][1].as_f64().unwrap(),
    );
    assert!(lo < 2.3e-5 && 2.3e-5 < hi, "[{lo}, {hi}]");
    assert!(plot.exists());
    // The written scenario says where its values came from, and holds the fit exactly.
    let text = std::fs::read_to_string(&out_toml).unwrap();
    assert!(text.contains("identified: "), "{text}");
    let ct: f64 = text
        .lines()
        .find_map(|l| l.strip_prefix("thrust_coefficient = "))
        .and_then(|r| r.split_whitespace().next())
        .unwrap()
        .parse()
        .unwrap();
    assert_eq!(ct, v["ct"].as_f64().unwrap());
    let out = run(&[
        "trim",
        out_toml.to_str().unwrap(),
        "--altitude",
        "100",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // Bad input: a column that is not there, a cell that is not a number.
    std::fs::write(d.join("bad.csv"), "rpm,thrust,torque\n1000,0.5,x\n").unwrap();
    let out = run(&[
        "identify",
        "rotor",
        d.join("bad.csv").to_str().unwrap(),
        "--radius",
        "0.2",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("line 2") && err.contains("`torque`") && err.contains("not a number"),
        "{err}"
    );
    let out = run(&[
        "identify",
        "rotor",
        bench.to_str().unwrap(),
        "--radius",
        "0.2",
        "--rpm-column",
        "speed",
    ]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("no column `speed`"));
}

/// A bench without a torque column fits thrust only (issue 12): no k_M or C_M, the written
/// scenario keeps its moment coefficient, says so, and names what it wrote.
#[test]
fn a_thrust_only_bench_fits_c_t_and_keeps_c_m() {
    let d = std::env::temp_dir().join(format!("tetherlyap-thrust-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let bench = d.join("thrust.csv");
    std::fs::write(
        &bench,
        "rpm,thrust\n1000,1.0\n2000,4.1\n3000,8.9\n4000,16.2\n",
    )
    .unwrap();
    let out_toml = d.join("thrust.toml");
    let out = run(&[
        "identify",
        "rotor",
        bench.to_str().unwrap(),
        "--radius",
        "0.2",
        "--json",
        "--write-scenario",
        out_toml.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["ct"].as_f64().unwrap() > 0.0);
    assert!(v["cm"].is_null() && v["k_m"].is_null() && v["torque_column"].is_null());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("wrote") && err.contains("kept: no torque column"),
        "{err}"
    );
    let text = std::fs::read_to_string(&out_toml).unwrap();
    let preset = tetherlyap_model::scenario::ScenarioFile::paper();
    let written: tetherlyap_model::scenario::ScenarioFile = toml::from_str(&text).unwrap();
    assert_eq!(
        written.vehicle.moment_coefficient,
        preset.vehicle.moment_coefficient
    );
    assert!(text.contains("moment_coefficient kept"), "{text}");
    // Naming a torque column the file lacks is an error that names it.
    let out = run(&[
        "identify",
        "rotor",
        bench.to_str().unwrap(),
        "--radius",
        "0.2",
        "--torque-column",
        "torque",
    ]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("no column `torque`"));
}
