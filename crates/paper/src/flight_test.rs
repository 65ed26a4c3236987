//! Model against data for one flight (the paper's section 5.3): the closed-loop scenario
//! is simulated and analysed (finite-time channel exponents by tangent integration), and
//! the same flight's sensor log (state plus sensor noise at the output rate) is analysed
//! as measured data would be (Rosenstein per channel, standard deviations).

use tetherlyap_flightlog::{ChannelStability, FlightLog, channel_stability};
use tetherlyap_model::analysis::{Analysis, AnalysisError, AnalysisSettings, analyze};
use tetherlyap_model::scenario::{PhaseFile, Scenario, ScenarioFile};

/// The paper's flight Test 2 as a scenario: the `paper-flight` preset with the heading
/// turned to `psi` (rad) after the climb (from 46 to 55 s) and held through the hover and
/// the landing, analysed over the turned hover (60–90 s).
pub fn yaw_test(psi: f64) -> ScenarioFile {
    let mut f = ScenarioFile::preset("paper-flight").expect("the built-in presets parse");
    if let Some(c) = f.controller.as_mut() {
        c.setpoints = vec![
            vec![0.0, 0.0, 0.0, 0.0, 0.0],
            vec![20.0, 0.0, 0.0, 100.0, 0.0],
            vec![46.0, 0.0, 0.0, 100.0, 0.0],
            vec![55.0, 0.0, 0.0, 100.0, psi],
            vec![93.0, 0.0, 0.0, 100.0, psi],
            vec![113.0, 0.0, 0.0, -0.5, psi],
        ];
    }
    f.phase = vec![PhaseFile {
        name: "turned".into(),
        start: 60.0,
        end: 90.0,
    }];
    f
}

/// One phase: the model's channel exponents and the data's estimates.
#[derive(Debug, Clone, serde::Serialize)]
pub struct PhaseComparison {
    /// Phase name.
    pub name: String,
    /// Analysed start and end (s).
    pub start: f64,
    /// See `start`.
    pub end: f64,
    /// Model channel exponents `x y z φ θ ψ` (1/s), if the phase is airborne.
    pub model: Option<[f64; 6]>,
    /// Channels the controller's setpoints move during the phase (z in a climb, ψ in a
    /// turn): their log measures the command, not the stability.
    pub commanded: [bool; 6],
    /// From the logged data, per channel.
    pub data: [ChannelStability; 6],
}

/// One channel of a [`PhaseComparison`] as the report's flight-test table records it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ChannelRecord {
    /// The model's channel exponent (1/s), if the phase is airborne.
    pub model: Option<f64>,
    /// The data's exponent (1/s), if there is an estimate (believed or not).
    pub data: Option<f64>,
    /// The log's standard deviation (m or rad).
    pub std: f64,
    /// Whether the log decorrelates within one sample.
    pub noise_like: bool,
    /// Whether the data's exponent can be believed.
    pub reliable: bool,
    /// Why not, if not (the flight-log crate's words).
    pub unreliable_because: Option<String>,
    /// Whether the setpoints move this channel in the phase.
    pub commanded: bool,
    /// Why there is no data estimate, if there is none.
    pub error: Option<String>,
}

/// One phase of the flight-test table: its window and its channels by name.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PhaseRecord {
    /// Phase name.
    pub name: String,
    /// Start (s).
    pub start: f64,
    /// End (s).
    pub end: f64,
    /// Channels by name (`x` … `psi`).
    pub channels: std::collections::BTreeMap<&'static str, ChannelRecord>,
}

impl PhaseComparison {
    /// The phase as the report records it, the data sampled at `dt` (s).
    pub fn record(&self, dt: f64) -> PhaseRecord {
        let channels = (0..6)
            .map(|c| {
                let d = &self.data[c];
                let rec = ChannelRecord {
                    model: self.model.map(|m| m[c]),
                    data: d.lyapunov(dt),
                    std: d.std,
                    noise_like: d.noise_like,
                    reliable: d.reliable,
                    unreliable_because: crate::flight_claims::unreliable_because(self, c),
                    commanded: self.commanded[c],
                    error: d.estimate.as_ref().err().map(ToString::to_string),
                };
                (tetherlyap_flightlog::CHANNELS[c], rec)
            })
            .collect();
        PhaseRecord {
            name: self.name.clone(),
            start: self.start,
            end: self.end,
            channels,
        }
    }
}

/// The comparison over a scenario's phases.
#[derive(Debug, Clone, serde::Serialize)]
pub struct FlightComparison {
    /// The model-based analysis (trajectory included).
    pub analysis: Analysis,
    /// The sensor log of the same flight.
    pub log: FlightLog,
    /// Per phase.
    pub phases: Vec<PhaseComparison>,
}

/// Simulates and analyses `scenario`, then estimates the same phases from its sensor log.
pub fn compare_flight(
    scenario: &Scenario,
    settings: &AnalysisSettings,
) -> Result<FlightComparison, AnalysisError> {
    let analysis = analyze(scenario, settings, &mut ())?;
    let traj = &analysis.trajectory;
    let model = &scenario.model;
    let mut log = FlightLog {
        t: traj.t.clone(),
        channels: Default::default(),
    };
    for (t, x) in traj.t.iter().zip(&traj.states) {
        let m = model.measured(*t, x);
        for c in 0..6 {
            log.channels[c].push(m[c]);
        }
    }
    let phases = analysis
        .phases
        .iter()
        .map(|w| {
            let range = log.window(w.start, w.end);
            PhaseComparison {
                name: w.name.clone(),
                start: w.start,
                end: w.end,
                model: w.channels().map(|c| std::array::from_fn(|k| c[k])),
                commanded: model
                    .controller
                    .as_ref()
                    .map_or([false; 6], |k| k.setpoints.commanded(w.start, w.end)),
                data: std::array::from_fn(|c| channel_stability(&log.channels[c][range.clone()])),
            }
        })
        .collect();
    Ok(FlightComparison {
        analysis,
        log,
        phases,
    })
}
