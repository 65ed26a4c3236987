//! Hostile input refused with a clear error (issue 10): what broke —
//! - class 5: a constant series made `lyap-series` grow quadratically (3 GB, 30 s for 20,000
//!   rows); a Theiler window longer than the series was accepted;
//! - class 6: NaN and inf cells passed silently (λ with std NaN, C_T = NaN, a Theiler window
//!   moved from 4 to 500 samples), and CSV line numbers skipped blank lines.

mod common;

use common::run;

fn write(name: &str, text: &str) -> String {
    let p = common::scratch("hostile").join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

fn refused(args: &[&str]) -> String {
    let out = run(args);
    assert!(!out.status.success(), "{args:?} succeeded");
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(!err.contains("panicked"), "{err}");
    err
}

#[test]
fn constant_series_is_refused_at_once() {
    let mut text = String::from("t,x\n");
    for i in 0..20_000 {
        text.push_str(&format!("{},3.0\n", i as f64 * 0.01));
    }
    let f = write("constant.csv", &text);
    for method in ["rosenstein", "kantz", "eckmann"] {
        let err = refused(&[
            "lyap-series",
            &f,
            "--column",
            "x",
            "--time-column",
            "t",
            "--method",
            method,
        ]);
        assert!(
            err.contains("constant") && err.contains("no dynamics"),
            "{method}: {err}"
        );
    }
    let mut sine = String::from("t,x\n");
    for i in 0..1000 {
        sine.push_str(&format!("{},{}\n", i as f64 * 0.01, (i as f64 * 0.1).sin()));
    }
    let f = write("sine.csv", &sine);
    let err = refused(&[
        "lyap-series",
        &f,
        "--column",
        "x",
        "--dt",
        "0.01",
        "--theiler",
        "5000",
    ]);
    assert!(
        err.contains("--theiler 5000") && err.contains("1000 samples"),
        "{err}"
    );
}

#[test]
fn non_finite_cells_are_refused_with_file_line_and_column() {
    // Blank lines count: the bad cell is on line 7 of the file.
    let text = "t,x,y,z,phi,theta,psi\n0,0,0,0,0,0,0\n\n0.1,0,0,1,0,0,0\n\n0.2,0,0,2,0,0,0\n0.3,0,NaN,3,0,0,0\n";
    let f = write("nan.csv", text);
    let err = refused(&["lyap-series", &f, "--column", "y", "--time-column", "t"]);
    assert!(
        err.contains("nan.csv: line 7, column `y`: `NaN` is not a finite number"),
        "{err}"
    );
    let err = refused(&["flightlog", &f]);
    assert!(err.contains("line 7, column `y`"), "{err}");
    let f = write(
        "inf.csv",
        "rpm,thrust,torque\n1000,1.0,0.01\n2000,inf,0.04\n3000,9.0,0.09\n",
    );
    let err = refused(&["identify", "rotor", &f, "--radius", "0.2"]);
    assert!(
        err.contains("line 3, column `thrust`: `inf` is not a finite number"),
        "{err}"
    );
    // Not a number at all: named the same way, on its true line.
    let f = write("word.csv", "t,x\n\n\n\n0,abc\n");
    let err = refused(&["lyap-series", &f, "--column", "x", "--time-column", "t"]);
    assert!(
        err.contains("line 5, column `x`: `abc` is not a number"),
        "{err}"
    );
}
