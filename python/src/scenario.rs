//! The tethered model: a scenario (a preset or TOML, with overrides checked as the CLI's
//! `--set`), its simulation as numpy columns, its stability analysis and its trim.

use crate::errors::{obj, plain, raise, simulation};
use crate::interrupt::Signals;
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use pythonize::pythonize;
use tetherlyap_model::analysis::clv::{ClvSettings, flight_clv};
use tetherlyap_model::analysis::{AnalysisError, AnalysisSettings, analyze_keeping};
use tetherlyap_model::scenario::overrides::Override;
use tetherlyap_model::scenario::{Scenario as Built, ScenarioError, ScenarioFile};
use tetherlyap_model::simulate::{TRAJECTORY_COLUMNS, Trajectory, simulate as run_sim};
use tetherlyap_model::trim::{equilibrium_altitude, hover_rpm};

/// Where overrides come from, in messages.
const ORIGIN: &str = "Scenario.set";

/// A scenario as pickled: the base's kind, its name or text, its source, the overrides.
type State = (String, String, String, Vec<(String, Py<PyAny>)>);

/// Where a scenario's text comes from.
#[derive(Clone)]
enum Base {
    Preset(String),
    Toml { text: String, source: String },
}

/// A scenario: a preset or a TOML scenario file, with overrides at dotted keys. A value:
/// `with_set` returns a new scenario and leaves this one as it was. It keeps its checked
/// file (the base with every override applied), so that a set costs one override's
/// application and check whatever came before, and one override per key (a key set
/// again replaces its earlier value, which the later one overwrites anyway).
#[pyclass(module = "tetherlyap._core", frozen, from_py_object)]
#[derive(Clone)]
pub struct Scenario {
    base: Base,
    file: ScenarioFile,
    overrides: Vec<Override>,
}

fn scenario_error(py: Python<'_>, e: ScenarioError) -> PyErr {
    raise(
        py,
        "ScenarioError",
        e.to_string(),
        &[
            ("key", obj(py, e.key.clone())),
            ("source", obj(py, e.source_name.clone())),
        ],
    )
}

/// A Python value as a TOML value (bool, int, float, str, or a list or dict of them).
fn toml_value(py: Python<'_>, key: &str, v: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    if let Ok(b) = v.extract::<bool>() {
        return Ok(toml::Value::Boolean(b));
    }
    if let Ok(i) = v.extract::<i64>() {
        return Ok(toml::Value::Integer(i));
    }
    if let Ok(f) = v.extract::<f64>() {
        return Ok(toml::Value::Float(f));
    }
    if let Ok(s) = v.extract::<String>() {
        return Ok(toml::Value::String(s));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut t = toml::Table::new();
        for (k, item) in d.iter() {
            let k: String = k.extract()?;
            let sub = format!("{key}.{k}");
            t.insert(k, toml_value(py, &sub, &item)?);
        }
        return Ok(toml::Value::Table(t));
    }
    if let Ok(items) = v.try_iter() {
        let mut out = Vec::new();
        for item in items {
            out.push(toml_value(py, key, &item?)?);
        }
        return Ok(toml::Value::Array(out));
    }
    Err(plain(
        py,
        "ScenarioError",
        format!(
            "{key}: cannot use a value of type {} (expected a number, bool, string, or a list or dict of them)",
            v.get_type().name()?
        ),
    ))
}

impl Scenario {
    /// Where the scenario came from (`preset NAME` or the file).
    fn source_name(&self) -> String {
        match &self.base {
            Base::Preset(n) => format!("preset {n}"),
            Base::Toml { source, .. } => source.clone(),
        }
    }

    /// The base scenario, checked.
    fn from_base(base: Base) -> Result<Self, ScenarioError> {
        let file = match &base {
            Base::Preset(name) => ScenarioFile::preset(name)?,
            Base::Toml { text, source } => ScenarioFile::from_toml(text, source)?,
        };
        let s = Self {
            base,
            file,
            overrides: Vec::new(),
        };
        s.build()?;
        Ok(s)
    }

    /// This scenario with `sets` applied together (in order), then checked.
    fn with(&self, sets: Vec<Override>) -> Result<Self, ScenarioError> {
        let source = self.source_name();
        let file = ScenarioFile::from_table_with(self.file.to_table(), &source, &sets, ORIGIN)?;
        file.build(&source)?;
        let mut overrides = self.overrides.clone();
        for o in sets {
            overrides.retain(|old| old.key != o.key);
            overrides.push(o);
        }
        Ok(Self {
            base: self.base.clone(),
            file,
            overrides,
        })
    }

    /// Checks and builds the scenario.
    pub fn build(&self) -> Result<Built, ScenarioError> {
        self.file.build(&self.source_name())
    }

    fn built(&self, py: Python<'_>) -> PyResult<Built> {
        self.build().map_err(|e| scenario_error(py, e))
    }
}

#[pymethods]
impl Scenario {
    /// The paper's Case 1 (the `paper` preset).
    #[staticmethod]
    fn paper(py: Python<'_>) -> PyResult<Self> {
        crate::errors::guard(py, || Self::preset(py, "paper"))
    }

    /// A built-in preset by name (`paper`, `paper-flight`).
    #[staticmethod]
    fn preset(py: Python<'_>, name: &str) -> PyResult<Self> {
        crate::errors::guard(py, || {
            Self::from_base(Base::Preset(name.to_string())).map_err(|e| scenario_error(py, e))
        })
    }

    /// A scenario from TOML text; `source` is named in errors.
    #[staticmethod]
    #[pyo3(signature = (text, source = "<string>"))]
    fn from_toml_text(py: Python<'_>, text: &str, source: &str) -> PyResult<Self> {
        crate::errors::guard(py, || {
            Self::from_base(Base::Toml {
                text: text.to_string(),
                source: source.to_string(),
            })
            .map_err(|e| scenario_error(py, e))
        })
    }

    /// A new scenario: this one with each `(key, value)` of `sets` at its dotted key,
    /// applied together and then checked (as a scenario file's values); this one is left
    /// as it was.
    fn with_sets(&self, py: Python<'_>, sets: Vec<(String, Bound<'_, PyAny>)>) -> PyResult<Self> {
        crate::errors::guard(py, || {
            let sets = sets
                .iter()
                .map(|(k, v)| Ok(Override::new(k.as_str(), toml_value(py, k, v)?)))
                .collect::<PyResult<Vec<_>>>()?;
            self.with(sets).map_err(|e| scenario_error(py, e))
        })
    }

    /// The scenario, overrides applied, as TOML text (a loadable scenario file).
    fn to_toml(&self, py: Python<'_>) -> PyResult<String> {
        crate::errors::guard(py, || Ok(self.file.to_toml()))
    }

    /// What makes the scenario again (pickling): the base's kind (`preset` or `toml`),
    /// its name or text, its source, and the overrides in order.
    fn state(&self, py: Python<'_>) -> PyResult<State> {
        crate::errors::guard(py, || {
            let (kind, data, source) = match &self.base {
                Base::Preset(n) => ("preset", n.clone(), String::new()),
                Base::Toml { text, source } => ("toml", text.clone(), source.clone()),
            };
            Ok((kind.into(), data, source, self.overrides(py)?))
        })
    }

    /// The scenario that [`Scenario::state`] describes.
    #[staticmethod]
    fn from_state(
        py: Python<'_>,
        kind: &str,
        data: &str,
        source: &str,
        overrides: Vec<(String, Bound<'_, PyAny>)>,
    ) -> PyResult<Self> {
        crate::errors::guard(py, || {
            let base = match kind {
                "preset" => Base::Preset(data.to_string()),
                _ => Base::Toml {
                    text: data.to_string(),
                    source: source.to_string(),
                },
            };
            let s = Self::from_base(base).map_err(|e| scenario_error(py, e))?;
            let sets = overrides
                .iter()
                .map(|(k, v)| Ok(Override::new(k.as_str(), toml_value(py, k, v)?)))
                .collect::<PyResult<Vec<_>>>()?;
            s.with(sets).map_err(|e| scenario_error(py, e))
        })
    }

    /// Where the scenario came from (`preset NAME` or the file).
    #[getter]
    fn source(&self) -> String {
        self.source_name()
    }

    /// The overrides set, one per key, as `(key, value)` pairs in the order last set.
    #[getter]
    fn overrides(&self, py: Python<'_>) -> PyResult<Vec<(String, Py<PyAny>)>> {
        crate::errors::guard(py, || {
            self.overrides
                .iter()
                .map(|o| {
                    let v = pythonize(py, &o.value).map_err(|e| plain(py, "Error", e))?;
                    Ok((o.key.clone(), v.unbind()))
                })
                .collect()
        })
    }

    /// Names of the phases, with start and end (s).
    #[getter]
    fn phases(&self, py: Python<'_>) -> PyResult<Vec<(String, f64, f64)>> {
        crate::errors::guard(py, || {
            Ok(self
                .built(py)?
                .phases
                .iter()
                .map(|p| (p.name.clone(), p.start, p.end))
                .collect())
        })
    }

    fn __repr__(&self) -> String {
        let sets: Vec<String> = self
            .overrides
            .iter()
            .map(|o| format!("{} = {}", o.key, o.value))
            .collect();
        format!("Scenario({}; {})", self.source_name(), sets.join(", "))
    }
}

/// A trajectory as numpy columns (the CLI's `trajectory.csv`), events and summary.
fn trajectory<'py>(py: Python<'py>, t: &Trajectory, s: &Built) -> PyResult<Bound<'py, PyDict>> {
    let cols = PyDict::new(py);
    for (k, name) in TRAJECTORY_COLUMNS.iter().enumerate() {
        let col: Vec<f64> = (0..t.t.len()).map(|i| t.value(i, k)).collect();
        cols.set_item(*name, col.into_pyarray(py))?;
    }
    let on_ground: Vec<bool> = t.on_ground.clone();
    cols.set_item("on_ground", on_ground.into_pyarray(py))?;
    let d = PyDict::new(py);
    d.set_item("columns", cols)?;
    d.set_item(
        "events",
        pythonize(py, &t.events).map_err(|e| plain(py, "Error", e))?,
    )?;
    let summary = t.summary(&s.model);
    d.set_item(
        "summary",
        pythonize(py, &summary).map_err(|e| plain(py, "Error", e))?,
    )?;
    d.set_item("source", &s.source_name)?;
    d.set_item("notes", PyList::new(py, &s.notes)?)?;
    Ok(d)
}

/// Simulates a scenario: columns as numpy arrays, events, summary.
#[pyfunction]
pub fn simulate<'py>(py: Python<'py>, scenario: &Scenario) -> PyResult<Bound<'py, PyDict>> {
    crate::errors::guard(py, || {
        let s = scenario.built(py)?;
        // A scenario is Send, not Sync (its tether caches its last solve): moved in and out.
        let (s, r, mut signals) = py.detach(move || {
            let mut signals = Signals::default();
            let r = run_sim(&s.model, &s.x0, &s.sim, &mut signals);
            (s, r, signals)
        });
        if let Some(e) = signals.take() {
            return Err(e);
        }
        match r {
            Ok(t) => trajectory(py, &t, &s),
            Err(f) => {
                let partial = trajectory(py, &f.partial, &s)?;
                Err(simulation(py, &f.error, Some(partial.into_any().unbind())))
            }
        }
    })
}

/// The stability analysis of a scenario: spectra of the airborne flight and each phase.
#[pyfunction]
#[pyo3(signature = (scenario, tau = 0.1, exponents = None, tangents = "auto", clv = false, clv_span = 3.0))]
pub fn analyze<'py>(
    py: Python<'py>,
    scenario: &Scenario,
    tau: f64,
    exponents: Option<usize>,
    tangents: &str,
    clv: bool,
    clv_span: f64,
) -> PyResult<Bound<'py, PyAny>> {
    crate::errors::guard(py, || {
        let s = scenario.built(py)?;
        let tangents = tangents
            .parse()
            .map_err(|e: String| raise(py, "SettingsError", e, &[]))?;
        let settings = AnalysisSettings {
            tau,
            exponents,
            tangents,
            ..Default::default()
        };
        let (s, r, vectors, mut signals) = py.detach(move || {
            let mut signals = Signals::default();
            let r = analyze_keeping(&s, &settings, &mut signals);
            let vectors = match (&r, clv) {
                (Ok(a), true) => Some(flight_clv(
                    &s,
                    a,
                    tau,
                    &ClvSettings { span: clv_span },
                    &mut signals,
                )),
                _ => None,
            };
            (s, r, vectors, signals)
        });
        if let Some(e) = signals.take() {
            return Err(e);
        }
        let vectors = match vectors.transpose() {
            Ok(v) => v,
            Err(e) => {
                return Err(match &e {
                    AnalysisError::Lyapunov { failure, .. } => {
                        crate::errors::numerical(py, &failure.error, None)
                    }
                    AnalysisError::Settings(n) => crate::errors::numerical(py, n, None),
                    other => raise(py, "AnalysisError", other.to_string(), &[]),
                });
            }
        };
        let record = |a: &tetherlyap_model::analysis::Analysis| -> PyResult<Bound<'py, PyAny>> {
            let d = pythonize(py, a).map_err(|e| plain(py, "Error", e))?;
            // Each window's convergence history (the CLI's history CSVs): `t` from the
            // window's start (s), `values` the running channel exponents.
            let history = |w: &tetherlyap_model::analysis::WindowResult| -> PyResult<Py<PyAny>> {
                Ok(match w.channel_spectrum() {
                    Some(sp) => pythonize(py, &sp.history)
                        .map_err(|e| plain(py, "Error", e))?
                        .unbind(),
                    None => py.None(),
                })
            };
            d.set_item("history", history(&a.flight)?)?;
            let phases = d.get_item("phases")?;
            for (i, w) in a.phases.iter().enumerate() {
                phases.get_item(i)?.set_item("history", history(w)?)?;
            }
            d.set_item("trajectory", trajectory(py, &a.trajectory, &s)?)?;
            d.set_item("scenario", &s.source_name)?;
            if let Some(v) = &vectors {
                d.set_item("clv", pythonize(py, v).map_err(|e| plain(py, "Error", e))?)?;
            }
            Ok(d)
        };
        match r {
            Ok(a) => record(&a),
            Err(f) => {
                let partial = f
                    .partial
                    .as_deref()
                    .map(record)
                    .transpose()?
                    .map(Bound::unbind);
                Err(match &f.error {
                    AnalysisError::Simulation(e) => simulation(py, e, partial),
                    AnalysisError::Lyapunov { failure, window } => {
                        let err = crate::errors::numerical(py, &failure.error, partial);
                        let msg = format!("window `{window}`: {}", failure.error);
                        let _ = err.value(py).setattr("window", window);
                        let _ = err.value(py).setattr("args", (msg,));
                        err
                    }
                    AnalysisError::Settings(e) => crate::errors::numerical(py, e, partial),
                    other => {
                        let mut attrs = Vec::new();
                        if let Some(p) = partial {
                            attrs.push(("partial", p));
                        }
                        raise(py, "AnalysisError", other.to_string(), &attrs)
                    }
                })
            }
        }
    })
}

/// The vertical trim above the winch: the hover rotor speed at `altitude` (m), or the
/// equilibrium altitude at `rpm`.
#[pyfunction]
#[pyo3(signature = (scenario, altitude = None, rpm = None))]
pub fn trim<'py>(
    py: Python<'py>,
    scenario: &Scenario,
    altitude: Option<f64>,
    rpm: Option<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    crate::errors::guard(py, || {
        let s = scenario.built(py)?;
        let p = match (altitude, rpm) {
            (Some(h), None) => hover_rpm(&s.model, h),
            (None, Some(n)) => equilibrium_altitude(&s.model, n),
            _ => {
                return Err(plain(
                    py,
                    "SettingsError",
                    "trim: give exactly one of altitude (m) or rpm",
                ));
            }
        }
        .map_err(|e| plain(py, "TrimError", e))?;
        let d = pythonize(py, &p).map_err(|e| plain(py, "Error", e))?;
        d.set_item("tether", s.model.tether.name())?;
        d.set_item(
            "cable_unstretched",
            obj(py, s.model.tether.unstretched_length()),
        )?;
        Ok(d)
    })
}
