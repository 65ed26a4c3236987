//! What every CLI test needs: run the binary (from the workspace root, so that relative
//! paths such as `examples/lorenz.toml` resolve), read its JSON, and a scratch folder.
#![allow(dead_code)]

pub mod ulog_writer;

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The workspace root.
/// `../shared/data/REL` beside the repository, or `None` (the test says it is skipped)
/// where it is absent; under `CI=true` its absence fails.
pub fn shared_data(rel: &str) -> Option<PathBuf> {
    let p = root().join("../shared/data").join(rel);
    if p.exists() {
        return Some(p);
    }
    assert!(
        std::env::var("CI").as_deref() != Ok("true"),
        "{} is missing under CI",
        p.display()
    );
    eprintln!("skipped: {} is absent", p.display());
    None
}

pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Runs `tetherlyap ARGS` from the workspace root.
pub fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tetherlyap"))
        .current_dir(root())
        .args(args)
        .output()
        .expect("binary runs")
}

/// Runs `tetherlyap ARGS`, requires success and parses stdout as one JSON value.
pub fn json(args: &[&str]) -> Value {
    let out = run(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

/// A scratch folder unique to this test process and `tag`.
pub fn scratch(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("tetherlyap-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `tetherlyap ARGS`, requires success and returns stdout.
pub fn ok(args: &[&str]) -> String {
    let out = run(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Runs `tetherlyap ARGS`, requires failure and returns stderr.
pub fn refused(args: &[&str]) -> String {
    let out = run(args);
    assert!(!out.status.success(), "{args:?} succeeded");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Whether a Slurm cluster answers here; where none does, says the test is skipped and
/// why, and fails under `CI=true` (.ci/run starts one with ci/slurm-up.sh).
pub fn slurm_or_skip() -> bool {
    let up = Command::new("sinfo")
        .arg("-h")
        .output()
        .is_ok_and(|o| o.status.success());
    if !up {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "CI=true: Slurm must be running here (.ci/run starts it with ci/slurm-up.sh)"
        );
        eprintln!(
            "skipped: no Slurm cluster answers `sinfo` here (ci/slurm-up.sh starts one as root)"
        );
    }
    up
}
