//! The `lyap` command end to end: TOML systems give the built-ins' numbers, every kind of
//! bad input gets its specific error (and never a panic), and the files it promises exist.

use crate::common;

use common::run;
use serde_json::Value;
use std::path::PathBuf;

/// `tetherlyap ARGS --json`, required to succeed.
fn json(args: &[&str]) -> Value {
    let mut a = args.to_vec();
    a.push("--json");
    common::json(&a)
}

fn floats(v: &Value, key: &str) -> Vec<f64> {
    v[key]
        .as_array()
        .unwrap_or_else(|| panic!("{key} missing in {v}"))
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// Built-in and TOML runs follow the same equations; chaotic trajectories may still part
/// after rounding differences, so agreement is required within the runs' standard errors.
fn same_numbers(builtin: &str, file: &str, extra: &[&str]) {
    let mut a = vec!["lyap", builtin];
    a.extend_from_slice(extra);
    let b = json(&a);
    a[1] = file;
    let f = json(&a);
    let (eb, ef) = (floats(&b, "exponents"), floats(&f, "exponents"));
    let (sb, sf) = (floats(&b, "stderr"), floats(&f, "stderr"));
    for i in 0..eb.len() {
        let tol = 3.0 * (sb[i].powi(2) + sf[i].powi(2)).sqrt() + 1e-12;
        assert!(
            (eb[i] - ef[i]).abs() <= tol,
            "{builtin} vs {file}, exponent {i}: {} vs {} (tol {tol})",
            eb[i],
            ef[i]
        );
    }
    let (rb, rf) = (
        b["mean_trace"].as_f64().unwrap(),
        f["mean_trace"].as_f64().unwrap(),
    );
    assert!((rb - rf).abs() <= 1e-6 * rb.abs().max(1.0));
}

#[test]
fn toml_systems_give_the_builtin_numbers() {
    same_numbers("lorenz", "examples/lorenz.toml", &["--time", "2000"]);
    same_numbers("rossler", "examples/rossler.toml", &["--time", "5000"]);
    same_numbers("henon", "examples/henon.toml", &["--time", "100000"]);
    same_numbers("logistic", "examples/logistic.toml", &["--time", "100000"]);
    // One indexed equation for 40 components: the built-in Lorenz-96's numbers, exactly.
    let args = ["--time", "20", "--transient", "5"];
    let b = json(&["lyap", "lorenz96", args[0], args[1], args[2], args[3]]);
    let f = json(&[
        "lyap",
        "examples/lorenz96.toml",
        args[0],
        args[1],
        args[2],
        args[3],
    ]);
    assert_eq!(floats(&b, "exponents"), floats(&f, "exponents"));
    assert_eq!(f["vars"][39], "x[39]");
    assert!(f["compile_s"].as_f64().is_some_and(|s| s >= 0.0), "{f}");
}

#[test]
fn json_has_the_promised_fields() {
    let v = json(&["lyap", "lorenz", "--time", "500", "--check"]);
    for key in [
        "exponents",
        "stderr",
        "sum",
        "mean_trace",
        "kaplan_yorke",
        "time",
        "steps",
        "wall_s",
        "compile_s",
        "two_trajectory",
    ] {
        assert!(!v[key].is_null(), "{key} missing: {v}");
    }
    let e = floats(&v, "exponents");
    assert!(e.windows(2).all(|w| w[0] >= w[1]), "not descending: {e:?}");
    assert_eq!(floats(&v, "stderr").len(), e.len());
    assert_eq!(v["steps"].as_u64(), Some(50_000));
}

#[test]
fn set_x0_exponents_and_dopri5() {
    let v = json(&[
        "lyap",
        "lorenz",
        "--set",
        "rho=28",
        "--x0",
        "-1,2,20",
        "--exponents",
        "2",
        "--integrator",
        "dopri5",
        "--time",
        "500",
    ]);
    assert_eq!(floats(&v, "exponents").len(), 2);
    assert!(v["residual"].is_null());
    // Below the Hopf point the Lorenz fixed points are stable: λ1 < 0.
    let v = json(&["lyap", "lorenz", "--set", "rho=10", "--time", "500"]);
    assert!(floats(&v, "exponents")[0] < -0.1);
}

#[test]
fn history_and_plots_are_written() {
    let dir = std::env::temp_dir().join(format!("tetherlyap-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for ext in ["svg", "png"] {
        let plot = dir.join(format!("conv.{ext}"));
        let hist = dir.join("hist.csv");
        let out = run(&[
            "lyap",
            "henon",
            "--time",
            "20000",
            "--quiet",
            "--history",
            hist.to_str().unwrap(),
            "--plot",
            plot.to_str().unwrap(),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let csv = std::fs::read_to_string(&hist).unwrap();
        assert!(csv.starts_with("t,lambda1,lambda2\n"));
        assert!(csv.lines().count() > 100);
        assert!(std::fs::metadata(&plot).unwrap().len() > 1000);
    }
    std::fs::remove_dir_all(&dir).ok();
}

fn fails_with(args: &[&str], needles: &[&str]) {
    let out = run(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: `{n}` not in: {err}");
    }
}

fn bad_file(name: &str, body: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tetherlyap-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, body).unwrap();
    p
}

const GOOD_HEAD: &str =
    "kind = \"flow\"\nvars = [\"x\", \"y\"]\nx0 = [1.0, 2.0]\n[params]\nk = 2\n";

#[test]
fn bad_toml_inputs_name_file_key_and_column() {
    let case = |name: &str, body: &str, needles: &[&str]| {
        let p = bad_file(name, body);
        let ps = p.to_str().unwrap().to_string();
        let mut all = vec![ps.as_str()];
        all.extend_from_slice(needles);
        fails_with(&["lyap", &ps, "--time", "10"], &all);
    };
    // A bad expression: the column in the file and in the expression.
    case(
        "expr.toml",
        &format!("{GOOD_HEAD}[rhs]\nx = \"y\"\ny = \"k * (x + $)\"\n"),
        &[":8:15:", "rhs.y", "column 10", "unexpected character `$`"],
    );
    // Multi-line and escaped strings (issue 10, class 12: once 5:13 was reported for 7:3):
    // the position is where the character is in the file.
    case(
        "multiline.toml",
        &format!("{GOOD_HEAD}[rhs]\nx = \"y\"\ny = \"\"\"\nk * x\n  + $\"\"\"\n"),
        &[":10:5:", "rhs.y", "unexpected character `$`"],
    );
    case(
        "escaped.toml",
        &format!("{GOOD_HEAD}[rhs]\nx = \"y\"\ny = \"k\\t* \\u0078 + $\"\n"),
        &[":8:20:", "rhs.y", "unexpected character `$`"],
    );
    case(
        "continued.toml",
        &format!("{GOOD_HEAD}[rhs]\nx = \"y\"\ny = \"\"\"k * x \\\n   + $\"\"\"\n"),
        &[":9:6:", "rhs.y", "unexpected character `$`"],
    );
    case(
        "literal.toml",
        &format!("{GOOD_HEAD}[rhs]\nx = \"y\"\ny = \'\'\'\nx *\n\n # $\'\'\'\n"),
        &[":11:2:", "rhs.y", "unexpected character `#`"],
    );
    case(
        "unknown.toml",
        &format!("{GOOD_HEAD}[rhs]\nx = \"kk * y\"\ny = \"x\"\n"),
        &[":7:6:", "rhs.x", "unknown name `kk`", "did you mean `k`"],
    );
    case(
        "missing.toml",
        &format!("{GOOD_HEAD}[rhs]\nx = \"y\"\n"),
        &["rhs", "no equation for variable `y`"],
    );
    case(
        "extra.toml",
        &format!("{GOOD_HEAD}[rhs]\nx = \"y\"\ny = \"x\"\nz = \"1\"\n"),
        &["rhs.z", ":9:", "not a variable"],
    );
    case(
        "x0.toml",
        "kind = \"flow\"\nvars = [\"x\", \"y\"]\nx0 = [1.0]\n[rhs]\nx = \"y\"\ny = \"x\"\n",
        &[":3:", "x0", "expected 2 values", "got 1"],
    );
    case(
        "unknownkey.toml",
        &format!("{GOOD_HEAD}[rhs]\nx = \"y\"\ny = \"x\"\n[defaults]\nsteps = 3\n"),
        &["unknown field `steps`", "line 10"],
    );
    case(
        "kind.toml",
        "kind = \"flo\"\nvars = [\"x\"]\nx0 = [1.0]\n[rhs]\nx = \"x\"\n",
        &["unknown variant `flo`", "line 1"],
    );
    case(
        "param.toml",
        "kind = \"flow\"\nvars = [\"x\"]\nx0 = [1.0]\n[params]\nk = \"two\"\n[rhs]\nx = \"k\"\n",
        &["params.k", "expected a number, got string", ":5:"],
    );
    case("syntax.toml", "kind = \n", &["line 1"]);
}

#[test]
fn bad_command_lines() {
    fails_with(
        &["lyap", "lorenzz"],
        &["neither a built-in system", "lorenz"],
    );
    fails_with(
        &["lyap", "lorenz", "--set", "rh=3"],
        &["--set rh", "sigma, rho, beta"],
    );
    fails_with(
        &["lyap", "lorenz", "--x0", "1,2"],
        &["--x0", "expected 3 values"],
    );
    fails_with(
        &["lyap", "henon", "--dt", "0.1"],
        &["--dt does not apply to a map"],
    );
    fails_with(
        &["lyap", "lorenz", "--exponents", "4"],
        &["between 1 and 3"],
    );
    fails_with(&["lyap", "lorenz", "--tau=-1"], &["tau must be positive"]);
}

#[test]
fn blow_up_is_an_error_with_time_and_state_and_keeps_what_finished() {
    // dx/dt = x²  from x = 1 reaches infinity at t = 1.
    let p = bad_file(
        "blowup.toml",
        "kind = \"flow\"\nvars = [\"x\"]\nx0 = [1.0]\n[rhs]\nx = \"x^2\"\n",
    );
    let out = run(&[
        "lyap",
        p.to_str().unwrap(),
        "--transient",
        "0",
        "--time",
        "5",
        "--tau",
        "0.1",
        "--json",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("at t = 0.9") || err.contains("at t = 1"),
        "{err}"
    );
    assert!(err.contains("state = ["), "{err}");
    assert!(!err.contains("panicked"));
    // The partial result over the finished intervals is still printed.
    let v: Value = serde_json::from_slice(&out.stdout).expect("partial JSON");
    assert_eq!(v["complete"], Value::Bool(false));
    assert!(v["time"].as_f64().unwrap() > 0.5);
}

#[test]
fn sdirk2_is_offered_and_named() {
    let v = json(&[
        "lyap",
        "lorenz",
        "--time",
        "500",
        "--integrator",
        "sdirk2",
        "--dt",
        "0.005",
    ]);
    let method = v["method"].as_str().unwrap();
    assert!(method.contains("SDIRK2 dt = 0.005"), "{method}");
    assert_eq!(v["dt"], 0.005);
    let l1 = v["exponents"][0].as_f64().unwrap();
    assert!((l1 - 0.906).abs() < 0.05, "{l1}");
    let out = run(&["lyap", "lorenz", "--integrator", "euler"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("sdirk2"), "{err}");
}
