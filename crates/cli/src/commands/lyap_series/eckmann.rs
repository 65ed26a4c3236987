//! `lyap-series --method eckmann`: the spectrum from local linear maps, its settings
//! automatic (Cao's dimension, a step of one lag over d − 1) or nolds's.

use super::{LyapSeriesArgs, header_lines};
use crate::plot::{Figure, Panel, Series, write_figure};
use anyhow::Result;
use serde_json::json;
use std::time::Instant;
use tetherlyap_numerics::series::{EckmannEstimate, Estimate};

/// Runs the Eckmann branch of `lyap-series`.
pub(super) fn run(
    a: &LyapSeriesArgs,
    x: &[f64],
    dropped: usize,
    est: &Estimate,
    e: &EckmannEstimate,
    start: Instant,
) -> Result<()> {
    let (c, dt) = (&est.choice, est.dt);
    let s = &c.settings;
    let (settings, r) = (&e.settings, &e.result);
    let exponents: Vec<f64> = r.per_sample.iter().map(|v| v / dt).collect();
    let wall_s = start.elapsed().as_secs_f64();
    if let Some(p) = &a.plot {
        let points = exponents
            .iter()
            .enumerate()
            .map(|(i, v)| ((i + 1) as f64, *v))
            .collect();
        write_figure(
            p,
            &Figure {
                title: &format!(
                    "Eckmann spectrum: {} (d = {}, step {}, Theiler = {} samples)",
                    a.column, settings.matrix_dim, settings.step, settings.theiler
                ),
                x_label: "exponent",
                log_x: false,
                y_from: None,
                categories: (1..=exponents.len()).map(|i| format!("λ{i}")).collect(),
                panels: vec![Panel {
                    y_label: "exponent (1/s)".into(),
                    series: vec![Series {
                        markers: true,
                        hollow: false,
                        errors: Vec::new(),
                        color: None,
                        label: format!(
                            "{} local fits, {:.1} neighbours on average",
                            r.n, r.mean_neighbours
                        ),
                        points,
                    }],
                    band: None,
                }],
            },
        )?;
    }
    if a.json {
        println!(
            "{}",
            crate::json_out::versioned(crate::json_out::merge(&[
                // The fit's own record, then the settings run and the diagnostics.
                &r,
                &json!({
                    "method": "eckmann", "exponents": exponents, "lyapunov": exponents[0],
                    "dt": dt, "emb_dim": s.dim, "matrix_dim": settings.matrix_dim,
                    "step": settings.step, "lag": settings.step, "min_nb": settings.min_nb,
                    "theiler": settings.theiler, "nolds": a.nolds, "fit_range": null, "r2": null,
                    "samples": x.len(),
                    "lag_acf": c.lag_acf, "lag_ami": c.lag_ami, "fnn": c.fnn, "cao": super::cao_json(&c.cao),
                    "mean_period": c.mean_period, "dropped_rows": dropped, "wall_s": wall_s,
                }),
            ]))
        );
    } else {
        println!("{}", header_lines(a, x.len(), dt, c));
        println!(
            "Eckmann       d = {} exponents, step {} samples, ≥ {} neighbours ({:.1} on average), Theiler {}{}",
            settings.matrix_dim,
            settings.step,
            settings.min_nb,
            r.mean_neighbours,
            settings.theiler,
            if a.nolds { ", as nolds lyap_e" } else { "" }
        );
        for (i, (l, p)) in exponents.iter().zip(&r.per_sample).enumerate() {
            println!("λ{:<13}{l:.6} 1/s ({p:.6} per sample)", i + 1);
        }
        println!("wall time     {wall_s:.3} s");
    }
    Ok(())
}
