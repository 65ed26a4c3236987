//! The paper's simulation cases (section 5.2, docs/model.md §10) as scenarios derived from the
//! `paper` preset, and a parallel runner whose results do not depend on the thread count
//! (every case is analysed independently and sequentially inside).

use rayon::prelude::*;
use tetherlyap_model::analysis::{Analysis, AnalysisError, AnalysisSettings, analyze};
use tetherlyap_model::scenario::{Scenario, ScenarioError, ScenarioFile};
use tetherlyap_model::simulate::SimError;
use tetherlyap_model::tether::TetherError;
use tetherlyap_model::trim::TrimError;
use tetherlyap_sweep::{PointError, ScenarioCompute, Sweep, SweepError};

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
    /// The label in a table or legend beside its group (`T = 15 N`, `R = 0.226 m`).
    pub short: String,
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
    f.sim.duration = duration;
    tetherlyap_model::scenario::hover::open_loop_hover(f, rows, z0, phase, from, "preset paper")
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
    let rpm0 = tetherlyap_model::scenario::preset::HOVER_RPM;
    cases.push(Case {
        id: "case1".into(),
        figure: Figure::TakeoffLanding,
        label: "Case 1: takeoff 0 → 10,800 rpm, hover at 100 m, landing".into(),
        short: "Case 1".into(),
        value: 0.0,
        scenario: Ok(base.clone()),
    });
    // Fig. 12: a winch holding a constant tension; the hover re-trimmed for each tension.
    // A sweep like any other (`sweep::evaluate`'s scenarios), so that there is one way.
    let values = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:?}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let (tensions, compute) = paper_sweep(&format!(
        r#"set = {{ "tether.model" = "constant-tension", "vehicle.rpm_max" = 40000.0, "sim.duration" = {:?}, "analyze.hover_altitude" = 100.0 }}
[[axis]]
key = "tether.tension"
values = [{}]"#,
        h.hover,
        values(h.tensions)
    ))?;
    for (i, &t) in h.tensions.iter().enumerate() {
        let scenario = point(&tensions, &compute, i).map_err(|e| case_error(e, CaseError::Trim));
        cases.push(Case {
            id: format!("tension_{t}"),
            figure: Figure::Tension,
            label: format!("Fig. 12: constant cable tension {t} N, hover at 100 m (re-trimmed)"),
            short: format!("T = {t} N"),
            value: t,
            scenario,
        });
    }
    // Fig. 13 (Case 2): Ω2 = Ω4 = 10,800 rpm, Ω1 = Ω3 reduced after 2 s of hover: a sweep
    // over the schedule's last row.
    let slow = [5800.0, 7800.0, 9800.0];
    let rows: Vec<String> = slow
        .iter()
        .map(|w| format!("[3.0, {w:?}, {rpm0:?}, {w:?}, {rpm0:?}]"))
        .collect();
    let (sweep, compute) = paper_sweep(&format!(
        r#"{}, "rotors.schedule" = [[0.0, {r}, {r}, {r}, {r}], [2.0, {r}, {r}, {r}, {r}], [3.0, {r}, {r}, {r}, {r}]], "phase" = [{{ name = "yawing", start = 3.0, end = {:?} }}] }}
[[axis]]
key = "rotors.schedule[2]"
values = [{}]"#,
        hover_set(h.hover),
        h.hover,
        rows.join(", "),
        r = format!("{rpm0:?}"),
    ))?;
    for (i, &w) in slow.iter().enumerate() {
        cases.push(Case {
            id: format!("yaw_{w}"),
            figure: Figure::Yaw,
            label: format!("Case 2: Ω2 = Ω4 = 10,800 rpm, Ω1 = Ω3 = {w} rpm"),
            short: format!("Ω1 = Ω3 = {w} rpm"),
            value: w,
            scenario: point(&sweep, &compute, i).map_err(|e| case_error(e, CaseError::Trim)),
        });
    }
    // Fig. 14 (Case 3): propeller radius at 10,800 rpm, other parameters unchanged: each
    // radius hovers at its own open-loop equilibrium altitude, if it has one.
    let radii = [0.226, 0.200, 0.165];
    let (sweep, compute) = paper_sweep(&format!(
        r#"set = {{ "sim.duration" = {:?}, "analyze.hover_rpm" = {rpm0:?} }}
[[axis]]
key = "vehicle.rotor_radius"
values = [{}]"#,
        h.hover,
        values(&radii)
    ))?;
    for (i, &r) in radii.iter().enumerate() {
        let scenario = point(&sweep, &compute, i)
            .map_err(|e| case_error(e, |error| CaseError::NoEquilibrium { radius: r, error }));
        cases.push(Case {
            id: format!("radius_{r}"),
            figure: Figure::Radius,
            label: format!("Case 3: R = {r} m at 10,800 rpm"),
            short: format!("R = {r} m"),
            value: r,
            scenario,
        });
    }
    // Fig. 15 (Case 4): wind V = 0.2 and 6 m/s on both horizontal axes or vertically, at
    // 10,800 rpm (a sweep over the wind), and 6 m/s with the rotor speed re-trimmed from
    // where the untrimmed flight ends.
    for (fig, dir) in [
        (Figure::WindHorizontal, [1.0, 1.0, 0.0]),
        (Figure::WindVertical, [0.0, 0.0, 1.0]),
    ] {
        let speeds = [0.2, 6.0];
        let winds: Vec<String> = speeds
            .iter()
            .map(|v| format!("[{:?}, {:?}, {:?}]", dir[0] * v, dir[1] * v, dir[2] * v))
            .collect();
        let (sweep, compute) = paper_sweep(&format!(
            r#"{}, "rotors.schedule" = [[0.0, {r}, {r}, {r}, {r}]], "phase" = [{{ name = "hover", start = 0.0, end = {:?} }}] }}
[[axis]]
key = "wind.steady"
values = [{}]"#,
            hover_set(h.hover),
            h.hover,
            winds.join(", "),
            r = format!("{rpm0:?}"),
        ))?;
        for (i, v, retrim) in [(0, 0.2, false), (1, 6.0, false), (1, 6.0, true)] {
            let mut scenario =
                point(&sweep, &compute, i).map_err(|e| case_error(e, CaseError::Trim));
            if retrim {
                let mut windy = ScenarioFile::paper();
                windy.wind.steady = [dir[0] * v, dir[1] * v, dir[2] * v];
                scenario = scenario.and_then(|s| retrimmed(&s, windy, h.hover));
            }
            let kind = if fig == Figure::WindHorizontal {
                "horizontal"
            } else {
                "vertical"
            };
            // The re-trimmed case says its rotor speed.
            let speed = match (&scenario, retrim) {
                (Ok(s), true) => match s.model.schedule.rows().first() {
                    Some((_, rpm)) => format!("re-trimmed to {:.1} rpm", rpm[0]),
                    None => "re-trimmed".into(),
                },
                (Err(_), true) => "re-trimmed (no trim)".into(),
                (_, false) => "10,800 rpm".into(),
            };
            cases.push(Case {
                id: format!("wind_{kind}_{v}{}", if retrim { "_retrim" } else { "" }),
                figure: fig,
                label: format!("Case 4: {kind} wind {v} m/s, {speed}"),
                short: format!("{kind} {v} m/s, {speed}"),
                value: v,
                scenario,
            });
        }
    }
    Ok(cases)
}

/// A sweep of the paper preset (`compute = "analyze"`) with `rest` after its `[base]`
/// line `preset`, and its computation.
fn paper_sweep(rest: &str) -> Result<(Sweep, ScenarioCompute), ScenarioError> {
    let text = format!("[base]\npreset = \"paper\"\ncompute = \"analyze\"\n{rest}\n");
    let as_scenario = |e: SweepError| ScenarioError {
        source_name: "preset paper".into(),
        key: e.key,
        message: e.message,
    };
    let sweep =
        Sweep::from_toml(&text, "preset paper", std::path::Path::new("")).map_err(as_scenario)?;
    let compute = ScenarioCompute::new(&sweep).map_err(as_scenario)?;
    Ok((sweep, compute))
}

/// The start of a `set` table for an open-loop hover from rest at 100 m lasting `duration`.
fn hover_set(duration: f64) -> String {
    format!(
        r#"set = {{ "sim.duration" = {duration:?}, "initial.state" = [0.0, 0.0, 100.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]"#
    )
}

/// Point `i`'s scenario.
fn point(sweep: &Sweep, compute: &ScenarioCompute, i: usize) -> Result<Scenario, PointError> {
    compute.scenario_at(&sweep.overrides(i)).map(|(s, _)| s)
}

/// A point's error as a case's, a trim failure by `trim`.
fn case_error(e: PointError, trim: impl FnOnce(TrimError) -> CaseError) -> CaseError {
    match e {
        PointError::Trim { error, .. } => trim(error),
        PointError::Scenario(e) => CaseError::Scenario(e),
        PointError::Setting(m) => CaseError::Scenario(setting_error(m)),
    }
}

/// A computation setting's message as a scenario error.
fn setting_error(message: String) -> ScenarioError {
    ScenarioError {
        source_name: "preset paper".into(),
        key: "sweep".into(),
        message,
    }
}

/// The "optimized propeller speed" of Case 4: the rotor speed that cancels the net
/// vertical force where the untrimmed flight ends.
fn retrimmed(s: &Scenario, file: ScenarioFile, duration: f64) -> Result<Scenario, CaseError> {
    let traj = tetherlyap_model::simulate::simulate(&s.model, &s.x0, &s.sim, &mut ())
        .map_err(|f| f.error)?;
    let (t, x) = (*traj.t.last().unwrap(), traj.states.last().unwrap());
    let margin = s.model.lift_margin(t, x)?;
    let tilt = x[3].cos() * x[4].cos();
    let w = tetherlyap_model::scenario::preset::HOVER_RPM * tetherlyap_model::rotors::RPM_TO_RAD_S;
    let w2 = w * w - margin / (4.0 * s.model.rotors.k_f * tilt);
    if w2 <= 0.0 {
        return Err(CaseError::NoRetrim);
    }
    let rpm = w2.sqrt() / tetherlyap_model::rotors::RPM_TO_RAD_S;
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
        // One case per task: cases cost seconds, and a long leaf would idle the others.
        .with_max_len(1)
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
