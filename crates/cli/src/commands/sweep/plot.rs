//! The sweep's figure, by the number of (non-replicate) dimensions: one — the quantity
//! against the parameter (mean ± 1 s.e. over replicate seeds); two — a heatmap; three —
//! small multiples, one heatmap per value of the first. Failed points are drawn as such.

use super::store::Meta;
use crate::plot::{Figure, HeatPanel, Heatmap, Panel, Series, write_figure, write_heatmap};
use anyhow::Result;
use std::collections::BTreeMap;
use std::path::Path;

/// The quantity a sweep's figure shows.
pub fn quantity(meta: &Meta) -> &str {
    let want = match meta.compute.as_str() {
        "trim" => "rpm",
        "simulate" => "max_tension",
        _ => "lambda1",
    };
    meta.columns
        .iter()
        .find(|c| *c == want)
        .or(meta.columns.first())
        .map_or("lambda1", String::as_str)
}

/// Its label with the unit (a system's exponents are per its time unit or iteration).
fn label(q: &str, compute: &str) -> String {
    match q {
        "lambda1" if compute == "lyap" => {
            "λ1 (largest exponent, per time unit or iteration)".into()
        }
        "lambda1" => "λ1 (largest exponent, 1/s)".into(),
        "rpm" => "hover rotor speed (rpm)".into(),
        "max_tension" => "largest cable tension (N)".into(),
        "sum" if compute != "lyap" => "sum of the exponents (1/s)".into(),
        other => match channel(other) {
            Some(c) if other.starts_with("gamma_") => format!("channel exponent {c}"),
            Some(c) => c,
            None => other.to_string(),
        },
    }
}

/// `gamma_phi` as "γ(φ) (1/s)", `dgamma_phi` as "Δγ(φ) (%)", with the model's symbols.
fn channel(q: &str) -> Option<String> {
    let symbol = |k: &str| {
        let names = tetherlyap_model::quadrotor::CHANNEL_NAMES;
        let i = names.iter().position(|n| *n == k)?;
        Some(tetherlyap_model::quadrotor::CHANNEL_SYMBOLS[i])
    };
    if let Some(k) = q.strip_prefix("gamma_") {
        return Some(format!("γ({}) (1/s)", symbol(k)?));
    }
    Some(format!("Δγ({}) (%)", symbol(q.strip_prefix("dgamma_")?)?))
}

/// The colour bar's label.
fn short(q: &str, compute: &str) -> String {
    match q {
        "lambda1" if compute == "lyap" => "λ1".into(),
        "lambda1" => "λ1 (1/s)".into(),
        "max_tension" => "tension (N)".into(),
        other => channel(other).unwrap_or_else(|| other.to_string()),
    }
}

/// Writes `DIR/Q.svg` and `.png` of quantity `q`, if the grid has one to three
/// (non-replicate) dimensions; otherwise says why there is no figure.
pub fn plot(
    dir: &Path,
    meta: &Meta,
    rows: &BTreeMap<usize, csv::StringRecord>,
    q: &str,
) -> Result<std::result::Result<(), String>> {
    let Some(col) = meta.columns.iter().position(|c| c == q) else {
        anyhow::bail!(
            "no quantity `{q}` in this sweep (its quantities: {})",
            meta.columns.join(", ")
        );
    };
    let col = 1 + meta.axes.len() + 2 + col;
    let len = |d: &Vec<usize>| meta.axis_values[d[0]].len();
    let shown: Vec<usize> = (0..meta.dims.len())
        .filter(|&k| !meta.replicates[meta.dims[k][0]])
        .collect();
    if shown.is_empty() || shown.len() > 3 {
        return Ok(Err(format!(
            "the sweep has {} dimensions besides replicates; one to three can be drawn (`tetherlyap sweep plot` draws any quantity of a sweep of one to three)",
            shown.len()
        )));
    }
    // Per cell of the shown dimensions: the values over the replicates, and failures.
    let mut cells: BTreeMap<Vec<usize>, (Vec<f64>, usize)> = BTreeMap::new();
    for (index, rec) in rows {
        let mut rest = *index;
        let mut c = vec![0; meta.dims.len()];
        for (k, d) in meta.dims.iter().enumerate().rev() {
            c[k] = rest % len(d);
            rest /= len(d);
        }
        let key: Vec<usize> = shown.iter().map(|&k| c[k]).collect();
        let e = cells.entry(key).or_default();
        match rec[col].parse::<f64>() {
            Ok(v) if &rec[1 + meta.axes.len()] == "ok" && v.is_finite() => e.0.push(v),
            _ => e.1 += 1,
        }
    }
    let name = |k: usize| {
        meta.dims[k]
            .iter()
            .map(|&a| match meta.units.get(a).filter(|u| !u.is_empty()) {
                Some(u) => format!("{} ({u})", meta.axes[a]),
                None => meta.axes[a].clone(),
            })
            .collect::<Vec<_>>()
            .join(" = ")
    };
    let ticks = |k: usize| -> Vec<String> {
        (0..len(&meta.dims[k]))
            .map(|i| {
                meta.dims[k]
                    .iter()
                    .map(|&a| meta.axis_values[a][i].as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            })
            .collect()
    };
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let replicated = shown.len() < meta.dims.len();
    let what = if replicated {
        format!("{}, mean over the replicates", label(q, &meta.compute))
    } else {
        label(q, &meta.compute)
    };
    let failed_note = if cells.values().any(|c| c.0.is_empty()) {
        " (grey ×: failed or not computed)"
    } else {
        ""
    };
    let signs = |neg: bool| {
        cells
            .values()
            .flat_map(|c| &c.0)
            .any(|v| (*v < 0.0) == neg && *v != 0.0)
    };
    let zero_note = if shown.len() > 1 && signs(true) && signs(false) {
        " (black line: the change of sign)"
    } else {
        ""
    };
    let of = match &meta.window {
        Some(w) if meta.compute == "analyze" => format!(" of the phase `{w}`"),
        _ => String::new(),
    };
    let title = format!("Sweep: {what}{of}{failed_note}{zero_note}");
    for ext in ["svg", "png"] {
        let path = dir.join(format!("{q}.{ext}"));
        if shown.len() == 1 {
            let k = shown[0];
            let t = ticks(k);
            let numeric: Option<Vec<f64>> = t.iter().map(|s| s.parse().ok()).collect();
            let x = |i: usize| numeric.as_ref().map_or((i + 1) as f64, |n| n[i]);
            let (mut ok, mut errors, mut failed) = (Vec::new(), Vec::new(), Vec::new());
            for (key, (v, f)) in &cells {
                if !v.is_empty() {
                    ok.push((x(key[0]), mean(v)));
                    let n = v.len() as f64;
                    let m = mean(v);
                    let sd = (v.iter().map(|a| (a - m).powi(2)).sum::<f64>() / (n - 1.0).max(1.0))
                        .sqrt();
                    errors.push(if v.len() > 1 { sd / n.sqrt() } else { 0.0 });
                }
                if *f > 0 {
                    failed.push(x(key[0]));
                }
            }
            let low = ok.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
            let low = if low.is_finite() { low } else { 0.0 };
            let mut series = vec![Series {
                markers: true,
                hollow: false,
                label: if replicated {
                    format!("{q} (±1 s.e. over the replicates)")
                } else {
                    q.to_string()
                },
                points: ok,
                errors: if replicated { errors } else { Vec::new() },
                color: None,
            }];
            if !failed.is_empty() {
                series.push(Series {
                    markers: true,
                    hollow: false,
                    label: format!(
                        "failed ({} points), drawn at the lowest value",
                        failed.len()
                    ),
                    points: failed.into_iter().map(|x| (x, low)).collect(),
                    errors: Vec::new(),
                    color: Some(1),
                });
            }
            write_figure(
                &path,
                &Figure {
                    title: &title,
                    x_label: &name(k),
                    log_x: false,
                    categories: if numeric.is_some() {
                        Vec::new()
                    } else {
                        t.clone()
                    },
                    panels: vec![Panel {
                        y_label: label(q, &meta.compute),
                        series,
                        band: None,
                    }],
                },
            )?;
            continue;
        }
        // Two or three: heatmaps of the last two shown dimensions.
        let (kp, ky, kx) = match shown.as_slice() {
            [y, x] => (None, *y, *x),
            [p, y, x] => (Some(*p), *y, *x),
            _ => unreachable!("one to three dimensions"),
        };
        let (nx, ny) = (len(&meta.dims[kx]), len(&meta.dims[ky]));
        let np = kp.map_or(1, |p| len(&meta.dims[p]));
        let panels = (0..np)
            .map(|ip| HeatPanel {
                title: kp.map_or(String::new(), |p| format!("{} = {}", name(p), ticks(p)[ip])),
                values: (0..ny * nx)
                    .map(|c| {
                        let (iy, ix) = (c / nx, c % nx);
                        let key: Vec<usize> = match kp {
                            Some(_) => vec![ip, iy, ix],
                            None => vec![iy, ix],
                        };
                        cells
                            .get(&key)
                            .and_then(|(v, _)| (!v.is_empty()).then(|| mean(v)))
                    })
                    .collect(),
            })
            .collect();
        write_heatmap(
            &path,
            &Heatmap {
                title: &title,
                x_label: &name(kx),
                y_label: &name(ky),
                x_ticks: ticks(kx),
                y_ticks: ticks(ky),
                value_label: &short(q, &meta.compute),
                panels,
            },
        )?;
    }
    Ok(Ok(()))
}
