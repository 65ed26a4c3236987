//! `tetherlyap flightlog`: stability from a logged flight, per phase and channel — the
//! maximal exponent of each channel's series (Rosenstein, automatic settings) and its
//! standard deviation (the paper's Fig. 23). CSV logs for now; PX4 ULog is not read yet.

use crate::table::read_columns;
use anyhow::{Context, Result, bail};
use clap::Args;
use serde_json::{Value, json};
use std::path::PathBuf;
use std::time::Instant;
use tetherlyap_numerics::series::{auto_settings, rosenstein};

/// Arguments of `flightlog`.
#[derive(Debug, Args)]
pub struct FlightlogArgs {
    /// The log: CSV with a header line (`.ulg` is not read yet).
    file: PathBuf,
    /// A phase as NAME=T0:T1 in seconds (repeatable); default one phase `all`.
    #[arg(long = "phase", value_name = "NAME=T0:T1")]
    phases: Vec<String>,
    /// Time column (s).
    #[arg(long, default_value = "t")]
    time_column: String,
    /// Channel columns, in the order x, y, z, phi, theta, psi.
    #[arg(long, value_delimiter = ',', default_value = "x,y,z,phi,theta,psi")]
    columns: Vec<String>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

fn parse_phase(s: &str) -> Result<(String, f64, f64)> {
    let (name, range) = s
        .split_once('=')
        .with_context(|| format!("--phase `{s}`: expected NAME=T0:T1"))?;
    let (a, b) = range
        .split_once(':')
        .with_context(|| format!("--phase `{s}`: expected NAME=T0:T1"))?;
    let (a, b): (f64, f64) = (
        a.trim()
            .parse()
            .with_context(|| format!("--phase `{s}`: `{a}` is not a number"))?,
        b.trim()
            .parse()
            .with_context(|| format!("--phase `{s}`: `{b}` is not a number"))?,
    );
    if b.is_nan() || a.is_nan() || b <= a {
        bail!("--phase `{s}`: the end must come after the start");
    }
    Ok((name.trim().to_string(), a, b))
}

const CHANNELS: [&str; 6] = ["x", "y", "z", "phi", "theta", "psi"];

/// Runs `flightlog`.
pub fn run(a: &FlightlogArgs) -> Result<()> {
    let start = Instant::now();
    if a.file.extension().is_some_and(|e| e == "ulg") {
        bail!(
            "{}: PX4 ULog logs are not read in this version; export the topics to CSV",
            a.file.display()
        );
    }
    if a.columns.len() != 6 {
        bail!(
            "--columns: expected 6 names (x, y, z, phi, theta, psi), got {}",
            a.columns.len()
        );
    }
    let mut names: Vec<&str> = vec![&a.time_column];
    names.extend(a.columns.iter().map(String::as_str));
    let cols = read_columns(&a.file, &names)?;
    let t = &cols[0];
    let (t0, t1) = (t[0], *t.last().unwrap());
    let mut steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    steps.sort_by(f64::total_cmp);
    let dt = steps[steps.len() / 2];
    if dt.is_nan() || dt <= 0.0 || steps.iter().any(|s| (s - dt).abs() > 0.01 * dt) {
        bail!(
            "{}: column `{}` is not evenly sampled; resample the log first",
            a.file.display(),
            a.time_column
        );
    }
    let phases = if a.phases.is_empty() {
        vec![("all".to_string(), t0, t1)]
    } else {
        a.phases
            .iter()
            .map(|p| parse_phase(p))
            .collect::<Result<Vec<_>>>()?
    };
    let mut out = Vec::new();
    for (name, p0, p1) in &phases {
        let idx: Vec<usize> = (0..t.len())
            .filter(|&i| t[i] >= *p0 && t[i] <= *p1)
            .collect();
        let mut channels = serde_json::Map::new();
        for (c, key) in CHANNELS.iter().enumerate() {
            let x: Vec<f64> = idx.iter().map(|&i| cols[c + 1][i]).collect();
            let n = x.len() as f64;
            let mean = x.iter().sum::<f64>() / n.max(1.0);
            let std =
                (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0)).sqrt();
            let est = auto_settings(&x, None, None, None, None)
                .and_then(|s| rosenstein(&x, &s.settings).map(|d| (s, d)));
            channels.insert(key.to_string(), match est {
                Ok((s, d)) => json!({
                    "lyapunov": d.per_sample / dt, "per_sample": d.per_sample, "std": std,
                    "emb_dim": s.settings.dim, "lag": s.settings.lag, "theiler": s.settings.theiler,
                    "fit_range": [d.fit_range.0, d.fit_range.1], "r2": d.r2, "samples": x.len(),
                }),
                Err(e) => json!({"lyapunov": Value::Null, "std": std, "samples": x.len(), "error": e.to_string()}),
            });
        }
        out.push(json!({"name": name, "start": p0, "end": p1, "channels": channels}));
    }
    if a.json {
        println!(
            "{}",
            json!({
                "source": a.file.display().to_string(), "start": t0, "end": t1, "samples": t.len(), "dt": dt,
                "phases": out, "wall_s": start.elapsed().as_secs_f64(),
            })
        );
    } else {
        println!(
            "log           {} ({} samples, {t0}–{t1} s, dt = {dt} s)",
            a.file.display(),
            t.len()
        );
        for p in &out {
            println!(
                "\n[{}] {}–{} s",
                p["name"].as_str().unwrap_or(""),
                p["start"],
                p["end"]
            );
            for key in CHANNELS {
                let c = &p["channels"][key];
                match c["lyapunov"].as_f64() {
                    Some(l) => println!(
                        "  {key:>6}  λ = {l:>10.5} 1/s   std = {:.5}   (m = {}, lag = {}, R² = {:.3})",
                        c["std"].as_f64().unwrap_or(f64::NAN),
                        c["emb_dim"],
                        c["lag"],
                        c["r2"].as_f64().unwrap_or(f64::NAN)
                    ),
                    None => println!(
                        "  {key:>6}  λ = —   std = {:.5}   ({})",
                        c["std"].as_f64().unwrap_or(f64::NAN),
                        c["error"].as_str().unwrap_or("")
                    ),
                }
            }
        }
    }
    Ok(())
}
