//! `--set KEY=VALUE` overrides at the CLI edge: each value is parsed as TOML (an error
//! names the override), then applied by the model (`scenario::overrides`) to the scenario's TOML
//! table before it is checked.

use tetherlyap_model::scenario::overrides::Override;
use tetherlyap_model::scenario::{Scenario, ScenarioError};

/// Where `--set` overrides come from, in messages.
const ORIGIN: &str = "--set";

/// A scenario from TOML text (`source_name`: its path) with `sets` applied.
pub fn from_toml(
    text: &str,
    source_name: &str,
    sets: &[(String, String)],
) -> Result<Scenario, ScenarioError> {
    Scenario::from_toml_with(text, source_name, &parse(sets, source_name)?, ORIGIN)
}

/// A built-in preset by name with `sets` applied.
pub fn preset(name: &str, sets: &[(String, String)]) -> Result<Scenario, ScenarioError> {
    Scenario::preset_with(name, &parse(sets, &format!("preset {name}"))?, ORIGIN)
}

/// `KEY=VALUE` strings as typed overrides: each value parsed as TOML.
pub fn parse(sets: &[(String, String)], source_name: &str) -> Result<Vec<Override>, ScenarioError> {
    sets.iter()
        .map(|(key, value)| {
            let parsed: toml::Table =
                toml::from_str(&format!("v = {value}")).map_err(|e| ScenarioError {
                    source_name: format!("{source_name} ({ORIGIN})"),
                    key: key.clone(),
                    message: format!(
                        "`{value}` is not a TOML value ({}); quote strings: --set {key}='\"text\"'",
                        e.message()
                    ),
                })?;
            Ok(Override::new(key.clone(), parsed["v"].clone()))
        })
        .collect()
}

#[cfg(test)]
#[path = "overrides_tests.rs"]
mod tests;
