//! Stability of a flight: Lyapunov spectra along a scenario's trajectory, for the whole
//! airborne flight and per named phase, with the paper's channel exponents and its Δγ.
//!
//! Each window is a finite-time problem: identity initial frame at the window's start, no
//! transient, re-orthonormalised every `tau`. With fewer exponents than states (`K < n`)
//! the identity's first `K` vectors may lie in invariant coordinate subspaces (a symmetric
//! vehicle's x and y, a decoupled cable) and miss the largest exponents: the spectrum is
//! then taken from a seeded random orthonormal frame, started at the run's start (lift-off)
//! and so aligned before every later window, while the channel exponents keep the identity
//! frame's first `K` vectors from each window's start. All windows are computed in one run
//! ([`tetherlyap_numerics::flow_windows`]): the state is integrated once, from the
//! simulated state at lift-off, at the scenario's integrator and step, and each window start
//! adds its own tangent frame. So every window sees the same path (a phase's sum of
//! exponents is the mean trace of `J` over its part of the flight window's path), and a
//! scenario's phases cost their tangent vectors, not another integration. The sorted
//! exponents are the finite-time spectrum; the same numbers in Gram–Schmidt order, labelled
//! by state, are the paper's channel exponents (docs/numerics.md): basis-dependent,
//! finite-time quantities, not properties of the channels. Ground contact is non-smooth:
//! every window is clipped to the airborne part of the flight (after lift-off, before
//! touchdown), and the clipping is reported.

pub mod clv;
pub mod record;
pub use record::{CHANNEL_NOTE, DeltaGamma};

use crate::scenario::Scenario;
use crate::simulate::{Event, SimError, Trajectory, simulate};
use tetherlyap_numerics::{
    Failure, Flow, InitialFrame, NumericalError, Observer, Spectrum, SpectrumConfig, Tangents,
    Window, flow_windows,
};

/// Settings of an analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnalysisSettings {
    /// Re-orthonormalisation interval (s).
    pub tau: f64,
    /// How many of the largest exponents (`None`: all, one per state variable). The
    /// channel exponents are the Gram–Schmidt exponents of the first `K` unit vectors, so
    /// with `K < n` they are exactly the first `K` of the full analysis (to rounding), and
    /// only those channels exist.
    pub exponents: Option<usize>,
    /// How the tangent vectors are propagated ([`Tangents::Auto`]: the Jacobian for the
    /// full spectrum, directional derivatives for `K < n`).
    pub tangents: Tangents,
    /// Seed of the random frame of a partial spectrum (`K < n`).
    pub frame_seed: u64,
}

impl Default for AnalysisSettings {
    fn default() -> Self {
        Self {
            tau: 0.1,
            exponents: None,
            tangents: Tangents::Auto,
            frame_seed: tetherlyap_numerics::engine::DEFAULT_FRAME_SEED,
        }
    }
}

impl AnalysisSettings {
    /// Checks the settings against a model of dimension `n`.
    pub fn validate(&self, n: usize) -> Result<(), NumericalError> {
        if let Some(k) = self.exponents
            && (k == 0 || k > n)
        {
            return Err(NumericalError::ExponentCount { k, n });
        }
        if !(self.tau > 0.0 && self.tau.is_finite()) {
            return Err(NumericalError::Setting {
                name: "tau",
                expected: "positive and finite",
                value: self.tau,
            });
        }
        Ok(())
    }
}

/// One analysed window (serialised as in `tetherlyap analyze --json`: [`record`]).
#[derive(Debug, Clone)]
pub struct WindowResult {
    /// Name (`flight` for the whole airborne flight).
    pub name: String,
    /// Requested start and end (s).
    pub requested: (f64, f64),
    /// Analysed start and end (s), after clipping to the airborne part.
    pub start: f64,
    /// See `start`.
    pub end: f64,
    /// How the window was handled (clipping, transient, frame).
    pub note: String,
    /// The finite-time spectrum, or `None` when nothing of the window is airborne.
    pub spectrum: Option<Spectrum>,
    /// With `K < n`: the identity frame's run over the window, whose Gram–Schmidt
    /// exponents are the channel exponents (`None`: they are the spectrum's own run's).
    pub channel_run: Option<Spectrum>,
    /// The model's states beyond the body whose Gram–Schmidt exponents are reported by
    /// name, with their index: a winch's (its length is the `winch` channel).
    pub named_states: Vec<(&'static str, usize)>,
}

impl WindowResult {
    /// The run whose Gram–Schmidt exponents are the channel exponents (identity frame from
    /// the window's start): the spectrum's own for a full spectrum.
    pub fn channel_spectrum(&self) -> Option<&Spectrum> {
        self.channel_run.as_ref().or(self.spectrum.as_ref())
    }

    /// Channel exponents: Gram–Schmidt order from the identity frame, labelled by state
    /// (1/s; `K` of them).
    pub fn channels(&self) -> Option<&[f64]> {
        self.channel_spectrum().map(|s| s.unsorted.as_slice())
    }

    /// The channel exponents by name (1/s): the six of the body, then `winch` (the
    /// Gram–Schmidt exponent of the paid-out length) where the run reaches it.
    pub fn named_channels(&self) -> Vec<(&'static str, f64)> {
        let Some(c) = self.channels() else {
            return Vec::new();
        };
        let mut out: Vec<(&'static str, f64)> = channel_names()
            .iter()
            .copied()
            .zip(c.iter().copied())
            .collect();
        if let Some(&(_, i)) = self.named_states.first()
            && let Some(&x) = c.get(i)
        {
            out.push(("winch", x));
        }
        out
    }

    /// The Gram–Schmidt exponents (1/s) of the named states beyond the body (a winch's:
    /// `winch_length`, `winch_rate`, …) that the run reaches.
    pub fn named_state_exponents(&self) -> Vec<(&'static str, f64)> {
        let Some(c) = self.channels() else {
            return Vec::new();
        };
        self.named_states
            .iter()
            .filter_map(|&(name, i)| c.get(i).map(|&x| (name, x)))
            .collect()
    }
}

/// What ends the airborne flight.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum AirborneEnd {
    /// The vehicle touched down.
    #[serde(rename = "touchdown")]
    Touchdown,
    /// The simulation ended with the vehicle in the air.
    #[serde(rename = "end of simulation")]
    EndOfSimulation,
    /// The simulation failed (the analysis covers what it finished).
    #[serde(rename = "simulation failed")]
    SimulationFailed,
}

impl AirborneEnd {
    /// As reported (`touchdown`, `end of simulation`).
    pub fn as_str(self) -> &'static str {
        match self {
            AirborneEnd::Touchdown => "touchdown",
            AirborneEnd::EndOfSimulation => "end of simulation",
            AirborneEnd::SimulationFailed => "simulation failed",
        }
    }
}

/// The analysis of a scenario (serialised as in `tetherlyap analyze --json`, without the
/// trajectory: [`record`]).
#[derive(Debug, Clone)]
pub struct Analysis {
    /// The simulated trajectory it was computed along.
    pub trajectory: Trajectory,
    /// Lift-off (or 0) and the end (s) bounding the airborne flight.
    pub airborne: (f64, f64),
    /// Whether the airborne flight ends at a touchdown or at the end of the simulation.
    pub airborne_end: AirborneEnd,
    /// The whole airborne flight.
    pub flight: WindowResult,
    /// The scenario's phases.
    pub phases: Vec<WindowResult>,
}

/// Why an analysis failed.
#[derive(Debug, thiserror::Error)]
pub enum AnalysisError {
    /// The simulation failed.
    #[error("simulation: {0}")]
    Simulation(SimError),
    /// The vehicle never left the ground.
    #[error(
        "the vehicle never leaves the ground (the net upward force at rest peaks at {margin:.4} N: thrust below weight plus cable pull): no airborne flight to analyse"
    )]
    NeverAirborne {
        /// The largest net upward force at rest (N).
        margin: f64,
    },
    /// A Lyapunov run failed.
    #[error("window `{window}`: {failure}")]
    Lyapunov {
        /// Which window.
        window: String,
        /// The engine's failure.
        failure: Failure,
    },
    /// Bad settings.
    #[error("{0}")]
    Settings(NumericalError),
    /// The caller asked the analysis to stop (the windows finished are kept).
    #[error("interrupted after {windows} window(s)")]
    Interrupted {
        /// Windows finished.
        windows: usize,
    },
}

impl AnalysisError {
    /// The time (s) and the whole state of a numerical failure, where known.
    pub fn time_and_state(&self) -> Option<(f64, &[f64])> {
        match self {
            AnalysisError::Simulation(e) => e.time_and_state(),
            AnalysisError::Lyapunov { failure, .. } => failure.error.time_and_state(),
            _ => None,
        }
    }
}

/// The airborne interval: the longest span in the air, from a lift-off (or 0 if the
/// flight starts in the air) to the next touchdown (or the end); the first of equal ones.
pub fn airborne_interval(traj: &Trajectory) -> Option<(f64, f64)> {
    airborne_window(traj).map(|(a, b, _)| (a, b))
}

/// Every span in the air, in time order, and what ends each.
pub fn airborne_spans(traj: &Trajectory) -> Vec<(f64, f64, AirborneEnd)> {
    let Some(&end) = traj.t.last() else {
        return Vec::new();
    };
    let mut spans = Vec::new();
    let mut start = (!traj.on_ground.first().copied().unwrap_or(true)).then_some(0.0);
    for e in &traj.events {
        match (*e, start) {
            (Event::LiftOff(t), None) => start = Some(t),
            (Event::Touchdown(t), Some(s)) if t > s => {
                spans.push((s, t, AirborneEnd::Touchdown));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start.filter(|s| end > *s) {
        spans.push((s, end, AirborneEnd::EndOfSimulation));
    }
    spans
}

/// The airborne interval ([`airborne_interval`]) and what ends it. A vehicle that hops
/// (a touchdown soon after lift-off, pulled down by its cable, then a climb) is analysed
/// over its flight, not over the hop.
pub fn airborne_window(traj: &Trajectory) -> Option<(f64, f64, AirborneEnd)> {
    airborne_spans(traj)
        .into_iter()
        .fold(
            None,
            |best: Option<(f64, f64, AirborneEnd)>, s| match best {
                Some(b) if b.1 - b.0 >= s.1 - s.0 => Some(b),
                _ => Some(s),
            },
        )
}

/// Runs the simulation, then the spectrum of the whole airborne flight and of each phase.
pub fn analyze(
    scenario: &Scenario,
    settings: &AnalysisSettings,
    obs: &mut dyn Observer,
) -> Result<Analysis, AnalysisError> {
    analyze_keeping(scenario, settings, obs).map_err(|f| f.error)
}

/// An analysis that stopped early, with what it finished.
#[derive(Debug)]
pub struct AnalysisFailure {
    /// Why it stopped.
    pub error: AnalysisError,
    /// The windows finished before it (the last one with its partial spectrum, marked
    /// in its note), along the trajectory simulated so far; `None` if nothing was.
    pub partial: Option<Box<Analysis>>,
}

/// [`analyze`], keeping what was finished when a simulation or a window fails: a failed
/// simulation is analysed up to its last good row (`airborne_end = SimulationFailed`); a
/// failed window keeps its partial spectrum and ends the analysis there.
pub fn analyze_keeping(
    scenario: &Scenario,
    settings: &AnalysisSettings,
    obs: &mut dyn Observer,
) -> Result<Analysis, AnalysisFailure> {
    if let Err(e) = settings.validate(scenario.model.dim()) {
        return Err(AnalysisFailure {
            error: AnalysisError::Settings(e),
            partial: None,
        });
    }
    let (traj, sim_error) = match simulate(&scenario.model, &scenario.x0, &scenario.sim, &mut ()) {
        Ok(t) => (t, None),
        Err(f) => (f.partial, Some(f.error)),
    };
    let fail = |error: AnalysisError, partial: Option<Analysis>| AnalysisFailure {
        error,
        partial: partial.map(Box::new),
    };
    let Some((lift_off, stop, end)) = airborne_window(&traj) else {
        let error = match sim_error {
            Some(e) => AnalysisError::Simulation(e),
            None => AnalysisError::NeverAirborne {
                margin: traj.ground_margin.unwrap_or(f64::NAN),
            },
        };
        return Err(fail(error, None));
    };
    let airborne_end = match (&sim_error, end) {
        (Some(_), AirborneEnd::EndOfSimulation) => AirborneEnd::SimulationFailed,
        (_, e) => e,
    };
    let airborne = (lift_off, stop);
    let mut requested = vec![("flight".to_string(), airborne.0, airborne.1)];
    requested.extend(
        scenario
            .phases
            .iter()
            .map(|p| (p.name.clone(), p.start, p.end)),
    );
    let mut windows: Vec<Planned> = requested
        .into_iter()
        .map(|(name, start, end)| Planned::clipped(name, start, end, airborne, airborne_end))
        .collect();
    let spans = airborne_spans(&traj);
    if spans.len() > 1 {
        let list: Vec<String> = spans
            .iter()
            .map(|(a, b, _)| format!("{a:.3}–{b:.3} s"))
            .collect();
        windows[0].notes.insert(
            0,
            format!(
                "airborne {} times ({}): the longest span is the flight",
                spans.len(),
                list.join(", ")
            ),
        );
    }
    let (results, window_error) = run_windows(scenario, settings, &traj, &mut windows, obs);
    let error = window_error.or(sim_error.map(AnalysisError::Simulation));
    let named = named_states(&scenario.model);
    let mut results = results.into_iter().map(|mut w| {
        w.named_states = named.clone();
        w
    });
    let flight = results.next().expect("the flight window");
    let analysis = Analysis {
        trajectory: traj,
        airborne,
        airborne_end,
        flight,
        phases: results.collect(),
    };
    match error {
        None => Ok(analysis),
        Some(e) => Err(fail(e, Some(analysis))),
    }
}

/// A window clipped to the airborne flight, before its run.
struct Planned {
    name: String,
    requested: (f64, f64),
    start: f64,
    end: f64,
    notes: Vec<String>,
}

impl Planned {
    fn clipped(
        name: String,
        start: f64,
        end: f64,
        airborne: (f64, f64),
        airborne_end: AirborneEnd,
    ) -> Self {
        let mut notes = Vec::new();
        let (s, e) = (start.max(airborne.0), end.min(airborne.1));
        if s > start {
            notes.push(format!(
                "starts at lift-off ({:.3} s), not {start} s: ground contact excluded",
                airborne.0
            ));
        }
        if e < end {
            notes.push(match airborne_end {
                AirborneEnd::Touchdown => format!(
                    "ends at touchdown ({:.3} s), not {end} s: ground contact excluded",
                    airborne.1
                ),
                AirborneEnd::EndOfSimulation => format!(
                    "ends at the end of the simulation ({:.3} s), not {end} s",
                    airborne.1
                ),
                AirborneEnd::SimulationFailed => format!(
                    "ends where the simulation failed ({:.3} s), not {end} s",
                    airborne.1
                ),
            });
        }
        Self {
            name,
            requested: (start, end),
            start: s,
            end: e,
            notes,
        }
    }

    fn result(
        &self,
        end: f64,
        spectrum: Option<Spectrum>,
        channel_run: Option<Spectrum>,
    ) -> WindowResult {
        WindowResult {
            name: self.name.clone(),
            requested: self.requested,
            start: self.start,
            end,
            note: self.notes.join("; "),
            spectrum,
            channel_run,
            named_states: Vec::new(),
        }
    }
}

/// The states beyond the body reported by name: a winch's.
fn named_states(model: &crate::quadrotor::Quadrotor) -> Vec<(&'static str, usize)> {
    let off = model.winch_offset();
    model.winch.as_ref().map_or_else(Vec::new, |w| {
        w.state_names()
            .iter()
            .enumerate()
            .map(|(k, name)| (*name, off + k))
            .collect()
    })
}

/// All windows in one run along the trajectory from the flight's first state (the
/// windows' results in order, and the error that stopped the run).
fn run_windows(
    scenario: &Scenario,
    settings: &AnalysisSettings,
    traj: &Trajectory,
    windows: &mut [Planned],
    obs: &mut dyn Observer,
) -> (Vec<WindowResult>, Option<AnalysisError>) {
    // The run starts at the first output row at or after lift-off.
    let flight = &windows[0];
    let row = traj.t.iter().position(|&t| t >= flight.start - 1e-9);
    let t0 = row.map(|i| traj.t[i]).unwrap_or(f64::INFINITY);
    let n = scenario.model.dim();
    let k = settings.exponents.unwrap_or(n);
    let method = format!(
        "{k} of {n} exponents, {} tangents, {} at dt = {} s",
        settings.tangents.resolve(k, n).as_str(),
        scenario.sim.integrator.label(),
        scenario.sim.dt
    );
    let partial = k < n;
    let random = InitialFrame::Random {
        seed: settings.frame_seed,
    };
    let mut run = Vec::new();
    for (w, p) in windows.iter_mut().enumerate() {
        if t0 > p.start + 1e-9 && t0 < p.end {
            p.notes
                .push(format!("state taken at the next output row, {t0:.3} s"));
        }
        p.start = p.start.max(t0.min(p.end));
        if p.start < p.end - settings.tau {
            if !partial {
                p.notes.push(
                    "finite-time exponents from the window's start: identity initial frame, no transient"
                        .into(),
                );
            } else {
                let aligned = if p.start > t0 + 1e-9 {
                    format!(
                        "aligned from {t0:.3} s ({:.3} s before the window)",
                        p.start - t0
                    )
                } else {
                    "not aligned (the run starts with the window)".into()
                };
                p.notes.push(format!(
                    "spectrum from a {} orthonormal frame {aligned}, accumulated over the window; channel exponents from the identity frame at the window's start, no transient",
                    random.resolve(n, k).label()
                ));
            }
            p.notes.push(method.clone());
            run.push(w);
        } else {
            p.notes
                .push("no airborne time in this window: no exponents".into());
        }
    }
    let empty = |p: &Planned| p.result(p.end.max(p.start), None, None);
    let Some(i) = row.filter(|_| !run.is_empty()) else {
        return (windows.iter().map(empty).collect(), None);
    };
    debug_assert_eq!(traj.states[i].len(), n);
    let cfg = SpectrumConfig {
        transient: 0.0,
        tau: settings.tau,
        exponents: settings.exponents,
        tangents: settings.tangents,
        align_during_transient: false,
        initial_frame: InitialFrame::Identity,
        escape_radius: crate::simulate::ESCAPE_RADIUS,
        ..Default::default()
    };
    // Per analysed window: its identity-frame run, and with K < n its random-frame run.
    let per = if partial { 2 } else { 1 };
    let spans: Vec<Window> = run
        .iter()
        .flat_map(|&w| {
            let identity = Window::new(windows[w].start, windows[w].end);
            let spectrum =
                partial.then(|| identity.clone().with_frame(random.clone()).aligned_from(t0));
            std::iter::once(identity).chain(spectrum)
        })
        .collect();
    let integ = scenario.sim.integrator.with_dt(scenario.sim.dt);
    let outcome = flow_windows(
        &scenario.model,
        t0,
        &traj.states[i],
        &spans,
        &cfg,
        &integ,
        obs,
    );
    // (spectrum, channel run) of a window from its spans' results.
    let split = |mut pair: Vec<Spectrum>| match pair.len() {
        2 => {
            let spectrum = pair.pop();
            (spectrum, pair.pop())
        }
        _ => (pair.pop(), None),
    };
    let mut results: Vec<WindowResult> = windows.iter().map(empty).collect();
    match outcome {
        Ok(spectra) => {
            let mut spectra = spectra.into_iter();
            for &w in &run {
                let (spectrum, channels) = split(spectra.by_ref().take(per).collect());
                results[w] = windows[w].result(windows[w].end, spectrum, channels);
            }
            (results, None)
        }
        Err(failure) => {
            let mut running = Vec::new();
            let mut complete = 0;
            let mut spectra = failure.spectra.into_iter();
            for &w in &run {
                let mine: Vec<Option<(Spectrum, bool)>> = spectra.by_ref().take(per).collect();
                let p = &mut windows[w];
                let stopped = format!("{:.3} s ({})", failure.reached, failure.error);
                let finished = mine.iter().all(|s| matches!(s, Some((_, true))));
                let started = mine.iter().all(|s| s.is_some());
                let shortest = mine
                    .iter()
                    .flatten()
                    .map(|(s, _)| s.time)
                    .fold(f64::INFINITY, f64::min);
                let kept = || split(mine.iter().flatten().map(|(s, _)| s.clone()).collect());
                results[w] = if finished {
                    complete += 1;
                    let (spectrum, channels) = kept();
                    p.result(p.end, spectrum, channels)
                } else if started {
                    running.push(p.name.clone());
                    p.notes.push(format!("incomplete: stopped at {stopped}"));
                    let (spectrum, channels) = kept();
                    p.result(p.start + shortest, spectrum, channels)
                } else {
                    if failure.reached > p.start {
                        running.push(p.name.clone());
                    }
                    p.notes
                        .push(format!("no exponents: the run stopped at {stopped}"));
                    p.result(p.start, None, None)
                };
            }
            let error = match failure.error {
                NumericalError::Interrupted { .. } => {
                    AnalysisError::Interrupted { windows: complete }
                }
                error => AnalysisError::Lyapunov {
                    window: running.join(", "),
                    failure: Failure {
                        error,
                        partial: None,
                    },
                },
            };
            (results, Some(error))
        }
    }
}

/// The paper's eq. 30: `Δγ = (γ_i − γ_j) / |γ_i + γ_j| × 100 %` (NaN when `γ_i = −γ_j`).
pub fn delta_gamma(gamma_i: f64, gamma_j: f64) -> f64 {
    (gamma_i - gamma_j) / (gamma_i + gamma_j).abs() * 100.0
}

/// Names of the channels (the first six states).
pub fn channel_names() -> &'static [&'static str] {
    &crate::quadrotor::CHANNEL_NAMES
}
