//! `analyze --clv`: the flight's covariant Lyapunov vectors, each channel's share of them
//! per window (SI and scaled), as a table, a JSON record and two figures.

use crate::plot::{
    Figure, HeatCell, HeatPanel, Heatmap, Panel, Series, write_figure, write_heatmap,
};
use anyhow::Result;
use std::path::Path;
use tetherlyap_model::analysis::clv::{ClvWindow, FlightClv};

/// The record `--json` carries as `clv` (the run's rows are not part of it).
pub fn json(f: &FlightClv) -> serde_json::Value {
    serde_json::to_value(f).unwrap_or(serde_json::Value::Null)
}

/// Shares as percentages, the largest first: `y 66%, x 33%`.
fn top_shares(groups: &[String], shares: &[f64]) -> String {
    let mut order: Vec<usize> = (0..shares.len()).collect();
    order.sort_by(|&a, &b| shares[b].total_cmp(&shares[a]));
    order
        .iter()
        .take(3)
        .filter(|&&g| shares[g] >= 0.005)
        .map(|&g| format!("{} {:.0}%", groups[g], 100.0 * shares[g]))
        .collect::<Vec<_>>()
        .join(", ")
}

fn vectors(w: &ClvWindow) -> String {
    match w.leading[..] {
        [i] => format!("v{i}"),
        _ => format!(
            "span({})",
            w.leading
                .iter()
                .map(|i| format!("v{i}"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// The table section.
pub fn print(f: &FlightClv) {
    let c = &f.clv;
    println!(
        "\ncovariant vectors (Ginelli) over {:.3}–{:.3} s (forward span {:.3} s after lift-off, backward span {:.3} s; vectors move by up to {:.2} rad with both spans doubled)",
        c.window[0], c.window[1], c.forward_span, c.backward_span, c.convergence.worst
    );
    for w in std::iter::once(&f.flight).chain(f.phases.iter().flatten()) {
        let lead = w.exponents[w.leading[0] - 1];
        println!(
            "  [{}] {:.3}–{:.3} s{}: largest covariant exponent {lead:.5} 1/s in {}; shares {} (SI), {} (scaled by the states' spread)",
            w.name,
            w.start,
            w.end,
            if w.note.is_empty() {
                String::new()
            } else {
                format!(" ({})", w.note)
            },
            vectors(w),
            top_shares(&f.groups, &w.leading_shares),
            top_shares(&f.groups, &w.leading_shares_scaled)
        );
    }
    for (p, name) in f.phases.iter().zip(0..) {
        if p.is_none() {
            println!(
                "  phase {} lies outside the CLV window: no shares",
                name + 1
            );
        }
    }
}

/// `clv_shares.{svg,png}` (exponents × channels, a panel per window) and
/// `clv_angles.{svg,png}` (the angle histogram) into `dir`.
pub fn figures(dir: &Path, source: &str, f: &FlightClv) -> Result<()> {
    let windows: Vec<&ClvWindow> = std::iter::once(&f.flight)
        .chain(f.phases.iter().flatten())
        .collect();
    let k = f.clv.k;
    let panels = windows
        .iter()
        .map(|w| HeatPanel {
            title: format!("{} ({:.1}–{:.1} s)", w.name, w.start, w.end),
            cells: (0..k)
                .flat_map(|i| {
                    w.shares[i].iter().map(|&s| HeatCell {
                        value: Some(s),
                        stderr: f64::NAN,
                        ok: 1,
                        total: 1,
                    })
                })
                .collect(),
        })
        .collect();
    let title = format!("Channel shares of the covariant Lyapunov vectors (SI units): {source}");
    let map = Heatmap {
        title: &title,
        x_label: "channel (coordinate with its rate)",
        y_label: "covariant vector (exponent over the flight, 1/s)",
        x_ticks: f.groups.clone(),
        y_ticks: (0..k)
            .map(|i| format!("v{} ({:.3})", i + 1, f.flight.exponents[i]))
            .collect(),
        value_label: "share of the vector",
        panels,
    };
    let a = &f.clv.angles;
    let h = &a.histogram;
    let what = match h.of {
        "subspace" => format!(
            "smallest angle between span(v1..v{}) and span(v{}..v{})",
            a.split,
            a.split + 1,
            k
        ),
        _ => "smallest angle between two covariant vectors".into(),
    };
    let title_angles = format!("Angles along the flight: {what}");
    // Each bin at its geometric centre (the first, from 0, at its upper edge's half).
    let points: Vec<(f64, f64)> = h
        .counts
        .iter()
        .enumerate()
        .map(|(b, &c)| {
            let (lo, hi) = (h.edges_degrees[b], h.edges_degrees[b + 1]);
            let x = if lo > 0.0 { (lo * hi).sqrt() } else { hi / 2.0 };
            (x, c as f64)
        })
        .collect();
    // The bins from the first non-empty one to the last, with an empty one each side.
    let used: Vec<usize> = (0..points.len()).filter(|&b| points[b].1 > 0.0).collect();
    let points = match (used.first(), used.last()) {
        (Some(&a), Some(&b)) => points[a.saturating_sub(1)..(b + 2).min(points.len())].to_vec(),
        _ => points,
    };
    let fig = Figure {
        title: &title_angles,
        x_label: "angle (degrees; four bins a decade)",
        log_x: true,
        y_from: None,
        categories: Vec::new(),
        panels: vec![Panel {
            y_label: "QR times".into(),
            series: vec![Series {
                markers: true,
                hollow: false,
                label: "QR times with the angle in the bin".into(),
                points,
                errors: Vec::new(),
                color: None,
            }],
            band: None,
        }],
    };
    for ext in ["svg", "png"] {
        write_heatmap(&dir.join(format!("clv_shares.{ext}")), &map)?;
        write_figure(&dir.join(format!("clv_angles.{ext}")), &fig)?;
    }
    Ok(())
}
