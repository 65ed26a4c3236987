//! What every CLI test needs: run the binary (from the workspace root, so that relative
//! paths such as `examples/lorenz.toml` resolve), read its JSON, and a scratch folder.
#![allow(dead_code)] // each test binary uses its own subset

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The workspace root.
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
