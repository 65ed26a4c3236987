//! User-defined systems in TOML: the schema and the loader, with errors that name the file,
//! the key, the line and the column.

use super::{Defaults, Dynamics, LoadedSystem, Result, SystemLoadError};
use crate::expr::{ExprSystem, SystemError, SystemKind};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;
use toml::Spanned;

fn invalid(at: impl Into<String>, message: impl Into<String>) -> SystemLoadError {
    SystemLoadError::Invalid {
        at: at.into(),
        message: message.into(),
    }
}

/// The file format (docs/formats.md, "User-defined systems").
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SystemFile {
    /// Name shown in output (default: the file stem).
    name: Option<String>,
    /// `"flow"` or `"map"`.
    kind: Kind,
    /// Variable names, in state order.
    vars: Vec<String>,
    /// Initial state, one value per variable.
    x0: Spanned<Vec<f64>>,
    /// Parameters: name = number.
    #[serde(default)]
    params: BTreeMap<String, Spanned<toml::Value>>,
    /// One equation per variable: name = "expression".
    rhs: Spanned<BTreeMap<String, Spanned<String>>>,
    /// Default run settings (each optional).
    #[serde(default)]
    defaults: FileDefaults,
}

#[derive(Debug, Deserialize)]
#[serde(rename_all = "lowercase")]
enum Kind {
    Flow,
    Map,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileDefaults {
    transient: Option<f64>,
    time: Option<f64>,
    dt: Option<f64>,
    tau: Option<f64>,
}

/// 1-based line and column of a byte offset.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// Byte offset, within the TOML string literal `raw` (quotes included), of the decoded
/// string's character `index` (0-based): escapes, the newline trimmed after an opening
/// `"""` or `'''`, and line-ending backslashes are walked as TOML defines them.
fn literal_offset(raw: &str, index: usize) -> usize {
    let (open, escapes) = if raw.starts_with("\"\"\"") {
        (3, true)
    } else if raw.starts_with("'''") {
        (3, false)
    } else if raw.starts_with('"') {
        (1, true)
    } else {
        (1, false)
    };
    let b = raw.as_bytes();
    let mut at = open;
    if open == 3 {
        if raw[at..].starts_with("\r\n") {
            at += 2;
        } else if raw[at..].starts_with('\n') {
            at += 1;
        }
    }
    let mut seen = 0;
    while at < raw.len() {
        if escapes && b[at] == b'\\' {
            let next = raw[at + 1..].chars().next().unwrap_or(' ');
            if next.is_whitespace() {
                // A line-ending backslash: it and all whitespace after it vanish.
                at += 1;
                while at < raw.len() && (b[at] as char).is_ascii_whitespace() {
                    at += 1;
                }
                continue;
            }
            if seen == index {
                return at;
            }
            at += match next {
                'u' => 6,
                'U' => 10,
                'x' => 4,
                c => 1 + c.len_utf8(),
            };
        } else {
            if seen == index {
                return at;
            }
            at += raw[at..].chars().next().map_or(1, char::len_utf8);
        }
        seen += 1;
    }
    at
}

/// Loads and compiles a system file; `sets` override parameters.
pub fn load_file(path: &Path, sets: &[(String, f64)]) -> Result<LoadedSystem> {
    let text = std::fs::read_to_string(path).map_err(|e| SystemLoadError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    load_text(&text, &path.display().to_string(), sets)
}

/// Compiles a system from the text of a system file; `shown` (a path, or `<string>`) is
/// named in every error, with line and column.
pub fn load_text(text: &str, shown: &str, sets: &[(String, f64)]) -> Result<LoadedSystem> {
    let file: SystemFile =
        toml::from_str(text).map_err(|e| invalid(shown.to_string(), e.to_string()))?;
    let at = |offset: usize| {
        let (l, c) = line_col(text, offset);
        format!("{shown}:{l}:{c}")
    };

    let mut params: Vec<(String, f64)> = Vec::new();
    for (name, v) in &file.params {
        let value = match v.get_ref() {
            toml::Value::Float(f) => *f,
            toml::Value::Integer(i) => *i as f64,
            other => {
                return Err(invalid(
                    at(v.span().start),
                    format!("params.{name}: expected a number, got {}", other.type_str()),
                ));
            }
        };
        params.push((name.clone(), value));
    }
    for (name, value) in sets {
        match params.iter_mut().find(|(p, _)| p == name) {
            Some((_, v)) => *v = *value,
            None => {
                return Err(SystemLoadError::UnknownParameter {
                    name: name.clone(),
                    system: shown.to_string(),
                    known: if params.is_empty() {
                        "none".to_string()
                    } else {
                        params
                            .iter()
                            .map(|(p, _)| p.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    },
                });
            }
        }
    }

    let x0 = file.x0.get_ref().clone();
    if x0.len() != file.vars.len() {
        return Err(invalid(
            at(file.x0.span().start),
            format!(
                "x0: expected {} values (one per variable: {}), got {}",
                file.vars.len(),
                file.vars.join(", "),
                x0.len()
            ),
        ));
    }
    let kind = match file.kind {
        Kind::Flow => SystemKind::Flow,
        Kind::Map => SystemKind::Map,
    };
    let rhs = file.rhs.get_ref();
    let equations: Vec<(&str, &str)> = rhs
        .iter()
        .map(|(k, v)| (k.as_str(), v.get_ref().as_str()))
        .collect();
    let system =
        ExprSystem::new(kind, file.vars.clone(), params, &equations).map_err(|e| match &e {
            SystemError::Expression { variable, error } => {
                let span = rhs[variable].span();
                let raw = &text[span.clone()];
                let offset = literal_offset(raw, error.column.saturating_sub(1));
                invalid(at(span.start + offset), format!("rhs.{variable}: {error}"))
            }
            SystemError::ExtraEquation { name, .. } => {
                invalid(at(rhs[name].span().start), format!("rhs.{name}: {e}"))
            }
            SystemError::MissingEquation(_) => {
                invalid(at(file.rhs.span().start), format!("rhs: {e}"))
            }
            _ => invalid(shown.to_string(), format!("vars/params: {e}")),
        })?;
    let base = match kind {
        SystemKind::Flow => Defaults::FLOW,
        SystemKind::Map => Defaults::MAP,
    };
    let d = &file.defaults;
    let defaults = Defaults {
        transient: d.transient.unwrap_or(base.transient),
        time: d.time.unwrap_or(base.time),
        dt: d.dt.unwrap_or(base.dt),
        tau: d.tau.unwrap_or(base.tau),
    };
    let name = file.name.clone().unwrap_or_else(|| {
        Path::new(shown)
            .file_stem()
            .filter(|_| !shown.starts_with('<'))
            .map_or("system".into(), |s| s.to_string_lossy().into_owned())
    });
    Ok(LoadedSystem {
        name,
        kind,
        vars: file.vars,
        x0,
        defaults,
        dynamics: Dynamics::User(system),
    })
}
