//! The `[SCENARIO.toml] [--set KEY=VALUE]...` arguments shared by the model commands.

use anyhow::{Context, Result};
use clap::Args;
use std::path::PathBuf;
use tetherlyap_model::scenario::Scenario;

/// Where the scenario comes from.
#[derive(Debug, Args)]
pub struct ScenarioArgs {
    /// Scenario file (TOML); default: the preset given by --preset.
    pub scenario: Option<PathBuf>,
    /// Built-in preset when no file is given: `paper` (Case 1, open loop),
    /// `paper-flight` (the flight tests flown by the cascade PID) or `paper-flight-winch`
    /// (that flight with a winch paying the cable out).
    #[arg(long, default_value = "paper", conflicts_with = "scenario")]
    pub preset: String,
    /// Override a key by its dotted path; the value is TOML (repeatable), e.g.
    /// `--set wind.steady=[6,6,0] --set tether.model='"none"'`.
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = parse_set)]
    pub set: Vec<(String, String)>,
    /// The fixed-step integrator at `sim.dt` (overrides `sim.integrator`): `rk4` or
    /// `sdirk2` (implicit, L-stable: keeps a lumped-mass cable of many nodes stable).
    #[arg(long, value_name = "NAME")]
    pub integrator: Option<tetherlyap_numerics::FixedStep>,
}

fn parse_set(s: &str) -> Result<(String, String), String> {
    let (k, v) = s
        .split_once('=')
        .ok_or_else(|| format!("`{s}`: expected KEY=VALUE"))?;
    Ok((k.trim().to_string(), v.trim().to_string()))
}

impl ScenarioArgs {
    /// Loads and checks the scenario, printing its notes (phases clipped or dropped) to
    /// stderr.
    pub fn load(&self) -> Result<Scenario> {
        let s = self.load_quietly()?;
        for n in &s.notes {
            eprintln!("note: {n}");
        }
        Ok(s)
    }

    /// Loads and checks the scenario.
    pub fn load_quietly(&self) -> Result<Scenario> {
        let mut sets = self.set.clone();
        if let Some(i) = self.integrator {
            sets.push(("sim.integrator".into(), format!("\"{}\"", i.as_str())));
        }
        Ok(match &self.scenario {
            None => crate::overrides::preset(&self.preset, &sets)?,
            Some(p) => {
                let text = std::fs::read_to_string(p)
                    .with_context(|| format!("cannot read scenario {}", p.display()))?;
                crate::overrides::from_toml(&text, &p.display().to_string(), &sets)?
            }
        })
    }
}
