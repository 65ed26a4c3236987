//! The paper's simulation cases (section 5.2, docs/model.md §10) as scenarios derived from the
//! `paper` preset, and a parallel runner whose results do not depend on the thread count
//! (every case is analysed independently and sequentially inside).

use crate::analysis::{Analysis, AnalysisError, AnalysisSettings, analyze};
use crate::scenario::{
    ConstantTensionFile, PhaseFile, RotorsFile, Scenario, ScenarioError, ScenarioFile, TetherFile,
};
use crate::simulate::SimError;
use crate::tether::TetherError;
use crate::trim::TrimError;
use crate::trim::{equilibrium_altitude, hover_rpm};
use rayon::prelude::*;

/// Which paper figure a case belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Figure {
    /// Fig. 11 and Table 3: Case 1 takeoff, hover, landing.
    TakeoffLanding,
    /// Fig. 12: cable-tension sweep.
    Tension,
    /// Fig. 13: yawing.
    Yaw,
    /// Fig. 14: propeller radius.
    Radius,
    /// Fig. 15a: horizontal wind.
    WindHorizontal,
    /// Fig. 15b: vertical wind.
    WindVertical,
}

/// Why a case of the paper cannot be flown or analysed in our model.
#[derive(Debug, Clone, thiserror::Error)]
pub enum CaseError {
    /// The case's scenario is invalid.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// No hover trim for the case's setting.
    #[error(transparent)]
    Trim(#[from] TrimError),
    /// A propeller radius with no equilibrium altitude at the paper's rotor speed.
    #[error("R = {radius} m: {error}")]
    NoEquilibrium {
        /// Propeller radius (m).
        radius: f64,
        /// Why.
        error: TrimError,
    },
    /// The run that fixes the case's setting (the untrimmed flight of a re-trim) failed.
    #[error(transparent)]
    Simulation(#[from] SimError),
    /// The tether cannot be solved where the case needs it.
    #[error(transparent)]
    Tether(#[from] TetherError),
    /// The wind alone lifts the vehicle: no rotor speed re-trims it.
    #[error("no re-trimmed rotor speed: the wind alone lifts the vehicle")]
    NoRetrim,
    /// The analysis failed.
    #[error(transparent)]
    Analysis(std::sync::Arc<AnalysisError>),
}

/// One case to run.
#[derive(Debug, Clone)]
pub struct Case {
    /// Short identifier (file names).
    pub id: String,
    /// Figure it belongs to.
    pub figure: Figure,
    /// Human label.
    pub label: String,
    /// The swept value (tension N, rpm, radius m, wind m/s), if any.
    pub value: f64,
    /// The scenario, or why the paper's setting cannot be flown in our model.
    pub scenario: Result<Scenario, CaseError>,
}

/// A case with its analysis.
#[derive(Debug)]
pub struct CaseResult {
    /// The case.
    pub case: Case,
    /// Its analysis, or why there is none.
    pub analysis: Result<Analysis, CaseError>,
    /// Wall time of this case (s).
    pub wall_s: f64,
}

/// A change to the paper preset (typed, as a library user makes one).
type Change = fn(&mut ScenarioFile, f64);

/// The paper preset with `change` applied for the swept `value`.
fn paper_with(change: Change, value: f64) -> ScenarioFile {
    let mut f = ScenarioFile::paper();
    change(&mut f, value);
    f
}

/// A hover at `(0, 0, z0)` from rest with the given schedule, analysed over one `phase`
/// from `from` to the end of the run.
fn hover(
    mut f: ScenarioFile,
    rows: &[(f64, [f64; 4])],
    z0: f64,
    duration: f64,
    phase: &str,
    from: f64,
) -> Result<Scenario, ScenarioError> {
    f.rotors = Some(RotorsFile {
        schedule: rows
            .iter()
            .map(|(t, w)| vec![*t, w[0], w[1], w[2], w[3]])
            .collect(),
    });
    f.controller = None;
    f.initial.state = vec![0.0, 0.0, z0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    f.sim.duration = duration;
    f.phase = vec![PhaseFile {
        name: phase.into(),
        start: from,
        end: duration,
    }];
    f.build("preset paper")
}

/// Horizons of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Horizons {
    /// Length of each hover case (s).
    pub hover: f64,
    /// Points of the tension sweep.
    pub tensions: &'static [f64],
}

impl Horizons {
    /// `--quick`: short windows for a smoke test.
    pub const QUICK: Horizons = Horizons {
        hover: 30.0,
        tensions: &[15.0, 50.0, 150.0, 200.0],
    };
    /// The full run.
    pub const FULL: Horizons = Horizons {
        hover: 120.0,
        tensions: &[15.0, 25.0, 50.0, 75.0, 100.0, 125.0, 150.0, 175.0, 200.0],
    };
}

/// The cases of the paper (Case 1 with the tension sweep, Cases 2–4).
pub fn paper_cases(h: Horizons) -> Result<Vec<Case>, ScenarioError> {
    let mut cases = Vec::new();
    let base = ScenarioFile::paper().build("preset paper")?;
    let rpm0 = crate::scenario::preset::HOVER_RPM;
    cases.push(Case {
        id: "case1".into(),
        figure: Figure::TakeoffLanding,
        label: "Case 1: takeoff 0 → 10,800 rpm, hover at 100 m, landing".into(),
        value: 0.0,
        scenario: Ok(base.clone()),
    });
    // Fig. 12: a winch holding a constant tension; the hover re-trimmed for each tension.
    for &t in h.tensions {
        let extra: Change = |f, t| {
            let cable = *f.tether.cable().expect("the paper preset has a cable");
            f.tether = TetherFile::ConstantTension(ConstantTensionFile { cable, tension: t });
            f.vehicle.rpm_max = 40000.0;
        };
        let s = paper_with(extra, t).build("preset paper")?;
        let scenario = hover_rpm(&s.model, 100.0)
            .map_err(CaseError::from)
            .and_then(|p| {
                Ok(hover(
                    paper_with(extra, t),
                    &[(0.0, [p.rpm; 4])],
                    100.0,
                    h.hover,
                    "hover",
                    0.0,
                )?)
            });
        cases.push(Case {
            id: format!("tension_{t}"),
            figure: Figure::Tension,
            label: format!("Fig. 12: constant cable tension {t} N, hover at 100 m (re-trimmed)"),
            value: t,
            scenario,
        });
    }
    // Fig. 13 (Case 2): Ω2 = Ω4 = 10,800 rpm, Ω1 = Ω3 reduced after 2 s of hover.
    for w in [5800.0, 7800.0, 9800.0] {
        let rows = [
            (0.0, [rpm0; 4]),
            (2.0, [rpm0; 4]),
            (3.0, [w, rpm0, w, rpm0]),
        ];
        cases.push(Case {
            id: format!("yaw_{w}"),
            figure: Figure::Yaw,
            label: format!("Case 2: Ω2 = Ω4 = 10,800 rpm, Ω1 = Ω3 = {w} rpm"),
            value: w,
            scenario: hover(ScenarioFile::paper(), &rows, 100.0, h.hover, "yawing", 3.0)
                .map_err(CaseError::from),
        });
    }
    // Fig. 14 (Case 3): propeller radius at 10,800 rpm, other parameters unchanged: each
    // radius hovers at its own open-loop equilibrium altitude, if it has one.
    for r in [0.226, 0.200, 0.165] {
        let extra: Change = |f, r| f.vehicle.rotor_radius = r;
        let s = paper_with(extra, r).build("preset paper")?;
        let scenario = equilibrium_altitude(&s.model, rpm0)
            .map_err(|error| CaseError::NoEquilibrium { radius: r, error })
            .and_then(|p| {
                Ok(hover(
                    paper_with(extra, r),
                    &[(0.0, [rpm0; 4])],
                    p.altitude,
                    h.hover,
                    "hover",
                    0.0,
                )?)
            });
        cases.push(Case {
            id: format!("radius_{r}"),
            figure: Figure::Radius,
            label: format!("Case 3: R = {r} m at 10,800 rpm"),
            value: r,
            scenario,
        });
    }
    // Fig. 15 (Case 4): wind V = 0.2 and 6 m/s on both horizontal axes or vertically, at
    // 10,800 rpm, and 6 m/s with the rotor speed re-trimmed.
    for (fig, dir) in [
        (Figure::WindHorizontal, [1.0, 1.0, 0.0]),
        (Figure::WindVertical, [0.0, 0.0, 1.0]),
    ] {
        for (v, retrim) in [(0.2, false), (6.0, false), (6.0, true)] {
            let mut windy = ScenarioFile::paper();
            windy.wind.steady = [dir[0] * v, dir[1] * v, dir[2] * v];
            let mut scenario = hover(
                windy.clone(),
                &[(0.0, [rpm0; 4])],
                100.0,
                h.hover,
                "hover",
                0.0,
            )
            .map_err(CaseError::from);
            if retrim {
                scenario = scenario.and_then(|s| retrimmed(&s, windy, h.hover));
            }
            let kind = if fig == Figure::WindHorizontal {
                "horizontal"
            } else {
                "vertical"
            };
            cases.push(Case {
                id: format!("wind_{kind}_{v}{}", if retrim { "_retrim" } else { "" }),
                figure: fig,
                label: format!(
                    "Case 4: {kind} wind {v} m/s{}",
                    if retrim {
                        ", rotor speed re-trimmed"
                    } else {
                        ", 10,800 rpm"
                    }
                ),
                value: v,
                scenario,
            });
        }
    }
    Ok(cases)
}

/// The "optimized propeller speed" of Case 4: the rotor speed that cancels the net
/// vertical force where the untrimmed flight ends.
fn retrimmed(s: &Scenario, file: ScenarioFile, duration: f64) -> Result<Scenario, CaseError> {
    let traj = crate::simulate::simulate(&s.model, &s.x0, &s.sim, &mut ()).map_err(|f| f.error)?;
    let (t, x) = (*traj.t.last().unwrap(), traj.states.last().unwrap());
    let margin = s.model.lift_margin(t, x)?;
    let tilt = x[3].cos() * x[4].cos();
    let w = crate::scenario::preset::HOVER_RPM * crate::rotors::RPM_TO_RAD_S;
    let w2 = w * w - margin / (4.0 * s.model.rotors.k_f * tilt);
    if w2 <= 0.0 {
        return Err(CaseError::NoRetrim);
    }
    let rpm = w2.sqrt() / crate::rotors::RPM_TO_RAD_S;
    Ok(hover(
        file,
        &[(0.0, [rpm; 4])],
        100.0,
        duration,
        "hover",
        0.0,
    )?)
}

/// Runs every case on the current rayon pool; the order of the results is that of the
/// cases, and each case's numbers do not depend on the number of threads.
pub fn run_cases(
    cases: Vec<Case>,
    settings: AnalysisSettings,
    progress: &(dyn Fn() + Sync),
) -> Vec<CaseResult> {
    cases
        .into_par_iter()
        .map(|case| {
            let start = std::time::Instant::now();
            let analysis = match &case.scenario {
                Ok(s) => analyze(s, &settings, &mut ())
                    .map_err(|e| CaseError::Analysis(std::sync::Arc::new(e))),
                Err(e) => Err(e.clone()),
            };
            progress();
            CaseResult {
                case,
                analysis,
                wall_s: start.elapsed().as_secs_f64(),
            }
        })
        .collect()
}
