//! Overrides: TOML values at dotted keys, applied to a scenario's TOML table before it is
//! checked, so that a changed value passes every check a file's value does. A key names a
//! table path (`wind.gust.start`, missing tables created) and may end in a vector
//! component (`wind.steady[0]`). An error names where the override came from and its key.
//! The command line's `--set` and the sweep axes both come through here.

use super::{Scenario, ScenarioError, ScenarioFile};

/// One override: a dotted key (optionally ending in `[i]`) and its TOML value.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    /// Dotted key, e.g. `tether.tension` or `wind.steady[0]`.
    pub key: String,
    /// The value, as a TOML value.
    pub value: toml::Value,
}

impl Override {
    /// An override from a key and anything convertible to a TOML value.
    pub fn new(key: impl Into<String>, value: impl Into<toml::Value>) -> Self {
        Self {
            key: key.into(),
            value: value.into(),
        }
    }

    /// The value as a number (an integer is taken as a float); the message names the key.
    pub fn number(&self) -> Result<f64, String> {
        match &self.value {
            toml::Value::Float(v) => Ok(*v),
            toml::Value::Integer(v) => Ok(*v as f64),
            other => Err(format!("{}: expected a number, got {other}", self.key)),
        }
    }
}

/// Sets `value` at the dotted `key` of `table`; the message says what is wrong otherwise.
pub fn apply(table: &mut toml::Table, key: &str, value: toml::Value) -> Result<(), String> {
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err("empty part in the dotted key".into());
    }
    let mut node = table;
    for (i, part) in parts.iter().enumerate() {
        let path = parts[..=i].join(".");
        if i + 1 == parts.len() {
            match component(part)? {
                None => {
                    node.insert(part.to_string(), value);
                }
                Some((name, ks)) => {
                    let mut shown = format!("{}{name}", path.strip_suffix(*part).unwrap_or(""));
                    let Some(mut at) = node.get_mut(name) else {
                        return Err(format!(
                            "`{shown}` is not set, so it has no component [{}]: set it whole",
                            ks[0]
                        ));
                    };
                    for (n, &k) in ks.iter().enumerate() {
                        let toml::Value::Array(a) = at else {
                            return Err(format!("`{shown}` is not a vector"));
                        };
                        if k >= a.len() {
                            return Err(format!(
                                "`{shown}` has {} components (index 0 to {}): no [{k}]",
                                a.len(),
                                a.len().saturating_sub(1)
                            ));
                        }
                        shown = format!("{shown}[{k}]");
                        if n + 1 == ks.len() {
                            a[k] = value;
                            break;
                        }
                        at = &mut a[k];
                    }
                }
            }
            return Ok(());
        }
        if component(part)?.is_some() {
            return Err(format!("`{path}`: a component index only ends a key"));
        }
        let entry = node
            .entry(part.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        node = match entry {
            toml::Value::Table(t) => t,
            _ => return Err(format!("`{path}` is not a table")),
        };
    }
    Ok(())
}

/// `name[k]` as `(name, [k])`, `name[i][j]` as `(name, [i, j])` (a row of a table of
/// rows); a plain name as `None`.
fn component(part: &str) -> Result<Option<(&str, Vec<usize>)>, String> {
    let Some((name, rest)) = part.split_once('[') else {
        return Ok(None);
    };
    let bad = || format!("`{part}`: a component is written name[i] (or name[i][j]), i = 0, 1, …");
    let inner = rest.strip_suffix(']').ok_or_else(bad)?;
    let ks = inner
        .split("][")
        .map(|k| k.parse::<usize>().map_err(|_| bad()))
        .collect::<Result<Vec<usize>, String>>()?;
    Ok(Some((name, ks)))
}

impl ScenarioFile {
    /// A parsed scenario table with `overrides` applied, as typed values. `source_name`
    /// names the scenario, `origin` where the overrides came from (`--set`, a sweep file);
    /// an unknown key is named by its full dotted path.
    pub fn from_table_with(
        mut table: toml::Table,
        source_name: &str,
        overrides: &[Override],
        origin: &str,
    ) -> Result<Self, ScenarioError> {
        let from = format!("{source_name} ({origin})");
        for o in overrides {
            apply(&mut table, &o.key, o.value.clone()).map_err(|message| ScenarioError {
                source_name: from.clone(),
                key: o.key.clone(),
                message,
            })?;
        }
        toml::Value::Table(table)
            .try_into()
            .map_err(|e: toml::de::Error| match unknown_override(&e, overrides) {
                Some((key, message)) => ScenarioError {
                    source_name: from.clone(),
                    key,
                    message,
                },
                None => ScenarioError::from_toml(&e, None, source_name),
            })
    }

    /// The file as a TOML table (what overrides apply to).
    pub fn to_table(&self) -> toml::Table {
        toml::Table::try_from(self).expect("a scenario file serialises to a TOML table")
    }
}

impl Scenario {
    /// Parses TOML text, applies `overrides` (from `origin`), checks and builds.
    pub fn from_toml_with(
        text: &str,
        source_name: &str,
        overrides: &[Override],
        origin: &str,
    ) -> Result<Self, ScenarioError> {
        if overrides.is_empty() {
            return Self::from_toml(text, source_name);
        }
        let table: toml::Table = toml::from_str(text)
            .map_err(|e| ScenarioError::from_toml(&e, Some(text), source_name))?;
        ScenarioFile::from_table_with(table, source_name, overrides, origin)?.build(source_name)
    }

    /// A built-in preset with `overrides` (from `origin`) applied, checked and built.
    pub fn preset_with(
        name: &str,
        overrides: &[Override],
        origin: &str,
    ) -> Result<Self, ScenarioError> {
        let file = ScenarioFile::preset(name)?;
        let source_name = format!("preset {name}");
        if overrides.is_empty() {
            return file.build(&source_name);
        }
        ScenarioFile::from_table_with(file.to_table(), &source_name, overrides, origin)?
            .build(&source_name)
    }
}

/// An unknown field that came from an override: its full dotted key and the message.
fn unknown_override(e: &toml::de::Error, overrides: &[Override]) -> Option<(String, String)> {
    let msg = e.message();
    let field = msg
        .strip_prefix("unknown field `")
        .and_then(|r| r.split('`').next())?;
    let key = overrides
        .iter()
        .map(|o| o.key.as_str())
        .find(|k| k.rsplit('.').next() == Some(field))?;
    let expected = msg.split_once(", ").map_or("", |(_, r)| r).trim_end();
    Some((key.to_string(), format!("unknown key `{key}`; {expected}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn components_and_tables_are_set_and_bad_keys_named() {
        let mut t: toml::Table = toml::from_str("[wind]\nsteady = [0.0, 0.0, 0.0]\n").unwrap();
        apply(&mut t, "wind.steady[1]", 2.5.into()).unwrap();
        apply(&mut t, "wind.gust.start", 3.0.into()).unwrap();
        assert_eq!(t["wind"]["steady"][1].as_float(), Some(2.5));
        assert_eq!(t["wind"]["gust"]["start"].as_float(), Some(3.0));
        let e = apply(&mut t, "wind.steady[3]", 1.0.into()).unwrap_err();
        assert!(
            e.contains("3 components") && e.contains("wind.steady"),
            "{e}"
        );
        let e = apply(&mut t, "wind.seed[0]", 1.0.into()).unwrap_err();
        assert!(e.contains("`wind.seed` is not set"), "{e}");
        let e = apply(&mut t, "wind.steady[x]", 1.0.into()).unwrap_err();
        assert!(e.contains("name[i]"), "{e}");
        assert!(apply(&mut t, "wind..k", 1.0.into()).is_err());
        let e = apply(&mut t, "wind.steady.x", 1.0.into()).unwrap_err();
        assert!(e.contains("`wind.steady` is not a table"), "{e}");
        // A component of a row of a table of rows.
        let mut t: toml::Table =
            toml::from_str("[controller]\nsetpoints = [[0.0, 1.0], [20.0, 100.0]]\n").unwrap();
        apply(&mut t, "controller.setpoints[1][1]", 60.0.into()).unwrap();
        assert_eq!(t["controller"]["setpoints"][1][1].as_float(), Some(60.0));
        assert_eq!(t["controller"]["setpoints"][0][1].as_float(), Some(1.0));
        let e = apply(&mut t, "controller.setpoints[2][0]", 1.0.into()).unwrap_err();
        assert!(e.contains("`controller.setpoints` has 2 components"), "{e}");
        let e = apply(&mut t, "controller.setpoints[1][5]", 1.0.into()).unwrap_err();
        assert!(
            e.contains("`controller.setpoints[1]` has 2 components"),
            "{e}"
        );
        let e = apply(&mut t, "controller.setpoints[0][0][0]", 1.0.into()).unwrap_err();
        assert!(
            e.contains("`controller.setpoints[0][0]` is not a vector"),
            "{e}"
        );
        let e = apply(&mut t, "controller.setpoints[1]x", 1.0.into()).unwrap_err();
        assert!(e.contains("name[i]"), "{e}");
    }

    #[test]
    fn a_component_override_reaches_the_built_scenario() {
        let s = Scenario::preset_with("paper", &[Override::new("wind.steady[0]", 4.0)], "test")
            .unwrap();
        let direct = Scenario::preset_with(
            "paper",
            &[Override::new(
                "wind.steady",
                toml::Value::Array(vec![4.0.into(), 0.0.into(), 0.0.into()]),
            )],
            "test",
        )
        .unwrap();
        assert_eq!(format!("{:?}", s.model), format!("{:?}", direct.model));
        let e = Scenario::preset_with("paper", &[Override::new("wind.nope", 1.0)], "sweep.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("preset paper (sweep.toml)") && e.contains("wind.nope"),
            "{e}"
        );
    }
}
