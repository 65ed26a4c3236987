//! The `reproduce` report: one section per group of cases, the Table 3 analogue and each
//! of the paper's conclusions judged against our numbers.

use super::group;
use crate::commands::analyze::CHANNEL_NOTE;
use crate::report::{Block, Report};
use tetherlyap_model::analysis::AnalysisSettings;
use tetherlyap_paper::paper_cases::{CaseResult, Figure, Horizons};
use tetherlyap_paper::paper_claims::{Verdict, evaluate_claims, main_window};

/// The table cells of a spectrum: the six channel exponents, λ1, the sum and the largest
/// standard error.
fn spectrum_cells(s: &tetherlyap_numerics::Spectrum) -> Vec<String> {
    let mut cells: Vec<String> = s.unsorted[..6].iter().map(|x| f4(*x)).collect();
    cells.push(f4(s.exponents[0]));
    cells.push(f4(s.sum));
    cells.push(format!(
        "{:.1e}",
        s.stderr.iter().copied().fold(0.0, f64::max)
    ));
    cells
}

pub(super) fn f4(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.4}")
    } else {
        "—".into()
    }
}

fn channel_rows(results: &[&CaseResult]) -> Vec<Vec<String>> {
    results
        .iter()
        .map(|r| {
            let mut row = vec![r.case.short.clone()];
            match main_window(r) {
                Some(w) => {
                    let s = w.spectrum.as_ref().unwrap();
                    row.extend(spectrum_cells(s));
                }
                None => {
                    // The reason goes below the table (a sentence would widen it).
                    row.push("not flown*".into());
                    row.extend(std::iter::repeat_n(String::new(), 8));
                }
            }
            row
        })
        .collect()
}

fn channel_header() -> Vec<String> {
    let mut h = vec!["case".to_string()];
    h.extend(
        [
            "γ(x)", "γ(y)", "γ(z)", "γ(φ)", "γ(θ)", "γ(ψ)", "λ1", "Σλ", "max s.e.",
        ]
        .iter()
        .map(|s| s.to_string()),
    );
    h
}

/// A note as a sentence of its own: its first letter a capital.
fn sentence(note: &str) -> String {
    let mut c = note.chars();
    c.next()
        .map(|f| f.to_uppercase().chain(c).collect())
        .unwrap_or_default()
}

/// A verdict in words; an inconclusive one says why.
fn verdict(v: Verdict) -> String {
    match v {
        Verdict::Inconclusive {
            difference,
            yardstick,
        } => format!(
            "**inconclusive** (the difference, {difference:.4} 1/s, is within 2 batch-means standard errors, {yardstick:.4}; the batches of a window started from the identity frame also carry its transient, so this yardstick is conservative)"
        ),
        Verdict::Supported => "**supported**".into(),
        Verdict::NotSupported => "**not supported**".into(),
        Verdict::NotTestable => "**not testable** (fewer than two radii fly)".into(),
    }
}

/// A section of the report for one group of cases: heading, optional text, the table of
/// channel exponents, and its figures.
fn case_section(
    r: &mut Report,
    title: &str,
    text: Option<&str>,
    cases: &[&CaseResult],
    figures: &[(&str, &str)],
) {
    r.push(Block::Heading(2, title.into()));
    if let Some(t) = text {
        r.push(Block::Para(t.into()));
    }
    r.push(Block::Table(channel_header(), channel_rows(cases)));
    let not_flown: Vec<String> = cases
        .iter()
        .filter(|c| main_window(c).is_none())
        .map(|c| {
            let why = match &c.analysis {
                Err(e) => e.to_string(),
                Ok(_) => "no airborne window".into(),
            };
            // The reason often names the case already.
            match why.strip_prefix(&format!("{}: ", c.case.short)) {
                Some(rest) => format!("{}: {rest}", c.case.short),
                None => format!("{}: {why}", c.case.short),
            }
        })
        .collect();
    if !not_flown.is_empty() {
        r.push(Block::Para(format!(
            "\\* Not flown — {}.",
            not_flown.join("; ")
        )));
    }
    for (stem, caption) in figures {
        r.push(Block::Figure(stem.to_string(), caption.to_string()));
    }
}

/// How the cases were computed, read from their scenarios and the analysis settings:
/// which exponents, which tangents, which integrators at which steps, the QR interval.
fn method(results: &[CaseResult], settings: &AnalysisSettings) -> String {
    let mut steppers: Vec<String> = Vec::new();
    let mut tangents: Vec<&str> = Vec::new();
    for s in results.iter().filter_map(|r| r.case.scenario.as_ref().ok()) {
        let step = format!("{} at dt = {} s", s.sim.integrator.label(), s.sim.dt);
        if !steppers.contains(&step) {
            steppers.push(step);
        }
        let n = tetherlyap_numerics::Flow::dim(&s.model);
        let mode = settings
            .tangents
            .resolve(settings.exponents.unwrap_or(n), n);
        let how = if mode.tracks_trace() {
            "the tangent frame moved by the exact AD Jacobian"
        } else {
            "the tangent frame moved by directional AD derivatives (no Jacobian formed)"
        };
        if !tangents.contains(&how) {
            tangents.push(how);
        }
    }
    let exponents = match settings.exponents {
        None => "the full spectrum (every exponent, one per state)".to_string(),
        Some(k) => format!("the {k} largest exponents"),
    };
    format!(
        "{exponents} with {}, {}, QR every {} s",
        tangents.join(" or "),
        steppers.join(" or "),
        settings.tau
    )
}

#[allow(clippy::too_many_arguments)]
pub(super) fn build_report(
    results: &[CaseResult],
    settings: &AnalysisSettings,
    t3: &[Vec<String>],
    h: Horizons,
    quick: bool,
    threads: usize,
    compute_s: f64,
) -> Report {
    let mut r = Report::default();
    let case1 = &results[0];
    r.push(Block::Heading(1, "tetherlyap: the paper reproduced".into()));
    let paper = tetherlyap_paper::paper_claims::PAPER;
    let command: Vec<String> = std::env::args()
        .skip(1)
        .map(|a| if a.contains(' ') { format!("'{a}'") } else { a })
        .collect();
    r.push(Block::Para(format!(
        "Reproduces *{}* ({}; corresponding author {}; the text we hold prints no venue or year). Made by tetherlyap {} with `tetherlyap {}`.",
        paper.title,
        paper.kind,
        paper.corresponding_author,
        env!("CARGO_PKG_VERSION"),
        command.join(" ")
    )));
    r.push(Block::Para(format!(
        "Every simulation case of the paper (section 5.2; docs/model.md §10) run on the corrected model of docs/model.md with the `paper` preset (parameters marked paper / assumed / derived: `tetherlyap preset paper`). Run: {} horizons ({} s per hover case; Case 1 is its 140 s flight), {}, {} cases on {threads} thread(s) in {compute_s:.1} s.",
        if quick { "quick (smoke-test)" } else { "full" },
        h.hover,
        method(results, settings),
        results.len()
    )));
    r.push(Block::Para(format!(
        "How to read the numbers: every exponent here is a finite-time exponent of one window, computed from the identity tangent frame with no transient, so that the paper's per-channel numbers can be formed. {}. Convergence: the table columns 'max s.e.' give the largest batch-means standard error of the window; a finite window of length T also carries a bias of order k ln(T)/T wherever the linearisation has Jordan chains (positions and attitude of an open-loop vehicle grow polynomially, not exponentially), which is what most positive numbers below are.",
        sentence(CHANNEL_NOTE)
    )));

    r.push(Block::Heading(
        2,
        "Case 1: takeoff, hover, landing (Fig. 11, Table 3)".into(),
    ));
    if let Ok(an) = &case1.analysis {
        r.push(Block::Para(format!("Lift-off at {:.2} s, {} at {:.2} s; the phases are clipped to that interval (ground contact is non-smooth).", an.airborne.0, an.airborne_end.as_str(), an.airborne.1)));
        let rows = an
            .phases
            .iter()
            .filter_map(|w| {
                let s = w.spectrum.as_ref()?;
                let mut row = vec![format!("{} ({:.1}–{:.1} s)", w.name, w.start, w.end)];
                row.extend(spectrum_cells(s));
                Some(row)
            })
            .collect();
        r.push(Block::Table(channel_header(), rows));
    }
    // Straight up and down: from above there is nothing to draw (no top view is written).
    let still = case1
        .analysis
        .as_ref()
        .is_ok_and(|an| an.trajectory.states.iter().all(|x| x[0].hypot(x[1]) < 1e-3));
    r.push(Block::Figure(
        "case1_flight_side".into(),
        format!(
            "Case 1 from the side: the vehicle's path and the cable at six instants (the paper's catenary, vertex at the winch){}",
            if still {
                "; no view from above: the flight has no horizontal motion"
            } else {
                ""
            }
        ),
    ));
    r.push(Block::Figure(
        "fig11".into(),
        "Fig. 11 analogue: running channel exponents of the takeoff, hover and landing windows"
            .into(),
    ));
    r.push(Block::Para("Table 3 analogue (`table3.csv`): our channel exponents for takeoff and landing with Δγ (eq. 30), beside the paper's printed exponents, its printed Δγ and the Δγ its printed exponents give.".into()));
    r.push(Block::Table(
        [
            "channel",
            "takeoff",
            "landing",
            "Δγ %",
            "paper takeoff",
            "paper landing",
            "paper Δγ %",
            "Δγ % of paper's inputs",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
        t3.to_vec(),
    ));
    r.push(Block::Para("The paper's y, φ, θ, ψ percentages follow from its printed exponents within their rounding; its x (100.35 %) and z (17.38 %) do not (104 % and 46 %). Our x, y and ψ channels are exactly 0 in this flight: directly above the winch the paper's catenary has no horizontal stiffness (docs/model.md §4) and nothing excites yaw, so those directions are pure integrators, and Δγ is 0/0 there.".into()));

    let tension = group(results, Figure::Tension);
    case_section(
        &mut r,
        "Cable tension (Fig. 12)",
        Some(
            "A constant-tension winch, the hover at 100 m above the winch re-trimmed for each tension (the paper sweeps 'cable tension' without saying how the flight was held; an open-loop hover needs the thrust to carry the tension).",
        ),
        &tension,
        &[(
            "fig12",
            "Fig. 12 analogue: channel exponents and the extreme exponents against the tension",
        )],
    );
    let yaw = group(results, Figure::Yaw);
    case_section(
        &mut r,
        "Yawing (Case 2, Fig. 13)",
        None,
        &yaw,
        &[(
            "fig13",
            "Fig. 13 analogue: running channel exponents while yawing",
        )],
    );
    let radius = group(results, Figure::Radius);
    case_section(
        &mut r,
        "Propeller radius (Case 3, Fig. 14)",
        Some(
            "At 10,800 rpm with C_T and the rest unchanged, thrust scales with R⁴: each radius hovers at its own open-loop equilibrium altitude, if it has one.",
        ),
        &radius,
        &[(
            "fig14",
            "Fig. 14 analogue: running channel exponents for the propeller radii",
        )],
    );
    let wh = group(results, Figure::WindHorizontal);
    let wv = group(results, Figure::WindVertical);
    let mut both = wh.clone();
    both.extend(wv.iter().copied());
    case_section(
        &mut r,
        "Wind (Case 4, Fig. 15)",
        Some(
            "Steady wind W = diag(k) V with k = 1 (eq. 31 extended to the vertical), V = 0.2 and 6 m/s on x and y (horizontal) or on z (vertical); 'optimized propeller speed' is our re-trim: the rotor speed that cancels the net vertical force where the untrimmed 6 m/s flight ends.",
        ),
        &both,
        &[
            ("fig15a", "Fig. 15a analogue: horizontal wind"),
            ("fig15b", "Fig. 15b analogue: vertical wind"),
            (
                "wind6_flight_side",
                "6 m/s of horizontal wind from the side: the drift and the cable's shape",
            ),
            (
                "wind6_flight_top",
                "The same from above: the drift downwind of the winch",
            ),
        ],
    );

    // The conclusions, one by one.
    r.push(Block::Heading(
        2,
        "The paper's conclusions against our model".into(),
    ));
    let mut items = Vec::new();
    let claims = evaluate_claims(results);
    match &claims.landing_vs_takeoff {
        Some(c) => items.push(format!(
            "(1) Landing more stable than takeoff: {}. Largest finite-time exponent λ1 = {} (takeoff, {:.0} s window) vs {} (landing, {:.0} s window). In our model both come from the polynomially growing attitude–position chains of the open-loop vehicle (bias ~ k ln(T)/T, larger for the shorter landing window), not from the cable length; the sum of the spectrum, which is exact (= mean trace of J), is {} vs {}.",
            verdict(c.verdict), f4(c.lam1.0), c.window_s.0, f4(c.lam1.1), c.window_s.1,
            f4(c.sum.0), f4(c.sum.1)
        )),
        None => items
            .push("(1) Landing vs takeoff: not evaluated (a phase has no airborne window).".into()),
    }
    if let Some(c) = &claims.yaw {
        let (a, b, d) = (c.cases[0], c.cases[1], c.cases[2]);
        items.push(format!(
            "(2) The larger the yaw angle, the more stable: {}. λ1 = {} / {} / {} for Ω1 = Ω3 = 5,800 / 7,800 / 9,800 rpm, whose final yaw angles are {:.0} / {:.0} / {:.0} rad.",
            verdict(c.verdict), f4(a.1), f4(b.1), f4(d.1), a.2, b.2, d.2
        ));
    }
    let rl: Vec<String> = claims
        .radius
        .cases
        .iter()
        .map(|(r, v)| match v {
            Ok(l) => format!("R = {r} m: λ1 = {}", f4(*l)),
            Err(why) => format!(
                "R = {r} m: cannot fly ({})",
                why.as_ref().map(|e| e.to_string()).unwrap_or_default()
            ),
        })
        .collect();
    items.push(format!(
        "(3) High stability depends on a large propeller radius: {} among the radii our model can fly ({}). With C_T unchanged the thrust falls like R⁴, so the smaller propellers hover much lower or not at all — the paper's comparison at equal rotor speed is not a like-for-like hover.",
        verdict(claims.radius.verdict),
        rl.join("; ")
    ));
    match &claims.wind {
        Some(c) => items.push(format!(
            "(4) Horizontal stability more affected by gusts than vertical: {}. Going from 0.2 to 6 m/s changes λ1 by {:+.4} ± {:.4} 1/s for horizontal wind and by {:+.4} ± {:.4} 1/s for vertical wind.",
            verdict(c.verdict), c.horizontal.0, c.horizontal.1, c.vertical.0, c.vertical.1
        )),
        None => items.push("(4) Wind: not evaluated (a wind case failed).".into()),
    }
    items.push("(5) Plausibility of the prototype's parameters: **cannot be tested here**. The paper's Table 2 (intrinsic parameters) is empty in the published text, so mass, arm, C_M, cable and drag are assumptions of ours (marked in the preset), and C_T is derived from the very hover it is supposed to confirm; Table 1's inertias imply different masses per row through eq. 29 (about 1.6, 1.8 and 4.4 kg, docs/model.md §10).".into());
    r.push(Block::List(items));

    r.push(Block::Heading(
        2,
        "Where our model differs from the paper, and why".into(),
    ));
    r.push(Block::List(vec![
        "Frames: eq. 24 adds earth-frame thrust components to body-frame accelerations and divides the rotational rows by the wrong inertias; we integrate Newton–Euler in the body frame (docs/model.md §2). Signs and magnitudes of channel exponents therefore need not match the paper's.".into(),
        "Channel exponents are Gram–Schmidt exponents from the identity frame, labelled by state: basis-dependent finite-time quantities (the paper's Remark 4). The proper, basis-free result is the sorted spectrum, whose sum equals the mean trace of J to rounding in every window here.".into(),
        "Missing parameters: Table 2 is empty; our assumed values (preset) shift every number, which is why the report compares trends and signs, not digits.".into(),
        "Open loop: the paper's simulations run fixed rotor schedules; an open-loop quadrotor has no attitude restoring moment, so most positive finite-time exponents here are polynomial growth measured over a finite window, shrinking like ln(T)/T as the window grows.".into(),
    ]));
    r
}
