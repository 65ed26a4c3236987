//! `tetherlyap trim`: hover rotor speed for an altitude, or the equilibrium altitude for a
//! rotor speed, with the tether load there.

use crate::scenario_arg::ScenarioArgs;
use anyhow::Result;
use clap::Args;
use serde_json::json;
use tetherlyap_model::trim::{equilibrium_altitude, hover_rpm};

/// Arguments of `trim`.
#[derive(Debug, Args)]
#[command(group = clap::ArgGroup::new("target").required(true).args(["altitude", "rpm"]))]
pub struct TrimArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Altitude above the winch (m): find the hover rotor speed.
    #[arg(long, value_name = "H")]
    altitude: Option<f64>,
    /// Rotor speed (rpm, all four): find the equilibrium altitude.
    #[arg(long, value_name = "N")]
    rpm: Option<f64>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// Runs `trim`.
pub fn run(a: &TrimArgs) -> Result<()> {
    let s = a.scenario.load()?;
    let p = match (a.altitude, a.rpm) {
        (Some(h), _) => hover_rpm(&s.model, h)?,
        (None, Some(n)) => equilibrium_altitude(&s.model, n)?,
        (None, None) => unreachable!("clap requires one"),
    };
    if a.json {
        println!(
            "{}",
            crate::json_out::versioned({
                let mut v = serde_json::to_value(p)?;
                v["tether"] = json!(s.model.tether.name());
                v["cable_unstretched"] = json!(s.model.tether.unstretched_length());
                v
            })
        );
    } else {
        println!(
            "scenario      {} (tether {})",
            s.source_name,
            s.model.tether.name()
        );
        println!("altitude      {:.6} m", p.altitude);
        println!("rotor speed   {:.4} rpm (all four)", p.rpm);
        println!("thrust        {:.6} N", p.thrust);
        // No "-0.000000": a pull below the printed precision is zero.
        let pull = if p.tether_pull.abs() < 5e-7 {
            0.0
        } else {
            p.tether_pull
        };
        println!("tether pull   {pull:.6} N downward at the drone");
        println!(
            "tension       {:.6} N, paid-out length {:.4} m",
            p.tension, p.cable_length
        );
        if let Some(l0) = s.model.tether.unstretched_length() {
            println!("unstretched   {l0:.4} m");
        }
    }
    Ok(())
}
