//! The `reproduce` report's table of the same flight on every tether model, the winch's
//! loop included (`tetherlyap_paper::tether_models`).

use crate::report::{Block, Report};
use anyhow::{Result, anyhow};
use serde_json::{Value, json};
use tetherlyap_model::analysis::AnalysisSettings;
use tetherlyap_paper::tether_models::tether_comparison;

/// Adds the table and its reading; returns its rows as JSON.
pub fn section(r: &mut Report, settings: &AnalysisSettings) -> Result<Value> {
    let rows = tether_comparison(settings).map_err(|e| anyhow!("tether models: {e}"))?;
    r.push(Block::Heading(
        3,
        "The same flight on every tether model, and the winch".into(),
    ));
    r.push(Block::Para("The paper-flight climb to 100 m and hover (45 s; the hover phase 25–45 s analysed, every exponent, the preset's turbulence and noise) on each cable model, each carrying about 2 N beyond the weight of the hanging cable where it can be set: the paper's catenary (vertex at the winch: no such margin), a winch holding the drone's tension, the elastic catenary of the length that leaves 2 N at the winch, a lumped-mass chain of that length (10 nodes, SDIRK2), ArduPilot SITL's straight line (SITL's spring and damper, 100 N/m and 10 N·s/m) with its spring 2 cm stretched (`tether.model = \"straight-line\"`, docs/model.md §4.6), and the winch loop of `paper-flight-winch` (docs/model.md §4.5) paying the elastic catenary out from a pad 3 m from the winch. T is the tension at the drone, its mean over the hover and its largest over the flight (EA = 2e5 N for the elastic cables).".into()));
    let cell = |v: f64| {
        if v.is_finite() {
            format!("{v:.3}")
        } else {
            "—".into()
        }
    };
    let table: Vec<Vec<String>> = rows
        .iter()
        .map(|row| {
            vec![
                row.model.clone(),
                row.setup.clone(),
                row.states.to_string(),
                match (&row.lambda1, &row.error) {
                    (Some((l, se)), _) => format!("{l:.4} ± {se:.4}"),
                    (None, Some(e)) => format!("failed: {e}"),
                    (None, None) => "—".into(),
                },
                cell(row.hover_tension),
                cell(row.max_tension),
            ]
        })
        .collect();
    r.push(Block::Table(
        [
            "model",
            "set up",
            "states",
            "λ1, hover (1/s)",
            "hover T (N)",
            "largest T (N)",
        ]
        .map(String::from)
        .to_vec(),
        table,
    ));
    let done: Vec<(&str, f64, f64)> = rows
        .iter()
        .filter_map(|r| r.lambda1.map(|(l, se)| (r.model.as_str(), l, se)))
        .collect();
    let by = |f: fn(f64, f64) -> bool| {
        done.iter()
            .copied()
            .reduce(|a, b| if f(b.1, a.1) { b } else { a })
    };
    if let (Some(lo), Some(hi)) = (by(|a, b| a < b), by(|a, b| a > b)) {
        let mut text = format!(
            "λ1 of the same hover ranges from {:.4} ± {:.4} 1/s ({}) to {:.4} ± {:.4} 1/s ({}): the cable model alone moves the leading exponent by {:.4} 1/s.",
            lo.1,
            lo.2,
            lo.0,
            hi.1,
            hi.2,
            hi.0,
            hi.1 - lo.1
        );
        let find = |m: &str| done.iter().find(|d| d.0 == m);
        if let (Some(w), Some(f)) = (find("winch"), find("fixed-length")) {
            text.push_str(&format!(
                " The winch's loop, paying out the same elastic catenary, gives {:.4} against the locked length's {:.4} 1/s (a difference of {:.1} standard errors).",
                w.1,
                f.1,
                (w.1 - f.1).abs() / w.2.hypot(f.2).max(1e-300)
            ));
        }
        r.push(Block::Para(text));
    }
    for row in rows.iter().filter(|r| r.error.is_some()) {
        r.push(Block::Para(format!(
            "{} failed: {}",
            row.model,
            row.error.as_deref().unwrap_or_default()
        )));
    }
    Ok(json!(rows))
}
