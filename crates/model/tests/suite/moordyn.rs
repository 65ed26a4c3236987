//! The lumped-mass cable against MoorDyn 2.7.2 (the reference open-source lumped-mass
//! mooring code, from PyPI's `moordyn`): static shapes with the top end held at several
//! positions and lengths — taut, slack, and partly on the ground — at the same segment
//! count (our N nodes are MoorDyn's N + 1 segments). Tension at the top end and its
//! horizontal part within 0.5 %; the same nodes on the ground. Then the dynamics: the top
//! end drawn out on a ramp and moved in a 0.5 Hz, 2 m oscillation, the tension histories
//! within 2 % RMS (with MoorDyn's convention for a slack segment's damper, and bounded
//! with ours).
//!
//! The test installs `moordyn==2.7.2` into a virtual environment under `target/`. Without
//! Python ≥ 3.9 (with venv) or PyPI it says so and is skipped, except under CI=true, where
//! it must run.

use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use tetherlyap_model::scenario::{CABLE_CD_NORMAL, CABLE_CD_TANGENTIAL};
use tetherlyap_model::tether::LumpedMass;
use tetherlyap_model::tether::driven::{DrivenSample, drive_end};

fn ci() -> bool {
    std::env::var("CI").as_deref() == Ok("true")
}

/// Skips (outside CI) or fails (under CI) with the reason.
fn unavailable(why: &str) {
    assert!(!ci(), "the MoorDyn comparison cannot run under CI: {why}");
    eprintln!("skipped: the MoorDyn comparison needs {why}");
}

fn target() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target")
}

/// The venv's python with moordyn 2.7.2, or why there is none (made once: the tests of
/// this file run in parallel).
fn moordyn_python() -> Result<PathBuf, String> {
    static ONCE: std::sync::OnceLock<Result<PathBuf, String>> = std::sync::OnceLock::new();
    ONCE.get_or_init(make_venv).clone()
}

fn make_venv() -> Result<PathBuf, String> {
    let venv = target().join("moordyn-venv");
    let py = venv.join("bin/python");
    if !py.exists() {
        let ok = Command::new("python3")
            .args(["-m", "venv"])
            .arg(&venv)
            .status()
            .map_err(|e| format!("python3 ({e})"))?;
        if !ok.success() {
            return Err("python3 ≥ 3.9 with venv".into());
        }
    }
    let out = Command::new(&py)
        .args(["-m", "pip", "install", "-q", "--disable-pip-version-check"])
        .arg("moordyn==2.7.2")
        .output()
        .map_err(|e| format!("pip ({e})"))?;
    if !out.status.success() {
        return Err(format!(
            "PyPI (pip install moordyn==2.7.2: {})",
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    Ok(py)
}

/// One comparison: cable length (m), nodes, top end (m).
struct Case {
    length: f64,
    nodes: usize,
    top: [f64; 3],
    what: &'static str,
}

const WEIGHT: f64 = 0.14;
const EA: f64 = 2e4;
const DIAMETER: f64 = 3e-3;
const G: f64 = 9.81;
/// Our axial damping ratio (the scripts give MoorDyn the same damper, `BA = -2ζ`).
const DAMPING: f64 = 0.3;

fn cable(c: &Case) -> LumpedMass {
    LumpedMass {
        lambda: WEIGHT,
        length: c.length,
        stiffness: EA,
        nodes: c.nodes,
        damping_ratio: DAMPING,
        cd_normal: CABLE_CD_NORMAL,
        cd_tangential: CABLE_CD_TANGENTIAL,
        gravity: G,
        diameter: DIAMETER,
        ..LumpedMass::reference(c.nodes)
    }
}

#[test]
fn static_shapes_match_moordyn() {
    let py = match moordyn_python() {
        Ok(p) => p,
        Err(why) => return unavailable(&why),
    };
    let cases = [
        Case {
            length: 120.0,
            nodes: 10,
            top: [70.0, 0.0, 96.0],
            what: "taut",
        },
        Case {
            length: 120.0,
            nodes: 10,
            top: [60.0, 0.0, 80.0],
            what: "slack, touching down at the winch",
        },
        Case {
            length: 120.0,
            nodes: 20,
            top: [60.0, 40.0, 70.0],
            what: "slack, 20 nodes",
        },
        Case {
            length: 120.0,
            nodes: 10,
            top: [105.0, 0.0, 25.0],
            what: "partly on the ground",
        },
        Case {
            length: 60.0,
            nodes: 8,
            top: [20.0, -10.0, 50.0],
            what: "short, nearly vertical",
        },
    ];
    let input: Vec<serde_json::Value> = cases
        .iter()
        .map(|c| {
            serde_json::json!({
                "length": c.length, "segments": c.nodes + 1, "weight": WEIGHT, "ea": EA,
                "diameter": DIAMETER, "gravity": G, "damping_ratio": DAMPING, "top": c.top,
                "tmax": 200.0,
            })
        })
        .collect();
    let results: Vec<serde_json::Value> = run_script(&py, "static_shapes.py", &input.into());
    for (c, r) in cases.iter().zip(&results) {
        let f: Vec<f64> = serde_json::from_value(r["force"].clone()).unwrap();
        let z: Vec<f64> = serde_json::from_value(r["z"].clone()).unwrap();
        let (md_h, md_t) = (
            (f[0] * f[0] + f[1] * f[1]).sqrt(),
            (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt(),
        );
        let lm = cable(c);
        let nodes = lm.initial_nodes(c.top);
        let ours = lm.drone_load(c.top, [0.0; 3], &nodes, [0.0; 3]);
        let ls = lm.segment();
        let grounded_ours = (0..c.nodes)
            .filter(|i| nodes[3 * i + 2] < 0.01 * ls)
            .count();
        let grounded_md = z[1..z.len() - 1]
            .iter()
            .filter(|&&zi| zi < 0.01 * ls)
            .count();
        eprintln!(
            "{}: tension {:.5} vs MoorDyn {md_t:.5} N ({:+.3} %), horizontal {:.5} vs {md_h:.5} N, grounded nodes {grounded_ours} vs {grounded_md}",
            c.what,
            ours.tension,
            100.0 * (ours.tension / md_t - 1.0),
            ours.horizontal
        );
        assert!(
            (ours.tension - md_t).abs() < 5e-3 * md_t,
            "{}: tension",
            c.what
        );
        assert!(
            (ours.horizontal - md_h).abs() < 5e-3 * md_t,
            "{}: horizontal",
            c.what
        );
        assert_eq!(
            grounded_ours, grounded_md,
            "{}: nodes on the ground",
            c.what
        );
        // Node heights agree too (the same discretisation).
        for i in 0..c.nodes {
            let (a, b) = (nodes[3 * i + 2], z[i + 1]);
            assert!(
                (a - b).abs() < 5e-3 * c.length,
                "{}: node {} at z {a} vs {b}",
                c.what,
                i + 1
            );
        }
    }
}

/// Runs one of `tests/moordyn/`'s scripts with `input` (JSON) on stdin and parses its JSON
/// stdout; a failing script fails the test with its stderr.
fn run_script<T: serde::de::DeserializeOwned>(
    py: &PathBuf,
    script: &str,
    input: &serde_json::Value,
) -> T {
    let script = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/moordyn")
        .join(script);
    let mut child = Command::new(py)
        .arg(&script)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the venv's python starts");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.to_string().as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "MoorDyn script failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// MoorDyn's tension history for a driven top end (`dynamics.py`).
fn moordyn_history(py: &PathBuf, case: serde_json::Value) -> Vec<[f64; 2]> {
    run_script(py, "dynamics.py", &case)
}

/// Ours against MoorDyn on the two paths: RMS difference over RMS tension, one pair per
/// output sample.
fn rms_gap(ours: &[DrivenSample], md: &[[f64; 2]], name: &str) -> f64 {
    let pairs: Vec<(f64, f64)> = md
        .iter()
        .map(|[t, f]| {
            let i = (t / 0.1).round() as usize;
            assert!((ours[i].t - t).abs() < 1e-9);
            (ours[i].tension, *f)
        })
        .collect();
    let rms = |v: &mut dyn Iterator<Item = f64>| {
        let (s, n) = v.fold((0.0, 0), |(s, n), x| (s + x * x, n + 1));
        (s / n as f64).sqrt()
    };
    let diff = rms(&mut pairs.iter().map(|(a, b)| a - b));
    let size = rms(&mut pairs.iter().map(|(_, b)| *b));
    eprintln!(
        "{name}: RMS difference {diff:.4} N of RMS tension {size:.4} N ({:.2} %)",
        100.0 * diff / size
    );
    for (k, (a, b)) in pairs.iter().enumerate().step_by(20) {
        eprintln!("  t = {:.1}: {a:.4} vs {b:.4}", (k + 1) as f64 * 0.1);
    }
    diff / size
}

#[test]
fn tension_histories_match_moordyn() {
    let py = match moordyn_python() {
        Ok(p) => p,
        Err(why) => return unavailable(&why),
    };
    use std::f64::consts::PI;
    let c = Case {
        length: 120.0,
        nodes: 10,
        top: [60.0, 0.0, 80.0],
        what: "slack, touching down at the winch",
    };
    let top = c.top;
    let oscillation = move |t: f64| {
        let w = 2.0 * PI * 0.5;
        (
            [top[0] + 2.0 * (1.0 - (w * t).cos()), top[1], top[2]],
            [2.0 * w * (w * t).sin(), 0.0, 0.0],
        )
    };
    let ramp = move |t: f64| {
        let u = (t / 10.0).min(1.0);
        let v = if t < 10.0 {
            5.0 * PI / 10.0 * (PI * u).sin()
        } else {
            0.0
        };
        (
            [top[0] + 5.0 * (1.0 - (PI * u).cos()), top[1], top[2]],
            [v, 0.0, 0.0],
        )
    };
    let t_end = 20.0;
    // MoorDyn's damper acts in slack segments too and may push; ours, by default, not.
    let moordyn_like = LumpedMass {
        slack_damping: true,
        ..cable(&c)
    };
    let ours_default = cable(&c);
    for name in ["oscillation", "ramp"] {
        let run = |lm: &LumpedMass| {
            match name {
                "ramp" => drive_end(lm, &ramp, [0.0; 3], t_end, 1e-3, 0.1),
                _ => drive_end(lm, &oscillation, [0.0; 3], t_end, 1e-3, 0.1),
            }
            .unwrap()
        };
        // The coupling step 1 ms: MoorDyn moves the point linearly over a step, and at
        // 10 ms that alone shifts the tension by 3 %.
        let md = moordyn_history(
            &py,
            serde_json::json!({
                "length": c.length, "segments": c.nodes + 1, "weight": WEIGHT, "ea": EA,
                "diameter": DIAMETER, "gravity": G, "damping_ratio": DAMPING, "top": c.top,
                "tmax": 200.0, "path": name, "t_end": t_end, "dt": 0.001, "every": 100,
            }),
        );
        let same = rms_gap(&run(&moordyn_like), &md, &format!("{name}, slack damping"));
        assert!(same < 0.02, "{name}: {:.2} % RMS", 100.0 * same);
        // With our default the segments near the touchdown point, slack in turn, carry no
        // damper force: on the oscillation that is a few per cent; it must stay bounded.
        let default = rms_gap(&run(&ours_default), &md, &format!("{name}, default"));
        assert!(default < 0.08, "{name}: {:.2} % RMS", 100.0 * default);
    }
}
