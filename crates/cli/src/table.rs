//! Reading named numeric columns from a CSV file, with errors that name the file, the line
//! and the column.

use anyhow::{Context, Result, bail};
use std::path::Path;

/// What becomes of a row with a NaN or infinite cell in a requested column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NonFinite {
    /// An error naming the file, line and column.
    Refuse,
    /// The row is left out, and its line recorded.
    DropRow,
}

/// Columns read from a CSV file, with the lines of the rows left out.
#[derive(Debug, Clone, PartialEq)]
pub struct Columns {
    /// The requested columns, in order.
    pub cols: Vec<Vec<f64>>,
    /// Lines (1-based, blank lines counted) of rows dropped for a non-finite cell.
    pub dropped: Vec<usize>,
}

/// The named columns of `path`, parsed as numbers, in the order of `names`.
///
/// Every cell must be a number; a NaN or infinite one is refused with the file, the line
/// (counting blank lines) and the column, or its row left out, as `non_finite` says.
pub fn read_columns_with(path: &Path, names: &[&str], non_finite: NonFinite) -> Result<Columns> {
    let bytes = std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
    read_columns_from(&bytes, &path.display().to_string(), names, non_finite)
}

/// [`read_columns_with`] for a command's `--drop-non-finite` flag: rows with a NaN or
/// infinite cell refused, or (`drop`) left out with a warning on stderr.
pub fn read_columns_warning(path: &Path, names: &[&str], drop: bool) -> Result<Columns> {
    let mode = if drop {
        NonFinite::DropRow
    } else {
        NonFinite::Refuse
    };
    let r = read_columns_with(path, names, mode)?;
    if !r.dropped.is_empty() {
        eprintln!(
            "warning: {}: {}",
            path.display(),
            dropped_summary(&r.dropped)
        );
    }
    Ok(r)
}

/// Whether the CSV file at `path` has a column `name` in its header (false if it cannot
/// be read: the read that follows reports why).
pub fn has_column(path: &Path, name: &str) -> bool {
    header(path).iter().any(|c| c == name)
}

/// The column names of the CSV file at `path`, trimmed (none if it cannot be read: the
/// read that follows reports why).
pub fn header(path: &Path) -> Vec<String> {
    csv::Reader::from_path(path)
        .ok()
        .and_then(|mut r| {
            r.headers()
                .ok()
                .map(|h| h.iter().map(|c| c.trim().to_string()).collect())
        })
        .unwrap_or_default()
}

/// A summary of dropped rows for a warning: their count and the first few lines.
pub fn dropped_summary(dropped: &[usize]) -> String {
    let shown: Vec<String> = dropped.iter().take(5).map(|l| l.to_string()).collect();
    let more = if dropped.len() > 5 { ", …" } else { "" };
    format!(
        "{} row{} with a non-finite cell left out (line{} {}{more})",
        dropped.len(),
        if dropped.len() == 1 { "" } else { "s" },
        if dropped.len() == 1 { "" } else { "s" },
        shown.join(", ")
    )
}

/// Line numbers from byte offsets that only grow: counts newlines once over the file.
struct LineCounter<'a> {
    bytes: &'a [u8],
    at: usize,
    line: usize,
}

impl LineCounter<'_> {
    /// The line where the record starting after `offset` begins (blank lines skipped).
    fn line_of(&mut self, offset: usize) -> usize {
        let mut to = offset.min(self.bytes.len()).max(self.at);
        while to < self.bytes.len() && (self.bytes[to] == b'\n' || self.bytes[to] == b'\r') {
            to += 1;
        }
        self.line += self.bytes[self.at..to]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        self.at = to;
        self.line
    }
}

/// [`read_columns_with`] from the bytes of a file; `shown` names it in messages.
pub fn read_columns_from(
    bytes: &[u8],
    shown: &str,
    names: &[&str],
    non_finite: NonFinite,
) -> Result<Columns> {
    let mut r = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(bytes);
    let header = r
        .headers()
        .with_context(|| format!("{shown}: no header line"))?
        .clone();
    if header.iter().all(str::is_empty) {
        bail!("{shown}: no header line (expected a CSV file whose first line names its columns)");
    }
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
    let mut dropped = Vec::new();
    let mut lines = LineCounter {
        bytes,
        at: 0,
        line: 1,
    };
    let mut row_vals = vec![0.0; names.len()];
    for (row, rec) in r.records().enumerate() {
        let rec = rec.with_context(|| format!("{shown}: record {}: malformed CSV", row + 1))?;
        // The line in the file (blank lines counted), as an editor shows it: from the
        // record's byte offset (the reader's own line count skips blank lines).
        let line = rec
            .position()
            .map_or(row + 2, |p| lines.line_of(p.byte() as usize));
        let mut finite = true;
        for (c, &i) in idx.iter().enumerate() {
            let cell = rec.get(i).unwrap_or("");
            let v: f64 = cell.parse().map_err(|_| {
                anyhow::anyhow!(
                    "{shown}: line {line}, column `{}`: `{cell}` is not a number",
                    names[c]
                )
            })?;
            if !v.is_finite() && non_finite == NonFinite::Refuse {
                bail!(
                    "{shown}: line {line}, column `{}`: `{cell}` is not a finite number \
                     (--drop-non-finite leaves such rows out)",
                    names[c]
                );
            }
            finite &= v.is_finite();
            row_vals[c] = v;
        }
        if finite {
            cols.iter_mut()
                .zip(&row_vals)
                .for_each(|(col, &v)| col.push(v));
        } else {
            dropped.push(line);
        }
    }
    if cols.first().is_none_or(|c| c.is_empty()) {
        if dropped.is_empty() {
            bail!("{shown}: no data rows");
        }
        bail!("{shown}: no data rows left: {}", dropped_summary(&dropped));
    }
    Ok(Columns { cols, dropped })
}
