//! `tetherlyap sweep` end to end (issue 13): shards merge to the local result, a killed run
//! resumes without duplicates or gaps, failed points are rows with their error, a changed
//! sweep file is refused on resume, the logistic map's Lyapunov diagram, and a job array on
//! a real Slurm (skipped, with the reason, where none runs; required under `CI=true`).

mod common;

use common::run;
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

fn ok(args: &[&str]) -> String {
    let out = run(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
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
    // A shard of another sweep file (another hash) is refused by the merge, by name.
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
        !out.status.success() && err.contains("9.csv") && err.contains("another sweep"),
        "{err}"
    );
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

/// Whether a Slurm cluster answers here.
fn slurm_runs() -> bool {
    std::process::Command::new("sinfo")
        .arg("-h")
        .output()
        .is_ok_and(|o| o.status.success())
}

#[test]
fn a_job_array_on_slurm_equals_the_local_run() {
    if !slurm_runs() {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "CI=true: Slurm must be running here (.ci/run starts it with ci/slurm-up.sh)"
        );
        eprintln!(
            "skipped: no Slurm cluster answers `sinfo` here (ci/slurm-up.sh starts one as root)"
        );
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
