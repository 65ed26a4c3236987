//! The fuzz targets' committed seeds and kept crashes (`fuzz/seeds/`, `fuzz/artifacts-kept/`)
//! replayed through the binary on the stable toolchain, as part of every test run: each
//! input must end in a result or an error, never a panic (exit code 101). The campaigns
//! themselves need nightly and run by hand (CONTRIBUTING.md, "Fuzzing").

use crate::common;

use std::path::{Path, PathBuf};

/// The files of `fuzz/seeds/TARGET` and `fuzz/artifacts-kept/TARGET`.
fn corpus(target: &str) -> Vec<PathBuf> {
    let root = common::root().join("fuzz");
    let mut files: Vec<PathBuf> = ["seeds", "artifacts-kept"]
        .iter()
        .filter_map(|d| std::fs::read_dir(root.join(d).join(target)).ok())
        .flatten()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    files
}

/// Runs the binary on `args`; a panic (exit code 101) fails, naming the input.
fn no_panic(input: &Path, args: &[&str]) {
    let out = common::run(args);
    assert_ne!(
        out.status.code(),
        Some(101),
        "{}: {args:?} panicked:\n{}",
        input.display(),
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn every_seed_and_kept_crash_ends_in_a_result_or_an_error() {
    let d = common::scratch("fuzz-corpus");
    let mut replayed = 0;
    for f in corpus("csv") {
        no_panic(
            &f,
            &[
                "lyap-series",
                f.to_str().unwrap(),
                "--column",
                "x",
                "--json",
            ],
        );
        replayed += 1;
    }
    for target in ["ulog", "dataflash", "tlog"] {
        for f in corpus(target) {
            no_panic(&f, &["flightlog", f.to_str().unwrap(), "--json"]);
            replayed += 1;
        }
    }
    for f in corpus("expression") {
        // The target's system: x and y from the first two lines, a parameter k.
        let bytes = std::fs::read(&f).unwrap();
        let Ok(text) = String::from_utf8(bytes) else {
            continue;
        };
        let mut lines = text.splitn(2, '\n');
        let (fx, fy) = (lines.next().unwrap_or(""), lines.next().unwrap_or("0"));
        let quote = |s: &str| format!("{:?}", s);
        let system = d.join("system.toml");
        std::fs::write(
            &system,
            format!(
                "name = \"fuzz\"\nkind = \"flow\"\nvars = [\"x\", \"y\"]\nx0 = [0.25, -2.0]\n[params]\nk = 1.5\n[rhs]\nx = {}\ny = {}\n",
                quote(fx),
                quote(fy)
            ),
        )
        .unwrap();
        no_panic(
            &f,
            &[
                "lyap",
                system.to_str().unwrap(),
                "--time",
                "1",
                "--transient",
                "0",
                "--json",
            ],
        );
        replayed += 1;
    }
    for f in corpus("scenario") {
        // The scenario text, then `KEY=VALUE` overrides after a line `---`: built and trimmed.
        let text = std::fs::read_to_string(&f).unwrap_or_default();
        let (file, sets) = text.split_once("\n---\n").unwrap_or((&text, ""));
        let scenario = d.join("scenario.toml");
        std::fs::write(&scenario, file).unwrap();
        let mut args = vec!["trim".to_string(), scenario.display().to_string()];
        for l in sets.lines().take(4).filter(|l| l.contains('=')) {
            args.extend(["--set".to_string(), l.to_string()]);
        }
        args.extend([
            "--altitude".to_string(),
            "50".to_string(),
            "--json".to_string(),
        ]);
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        no_panic(&f, &refs);
        replayed += 1;
    }
    for f in corpus("sweep") {
        // Checked and laid out as a job array (no point computed).
        let out = d.join(format!(
            "sweep-{}",
            f.file_stem().unwrap().to_string_lossy()
        ));
        no_panic(
            &f,
            &[
                "sweep",
                "slurm",
                f.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ],
        );
        replayed += 1;
    }
    assert!(replayed >= 12, "{replayed} inputs replayed");
}
