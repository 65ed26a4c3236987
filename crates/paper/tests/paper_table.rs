//! The paper's Table 3 as the code holds it (`paper_claims::TABLE3`) against the paper's
//! own text (`../shared/paper/`, the PDF's extracted text): every exponent and every
//! printed Δγ as printed, row by row in the table's order. Skipped where the paper is
//! not beside the clone; under `CI=true` (CI has it) a missing paper fails.

use std::path::PathBuf;
use tetherlyap_paper::paper_claims::TABLE3;

fn paper_text() -> Option<String> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/paper/tethered-quadrotor-lyapunov.md");
    match std::fs::read_to_string(&path) {
        Ok(t) => Some(t),
        Err(e) if std::env::var("CI").is_ok_and(|v| v == "true") => {
            panic!("the paper's text at {}: {e}", path.display())
        }
        Err(e) => {
            eprintln!("skipped: no paper text at {} ({e})", path.display());
            None
        }
    }
}

/// Decimal numbers in `line` (with their sign), in order.
fn decimals(line: &str) -> Vec<f64> {
    let mut out = Vec::new();
    let b = line.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() {
            let start = if i > 0 && b[i - 1] == b'-' { i - 1 } else { i };
            let mut j = i;
            while j < b.len() && (b[j].is_ascii_digit() || b[j] == b'.') {
                j += 1;
            }
            if line[i..j].contains('.')
                && let Ok(v) = line[start..j].parse()
            {
                out.push(v);
            }
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

#[test]
fn table3_is_the_papers_table_3() {
    let Some(text) = paper_text() else { return };
    let head = text
        .find("**Table 3**")
        .expect("the paper's text has Table 3");
    let rows: Vec<&str> = text[head..]
        .lines()
        .skip_while(|l| !l.starts_with("Channel"))
        .skip(1)
        .take(6)
        .collect();
    assert_eq!(rows.len(), 6, "{rows:?}");
    for (row, line) in TABLE3.iter().zip(&rows) {
        let v = decimals(line);
        assert_eq!(
            (v[0], v[1]),
            (row.takeoff, row.landing),
            "{}: the paper prints `{line}`",
            row.channel
        );
        // The extraction splits some percentages (`\text{1}7.38`): read them joined.
        let joined = line.replace("\\text{", "").replace('}', "");
        assert!(
            joined.contains(&format!("{}%", row.delta_gamma_printed))
                || joined.contains(&format!("{}\\%", row.delta_gamma_printed)),
            "{}: Δγ {} not in `{line}`",
            row.channel,
            row.delta_gamma_printed
        );
    }
}
