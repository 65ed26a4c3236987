//! The merged results of a sweep folder: `results.csv` (one row per finished point, by
//! index) and `results.json` (the same rows, with what is missing or failed), from every
//! row file of the folder. The CLI's `sweep merge`, the end of its local run and Python's
//! `sweep(out=…)` all write them here.

use crate::store::{self, Invalid, Meta, read_rows, row_files};
use serde_json::{Value, json};
use std::collections::BTreeMap;
use std::path::Path;

/// What a merge found.
#[derive(Debug, Clone)]
pub struct Merged {
    /// Points with a row.
    pub finished: usize,
    /// Indices without a row.
    pub missing: Vec<usize>,
    /// Indices whose row failed, with the error.
    pub failed: Vec<(usize, String)>,
    /// Rows read but not used (another sweep's, a bad index, values that do not fit).
    pub invalid: Vec<Invalid>,
    /// The finished rows by index, as written (for plots).
    pub rows: BTreeMap<usize, csv::StringRecord>,
}

/// Joins every row file of `dir` into `results.csv` and `results.json`.
pub fn merge(dir: &Path, meta: &Meta) -> store::Result<Merged> {
    let (rows, invalid) = read_rows(meta, &row_files(dir))?;
    let csv_path = dir.join("results.csv");
    let csv_err = |e: csv::Error| store::StoreError::Csv {
        file: csv_path.clone(),
        message: e.to_string(),
    };
    let mut w = csv::Writer::from_path(&csv_path).map_err(csv_err)?;
    w.write_record(meta.header()).map_err(csv_err)?;
    let status_col = 1 + meta.axes.len();
    let first_q = status_col + 2;
    let mut failed = Vec::new();
    let mut json_rows = Vec::new();
    for (index, rec) in &rows {
        w.write_record(rec).map_err(csv_err)?;
        if &rec[status_col] == "failed" {
            failed.push((*index, rec[status_col + 1].to_string()));
        }
        let mut o = serde_json::Map::new();
        o.insert("index".into(), json!(index));
        for (k, key) in meta.axes.iter().enumerate() {
            o.insert(key.clone(), number_or_text(&rec[1 + k]));
        }
        o.insert("status".into(), json!(&rec[status_col]));
        o.insert("error".into(), json!(&rec[status_col + 1]));
        for (k, c) in meta.columns.iter().enumerate() {
            let v = &rec[first_q + k];
            let cell = if v.is_empty() {
                Value::Null
            } else {
                number_or_text(v)
            };
            o.insert(c.clone(), cell);
        }
        o.insert(
            "wall_s".into(),
            number_or_text(&rec[first_q + meta.columns.len()]),
        );
        json_rows.push(Value::Object(o));
    }
    w.flush().map_err(|source| store::StoreError::Io {
        action: "write",
        path: csv_path.clone(),
        source,
    })?;
    let missing: Vec<usize> = (0..meta.points).filter(|i| !rows.contains_key(i)).collect();
    let doc = json!({
        "schema_version": tetherlyap_numerics::SCHEMA_VERSION,
        "hash": meta.hash,
        "compute": meta.compute,
        "points": meta.points,
        "finished": rows.len(),
        "complete": missing.is_empty(),
        "missing": missing,
        "missing_ranges": ranges(&missing),
        "failed": failed.iter().map(|(i, _)| i).collect::<Vec<_>>(),
        "invalid_rows": invalid,
        "axes": meta.axes,
        "columns": meta.columns,
        "rows": json_rows,
    });
    let json_path = dir.join("results.json");
    let text = serde_json::to_string_pretty(&doc).expect("a JSON value serialises");
    std::fs::write(&json_path, text).map_err(|source| store::StoreError::Io {
        action: "write",
        path: json_path,
        source,
    })?;
    Ok(Merged {
        finished: rows.len(),
        missing,
        failed,
        invalid,
        rows,
    })
}

/// A cell as a JSON number when it is one (exactly), else as text.
fn number_or_text(s: &str) -> Value {
    if let Ok(i) = s.parse::<i64>() {
        return json!(i);
    }
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() => json!(v),
        _ => json!(s),
    }
}

/// A list of point indices for people: runs of consecutive indices as `5–9`, longer
/// strides as `1, 4, …, 748 (every 3rd)`, and at most 12 groups (then how many more).
pub fn ranges(ix: &[usize]) -> String {
    let mut groups: Vec<String> = Vec::new();
    let mut k = 0;
    while k < ix.len() {
        // The longest arithmetic run from k (at least three points for a stride above 1).
        let step = ix.get(k + 1).map_or(1, |n| n.saturating_sub(ix[k]).max(1));
        let mut j = k;
        while j + 1 < ix.len() && ix[j + 1] == ix[j] + step {
            j += 1;
        }
        let count = j - k + 1;
        groups.push(match (step, count) {
            (_, 1) => ix[k].to_string(),
            (1, _) => format!("{}–{}", ix[k], ix[j]),
            (_, 2) => {
                // Two points a stride apart: not a pattern, just the first.
                j = k;
                ix[k].to_string()
            }
            (s, _) => format!(
                "{}, {}, …, {} (every {})",
                ix[k],
                ix[k] + s,
                ix[j],
                ordinal(s)
            ),
        });
        k = j + 1;
    }
    if groups.len() > 12 {
        let more = groups.len() - 12;
        groups.truncate(12);
        groups.push(format!("and {more} more groups"));
    }
    groups.join(", ")
}

/// `3rd`, `12th`, `22nd`.
fn ordinal(n: usize) -> String {
    let suffix = match (n % 10, n % 100) {
        (_, 11..=13) => "th",
        (1, _) => "st",
        (2, _) => "nd",
        (3, _) => "rd",
        _ => "th",
    };
    format!("{n}{suffix}")
}

#[cfg(test)]
mod tests {
    use super::{ordinal, ranges};

    #[test]
    fn missing_points_are_given_as_ranges_and_strides() {
        assert_eq!(ranges(&[0, 3, 5, 6, 7, 8, 9]), "0, 3, 5–9");
        let strided: Vec<usize> = (1..750).step_by(3).collect();
        assert_eq!(strided.len(), 250);
        assert_eq!(ranges(&strided), "1, 4, …, 748 (every 3rd)");
        assert_eq!(ranges(&[]), "");
        let scattered: Vec<usize> = (0..40).map(|i| i * i).collect();
        let text = ranges(&scattered);
        assert!(text.ends_with("more groups"), "{text}");
        assert!(text.len() < 120, "{text}");
    }

    #[test]
    fn ordinals_follow_english() {
        let got: Vec<String> = [1, 2, 3, 4, 11, 12, 13, 21, 22, 23, 111, 112]
            .iter()
            .map(|&n| ordinal(n))
            .collect();
        assert_eq!(
            got,
            [
                "1st", "2nd", "3rd", "4th", "11th", "12th", "13th", "21st", "22nd", "23rd",
                "111th", "112th"
            ]
        );
    }
}
