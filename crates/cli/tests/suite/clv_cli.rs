//! `lyap --clv`: the vectors' CSV reads back to the same doubles, the zero exponent's
//! vector is the flow direction in it, the JSON carries the record, and bad settings are
//! refused by name.

use crate::common;

use common::run;

#[test]
fn lyap_clv_writes_rows_that_read_back_and_carry_the_flow_direction() {
    let dir = common::scratch("clv_cli");
    let csv = dir.join("lorenz.csv");
    let csv_s = csv.to_str().unwrap();
    let v = common::json(&[
        "lyap",
        "lorenz",
        "--time",
        "20",
        "--transient",
        "40",
        "--tau",
        "0.01",
        "--dt",
        "0.001",
        "--clv",
        csv_s,
        "--json",
    ]);
    let clv = &v["clv"];
    assert_eq!(clv["k"], 3);
    assert_eq!(clv["forward_span"], 20.0);
    assert!(
        clv["convergence"]["worst"].as_f64().unwrap() < 1e-8,
        "{clv}"
    );
    assert!(clv["angles"]["subspace"]["min"].as_f64().unwrap() > 0.05);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(head[..4], ["t", "x", "y", "z"]);
    assert_eq!(head[4..7], ["v1_x", "v1_y", "v1_z"]);
    assert_eq!(head.len(), 13);
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 2001, "one row per QR time of the window");
    // Every number is written so that it reads back to the same double.
    for r in rows.iter().step_by(101) {
        for x in r {
            assert_eq!(format!("{x}").parse::<f64>().unwrap(), *x);
        }
    }
    for r in rows.iter().step_by(50) {
        let (x, y, z) = (r[1], r[2], r[3]);
        let f = [10.0 * (y - x), x * (28.0 - z) - y, x * y - 8.0 / 3.0 * z];
        let v2 = &r[7..10];
        let dot: f64 = f.iter().zip(v2).map(|(a, b)| a * b).sum();
        let nf = f.iter().map(|a| a * a).sum::<f64>().sqrt();
        let c = (dot / nf).abs();
        assert!(1.0 - c < 1e-11, "v2 against f(x) at t = {}: cos {c}", r[0]);
        for i in 0..3 {
            let n: f64 = r[4 + 3 * i..7 + 3 * i].iter().map(|a| a * a).sum();
            assert!((n - 1.0).abs() < 1e-14, "unit vectors");
        }
    }
}

#[test]
fn lyap_clv_refuses_bad_settings_by_name() {
    let dir = common::scratch("clv_cli_bad");
    let csv = dir.join("v.csv");
    let csv_s = csv.to_str().unwrap();
    let out = run(&[
        "lyap",
        "lorenz",
        "--time",
        "10",
        "--clv",
        csv_s,
        "--clv-forward",
        "500",
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("forward span"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    let out = run(&[
        "lyap",
        "lorenz",
        "--clv",
        dir.join("v.txt").to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--clv"));
    let out = run(&["lyap", "lorenz", "--clv-forward", "5"]);
    assert!(!out.status.success(), "--clv-forward needs --clv");
    let out = run(&[
        "lyap",
        "henon",
        "--time",
        "1000",
        "--exponents",
        "3",
        "--clv",
        csv_s,
    ]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("between 1 and 2"));
}

#[test]
fn a_map_has_one_row_per_iterate() {
    let dir = common::scratch("clv_cli_map");
    let csv = dir.join("henon.csv");
    let v = common::json(&[
        "lyap",
        "henon",
        "--time",
        "500",
        "--transient",
        "100",
        "--clv",
        csv.to_str().unwrap(),
        "--json",
    ]);
    let text = std::fs::read_to_string(&csv).unwrap();
    let t: Vec<f64> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(t.len(), 501);
    assert_eq!((t[0], t[1], t[500]), (100.0, 101.0, 600.0));
    let sum: f64 = v["clv"]["exponents"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .sum();
    // Over 500 iterates the sum misses ln b by the log of the angles' ratio / 500.
    assert!((sum - 0.3f64.ln()).abs() < 0.05, "{sum}");
}

#[test]
fn analyze_clv_reports_shares_and_writes_its_figures() {
    let dir = common::scratch("clv_analyze");
    let out = dir.join("a");
    let v = common::json(&[
        "analyze",
        "--preset",
        "paper",
        "--clv",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    let c = &v["clv"];
    assert_eq!(c["groups"].as_array().unwrap().len(), 6);
    for w in std::iter::once(&c["flight"]).chain(c["phases"].as_array().unwrap()) {
        for row in w["shares"].as_array().unwrap() {
            let s: f64 = row
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .sum();
            assert!((s - 1.0).abs() < 1e-12, "{s}");
        }
    }
    for f in [
        "clv_shares.png",
        "clv_shares.svg",
        "clv_angles.png",
        "clv_angles.svg",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    let bad = run(&["analyze", "--preset", "paper", "--clv", "--clv-span", "80"]);
    assert!(!bad.status.success());
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        err.contains("clv span") && !err.contains("panicked"),
        "{err}"
    );
    assert!(
        !run(&["analyze", "--preset", "paper", "--clv-span", "2"])
            .status
            .success()
    );
}
