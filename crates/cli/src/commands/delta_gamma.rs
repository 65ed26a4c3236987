//! `tetherlyap delta-gamma`: the paper's eq. 30 for two exponents, or per channel and
//! spectrum index between two `analyze --json` results.

use anyhow::{Context, Result, bail};
use clap::Args;
use serde_json::Value;
use tetherlyap_model::analysis::delta_gamma;

/// Arguments of `delta-gamma`.
#[derive(Debug, Args)]
pub struct DeltaGammaArgs {
    /// γ_i: a number, or an `analyze --json` output file.
    #[arg(allow_hyphen_values = true)]
    pub gamma_i: String,
    /// γ_j: a number, or an `analyze --json` output file.
    #[arg(allow_hyphen_values = true)]
    pub gamma_j: String,
    /// With files: compare this phase (default: the whole flight).
    #[arg(long)]
    pub phase: Option<String>,
}

fn window<'a>(v: &'a Value, phase: Option<&str>, file: &str) -> Result<&'a Value> {
    match phase {
        None => Ok(v),
        Some(p) => v["phases"]
            .as_array()
            .and_then(|a| a.iter().find(|w| w["name"] == p))
            .with_context(|| format!("{file}: no phase `{p}`")),
    }
}

/// Δγ for people: a percentage, or why it is undefined (eq. 30 divides by |γ_i + γ_j|).
fn percent(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.1} %")
    } else {
        "undefined (γ_i + γ_j = 0: eq. 30 divides by |γ_i + γ_j|)".into()
    }
}

/// Runs `delta-gamma`.
pub fn run(a: &DeltaGammaArgs) -> Result<()> {
    if let (Ok(i), Ok(j)) = (a.gamma_i.parse::<f64>(), a.gamma_j.parse::<f64>()) {
        if !(i.is_finite() && j.is_finite()) {
            bail!("the exponents must be finite numbers, got {i} and {j}");
        }
        println!("Δγ = {}", percent(delta_gamma(i, j)));
        return Ok(());
    }
    let load = |f: &str| -> Result<Value> {
        let text = std::fs::read_to_string(f)
            .with_context(|| format!("`{f}` is neither a number nor a readable file"))?;
        serde_json::from_str(&text)
            .with_context(|| format!("{f}: not the JSON of `tetherlyap analyze --json`"))
    };
    let (vi, vj) = (load(&a.gamma_i)?, load(&a.gamma_j)?);
    let (wi, wj) = (
        window(&vi, a.phase.as_deref(), &a.gamma_i)?,
        window(&vj, a.phase.as_deref(), &a.gamma_j)?,
    );
    let (Some(ci), Some(cj)) = (wi["channels"].as_object(), wj["channels"].as_object()) else {
        bail!("both results need channel exponents (is a window entirely on the ground?)");
    };
    for (k, x) in ci {
        if let (Some(x), Some(y)) = (x.as_f64(), cj.get(k).and_then(Value::as_f64)) {
            println!(
                "{k:>6}  {x:>10.5}  {y:>10.5}  Δγ = {}",
                percent(delta_gamma(x, y))
            );
        }
    }
    if let (Some(si), Some(sj)) = (wi["spectrum"].as_array(), wj["spectrum"].as_array()) {
        for (n, (x, y)) in si.iter().zip(sj).enumerate() {
            if let (Some(x), Some(y)) = (x.as_f64(), y.as_f64()) {
                println!(
                    "   λ{:<3} {x:>10.5}  {y:>10.5}  Δγ = {:.1} %",
                    n + 1,
                    delta_gamma(x, y)
                );
            }
        }
    }
    Ok(())
}
