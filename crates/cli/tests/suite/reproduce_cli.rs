//! `reproduce --quick` end to end: every promised file, and the same numbers on one thread
//! as on two.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

fn reproduce(dir: &Path, threads: &str) -> Value {
    let out = Command::new(env!("CARGO_BIN_EXE_tetherlyap"))
        .args([
            "reproduce",
            "--quick",
            "--threads",
            threads,
            "--out",
            dir.to_str().unwrap(),
        ])
        .output()
        .expect("binary runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).unwrap()).unwrap()
}

#[test]
fn quick_reproduction_writes_every_file_and_ignores_the_thread_count() {
    let base = std::env::temp_dir().join(format!("tetherlyap-reproduce-{}", std::process::id()));
    let (one, two): (PathBuf, PathBuf) = (base.join("t1"), base.join("t2"));
    // An earlier run's folder is replaced whole, never mixed with the new files (issue 10,
    // class 10): a stale file in it is gone, and no staging folder is left behind.
    std::fs::create_dir_all(&one).unwrap();
    std::fs::write(one.join("stale.txt"), "from an earlier run").unwrap();
    let a = reproduce(&one, "1");
    assert!(!one.join("stale.txt").exists());
    let left: Vec<_> = std::fs::read_dir(&base)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".partial-") || n.contains(".old-"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
    let b = reproduce(&two, "2");
    for f in ["report.md", "report.html", "table3.csv", "results.json"] {
        assert!(one.join(f).exists(), "{f} missing");
    }
    for fig in [
        "fig11",
        "fig12",
        "fig13",
        "fig14",
        "fig15a",
        "fig15b",
        "flight_test",
    ] {
        for ext in ["svg", "png"] {
            let p = one.join(format!("{fig}.{ext}"));
            assert!(
                std::fs::metadata(&p)
                    .map(|m| m.len() > 1000)
                    .unwrap_or(false),
                "{} missing",
                p.display()
            );
        }
    }
    let md = std::fs::read_to_string(one.join("report.md")).unwrap();
    for c in ["(1)", "(2)", "(3)", "(4)", "(5)"] {
        assert!(md.contains(c), "conclusion {c} not evaluated");
    }
    // The method is read from the cases' scenarios and the settings, not written in.
    assert!(
        md.contains("the full spectrum (every exponent, one per state) with the tangent frame moved by the exact AD Jacobian, RK4 at dt = 0.002 s, QR every 0.1 s"),
        "method sentence"
    );
    let html = std::fs::read_to_string(one.join("report.html")).unwrap();
    assert!(
        html.contains("data:image/png;base64,"),
        "figures not embedded"
    );
    // The flight tests: model and data for the same closed-loop flight, each claim judged.
    assert!(
        md.contains("Flight tests (section 5.3)")
            && md.contains("Test 1, ")
            && md.contains("Test 2, ")
    );
    let ft = &a["flight_test"]["phases"];
    let names: Vec<&str> = ft
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["takeoff", "hover", "yaw", "landing"]);
    for p in ft.as_array().unwrap() {
        // The PID-flown vehicle: every closed-loop channel exponent negative.
        for c in ["x", "y", "z", "phi", "theta", "psi"] {
            assert!(p["channels"][c]["model"].as_f64().unwrap() < 0.0, "{p}");
        }
    }
    // Issue 29, item 10: Test 1's data verdict rests only on reliable channels free of
    // the commanded climb (z is commanded in takeoff and landing): here none, and the
    // report says so; unreliable estimates are marked in the table.
    let test1 = md.lines().find(|l| l.contains("Test 1, ")).unwrap();
    assert!(
        test1.contains("the data give no verdict")
            && test1.contains("z left out of the data's measures"),
        "{test1}"
    );
    assert!(!test1.contains("by the data's (reliable"), "{test1}");
    assert!(
        md.contains("UNRELIABLE (R²") && md.contains("commanded: the log follows the setpoint")
    );
    for p in ft.as_array().unwrap() {
        let z = &p["channels"]["z"];
        let climbs = ["takeoff", "landing"].contains(&p["name"].as_str().unwrap());
        assert_eq!(z["commanded"], climbs, "{p}");
    }
    assert_eq!(a["flight_test"], b["flight_test"]);
    let sweep = a["flight_test"]["yaw_sweep"].as_array().unwrap();
    assert_eq!(sweep.len(), 4);
    // Altitude holding does not see the yaw angle: the z exponent is the same for every ψ.
    let z: Vec<f64> = sweep
        .iter()
        .map(|s| s["model"][2].as_f64().unwrap())
        .collect();
    assert!(z.iter().all(|v| (v - z[0]).abs() < 1e-3), "{z:?}");
    let t3 = std::fs::read_to_string(one.join("table3.csv")).unwrap();
    assert_eq!(t3.lines().count(), 7);
    // Identical numbers whatever the thread count (wall times aside).
    let strip = |v: &Value| -> Vec<Value> {
        v["cases"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c["analysis"]["spectrum"].clone())
            .collect()
    };
    assert_eq!(strip(&a), strip(&b));
    assert!(strip(&a).iter().filter(|s| s.is_array()).count() >= 15);
    std::fs::remove_dir_all(&base).ok();
}
