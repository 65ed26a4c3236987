//! Reading named numeric columns from a CSV file, with errors that name the file, the line
//! and the column.

use anyhow::{Context, Result, bail};
use std::path::Path;

/// The named columns of `path`, parsed as numbers, in the order of `names`.
pub fn read_columns(path: &Path, names: &[&str]) -> Result<Vec<Vec<f64>>> {
    let shown = path.display();
    let mut r = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .with_context(|| format!("cannot read {shown}"))?;
    let header = r
        .headers()
        .with_context(|| format!("{shown}: no header line"))?
        .clone();
    let idx: Vec<usize> = names
        .iter()
        .map(|n| {
            header.iter().position(|h| h == *n).with_context(|| {
                format!(
                    "{shown}: no column `{n}` (columns: {})",
                    header.iter().collect::<Vec<_>>().join(", ")
                )
            })
        })
        .collect::<Result<_>>()?;
    let mut cols = vec![Vec::new(); names.len()];
    for (row, rec) in r.records().enumerate() {
        let line = row + 2;
        let rec = rec.with_context(|| format!("{shown}: line {line}: malformed CSV"))?;
        for (c, &i) in idx.iter().enumerate() {
            let cell = rec.get(i).unwrap_or("");
            let v: f64 = cell.parse().map_err(|_| {
                anyhow::anyhow!(
                    "{shown}: line {line}, column `{}`: `{cell}` is not a number",
                    names[c]
                )
            })?;
            cols[c].push(v);
        }
    }
    if cols.first().is_none_or(|c| c.is_empty()) {
        bail!("{shown}: no data rows");
    }
    Ok(cols)
}
