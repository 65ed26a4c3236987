//! `tetherlyap preset NAME`: prints a built-in scenario, every key commented.

use anyhow::{Result, bail};
use clap::Args;

/// Arguments of `preset`.
#[derive(Debug, Args)]
pub struct PresetArgs {
    /// Preset name (`paper`).
    pub name: String,
}

/// Runs `preset`.
pub fn run(a: &PresetArgs) -> Result<()> {
    match a.name.as_str() {
        "paper" => {
            print!("{}", tetherlyap_model::scenario::preset::paper());
            Ok(())
        }
        other => bail!("unknown preset `{other}` (available: paper)"),
    }
}
