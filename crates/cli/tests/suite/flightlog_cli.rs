//! `flightlog` on a synthetic log written by `simulate` (Dryden turbulence): per phase and
//! channel an exponent (or the reason there is none) and the standard deviation.

use crate::common;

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
    let out = run(&[
        "flightlog",
        log.to_str().unwrap(),
        "--phase",
        "late=500:600",
    ]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("--phase late=500:600: 0 samples"));
    let out = run(&["flightlog", log.to_str().unwrap(), "--dt", "0"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("--dt must be a positive step"));
    let out = run(&["flightlog", log.to_str().unwrap(), "--phase", "bad=5:1"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("end must come after the start"));
    let ulg = dir.join("x.ulg");
    std::fs::write(&ulg, b"ULog").unwrap();
    let out = run(&["flightlog", ulg.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("x.ulg") && err.contains("not a ULog file"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

use crate::common::ulog_writer;

/// A 60 s ULog: climb to 30 m over 5–15 s, hover, descend over 40–50 s; north drifts as
/// 0.5 sin(0.3 t), heading (clockwise from north) 0.2 t.
fn synthetic_ulog() -> (Vec<u8>, Vec<usize>) {
    let up = |t: f64| match t {
        t if t < 5.0 => 0.0,
        t if t < 15.0 => 3.0 * (t - 5.0),
        t if t < 40.0 => 30.0,
        t if t < 50.0 => 30.0 - 3.0 * (t - 40.0),
        _ => 0.0,
    };
    let pos: Vec<(f64, [f64; 3])> = (0..600)
        .map(|i| {
            let t = 0.1 * i as f64;
            (t, [0.5 * (0.3 * t).sin(), 0.0, -up(t)])
        })
        .collect();
    let att: Vec<(f64, [f64; 4])> = (0..1200)
        .map(|i| {
            let t = 0.05 * i as f64;
            let h = 0.1 * t; // half of the heading 0.2 t
            (t, [h.cos(), 0.0, 0.0, h.sin()])
        })
        .collect();
    ulog_writer::ulog(&pos, &att)
}

#[test]
fn ulog_frames_phases_and_truncation() {
    let dir = common::scratch("ulog");
    let (bytes, offsets) = synthetic_ulog();
    let file = dir.join("flight.ulg");
    std::fs::write(&file, &bytes).unwrap();
    let out_dir = dir.join("out");
    let j = common::json(&[
        "flightlog",
        file.to_str().unwrap(),
        "--detect-phases",
        "--json",
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    let names: Vec<&str> = j["phases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["takeoff", "hover", "landing"]);
    let p = &j["phases"];
    let near = |v: &Value, want: f64| (v.as_f64().unwrap() - want).abs() < 0.6;
    // 5 % and 95 % of the 30 m rise: 0.5 s and 9.5 s into the ramps.
    assert!(near(&p[0]["start"], 5.5) && near(&p[0]["end"], 14.5), "{p}");
    assert!(
        near(&p[2]["start"], 40.5) && near(&p[2]["end"], 49.5),
        "{p}"
    );
    for key in ["x", "y", "z", "phi", "theta", "psi"] {
        assert!(p[1]["channels"][key]["std"].is_number(), "{key}");
    }
    // Our frames: x = east, y = north, z = up; ψ = π/2 − heading.
    let csv = std::fs::read_to_string(out_dir.join("log.csv")).unwrap();
    let row: Vec<f64> = csv
        .lines()
        .find(|l| l.starts_with("25,") || l.starts_with("25.0"))
        .or_else(|| csv.lines().nth(251))
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    let t = row[0];
    assert!((row[2] - 0.5 * (0.3 * t).sin()).abs() < 1e-3, "{row:?}");
    assert!(
        row[1].abs() < 1e-9 && (row[3] - 30.0).abs() < 1e-6,
        "{row:?}"
    );
    let psi = std::f64::consts::FRAC_PI_2 - 0.2 * t;
    assert!((row[6] - psi).abs() < 1e-4, "{row:?} vs ψ {psi}");
    for f in [
        "responses.svg",
        "divergence.svg",
        "std.svg",
        "flightlog.json",
    ] {
        assert!(out_dir.join(f).exists(), "{f}");
    }
    // Cut inside the 1000th data record: an error naming its offset, or the data before it.
    let at = offsets[1000];
    let cut = dir.join("cut.ulg");
    std::fs::write(&cut, &bytes[..at + 5]).unwrap();
    let out = run(&["flightlog", cut.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        err.contains(&format!("starts at byte {at}")) && err.contains("--allow-truncated"),
        "{err}"
    );
    let j = common::json(&[
        "flightlog",
        cut.to_str().unwrap(),
        "--allow-truncated",
        "--json",
    ]);
    assert_eq!(j["damage"]["offset"].as_u64(), Some(at as u64));
    // 1000 records at 30 per second of log: about 33 s kept.
    assert!(
        (j["end"].as_f64().unwrap() - 33.3).abs() < 0.2,
        "{}",
        j["end"]
    );
}

#[test]
fn simulate_writes_a_reproducible_noisy_flight_log() {
    let dir = common::scratch("flight-log");
    let (truth, log, again) = (
        dir.join("truth.csv"),
        dir.join("log.csv"),
        dir.join("again.csv"),
    );
    for (out, fl) in [(&truth, &log), (&dir.join("t2.csv"), &again)] {
        let o = run(&[
            "simulate",
            "--preset",
            "paper-flight",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
            "--flight-log",
            fl.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let (a, b) = (
        std::fs::read_to_string(&log).unwrap(),
        std::fs::read_to_string(&again).unwrap(),
    );
    assert_eq!(a, b, "same seed, same log");
    let rows = |s: &str| -> Vec<Vec<f64>> {
        s.lines()
            .skip(1)
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect()
    };
    let (m, t) = (rows(&a), rows(&std::fs::read_to_string(&truth).unwrap()));
    assert_eq!(m.len(), t.len());
    // Measured minus true: the configured noise, 0.02 m and 0.002 rad (1σ), mean zero.
    for (c, sd) in [
        (1, 0.02),
        (2, 0.02),
        (3, 0.02),
        (4, 0.002),
        (5, 0.002),
        (6, 0.002),
    ] {
        let e: Vec<f64> = m.iter().zip(&t).map(|(a, b)| a[c] - b[c]).collect();
        let n = e.len() as f64;
        let mean = e.iter().sum::<f64>() / n;
        let s = (e.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt();
        assert!(
            (s / sd - 1.0).abs() < 0.05 && mean.abs() < 0.05 * sd,
            "column {c}: {mean} ± {s}"
        );
    }
}

/// Estimates that cannot be believed are marked, in the text and the JSON (issue 12): a
/// sine's channel is periodic (its slope is the phase drift), a fit of R² < 0.8 is not a
/// slope; a chaotic channel is left unmarked.
#[test]
fn unreliable_estimates_are_marked() {
    let d = common::scratch("unreliable");
    let mut log = String::from("t,x,y,z,phi,theta,psi\n");
    // x: a 1.3 Hz sine over 3 s; y: the logistic map at r = 3.99 (chaotic, but white at
    // this sampling); z: Hénon's x (chaotic, broadband).
    let (mut v, mut hx, mut hy) = (0.3f64, 0.1f64, 0.1f64);
    for i in 0..300 {
        let t = i as f64 * 0.01;
        v = 3.99 * v * (1.0 - v);
        let nx = 1.0 - 1.4 * hx * hx + hy;
        hy = 0.3 * hx;
        hx = nx;
        log.push_str(&format!(
            "{t},{},{v},{hx},0,0,0\n",
            (2.0 * std::f64::consts::PI * 1.3 * t).sin()
        ));
    }
    let file = d.join("marked.csv");
    std::fs::write(&file, log).unwrap();
    let v = common::json(&["flightlog", file.to_str().unwrap(), "--json"]);
    let ch = &v["phases"][0]["channels"];
    assert_eq!(ch["x"]["periodic"], true, "{}", ch["x"]);
    assert_eq!(ch["x"]["reliable"], false);
    assert_eq!(ch["z"]["periodic"], false, "{}", ch["z"]);
    assert!(ch["z"]["line_share"].as_f64().unwrap() < 0.5);
    for c in ["x", "y", "z"] {
        let r2 = ch[c]["r2"].as_f64().unwrap_or(0.0);
        let marked = ch[c]["noise_like"] == true || ch[c]["periodic"] == true || r2 < 0.8;
        assert_eq!(ch[c]["reliable"], !marked, "{c}: {}", ch[c]);
    }
    let out = common::run(&["flightlog", file.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&out.stdout);
    let x_line = text
        .lines()
        .find(|l| l.trim_start().starts_with("x "))
        .unwrap();
    assert!(x_line.contains("UNRELIABLE (periodic"), "{text}");
}

/// A DataFlash log is read by its content (with or without the `.bin` extension), its
/// cut last record a note; a log without the EKF's position is refused naming it.
#[test]
fn flightlog_reads_a_dataflash_log_by_its_content() {
    let Some(p) = common::shared_data("dataflash/test.BIN") else {
        return;
    };
    let dir = common::scratch("dataflash");
    let plain = dir.join("log_without_extension");
    std::fs::copy(&p, &plain).unwrap();
    for f in [&p, &plain] {
        let out = common::run(&["flightlog", f.to_str().unwrap(), "--json"]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{err}");
        assert!(
            err.contains("position from NKF1, attitude from ATT"),
            "{err}"
        );
        assert!(err.contains("cut") && err.contains("dropped"), "{err}");
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["format"], "dataflash");
        assert!(v["damage"].is_null());
    }
    // The first 4 KiB hold formats and parameters only.
    let head = dir.join("head.bin");
    std::fs::write(&head, &std::fs::read(&p).unwrap()[..4096]).unwrap();
    let e = common::refused(&["flightlog", head.to_str().unwrap()]);
    assert!(e.contains("head.bin") && e.contains("XKF1 or NKF1"), "{e}");
}

/// `simulate --log` writes a ULog that our reader and pyulog read back to the simulated
/// values (the trajectory CSV of the same run): positions in NED, the attitude's
/// quaternion, the rotor speeds and the tension, to float32 precision.
#[test]
fn simulate_writes_a_ulog_that_readers_open() {
    let dir = common::scratch("simulate-ulog");
    let (ulg, csv) = (dir.join("sim.ulg"), dir.join("sim.csv"));
    let out = run(&[
        "simulate",
        "--set",
        "sim.duration=30",
        "--log",
        ulg.to_str().unwrap(),
        "--out",
        csv.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-6 * b.abs().max(1.0);
    // Our reader: our frames back.
    let f = tetherlyap_flightlog::ulog::read(&ulg).unwrap();
    assert_eq!(f.position.len(), rows.len());
    assert!(f.skipped.is_empty() && f.damage.is_none());
    for ((t, p), r) in f.position.iter().zip(&rows) {
        assert!((t - r[0]).abs() < 1e-6);
        for (k, c) in ["x", "y", "z"].iter().enumerate() {
            assert!(
                close(p[k], r[col(c)]),
                "{c} at {t}: {} vs {}",
                p[k],
                r[col(c)]
            );
        }
    }
    for ((t, a), r) in f.attitude.iter().zip(&rows) {
        for (k, c) in ["phi", "theta", "psi"].iter().enumerate() {
            let d = (a[k] - r[col(c)]).rem_euclid(std::f64::consts::TAU);
            assert!(d.min(std::f64::consts::TAU - d) < 1e-6, "{c} at {t}");
        }
    }
    // pyulog 1.3.
    let py = common::root().join("target/py-venv/bin/python");
    let script = "import sys\nfrom pyulog import ULog\nu = ULog(sys.argv[1])\n\
        d = {m.name: m.data for m in u.data_list}\np = d['vehicle_local_position']\n\
        a = d['actuator_outputs']\nt = d['tether_status']\n\
        for i in range(len(p['timestamp'])):\n    print(p['timestamp'][i], p['x'][i], p['y'][i], p['z'][i], \
        a['output[0]'][i], t['tension'][i])\n";
    let out = std::process::Command::new(&py)
        .args(["-c", script, ulg.to_str().unwrap()])
        .output();
    let out = match out {
        Ok(o) if o.status.success() => o,
        other => {
            assert!(
                std::env::var("CI").as_deref() != Ok("true"),
                "CI=true: pyulog must be installed in target/py-venv: {other:?}"
            );
            eprintln!("skipped: no pyulog in target/py-venv (pip install pyulog==1.3.0)");
            return;
        }
    };
    let dumped = String::from_utf8(out.stdout).unwrap();
    let got: Vec<Vec<f64>> = dumped
        .lines()
        .map(|l| l.split_whitespace().map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(got.len(), rows.len());
    for (g, r) in got.iter().zip(&rows) {
        assert!((g[0] * 1e-6 - r[0]).abs() < 1e-6);
        // NED: north, east, down.
        assert!(close(g[1], r[col("y")]) && close(g[2], r[col("x")]) && close(g[3], -r[col("z")]));
        assert!(
            close(g[4], r[col("rpm1")]) && close(g[5], r[col("tension")]),
            "{g:?}"
        );
    }
}
