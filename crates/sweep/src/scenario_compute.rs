//! Sweep points on a scenario: `analyze` (the airborne window's spectrum, channel
//! exponents and optionally a Δγ), `trim` or `simulate`. Keys under `analyze.` or `trim.`
//! set the computation (`analyze.tau`, `trim.altitude`, `trim.rpm`); every other key is a
//! scenario override. `lambda1`, `sum` and the channels are those of the airborne flight,
//! or of the phase named by `base.window`. `analyze.hover_altitude = H` flies each point as an open-loop hover
//! re-trimmed for its own model: the rotors at the speed that holds H, from rest at H, the
//! whole run as the phase `hover`; `analyze.hover_rpm = N` hovers at the equilibrium
//! altitude of rotor speed N (the paper's Figs. 12 and 14).

/// Why a point's scenario cannot be built.
#[derive(Debug, Clone, thiserror::Error)]
pub enum PointError {
    /// An override or the scenario is invalid.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// No hover trim for `analyze.hover_altitude` or `analyze.hover_rpm`.
    #[error("{setting}: {error}")]
    Trim {
        /// The setting that asked for the trim.
        setting: &'static str,
        /// Why there is none.
        error: TrimError,
    },
    /// A setting of the computation is wrong.
    #[error("{0}")]
    Setting(String),
}

use super::{BaseSource, Compute, ComputeKind, Sweep, SweepError};
use tetherlyap_model::analysis::{Analysis, AnalysisSettings, DeltaGamma, WindowResult, analyze};
use tetherlyap_model::quadrotor::CHANNEL_NAMES;
use tetherlyap_model::scenario::ScenarioError;
use tetherlyap_model::scenario::hover::open_loop_hover;
use tetherlyap_model::scenario::overrides::Override;
use tetherlyap_model::scenario::{Scenario, ScenarioFile};
use tetherlyap_model::simulate::{Event, simulate};
use tetherlyap_model::trim::{TrimError, equilibrium_altitude, hover_rpm};
use tetherlyap_numerics::Flow;

/// A scenario computation for sweep points.
#[derive(Debug, Clone)]
pub struct ScenarioCompute {
    table: toml::Table,
    source_name: String,
    kind: ComputeKind,
    delta_gamma: Option<(String, String)>,
    /// The phase whose spectrum is reported (`None`: the airborne flight).
    window: Option<String>,
    /// Where the overrides come from (the sweep file), in messages.
    origin: String,
}

impl ScenarioCompute {
    /// The computation of `sweep` (a preset or scenario base), checked on its first point
    /// so that a bad base or fixed override fails before any point runs.
    pub fn new(sweep: &Sweep) -> Result<Self, SweepError> {
        let (table, source_name) = match &sweep.base {
            BaseSource::Preset(name) => {
                let file = ScenarioFile::preset(name)
                    .map_err(|e| SweepError::new("sweep", "base.preset", e.message.clone()))?;
                (file.to_table(), format!("preset {name}"))
            }
            BaseSource::Scenario { path, text } => {
                let shown = path.display().to_string();
                let table = toml::from_str(text).map_err(|e: toml::de::Error| {
                    SweepError::new(&shown, "toml", e.to_string().trim_end())
                })?;
                (table, shown)
            }
            BaseSource::System { .. } => {
                return Err(SweepError::new(
                    &sweep.source_name,
                    "base.system",
                    "a system is computed by `lyap`, not on a scenario",
                ));
            }
        };
        let c = Self {
            table,
            source_name,
            kind: sweep.compute,
            delta_gamma: sweep.delta_gamma.clone(),
            window: sweep.window.clone(),
            origin: sweep.source_name.clone(),
        };
        c.scenario(&sweep.overrides(0))
            .map_err(|e| SweepError::new(&sweep.source_name, "first point", e))?;
        Ok(c)
    }

    /// The scenario file with the scenario overrides among `overrides`, and the
    /// computation's own settings (`analyze.*`, `trim.*`) by key.
    fn split(
        &self,
        overrides: &[Override],
    ) -> Result<(ScenarioFile, Vec<(String, f64)>), PointError> {
        let (own, rest): (Vec<&Override>, Vec<&Override>) = overrides
            .iter()
            .partition(|o| o.key.starts_with("analyze.") || o.key.starts_with("trim."));
        let mut settings = Vec::new();
        for o in own {
            let allowed: &[&str] = match self.kind {
                ComputeKind::Analyze => &[
                    "analyze.tau",
                    "analyze.exponents",
                    "analyze.hover_altitude",
                    "analyze.hover_rpm",
                ],
                ComputeKind::Trim => &["trim.altitude", "trim.rpm"],
                _ => &[],
            };
            if !allowed.contains(&o.key.as_str()) {
                return Err(PointError::Setting(format!(
                    "{}: unknown setting for compute = \"{}\" (known: {})",
                    o.key,
                    kind_name(self.kind),
                    if allowed.is_empty() {
                        "none".to_string()
                    } else {
                        allowed.join(", ")
                    }
                )));
            }
            let v = o.number().map_err(PointError::Setting)?;
            settings.push((o.key.clone(), v));
        }
        let rest: Vec<Override> = rest.into_iter().cloned().collect();
        let f = ScenarioFile::from_table_with(
            self.table.clone(),
            &self.source_name,
            &rest,
            &self.origin,
        )?;
        Ok((f, settings))
    }

    /// The scenario of a point with `overrides` (a hover re-trimmed for the point's own
    /// model with `analyze.hover_altitude` or `analyze.hover_rpm`), and the settings.
    pub fn scenario_at(
        &self,
        overrides: &[Override],
    ) -> Result<(Scenario, Vec<(String, f64)>), PointError> {
        let (f, settings) = self.split(overrides)?;
        let setting = |k: &str| settings.iter().find(|(n, _)| n == k).map(|(_, v)| *v);
        let s = f.build(&self.source_name)?;
        let s = match (
            setting("analyze.hover_altitude"),
            setting("analyze.hover_rpm"),
        ) {
            (None, None) => s,
            (Some(h), None) => {
                let p = hover_rpm(&s.model, h).map_err(|error| PointError::Trim {
                    setting: "analyze.hover_altitude",
                    error,
                })?;
                open_loop_hover(f, &[(0.0, [p.rpm; 4])], h, "hover", 0.0, &self.source_name)?
            }
            (None, Some(n)) => {
                let p = equilibrium_altitude(&s.model, n).map_err(|error| PointError::Trim {
                    setting: "analyze.hover_rpm",
                    error,
                })?;
                open_loop_hover(
                    f,
                    &[(0.0, [n; 4])],
                    p.altitude,
                    "hover",
                    0.0,
                    &self.source_name,
                )?
            }
            (Some(_), Some(_)) => {
                return Err(PointError::Setting(
                    "give analyze.hover_altitude or analyze.hover_rpm, not both".into(),
                ));
            }
        };
        Ok((s, settings))
    }

    /// Checks a point's overrides and settings (a failed trim is the point's result, not
    /// a bad sweep), and that the phases `base.window` and `base.delta_gamma` name exist,
    /// so that a misspelt name fails before any point is computed.
    fn scenario(&self, overrides: &[Override]) -> Result<(), String> {
        let (s, settings) = match self.scenario_at(overrides) {
            Ok(found) => found,
            Err(PointError::Trim { .. }) => return Ok(()),
            Err(e) => return Err(e.to_string()),
        };
        let phases: Vec<&str> = s.phases.iter().map(|p| p.name.as_str()).collect();
        let named = self.window.iter().map(|w| ("base.window", w)).chain(
            self.delta_gamma
                .iter()
                .flat_map(|(a, b)| [("base.delta_gamma", a), ("base.delta_gamma", b)]),
        );
        for (key, name) in named {
            if !phases.contains(&name.as_str()) {
                return Err(format!(
                    "{key}: no phase `{name}` in the scenario (its phases: {})",
                    if phases.is_empty() {
                        "none".to_string()
                    } else {
                        phases.join(", ")
                    }
                ));
            }
        }
        if let Some((_, k)) = settings.iter().find(|(k, _)| k == "analyze.exponents") {
            exponent_count(*k, s.model.dim())?;
        }
        if self.kind == ComputeKind::Trim {
            let n = settings
                .iter()
                .filter(|(k, _)| k.starts_with("trim."))
                .count();
            if n != 1 {
                return Err(
                    "compute = \"trim\" needs exactly one of trim.altitude (m) or trim.rpm, in base.set or an axis"
                        .into(),
                );
            }
        }
        Ok(())
    }
}

/// The analysed phase `name`; the message names the sweep `key` that asked and the phases.
fn phase<'a>(an: &'a Analysis, name: &str, key: &str) -> Result<&'a WindowResult, String> {
    an.phases.iter().find(|w| w.name == name).ok_or_else(|| {
        let names: Vec<&str> = an.phases.iter().map(|w| w.name.as_str()).collect();
        format!("{key}: no phase `{name}` (phases: {})", names.join(", "))
    })
}

/// `analyze.exponents` as a count from 1 to the model's `n` states.
fn exponent_count(k: f64, n: usize) -> Result<usize, String> {
    if k.fract() == 0.0 && k >= 1.0 && k <= n as f64 {
        Ok(k as usize)
    } else {
        Err(format!(
            "analyze.exponents = {k}: expected a whole number from 1 to {n} (the model's states)"
        ))
    }
}

/// A quantity and its standard error, as the columns `q` and `q_stderr`.
fn with_stderr(names: &[&str]) -> Vec<String> {
    names
        .iter()
        .flat_map(|q| [q.to_string(), format!("{q}_stderr")])
        .collect()
}

fn kind_name(k: ComputeKind) -> &'static str {
    match k {
        ComputeKind::Analyze => "analyze",
        ComputeKind::Lyap => "lyap",
        ComputeKind::Trim => "trim",
        ComputeKind::Simulate => "simulate",
    }
}

impl Compute for ScenarioCompute {
    fn columns(&self) -> Vec<String> {
        let mut c: Vec<String> = match self.kind {
            ComputeKind::Analyze => with_stderr(&["lambda1", "sum"]),
            ComputeKind::Trim => ["altitude", "rpm", "thrust", "tension", "cable_length"]
                .map(String::from)
                .to_vec(),
            _ => Vec::new(),
        };
        match self.kind {
            ComputeKind::Analyze => {
                let gammas: Vec<String> =
                    CHANNEL_NAMES.iter().map(|k| format!("gamma_{k}")).collect();
                c.extend(with_stderr(
                    &gammas.iter().map(String::as_str).collect::<Vec<_>>(),
                ));
                c.extend(["lift_off", "airborne_end", "max_tension", "dt"].map(String::from));
                if self.delta_gamma.is_some() {
                    c.extend(CHANNEL_NAMES.iter().map(|k| format!("dgamma_{k}")));
                }
            }
            ComputeKind::Simulate => c.extend(
                [
                    "lift_off",
                    "touchdown",
                    "max_tension",
                    "final_x",
                    "final_y",
                    "final_z",
                ]
                .map(String::from),
            ),
            _ => {}
        }
        c
    }

    fn run(&self, overrides: &[Override]) -> Result<Vec<f64>, String> {
        let (s, settings) = self.scenario_at(overrides).map_err(|e| e.to_string())?;
        let setting = |k: &str| settings.iter().find(|(n, _)| n == k).map(|(_, v)| *v);
        match self.kind {
            ComputeKind::Analyze => {
                let tau = setting("analyze.tau").unwrap_or(AnalysisSettings::default().tau);
                let exponents = setting("analyze.exponents")
                    .map(|k| exponent_count(k, s.model.dim()))
                    .transpose()?;
                let an = analyze(
                    &s,
                    &AnalysisSettings {
                        tau,
                        exponents,
                        ..Default::default()
                    },
                    &mut (),
                )
                .map_err(|e| e.to_string())?;
                let window = match &self.window {
                    None => &an.flight,
                    Some(name) => phase(&an, name, "base.window")?,
                };
                let (Some(sp), Some(ch)) = (&window.spectrum, window.channel_spectrum()) else {
                    return Err(format!(
                        "window `{}` has no airborne part: no spectrum",
                        window.name
                    ));
                };
                let mut q = vec![sp.exponents[0], sp.stderr[0], sp.sum, sp.sum_stderr];
                // With fewer than six exponents the other channels do not exist: NaN.
                for k in 0..CHANNEL_NAMES.len() {
                    q.push(ch.unsorted.get(k).copied().unwrap_or(f64::NAN));
                    q.push(ch.unsorted_stderr.get(k).copied().unwrap_or(f64::NAN));
                }
                let max_tension = an.trajectory.summary(&s.model).max_tension;
                // The mean step of the window's run (s): the step taken.
                let dt = sp.time / sp.steps.max(1) as f64;
                q.extend([an.airborne.0, an.airborne.1, max_tension, dt]);
                if let Some((a, b)) = &self.delta_gamma {
                    let key = "base.delta_gamma";
                    let d = DeltaGamma::between(phase(&an, a, key)?, phase(&an, b, key)?)
                        .ok_or_else(|| format!("Δγ({a}, {b}): a phase has no airborne part"))?;
                    q.extend(
                        CHANNEL_NAMES
                            .iter()
                            .map(|k| d.channels_percent.get(*k).copied().unwrap_or(f64::NAN)),
                    );
                }
                Ok(q)
            }
            ComputeKind::Trim => {
                let t = match (setting("trim.altitude"), setting("trim.rpm")) {
                    (Some(h), None) => hover_rpm(&s.model, h),
                    (None, Some(n)) => equilibrium_altitude(&s.model, n),
                    _ => return Err("give exactly one of trim.altitude or trim.rpm".into()),
                }
                .map_err(|e| e.to_string())?;
                Ok(vec![t.altitude, t.rpm, t.thrust, t.tension, t.cable_length])
            }
            ComputeKind::Simulate => {
                let traj =
                    simulate(&s.model, &s.x0, &s.sim, &mut ()).map_err(|f| f.error.to_string())?;
                let event = |want: fn(&Event) -> Option<f64>| {
                    traj.events.iter().find_map(want).unwrap_or(f64::NAN)
                };
                let last = traj.states.last().ok_or("no output rows")?;
                Ok(vec![
                    event(|e| match e {
                        Event::LiftOff(t) => Some(*t),
                        _ => None,
                    }),
                    event(|e| match e {
                        Event::Touchdown(t) => Some(*t),
                        _ => None,
                    }),
                    traj.summary(&s.model).max_tension,
                    last[0],
                    last[1],
                    last[2],
                ])
            }
            ComputeKind::Lyap => Err("compute = \"lyap\" runs on a system".into()),
        }
    }

    fn step_note(&self, overrides: &[Override]) -> Option<String> {
        if self.kind != ComputeKind::Analyze {
            return None;
        }
        let (f, settings) = self.split(overrides).ok()?;
        let tau = settings
            .iter()
            .find(|(k, _)| k == "analyze.tau")
            .map_or(AnalysisSettings::default().tau, |(_, v)| *v);
        let dt = f.sim.dt;
        let used = tetherlyap_numerics::integrate::step_within(dt, tau);
        let show = tetherlyap_numerics::limits::show;
        ((used - dt).abs() > 1e-12 * dt).then(|| {
            format!(
                "sim.dt = {} s does not divide the re-orthonormalisation interval {} s: the analysis steps at about {} s (the `dt` column is the mean step taken)",
                show(dt),
                show(tau),
                show(used)
            )
        })
    }
}
