//! `lyap-series` end to end on the logistic map (λ = ln 2 per iteration), with the sampling
//! from a time column and from --dt, and its errors.

use crate::common;

use common::run;
use serde_json::Value;

fn write(name: &str, text: &str) -> String {
    let p = common::scratch("lyap-series").join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn logistic_series_gives_ln_2_per_sample() {
    let dir = std::env::temp_dir().join(format!("tetherlyap-series-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("logistic.csv");
    let mut v = 0.3f64;
    let mut text = String::from("time,value\n");
    for i in 0..12_000 {
        v = 4.0 * v * (1.0 - v);
        if i >= 1000 {
            text += &format!("{},{v}\n", (i - 1000) as f64 * 0.5);
        }
    }
    std::fs::write(&file, text).unwrap();
    let (plot, curve) = (dir.join("div.svg"), dir.join("curve.csv"));
    let out = run(&[
        "lyap-series",
        file.to_str().unwrap(),
        "--column",
        "value",
        "--time-column",
        "time",
        "--json",
        "--plot",
        plot.to_str().unwrap(),
        "--curve",
        curve.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let j: Value = serde_json::from_slice(&out.stdout).unwrap();
    for k in [
        "lyapunov",
        "per_sample",
        "emb_dim",
        "lag",
        "theiler",
        "fit_range",
        "r2",
        "n",
        "wall_s",
    ] {
        assert!(!j[k].is_null(), "{k} missing");
    }
    let per = j["per_sample"].as_f64().unwrap();
    assert!((per / 2f64.ln() - 1.0).abs() < 0.05, "{per}");
    // Per unit time: the sampling interval is 0.5.
    assert!((j["lyapunov"].as_f64().unwrap() - per / 0.5).abs() < 1e-12);
    assert!(
        plot.exists()
            && std::fs::read_to_string(&curve)
                .unwrap()
                .starts_with("k,t,mean_ln_divergence")
    );
    // A fixed fit range is honoured.
    let out = run(&[
        "lyap-series",
        file.to_str().unwrap(),
        "--column",
        "value",
        "--dt",
        "1",
        "--fit-range",
        "1:6",
        "--json",
    ]);
    let j: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["fit_range"], serde_json::json!([1, 6]));
    // Kantz on the same series.
    let out = run(&[
        "lyap-series",
        file.to_str().unwrap(),
        "--column",
        "value",
        "--dt",
        "1",
        "--method",
        "kantz",
        "--json",
    ]);
    let j: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["method"], "kantz");
    assert!(
        (j["per_sample"].as_f64().unwrap() / 2f64.ln() - 1.0).abs() < 0.05,
        "{j}"
    );
    // Errors.
    let out = run(&[
        "lyap-series",
        file.to_str().unwrap(),
        "--column",
        "nope",
        "--dt",
        "1",
    ]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("no column `nope`"));
    let out = run(&["lyap-series", file.to_str().unwrap(), "--column", "value"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("--time-column NAME or --dt H"));
    let out = run(&[
        "lyap-series",
        file.to_str().unwrap(),
        "--column",
        "value",
        "--dt",
        "1",
        "--fit-range",
        "3",
    ]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("expected A:B"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn eckmann_gives_the_henon_spectrum_and_nolds_numbers() {
    let dir = common::scratch("eckmann");
    let file = dir.join("henon.csv");
    let (mut x, mut y) = (0.1f64, 0.1f64);
    let mut text = String::from("x\n");
    for i in 0..101_000 {
        (x, y) = (1.0 - 1.4 * x * x + y, 0.3 * x);
        if i >= 1000 {
            text += &format!("{x}\n");
        }
    }
    std::fs::write(&file, text).unwrap();
    let plot = dir.join("spectrum.svg");
    let f = file.to_str().unwrap();
    let j = common::json(&[
        "lyap-series",
        f,
        "--column",
        "x",
        "--dt",
        "1",
        "--method",
        "eckmann",
        "--emb-dim",
        "2",
        "--lag",
        "1",
        "--theiler",
        "0",
        "--json",
        "--plot",
        plot.to_str().unwrap(),
    ]);
    let l: Vec<f64> = serde_json::from_value(j["exponents"].clone()).unwrap();
    // Published Hénon spectrum 0.41922, −1.62319.
    assert!(
        (l[0] - 0.4192).abs() < 0.01 && (l[1] + 1.6232).abs() < 0.04,
        "{l:?}"
    );
    assert!(std::fs::metadata(&plot).unwrap().len() > 1000);
    // nolds's conventions on the committed Lorenz fixture reproduce nolds's numbers.
    let lorenz = dir.join("lorenz.csv");
    let fixture = common::root().join("crates/numerics/tests/data");
    let series = std::fs::read_to_string(fixture.join("lorenz_x_4000.csv")).unwrap();
    std::fs::write(&lorenz, format!("x\n{series}")).unwrap();
    let j = common::json(&[
        "lyap-series",
        lorenz.to_str().unwrap(),
        "--column",
        "x",
        "--dt",
        "1",
        "--method",
        "eckmann",
        "--nolds",
        "--emb-dim",
        "10",
        "--matrix-dim",
        "4",
        "--theiler",
        "160",
        "--json",
    ]);
    let nolds = std::fs::read_to_string(fixture.join("nolds_lyap_e_4000.txt")).unwrap();
    for (ours, theirs) in j["exponents"]
        .as_array()
        .unwrap()
        .iter()
        .zip(nolds.split_whitespace())
    {
        let (a, b) = (ours.as_f64().unwrap(), theirs.parse::<f64>().unwrap());
        assert!((a / b - 1.0).abs() < 0.01, "{a} vs nolds {b}");
    }
    // A nolds-incompatible pair is named.
    let out = run(&[
        "lyap-series",
        lorenz.to_str().unwrap(),
        "--column",
        "x",
        "--dt",
        "1",
        "--method",
        "eckmann",
        "--nolds",
        "--emb-dim",
        "9",
        "--matrix-dim",
        "4",
    ]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("multiple of matrix_dim"));
}

#[test]
fn automatic_eckmann_on_lorenz_x() {
    // Lorenz x at dt = 0.01, 20,000 samples: λ1 = 0.906, λ2 = 0.
    let dir = common::scratch("eckmann-auto");
    let file = dir.join("lorenz.csv");
    let x = tetherlyap_numerics::reference_systems::lorenz_x(20_000, 0.01);
    let text: String = std::iter::once("x".to_string())
        .chain(x.iter().map(|v| v.to_string()))
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(&file, text).unwrap();
    let j = common::json(&[
        "lyap-series",
        file.to_str().unwrap(),
        "--column",
        "x",
        "--dt",
        "0.01",
        "--method",
        "eckmann",
        "--json",
    ]);
    let l: Vec<f64> = serde_json::from_value(j["exponents"].clone()).unwrap();
    // λ1 within 10 %; λ2 near zero on the scale of λ1 (Eckmann's second exponent from a
    // scalar series is rough: 0.02 and 0.12 on two 20,000-sample records); the rest of
    // the spectrum from x alone is not reliable, and is not asserted.
    assert!(
        (l[0] / 0.906 - 1.0).abs() < 0.1 && l[1].abs() < 0.15,
        "{l:?} ({j})"
    );
    // Cao's dimension, the step a lag divided by d − 1, both reported.
    assert_eq!(j["matrix_dim"], j["cao"]["dim"]);
    assert!(j["step"].as_u64().unwrap() < j["lag_acf"].as_u64().unwrap());
}

/// A column `t` is the time column when none is named (issue 12), as in flightlog, and the
/// step is printed at its precision.
#[test]
fn a_t_column_is_the_time_by_default() {
    let d = std::env::temp_dir().join(format!("tetherlyap-tcol-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let mut text = String::from("t,x\n");
    let mut v = 0.3f64;
    for i in 0..2000 {
        v = 3.9 * v * (1.0 - v);
        text.push_str(&format!("{},{v}\n", i as f64 * 0.01));
    }
    let file = d.join("series.csv");
    std::fs::write(&file, text).unwrap();
    let out = common::run(&["lyap-series", file.to_str().unwrap(), "--column", "x"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("dt = 0.01 s"), "{stdout}");
    // Without a `t` column the message says what to give.
    let bare = d.join("bare.csv");
    std::fs::write(&bare, "x\n1\n2\n3\n").unwrap();
    let out = common::run(&["lyap-series", bare.to_str().unwrap(), "--column", "x"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("--time-column") && err.contains("bare.csv"),
        "{err}"
    );
}

/// `lyap-series` warns that a periodic series' slope is no exponent (issue 12), and says
/// so in its JSON; a chaotic series gets no warning.
#[test]
fn lyap_series_warns_on_a_periodic_series() {
    let mut sine = String::from("t,x\n");
    for i in 0..300 {
        let t = i as f64 * 0.01;
        sine.push_str(&format!(
            "{t},{}\n",
            (2.0 * std::f64::consts::PI * 1.3 * t).sin()
        ));
    }
    let sine = write("sine.csv", &sine);
    let args = ["lyap-series", &sine, "--column", "x", "--time-column", "t"];
    let out = common::run(&args);
    assert!(String::from_utf8_lossy(&out.stderr).contains("looks periodic"));
    let mut with_json = args.to_vec();
    with_json.push("--json");
    assert_eq!(common::json(&with_json)["periodic"], true);
    let mut logistic = String::from("t,x\n");
    let mut v = 0.3f64;
    for i in 0..2000 {
        v = 3.9 * v * (1.0 - v);
        logistic.push_str(&format!("{},{v}\n", i as f64 * 0.01));
    }
    let logistic = write("logistic.csv", &logistic);
    let out = common::run(&[
        "lyap-series",
        &logistic,
        "--column",
        "x",
        "--time-column",
        "t",
    ]);
    assert!(!String::from_utf8_lossy(&out.stderr).contains("periodic"));
}

/// Without --column the series is the file's one column besides the time (issue 12); with
/// several the message lists them; an empty file is named as such, a missing one as missing.
#[test]
fn the_series_column_is_found_or_asked_for() {
    let mut one = String::from("t,x\n");
    let mut v = 0.3f64;
    for i in 0..2000 {
        v = 3.9 * v * (1.0 - v);
        one.push_str(&format!("{},{v}\n", i as f64 * 0.01));
    }
    let one = write("one.csv", &one);
    let out = run(&["lyap-series", &one]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success() && stdout.contains("series        x of"),
        "{stdout}"
    );
    let two = write("two.csv", "t,x,y\n0,1,2\n0.1,2,3\n");
    let out = run(&["lyap-series", &two]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("--column") && err.contains("t, x, y"),
        "{err}"
    );
    let empty = write("empty.csv", "");
    for args in [
        vec!["lyap-series", &empty],
        vec!["lyap-series", &empty, "--column", "x"],
    ] {
        let out = run(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            !out.status.success() && err.contains("no header line"),
            "{err}"
        );
    }
    let out = run(&["lyap-series", "/nonexistent/series.csv"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("cannot read /nonexistent/series.csv"), "{err}");
}
