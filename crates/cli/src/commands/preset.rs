//! `tetherlyap preset NAME`: prints a built-in scenario, every key commented.

use anyhow::{Result, bail};
use clap::Args;

/// Arguments of `preset`.
#[derive(Debug, Args)]
pub struct PresetArgs {
    /// Preset name: `paper` (Case 1, open loop) or `paper-flight` (the flight tests,
    /// cascade PID).
    pub name: String,
}

/// Runs `preset`.
pub fn run(a: &PresetArgs) -> Result<()> {
    use tetherlyap_model::scenario::preset;
    match preset::commented(&a.name) {
        Some(text) => {
            print!("{text}");
            Ok(())
        }
        None => bail!(
            "unknown preset `{}` (available: {})",
            a.name,
            preset::NAMES.join(", ")
        ),
    }
}
