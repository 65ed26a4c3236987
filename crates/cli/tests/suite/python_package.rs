//! The Python package (`python/`), built the documented way (`pip install ./python`) into a
//! virtual environment under `target/`, then its pytest suite run against nolds 0.6.2 (from
//! PyPI) and against this crate's CLI binary on the same inputs, its type hints checked by
//! mypy, and its examples run as scripts. Without Python ≥ 3.9 (with venv and pip) or
//! PyPI the test says so and is skipped, except under CI=true, where it must run.

use crate::common;

use std::path::Path;
use std::process::Command;

/// What the tests import besides the package. scikit-learn (nolds's RANSAC fit) is left
/// out: with scipy it is the largest download by far, for one test that skips without it
/// (`pip install scikit-learn` into the venv runs it).
const PEERS: &[&str] = &[
    "pytest",
    "nolds==0.6.2",
    "numpy",
    "matplotlib",
    "pandas",
    "mypy",
    "lyapynov==1.0.1",
];

fn ci() -> bool {
    std::env::var("CI").as_deref() == Ok("true")
}

/// Skips (outside CI) or fails (under CI) with the reason.
fn unavailable(why: &str) {
    assert!(!ci(), "the Python package test cannot run under CI: {why}");
    eprintln!("skipped: the Python package test needs {why}");
}

fn run(cmd: &mut Command, what: &str) -> Result<(), String> {
    let out = cmd
        .output()
        .map_err(|e| format!("{what}: cannot start: {e}"))?;
    if out.status.success() {
        Ok(())
    } else {
        Err(format!(
            "{what} failed ({}):\n{}\n{}",
            out.status,
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        ))
    }
}

/// The wheel's build reuses the library crates the workspace's tests compiled (the Python
/// crate is a workspace member, and python/Cargo.toml pins the features that the tests'
/// dev-dependencies unify): compiling them again costs CI about 90 s of its budget. Under
/// CI that is a failure naming the crates; elsewhere (a test run of one package, whose
/// features differ) it is only said.
fn check_reuse(pip_log: &str) {
    let again: Vec<&str> = pip_log
        .lines()
        .filter_map(|l| l.split_once("Compiling ").map(|(_, c)| c.trim()))
        .filter(|c| c.starts_with("tetherlyap-") && !c.starts_with("tetherlyap-py "))
        .collect();
    if again.is_empty() {
        return;
    }
    let why = format!(
        "the wheel's build compiled the library crates again ({}): a dependency's features \
         differ between the workspace's test build and the Python crate's (see \"Feature \
         pins\" in python/Cargo.toml; compare `cargo tree --workspace -e features` with \
         `cargo tree -p tetherlyap-py -e normal,build,features`)",
        again.join(", ")
    );
    assert!(!ci(), "{why}");
    eprintln!("note: {why}");
}

fn python_ok() -> bool {
    Command::new("python3")
        .args([
            "-c",
            "import sys, venv, ensurepip; sys.exit(0 if sys.version_info >= (3, 9) else 1)",
        ])
        .output()
        .is_ok_and(|o| o.status.success())
}

#[test]
fn the_python_package_builds_and_passes_its_tests() {
    if !python_ok() {
        return unavailable("python3 ≥ 3.9 with venv and pip");
    }
    let root = common::root();
    let venv = root.join("target/py-venv");
    let py = venv.join("bin/python");
    if !py.exists() {
        run(
            Command::new("python3").arg("-m").arg("venv").arg(&venv),
            "python3 -m venv",
        )
        .unwrap();
    }
    let pip = |args: &[&str]| {
        let mut c = Command::new(&py);
        c.args(["-m", "pip", "install", "-q", "--disable-pip-version-check"])
            .args(args);
        c
    };
    if let Err(e) = run(&mut pip(PEERS), "pip install (the test's peers, from PyPI)") {
        return unavailable(&format!("PyPI ({e})"));
    }
    // The documented install; --force-reinstall so that a changed crate is rebuilt.
    let log = pip(&["-v", "--no-deps", "--force-reinstall"])
        .arg(root.join("python"))
        .output()
        .expect("pip install ./python: cannot start");
    let text = format!(
        "{}\n{}",
        String::from_utf8_lossy(&log.stdout),
        String::from_utf8_lossy(&log.stderr)
    );
    assert!(log.status.success(), "pip install ./python failed:\n{text}");
    check_reuse(&text);
    let bin = env!("CARGO_BIN_EXE_tetherlyap");
    let tests = root.join("python/tests");
    // From a scratch folder: `python -m pytest` puts its working directory first on the
    // path, and python/tetherlyap there (without the built extension) would shadow the
    // installed package.
    let work = common::scratch("python_pytest");
    run(
        Command::new(&py)
            .args(["-m", "pytest", "-q", "-p", "no:cacheprovider", "--rootdir"])
            .arg(root.join("python"))
            .arg(&tests)
            .current_dir(&work)
            .env("TETHERLYAP_BIN", bin)
            .env("MPLBACKEND", "Agg"),
        "pytest python/tests",
    )
    .unwrap();
    run(
        Command::new(&py)
            .args(["-m", "mypy", "--ignore-missing-imports", "--no-incremental"])
            .arg(root.join("python/tetherlyap")),
        "mypy python/tetherlyap",
    )
    .unwrap();
    let figures = common::scratch("python_examples");
    for example in ["fig11_channels.py", "flight_csv.py"] {
        let script = root.join("python/examples").join(example);
        run(
            Command::new(&py)
                .arg(&script)
                .arg(figures.join(Path::new(example).with_extension("png")))
                .current_dir(&figures)
                .env("MPLBACKEND", "Agg"),
            example,
        )
        .unwrap();
        assert!(
            figures
                .join(Path::new(example).with_extension("png"))
                .exists()
        );
    }
}
