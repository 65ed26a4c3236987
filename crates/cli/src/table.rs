//! The CSV column reader of `tetherlyap-flightlog` at the command line: its errors with
//! the library's setting named as this command's flag, dropped rows warned of on stderr.

use anyhow::Result;
use std::path::Path;
use tetherlyap_flightlog::table::{
    Columns, DROP_SETTING, NonFinite, TableError, dropped_summary, read_columns_with,
};
pub use tetherlyap_flightlog::table::{has_column, header};

/// The CLI's spelling of a library setting: `drop_non_finite` → `--drop-non-finite`.
pub fn flag(setting: &str) -> String {
    format!("--{}", setting.replace('_', "-"))
}

/// [`read_columns_with`] for a command's `--drop-non-finite` flag: rows with a NaN or
/// infinite cell refused, or (`drop`) left out with a warning on stderr.
pub fn read_columns_warning(path: &Path, names: &[&str], drop: bool) -> Result<Columns> {
    let mode = if drop {
        NonFinite::DropRow
    } else {
        NonFinite::Refuse
    };
    let r = read_columns_with(path, names, mode).map_err(|e| match e {
        TableError::NotFinite { .. } => {
            anyhow::anyhow!(
                "{}",
                e.to_string().replace(DROP_SETTING, &flag(DROP_SETTING))
            )
        }
        other => other.into(),
    })?;
    if !r.dropped.is_empty() {
        eprintln!(
            "warning: {}: {}",
            path.display(),
            dropped_summary(&r.dropped)
        );
    }
    Ok(r)
}
