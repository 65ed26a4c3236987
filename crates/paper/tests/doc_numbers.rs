//! Issue 29, item 13: the tension-wind numbers that docs/cli/sweep.md quotes are this build's. Two points of
//! `examples/sweeps/tension_wind.toml` are computed again and must equal the committed
//! results (`docs/figures/sweep_tension_wind.json`, written by `docs/figures/regenerate.sh`),
//! and every number the page quotes of them is formed from those results here.

use std::path::Path;
use tetherlyap_sweep::{Status, Sweep, compute_for, evaluate};

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// `v` with `d` decimals and a typographic minus, as the docs write numbers (a value that
/// rounds to zero without its sign).
fn show(v: f64, d: usize) -> String {
    let text = format!("{v:.d$}");
    let text = if text
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        text.trim_start_matches('-').to_string()
    } else {
        text
    };
    match text.strip_prefix('-') {
        Some(rest) => format!("−{rest}"),
        None => text,
    }
}

#[test]
fn readme_tension_wind_numbers_are_this_builds() {
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(root().join("docs/figures/sweep_tension_wind.json")).unwrap(),
    )
    .unwrap();
    let rows = json["rows"].as_array().unwrap();
    let sweep = Sweep::read(&root().join("examples/sweeps/tension_wind.toml")).unwrap();
    assert_eq!(
        json["hash"],
        sweep.hash.as_str(),
        "the committed results are of this sweep file"
    );
    let compute = compute_for(&sweep).unwrap();
    let columns = compute.columns();
    for index in [0, sweep.len() - 1] {
        let row = evaluate(&sweep, compute.as_ref(), index);
        assert_eq!(row.status, Status::Ok, "{}", row.error);
        for (c, q) in columns.iter().zip(&row.quantities) {
            let committed = rows[index][c.as_str()].as_f64().unwrap_or(f64::NAN);
            // To 1e-12: this test and the CLI are different binaries, and where a libm call
            // is folded at compile time in one and not the other the last bit may differ.
            assert!(
                (committed - q).abs() <= 1e-12 * q.abs().max(1e-300)
                    || (committed.is_nan() && q.is_nan()),
                "point {index}, {c}: committed {committed}, this build {q} (run bash docs/figures/regenerate.sh)"
            );
        }
    }
    // docs/cli/sweep.md's paragraph, from the committed results.
    let band = |lo: f64, hi: f64, q: &str| -> Vec<f64> {
        rows.iter()
            .filter(|r| (lo..=hi).contains(&r["tether.tension"].as_f64().unwrap()))
            .map(|r| r[q].as_f64().unwrap())
            .collect()
    };
    let range = |v: &[f64], d: usize| {
        let (a, b) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |m, x| {
            (m.0.min(*x), m.1.max(*x))
        });
        (show(a, d), show(b, d))
    };
    let most = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
    let readme = std::fs::read_to_string(root().join("docs/cli/sweep.md"))
        .unwrap()
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    let (a, b) = range(&band(15.0, 19.0, "lambda1"), 3);
    let mut want = vec![format!(
        "λ1 from {a} to {b} 1/s, standard errors up to {}",
        show(most(&band(15.0, 19.0, "lambda1_stderr")), 2)
    )];
    let (a, b) = range(&band(20.0, 20.0, "lambda1"), 3);
    want.push(format!(
        "at 20 N λ1 is {a} to {b}, within its standard error ({}",
        show(most(&band(20.0, 20.0, "lambda1_stderr")), 2)
    ));
    let (a, b) = range(&band(21.0, 21.0, "lambda1"), 3);
    want.push(format!(
        "at 21 N λ1 is +{a} to +{b} 1/s (standard errors up to {})",
        show(most(&band(21.0, 21.0, "lambda1_stderr")), 2)
    ));
    let sums = [
        (15.0, 18.0, "up to 18 N"),
        (19.0, 19.0, "at 19 N"),
        (20.0, 20.0, "at 20 N"),
        (21.0, 21.0, "at 21 N"),
    ];
    for (lo, hi, what) in sums {
        let (a, b) = range(&band(lo, hi, "sum"), 1);
        want.push(format!(
            "{a} to {b}{} {what}",
            if lo == 15.0 { " 1/s" } else { "" }
        ));
    }
    for w in &want {
        eprintln!("{w}");
    }
    for w in want {
        assert!(readme.contains(&w), "docs/cli/sweep.md lacks `{w}`");
    }
}
