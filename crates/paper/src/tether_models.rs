//! The same flight on every tether model: the `paper-flight` climb to 100 m and hover
//! (45 s) with the paper's catenary, a constant-tension winch, a fixed elastic length,
//! a lumped-mass chain, ArduPilot SITL's straight line and the `paper-flight-winch`
//! winch loop, each carrying (where it can be set) 2 N beyond the hanging cable's weight
//! at the hover; λ1 of the hover (25–45 s) and the tensions.

use tetherlyap_model::analysis::{AnalysisSettings, analyze};
use tetherlyap_model::scenario::preset::WINCH_TENSION;
use tetherlyap_model::scenario::{
    CableFile, ConstantTensionFile, FixedLengthFile, LumpedMassFile, Scenario, ScenarioFile,
    StraightLineFile, TetherFile,
};
use tetherlyap_model::tether::FixedLength;

/// One model's flight.
#[derive(Debug, Clone, serde::Serialize)]
pub struct TetherRow {
    /// The model (`tether.model`, or `winch` for the drum on the elastic catenary).
    pub model: String,
    /// How it is set up.
    pub setup: String,
    /// State variables.
    pub states: usize,
    /// λ1 of the hover, 25–45 s (1/s), with its standard error.
    pub lambda1: Option<(f64, f64)>,
    /// The tension at the drone, mean over the hover (N).
    pub hover_tension: f64,
    /// The largest tension at the drone over the flight (N).
    pub max_tension: f64,
    /// Wall time of the analysis (s; not serialised: the record is the same on any
    /// machine and thread count).
    #[serde(skip)]
    pub wall_s: f64,
    /// Why the analysis failed, if it did.
    pub error: Option<String>,
}

/// The hover's height (m) and the tension beyond the hanging cable's weight (N).
const HOVER: f64 = 100.0;

/// The flight: `paper-flight` to 45 s, the hover phase only, without sensor noise (so that
/// the models differ by their cables alone); `tether` and, for the winch, the preset.
fn flight(preset: &str, tether: Option<TetherFile>) -> Result<Scenario, tetherlyap_model::Error> {
    let mut f = ScenarioFile::preset(preset)?;
    if let Some(t) = tether {
        f.tether = t;
    }
    f.sim.duration = 45.0;
    f.phase.retain(|p| p.name == "hover");
    Ok(f.build(&format!("preset {preset}"))?)
}

/// The rows, in the order of the table.
pub fn tether_comparison(
    settings: &AnalysisSettings,
) -> Result<Vec<TetherRow>, tetherlyap_model::Error> {
    let base = ScenarioFile::preset("paper-flight")?;
    let cable: CableFile = *base.tether.cable().expect("the paper's cable");
    let lambda = cable.density * cable.section_area * base.environment.gravity;
    let ea = 2e5;
    // The elastic length that holds WINCH_TENSION at the winch under the drone at 100 m.
    let elastic = FixedLength::new(lambda, HOVER, ea).with_ground(true);
    let fixed_length = bisect(|l| {
        elastic
            .load_at_length([0.0, 0.0, HOVER], l)
            .map(|x| x.1)
            .unwrap_or(0.0)
            - WINCH_TENSION
    });
    let tension = WINCH_TENSION + lambda * HOVER;
    let models: Vec<(String, String, &str, Option<TetherFile>)> = vec![
        (
            "paper-catenary".into(),
            "vertex at the winch".into(),
            "paper-flight",
            None,
        ),
        (
            "constant-tension".into(),
            format!("{tension:.2} N at the drone"),
            "paper-flight",
            Some(TetherFile::ConstantTension(ConstantTensionFile {
                cable,
                tension,
            })),
        ),
        (
            "fixed-length".into(),
            format!("L0 {fixed_length:.4} m"),
            "paper-flight",
            Some(TetherFile::FixedLength(FixedLengthFile {
                cable,
                length: fixed_length,
                stiffness: ea,
            })),
        ),
        (
            "lumped-mass".into(),
            "10 nodes, SDIRK2".into(),
            "paper-flight",
            Some(TetherFile::LumpedMass(LumpedMassFile::new(
                cable,
                fixed_length,
                ea,
                10,
            ))),
        ),
        (
            "straight-line".into(),
            format!("LINELEN {:.2} m", HOVER - WINCH_TENSION / 100.0),
            "paper-flight",
            Some(TetherFile::StraightLine(StraightLineFile {
                cable,
                length: HOVER - WINCH_TENSION / 100.0,
                spring_constant: 100.0,
                damping_constant: 10.0,
            })),
        ),
        (
            "winch".into(),
            format!("PID, {WINCH_TENSION} N at the winch"),
            "paper-flight-winch",
            None,
        ),
    ];
    use rayon::prelude::*;
    models
        .into_par_iter()
        .map(|(model, setup, preset, tether)| {
            let mut s = flight(preset, tether)?;
            if model == "lumped-mass" {
                s.sim.integrator = tetherlyap_numerics::FixedStep::Sdirk2;
            }
            Ok(row(model, setup, &s, settings))
        })
        .collect()
}

/// Bisection for the root of a decreasing `f` on 90–110 m.
fn bisect(f: impl Fn(f64) -> f64) -> f64 {
    let (mut lo, mut hi) = (HOVER - 10.0, HOVER + 10.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 { lo = mid } else { hi = mid }
    }
    0.5 * (lo + hi)
}

fn row(model: String, setup: String, s: &Scenario, settings: &AnalysisSettings) -> TetherRow {
    let start = std::time::Instant::now();
    let result = analyze(s, settings, &mut ());
    let wall_s = start.elapsed().as_secs_f64();
    let states = tetherlyap_numerics::Flow::dim(&s.model);
    match result {
        Ok(a) => {
            let traj = &a.trajectory;
            let hover: Vec<f64> = traj
                .t
                .iter()
                .zip(&traj.outputs)
                .filter(|(t, _)| **t >= 25.0)
                .map(|(_, o)| o.tether.tension)
                .collect();
            let mean = hover.iter().sum::<f64>() / hover.len().max(1) as f64;
            let max = traj
                .outputs
                .iter()
                .map(|o| o.tether.tension)
                .fold(0.0, f64::max);
            TetherRow {
                model,
                setup,
                states,
                lambda1: a.phases[0]
                    .spectrum
                    .as_ref()
                    .map(|sp| (sp.exponents[0], sp.stderr[0])),
                hover_tension: mean,
                max_tension: max,
                wall_s,
                error: None,
            }
        }
        Err(e) => TetherRow {
            model,
            setup,
            states,
            lambda1: None,
            hover_tension: f64::NAN,
            max_tension: f64::NAN,
            wall_s,
            error: Some(e.to_string()),
        },
    }
}
