//! `tetherlyap reproduce`: every simulation case of the paper, in parallel, with a report
//! that holds each of the paper's conclusions against our model, with numbers, and its
//! flight tests flown by the cascade PID.

mod basis_free;
mod flight;
mod report;
mod tethers;

use crate::output_path::Staged;
use report::{build_report, f4};
use tetherlyap_paper::paper_claims::{TABLE3, lam1, main_window, phase};

use crate::commands::analyze::{analysis_json, channel_figure};
use crate::plot::{Figure as Fig, Panel, Series, write_figure};
use anyhow::{Context, Result};
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde_json::json;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;
use tetherlyap_model::analysis::{AnalysisSettings, WindowResult, delta_gamma};
use tetherlyap_paper::paper_cases::{CaseResult, Figure, Horizons, paper_cases, run_cases};

/// Arguments of `reproduce`.
#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Output folder.
    #[arg(long, default_value = "reproduce", value_name = "DIR")]
    out: PathBuf,
    /// Short horizons: a smoke test in seconds.
    #[arg(long)]
    quick: bool,
    /// Worker threads (default: all cores); results do not depend on it.
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    /// Print a JSON summary.
    #[arg(long)]
    json: bool,
}

pub(super) fn group(results: &[CaseResult], f: Figure) -> Vec<&CaseResult> {
    results.iter().filter(|r| r.case.figure == f).collect()
}

fn figure_of(dir: &Path, stem: &str, title: &str, results: &[&CaseResult]) -> Result<()> {
    let windows: Vec<WindowResult> = results
        .iter()
        .filter_map(|r| {
            let mut w = main_window(r)?.clone();
            w.name = r.case.short.clone();
            Some(w)
        })
        .collect();
    // A case that did not fly is not drawn: the figure says so.
    let missing: Vec<&str> = results
        .iter()
        .filter(|r| main_window(r).is_none())
        .map(|r| r.case.short.as_str())
        .collect();
    let title = if missing.is_empty() {
        title.to_string()
    } else {
        format!("{title}; not flown: {}", missing.join(", "))
    };
    let refs: Vec<&WindowResult> = windows.iter().collect();
    for ext in ["svg", "png"] {
        channel_figure(&dir.join(format!("{stem}.{ext}")), &title, &refs)?;
    }
    Ok(())
}

fn tension_figure(dir: &Path, results: &[&CaseResult]) -> Result<()> {
    let pts = |f: &dyn Fn(&WindowResult) -> f64| -> Vec<(f64, f64)> {
        results
            .iter()
            .filter_map(|r| Some((r.case.value, f(main_window(r)?))))
            .collect()
    };
    let names = tetherlyap_model::quadrotor::CHANNEL_SYMBOLS;
    // A sweep: each line with a marker on every computed tension (and ±1 s.e. for λ1).
    let marked = |lines: Vec<Series>, errors: Vec<Vec<f64>>| -> Vec<Series> {
        let dots: Vec<Series> = lines
            .iter()
            .enumerate()
            .map(|(k, l)| Series {
                markers: true,
                hollow: false,
                errors: errors.get(k).cloned().unwrap_or_default(),
                color: Some(k),
                label: String::new(),
                points: l.points.clone(),
            })
            .collect();
        lines.into_iter().chain(dots).collect()
    };
    let channels = marked(
        (0..6)
            .map(|k| Series {
                markers: false,
                hollow: false,
                errors: Vec::new(),
                color: None,
                label: format!("γ({})", names[k]),
                points: pts(&|w| w.spectrum.as_ref().unwrap().unsorted[k]),
            })
            .collect(),
        Vec::new(),
    );
    let lam1_se: Vec<f64> = pts(&|w| w.spectrum.as_ref().unwrap().stderr[0])
        .into_iter()
        .map(|(_, e)| e)
        .collect();
    let panels = vec![
        Panel {
            y_label: "channel exponent (1/s)".into(),
            series: channels,
            band: None,
        },
        Panel {
            y_label: "spectrum (1/s)".into(),
            series: marked(
                vec![
                    Series {
                        markers: false,
                        hollow: false,
                        errors: Vec::new(),
                        color: None,
                        label: "λ1 (± 1 s.e.)".into(),
                        points: pts(&lam1),
                    },
                    Series {
                        markers: false,
                        hollow: false,
                        errors: Vec::new(),
                        color: None,
                        label: "λ12".into(),
                        points: pts(&|w| *w.spectrum.as_ref().unwrap().exponents.last().unwrap()),
                    },
                ],
                vec![lam1_se],
            ),
            band: None,
        },
    ];
    let fig = Fig {
        title: "Fig. 12 analogue: hover at 100 m against the cable tension",
        x_label: "cable tension at the drone (N)",
        log_x: false,
        y_from: None,
        categories: Vec::new(),
        panels,
    };
    for ext in ["svg", "png"] {
        write_figure(&dir.join(format!("fig12.{ext}")), &fig)?;
    }
    Ok(())
}

/// Runs `reproduce`.
pub fn run(a: &ReproduceArgs, quiet: bool) -> Result<()> {
    let horizons = if a.quick {
        Horizons::QUICK
    } else {
        Horizons::FULL
    };
    // The outputs are written into a sibling folder and moved into place when complete,
    // so that an interrupted run never leaves old and new files mixed.
    let staged = Staged::check(&a.out, "--out")?;
    let settings = AnalysisSettings {
        tau: 0.1,
        ..Default::default()
    };
    let cases = paper_cases(horizons)?;
    let n = cases.len();
    let threads = a
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |p| p.get()));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("thread pool")?;
    // The cases, then the flight tests as one more step.
    let bar = ProgressBar::new(n as u64 + 1);
    if quiet || a.json || !std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    } else {
        bar.set_style(
            ProgressStyle::with_template(
                "reproduce [{bar:40}] {pos}/{len} (cases, then flight tests), eta {eta}",
            )
            .expect("template")
            .progress_chars("=> "),
        );
    }
    let start = Instant::now();
    let results = pool.install(|| run_cases(cases, settings, &|| bar.inc(1)));
    let compute_s = start.elapsed().as_secs_f64();
    let dir = staged.begin()?;

    // Figures.
    let case1 = &results[0];
    let an1 = case1
        .analysis
        .as_ref()
        .map_err(|e| anyhow::anyhow!("Case 1 failed: {e}"))?;
    let fig11: Vec<&WindowResult> = an1.phases.iter().filter(|w| w.spectrum.is_some()).collect();
    for ext in ["svg", "png"] {
        channel_figure(
            &dir.join(format!("fig11.{ext}")),
            "Fig. 11 analogue: running channel exponents, Case 1",
            &fig11,
        )?;
    }
    // Pictures of Case 1 and of the 6 m/s horizontal wind: the path and the cable's shape.
    let mut pictures = vec![("case1_flight", "Case 1", case1)];
    if let Some(w) = results.iter().find(|r| r.case.id == "wind_horizontal_6") {
        pictures.push(("wind6_flight", "Case 4, horizontal wind 6 m/s", w));
    }
    for (stem, title, r) in pictures {
        if let (Ok(s), Ok(an)) = (&r.case.scenario, &r.analysis) {
            for ext in ["svg", "png"] {
                crate::commands::flight_picture::write_flight_picture(
                    &dir.join(format!("{stem}.{ext}")),
                    title,
                    &s.model,
                    &an.trajectory,
                )?;
            }
        }
    }
    tension_figure(dir, &group(&results, Figure::Tension))?;
    figure_of(
        dir,
        "fig13",
        "Fig. 13 analogue: yawing (Ω2 = Ω4 = 10,800 rpm)",
        &group(&results, Figure::Yaw),
    )?;
    figure_of(
        dir,
        "fig14",
        "Fig. 14 analogue: propeller radius at 10,800 rpm",
        &group(&results, Figure::Radius),
    )?;
    figure_of(
        dir,
        "fig15a",
        "Fig. 15a analogue: horizontal wind",
        &group(&results, Figure::WindHorizontal),
    )?;
    figure_of(
        dir,
        "fig15b",
        "Fig. 15b analogue: vertical wind",
        &group(&results, Figure::WindVertical),
    )?;

    // Table 3 analogue.
    let (takeoff, landing) = (phase(case1, "takeoff"), phase(case1, "landing"));
    let mut t3 = csv::Writer::from_path(dir.join("table3.csv"))?;
    t3.write_record([
        "channel",
        "takeoff",
        "landing",
        "delta_gamma_percent",
        "paper_takeoff",
        "paper_landing",
        "paper_delta_gamma_percent",
        "paper_inputs_delta_gamma_percent",
    ])?;
    let mut t3_rows = Vec::new();
    for (k, row) in TABLE3.iter().enumerate() {
        let (name, pt, pl, pd) = (
            row.channel,
            &row.takeoff,
            &row.landing,
            row.delta_gamma_printed,
        );
        let (ot, ol) = match (
            takeoff.and_then(|w| w.channels()),
            landing.and_then(|w| w.channels()),
        ) {
            (Some(a), Some(b)) => (a[k], b[k]),
            _ => (f64::NAN, f64::NAN),
        };
        let ours = delta_gamma(ot, ol);
        let from_printed = delta_gamma(*pt, *pl);
        t3.write_record([
            name.to_string(),
            ot.to_string(),
            ol.to_string(),
            ours.to_string(),
            pt.to_string(),
            pl.to_string(),
            pd.to_string(),
            from_printed.to_string(),
        ])?;
        t3_rows.push(vec![
            name.to_string(),
            f4(ot),
            f4(ol),
            if ours.is_finite() {
                format!("{ours:.1}")
            } else {
                "— (0/0)".into()
            },
            f4(*pt),
            f4(*pl),
            pd.to_string(),
            format!("{from_printed:.1}"),
        ]);
    }
    t3.flush()?;

    let mut report = build_report(
        &results, &settings, &t3_rows, horizons, a.quick, threads, compute_s,
    );
    let basis_free = basis_free::section(&pool, &results, settings.tau, &mut report);
    let flight_start = Instant::now();
    let flight = pool.install(|| flight::flight_section(dir, &mut report, &settings))?;
    bar.inc(1);
    bar.finish_and_clear();
    let flight_s = flight_start.elapsed().as_secs_f64();
    // Machine-readable results.
    let all: Vec<serde_json::Value> = results
        .iter()
        .map(|r| {
            let mut v = json!({"id": r.case.id, "label": r.case.label, "value": r.case.value, "wall_s": r.wall_s});
            match &r.analysis {
                Ok(an) => v["analysis"] = analysis_json(&r.case.label, an, r.wall_s),
                Err(e) => v["error"] = json!(e.to_string()),
            }
            v
        })
        .collect();
    std::fs::write(
        dir.join("results.json"),
        serde_json::to_string_pretty(&crate::json_out::versioned(
            json!({"quick": a.quick, "horizon_s": horizons.hover, "tau": settings.tau, "cases": all, "flight_test": flight, "basis_free": basis_free}),
        ))?,
    )?;

    std::fs::write(dir.join("report.md"), report.markdown())?;
    std::fs::write(
        dir.join("report.html"),
        report.html(dir, "tetherlyap: the paper reproduced")?,
    )?;
    staged.publish()?;
    let dir = &a.out;
    let wall_s = start.elapsed().as_secs_f64();
    if a.json {
        println!(
            "{}",
            crate::json_out::versioned(
                json!({"out": dir, "cases": n, "threads": threads, "compute_s": compute_s, "flight_s": flight_s, "wall_s": wall_s, "quick": a.quick})
            )
        );
    } else {
        println!(
            "{n} cases on {threads} thread(s) in {compute_s:.2} s, flight tests {flight_s:.2} s (report and figures {:.2} s)",
            wall_s - compute_s - flight_s
        );
        println!(
            "wrote {}/report.md, report.html, table3.csv, results.json, fig11–fig15b, flight_test and the flight pictures (.svg, .png)",
            dir.display()
        );
    }
    Ok(())
}
