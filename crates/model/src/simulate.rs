//! Time simulation of a scenario: fixed-step RK4 on the model, ground contact, and
//! explicit errors (with time and state) for every numerical blow-up.

use crate::quadrotor::{Outputs, Quadrotor};
use crate::tether::TetherError;
use tetherlyap_numerics::integrate::{StateOnly, Stepper};
use tetherlyap_numerics::{FixedStep, Flow, NumericalError, Observer};

/// Step and output settings (the scenario's `[sim]` table).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimSettings {
    /// Simulated time (s).
    pub duration: f64,
    /// Integration step (s).
    pub dt: f64,
    /// Interval between output rows (s), a whole multiple of `dt`.
    pub output_dt: f64,
    /// The fixed-step integrator (RK4, or SDIRK2 for a stiff cable).
    pub integrator: FixedStep,
}

/// A contact event (serialised as `{"event": "lift-off", "t": …}`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(tag = "event", content = "t", rename_all = "kebab-case")]
pub enum Event {
    /// The thrust lifted the vehicle off the ground at this time (s).
    LiftOff(f64),
    /// The vehicle came down on the ground at this time (s).
    Touchdown(f64),
}

/// Output rows of a simulation.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct Trajectory {
    /// Times (s).
    pub t: Vec<f64>,
    /// States at those times.
    pub states: Vec<Vec<f64>>,
    /// Reported quantities at those times.
    pub outputs: Vec<Outputs>,
    /// Lift-off and touchdown events, in order.
    pub events: Vec<Event>,
    /// Whether the vehicle was on the ground at each output time.
    pub on_ground: Vec<bool>,
    /// The largest net upward force (N) on the vehicle while it rested on the ground
    /// (thrust − weight − the cable's pull), if it rested at all: negative when it never
    /// lifted off.
    pub ground_margin: Option<f64>,
    /// Integrator steps completed (RK4 or SDIRK2, whichever ran).
    pub steps: u64,
}

/// Columns of a trajectory table (the CLI's `trajectory.csv`, the Python `simulate`): time
/// (s), the 12 rigid-body states (m, rad, m/s, rad/s), rotor speeds (rpm), the cable's
/// tension and its horizontal part at the drone (N) and its length (m), the wind (m/s),
/// and whether the vehicle rests on the ground (0 or 1).
pub const TRAJECTORY_COLUMNS: [&str; 24] = [
    "t",
    "x",
    "y",
    "z",
    "phi",
    "theta",
    "psi",
    "u",
    "v",
    "w",
    "p",
    "q",
    "r",
    "rpm1",
    "rpm2",
    "rpm3",
    "rpm4",
    "tension",
    "tension_horizontal",
    "cable_length",
    "wind_x",
    "wind_y",
    "wind_z",
    "on_ground",
];

/// The columns a winch adds after [`TRAJECTORY_COLUMNS`]: its paid-out length (m) and
/// rate (m/s), the measured tension and its setpoint (N), the motor's torque (N·m,
/// positive reeling in), the friction torque (N·m) and the cable's pull on the drum (N).
pub const WINCH_COLUMNS: [&str; 7] = [
    "winch_length",
    "winch_rate",
    "winch_tension",
    "winch_setpoint",
    "winch_torque",
    "winch_friction",
    "winch_pull",
];

impl crate::winch::WinchState {
    /// The values of [`WINCH_COLUMNS`], in order.
    pub fn columns(&self) -> [f64; 7] {
        [
            self.length,
            self.rate,
            self.measured,
            self.setpoint,
            self.torque,
            self.friction,
            self.pull,
        ]
    }
}

impl Trajectory {
    /// Row `i`, column `k` of [`TRAJECTORY_COLUMNS`].
    pub fn value(&self, i: usize, k: usize) -> f64 {
        let o = &self.outputs[i];
        match k {
            0 => self.t[i],
            1..=12 => self.states[i][k - 1],
            13..=16 => o.rpm[k - 13],
            17 => o.tether.tension,
            18 => o.tether.horizontal,
            19 => o.tether.length,
            20..=22 => o.wind[k - 20],
            _ => f64::from(u8::from(self.on_ground[i])),
        }
    }

    /// Whether the vehicle started on the ground and never left it.
    pub fn never_lifted_off(&self) -> bool {
        self.on_ground.first() == Some(&true)
            && !self.events.iter().any(|e| matches!(e, Event::LiftOff(_)))
    }

    /// What the run of `model` came to.
    pub fn summary(&self, model: &Quadrotor) -> SimSummary {
        let simulated_s = self.t.last().copied().unwrap_or(0.0);
        let last = self.states.last().map_or(&[][..], Vec::as_slice);
        SimSummary {
            tether: model.tether.name(),
            simulated_s,
            steps: self.steps,
            rows: self.t.len(),
            final_state: crate::quadrotor::STATE_NAMES
                .iter()
                .copied()
                .zip(last.iter().copied())
                .collect(),
            max_tension: self
                .outputs
                .iter()
                .map(|o| o.tether.tension)
                .fold(0.0, f64::max),
            events: self.events.clone(),
            cable_unstretched: model.tether.unstretched_length(),
            ground_margin: self.ground_margin,
            never_lifted_off: self.never_lifted_off(),
        }
    }
}

/// What a simulation came to (the fields of `tetherlyap simulate --json`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SimSummary {
    /// Tether model name.
    pub tether: &'static str,
    /// Simulated time reached (s).
    pub simulated_s: f64,
    /// Integrator steps completed (RK4 or SDIRK2, whichever ran; a run cut short counts
    /// the steps before the failure).
    pub steps: u64,
    /// Output rows.
    pub rows: usize,
    /// The last rigid-body state by name (m, rad, m/s, rad/s).
    pub final_state: std::collections::BTreeMap<&'static str, f64>,
    /// Largest cable tension at the drone over the rows (N).
    pub max_tension: f64,
    /// Lift-off and touchdown events.
    pub events: Vec<Event>,
    /// Unstretched paid-out length of a cable of fixed length (m).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cable_unstretched: Option<f64>,
    /// Largest net upward force while on the ground (N).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ground_margin: Option<f64>,
    /// Whether the vehicle started on the ground and never left it.
    pub never_lifted_off: bool,
}

/// A state component beyond this in magnitude (m, m/s, rad, rad/s, …) is an escape: the
/// simulation and the analysis stop there with the time and state.
pub const ESCAPE_RADIUS: f64 = 1e9;

/// Why a simulation stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// The integrator found a non-finite or escaping state.
    #[error(transparent)]
    Numerical(#[from] NumericalError),
    /// The pitch reached ±90°, where Euler angles are singular.
    #[error(
        "Euler angles singular at t = {t} s: θ = {theta} rad (|θ| → π/2); state = {}",
        tetherlyap_numerics::error::show_state(state)
    )]
    SingularEuler {
        /// Time (s).
        t: f64,
        /// Pitch (rad).
        theta: f64,
        /// State.
        state: Vec<f64>,
    },
    /// The tether solve failed.
    #[error(
        "at t = {t} s: {error}; state = {}",
        tetherlyap_numerics::error::show_state(state)
    )]
    Tether {
        /// Time (s).
        t: f64,
        /// The failure.
        error: crate::tether::TetherError,
        /// State.
        state: Vec<f64>,
    },
}

impl SimError {
    /// The time (s) and the whole state of the failure, where known.
    pub fn time_and_state(&self) -> Option<(f64, &[f64])> {
        match self {
            SimError::Numerical(e) => e.time_and_state(),
            SimError::SingularEuler { t, state, .. } | SimError::Tether { t, state, .. } => {
                Some((*t, state))
            }
        }
    }
}

/// A simulation that stopped early, with the rows written before the failure.
#[derive(Debug, Clone)]
pub struct SimFailure {
    /// Why.
    pub error: SimError,
    /// What was finished.
    pub partial: Trajectory,
}

impl std::fmt::Display for SimFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} ({} rows finished)", self.error, self.partial.t.len())
    }
}

impl std::error::Error for SimFailure {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&self.error)
    }
}

/// Largest `|θ|` accepted (rad): closer to π/2 the kinematics are singular.
const THETA_LIMIT: f64 = std::f64::consts::FRAC_PI_2 - 1e-6;

/// The pose `[x y z φ θ ψ]` a vehicle rests in where it stands: on the ground, level,
/// heading kept.
fn rest_pose(x: &[f64]) -> [f64; 6] {
    [x[0], x[1], 0.0, 0.0, 0.0, x[5]]
}

/// Holds the vehicle at rest on the ground: exactly in its rest `pose`, still, and the
/// controller's integrals at zero (as autopilots reset them while landed). The motors and
/// a lumped-mass cable go on moving.
fn rest_on_ground(model: &Quadrotor, x: &mut [f64], pose: &[f64; 6]) {
    let off = model.controller_offset();
    x[off..off + model.controller_states()].fill(0.0);
    x[..6].copy_from_slice(pose);
    for v in &mut x[6..12] {
        *v = 0.0;
    }
}

/// Simulates `model` from `x0` over `settings`, reporting progress to `obs`.
pub fn simulate(
    model: &Quadrotor,
    x0: &[f64],
    settings: &SimSettings,
    obs: &mut dyn Observer,
) -> Result<Trajectory, Box<SimFailure>> {
    let n = model.dim();
    assert_eq!(x0.len(), n, "the scenario checks the initial state length");
    let steps = (settings.duration / settings.dt).round() as u64;
    let every = ((settings.output_dt / settings.dt).round() as u64).max(1);
    let mut x = x0.to_vec();
    let mut traj = Trajectory::default();
    let ground = model.env.ground;
    let mut on_ground = ground && x[2] <= 0.0;
    let mut pose = rest_pose(&x);
    if on_ground {
        rest_on_ground(model, &mut x, &pose);
    }
    let tether_failure = |t: f64, x: &[f64], error: TetherError| SimError::Tether {
        t,
        error,
        state: x.to_vec(),
    };
    // A row is written whole or not at all: the outputs are computed first.
    let record = |traj: &mut Trajectory, t: f64, x: &[f64], on_ground: bool| {
        let outputs = model.outputs(t, x).map_err(|e| tether_failure(t, x, e))?;
        traj.t.push(t);
        traj.states.push(x.to_vec());
        traj.outputs.push(outputs);
        traj.on_ground.push(on_ground);
        Ok::<(), SimError>(())
    };
    let fail = |error: SimError, partial: Trajectory| Box::new(SimFailure { error, partial });
    if let Err(e) = record(&mut traj, 0.0, &x, on_ground) {
        return Err(fail(e, traj));
    }
    let mut stepper = settings.integrator.with_dt(settings.dt).build();
    let mut sys = StateOnly::new(model);
    let mut discard = 0.0;
    for i in 0..steps {
        let t0 = i as f64 * settings.dt;
        let t1 = (i + 1) as f64 * settings.dt;
        if on_ground {
            let margin = match model.lift_margin(t0, &x) {
                Ok(m) => m,
                Err(e) => return Err(fail(tether_failure(t0, &x, e), traj)),
            };
            traj.ground_margin = Some(traj.ground_margin.map_or(margin, |m| m.max(margin)));
            if margin > 0.0 {
                on_ground = false;
                traj.events.push(Event::LiftOff(t0));
            }
        }
        let mut t = t0;
        if let Err(e) = stepper.advance(&mut sys, &mut t, &mut x, t1, &mut discard, ESCAPE_RADIUS) {
            // A failed tether solve is reported as itself, with the last good state.
            let error = match e {
                NumericalError::System { t, error, state } => {
                    match error.downcast_ref::<TetherError>() {
                        Some(te) => tether_failure(t, &state.0, *te),
                        None => SimError::Numerical(NumericalError::System { t, error, state }),
                    }
                }
                other => other.into(),
            };
            return Err(fail(error, traj));
        }
        traj.steps += 1;
        if x[4].abs() > THETA_LIMIT {
            return Err(Box::new(SimFailure {
                error: SimError::SingularEuler {
                    t: t1,
                    theta: x[4],
                    state: x.clone(),
                },
                partial: traj,
            }));
        }
        if ground {
            if on_ground {
                rest_on_ground(model, &mut x, &pose);
            } else if x[2] < 0.0 {
                pose = rest_pose(&x);
                rest_on_ground(model, &mut x, &pose);
                on_ground = true;
                traj.events.push(Event::Touchdown(t1));
            }
        }
        if (i + 1) % every == 0
            && let Err(e) = record(&mut traj, t1, &x, on_ground)
        {
            return Err(fail(e, traj));
        }
        if i % 256 == 0 {
            obs.progress(t1, settings.duration);
            if obs.interrupted() {
                let error = NumericalError::Interrupted { done: t1 };
                return Err(fail(error.into(), traj));
            }
        }
    }
    Ok(traj)
}
