//! User-defined systems in TOML: the schema and the loader, with errors that name the file,
//! the key, the line and the column.

use super::indexed::{self, Boundary, Decl};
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
    /// Variable names, in state order (`x[40]` a vector), or a table of vectors.
    vars: Spanned<VarsSpec>,
    /// Initial state: one value per component, or a table by variable.
    x0: Spanned<X0Spec>,
    /// Each vector's boundary (`periodic`, the default, `clamped` or `zero`).
    #[serde(default)]
    boundary: BTreeMap<String, Spanned<String>>,
    /// Parameters: name = number.
    #[serde(default)]
    params: BTreeMap<String, Spanned<toml::Value>>,
    /// One equation per variable: name = "expression".
    rhs: Spanned<BTreeMap<String, Spanned<String>>>,
    /// Default run settings (each optional).
    #[serde(default)]
    defaults: FileDefaults,
}

/// `vars = ["x", "y[3]"]` or `vars = { x = 40 }`.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum VarsSpec {
    List(Vec<String>),
    Table(BTreeMap<String, usize>),
}

/// `x0 = [1.0, 2.0]` or `x0 = { x = "8 + 0.01*i", y = 1.0 }`.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum X0Spec {
    List(Vec<f64>),
    Table(BTreeMap<String, toml::Value>),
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

    let kind = match file.kind {
        Kind::Flow => SystemKind::Flow,
        Kind::Map => SystemKind::Map,
    };
    let vars_at = at(file.vars.span().start);
    let decls = declarations(&file, &vars_at)?;
    // The state's components: internal names for the equations, names shown in output.
    let mut names = Vec::new();
    let mut shown_names = Vec::new();
    for d in &decls {
        match d.size {
            None => {
                names.push(d.name.clone());
                shown_names.push(d.name.clone());
            }
            Some(n) => {
                for k in 0..n {
                    names.push(indexed::mangled(&d.name, k));
                    shown_names.push(indexed::shown(&d.name, k));
                }
            }
        }
    }
    let x0 = initial_state(
        &file,
        &decls,
        &params,
        &shown_names,
        &at(file.x0.span().start),
    )?;
    let rhs = file.rhs.get_ref();
    let vectors = decls.iter().any(|d| d.size.is_some());
    // The scalar equations, each with the key it came from and its component.
    let mut expanded: Vec<(String, String, String, Option<usize>)> = Vec::new();
    if vectors {
        for key in rhs.keys() {
            let (base, idx) = key.split_once('[').unwrap_or((key.as_str(), ""));
            let known = decls.iter().find(|d| d.name == base);
            let fits = match (known.map(|d| d.size), idx) {
                (Some(None), "") => true,
                (Some(Some(n)), "i]") => n > 0,
                (Some(Some(n)), k) => k
                    .strip_suffix(']')
                    .and_then(|k| k.parse::<usize>().ok())
                    .is_some_and(|k| k < n),
                _ => false,
            };
            if !fits {
                return Err(invalid(
                    at(rhs[key].span().start),
                    format!(
                        "rhs.\"{key}\": not a variable's equation (variables: {}; a vector's equation is \"x[i]\", or \"x[3]\" for one component)",
                        file_vars_list(&decls)
                    ),
                ));
            }
        }
        for d in &decls {
            let components: Vec<Option<usize>> = match d.size {
                None => vec![None],
                Some(n) => (0..n).map(Some).collect(),
            };
            for c in components {
                let (key, internal) = match c {
                    None => (d.name.clone(), d.name.clone()),
                    Some(k) => {
                        let exact = format!("{}[{k}]", d.name);
                        let key = if rhs.contains_key(&exact) {
                            exact
                        } else {
                            format!("{}[i]", d.name)
                        };
                        (key, indexed::mangled(&d.name, k))
                    }
                };
                let Some(eq) = rhs.get(&key) else {
                    return Err(invalid(
                        at(file.rhs.span().start),
                        format!(
                            "rhs: no equation for `{}` (write \"{}\" for every component)",
                            c.map_or(d.name.clone(), |k| indexed::shown(&d.name, k)),
                            if c.is_some() {
                                format!("{}[i]", d.name)
                            } else {
                                d.name.clone()
                            }
                        ),
                    ));
                };
                let text = indexed::expand(eq.get_ref(), c, &decls).map_err(|m| {
                    let which = c.map_or(String::new(), |k| format!(" at i = {k}"));
                    invalid(at(eq.span().start), format!("rhs.\"{key}\"{which}: {m}"))
                })?;
                expanded.push((internal, text, key, c));
            }
        }
    } else {
        for (k, v) in rhs {
            expanded.push((k.clone(), v.get_ref().clone(), k.clone(), None));
        }
    }
    let equations: Vec<(&str, &str)> = expanded
        .iter()
        .map(|(n, e, _, _)| (n.as_str(), e.as_str()))
        .collect();
    let system =
        ExprSystem::new(kind, names.clone(), params, &equations).map_err(|e| match &e {
            SystemError::Expression { variable, error } if vectors => {
                let (_, text, key, c) = expanded
                    .iter()
                    .find(|x| &x.0 == variable)
                    .expect("the equation of a variable");
                let which = c.map_or(String::new(), |k| format!(" at i = {k}"));
                invalid(
                    at(rhs[key].span().start),
                    format!("rhs.\"{key}\"{which}: {} (in `{text}`)", error.kind),
                )
            }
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
        vars: shown_names,
        x0,
        defaults,
        dynamics: Dynamics::User(system),
    })
}

/// The declared variables, in state order, each vector with its boundary; sizes checked
/// (and their total, against [`indexed::MAX_COMPONENTS`]) before anything is allocated.
fn declarations(file: &SystemFile, at: &str) -> Result<Vec<Decl>> {
    let raw: Vec<(String, Option<usize>)> = match file.vars.get_ref() {
        VarsSpec::List(names) => names
            .iter()
            .map(|n| indexed::parse_decl(n))
            .collect::<std::result::Result<_, _>>()
            .map_err(|m| invalid(at, format!("vars: {m}")))?,
        VarsSpec::Table(t) => {
            let mut v = Vec::new();
            for (name, &n) in t {
                if n == 0 {
                    return Err(invalid(
                        at,
                        format!("vars.{name}: a vector needs at least one component"),
                    ));
                }
                v.push((name.clone(), Some(n)));
            }
            v
        }
    };
    let mut total: usize = 0;
    for (name, n) in &raw {
        total = total
            .checked_add(n.unwrap_or(1))
            .filter(|t| *t <= indexed::MAX_COMPONENTS)
            .ok_or_else(|| {
                invalid(
                    at,
                    format!(
                        "vars: `{name}` brings the state past {} components",
                        indexed::MAX_COMPONENTS
                    ),
                )
            })?;
    }
    for (name, b) in &file.boundary {
        if !raw.iter().any(|(n, s)| n == name && s.is_some()) {
            return Err(invalid(
                at,
                format!("boundary.{name}: not a vector variable"),
            ));
        }
        if !["periodic", "clamped", "zero"].contains(&b.get_ref().as_str()) {
            return Err(invalid(
                at,
                format!(
                    "boundary.{name} = {:?}: expected \"periodic\", \"clamped\" or \"zero\"",
                    b.get_ref()
                ),
            ));
        }
    }
    Ok(raw
        .into_iter()
        .map(|(name, size)| {
            let boundary = match file.boundary.get(&name).map(|b| b.get_ref().as_str()) {
                Some("clamped") => Boundary::Clamped,
                Some("zero") => Boundary::Zero,
                _ => Boundary::Periodic,
            };
            Decl {
                name,
                size,
                boundary,
            }
        })
        .collect())
}

fn file_vars_list(decls: &[Decl]) -> String {
    decls
        .iter()
        .map(|d| match d.size {
            Some(n) => format!("{}[{n}]", d.name),
            None => d.name.clone(),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The initial state: a list of every component, or a table by variable (a number, a list
/// of the vector's components, or an expression of `i` and the parameters).
fn initial_state(
    file: &SystemFile,
    decls: &[Decl],
    params: &[(String, f64)],
    shown_names: &[String],
    at: &str,
) -> Result<Vec<f64>> {
    match file.x0.get_ref() {
        X0Spec::List(v) => {
            if v.len() != shown_names.len() {
                return Err(invalid(
                    at,
                    format!(
                        "x0: expected {} values (one per component: {}), got {}",
                        shown_names.len(),
                        if shown_names.len() <= 12 {
                            shown_names.join(", ")
                        } else {
                            file_vars_list(decls)
                        },
                        v.len()
                    ),
                ));
            }
            Ok(v.clone())
        }
        X0Spec::Table(t) => {
            for name in t.keys() {
                if !decls.iter().any(|d| &d.name == name) {
                    return Err(invalid(
                        at,
                        format!("x0.{name}: not a variable ({})", file_vars_list(decls)),
                    ));
                }
            }
            let mut x0 = Vec::with_capacity(shown_names.len());
            for d in decls {
                let n = d.size.unwrap_or(1);
                let v = t.get(&d.name).ok_or_else(|| {
                    invalid(
                        at,
                        format!("x0.{}: missing (every variable needs a start)", d.name),
                    )
                })?;
                match v {
                    toml::Value::Float(f) => x0.extend(std::iter::repeat_n(*f, n)),
                    toml::Value::Integer(i) => x0.extend(std::iter::repeat_n(*i as f64, n)),
                    toml::Value::Array(a) => {
                        if a.len() != n {
                            return Err(invalid(
                                at,
                                format!("x0.{}: expected {n} values, got {}", d.name, a.len()),
                            ));
                        }
                        for (k, e) in a.iter().enumerate() {
                            let f = e
                                .as_float()
                                .or(e.as_integer().map(|i| i as f64))
                                .ok_or_else(|| {
                                    invalid(at, format!("x0.{}[{k}]: expected a number", d.name))
                                })?;
                            x0.push(f);
                        }
                    }
                    toml::Value::String(expr) => {
                        // An expression of `i` (the component) and the parameters.
                        let sys = ExprSystem::new(
                            SystemKind::Flow,
                            vec!["i".into()],
                            params.to_vec(),
                            &[("i", expr.as_str())],
                        )
                        .map_err(|e| invalid(at, format!("x0.{}: {e}", d.name)))?;
                        let mut out = [0.0];
                        for k in 0..n {
                            sys.program().eval(0.0, &[k as f64], &mut out);
                            if !out[0].is_finite() {
                                return Err(invalid(
                                    at,
                                    format!("x0.{} at i = {k}: `{expr}` is {}", d.name, out[0]),
                                ));
                            }
                            x0.push(out[0]);
                        }
                    }
                    other => {
                        return Err(invalid(
                            at,
                            format!(
                                "x0.{}: expected a number, a list or an expression, got {}",
                                d.name,
                                other.type_str()
                            ),
                        ));
                    }
                }
            }
            Ok(x0)
        }
    }
}
