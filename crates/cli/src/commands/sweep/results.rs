//! The merged results of a sweep folder: `results.csv` (one row per finished point, by
//! index), `results.json` (the same rows, with what is missing or failed) and the plot.

use super::store::{Invalid, Meta, read_rows, row_files};
use anyhow::Result;
use serde_json::{Value, json};
use std::path::Path;

/// What a merge found.
pub struct Merged {
    /// Points with a row.
    pub finished: usize,
    /// Indices without a row.
    pub missing: Vec<usize>,
    /// Indices whose row failed, with the error.
    pub failed: Vec<(usize, String)>,
    /// Rows read but not used (another sweep's, a bad index, values that do not fit).
    pub invalid: Vec<Invalid>,
    /// The figure written, or why there is none.
    pub figure: std::result::Result<(), String>,
}

/// Joins every row file of `dir` into `results.csv`, `results.json` and the plot.
pub fn merge(dir: &Path, meta: &Meta) -> Result<Merged> {
    let (rows, invalid) = read_rows(meta, &row_files(dir))?;
    let header = meta.header();
    let mut w = csv::Writer::from_path(dir.join("results.csv"))?;
    w.write_record(&header)?;
    let status_col = 1 + meta.axes.len();
    let first_q = status_col + 2;
    let mut failed = Vec::new();
    let mut json_rows = Vec::new();
    for (index, rec) in &rows {
        w.write_record(rec)?;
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
            o.insert(
                c.clone(),
                if v.is_empty() {
                    Value::Null
                } else {
                    number_or_text(v)
                },
            );
        }
        o.insert(
            "wall_s".into(),
            number_or_text(&rec[first_q + meta.columns.len()]),
        );
        json_rows.push(Value::Object(o));
    }
    w.flush()?;
    let missing: Vec<usize> = (0..meta.points).filter(|i| !rows.contains_key(i)).collect();
    let doc = crate::json_out::versioned(json!({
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
    }));
    std::fs::write(
        dir.join("results.json"),
        serde_json::to_string_pretty(&doc)?,
    )?;
    let figure = super::plot::plot(dir, meta, &rows, super::plot::quantity(meta))?;
    Ok(Merged {
        finished: rows.len(),
        missing,
        failed,
        invalid,
        figure,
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
    use super::ranges;

    #[test]
    fn item_5_missing_points_are_given_as_ranges_and_strides() {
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
}
