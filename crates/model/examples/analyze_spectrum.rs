//! The paper's Case 1 (takeoff, hover, landing) analysed: the Lyapunov spectrum of each
//! flight phase and the paper's per-channel exponents.
//!
//! `cargo run --release -p tetherlyap-model --example analyze_spectrum`

use tetherlyap_model::analysis::{AnalysisSettings, analyze, channel_names};
use tetherlyap_model::scenario::ScenarioFile;

fn main() -> Result<(), tetherlyap_model::Error> {
    let scenario = ScenarioFile::paper().build("example analyze_spectrum")?;
    // Re-orthonormalise every 0.1 s, as the paper's analysis does.
    let an = analyze(
        &scenario,
        &AnalysisSettings {
            tau: 0.1,
            ..Default::default()
        },
        &mut (),
    )?;
    println!(
        "airborne {:.2}–{:.2} s ({})",
        an.airborne.0,
        an.airborne.1,
        an.airborne_end.as_str()
    );
    for w in std::iter::once(&an.flight).chain(&an.phases) {
        let Some(s) = &w.spectrum else {
            println!("[{}] no spectrum: {}", w.name, w.note);
            continue;
        };
        println!("[{}] {:.2}–{:.2} s", w.name, w.start, w.end);
        let fmt = |v: &[f64]| v.iter().map(|x| format!("{x:8.4}")).collect::<String>();
        println!("  spectrum (1/s) {}", fmt(&s.exponents));
        let channels: Vec<String> = channel_names()
            .iter()
            .zip(&s.unsorted)
            .map(|(k, v)| format!("{k} {v:.4}"))
            .collect();
        println!("  channels       {}", channels.join(", "));
        println!(
            "  sum {:.6} = mean trace of J {:.6}",
            s.sum,
            s.mean_trace.unwrap()
        );
    }
    Ok(())
}
