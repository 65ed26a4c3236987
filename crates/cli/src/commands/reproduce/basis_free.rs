//! The report's basis-free check: for every case and phase, the channel of the leading
//! covariant Lyapunov subspace beside the channel the paper's Gram–Schmidt channel
//! exponents single out, and where they disagree.

use crate::report::{Block, Report};
use rayon::prelude::*;
use serde_json::{Value, json};
use tetherlyap_model::analysis::channel_names;
use tetherlyap_model::analysis::clv::{ClvSettings, ClvWindow, FlightClv, flight_clv};
use tetherlyap_paper::paper_cases::CaseResult;

/// The case, its flight's CLVs (or why not).
type Outcome<'a> = (&'a CaseResult, Result<FlightClv, String>);

/// `name share%`.
fn with_share(f: &FlightClv, w: &ClvWindow, scaled: bool) -> String {
    let (name, shares) = if scaled {
        (&w.leading_channel_scaled, &w.leading_shares_scaled)
    } else {
        (&w.leading_channel, &w.leading_shares)
    };
    let g = f.groups.iter().position(|x| x == name).unwrap_or(0);
    format!("{name} {:.0}%", 100.0 * shares[g])
}

/// Adds the section to `report`; returns its JSON.
pub fn section(
    pool: &rayon::ThreadPool,
    results: &[CaseResult],
    tau: f64,
    report: &mut Report,
) -> Value {
    let settings = ClvSettings::default();
    // The scenarios' tethers keep warm starts (not `Sync`): each worker takes its own copy.
    let jobs: Vec<_> = results
        .iter()
        .map(|r| match (&r.case.scenario, &r.analysis) {
            (Ok(s), Ok(an)) => Some((s.clone(), an.clone())),
            _ => None,
        })
        .collect();
    let clvs: Vec<Result<FlightClv, String>> = pool.install(|| {
        jobs.into_par_iter()
            .map(|job| match job {
                Some((s, an)) => {
                    flight_clv(&s, &an, tau, &settings, &mut ()).map_err(|e| e.to_string())
                }
                None => Err("not flown".into()),
            })
            .collect()
    });
    let outcomes: Vec<Outcome> = results.iter().zip(clvs).collect();
    let mut rows = Vec::new();
    let mut json_rows = Vec::new();
    let (mut both, mut either, mut total) = (0, 0, 0);
    let mut worst: f64 = 0.0;
    for (r, clv) in &outcomes {
        let Ok(f) = clv else { continue };
        let Ok(an) = &r.analysis else { continue };
        worst = worst.max(f.clv.convergence.worst);
        for (p, w) in an.phases.iter().zip(&f.phases) {
            let (Some(w), Some(ch)) = (w, p.channels()) else {
                continue;
            };
            let (gs, gs_value) = ch
                .iter()
                .take(6)
                .enumerate()
                .max_by(|a, b| a.1.total_cmp(b.1))
                .map(|(i, v)| (channel_names()[i], *v))
                .unwrap_or(("—", f64::NAN));
            let si = w.leading_channel == gs;
            let scaled = w.leading_channel_scaled == gs;
            total += 1;
            both += usize::from(si && scaled);
            either += usize::from(si || scaled);
            let verdict = match (si, scaled) {
                (true, true) => "agree".to_string(),
                (true, false) => "agree (SI only)".into(),
                (false, true) => "agree (scaled only)".into(),
                (false, false) => "**disagree**".into(),
            };
            let lead = w.exponents[w.leading[0] - 1];
            let dim = w.leading.len();
            // "Fig. 12, T = 15 N": the label's figure or case, and the short label.
            let head = r.case.label.split(':').next().unwrap_or(&r.case.label);
            let case = if r.case.short.is_empty() || head == r.case.short {
                head.to_string()
            } else {
                format!("{head}, {}", r.case.short)
            };
            rows.push(vec![
                case,
                p.name.clone(),
                format!("{gs} ({gs_value:.4})"),
                format!(
                    "{lead:.4}{}",
                    if dim > 1 {
                        format!(" (×{dim})")
                    } else {
                        String::new()
                    }
                ),
                format!("{} / {}", with_share(f, w, false), with_share(f, w, true)),
                verdict.clone(),
            ]);
            json_rows.push(json!({
                "case": r.case.id, "phase": p.name, "gram_schmidt_channel": gs,
                "gram_schmidt_exponent": gs_value, "covariant_exponent": lead,
                "leading_vectors": w.leading, "channel_si": w.leading_channel,
                "channel_scaled": w.leading_channel_scaled,
                "shares_si": w.leading_shares, "shares_scaled": w.leading_shares_scaled,
                "groups": f.groups, "start": w.start, "end": w.end,
                "vectors_move_rad": f.clv.convergence.worst, "verdict": verdict,
            }));
        }
    }
    report.push(Block::Heading(
        2,
        "Basis-free check: covariant Lyapunov vectors".into(),
    ));
    report.push(Block::Para(format!(
        "The paper's channel exponents are Gram–Schmidt exponents of the identity frame and depend on the basis (docs/numerics.md). Covariant Lyapunov vectors do not (docs/clv.md): for each case and phase, the leading covariant subspace (the vectors whose covariant exponent over the phase is within 10⁻³ /s or 2 % of the largest) and the channel with the largest share of it — the mean squared components on the channel's coordinate and its rate — beside the channel with the largest Gram–Schmidt (GS) channel exponent; exponents in 1/s, \"×2\" a leading subspace of two vectors. The vectors are computed along each airborne flight with spans of {} s at both ends, so each phase is clipped to the flight from {} s after lift-off to {} s before its end. In **{both} of {total}** phase windows the two agree in both units, in {either} in at least one.",
        settings.span,
        settings.span,
        2.0 * settings.span
    )));
    report.push(Block::Table(
        [
            "case",
            "phase",
            "GS channel (λ)",
            "covariant λ",
            "its channel: SI / scaled",
            "verdict",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    ));
    report.push(Block::Para(format!(
        "How to read it. Shares are in SI units (m, rad, m/s, rad/s): a metre weighs as much as a radian, so translation dominates a vector that tilts the vehicle by a radian while moving it metres; the scaled shares divide each state by its spread over the phase first (a state that does not move keeps its unit: in still air the horizontal states and the attitude stay at zero). The x and y channels of a symmetric vehicle form degenerate pairs: inside such a pair the split between x and y is arbitrary, only their sum is basis-free. With spans of {} s the vectors at the flight's edges move by up to {worst:.2} rad when both spans are doubled: the exponent gaps of these flights are small (a few 0.01 /s), and the ordering of nearly equal exponents inside a phase is not converged; the leading subspace is the robust part.",
        settings.span
    )));
    json!({"span_s": settings.span, "agree_both": both, "agree_either": either, "windows": total, "rows": json_rows})
}
