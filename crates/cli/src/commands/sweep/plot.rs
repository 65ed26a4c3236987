//! The sweep's figure, by the number of (non-replicate) dimensions: one — the quantity
//! against the parameter (mean ± 1 s.e. over replicate seeds); two — a heatmap; three —
//! small multiples, one heatmap per value of the first. Failed points are drawn as such.

use super::store::Meta;
use crate::plot::{
    Figure, HeatCell, HeatPanel, Heatmap, Panel, Series, write_figure, write_heatmap,
};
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
pub(crate) fn short(q: &str, compute: &str) -> String {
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
    let status = 1 + meta.axes.len();
    let col = status + 2 + col;
    // The quantity's standard error, where the sweep records one.
    let se_col = meta
        .columns
        .iter()
        .position(|c| *c == format!("{q}_stderr"))
        .map(|k| status + 2 + k);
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
    // Per cell of the shown dimensions: the finished replicates' values with their
    // standard errors, and how many points the cell holds.
    let per_cell: usize = (0..meta.dims.len())
        .filter(|k| !shown.contains(k))
        .map(|k| len(&meta.dims[k]))
        .product();
    let mut cells: BTreeMap<Vec<usize>, Vec<(f64, f64)>> = BTreeMap::new();
    for (index, rec) in rows {
        let mut rest = *index;
        let mut c = vec![0; meta.dims.len()];
        for (k, d) in meta.dims.iter().enumerate().rev() {
            c[k] = rest % len(d);
            rest /= len(d);
        }
        let key: Vec<usize> = shown.iter().map(|&k| c[k]).collect();
        let e = cells.entry(key).or_default();
        if let Ok(v) = rec[col].parse::<f64>()
            && &rec[status] == "ok"
            && v.is_finite()
        {
            let se = se_col
                .and_then(|k| rec[k].parse::<f64>().ok())
                .unwrap_or(f64::NAN);
            e.push((v, se));
        }
    }
    // A cell's value (the mean of its replicates) and its standard error: from the
    // replicates' scatter or from the points' own errors, whichever is larger (identical
    // replicates of a noisy estimate scatter by nothing).
    let cell = |key: &[usize]| -> HeatCell {
        let got = cells.get(key).map_or(&[][..], |v| v.as_slice());
        let n = got.len();
        let mean = (n > 0).then(|| got.iter().map(|p| p.0).sum::<f64>() / n as f64);
        let own = got.iter().map(|p| p.1 * p.1).sum::<f64>() / (n as f64).powi(2);
        let stderr = match (n, mean) {
            (0, _) | (_, None) => f64::NAN,
            (1, _) => got[0].1,
            (_, Some(m)) => {
                let var = got.iter().map(|p| (p.0 - m).powi(2)).sum::<f64>() / (n - 1) as f64;
                let scatter = (var / n as f64).sqrt();
                if own.is_finite() {
                    scatter.max(own.sqrt())
                } else {
                    scatter
                }
            }
        };
        HeatCell {
            value: mean,
            stderr,
            ok: n,
            total: per_cell,
        }
    };
    let name = |k: usize| {
        meta.dims[k]
            .iter()
            .map(|&a| meta.axis_label(a))
            .collect::<Vec<_>>()
            .join(" = ")
    };
    // Tick labels: numbers to the precision their spacing needs (36.8, not
    // 36.77272727272727), the values as written otherwise.
    let ticks = |k: usize| -> Vec<String> {
        let per_axis: Vec<Vec<String>> = meta.dims[k]
            .iter()
            .map(|&a| readable(&meta.axis_values[a]))
            .collect();
        (0..len(&meta.dims[k]))
            .map(|i| {
                per_axis
                    .iter()
                    .map(|v| v[i].as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            })
            .collect()
    };
    let keys: Vec<Vec<usize>> = all_keys(
        &shown
            .iter()
            .map(|&k| len(&meta.dims[k]))
            .collect::<Vec<_>>(),
    );
    let all: Vec<HeatCell> = keys.iter().map(|k| cell(k)).collect();
    let replicated = per_cell > 1;
    let what = if replicated {
        format!("{}, mean over the replicates", label(q, &meta.compute))
    } else {
        label(q, &meta.compute)
    };
    let mut notes = Vec::new();
    if all.iter().any(|c| c.value.is_none()) {
        notes.push("grey ×: failed or not computed");
    }
    if all.iter().any(|c| c.partial()) {
        notes.push("hatched: some replicates failed, the mean is of the rest");
    }
    // The sign-change line, by the same rule the heatmap draws it with: cell means that
    // differ in sign by more than their standard error.
    if shown.len() > 1
        && any_sign_change(
            &keys,
            &all,
            &shown
                .iter()
                .map(|&k| len(&meta.dims[k]))
                .collect::<Vec<_>>(),
        )
    {
        notes.push("black line: a change of sign larger than its standard error");
    }
    let note = if notes.is_empty() {
        String::new()
    } else {
        format!(" ({})", notes.join("; "))
    };
    // The window is that of the spectrum's quantities; lift-off, tension… are the flight's.
    let of = match &meta.window {
        Some(w) if meta.compute == "analyze" && of_window(q) => format!(" of the phase `{w}`"),
        _ => String::new(),
    };
    let title = format!("Sweep: {what}{of}{note}");
    for ext in ["svg", "png"] {
        let path = dir.join(format!("{q}.{ext}"));
        if shown.len() == 1 {
            let k = shown[0];
            let t = ticks(k);
            let raw: Vec<&String> = meta.dims[k]
                .iter()
                .map(|&a| &meta.axis_values[a])
                .next()
                .into_iter()
                .flatten()
                .collect();
            let numeric: Option<Vec<f64>> = raw.iter().map(|s| s.parse().ok()).collect();
            let log_x = meta.dims[k]
                .iter()
                .any(|&a| meta.log.get(a).copied().unwrap_or(false))
                && numeric.as_ref().is_some_and(|n| n.iter().all(|v| *v > 0.0));
            let x = |i: usize| numeric.as_ref().map_or((i + 1) as f64, |n| n[i]);
            let (mut ok, mut errors, mut failed) = (Vec::new(), Vec::new(), Vec::new());
            for (i, c) in all.iter().enumerate() {
                if let Some(v) = c.value {
                    ok.push((x(i), v));
                    errors.push(if c.stderr.is_finite() { c.stderr } else { 0.0 });
                }
                if c.ok < c.total {
                    failed.push(x(i));
                }
            }
            let low = ok.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
            let low = if low.is_finite() { low } else { 0.0 };
            let with_errors = errors.iter().any(|e| *e > 0.0);
            let mut series = vec![Series {
                markers: true,
                hollow: false,
                label: match (replicated, with_errors) {
                    (true, _) => format!("{q} (±1 s.e. over the replicates)"),
                    (false, true) => format!("{q} (±1 s.e.)"),
                    (false, false) => q.to_string(),
                },
                points: ok,
                errors: if with_errors { errors } else { Vec::new() },
                color: None,
            }];
            if !failed.is_empty() {
                series.push(Series {
                    markers: true,
                    hollow: false,
                    label: format!(
                        "failed (all or some replicates: {} points), drawn at the lowest value",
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
                    log_x,
                    y_from: None,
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
                cells: (0..ny * nx)
                    .map(|c| {
                        let (iy, ix) = (c / nx, c % nx);
                        let key: Vec<usize> = match kp {
                            Some(_) => vec![ip, iy, ix],
                            None => vec![iy, ix],
                        };
                        cell(&key)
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

/// Whether quantity `q` is of the analysed window (the spectrum's), not of the flight.
fn of_window(q: &str) -> bool {
    let base = q.strip_suffix("_stderr").unwrap_or(q);
    matches!(base, "lambda1" | "sum" | "dt") || base.starts_with("gamma_")
}

/// Every cell index of a grid of `dims`, row-major (the last fastest).
fn all_keys(dims: &[usize]) -> Vec<Vec<usize>> {
    let mut keys = vec![Vec::new()];
    for &n in dims {
        keys = keys
            .into_iter()
            .flat_map(|k| {
                (0..n).map(move |i| {
                    let mut k = k.clone();
                    k.push(i);
                    k
                })
            })
            .collect();
    }
    keys
}

/// Whether any two cells that neighbour in the last two dimensions change sign beyond
/// their standard errors ([`crate::plot::sign_change`]).
fn any_sign_change(keys: &[Vec<usize>], cells: &[HeatCell], dims: &[usize]) -> bool {
    let at = |k: &Vec<usize>| keys.iter().position(|q| q == k).map(|i| &cells[i]);
    let d = dims.len();
    keys.iter().enumerate().any(|(i, k)| {
        (d.saturating_sub(2)..d).any(|axis| {
            let mut next = k.clone();
            next[axis] += 1;
            next[axis] < dims[axis]
                && at(&next).is_some_and(|b| crate::plot::sign_change(&cells[i], b))
        })
    })
}

/// An axis' values as tick labels: numbers to the decimals their spacing needs (two
/// significant digits of the smallest step), the rest as written.
fn readable(values: &[String]) -> Vec<String> {
    let nums: Option<Vec<f64>> = values.iter().map(|s| s.parse::<f64>().ok()).collect();
    let Some(nums) = nums.filter(|n| n.len() > 1) else {
        return values.to_vec();
    };
    let step = nums
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .filter(|d| *d > 0.0)
        .fold(f64::INFINITY, f64::min);
    if !step.is_finite() {
        return values.to_vec();
    }
    values
        .iter()
        .zip(&nums)
        .map(|(text, v)| {
            // A value of ordinary length stays as written; a long one is rounded.
            if text.len() <= 8 {
                return text.clone();
            }
            let d = ((-(step / 10.0).log10().floor()).max(0.0) as usize).min(12);
            // Geometric spacing (logspace): three significant digits of the value itself.
            let d = d.max(crate::plot::label_decimals(*v, 0.0).min(d + 3));
            let s = format!("{v:.d$}");
            if s.contains('.') {
                s.trim_end_matches('0').trim_end_matches('.').to_string()
            } else {
                s
            }
        })
        .collect()
}
