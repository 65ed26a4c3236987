//! What `flightlog --out DIR` writes: the responses, the divergence curves and the
//! standard deviations per phase (SVG and PNG), the log as analysed, and the results.

use crate::plot::{Figure, Panel, Series, write_figure};
use anyhow::{Context, Result};
use serde_json::Value;
use std::path::Path;
use tetherlyap_flightlog::{ChannelStability, FlightLog};
use tetherlyap_model::scenario::Phase;

const LABELS: [&str; 6] = tetherlyap_model::quadrotor::CHANNEL_SYMBOLS;

/// Writes `DIR/STEM.svg` and `DIR/STEM.png`.
fn write_both(dir: &Path, stem: &str, fig: &Figure<'_>) -> Result<()> {
    for ext in ["svg", "png"] {
        write_figure(&dir.join(format!("{stem}.{ext}")), fig)?;
    }
    Ok(())
}

pub(super) fn write_outputs(
    dir: &Path,
    file: &Path,
    log: &FlightLog,
    phases: &[Phase],
    results: &[[ChannelStability; 6]],
    summary: &Value,
) -> Result<()> {
    let name = file.display().to_string();
    // The responses, as logged (Fig. 18–22).
    let series = |c: usize| Series {
        markers: false,
        hollow: false,
        errors: Vec::new(),
        color: None,
        label: LABELS[c].into(),
        points: log
            .t
            .iter()
            .zip(&log.channels[c])
            .map(|(t, v)| (*t, *v))
            .collect(),
    };
    write_both(
        dir,
        "responses",
        &Figure {
            title: &format!("Logged responses: {name}"),
            x_label: "time (s)",
            log_x: false,
            y_from: None,
            categories: Vec::new(),
            panels: vec![
                Panel {
                    y_label: "position (m)".into(),
                    series: (0..3).map(series).collect(),
                    band: None,
                },
                Panel {
                    y_label: "attitude (rad)".into(),
                    series: (3..6).map(series).collect(),
                    band: None,
                },
            ],
        },
    )?;
    // Divergence curves: one panel per phase, a line per channel with its fitted slope
    // drawn over the fit range, against time (s) so that the slope reads in 1/s.
    let dt = log.dt();
    let panels = phases
        .iter()
        .zip(results)
        .map(|(p, r)| Panel {
            y_label: format!("{}: ⟨ln d⟩", p.name),
            series: r
                .iter()
                .enumerate()
                .filter_map(|(c, s)| {
                    let (_, d) = s.estimate.as_ref().ok()?;
                    let curve = Series {
                        markers: false,
                        hollow: false,
                        errors: Vec::new(),
                        color: Some(c),
                        label: format!(
                            "{}: λ = {:.3} 1/s, R² {:.2}, fit on the dots{}",
                            LABELS[c],
                            d.per_sample / dt,
                            d.r2,
                            if s.reliable { "" } else { " (unreliable)" }
                        ),
                        points: d
                            .curve
                            .iter()
                            .enumerate()
                            .map(|(k, v)| (k as f64 * dt, *v))
                            .collect(),
                    };
                    let fit = Series {
                        markers: true,
                        hollow: false,
                        errors: Vec::new(),
                        // The fit in its curve's colour, without a legend entry of its own.
                        color: Some(c),
                        label: String::new(),
                        points: (d.fit_range.0..d.fit_range.1)
                            .map(|k| (k as f64 * dt, d.intercept + d.per_sample * k as f64))
                            .collect(),
                    };
                    Some([curve, fit])
                })
                .flatten()
                .collect(),
            band: None,
        })
        .collect();
    write_both(
        dir,
        "divergence",
        &Figure {
            title: &format!("Rosenstein divergence per phase: {name}"),
            x_label: "time along the divergence, k·dt (s)",
            log_x: false,
            y_from: None,
            categories: Vec::new(),
            panels,
        },
    )?;
    // Standard deviations per phase (Fig. 23): position and attitude panels.
    let std_panel = |range: std::ops::Range<usize>, label: &str| Panel {
        y_label: label.into(),
        series: range
            .map(|c| Series {
                markers: true,
                hollow: false,
                errors: Vec::new(),
                color: None,
                label: LABELS[c].into(),
                points: results
                    .iter()
                    .enumerate()
                    .map(|(i, r)| ((i + 1) as f64, r[c].std))
                    .collect(),
            })
            .collect(),
        band: None,
    };
    write_both(
        dir,
        "std",
        &Figure {
            title: &format!("Standard deviation per phase: {name}"),
            x_label: "phase",
            log_x: false,
            y_from: None,
            categories: phases.iter().map(|p| p.name.clone()).collect(),
            panels: vec![
                std_panel(0..3, "position std (m)"),
                std_panel(3..6, "attitude std (rad)"),
            ],
        },
    )?;
    // The log as analysed (resampled, in our frames) and the results.
    let mut w = csv::Writer::from_path(dir.join("log.csv"))
        .with_context(|| format!("cannot write {}", dir.join("log.csv").display()))?;
    w.write_record(std::iter::once("t").chain(tetherlyap_model::quadrotor::CHANNEL_NAMES))?;
    for i in 0..log.t.len() {
        let mut row = vec![crate::human::num(log.t[i])];
        row.extend(log.channels.iter().map(|c| c[i].to_string()));
        w.write_record(row)?;
    }
    w.flush()?;
    std::fs::write(dir.join("flightlog.json"), format!("{summary}\n"))
        .with_context(|| format!("cannot write {}", dir.join("flightlog.json").display()))?;
    Ok(())
}
