//! The `reproduce` report's flight-test section (the paper's section 5.3): the
//! `paper-flight` preset flown by the cascade PID, its model-based channel exponents held
//! against the data-driven ones from the same flight's sensor log.

use crate::plot::{Figure, Panel, Series, write_figure};
use crate::report::{Block, Report};
use anyhow::{Result, anyhow};
use serde_json::{Value, json};
use std::path::Path;
use tetherlyap_model::analysis::AnalysisSettings;
use tetherlyap_model::scenario::Scenario;
use tetherlyap_paper::flight_claims;
use tetherlyap_paper::flight_test::{FlightComparison, PhaseComparison, compare_flight};
use tetherlyap_paper::paper_claims::Verdict;

const LABELS: [&str; 6] = tetherlyap_model::quadrotor::CHANNEL_SYMBOLS;

fn data_lambda(p: &PhaseComparison, c: usize, dt: f64) -> Option<f64> {
    p.data[c].lyapunov(dt)
}

fn cell(v: Option<f64>) -> String {
    v.map_or("—".into(), |v| format!("{v:.4}"))
}

/// Test 2 as a sweep: the same flight turning to ψ = 0 … 1.5 rad, the hover after the turn
/// (60–90 s) analysed; adds its table and returns the verdict.
fn yaw_sweep(r: &mut Report, settings: &AnalysisSettings, out: &mut Value) -> Result<String> {
    let sweep = flight_claims::yaw_sweep(settings).map_err(|e| anyhow!("yaw sweep: {e}"))?;
    // Two tables of seven columns, not one of thirteen: each fits the page.
    let table = |values: &dyn Fn(&flight_claims::YawPoint) -> [f64; 6], unit: &str| {
        let rows = sweep
            .points
            .iter()
            .map(|p| {
                let mut row = vec![format!("{}", p.psi)];
                row.extend(values(p).iter().map(|v| format!("{v:.4}")));
                row
            })
            .collect();
        let mut head = vec!["ψ (rad)".to_string()];
        head.extend(LABELS.iter().map(|l| format!("{l} ({unit})")));
        Block::Table(head, rows)
    };
    r.push(Block::Para("Test 2 as a sweep: the same flight turning to ψ = 0, 0.5, 1.0 and 1.5 rad at 46–55 s; the hover after the turn (60–90 s). The model's channel exponents:".into()));
    r.push(table(&|p| p.model, "1/s"));
    r.push(Block::Para(
        "The standard deviations of the sensor log (x, y, z in m; φ, θ, ψ in rad):".into(),
    ));
    r.push(table(&|p| p.std, "std"));
    *out = json!(sweep.points);
    let (m_fall, s_fall) = (sweep.model_falls, sweep.std_falls);
    let conclusion = match sweep.verdict {
        Verdict::Supported => "the claim is supported here",
        _ => "the claim is not supported here",
    };
    Ok(format!(
        "Test 2 as a sweep (table above): from ψ = 0 to 1.5 rad the model's exponent falls at every step in {m_fall} of the 5 channels x y z φ θ (largest spread over the sweep {:.4} 1/s), the logged standard deviation in {s_fall} of 5. Our airframe is nearly symmetric under yaw (only Ixx ≠ Iyy and the per-axis drag break it), the controller's gains are equal in x and y and the turbulence's horizontal statistics are isotropic, so a held yaw angle barely moves this model's stability: {conclusion}. A trend in the paper's flights would come from something the model lacks (an asymmetric airframe, the tether's attachment point, the wind's direction).",
        sweep.model_spread
    ))
}

/// Test 3 (hover with three propeller radii): which of them can hold 100 m at all.
fn test3() -> Result<String> {
    Ok(flight_claims::test3_text(&flight_claims::radius_test()?))
}

/// Runs the flight, writes its figure and adds the section; returns its JSON.
pub fn flight_section(dir: &Path, r: &mut Report, settings: &AnalysisSettings) -> Result<Value> {
    let s = Scenario::preset("paper-flight")?;
    let cmp: FlightComparison =
        compare_flight(&s, settings).map_err(|e| anyhow!("paper-flight: {e}"))?;
    let dt = cmp.log.dt();
    let phase = |n: &str| cmp.phases.iter().find(|p| p.name == n);

    let mut rows = Vec::new();
    let mut phases_json = Vec::new();
    for p in &cmp.phases {
        for c in 0..6 {
            let d = &p.data[c];
            let r2 = match &d.estimate {
                Ok((_, div)) => format!("{:.3}", div.r2),
                Err(_) => "—".into(),
            };
            let unreliable = flight_claims::unreliable_because(p, c);
            let mut note: Vec<String> = unreliable
                .iter()
                .map(|why| format!("UNRELIABLE ({why})"))
                .collect();
            if p.commanded[c] {
                note.push("commanded: the log follows the setpoint".into());
            }
            rows.push(vec![
                p.name.clone(),
                LABELS[c].into(),
                cell(p.model.map(|m| m[c])),
                cell(data_lambda(p, c, dt)),
                r2,
                // Positions in m, angles in rad: the unit on each row.
                format!("{:.4} {}", d.std, if c < 3 { "m" } else { "rad" }),
                note.join("; "),
            ]);
        }
        phases_json.push(p.record(dt));
    }

    // Figure: model and data exponents per channel, one marker series per phase; in the
    // data's panel the estimates that cannot be believed are rings, the others discs.
    let markers = |k: usize, label: String, hollow: bool, points: Vec<(f64, f64)>| Series {
        markers: true,
        hollow,
        errors: Vec::new(),
        color: Some(k),
        label,
        points,
    };
    let panel = |label: &str, f: &dyn Fn(&PhaseComparison, usize) -> Option<f64>| Panel {
        y_label: label.into(),
        series: cmp
            .phases
            .iter()
            .enumerate()
            .map(|(k, p)| {
                let points = (0..6)
                    .filter_map(|c| f(p, c).map(|v| ((c + 1) as f64, v)))
                    .collect();
                markers(k, p.name.clone(), false, points)
            })
            .collect(),
        band: None,
    };
    let mut data_panel = panel("data λ, Rosenstein (1/s)", &|p, c| {
        p.data[c].reliable.then(|| data_lambda(p, c, dt)).flatten()
    });
    for (k, p) in cmp.phases.iter().enumerate() {
        let points = (0..6)
            .filter(|&c| !p.data[c].reliable)
            .filter_map(|c| data_lambda(p, c, dt).map(|v| ((c + 1) as f64, v)))
            .collect();
        data_panel
            .series
            .push(markers(k, String::new(), true, points));
    }
    data_panel.series.push(Series {
        color: Some(6),
        ..markers(
            0,
            format!(
                "rings: UNRELIABLE (R² < {}, noise-like or periodic)",
                flight_claims::MIN_R2
            ),
            true,
            Vec::new(),
        )
    });
    for ext in ["svg", "png"] {
        write_figure(
            &dir.join(format!("flight_test.{ext}")),
            &Figure {
                title: "Flight test (paper-flight): model against data per channel and phase",
                x_label: "channel",
                log_x: false,
                y_from: None,
                categories: LABELS.iter().map(|l| l.to_string()).collect(),
                panels: vec![
                    panel("model λ (1/s)", &|p, c| p.model.map(|m| m[c])),
                    data_panel.clone(),
                    // z climbs 100 m in takeoff and landing: its std would flatten the rest.
                    panel("std x, y (m)", &|p, c| (c < 2).then(|| p.data[c].std)),
                    panel("std φ, θ, ψ (rad)", &|p, c| {
                        (c >= 3).then(|| p.data[c].std)
                    }),
                ],
            },
        )?;
    }

    r.push(Block::Heading(
        2,
        "Flight tests (section 5.3): model and data for the same flight".into(),
    ));
    r.push(Block::Para(format!(
        "The paper's Tests 1–2 flown by the cascade PID of Fig. 16 (`tetherlyap preset paper-flight`): takeoff to 100 m in 20 s, hover, a yaw turn of 1 rad at 46–55 s, landing at 93–113 s, in light Dryden turbulence (w20 = 7.7 m/s) with sensor noise (0.02 m, 0.002 rad at 50 Hz). 'model λ' is the closed loop's finite-time channel exponent (tangent integration of plant + controller, {} states, exact Jacobians by automatic differentiation, saturation included); 'data λ' is Rosenstein's estimate from the same flight's sensor log ({} samples at {dt:.3} s, automatic settings capped to a tenth of each phase), as the paper estimates from its measured data; 'std' is the channel's standard deviation in the phase (Fig. 23). 'noise-like' marks channels whose log decorrelates within one sample: there the estimate measures the sensor noise, not the dynamics.",
        s.model.controller_offset() + s.model.controller_states(),
        cmp.log.t.len()
    )));
    r.push(Block::Table(
        [
            "phase",
            "channel",
            "model λ (1/s)",
            "data λ (1/s)",
            "data R²",
            "std",
            "note",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    ));
    r.push(Block::Figure(
        "flight_test".into(),
        "Model-based and data-driven exponents (rings: estimates that cannot be believed, marked UNRELIABLE in the table) and standard deviations per phase (z left out: it measures the commanded climb)".into(),
    ));

    // The paper's flight-test conclusions, judged by each measure.
    let mut verdicts = Vec::new();
    let mut sweep_json = Value::Null;
    let mut judge = |claim: &str,
                     a: Option<&PhaseComparison>,
                     b: Option<&PhaseComparison>,
                     skip: &[usize]| {
        if let (Some(a), Some(b)) = (a, b) {
            let n = flight_claims::compare_phases(a, b, skip, dt);
            let (m, d, s) = (n.model, n.data, n.std);
            let commanded: Vec<&str> = (0..6)
                .filter(|&c| !skip.contains(&c) && (a.commanded[c] || b.commanded[c]))
                .map(|c| LABELS[c])
                .collect();
            let left_out = if commanded.is_empty() {
                String::new()
            } else {
                format!(
                    "; {} left out of the data's measures: the setpoints move {} in these phases",
                    commanded.join(", "),
                    if commanded.len() == 1 { "it" } else { "them" }
                )
            };
            let by_data = if d.1 == 0 {
                format!(
                    "the data give no verdict (no channel's estimate is reliable — R² ≥ {}, neither noise-like nor periodic — in both phases and free of commanded motion)",
                    flight_claims::MIN_R2
                )
            } else {
                format!(
                    "in {} of {} by the data's (reliable estimates only: R² ≥ {}, neither noise-like nor periodic)",
                    d.0,
                    d.1,
                    flight_claims::MIN_R2
                )
            };
            verdicts.push(format!(
                "{claim}: {} is more stable than {} in {} of {} channels by the model's exponents; {by_data}; and it has the smaller standard deviation in {} of {}{left_out}.",
                a.name, b.name, m.0, m.1, s.0, s.1
            ));
        }
    };
    judge(
        "Test 1, 'the dynamic stability during the landing phase is better than that during takeoff'",
        phase("landing"),
        phase("takeoff"),
        &[],
    );
    judge(
        "Test 2, 'with the increase in the yaw angle, the stability of both position and attitude channels (except for the yaw angle) also increases'",
        phase("yaw"),
        phase("hover"),
        &[5],
    );
    verdicts.push(yaw_sweep(r, settings, &mut sweep_json)?);
    verdicts.push(test3()?);
    verdicts.push("The position standard deviations of takeoff and landing are dominated by the commanded climb and descent (z travels 100 m), so Fig. 23-style comparisons of z measure the setpoint, not the stability; x and y remain meaningful.".into());
    let stable = if flight_claims::model_stable_throughout(&cmp) {
        "The model's closed-loop exponents are all negative: the PID-flown vehicle is stable in every phase."
    } else {
        "Not all of the model's closed-loop exponents are negative (table above): the PID-flown vehicle is not stable in every phase."
    };
    verdicts.push(format!("Where model and data disagree in sign, the data estimate is the weaker: phases of 9–20 s hold a few hundred samples, and the controller keeps every channel near its setpoint, so divergence curves are short and noisy (see R²). {stable}"));
    r.push(Block::List(verdicts));
    let tethers = super::tethers::section(r, settings)?;
    Ok(
        json!({"scenario": "preset paper-flight", "dt": dt, "samples": cmp.log.t.len(), "phases": phases_json, "yaw_sweep": sweep_json, "tether_models": tethers}),
    )
}
