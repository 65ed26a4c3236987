//! Reading named numeric columns from a CSV file, with errors that name the file, the line
//! and the column.

use anyhow::{Context, Result, bail};
use std::path::Path;

/// The named columns of `path`, parsed as numbers, in the order of `names`.
///
/// Every cell must be a finite number: NaN and infinities are refused with the file, the
/// line (counting blank lines) and the column.
pub fn read_columns(path: &Path, names: &[&str]) -> Result<Vec<Vec<f64>>> {
    let bytes = std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
    read_columns_from(&bytes, &path.display().to_string(), names)
}

/// [`read_columns`] from the bytes of a file; `shown` names it in messages.
pub fn read_columns_from(bytes: &[u8], shown: &str, names: &[&str]) -> Result<Vec<Vec<f64>>> {
    let mut r = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(bytes);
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
        let rec = rec.with_context(|| format!("{shown}: record {}: malformed CSV", row + 1))?;
        // The line in the file (blank lines counted), as an editor shows it: from the
        // record's byte offset (the reader's own line count skips blank lines).
        let line = rec.position().map_or(row + 2, |p| {
            // The offset is where the previous record ended: skip the blank lines after it.
            let mut at = (p.byte() as usize).min(bytes.len());
            while at < bytes.len() && (bytes[at] == b'\n' || bytes[at] == b'\r') {
                at += 1;
            }
            1 + bytes[..at].iter().filter(|&&b| b == b'\n').count()
        });
        for (c, &i) in idx.iter().enumerate() {
            let cell = rec.get(i).unwrap_or("");
            let v: f64 = cell.parse().map_err(|_| {
                anyhow::anyhow!(
                    "{shown}: line {line}, column `{}`: `{cell}` is not a number",
                    names[c]
                )
            })?;
            if !v.is_finite() {
                bail!(
                    "{shown}: line {line}, column `{}`: `{cell}` is not a finite number",
                    names[c]
                );
            }
            cols[c].push(v);
        }
    }
    if cols.first().is_none_or(|c| c.is_empty()) {
        bail!("{shown}: no data rows");
    }
    Ok(cols)
}
