//! `tetherlyap sweep` end to end (issue 13): shards merge to the local result, a killed run
//! resumes without duplicates or gaps, failed points are rows with their error, a changed
//! sweep file is refused on resume, the logistic map's Lyapunov diagram, and a job array on
//! a real Slurm (skipped, with the reason, where none runs; required under `CI=true`).

use crate::common;

use common::{ok, run};
use std::path::{Path, PathBuf};

/// A trim sweep (fast): 4 masses × 3 cable densities, the heaviest masses cannot hover.
const TRIM: &str = r#"
[base]
preset = "paper"
compute = "trim"
set = { "trim.altitude" = 60.0 }

[[axis]]
key = "vehicle.mass"
values = [1.5, 2.0, 2.5, 40.0]

[[axis]]
key = "tether.density"
linspace = { start = 1000.0, stop = 3000.0, n = 3 }
"#;

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// results.csv without its timing column (`wall_s`, the only one that differs).
fn table(dir: &Path) -> Vec<Vec<String>> {
    let mut r = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_path(dir.join("results.csv"))
        .unwrap();
    let rows: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
    let skip = rows[0].iter().position(|h| h == "wall_s").unwrap();
    rows.iter()
        .map(|rec| {
            rec.iter()
                .enumerate()
                .filter(|(k, _)| *k != skip)
                .map(|(_, c)| c.to_string())
                .collect()
        })
        .collect()
}

#[test]
fn shards_merge_to_the_local_result_and_failures_are_rows() {
    let d = common::scratch("sweep-shards");
    let file = write(&d, "trim.toml", TRIM);
    let f = file.to_str().unwrap();
    let local = d.join("local");
    let out = run(&[
        "sweep",
        f,
        "--out",
        local.to_str().unwrap(),
        "--threads",
        "2",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("3 point(s) failed") && err.contains("9–11"),
        "{err}"
    );
    let want = table(&local);
    assert_eq!(want.len(), 13, "header + 12 points");
    assert_eq!(
        want[0][..4],
        ["index", "vehicle.mass", "tether.density", "status"]
    );
    assert_eq!(want[1][..4], ["0", "1.5", "1000", "ok"]);
    assert_eq!(want[12][3], "failed");
    assert!(!want[12][4].is_empty(), "the error is kept: {:?}", want[12]);
    for n in [1usize, 2, 3, 7] {
        let dir = d.join(format!("sharded{n}"));
        for k in 0..n {
            let shard = format!("{k}/{n}");
            ok(&[
                "sweep",
                f,
                "--out",
                dir.to_str().unwrap(),
                "--shard",
                &shard,
                "--quiet",
            ]);
        }
        ok(&["sweep", "merge", dir.to_str().unwrap()]);
        assert_eq!(table(&dir), want, "{n} shards");
    }
    // A shard of another sweep file (another hash): the merge reports its rows by file and
    // line and uses none of them.
    let other = write(&d, "other.toml", &TRIM.replace("60.0", "61.0"));
    let odir = d.join("other");
    ok(&[
        "sweep",
        other.to_str().unwrap(),
        "--out",
        odir.to_str().unwrap(),
        "--shard",
        "0/2",
    ]);
    let mixed = d.join("sharded2");
    std::fs::copy(odir.join("shards/0.csv"), mixed.join("shards/9.csv")).unwrap();
    let out = run(&["sweep", "merge", mixed.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success() && err.contains("9.csv: line 2") && err.contains("another sweep"),
        "{err}"
    );
    assert_eq!(table(&mixed), want);
    std::fs::remove_file(mixed.join("shards/9.csv")).unwrap();
    // Another quantity's figure, and a quantity the sweep has not.
    let text = ok(&[
        "sweep",
        "plot",
        local.to_str().unwrap(),
        "--quantity",
        "thrust",
    ]);
    assert!(
        text.contains("thrust.svg") && local.join("thrust.png").exists(),
        "{text}"
    );
    let out = run(&[
        "sweep",
        "plot",
        local.to_str().unwrap(),
        "--quantity",
        "lambda9",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("rpm, thrust"),
        "{err}"
    );
    // A missing shard is named, with the command to rerun it.
    let dir = d.join("partial");
    ok(&["sweep", f, "--out", dir.to_str().unwrap(), "--shard", "0/3"]);
    let out = run(&["sweep", "merge", dir.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success()
            && err.contains("8 of 12 points missing")
            && err.contains("--shard 1/3, --shard 2/3"),
        "{err}"
    );
}

#[test]
fn a_killed_run_resumes_and_a_changed_sweep_is_refused() {
    let d = common::scratch("sweep-resume");
    let file = write(&d, "trim.toml", TRIM);
    let (f, out) = (file.to_str().unwrap(), d.join("out"));
    let o = out.to_str().unwrap();
    ok(&["sweep", f, "--out", o]);
    let want = table(&out);
    // As if killed: five rows kept, the sixth cut mid-line.
    let rows = std::fs::read_to_string(out.join("rows.csv")).unwrap();
    let lines: Vec<&str> = rows.lines().collect();
    let cut = format!("{}\n{}", lines[..6].join("\n"), &lines[6][..10]);
    std::fs::write(out.join("rows.csv"), cut).unwrap();
    let text = ok(&["sweep", f, "--out", o]);
    assert!(text.contains("7 points computed, 5 already done"), "{text}");
    assert_eq!(table(&out), want);
    let rows = std::fs::read_to_string(out.join("rows.csv")).unwrap();
    assert_eq!(rows.lines().count(), 13, "no duplicates, no gaps:\n{rows}");
    // Rerunning a finished sweep computes nothing.
    assert!(ok(&["sweep", f, "--out", o]).contains("0 points computed, 12 already done"));
    // A changed file is refused, unless --restart.
    write(&d, "trim.toml", &TRIM.replace("60.0", "70.0"));
    let r = run(&["sweep", f, "--out", o]);
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(
        !r.status.success() && err.contains("another sweep") && err.contains("--restart"),
        "{err}"
    );
    assert!(ok(&["sweep", f, "--out", o, "--restart"]).contains("12 points computed"));
    assert_ne!(table(&out), want);
}

#[test]
fn the_logistic_maps_lyapunov_diagram() {
    let d = common::scratch("sweep-logistic");
    let file = write(
        &d,
        "logistic.toml",
        r#"
[base]
system = "logistic"
compute = "lyap"
set = { "lyap.time" = 100000, "lyap.transient" = 1000 }

[[axis]]
key = "r"
values = [3.5, 3.6, 3.83, 3.835, 4.0]
"#,
    );
    let out = d.join("out");
    ok(&[
        "sweep",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    let lambda = |k: usize| v["rows"][k]["lambda1"].as_f64().unwrap();
    // Period 4 at 3.5 and the period-3 window near 3.83: λ < 0; chaos at 3.6; ln 2 at 4.
    assert!(
        lambda(0) < -0.1 && lambda(2) < -0.01 && lambda(3) < -0.01,
        "{v}"
    );
    assert!(lambda(1) > 0.1);
    assert!((lambda(4) - 2f64.ln()).abs() < 2e-3, "{}", lambda(4));
    // The same number as `lyap` itself at that parameter.
    let direct = common::json(&[
        "lyap",
        "logistic",
        "--set",
        "r=3.6",
        "--time",
        "100000",
        "--transient",
        "1000",
        "--json",
    ]);
    assert_eq!(direct["exponents"][0].as_f64().unwrap(), lambda(1));
    assert!(out.join("lambda1.png").exists() && out.join("lambda1.svg").exists());
}

#[test]
fn a_one_point_sweep_gives_lyaps_numbers_for_every_integrator() {
    // One run plan (the library's): the fixed step shortened to divide the QR interval,
    // dopri5's largest step, the defaults — bit for bit the same from `lyap` and a sweep.
    let d = common::scratch("sweep-one-plan");
    for integrator in ["rk4", "sdirk2", "dopri5"] {
        let file = write(
            &d,
            &format!("{integrator}.toml"),
            &format!(
                r#"
[base]
system = "rossler"
compute = "lyap"
set = {{ "lyap.time" = 40, "lyap.transient" = 2, "lyap.tau" = 0.35, "lyap.dt" = 0.013, "lyap.integrator" = "{integrator}" }}

[[axis]]
key = "a"
values = [0.2]
"#
            ),
        );
        let out = d.join(integrator);
        ok(&[
            "sweep",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ]);
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap())
                .unwrap();
        let direct = common::json(&[
            "lyap",
            "rossler",
            "--time",
            "40",
            "--transient",
            "2",
            "--tau",
            "0.35",
            "--dt",
            "0.013",
            "--integrator",
            integrator,
            "--json",
        ]);
        for i in 0..3 {
            let swept = v["rows"][0][format!("lambda{}", i + 1)].as_f64().unwrap();
            let lyap = direct["exponents"][i].as_f64().unwrap();
            assert_eq!(swept.to_bits(), lyap.to_bits(), "{integrator}: λ{}", i + 1);
        }
    }
}

#[test]
fn bad_sweep_input_is_named() {
    let d = common::scratch("sweep-bad");
    let cases = [
        (
            TRIM.replace("values = [1.5", "valuez = [1.5"),
            "unknown field `valuez`",
        ),
        (TRIM.replace("vehicle.mass", "vehicle.nope"), "vehicle.nope"),
        (
            TRIM.replace("\"trim.altitude\" = 60.0", ""),
            "trim.altitude",
        ),
    ];
    for (text, want) in cases {
        let file = write(&d, "bad.toml", &text);
        let out = run(&[
            "sweep",
            file.to_str().unwrap(),
            "--out",
            d.join("o").to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            !out.status.success() && err.contains(want) && err.contains("bad.toml"),
            "{want}: {err}"
        );
    }
    let file = write(&d, "good.toml", TRIM);
    for shard in ["3/3", "x", "1/0"] {
        let out = run(&["sweep", file.to_str().unwrap(), "--shard", shard]);
        assert!(
            String::from_utf8_lossy(&out.stderr).contains("expected K/N"),
            "{shard}"
        );
    }
    let out = run(&["sweep", "merge", d.join("nothing").to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("not a sweep folder"));
}

#[test]
fn a_job_array_on_slurm_equals_the_local_run() {
    if !common::slurm_or_skip() {
        return;
    }
    let d = common::scratch("sweep-slurm");
    let file = write(&d, "trim.toml", TRIM);
    let f = file.to_str().unwrap();
    let local = d.join("local");
    ok(&["sweep", f, "--out", local.to_str().unwrap()]);
    let dir = d.join("slurm");
    let text = ok(&[
        "sweep",
        "slurm",
        f,
        "--out",
        dir.to_str().unwrap(),
        "--array-size",
        "4",
        "--submit",
        "--wait",
    ]);
    assert!(text.contains("submitted job"), "{text}");
    let script = std::fs::read_to_string(dir.join("slurm/job.sh")).unwrap();
    assert!(script.contains("#SBATCH --array=0-3"), "{script}");
    assert_eq!(table(&dir), table(&local));
}

/// Lorenz's spectrum over ρ: about 0.15 s a point, slow enough to catch a run midway.
const LORENZ: &str = r#"
[base]
system = "lorenz"
compute = "lyap"
set = { "lyap.time" = 20000.0, "lyap.transient" = 10.0 }

[[axis]]
key = "rho"
linspace = { start = 24.0, stop = 40.0, n = 16 }
"#;

/// Waits (at most 60 s) until `path` exists and holds more than `lines` lines.
fn wait_for_lines(path: &Path, lines: usize) {
    for _ in 0..600 {
        if std::fs::read_to_string(path).is_ok_and(|t| t.lines().count() > lines) {
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    panic!("{} never had {lines} lines", path.display());
}

#[test]
fn item_3_a_second_run_into_the_same_folder_refuses_naming_the_first() {
    let d = common::scratch("sweep-lock");
    let file = write(&d, "lorenz.toml", LORENZ);
    let (f, out) = (file.to_str().unwrap(), d.join("out"));
    let o = out.to_str().unwrap();
    let mut first = std::process::Command::new(env!("CARGO_BIN_EXE_tetherlyap"))
        .args(["sweep", f, "--out", o, "--threads", "1", "--quiet"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    wait_for_lines(&out.join("rows.csv"), 2);
    let second = run(&["sweep", f, "--out", o, "--threads", "2"]);
    let err = String::from_utf8_lossy(&second.stderr);
    assert!(!second.status.success(), "{err}");
    assert!(
        err.contains("being written by another run")
            && err.contains(&format!("pid {}", first.id())),
        "{err}"
    );
    assert!(first.wait().unwrap().success());
    // The first run's folder is whole: merge finds every point, once, and the numbers are
    // those of a run of its own.
    let merged = ok(&["sweep", "merge", o]);
    assert!(merged.contains("16 of 16 points"), "{merged}");
    let rows = std::fs::read_to_string(out.join("rows.csv")).unwrap();
    assert_eq!(rows.lines().count(), 17, "{rows}");
    let alone = d.join("alone");
    ok(&["sweep", f, "--out", alone.to_str().unwrap()]);
    assert_eq!(table(&out), table(&alone));
}

#[test]
fn item_3_rows_that_do_not_fit_are_reported_and_computed_again() {
    let d = common::scratch("sweep-invalid");
    let file = write(&d, "trim.toml", TRIM);
    let (f, out) = (file.to_str().unwrap(), d.join("out"));
    let o = out.to_str().unwrap();
    ok(&["sweep", f, "--out", o]);
    let want = table(&out);
    let text = std::fs::read_to_string(out.join("rows.csv")).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    // Line 2: an index past the grid (the issue's `67,3.559…`); line 3: point 1's row
    // claiming another mass; line 4: another sweep's hash; and a line of garbage.
    lines[1] = lines[1].replacen(
        &format!("{},", lines[1].split(',').next().unwrap()),
        "67,",
        1,
    );
    let cells: Vec<&str> = lines[2].split(',').collect();
    lines[2] = std::iter::once(cells[0])
        .chain(std::iter::once("99.5"))
        .chain(cells[2..].iter().copied())
        .collect::<Vec<_>>()
        .join(",");
    let hash = lines[3].rsplit(',').next().unwrap().to_string();
    lines[3] = lines[3].replace(&hash, "0123456789abcdef");
    lines.push("67,3.559,ok".into());
    std::fs::write(out.join("rows.csv"), lines.join("\n") + "\n").unwrap();
    let again = run(&["sweep", f, "--out", o]);
    let err = String::from_utf8_lossy(&again.stderr);
    let stdout = String::from_utf8_lossy(&again.stdout);
    assert!(again.status.success(), "{err}");
    for want in [
        "line 2: bad point index `67`",
        "line 3: point",
        "line 4: a row of another sweep",
        "line 14:",
    ] {
        assert!(err.contains(want), "{want}: {err}");
    }
    assert!(
        stdout.contains("3 points computed, 9 already done"),
        "{stdout}"
    );
    assert_eq!(table(&out), want);
    // The row file now holds only rows that fit: a second resume warns of nothing.
    let clean = run(&["sweep", f, "--out", o]);
    let err = String::from_utf8_lossy(&clean.stderr);
    assert!(!err.contains("not used"), "{err}");
    // In a shard the merge reports such a row and counts its point as missing.
    std::fs::create_dir_all(out.join("shards")).unwrap();
    let header = std::fs::read_to_string(out.join("rows.csv"))
        .unwrap()
        .lines()
        .next()
        .unwrap()
        .to_string();
    std::fs::write(
        out.join("shards/0.csv"),
        format!("{header}\n12,1.5,1000,ok,,1,2,3,4,5,0.1,{hash}\n"),
    )
    .unwrap();
    let m = run(&["sweep", "merge", o, "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&m.stdout).unwrap();
    assert_eq!(v["invalid_rows"].as_array().unwrap().len(), 1, "{v}");
    assert_eq!(table(&out), want);
}

#[test]
fn item_4_a_lyap_sweep_records_the_step_it_ran_and_warns() {
    let d = common::scratch("sweep-step");
    let file = write(
        &d,
        "steps.toml",
        r#"
[base]
system = "lorenz"
compute = "lyap"
set = { "lyap.time" = 100.0, "lyap.transient" = 10.0 }

[[axis]]
key = "lyap.dt"
values = [0.5, 5.0, 0.03, 0.01]
"#,
    );
    let out = d.join("out");
    let r = run(&[
        "sweep",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(r.status.success(), "{err}");
    assert!(
        err.contains("lyap.dt = 0.5 runs at 0.1") && err.contains("(points 0"),
        "{err}"
    );
    assert!(err.contains("lyap.dt = 0.03 runs at 0.025"), "{err}");
    assert!(!err.contains("lyap.dt = 0.01 "), "{err}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    let dt: Vec<f64> = (0..4)
        .map(|i| v["rows"][i]["dt"].as_f64().unwrap())
        .collect();
    assert_eq!(dt, [0.1, 0.1, 0.025, 0.01]);
    // Each row equals `lyap` at the step it ran.
    let direct = common::json(&[
        "lyap",
        "lorenz",
        "--time",
        "100",
        "--transient",
        "10",
        "--dt",
        "0.025",
        "--json",
    ]);
    assert_eq!(v["rows"][2]["lambda1"], direct["exponents"][0]);
    assert_eq!(v["rows"][2]["lambda1_stderr"], direct["stderr"][0]);
}

#[test]
fn item_5_a_misspelt_window_fails_before_any_point_is_computed() {
    let d = common::scratch("sweep-window");
    let file = write(
        &d,
        "w.toml",
        r#"
[base]
preset = "paper-flight"
compute = "analyze"
window = "hovr"

[[axis]]
key = "wind.steady[0]"
values = [0.0, 1.0]
"#,
    );
    let out = d.join("out");
    let r = run(&[
        "sweep",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(!r.status.success(), "{err}");
    assert!(
        err.contains("base.window") && err.contains("`hovr`") && err.contains("hover"),
        "{err}"
    );
    assert!(!out.join("rows.csv").exists(), "nothing computed");
    let file = write(
        &d,
        "dg.toml",
        &std::fs::read_to_string(&file).unwrap().replace(
            "window = \"hovr\"",
            "delta_gamma = [\"takeoff\", \"landng\"]",
        ),
    );
    let r = run(&[
        "sweep",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(!r.status.success() && err.contains("`landng`"), "{err}");
}

#[test]
fn item_5_a_comment_does_not_refuse_the_resume_and_numbers_are_shortest() {
    let d = common::scratch("sweep-comment");
    let text = r#"
[base]
system = "logistic"
compute = "lyap"
set = { "lyap.time" = 1000, "lyap.transient" = 100 }

[[axis]]
key = "r"
values = [1e-300, 3.9]
"#;
    let file = write(&d, "l.toml", text);
    let (f, out) = (file.to_str().unwrap(), d.join("out"));
    ok(&["sweep", f, "--out", out.to_str().unwrap()]);
    write(
        &d,
        "l.toml",
        &format!("# the logistic map\n{text}\n# r is the growth rate\n"),
    );
    let again = ok(&["sweep", f, "--out", out.to_str().unwrap()]);
    assert!(
        again.contains("0 points computed, 2 already done"),
        "{again}"
    );
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let first = csv.lines().nth(1).unwrap();
    assert!(first.starts_with("0,1e-300,ok,"), "{first}");
    // λ = ln r + … : about −690.8, written as the shortest exact decimal.
    let lambda: f64 = first.split(',').nth(4).unwrap().parse().unwrap();
    assert!((lambda - 1e-300f64.ln()).abs() < 1.0, "{first}");
    assert!(csv.len() < 2000, "no 300-digit decimals: {csv}");
}

#[test]
fn item_5_analyze_exponents_is_a_sweep_key_and_results_carry_standard_errors() {
    let d = common::scratch("sweep-exponents");
    let file = write(
        &d,
        "k.toml",
        r#"
[base]
preset = "paper"
compute = "analyze"
set = { "sim.duration" = 20.0, "phase" = [], "analyze.exponents" = 3 }

[[axis]]
key = "wind.steady[0]"
values = [0.0, 2.0]
"#,
    );
    let out = d.join("out");
    ok(&[
        "sweep",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    let row = &v["rows"][0];
    for q in [
        "lambda1",
        "lambda1_stderr",
        "sum_stderr",
        "gamma_z",
        "gamma_z_stderr",
    ] {
        assert!(row[q].is_number(), "{q}: {row}");
    }
    // Three exponents: three channels, the others do not exist.
    assert!(
        row["gamma_phi"].is_null() && row["gamma_phi_stderr"].is_null(),
        "{row}"
    );
    // The point's λ1 is `analyze --exponents 3`'s.
    let direct = common::json(&[
        "analyze",
        "--set",
        "sim.duration=20",
        "--set",
        "phase=[]",
        "--exponents",
        "3",
        "--json",
    ]);
    assert_eq!(row["lambda1"], direct["spectrum"][0]);
    assert_eq!(row["lambda1_stderr"], direct["stderr"][0]);
    let bad = write(
        &d,
        "bad.toml",
        &std::fs::read_to_string(&file)
            .unwrap()
            .replace("\"analyze.exponents\" = 3", "\"analyze.exponents\" = 2.5"),
    );
    let r = run(&[
        "sweep",
        bad.to_str().unwrap(),
        "--out",
        d.join("o2").to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(
        !r.status.success() && err.contains("analyze.exponents = 2.5"),
        "{err}"
    );
}

#[test]
fn item_5_a_four_axis_sweep_says_it_draws_no_figure() {
    let d = common::scratch("sweep-four");
    let file = write(
        &d,
        "four.toml",
        r#"
[base]
preset = "paper"
compute = "trim"
set = { "trim.altitude" = 60.0 }

[[axis]]
key = "vehicle.mass"
values = [1.5, 2.0]
[[axis]]
key = "tether.density"
values = [1000.0, 2000.0]
[[axis]]
key = "vehicle.rotor_radius"
values = [0.2, 0.226]
[[axis]]
key = "environment.air_density"
values = [1.1, 1.2]
"#,
    );
    let out = d.join("out");
    let text = ok(&[
        "sweep",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        text.contains("no figure: the sweep has 4 dimensions"),
        "{text}"
    );
    assert!(!text.contains("rpm.svg"), "{text}");
    assert!(!out.join("rpm.svg").exists());
}

#[test]
fn item_5_slurm_scripts_refuse_a_partition_with_a_line_break_and_quote_the_log_path() {
    let d = common::scratch("sweep slurm script");
    let file = write(&d, "trim.toml", TRIM);
    let out = d.join("out dir");
    let r = run(&[
        "sweep",
        "slurm",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--partition",
        "debug\n#SBATCH --account=someone-else",
    ]);
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(!r.status.success() && err.contains("--partition"), "{err}");
    ok(&[
        "sweep",
        "slurm",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--partition",
        "debug",
    ]);
    let script = std::fs::read_to_string(out.join("slurm/job.sh")).unwrap();
    let line = script
        .lines()
        .find(|l| l.starts_with("#SBATCH --output="))
        .unwrap();
    assert!(
        line.contains("\"") && line.contains("out dir/slurm/%A_%a.out\""),
        "{line}"
    );
    assert_eq!(script.matches("#SBATCH").count(), 5, "{script}");
}

/// Waits (at most 180 s) until none of the Slurm `jobs` is queued or running.
fn wait_for_jobs(jobs: &[&str]) {
    for _ in 0..1800 {
        let out = std::process::Command::new("squeue")
            .args(["-h", "-o", "%i", "-j", &jobs.join(",")])
            .output()
            .unwrap();
        if String::from_utf8_lossy(&out.stdout).trim().is_empty() {
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    panic!("Slurm jobs {jobs:?} did not end");
}

#[test]
fn item_3_a_job_array_resubmitted_while_the_first_runs_refuses_and_the_folder_stays_whole() {
    if !common::slurm_or_skip() {
        return;
    }
    let d = common::scratch("sweep-resubmit");
    // 40 points, about 6 s on one core: Slurm takes a second or two to start a job.
    let file = write(&d, "lorenz.toml", &LORENZ.replace("n = 16", "n = 40"));
    let f = file.to_str().unwrap();
    let dir = d.join("map");
    let submit = || {
        let text = ok(&[
            "sweep",
            "slurm",
            f,
            "--out",
            dir.to_str().unwrap(),
            "--array-size",
            "1",
            "--submit",
        ]);
        text.lines()
            .find_map(|l| l.strip_prefix("submitted job "))
            .unwrap_or_else(|| panic!("no job id: {text}"))
            .trim()
            .to_string()
    };
    let first = submit();
    // The first array's task is writing its shard; the same array is submitted again.
    wait_for_lines(&dir.join("shards/0.csv"), 2);
    let second = submit();
    wait_for_jobs(&[&first, &second]);
    let log = std::fs::read_to_string(dir.join(format!("slurm/{second}_0.out"))).unwrap();
    assert!(
        log.contains("being written by another run")
            && log.contains(&format!("Slurm job {first}_0")),
        "{log}"
    );
    ok(&["sweep", "merge", dir.to_str().unwrap()]);
    let rows = std::fs::read_to_string(dir.join("shards/0.csv")).unwrap();
    assert_eq!(rows.lines().count(), 41, "every point once:\n{rows}");
    let local = d.join("local");
    ok(&[
        "sweep",
        f,
        "--out",
        local.to_str().unwrap(),
        "--threads",
        "2",
    ]);
    assert_eq!(table(&dir), table(&local));
}

/// The texts of an SVG, in order.
fn svg_texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .map(|part| {
            part.split('>')
                .nth(1)
                .unwrap_or("")
                .split('<')
                .next()
                .unwrap_or("")
                .trim()
                .replace("&amp;", "&")
        })
        .collect()
}

/// Rewrites column `col` of `rows.csv` in `dir` row by row with `f(index, old)`.
fn edit_column(dir: &Path, col: &str, f: impl Fn(usize, &str) -> String) {
    let path = dir.join("rows.csv");
    let mut r = csv::Reader::from_path(&path).unwrap();
    let header = r.headers().unwrap().clone();
    let k = header.iter().position(|h| h == col).unwrap();
    let rows: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
    let mut w = csv::Writer::from_path(&path).unwrap();
    w.write_record(&header).unwrap();
    for rec in rows {
        let index: usize = rec[0].parse().unwrap();
        let mut cells: Vec<String> = rec.iter().map(String::from).collect();
        cells[k] = f(index, &rec[k]);
        w.write_record(&cells).unwrap();
    }
    w.flush().unwrap();
}

#[test]
fn item_12_partly_failed_replicates_are_counted_and_noise_draws_no_sign_line() {
    let d = common::scratch("sweep-heat");
    // Lorenz's exponents over two parameters, three replicates of the initial state's x.
    let file = write(
        &d,
        "heat.toml",
        r#"
[base]
system = "lorenz"
compute = "lyap"
set = { "lyap.time" = 20.0, "lyap.transient" = 1.0 }

[[axis]]
key = "rho"
linspace = { start = 24.0, stop = 30.0, n = 3 }

[[axis]]
key = "sigma"
linspace = { start = 9.0, stop = 11.0, n = 12 }

[[axis]]
key = "beta"
seeds = 3
"#,
    );
    let out = d.join("out");
    let o = out.to_str().unwrap();
    ok(&["sweep", file.to_str().unwrap(), "--out", o]);
    // Point 0's cell loses one of its three replicates; λ1 made noise around zero, with a
    // standard error larger than the change (0.005 a point, 0.0029 a cell of three).
    edit_column(&out, "status", |i, s| {
        if i == 1 { "failed".into() } else { s.into() }
    });
    edit_column(&out, "lambda1", |i, _| {
        if i == 1 {
            String::new()
        } else if (i / 3) % 2 == 0 {
            "0.002".into()
        } else {
            "-0.002".into()
        }
    });
    edit_column(&out, "lambda1_stderr", |_, _| "0.005".into());
    ok(&["sweep", "plot", o]);
    let svg = std::fs::read_to_string(out.join("lambda1.svg")).unwrap();
    let t = svg_texts(&svg);
    assert!(t.iter().any(|s| s == "2 of 3"), "{t:?}");
    // The title (one line, or two where it is long: never clipped).
    let title = t[..2].join(" ");
    assert!(title.contains("hatched: some replicates failed"), "{title}");
    // Noise of ±0.002 within its errors: no sign line, and the title does not claim one.
    assert!(!title.contains("change of sign"), "{title}");
    // Every tick label reads cleanly (no 36.77272727272727).
    for s in &t[2..] {
        assert!(!s.contains("0000000") && s.len() < 40, "label `{s}`");
    }
    assert!(t.iter().any(|s| s == "9.36"), "rounded sigma ticks: {t:?}");
    // Errors smaller than the change: the line and its note.
    edit_column(&out, "lambda1_stderr", |_, _| "0.0001".into());
    ok(&["sweep", "plot", o]);
    let svg = std::fs::read_to_string(out.join("lambda1.svg")).unwrap();
    assert!(svg_texts(&svg)[..2].join(" ").contains("change of sign"));
}

#[test]
fn item_12_a_logspace_axis_is_drawn_on_a_log_axis() {
    let d = common::scratch("sweep-log");
    let file = write(
        &d,
        "log.toml",
        r#"
[base]
system = "lorenz"
compute = "lyap"
set = { "lyap.time" = 10.0, "lyap.transient" = 1.0 }

[[axis]]
key = "rho"
logspace = { start = 1.0, stop = 1000.0, n = 30 }
"#,
    );
    let out = d.join("out");
    ok(&[
        "sweep",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let svg = std::fs::read_to_string(out.join("lambda1.svg")).unwrap();
    let t = svg_texts(&svg);
    // Decades as ticks, as a log axis has them; a linear axis from 1 to 1000 has none of 10.
    for decade in ["1", "10", "100", "1000"] {
        assert!(t.iter().any(|s| s == decade), "`{decade}` missing: {t:?}");
    }
}

#[test]
fn item_12_only_the_spectrums_quantities_are_titled_with_the_window() {
    let d = common::scratch("sweep-window-title");
    let file = write(
        &d,
        "w.toml",
        r#"
[base]
preset = "paper-flight"
compute = "analyze"
window = "hover"
set = { "sim.duration" = 40.0, "phase" = [{ name = "hover", start = 30.0, end = 40.0 }], "analyze.exponents" = 1 }

[[axis]]
key = "wind.steady[0]"
values = [0.0, 2.0]
"#,
    );
    let out = d.join("out");
    let o = out.to_str().unwrap();
    ok(&["sweep", file.to_str().unwrap(), "--out", o]);
    let title = |q: &str| {
        ok(&["sweep", "plot", o, "--quantity", q]);
        svg_texts(&std::fs::read_to_string(out.join(format!("{q}.svg"))).unwrap())[0].clone()
    };
    assert!(title("lambda1").contains("of the phase `hover`"));
    assert!(title("lambda1_stderr").contains("of the phase `hover`"));
    assert!(!title("lift_off").contains("of the phase"));
    assert!(!title("max_tension").contains("of the phase"));
}
