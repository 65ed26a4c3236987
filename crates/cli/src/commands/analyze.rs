//! `tetherlyap analyze`: Lyapunov spectra of a flight, whole and per phase, with the
//! paper's channel exponents and Δγ between phases.

use crate::commands::simulate::write_csv;
use crate::output_path::Staged;
use crate::plot::{Figure, Panel, Series, write_figure};
use crate::progress::Progress;
use crate::scenario_arg::ScenarioArgs;
use anyhow::{Context, Result};
use clap::Args;
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::time::Instant;
pub use tetherlyap_model::analysis::CHANNEL_NOTE;
use tetherlyap_model::analysis::clv::{ClvSettings, flight_clv};
use tetherlyap_model::analysis::{
    Analysis, AnalysisError, AnalysisFailure, AnalysisSettings, WindowResult, analyze_keeping,
};
use tetherlyap_model::quadrotor::STATE_NAMES;

/// Arguments of `analyze`.
#[derive(Debug, Args)]
pub struct AnalyzeArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Re-orthonormalisation interval (s).
    #[arg(long, default_value_t = 0.1, value_name = "T")]
    tau: f64,
    /// Compute only the K largest exponents (default: all, one per state variable). The
    /// channel exponents are then the first K (x, y, z, φ, θ, ψ, … in state order), the
    /// same numbers the full analysis gives for them.
    #[arg(long, value_name = "K")]
    exponents: Option<usize>,
    /// How tangent vectors are propagated: `auto` (the Jacobian for a full spectrum,
    /// directional derivatives for fewer exponents), `jacobian` (tracks trace J: the sum
    /// rule's residual), or `directional` (matrix-free, cost linear in the state size).
    #[arg(long, default_value = "auto", value_name = "MODE")]
    tangents: tetherlyap_numerics::Tangents,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
    /// Write the trajectory, convergence histories (CSV) and figures (SVG, PNG) here.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Write the figures (into --out, default `analysis/`).
    #[arg(long)]
    plot: bool,
    /// Also the covariant Lyapunov vectors along the flight and each channel's share of
    /// them per window (docs/clv.md): basis-free where the channel exponents are not.
    #[arg(long)]
    clv: bool,
    /// Forward span after lift-off and backward span before the end for --clv (s): the
    /// vectors are reported between 1 and 2 spans from the ends.
    #[arg(long, default_value_t = 3.0, value_name = "S", requires = "clv")]
    clv_span: f64,
}

fn state_name(i: usize) -> String {
    STATE_NAMES
        .get(i)
        .map_or_else(|| format!("s{i}"), |s| s.to_string())
}

/// The whole analysis as JSON: the model's record of it ([`Analysis`]'s fields) with the
/// run's source and wall time.
pub fn analysis_json(source: &str, a: &Analysis, wall_s: f64) -> Value {
    let mut v = serde_json::to_value(a).expect("an analysis serialises");
    v["scenario"] = json!(source);
    v["wall_s"] = json!(wall_s);
    v
}

/// Writes a window's convergence history: `t` (s since the window's start) and the running
/// channel exponents.
fn write_history(path: &Path, w: &WindowResult) -> Result<()> {
    let Some(s) = w.channel_spectrum() else {
        return Ok(());
    };
    let mut out =
        csv::Writer::from_path(path).with_context(|| format!("cannot write {}", path.display()))?;
    let mut header = vec!["t".to_string()];
    header.extend((0..s.unsorted.len()).map(state_name));
    out.write_record(&header)?;
    for (t, row) in s.history.t.iter().zip(&s.history.values) {
        let mut rec = vec![crate::human::num(*t)];
        rec.extend(row.iter().map(|x| x.to_string()));
        out.write_record(&rec)?;
    }
    out.flush()?;
    Ok(())
}

/// The paper-style figure: one panel per channel (x … ψ), the running channel exponent of
/// each window against the time since that window's start. The y scales are those of the
/// second half of the shortest window on (the title says from when): the identity frame's
/// first seconds swing to several per second and would flatten the comparison of the
/// final values (0.107 against 0.186 could not be read on a scale to 7).
pub fn channel_figure(path: &Path, title: &str, windows: &[&WindowResult]) -> Result<()> {
    let shortest = windows
        .iter()
        .filter_map(|w| w.channel_spectrum().map(|s| s.time))
        .fold(f64::INFINITY, f64::min);
    let cut = if shortest.is_finite() {
        (0.5 * shortest).round()
    } else {
        0.0
    };
    let title = if cut > 0.0 {
        format!(
            "{title} (y scaled from {} s, half the shortest window: the earlier transient runs off the scale)",
            crate::human::num(cut)
        )
    } else {
        title.to_string()
    };
    let names = tetherlyap_model::quadrotor::CHANNEL_SYMBOLS;
    // With fewer exponents than channels (`--exponents K`, K < 6) only K channels exist.
    let count = windows
        .iter()
        .filter_map(|w| w.channels().map(|c| c.len()))
        .min()
        .unwrap_or(6)
        .min(6);
    let panels = (0..count)
        .map(|k| Panel {
            y_label: format!("γ({}) (1/s)", names[k]),
            series: windows
                .iter()
                .filter_map(|w| {
                    let s = w.channel_spectrum()?;
                    Some(Series {
                        markers: false,
                        hollow: false,
                        errors: Vec::new(),
                        color: None,
                        label: format!("{} → {:.4}", w.name, s.unsorted[k]),
                        points: s
                            .history
                            .t
                            .iter()
                            .zip(&s.history.values)
                            .map(|(t, r)| (*t, r[k]))
                            .collect(),
                    })
                })
                .collect(),
            band: None,
        })
        .collect();
    write_figure(
        path,
        &Figure {
            title: &title,
            x_label: "time since the window's start (s)",
            log_x: false,
            y_from: (cut > 0.0).then_some(cut),
            categories: Vec::new(),
            panels,
        },
    )
}

/// Runs `analyze`.
pub fn run(a: &AnalyzeArgs, quiet: bool) -> Result<()> {
    // The folder is written whole into a sibling and moved into place when done (also
    // when the analysis stopped early: its results.json then says `complete: false`).
    let staged = match (&a.out, a.plot) {
        (Some(d), _) => Some(Staged::check(d, "--out")?),
        (None, true) => Some(Staged::check(
            Path::new("analysis"),
            "--plot (into analysis/)",
        )?),
        (None, false) => None,
    };
    let s = a.scenario.load_quietly()?;
    let mut progress = Progress::new("analyze", quiet || a.json);
    let start = Instant::now();
    let settings = AnalysisSettings {
        tau: a.tau,
        exponents: a.exponents,
        tangents: a.tangents,
        ..Default::default()
    };
    let result = analyze_keeping(&s, &settings, &mut progress);
    progress.finish();
    // A failure midway keeps what finished: it is printed and written, marked incomplete,
    // and the command still exits with the error.
    let (an, failure) = match result {
        Ok(an) => (an, None),
        Err(AnalysisFailure {
            error,
            partial: Some(an),
        }) => (*an, Some(error)),
        Err(AnalysisFailure { error, .. }) => return Err(error.into()),
    };
    let clv = match (a.clv, &failure) {
        (true, None) => {
            let mut progress = Progress::new("covariant vectors", quiet || a.json);
            let settings = ClvSettings { span: a.clv_span };
            let r = flight_clv(&s, &an, a.tau, &settings, &mut progress);
            progress.finish();
            Some(r?)
        }
        _ => None,
    };
    let wall_s = start.elapsed().as_secs_f64();
    let mut v = crate::json_out::versioned(analysis_json(&s.source_name, &an, wall_s));
    if let Some(c) = &clv {
        v["clv"] = super::analyze_clv::json(c);
    }
    v["notes"] = json!(s.notes);
    v["complete"] = json!(failure.is_none());
    if let Some(e) = &failure {
        v["error"] = json!(e.to_string());
        // The message summarises a long state; here is all of it.
        if let Some((t, state)) = e.time_and_state() {
            v["error_t"] = json!(t);
            v["error_state"] = json!(state);
        }
    }
    if let Some(staged) = &staged {
        let dir = staged.begin()?;
        write_csv(&dir.join("trajectory.csv"), &an.trajectory)?;
        for w in std::iter::once(&an.flight).chain(&an.phases) {
            write_history(&dir.join(format!("history_{}.csv", w.name)), w)?;
        }
        let windows: Vec<&WindowResult> = an.phases.iter().collect();
        let windows = if windows.is_empty() {
            vec![&an.flight]
        } else {
            windows
        };
        for ext in ["svg", "png"] {
            channel_figure(
                &dir.join(format!("channels.{ext}")),
                &format!("Running channel exponents: {}", s.source_name),
                &windows,
            )?;
        }
        if let Some(c) = &clv {
            super::analyze_clv::figures(dir, &s.source_name, c)?;
        }
        std::fs::write(dir.join("results.json"), serde_json::to_string_pretty(&v)?)
            .with_context(|| format!("cannot write {}", dir.join("results.json").display()))?;
        staged.publish()?;
    }
    if a.json {
        println!("{v}");
        return finish(failure);
    }
    println!(
        "scenario      {} (tether {})",
        s.source_name,
        s.model.tether.name()
    );
    for n in &s.notes {
        println!("note          {n}");
    }
    println!(
        "airborne      {:.3} s (lift-off) to {:.3} s ({})",
        an.airborne.0,
        an.airborne.1,
        an.airborne_end.as_str()
    );
    for w in std::iter::once(&an.flight).chain(&an.phases) {
        println!("\n[{}] {:.3}–{:.3} s: {}", w.name, w.start, w.end, w.note);
        let Some(sp) = &w.spectrum else { continue };
        let fmt = |v: &[f64]| {
            v.iter()
                .map(|x| format!("{x:>9.5}"))
                .collect::<Vec<_>>()
                .join(" ")
        };
        println!("  spectrum    {}", fmt(&sp.exponents));
        println!(
            "  channels    {}",
            w.named_channels()
                .iter()
                .map(|(k, x)| format!("{k}={x:.5}"))
                .collect::<Vec<_>>()
                .join(" ")
        );
        match (sp.mean_trace, sp.residual) {
            (Some(m), Some(r)) => {
                println!("  sum {:.6}, mean trace J {m:.6}, residual {r:.2e}", sp.sum)
            }
            (Some(m), None) => println!(
                "  sum {:.6} of {} exponents, mean trace J {m:.6}",
                sp.sum,
                sp.exponents.len()
            ),
            (None, _) => println!(
                "  sum {:.6} of {} exponents (directional tangents: trace J not tracked)",
                sp.sum,
                sp.exponents.len()
            ),
        }
    }
    if an.phases.len() >= 2 {
        println!();
        for d in an.delta_gammas() {
            let names: Vec<&str> = an.flight.named_channels().iter().map(|c| c.0).collect();
            let parts: Vec<String> = names
                .iter()
                .filter(|k| d.channels_percent.contains_key(**k))
                .map(|k| match d.channels_percent.get(*k) {
                    Some(x) if x.is_finite() => format!("{k} {x:.1}%"),
                    _ => format!("{k} — (0/0)"),
                })
                .collect();
            println!("Δγ({} vs {})  {}", d.i, d.j, parts.join(", "));
        }
    }
    if let Some(c) = &clv {
        super::analyze_clv::print(c);
    }
    println!("\n{CHANNEL_NOTE}");
    println!("wall time {wall_s:.3} s");
    if let Some(staged) = &staged {
        println!("wrote {}", staged.target().display());
    }
    finish(failure)
}

/// The command's result: the analysis's error, after what finished has been reported.
fn finish(failure: Option<AnalysisError>) -> Result<()> {
    match failure {
        None => Ok(()),
        Some(e) => Err(anyhow::Error::new(e)
            .context("analyze stopped early; the windows above cover what finished")),
    }
}
