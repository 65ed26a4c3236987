//! Named numeric columns from a CSV file (a flight log exported as a table, a bench
//! record, a measured series), with errors that name the file, the line and the column.

use std::path::Path;

/// What becomes of a row with a NaN or infinite cell in a requested column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NonFinite {
    /// An error naming the file, line and column.
    Refuse,
    /// The row is left out, and its line recorded.
    DropRow,
}

/// The setting that leaves rows with non-finite cells out (`drop_non_finite` in Python,
/// `--drop-non-finite` on the command line), as [`TableError::NotFinite`] names it.
pub const DROP_SETTING: &str = "drop_non_finite";

/// Columns read from a CSV file, with the lines of the rows left out.
#[derive(Debug, Clone, PartialEq)]
pub struct Columns {
    /// The requested columns, in order.
    pub cols: Vec<Vec<f64>>,
    /// Lines (1-based, blank lines counted) of rows dropped for a non-finite cell.
    pub dropped: Vec<usize>,
}

/// Why a table cannot be read; every case names the file (as the caller showed it).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TableError {
    /// The file cannot be read.
    #[error("cannot read {file}: {message}")]
    Read {
        /// The file.
        file: String,
        /// The system's reason.
        message: String,
    },
    /// No header line naming the columns.
    #[error("{file}: no header line (expected a CSV file whose first line names its columns)")]
    NoHeader {
        /// The file.
        file: String,
    },
    /// A requested column is not in the header.
    #[error("{file}: no column `{column}` (columns: {})", columns.join(", "))]
    NoColumn {
        /// The file.
        file: String,
        /// The column asked for.
        column: String,
        /// The header's columns.
        columns: Vec<String>,
    },
    /// A record the CSV reader cannot parse.
    #[error("{file}: record {record}: malformed CSV ({message})")]
    Malformed {
        /// The file.
        file: String,
        /// The record (1-based, after the header).
        record: usize,
        /// The CSV reader's reason.
        message: String,
    },
    /// A cell that is not a number.
    #[error("{file}: line {line}, column `{column}`: `{cell}` is not a number")]
    NotANumber {
        /// The file.
        file: String,
        /// The line (1-based, blank lines counted).
        line: usize,
        /// The column.
        column: String,
        /// The cell's text.
        cell: String,
    },
    /// A NaN or infinite cell, refused.
    #[error(
        "{file}: line {line}, column `{column}`: `{cell}` is not a finite number ({setting} leaves such rows out)"
    )]
    NotFinite {
        /// The file.
        file: String,
        /// The line (1-based, blank lines counted).
        line: usize,
        /// The column.
        column: String,
        /// The cell's text.
        cell: String,
        /// The setting that would leave the row out ([`DROP_SETTING`]).
        setting: &'static str,
    },
    /// No data rows (or none left after dropping).
    #[error("{file}: no data rows{}", if dropped.is_empty() { String::new() } else { format!(" left: {}", dropped_summary(dropped)) })]
    NoRows {
        /// The file.
        file: String,
        /// Lines of the rows dropped.
        dropped: Vec<usize>,
    },
}

/// The named columns of `path`, parsed as numbers, in the order of `names`.
///
/// Every cell must be a number; a NaN or infinite one is refused with the file, the line
/// (counting blank lines) and the column, or its row left out, as `non_finite` says.
pub fn read_columns_with(
    path: &Path,
    names: &[&str],
    non_finite: NonFinite,
) -> Result<Columns, TableError> {
    let bytes = std::fs::read(path).map_err(|e| TableError::Read {
        file: path.display().to_string(),
        message: e.to_string(),
    })?;
    read_columns_from(&bytes, &path.display().to_string(), names, non_finite)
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
) -> Result<Columns, TableError> {
    let file = || shown.to_string();
    let mut r = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(bytes);
    let header = r
        .headers()
        .map_err(|_| TableError::NoHeader { file: file() })?
        .clone();
    if header.iter().all(str::is_empty) {
        return Err(TableError::NoHeader { file: file() });
    }
    let idx: Vec<usize> = names
        .iter()
        .map(|n| {
            header
                .iter()
                .position(|h| h == *n)
                .ok_or_else(|| TableError::NoColumn {
                    file: file(),
                    column: n.to_string(),
                    columns: header.iter().map(String::from).collect(),
                })
        })
        .collect::<Result<_, _>>()?;
    let mut cols = vec![Vec::new(); names.len()];
    let mut dropped = Vec::new();
    let mut lines = LineCounter {
        bytes,
        at: 0,
        line: 1,
    };
    let mut row_vals = vec![0.0; names.len()];
    for (row, rec) in r.records().enumerate() {
        let rec = rec.map_err(|e| TableError::Malformed {
            file: file(),
            record: row + 1,
            message: e.to_string(),
        })?;
        // The line in the file (blank lines counted), as an editor shows it: from the
        // record's byte offset (the reader's own line count skips blank lines).
        let line = rec
            .position()
            .map_or(row + 2, |p| lines.line_of(p.byte() as usize));
        let mut finite = true;
        for (c, &i) in idx.iter().enumerate() {
            let cell = rec.get(i).unwrap_or("");
            let v: f64 = cell.parse().map_err(|_| TableError::NotANumber {
                file: file(),
                line,
                column: names[c].to_string(),
                cell: cell.to_string(),
            })?;
            if !v.is_finite() && non_finite == NonFinite::Refuse {
                return Err(TableError::NotFinite {
                    file: file(),
                    line,
                    column: names[c].to_string(),
                    cell: cell.to_string(),
                    setting: DROP_SETTING,
                });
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
        return Err(TableError::NoRows {
            file: file(),
            dropped,
        });
    }
    Ok(Columns { cols, dropped })
}
