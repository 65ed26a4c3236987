//! `--set KEY=VALUE` overrides at the CLI edge: dotted keys, values parsed as TOML,
//! applied to a scenario's TOML table before it is checked; an error names the override.
//! The model itself takes typed values ([`ScenarioFile`]).

use tetherlyap_model::scenario::{Scenario, ScenarioError, ScenarioFile};

/// A scenario from TOML text (`source_name`: its path) with `sets` applied.
pub fn from_toml(
    text: &str,
    source_name: &str,
    sets: &[(String, String)],
) -> Result<Scenario, ScenarioError> {
    if sets.is_empty() {
        return Scenario::from_toml(text, source_name);
    }
    let mut table: toml::Table =
        toml::from_str(text).map_err(|e| ScenarioError::from_toml(&e, Some(text), source_name))?;
    apply_overrides(&mut table, sets, source_name)?;
    let file: ScenarioFile = toml::Value::Table(table)
        .try_into()
        .map_err(|e: toml::de::Error| unknown_override(&e, sets, source_name))
        .map_err(|e| e.unwrap_or_else(|e| ScenarioError::from_toml(&e, None, source_name)))?;
    file.build(source_name)
}

/// A built-in preset by name with `sets` applied.
pub fn preset(name: &str, sets: &[(String, String)]) -> Result<Scenario, ScenarioError> {
    let file = ScenarioFile::preset(name)?;
    let source_name = format!("preset {name}");
    if sets.is_empty() {
        return file.build(&source_name);
    }
    from_toml(&file.to_toml(), &source_name, sets)
}

/// Applies `KEY=VALUE` overrides (dotted keys, values parsed as TOML) to a parsed file.
fn apply_overrides(
    table: &mut toml::Table,
    sets: &[(String, String)],
    source_name: &str,
) -> Result<(), ScenarioError> {
    for (key, value) in sets {
        let err = |message: String| ScenarioError {
            source_name: format!("{source_name} (--set)"),
            key: key.clone(),
            message,
        };
        let parsed: toml::Table = toml::from_str(&format!("v = {value}")).map_err(|e| {
            err(format!(
                "`{value}` is not a TOML value ({}); quote strings: --set {key}='\"text\"'",
                e.message()
            ))
        })?;
        let value = parsed["v"].clone();
        let parts: Vec<&str> = key.split('.').collect();
        let mut node = &mut *table;
        for (i, part) in parts.iter().enumerate() {
            if i + 1 == parts.len() {
                node.insert(part.to_string(), value.clone());
                break;
            }
            let entry = node
                .entry(part.to_string())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            node = match entry {
                toml::Value::Table(t) => t,
                _ => return Err(err(format!("`{}` is not a table", parts[..=i].join(".")))),
            };
        }
    }
    Ok(())
}

/// An unknown field that came from a `--set` key, named by its full dotted path (`Ok`);
/// any other error unchanged (`Err`).
fn unknown_override(
    e: &toml::de::Error,
    sets: &[(String, String)],
    source_name: &str,
) -> Result<ScenarioError, toml::de::Error> {
    let msg = e.message();
    let field = msg
        .strip_prefix("unknown field `")
        .and_then(|r| r.split('`').next());
    let key = field.and_then(|f| {
        sets.iter()
            .map(|(k, _)| k)
            .find(|k| k.rsplit('.').next() == Some(f))
    });
    match key {
        Some(k) => {
            let expected = msg.split_once(", ").map_or("", |(_, r)| r).trim_end();
            Ok(ScenarioError {
                source_name: format!("{source_name} (--set)"),
                key: k.clone(),
                message: format!("unknown key `{k}`; {expected}"),
            })
        }
        None => Err(e.clone()),
    }
}

#[cfg(test)]
#[path = "overrides_tests.rs"]
mod tests;
