//! Scenarios: a TOML file (or the built-in preset) with `--set` overrides, checked key by
//! key and turned into a model, an initial state, simulation settings and phases.

mod commands;
pub mod commented;
pub mod hover;
pub mod overrides;
pub mod preset;
mod schema;
mod winch;

pub use schema::{
    CABLE_CD_NORMAL, CABLE_CD_TANGENTIAL, CableFile, ConstantTensionFile, ControllerFile,
    DrydenFile, FixedLengthFile, GustFile, InitialFile, LUMPED_DAMPING_RATIO, LumpedMassFile,
    PhaseFile, RotorsFile, ScenarioFile, SensorsFile, SimFile, StraightLineFile, TetherFile,
    TetherKeyError, WinchFile, WinchSetpoint, WindFile,
};

use crate::air::{Dryden, DrydenSpec, Gust, Wind};
use crate::controller::SensorNoise;
use crate::quadrotor::Quadrotor;
use crate::schedule::RotorSchedule;
use crate::simulate::SimSettings;
use crate::tether::{
    ConstantTension, FixedLength, LumpedMass, PaperCatenary, StraightLine, Tether,
};
use crate::vehicle::Environment;
use commands::{build_controller, build_schedule};
use tetherlyap_numerics::Flow;

/// A bad scenario: where (the source and the key) and what was expected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{source_name}: {key}: {message}")]
pub struct ScenarioError {
    /// File path, or `preset NAME`.
    pub source_name: String,
    /// Dotted key (or `toml` for a syntax error).
    pub key: String,
    /// What is wrong.
    pub message: String,
}

/// A named time window of the flight (s): the numerics' [`tetherlyap_numerics::Phase`].
pub use tetherlyap_numerics::Phase;

/// A checked scenario, ready to simulate.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Where it came from.
    pub source_name: String,
    /// The model.
    pub model: Quadrotor,
    /// Initial state (12 values, or 16 with motor lag).
    pub x0: Vec<f64>,
    /// Simulation settings.
    pub sim: SimSettings,
    /// Named phases (clipped to the simulated time).
    pub phases: Vec<Phase>,
    /// What the checks changed and the user should know (phases clipped or dropped).
    pub notes: Vec<String>,
}

impl Scenario {
    /// The built-in `paper` preset (Case 1), checked and built.
    pub fn paper() -> Result<Self, ScenarioError> {
        Self::preset("paper")
    }

    /// A built-in preset by name (`paper`, `paper-flight`), checked and built.
    pub fn preset(name: &str) -> Result<Self, ScenarioError> {
        ScenarioFile::preset(name)?.build(&format!("preset {name}"))
    }

    /// Parses, checks and builds a scenario from TOML text; `source_name` (a path) is
    /// named in every error, with the line for a syntax error.
    pub fn from_toml(text: &str, source_name: &str) -> Result<Self, ScenarioError> {
        ScenarioFile::from_toml(text, source_name)?.build(source_name)
    }
}

impl Default for ScenarioFile {
    /// The paper's values: the `paper` preset (Case 1).
    fn default() -> Self {
        preset::paper()
    }
}

impl ScenarioFile {
    /// The built-in `paper` preset (Case 1) as typed values: the way into a scenario from
    /// Rust code (change its fields, then [`ScenarioFile::build`]).
    pub fn paper() -> Self {
        preset::paper()
    }

    /// A built-in preset by name (`paper`, `paper-flight`) as typed values.
    pub fn preset(name: &str) -> Result<Self, ScenarioError> {
        preset::by_name(name).ok_or_else(|| ScenarioError {
            source_name: format!("preset {name}"),
            key: "preset".into(),
            message: format!("unknown preset; known: {}", preset::NAMES.join(", ")),
        })
    }

    /// Parses TOML text into typed values (nothing checked yet but the types and keys).
    pub fn from_toml(text: &str, source_name: &str) -> Result<Self, ScenarioError> {
        toml::from_str(text).map_err(|e| ScenarioError::from_toml(&e, Some(text), source_name))
    }

    /// Checks every value and builds the runnable scenario; an error names `source_name`
    /// and the dotted key, exactly as for a scenario file.
    pub fn build(&self, source_name: &str) -> Result<Scenario, ScenarioError> {
        build(self, source_name)
    }

    /// The scenario as TOML text, loadable as a scenario file (without comments:
    /// [`commented::commented_toml`] adds units and sources).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a scenario file serialises to TOML")
    }
}

impl ScenarioError {
    /// A TOML error as a scenario error: a `[tether]` table whose keys do not fit its
    /// model ([`TetherKeyError`]) by its dotted key, with the table's line when the text
    /// is known; anything else under the key `toml`, with toml's own report of the place.
    pub fn from_toml(e: &toml::de::Error, text: Option<&str>, source_name: &str) -> Self {
        let msg = e.message();
        if let Some((key, message)) = msg.split_once(": ")
            && key.starts_with("tether.")
            && !key.contains(' ')
        {
            let line = text
                .zip(e.span())
                .map(|(t, span)| t[..span.start.min(t.len())].matches('\n').count() + 1);
            return ScenarioError {
                source_name: source_name.to_string(),
                key: key.to_string(),
                message: match line {
                    Some(l) => format!("{message} (the [tether] table at line {l})"),
                    None => message.to_string(),
                },
            };
        }
        ScenarioError {
            source_name: source_name.to_string(),
            key: "toml".into(),
            message: e.to_string().trim_end().to_string(),
        }
    }
}

struct Check<'a> {
    source_name: &'a str,
}

impl Check<'_> {
    fn fail(&self, key: &str, message: impl Into<String>) -> ScenarioError {
        ScenarioError {
            source_name: self.source_name.to_string(),
            key: key.to_string(),
            message: message.into(),
        }
    }
    fn positive(&self, key: &str, v: f64) -> Result<f64, ScenarioError> {
        if v > 0.0 && v.is_finite() {
            Ok(v)
        } else {
            Err(self.fail(key, format!("expected a positive number, got {v}")))
        }
    }
    fn non_negative(&self, key: &str, v: f64) -> Result<f64, ScenarioError> {
        if v >= 0.0 && v.is_finite() {
            Ok(v)
        } else {
            Err(self.fail(key, format!("expected a number ≥ 0, got {v}")))
        }
    }
    fn finite(&self, key: &str, v: f64) -> Result<f64, ScenarioError> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.fail(key, format!("expected a finite number, got {v}")))
        }
    }
    fn each<const N: usize>(
        &self,
        key: &str,
        v: [f64; N],
        f: fn(&Self, &str, f64) -> Result<f64, ScenarioError>,
    ) -> Result<[f64; N], ScenarioError> {
        for (i, x) in v.iter().enumerate() {
            f(self, &format!("{key}[{i}]"), *x)?;
        }
        Ok(v)
    }
}

fn build(f: &ScenarioFile, source_name: &str) -> Result<Scenario, ScenarioError> {
    let c = Check { source_name };
    let env = f.environment;
    c.non_negative("environment.gravity", env.gravity)?;
    c.positive("environment.air_density", env.air_density)?;
    let vehicle = f.vehicle;
    let v = &vehicle;
    c.positive("vehicle.mass", v.mass)?;
    c.each("vehicle.inertia", v.inertia, Check::positive)?;
    c.positive("vehicle.arm_length", v.arm_length)?;
    c.positive("vehicle.rotor_radius", v.rotor_radius)?;
    c.positive("vehicle.thrust_coefficient", v.thrust_coefficient)?;
    c.non_negative("vehicle.moment_coefficient", v.moment_coefficient)?;
    c.each("vehicle.drag_linear", v.drag_linear, Check::non_negative)?;
    c.each(
        "vehicle.drag_quadratic",
        v.drag_quadratic,
        Check::non_negative,
    )?;
    c.each(
        "vehicle.drag_rotational",
        v.drag_rotational,
        Check::non_negative,
    )?;
    c.non_negative("vehicle.motor_time_constant", v.motor_time_constant)?;
    c.non_negative("vehicle.rpm_min", v.rpm_min)?;
    c.positive("vehicle.rpm_max", v.rpm_max)?;
    if vehicle.rpm_max <= vehicle.rpm_min {
        return Err(c.fail("vehicle.rpm_max", "must exceed vehicle.rpm_min"));
    }
    let tether = build_tether(f, &c, &env)?;
    let wind = build_wind(f, &c)?;

    let (schedule, controller) = match (&f.rotors, &f.controller) {
        (Some(_), Some(_)) => {
            return Err(c.fail(
                "rotors",
                "give either [rotors] (open loop) or [controller] (closed loop), not both",
            ));
        }
        (None, None) => {
            return Err(c.fail(
                "rotors",
                "missing: give [rotors] schedule (open loop) or [controller] (closed loop)",
            ));
        }
        (Some(r), None) => (build_schedule(&r.schedule, &c)?, None),
        (None, Some(k)) => (RotorSchedule::constant(0.0), Some(build_controller(k, &c)?)),
    };
    let sensors = match &f.sensors {
        None => None,
        Some(n) => Some(SensorNoise::new(
            c.non_negative("sensors.position_noise", n.position_noise)?,
            c.non_negative("sensors.attitude_noise", n.attitude_noise)?,
            c.positive("sensors.rate", n.rate)?,
            n.seed,
        )),
    };

    let s = &f.sim;
    let sim = SimSettings {
        duration: c.positive("sim.duration", s.duration)?,
        dt: c.positive("sim.dt", s.dt)?,
        output_dt: c.positive("sim.output_dt", s.output_dt)?,
        integrator: s.integrator,
    };
    if sim.dt > sim.duration {
        return Err(c.fail(
            "sim.dt",
            format!(
                "the step ({} s) is longer than the simulation ({} s)",
                sim.dt, sim.duration
            ),
        ));
    }
    let limit = |key: &str, r: Result<(), String>| r.map_err(|m| c.fail(key, m));
    limit(
        "sim.dt",
        tetherlyap_numerics::limits::check_steps(sim.duration / sim.dt, "sim.duration / sim.dt"),
    )?;
    let ratio = sim.output_dt / sim.dt;
    if (ratio - ratio.round()).abs() > 1e-9 * ratio || ratio.round() < 1.0 {
        return Err(c.fail(
            "sim.output_dt",
            format!(
                "must be a whole multiple of sim.dt ({}), got {}",
                sim.dt, sim.output_dt
            ),
        ));
    }

    if let Some(n) = &f.sensors {
        limit(
            "sensors.rate",
            tetherlyap_numerics::limits::check_bytes(
                n.rate * sim.duration * 48.0,
                "the sensor-noise table (sensors.rate × sim.duration)",
            ),
        )?;
    }
    let mut model = Quadrotor::new(vehicle, env, tether, wind, schedule);
    // The output table: a time, a state, the outputs and a flag per row.
    let row = (8 * (model.dim() + 4) + std::mem::size_of::<crate::quadrotor::Outputs>()) as f64;
    limit(
        "sim.output_dt",
        tetherlyap_numerics::limits::check_bytes(
            (sim.duration / sim.output_dt + 1.0) * row,
            "the output table (sim.duration / sim.output_dt rows)",
        ),
    )?;
    model.controller = controller;
    model.sensors = sensors.map(|n| n.tabulate(sim.duration));
    model.winch = f
        .winch
        .as_ref()
        .map(|w| winch::build_winch(w, &f.tether, &c))
        .transpose()?;
    if f.initial.state.len() != 12 {
        return Err(c.fail(
            "initial.state",
            format!(
                "expected 12 values [x y z φ θ ψ u v w p q r], got {}",
                f.initial.state.len()
            ),
        ));
    }
    for (i, x) in f.initial.state.iter().enumerate() {
        c.finite(&format!("initial.state[{i}]"), *x)?;
    }
    if f.initial.state[4].abs() >= std::f64::consts::FRAC_PI_2 {
        return Err(c.fail(
            "initial.state[4]",
            "θ must lie strictly between −π/2 and π/2 (Euler angles are singular there)",
        ));
    }
    let body: [f64; 12] = f.initial.state[..12]
        .try_into()
        .expect("12 values, checked");
    let x0 = model.initial_state(&body);

    let mut phases: Vec<Phase> = Vec::new();
    let mut notes = Vec::new();
    check_cable_step(&model.tether, &sim, &c, &mut notes)?;
    for (i, p) in f.phase.iter().enumerate() {
        let key = format!("phase[{i}]");
        if !(p.start >= 0.0 && p.end > p.start && p.end.is_finite()) {
            return Err(c.fail(
                &key,
                format!(
                    "`{}`: need 0 ≤ start < end, got {}..{}",
                    p.name, p.start, p.end
                ),
            ));
        }
        if phases.iter().any(|q| q.name == p.name) {
            return Err(c.fail(&key, format!("phase name `{}` used twice", p.name)));
        }
        let end = if p.start >= sim.duration {
            notes.push(format!(
                "phase `{}` ({}..{} s) starts after the simulation ends ({} s): dropped",
                p.name, p.start, p.end, sim.duration
            ));
            continue;
        } else if p.end > sim.duration + 1e-9 {
            notes.push(format!(
                "phase `{}` ({}..{} s) ends after the simulation ({} s): clipped to {}..{} s",
                p.name, p.start, p.end, sim.duration, p.start, sim.duration
            ));
            sim.duration
        } else {
            p.end
        };
        phases.push(Phase {
            name: p.name.clone(),
            start: p.start,
            end,
        });
    }
    Ok(Scenario {
        source_name: source_name.to_string(),
        model,
        x0,
        sim,
        phases,
        notes,
    })
}

fn build_tether(
    f: &ScenarioFile,
    c: &Check<'_>,
    env: &Environment,
) -> Result<Tether, ScenarioError> {
    let g = env.gravity;
    let lambda = |m: &CableFile| -> Result<f64, ScenarioError> {
        Ok(c.positive("tether.density", m.density)?
            * c.positive("tether.section_area", m.section_area)?
            * g)
    };
    Ok(match &f.tether {
        TetherFile::None => Tether::None,
        TetherFile::PaperCatenary(m) => {
            Tether::PaperCatenary(PaperCatenary::new(lambda(m)?).with_ground(env.ground))
        }
        TetherFile::ConstantTension(t) => Tether::ConstantTension(
            ConstantTension::new(lambda(&t.cable)?, c.positive("tether.tension", t.tension)?)
                .with_ground(env.ground),
        ),
        TetherFile::FixedLength(t) => {
            let length = c.positive("tether.length", t.length)?;
            let diameter = (4.0 * t.cable.section_area / std::f64::consts::PI).sqrt();
            if length < diameter {
                return Err(c.fail(
                    "tether.length",
                    format!(
                        "{} m is shorter than the cable's diameter ({diameter:.3e} m): not a cable the model represents",
                        tetherlyap_numerics::limits::show(length)
                    ),
                ));
            }
            Tether::FixedLength(
                FixedLength::new(
                    lambda(&t.cable)?,
                    length,
                    c.positive("tether.stiffness", t.stiffness)?,
                )
                .with_ground(env.ground),
            )
        }
        TetherFile::LumpedMass(t) => {
            if t.nodes == 0 || t.nodes > 500 {
                return Err(c.fail(
                    "tether.nodes",
                    format!("expected 1 to 500 nodes, got {}", t.nodes),
                ));
            }
            let lm = LumpedMass {
                lambda: lambda(&t.cable)?,
                length: c.positive("tether.length", t.length)?,
                stiffness: c.positive("tether.stiffness", t.stiffness)?,
                nodes: t.nodes,
                damping_ratio: c.non_negative("tether.damping_ratio", t.damping_ratio)?,
                cd_normal: c.non_negative("tether.cd_normal", t.cd_normal)?,
                cd_tangential: c.non_negative("tether.cd_tangential", t.cd_tangential)?,
                slack_damping: t.slack_damping,
                gravity: g,
                air_density: env.air_density,
                diameter: (4.0 * t.cable.section_area / std::f64::consts::PI).sqrt(),
                ground: env.ground,
                friction: crate::tether::GroundFriction {
                    transverse: c.non_negative("tether.ground_friction", t.ground_friction)?,
                    axial: c
                        .non_negative("tether.ground_friction_axial", t.ground_friction_axial)?,
                    speed: c.positive("tether.ground_friction_speed", t.ground_friction_speed)?,
                },
            };
            representable(&lm, c)?;
            Tether::LumpedMass(lm)
        }
        TetherFile::StraightLine(t) => Tether::StraightLine(StraightLine {
            lambda: lambda(&t.cable)?,
            length: c.positive("tether.length", t.length)?,
            spring: c.non_negative("tether.spring_constant", t.spring_constant)?,
            damping: c.non_negative("tether.damping_constant", t.damping_constant)?,
        }),
    })
}

/// Refuses a lumped-mass cable beyond what the model represents: segments shorter than
/// the cable is thick (not a slender element), or a stiffness so large that the cable's
/// stretch under its own weight is below what double-precision positions resolve.
fn representable(lm: &LumpedMass, c: &Check<'_>) -> Result<(), ScenarioError> {
    let show = tetherlyap_numerics::limits::show;
    if lm.segment() < lm.diameter {
        return Err(c.fail(
            "tether.length",
            format!(
                "{} m over {} nodes makes segments of {:.3e} m, shorter than the cable's diameter ({:.3e} m): not a cable the lumped-mass model represents (fewer nodes, or a longer cable)",
                show(lm.length),
                lm.nodes,
                lm.segment(),
                lm.diameter
            ),
        ));
    }
    let weight = lm.lambda * lm.length;
    if weight > 0.0 && lm.stiffness > weight / crate::tether::MIN_WEIGHT_STRAIN {
        return Err(c.fail(
            "tether.stiffness",
            format!(
                "EA = {} N stretches the cable by {:.2e} of its length under its own weight ({:.3} N), below the 1e-9 that double-precision positions resolve: the model cannot represent so stiff a cable (EA ≤ {:.3e} N here; for an inextensible cable use tether.model = \"fixed-length\" or \"constant-tension\")",
                show(lm.stiffness),
                weight / lm.stiffness,
                weight,
                weight / crate::tether::MIN_WEIGHT_STRAIN
            ),
        ));
    }
    Ok(())
}

/// Refuses RK4 at a step where the cable's fastest axial mode makes it unstable (the run
/// would escape); notes an SDIRK2 step beyond the scale where its Newton iteration holds.
fn check_cable_step(
    tether: &Tether,
    sim: &SimSettings,
    c: &Check<'_>,
    notes: &mut Vec<String>,
) -> Result<(), ScenarioError> {
    let Tether::LumpedMass(lm) = tether else {
        return Ok(());
    };
    let show = tetherlyap_numerics::limits::show;
    let rate = lm.fastest_rate();
    let friction = if lm.ground && !lm.friction.is_none() {
        lm.friction.rate(lm.gravity)
    } else {
        0.0
    };
    match sim.integrator {
        // RK4 is stable on the negative real axis up to h |λ| = 2.785.
        tetherlyap_numerics::FixedStep::Rk4 if sim.dt * friction > 2.785 => {
            return Err(c.fail(
                "tether.ground_friction_speed",
                format!(
                    "RK4 at sim.dt = {} s is unstable for the ground's friction ramp: μ g / v_c = {}/s needs sim.dt ≤ {:.4e} s; raise tether.ground_friction_speed, or set sim.integrator = \"sdirk2\"",
                    show(sim.dt),
                    show(friction.round()),
                    2.785 / friction
                ),
            ));
        }
        tetherlyap_numerics::FixedStep::Rk4 => {
            let limit = lm.rk4_step_limit();
            if sim.dt > limit {
                return Err(c.fail(
                    "sim.dt",
                    format!(
                        "RK4 at sim.dt = {} s is unstable for this cable: its fastest axial mode ({} segments of {} m taut, EA = {} N) has |λ| = {}/s, and RK4 is stable up to {:.4e} s; set sim.integrator = \"sdirk2\" (implicit and L-stable at any step{}) or sim.dt ≤ {} s",
                        show(sim.dt),
                        lm.nodes + 1,
                        show((lm.segment() * 1e3).round() / 1e3),
                        show(lm.stiffness),
                        show(rate.round()),
                        limit,
                        if tetherlyap_numerics::limits::flag_names() {
                            "; --integrator sdirk2 on the command line"
                        } else {
                            ""
                        },
                        show((limit * 1e5).floor() / 1e5)
                    ),
                ));
            }
        }
        tetherlyap_numerics::FixedStep::Sdirk2 => {
            let scale = crate::tether::SDIRK2_STEP_SCALE;
            if sim.dt * rate > scale {
                notes.push(format!(
                    "sim.dt = {} s is {:.1} times the cable's fastest time scale (1/|λ| = {:.3e} s): SDIRK2's Newton iteration has failed beyond about {scale} on such cables as segments turn slack and taut; sim.dt ≤ {} s is advised if the run fails",
                    show(sim.dt),
                    sim.dt * rate,
                    1.0 / rate,
                    show(((scale / rate) * 1e5).floor() / 1e5)
                ));
            }
        }
    }
    Ok(())
}

fn build_wind(f: &ScenarioFile, c: &Check<'_>) -> Result<Wind, ScenarioError> {
    let w = &f.wind;
    let steady = c.each("wind.steady", w.steady, Check::finite)?;
    let k = c.each("wind.k", w.k, Check::finite)?;
    let gust = match &w.gust {
        None => None,
        Some(g) => Some(Gust {
            start: c.finite("wind.gust.start", g.start)?,
            duration: c.positive("wind.gust.duration", g.duration)?,
            amplitude: c.each("wind.gust.amplitude", g.amplitude, Check::finite)?,
        }),
    };
    let turbulence = match &w.dryden {
        None => None,
        Some(d) => {
            let speed = (steady[0].powi(2) + steady[1].powi(2) + steady[2].powi(2)).sqrt();
            let spec = DrydenSpec {
                w20: c.non_negative("wind.dryden.w20", d.w20)?,
                altitude: c.positive("wind.dryden.altitude", d.altitude)?,
                airspeed: match d.airspeed {
                    Some(a) => c.positive("wind.dryden.airspeed", a)?,
                    None => speed.max(1.0),
                },
                seed: w.seed,
            };
            let span = f.sim.duration.max(0.0) + 1.0;
            tetherlyap_numerics::limits::check_bytes(
                Dryden::bytes(&spec, span),
                "the Dryden grid (wind.dryden.airspeed and sim.duration)",
            )
            .map_err(|m| c.fail("wind.dryden", m))?;
            Some(Dryden::generate(spec, span).aligned_with(steady))
        }
    };
    Ok(Wind {
        steady,
        k,
        gust,
        turbulence,
    })
}
