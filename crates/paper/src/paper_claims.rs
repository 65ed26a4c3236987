//! The paper's printed results and its five conclusions, judged against our model: the
//! numbers of Table 3, and for each conclusion a verdict (supported, not supported,
//! inconclusive within the statistics, not testable) with the numbers it rests on. The
//! CLI's report only renders these.

use crate::paper_cases::{CaseError, CaseResult, Figure};
use tetherlyap_model::analysis::WindowResult;

/// The paper reproduced, as its text prints it: the title and the corresponding author
/// (the text we hold, `../shared/paper/`, prints no venue, year or co-authors).
pub const PAPER: Citation = Citation {
    title: "Quantitative Stability Analysis of an Unmanned Tethered Quadrotor",
    corresponding_author: "Li Ding",
    kind: "original paper",
};

/// A paper's citation, as far as its text prints it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Citation {
    /// Title.
    pub title: &'static str,
    /// The corresponding author.
    pub corresponding_author: &'static str,
    /// What the paper calls itself ("original paper").
    pub kind: &'static str,
}

/// One row of the paper's Table 3: a channel's exponents in takeoff and landing (1/s)
/// and the printed Δγ (%), kept as printed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Table3Row {
    /// Channel name (`x` … `psi`).
    pub channel: &'static str,
    /// Takeoff exponent (1/s).
    pub takeoff: f64,
    /// Landing exponent (1/s).
    pub landing: f64,
    /// Δγ (%) as printed.
    pub delta_gamma_printed: &'static str,
}

/// Table 3 of the paper.
pub const TABLE3: [Table3Row; 6] = [
    row("x", 0.0481, -0.001, "100.35"),
    row("y", -0.0084, -0.0170, "33.95"),
    row("z", -0.0164, -0.0447, "17.38"),
    row("phi", 0.0362, 0.0239, "20.54"),
    row("theta", 0.0118, -0.0166, "597.29"),
    row("psi", -0.0002, -0.0147, "97.27"),
];

const fn row(
    channel: &'static str,
    takeoff: f64,
    landing: f64,
    printed: &'static str,
) -> Table3Row {
    Table3Row {
        channel,
        takeoff,
        landing,
        delta_gamma_printed: printed,
    }
}

/// The verdict on one conclusion.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case", tag = "verdict")]
pub enum Verdict {
    /// Our numbers show the claimed ordering, beyond the statistics.
    Supported,
    /// Our numbers show the opposite ordering, beyond the statistics.
    NotSupported,
    /// The difference lies within twice its standard error.
    Inconclusive {
        /// |difference| (1/s).
        difference: f64,
        /// Twice the standard error of the difference (1/s).
        yardstick: f64,
    },
    /// The model cannot test it (too few cases fly, or parameters are missing).
    NotTestable,
}

/// The verdict on "`ok` holds", from a difference and its standard error (both 1/s): a
/// difference under twice its standard error supports nothing.
pub fn judge(ok: bool, difference: f64, stderr: f64) -> Verdict {
    if difference.abs() < 2.0 * stderr {
        Verdict::Inconclusive {
            difference: difference.abs(),
            yardstick: 2.0 * stderr,
        }
    } else if ok {
        Verdict::Supported
    } else {
        Verdict::NotSupported
    }
}

/// The phase `name` of a case's analysis.
pub fn phase<'a>(r: &'a CaseResult, name: &str) -> Option<&'a WindowResult> {
    r.analysis
        .as_ref()
        .ok()?
        .phases
        .iter()
        .find(|p| p.name == name)
}

/// The window a hover-type case is judged on (its only phase), if it has a spectrum.
pub fn main_window(r: &CaseResult) -> Option<&WindowResult> {
    r.analysis
        .as_ref()
        .ok()?
        .phases
        .first()
        .filter(|w| w.spectrum.is_some())
}

/// The largest exponent of a window (1/s; NaN without a spectrum).
pub fn lam1(w: &WindowResult) -> f64 {
    w.spectrum.as_ref().map_or(f64::NAN, |s| s.exponents[0])
}

/// The batch-means standard error of λ1 (1/s; NaN without a spectrum).
pub fn se1(w: &WindowResult) -> f64 {
    w.spectrum.as_ref().map_or(f64::NAN, |s| s.stderr[0])
}

/// (1) Landing is more stable than takeoff.
#[derive(Debug, Clone, PartialEq)]
pub struct LandingVsTakeoff {
    /// The verdict.
    pub verdict: Verdict,
    /// λ1 of takeoff and landing (1/s).
    pub lam1: (f64, f64),
    /// Lengths of the takeoff and landing windows (s).
    pub window_s: (f64, f64),
    /// Sums of the two spectra (1/s).
    pub sum: (f64, f64),
}

/// (2) The larger the yaw angle, the more stable.
#[derive(Debug, Clone, PartialEq)]
pub struct YawClaim {
    /// The verdict.
    pub verdict: Verdict,
    /// Per case: Ω1 = Ω3 (rpm), λ1 (1/s), final yaw angle (rad).
    pub cases: Vec<(f64, f64, f64)>,
}

/// (3) High stability depends on a large propeller radius.
#[derive(Debug, Clone)]
pub struct RadiusClaim {
    /// The verdict ([`Verdict::NotTestable`] when fewer than two radii fly).
    pub verdict: Verdict,
    /// Per radius (m, largest first): λ1 (1/s), or why it cannot fly (`None`: it flew,
    /// but has no airborne window to measure).
    pub cases: Vec<(f64, Result<f64, Option<CaseError>>)>,
}

/// (4) Horizontal stability is more affected by wind than vertical.
#[derive(Debug, Clone, PartialEq)]
pub struct WindClaim {
    /// The verdict.
    pub verdict: Verdict,
    /// Change of λ1 from calm to strong horizontal wind, and its standard error (1/s).
    pub horizontal: (f64, f64),
    /// The same for vertical wind (1/s).
    pub vertical: (f64, f64),
}

/// The paper's conclusions (1)–(4) judged on the case results (conclusion (5), the
/// prototype's parameters, cannot be tested: Table 2 is empty in the published text).
#[derive(Debug, Clone)]
pub struct Claims {
    /// (1), if both phases of Case 1 have a spectrum.
    pub landing_vs_takeoff: Option<LandingVsTakeoff>,
    /// (2), if all three yaw cases have a spectrum.
    pub yaw: Option<YawClaim>,
    /// (3).
    pub radius: RadiusClaim,
    /// (4), if the calm and strong cases of both wind groups have a spectrum.
    pub wind: Option<WindClaim>,
}

/// Judges conclusions (1)–(4) on `results` (Case 1 first, then the figure groups).
pub fn evaluate_claims(results: &[CaseResult]) -> Claims {
    let group =
        |f: Figure| -> Vec<&CaseResult> { results.iter().filter(|r| r.case.figure == f).collect() };
    let landing_vs_takeoff = results.first().and_then(|case1| {
        let (t, l) = (phase(case1, "takeoff")?, phase(case1, "landing")?);
        let (st, sl) = (t.spectrum.as_ref()?, l.spectrum.as_ref()?);
        let (lt, ll) = (lam1(t), lam1(l));
        Some(LandingVsTakeoff {
            verdict: judge(ll < lt, ll - lt, se1(t).hypot(se1(l))),
            lam1: (lt, ll),
            window_s: (t.end - t.start, l.end - l.start),
            sum: (st.sum, sl.sum),
        })
    });
    let yl: Vec<(f64, f64, f64, f64)> = group(Figure::Yaw)
        .iter()
        .filter_map(|r| {
            let w = main_window(r)?;
            let psi = r.analysis.as_ref().ok()?.trajectory.states.last()?[5];
            Some((r.case.value, lam1(w), psi, se1(w)))
        })
        .collect();
    let yaw = (yl.len() == 3).then(|| {
        // Lower Ω1 = Ω3 means a larger yaw moment and a larger yaw angle.
        let larger_yaw_more_stable = yl[0].1 < yl[1].1 && yl[1].1 < yl[2].1;
        YawClaim {
            verdict: judge(
                larger_yaw_more_stable,
                yl[2].1 - yl[0].1,
                yl[0].3.hypot(yl[2].3),
            ),
            cases: yl.iter().map(|c| (c.0, c.1, c.2)).collect(),
        }
    });
    let radius_cases = group(Figure::Radius);
    let flown: Vec<(f64, f64, f64)> = radius_cases
        .iter()
        .filter_map(|r| {
            let w = main_window(r)?;
            Some((r.case.value, lam1(w), se1(w)))
        })
        .collect();
    // The radii are listed large to small.
    let big_more_stable = flown.windows(2).all(|w| w[0].1 <= w[1].1);
    let radius = RadiusClaim {
        verdict: if flown.len() >= 2 {
            let (a, b) = (flown[0], flown[flown.len() - 1]);
            judge(big_more_stable, a.1 - b.1, a.2.hypot(b.2))
        } else {
            Verdict::NotTestable
        },
        cases: radius_cases
            .iter()
            .map(|r| {
                let v = match main_window(r) {
                    Some(w) => Ok(lam1(w)),
                    None => Err(r.analysis.as_ref().err().cloned()),
                };
                (r.case.value, v)
            })
            .collect(),
    };
    let change = |g: &[&CaseResult]| -> Option<(f64, f64)> {
        let (calm, strong) = (main_window(g.first()?)?, main_window(g.get(1)?)?);
        Some((lam1(strong) - lam1(calm), se1(strong).hypot(se1(calm))))
    };
    let wind = match (
        change(&group(Figure::WindHorizontal)),
        change(&group(Figure::WindVertical)),
    ) {
        (Some((dh, sh)), Some((dv, sv))) => Some(WindClaim {
            verdict: judge(dh.abs() > dv.abs(), dh.abs() - dv.abs(), sh.hypot(sv)),
            horizontal: (dh, sh),
            vertical: (dv, sv),
        }),
        _ => None,
    };
    Claims {
        landing_vs_takeoff,
        yaw,
        radius,
        wind,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tetherlyap_model::analysis::delta_gamma;

    #[test]
    fn verdicts_weigh_the_difference_against_its_standard_error() {
        // Clearly ordered as claimed, clearly the other way, and within the noise.
        assert_eq!(judge(true, 0.05, 0.01), Verdict::Supported);
        assert_eq!(judge(false, -0.05, 0.01), Verdict::NotSupported);
        assert_eq!(
            judge(true, -0.015, 0.01),
            Verdict::Inconclusive {
                difference: 0.015,
                yardstick: 0.02
            }
        );
        // Exactly at two standard errors the difference counts.
        assert_eq!(judge(false, 0.02, 0.01), Verdict::NotSupported);
        // An unknown standard error (NaN) never makes a result inconclusive by itself.
        assert_eq!(judge(true, 0.001, f64::NAN), Verdict::Supported);
    }

    #[test]
    fn thetas_printed_delta_gamma_is_not_what_its_exponents_give() {
        // (The table itself is checked against the paper's text in tests/paper_table.rs.)
        // Eq. 30 on θ's printed exponents by hand: (0.0118 + 0.0166) / |0.0118 − 0.0166|
        // = 0.0284 / 0.0048 = 591.67 %; the printed 597.29 % is not what they give.
        let dg = delta_gamma(TABLE3[4].takeoff, TABLE3[4].landing);
        assert!((dg - 591.67).abs() < 0.01, "{dg}");
    }

    #[test]
    fn claims_on_no_results_are_not_evaluated() {
        let c = evaluate_claims(&[]);
        assert!(c.landing_vs_takeoff.is_none() && c.yaw.is_none() && c.wind.is_none());
        assert_eq!(c.radius.verdict, Verdict::NotTestable);
        assert!(c.radius.cases.is_empty());
    }

    #[test]
    fn delta_gamma_reproduces_table_3() {
        // Table 3's printed exponents (takeoff, landing) and percentages; docs/numerics.md has
        // the values they give: the paper's inputs were rounded for print.
        let table = &TABLE3;
        let rows = [(1, 33.9), (3, 20.5), (4, 591.7), (5, 97.3)];
        for (k, want) in rows {
            let (name, takeoff, landing) = (table[k].channel, table[k].takeoff, table[k].landing);
            let got = delta_gamma(takeoff, landing);
            assert!(
                (got - want).abs() < 0.05 + 0.001 * want,
                "{name}: {got} vs {want}"
            );
        }
        // The check value.
        assert!((delta_gamma(0.0118, -0.0166) - 591.67).abs() < 0.01);
    }

    /// Range of Δγ over inputs within their printed rounding (half a unit of the last
    /// printed digit): Δγ is monotone in each input away from γ_i = −γ_j, so the corners
    /// bound it.
    fn range(gi: f64, ui: f64, gj: f64, uj: f64) -> (f64, f64) {
        let mut v = Vec::new();
        for a in [gi - ui, gi + ui] {
            for b in [gj - uj, gj + uj] {
                v.push(delta_gamma(a, b));
            }
        }
        (
            v.iter().copied().fold(f64::MAX, f64::min),
            v.iter().copied().fold(f64::MIN, f64::max),
        )
    }

    #[test]
    fn table_3_percentages_against_the_rounding_of_its_exponents() {
        // y, φ, θ, ψ: the printed percentage lies within what the rounded inputs allow.
        for k in [1, 3, 4, 5] {
            let row = &TABLE3[k];
            let (gi, gj) = (row.takeoff, row.landing);
            let printed: f64 = row.delta_gamma_printed.parse().unwrap();
            let (lo, hi) = range(gi, 5e-5, gj, 5e-5);
            assert!(
                lo <= printed && printed <= hi,
                "{gi} {gj}: {printed} not in [{lo}, {hi}]"
            );
        }
        // x and z: the printed 100.35 % and 17.38 % (or 47.38 %, the extraction garbles the
        // arrow) are not reachable from the printed exponents — a discrepancy of the
        // paper's Table 3, reported as such.
        let t = &TABLE3;
        let (lo, hi) = range(t[0].takeoff, 5e-5, t[0].landing, 5e-4);
        assert!(!(lo..=hi).contains(&100.35), "x: [{lo}, {hi}]");
        let (lo, hi) = range(t[2].takeoff, 5e-5, t[2].landing, 5e-5);
        assert!(
            !(lo..=hi).contains(&17.38) && !(lo..=hi).contains(&47.38),
            "z: [{lo}, {hi}]"
        );
    }
}
