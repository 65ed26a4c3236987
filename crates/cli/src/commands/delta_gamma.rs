//! `tetherlyap delta-gamma`: the paper's eq. 30 for two exponents, or per channel and
//! spectrum index between two `analyze --json` results.

use anyhow::{Context, Result, bail};
use clap::Args;
use serde_json::{Value, json};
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
    /// Print JSON: `delta_gamma_percent` for two numbers; per channel and spectrum index
    /// for two files (`null` where eq. 30 is undefined).
    #[arg(long)]
    pub json: bool,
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

/// A finite Δγ or `null`.
fn json_percent(v: f64) -> Value {
    if v.is_finite() { json!(v) } else { Value::Null }
}

/// Runs `delta-gamma`.
pub fn run(a: &DeltaGammaArgs) -> Result<()> {
    let (ni, nj) = (a.gamma_i.parse::<f64>(), a.gamma_j.parse::<f64>());
    match (&ni, &nj) {
        (Ok(i), Ok(j)) => {
            if a.phase.is_some() {
                bail!(
                    "--phase picks a phase of two `analyze --json` files; γ_i and γ_j are numbers"
                );
            }
            for (name, v) in [("γ_i", i), ("γ_j", j)] {
                if !v.is_finite() {
                    bail!("{name}: the exponent must be a finite number, got {v}");
                }
            }
            let d = delta_gamma(*i, *j);
            if a.json {
                println!(
                    "{}",
                    crate::json_out::versioned(
                        json!({"gamma_i": i, "gamma_j": j, "delta_gamma_percent": json_percent(d)})
                    )
                );
            } else {
                println!("Δγ = {}", percent(d));
            }
            return Ok(());
        }
        // One number and one file: name the argument that is not like the other.
        (Ok(_), Err(_)) => bail!(
            "γ_i is a number but γ_j (`{}`) is not: give two numbers, or two `analyze --json` files",
            a.gamma_j
        ),
        (Err(_), Ok(_)) => bail!(
            "γ_j is a number but γ_i (`{}`) is not: give two numbers, or two `analyze --json` files",
            a.gamma_i
        ),
        _ => {}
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
    let mut channels = serde_json::Map::new();
    for (k, x) in ci {
        if let (Some(x), Some(y)) = (x.as_f64(), cj.get(k).and_then(Value::as_f64)) {
            let d = delta_gamma(x, y);
            channels.insert(k.clone(), json_percent(d));
            if !a.json {
                println!("{k:>6}  {x:>10.5}  {y:>10.5}  Δγ = {}", percent(d));
            }
        }
    }
    let mut spectrum = Vec::new();
    if let (Some(si), Some(sj)) = (wi["spectrum"].as_array(), wj["spectrum"].as_array()) {
        for (n, (x, y)) in si.iter().zip(sj).enumerate() {
            if let (Some(x), Some(y)) = (x.as_f64(), y.as_f64()) {
                let d = delta_gamma(x, y);
                spectrum.push(json_percent(d));
                if !a.json {
                    println!("   λ{:<3} {x:>10.5}  {y:>10.5}  Δγ = {}", n + 1, percent(d));
                }
            }
        }
    }
    if a.json {
        println!(
            "{}",
            crate::json_out::versioned(json!({
                "i": a.gamma_i, "j": a.gamma_j, "phase": a.phase,
                "channels_percent": channels, "spectrum_percent": spectrum,
            }))
        );
    }
    Ok(())
}
