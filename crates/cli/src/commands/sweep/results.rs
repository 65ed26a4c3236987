//! The merged results of a sweep folder: `results.csv` (one row per finished point, by
//! index), `results.json` (the same rows, with what is missing or failed) and the plot.

use super::store::{Meta, read_rows, row_files};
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
}

/// Joins every row file of `dir` into `results.csv`, `results.json` and the plot.
pub fn merge(dir: &Path, meta: &Meta) -> Result<Merged> {
    let rows = read_rows(meta, &row_files(dir))?;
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
        "failed": failed.iter().map(|(i, _)| i).collect::<Vec<_>>(),
        "axes": meta.axes,
        "columns": meta.columns,
        "rows": json_rows,
    }));
    std::fs::write(
        dir.join("results.json"),
        serde_json::to_string_pretty(&doc)?,
    )?;
    super::plot::plot(dir, meta, &rows, super::plot::quantity(meta))?;
    Ok(Merged {
        finished: rows.len(),
        missing,
        failed,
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

/// A list of point indices for people: `0, 3, 5–9`.
pub fn ranges(ix: &[usize]) -> String {
    let mut out: Vec<String> = Vec::new();
    let mut k = 0;
    while k < ix.len() {
        let mut j = k;
        while j + 1 < ix.len() && ix[j + 1] == ix[j] + 1 {
            j += 1;
        }
        out.push(if j > k {
            format!("{}–{}", ix[k], ix[j])
        } else {
            ix[k].to_string()
        });
        k = j + 1;
    }
    out.join(", ")
}
