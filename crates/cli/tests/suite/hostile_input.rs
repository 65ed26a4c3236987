//! Hostile input refused with a clear error (issue 10): what broke —
//! - class 5: a constant series made `lyap-series` grow quadratically (3 GB, 30 s for 20,000
//!   rows); a Theiler window longer than the series was accepted;
//! - classes 3 and 4: sizes and step counts were allocated or run before they were checked
//!   (terabyte grids, runs of hours);
//! - class 6: NaN and inf cells passed silently (λ with std NaN, C_T = NaN, a Theiler window
//!   moved from 4 to 500 samples), and CSV line numbers skipped blank lines.

use crate::common;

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

/// Classes 3 and 4: every step count, grid and table is computed before the work and held
/// against a limit; over it, an error with the number and the setting (and how to raise
/// it), at once.
#[test]
fn work_and_memory_are_checked_before_the_work() {
    let cases: [(&[&str], &str); 10] = [
        (
            &["simulate", "--set", "sim.duration=1e10"],
            "sim.duration / sim.dt implies 5.00e12 steps",
        ),
        (&["simulate", "--set", "sim.duration=1e308"], "steps"),
        (&["simulate", "--set", "sim.dt=1e-300"], "1.40e302 steps"),
        (
            &[
                "simulate",
                "--preset",
                "paper-flight",
                "--set",
                "sensors.rate=1e9",
            ],
            "sensors.rate",
        ),
        (
            &[
                "simulate",
                "--set",
                "wind.dryden={w20=7.7, altitude=100.0, airspeed=1e17}",
            ],
            "Dryden grid",
        ),
        (&["lyap", "lorenz", "--dt", "1e-300"], "dt = 1e-300 implies"),
        (
            &["lyap", "lorenz", "--tau", "1e-300"],
            "tau = 1e-300 implies",
        ),
        (&["lyap", "henon", "--transient", "1e18"], "1.00e18 steps"),
        (
            &[
                "lyap",
                "lorenz",
                "--integrator",
                "dopri5",
                "--rtol",
                "1e-300",
            ],
            "below 1e-14",
        ),
        (&["analyze", "--tau", "1e-300"], "tau = 1e-300 implies"),
    ];
    for (args, want) in cases {
        let start = std::time::Instant::now();
        let err = refused(args);
        assert!(err.contains(want), "{args:?}: {err}");
        assert!(
            err.contains("--max-steps") || err.contains("--max-memory") || err.contains("rtol")
        );
        assert!(
            !err.contains("000000000000"),
            "{args:?}: a 300-digit number in {err}"
        );
        // Refused up front, not after minutes of work (a generous bound for a loaded CI).
        assert!(
            start.elapsed().as_secs() < 20,
            "{args:?} took {:?}",
            start.elapsed()
        );
    }
    // A log resampled at a tiny step (or with a gap of hours) is counted first.
    let mut log = String::from("t,x,y,z,phi,theta,psi\n");
    for i in 0..200 {
        let t = i as f64 * 0.05;
        log.push_str(&format!("{t},{},0,{},0,0,0\n", t.sin(), t.cos()));
    }
    let f = write("log.csv", &log);
    let err = refused(&["flightlog", &f, "--dt", "1e-9"]);
    assert!(
        err.contains("rows") && err.contains("--max-memory"),
        "{err}"
    );
    // The limits are settings: lowered, they refuse what the defaults allow.
    assert!(
        run(&["lyap", "lorenz", "--time", "10", "--json"])
            .status
            .success()
    );
    let err = refused(&["--max-steps", "1000", "lyap", "lorenz", "--time", "10"]);
    assert!(err.contains("limit of 1000"), "{err}");
    let err = refused(&["--max-memory", "0.000001", "simulate"]);
    assert!(err.contains("output table"), "{err}");
}

use crate::common::ulog_writer;

fn raw(kind: u8, payload: &[u8]) -> Vec<u8> {
    let mut r = (payload.len() as u16).to_le_bytes().to_vec();
    r.push(kind);
    r.extend(payload);
    r
}

/// Classes 1 and 11: records shorter than their type needs (an `A` of one byte, a `P`
/// whose key runs past its payload) once panicked inside px4-ulog, and one record of the
/// wrong size ended the read; a NaN quaternion rejected the whole log. Now each damaged
/// record (framing intact) is skipped and named by its offset, and the rest is read.
#[test]
fn damaged_ulog_records_are_skipped_not_fatal() {
    let pos: Vec<(f64, [f64; 3])> = (0..600)
        .map(|i| (0.1 * i as f64, [0.0, 0.0, -10.0]))
        .collect();
    let att: Vec<(f64, [f64; 4])> = (0..600)
        .map(|i| {
            let q = if i == 300 {
                [f64::NAN, 0.0, 0.0, 0.0]
            } else {
                [1.0, 0.0, 0.0, 0.0]
            };
            (0.1 * i as f64 + 0.05, q)
        })
        .collect();
    let (bytes, offsets) = ulog_writer::ulog(&pos, &att);
    let at = offsets[100];
    let mut bad = Vec::new();
    bad.extend(raw(b'A', &[0]));
    bad.extend(raw(b'P', &[200, b'x', b'y']));
    // A position record two bytes short of its format.
    let mut short = 0u16.to_le_bytes().to_vec();
    short.extend(7_000_000u64.to_le_bytes());
    short.extend([0u8; 10]);
    bad.extend(raw(b'D', &short));
    let mut damaged = bytes[..at].to_vec();
    damaged.extend(&bad);
    damaged.extend(&bytes[at..]);
    let f = common::scratch("hostile").join("damaged.ulg");
    std::fs::write(&f, &damaged).unwrap();
    let path = f.to_str().unwrap();
    let err = refused(&["flightlog", path]);
    assert!(
        err.contains("3 damaged record(s)")
            && err.contains(&format!("at byte {at}"))
            && err.contains("--allow-truncated"),
        "{err}"
    );
    assert!(err.len() < 1000, "a short message, not a dump: {err}");
    let out = run(&["flightlog", path, "--allow-truncated", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let warn = String::from_utf8(out.stderr).unwrap();
    assert!(warn.contains("1 position or attitude sample(s)"), "{warn}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let skipped = v["skipped"].as_array().unwrap();
    assert_eq!(skipped.len(), 3, "{skipped:?}");
    assert_eq!(skipped[0]["offset"].as_u64(), Some(at as u64));
    assert_eq!(v["non_finite_dropped"], 1);
    // Everything after the damage is read: the log ends near 59.9 s, not at 10 s.
    assert!(v["end"].as_f64().unwrap() > 59.0, "{}", v["end"]);
    // The wrong-size record is named by its size, not by a dump of its format.
    let what = skipped[2]["what"].as_str().unwrap();
    assert!(
        what.contains("its 20 data bytes do not match the 22 that the format of topic vehicle_local_position declares")
            && what.len() < 300,
        "{what}"
    );

    // Class 12: a log cut inside its first position record once said only "no
    // vehicle_local_position samples"; now it says where the file was cut.
    let cut = &bytes[..offsets[0] + 5];
    let f = common::scratch("hostile").join("cut.ulg");
    std::fs::write(&f, cut).unwrap();
    let err = refused(&["flightlog", f.to_str().unwrap(), "--allow-truncated"]);
    assert!(
        err.contains("no vehicle_local_position samples before the file is cut short at byte")
            && err.contains(&format!("at byte {}", offsets[0])),
        "{err}"
    );
}

/// Class 7 (degenerate results) and 12 (messages): each is an error or a stated undefined
/// value, and messages name what the user wrote.
#[test]
fn degenerate_inputs_and_messages() {
    let out = run(&["delta-gamma", "0.1", "-0.1"]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("undefined") && !text.contains("inf"),
        "{text}"
    );
    let err = refused(&[
        "identify", "inertia", "--mass", "1", "--r", "0.2", "--a", "1", "--omega", "0",
    ]);
    assert!(err.contains("--omega must be a positive"), "{err}");
    let err = refused(&["simulate", "--set", "sim.dt=200"]);
    assert!(
        err.contains("sim.dt") && err.contains("longer than the simulation"),
        "{err}"
    );
    let mut sine = String::from("x\n");
    for i in 0..2000 {
        sine.push_str(&format!("{}\n", (i as f64 * 0.37).sin()));
    }
    let f = write("plain.csv", &sine);
    let err = refused(&[
        "lyap-series",
        &f,
        "--column",
        "x",
        "--dt",
        "0.1",
        "--trajectory-len",
        "0",
    ]);
    assert!(err.contains("--trajectory-len 0"), "{err}");
    // An unknown key given with --set is named by its full path.
    let err = refused(&["simulate", "--set", "vehicle.masss=2"]);
    assert!(
        err.contains("unknown key `vehicle.masss`") && err.contains("`mass`"),
        "{err}"
    );
    // A negative value is refused by its range check, not by clap's "use -- -5" advice.
    let err = refused(&["lyap", "lorenz", "--time", "-5"]);
    assert!(err.contains("time (-5)") && !err.contains("tip"), "{err}");
    // An escape reports the component's value, not a negative "absolute value".
    let out = run(&[
        "lyap",
        "lorenz",
        "--set",
        "rho=1e6",
        "--dt",
        "0.5",
        "--time",
        "10",
        "--transient",
        "0",
    ]);
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(!err.contains("|x["), "{err}");
}

/// Class 8: `analyze` on a flight that fails midway (a pitch flip) printed nothing and
/// wrote no folder; now the finished windows are printed and written, marked incomplete,
/// and the exit code is still 1.
#[test]
fn analyze_keeps_what_finished_before_a_failure() {
    let dir = common::scratch("hostile").join("flip");
    let schedule =
        "rotors.schedule=[[0,0,0,0,0],[5,11000,11000,11000,11000],[8,11500,11500,10500,10500]]";
    let out = run(&[
        "analyze",
        "--set",
        schedule,
        "--set",
        "sim.duration=30",
        "--set",
        "phase=[]",
        "--json",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("Euler angles singular") && err.contains("stopped early"),
        "{err}"
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("the partial result");
    assert_eq!(v["complete"], false);
    assert_eq!(v["airborne"]["end_reason"], "simulation failed");
    assert_eq!(v["spectrum"].as_array().unwrap().len(), 12);
    assert!(dir.join("trajectory.csv").exists() && dir.join("channels.svg").exists());
    let saved: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).unwrap()).unwrap();
    assert_eq!(saved["complete"], false);
    assert!(
        saved["error"]
            .as_str()
            .unwrap()
            .contains("Euler angles singular")
    );
}

/// Class 9: output paths are checked before the work (once `reproduce --out /proc/sys/nope`
/// computed for 17 s and then failed; `lyap --plot out.pdf` failed after the run).
#[test]
fn output_paths_are_checked_before_the_work() {
    let cases: [(&[&str], &str); 5] = [
        (
            &["reproduce", "--out", "/proc/sys/nope"],
            "--out /proc/sys/nope",
        ),
        (
            &["lyap", "lorenz", "--plot", "out.pdf"],
            "must end in .svg or .png",
        ),
        (
            &["lyap", "lorenz", "--history", "/nonexistent/h.csv"],
            "does not exist",
        ),
        (
            &["simulate", "--plot", "/nonexistent/t.svg"],
            "does not exist",
        ),
        (
            &["analyze", "--out", "/proc/sys/nope"],
            "--out /proc/sys/nope: the folder /proc/sys is not writable",
        ),
    ];
    // The messages are those of the checks made before the work: the failures after it
    // read "cannot write …" or "Permission denied".
    for (args, want) in cases {
        let err = refused(args);
        assert!(err.contains(want), "{args:?}: {err}");
    }
}

/// Class 3: a log with a 4.8-hour hole in its position samples was interpolated across it
/// (a straight line of invented data, 1.7 million rows at 10 ms). Now the gap is reported
/// with where and how long it is; `--max-gap` bridges it on request.
#[test]
fn gaps_in_a_log_are_reported_not_interpolated() {
    let gap = 4.8 * 3600.0;
    let pos: Vec<(f64, [f64; 3])> = (0..600)
        .map(|i| {
            let t = 0.1 * i as f64 + if i >= 300 { gap } else { 0.0 };
            (t, [0.0, (0.3 * t).sin(), -10.0])
        })
        .collect();
    let att: Vec<(f64, [f64; 4])> = (0..600)
        .map(|i| {
            let t = 0.1 * i as f64 + 0.05 + if i >= 300 { gap } else { 0.0 };
            (t, [1.0, 0.0, 0.0, 0.0])
        })
        .collect();
    let (bytes, _) = ulog_writer::ulog(&pos, &att);
    let f = common::scratch("hostile").join("gap.ulg");
    std::fs::write(&f, &bytes).unwrap();
    let path = f.to_str().unwrap();
    // The gap splits the log into two flights, listed; the first (as long as the second)
    // is analysed, the other chosen by --flight; one past the last is refused, listing them.
    let out = run(&["flightlog", path, "--json"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(
        err.contains("2 flight(s)") && err.contains("--flight N"),
        "{err}"
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["flight"], 1);
    let fl = v["flights"].as_array().unwrap();
    assert_eq!(fl.len(), 2);
    assert!(
        (fl[1]["start"].as_f64().unwrap() - (gap + 30.0)).abs() < 0.2,
        "{fl:?}"
    );
    assert!((v["end"].as_f64().unwrap() - 29.85).abs() < 0.2, "{v}");
    let out = run(&["flightlog", path, "--flight", "2", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["flight"], 2);
    assert!(
        (v["time_origin"].as_f64().unwrap() - (gap + 30.0)).abs() < 0.2,
        "{v}"
    );
    let err = refused(&["flightlog", path, "--flight", "3"]);
    assert!(
        err.contains("holds 2 flight(s)") && err.contains("2: "),
        "{err}"
    );
    let err = refused(&["flightlog", path, "--flight", "0"]);
    assert!(err.contains("numbered from 1"), "{err}");
    let err = refused(&["flightlog", path, "--flight", "first"]);
    assert!(err.contains("or `all`"), "{err}");
    // Every flight in one run: one analysis each, in time order.
    let out = run(&["flightlog", path, "--flight", "all", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let each = v["analyses"].as_array().unwrap();
    assert_eq!((each.len(), v["flight"].as_str()), (2, Some("all")));
    assert_eq!(
        (each[0]["flight"].as_u64(), each[1]["flight"].as_u64()),
        (Some(1), Some(2))
    );
    let out_dir = common::scratch("hostile").join("all-out");
    let err = refused(&[
        "flightlog",
        path,
        "--flight",
        "all",
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert!(err.contains("--flight N"), "{err}");
    // Asked for, the gap is bridged: one flight (here at a coarse step, to keep the grid
    // small).
    let out = run(&[
        "flightlog",
        path,
        "--max-gap",
        "20000",
        "--dt",
        "10",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = refused(&["flightlog", path, "--max-gap", "-1"]);
    assert!(err.contains("--max-gap must be a positive time"), "{err}");
}

/// Class 10: `analyze --out` and `flightlog --out` into a folder from an earlier run once
/// wrote the new files beside the old ones (an interruption left them mixed). Now the
/// folder is written whole in a sibling `NAME.partial-PID` and moved into place: the
/// earlier run's files are gone, and no staging folder is left behind.
#[test]
fn output_folders_are_replaced_whole() {
    let root = common::scratch("hostile").join("staged");
    let _ = std::fs::remove_dir_all(&root);
    std::fs::create_dir_all(root.join("an")).unwrap();
    std::fs::write(root.join("an").join("stale.txt"), "from an earlier run").unwrap();
    let out = run(&[
        "analyze",
        "--set",
        "sim.duration=30",
        "--set",
        "phase=[]",
        "--quiet",
        "--out",
        root.join("an").to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let an = root.join("an");
    assert!(!an.join("stale.txt").exists());
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(an.join("results.json")).unwrap()).unwrap();
    assert_eq!(v["complete"], true);
    assert!(an.join("trajectory.csv").exists() && an.join("channels.png").exists());

    let mut log = String::from("t,x,y,z,phi,theta,psi\n");
    for i in 0..400 {
        let t = i as f64 * 0.05;
        log.push_str(&format!(
            "{t},{},{},{},0,0,0\n",
            t.sin(),
            (1.3 * t).cos(),
            (0.7 * t).sin()
        ));
    }
    let f = write("staged_log.csv", &log);
    std::fs::create_dir_all(root.join("fl")).unwrap();
    std::fs::write(root.join("fl").join("stale.txt"), "old").unwrap();
    let out = run(&["flightlog", &f, "--out", root.join("fl").to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!root.join("fl").join("stale.txt").exists());
    assert!(root.join("fl").join("flightlog.json").exists());
    let left: Vec<String> = std::fs::read_dir(&root)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".partial-") || n.contains(".old-"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
    // A file where the folder should go is refused before the work.
    std::fs::write(root.join("file"), "").unwrap();
    let err = refused(&[
        "flightlog",
        &f,
        "--out",
        root.join("file").to_str().unwrap(),
    ]);
    assert!(err.contains("exists and is not a folder"), "{err}");
}

/// Class 6, the other half: where a user asks for it (`--drop-non-finite`), rows with a
/// NaN or infinite cell are left out and counted (with their lines) instead of refused.
#[test]
fn non_finite_rows_can_be_dropped_with_a_count() {
    let f = write(
        "drop.csv",
        "rpm,thrust,torque\n1000,1.0,0.01\n2000,inf,0.04\n\n3000,9.0,NaN\n4000,16.0,0.16\n5000,25.0,0.25\n",
    );
    let err = refused(&["identify", "rotor", &f, "--radius", "0.2"]);
    assert!(err.contains("--drop-non-finite"), "{err}");
    let out = run(&[
        "identify",
        "rotor",
        &f,
        "--radius",
        "0.2",
        "--drop-non-finite",
        "--json",
    ]);
    assert!(out.status.success());
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("2 rows with a non-finite cell left out (lines 3, 5)"),
        "{err}"
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["n"], 3);
    // thrust = k Ω² exactly on the rows kept: k_F = 1 / (1000 rpm in rad/s)².
    let w = 1000.0 * std::f64::consts::PI / 30.0;
    let k = v["k_f"].as_f64().unwrap();
    assert!((k * w * w - 1.0).abs() < 1e-9, "{k}");

    let mut text = String::from("x\n");
    let mut v = 0.3f64;
    for i in 0..3000 {
        v = 3.9 * v * (1.0 - v);
        text.push_str(&if i % 1000 == 7 {
            "nan\n".to_string()
        } else {
            format!("{v}\n")
        });
    }
    let f = write("drop_series.csv", &text);
    let out = run(&[
        "lyap-series",
        &f,
        "--column",
        "x",
        "--dt",
        "1",
        "--drop-non-finite",
        "--json",
    ]);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["dropped_rows"], 3);
    assert_eq!(v["samples"], 2997);
    // Every row non-finite: nothing is left, and the message says why.
    let f = write("all_nan.csv", "x\nnan\ninf\n");
    let err = refused(&[
        "lyap-series",
        &f,
        "--column",
        "x",
        "--dt",
        "1",
        "--drop-non-finite",
    ]);
    assert!(err.contains("no data rows left: 2 rows"), "{err}");
}
