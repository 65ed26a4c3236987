//! Lyapunov spectra of built-in systems and TOML system files (paths or text), and the
//! two-trajectory check, over `tetherlyap_numerics::system_file`.

use crate::errors::{numerical, obj, plain};
use crate::interrupt::Signals;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use pythonize::pythonize;
use tetherlyap_numerics::clv::{Clv, ClvConfig, ClvFailure};
use tetherlyap_numerics::system_file::{
    self as systems, LoadedSystem, Method, RunRequest, load, load_text,
};
use tetherlyap_numerics::{Failure, InitialFrame, IntegratorConfig, SpectrumConfig};

/// A built-in name, a path, or the text of a system file (anything with a newline).
fn load_system(py: Python<'_>, system: &str, params: Vec<(String, f64)>) -> PyResult<LoadedSystem> {
    let r = if system.contains('\n') {
        load_text(system, "<string>", &params)
    } else {
        load(system, &params)
    };
    r.map_err(|e| plain(py, "SystemFileError", e))
}

/// Run settings: the system's defaults where not given.
#[derive(Clone)]
pub struct Run {
    frame: InitialFrame,
    time: Option<f64>,
    transient: Option<f64>,
    dt: Option<f64>,
    tau: Option<f64>,
    exponents: Option<usize>,
    batches: usize,
    integrator: Method,
}

fn plan(
    py: Python<'_>,
    sys: &LoadedSystem,
    r: &Run,
    x0: Option<Vec<f64>>,
) -> PyResult<(SpectrumConfig, IntegratorConfig, Vec<f64>)> {
    let request = RunRequest {
        transient: r.transient,
        time: r.time,
        tau: r.tau,
        dt: r.dt,
        exponents: r.exponents,
        method: r.integrator,
    };
    let planned = systems::plan(sys.kind, &sys.defaults, &request)
        .map_err(|e| plain(py, "SettingsError", format!("integrator: {e}")))?;
    let mut cfg = planned.cfg;
    cfg.batches = r.batches;
    cfg.initial_frame = r.frame.clone();
    let integ = planned.integ;
    let x0 = x0.unwrap_or_else(|| sys.x0.clone());
    Ok((cfg, integ, x0))
}

#[allow(clippy::too_many_arguments)]
fn run_settings(
    py: Python<'_>,
    time: Option<f64>,
    transient: Option<f64>,
    dt: Option<f64>,
    tau: Option<f64>,
    exponents: Option<usize>,
    batches: usize,
    integrator: &str,
    rtol: f64,
    atol: f64,
    frame: (&str, u64),
) -> PyResult<Run> {
    let frame = match frame {
        ("auto", seed) => InitialFrame::Auto { seed },
        ("identity", _) => InitialFrame::Identity,
        ("random", seed) => InitialFrame::Random { seed },
        (other, _) => {
            return Err(plain(
                py,
                "SettingsError",
                format!("frame = {other:?}: expected \"auto\", \"identity\" or \"random\""),
            ));
        }
    };
    let integrator = match integrator {
        "rk4" => Method::Rk4,
        "sdirk2" => Method::Sdirk2,
        "dopri5" => Method::Dopri5 { rtol, atol },
        other => {
            return Err(plain(
                py,
                "SettingsError",
                format!("integrator = {other:?}: expected \"rk4\", \"sdirk2\" or \"dopri5\""),
            ));
        }
    };
    Ok(Run {
        frame,
        time,
        transient,
        dt,
        tau,
        exponents,
        batches,
        integrator,
    })
}

fn failure(py: Python<'_>, f: Failure) -> PyErr {
    let partial = f
        .partial
        .and_then(|p| pythonize(py, &*p).ok().map(|b| b.unbind()));
    numerical(py, &f.error, partial)
}

/// A loaded system, its run settings, initial state and result.
type Planned<T> = (LoadedSystem, SpectrumConfig, Vec<f64>, T);

/// Loads the system, plans the run, and runs `f` without the GIL, interruptible.
fn compute<T: Send>(
    py: Python<'_>,
    system: &str,
    params: Vec<(String, f64)>,
    run: &Run,
    x0: Option<Vec<f64>>,
    f: impl FnOnce(
        &LoadedSystem,
        &SpectrumConfig,
        &IntegratorConfig,
        &[f64],
        &mut Signals,
    ) -> Result<T, Failure>
    + Send,
) -> PyResult<Planned<T>> {
    compute_with(py, system, params, run, x0, f, failure)
}

/// [`compute`] for any failure type, turned into an exception by `to_err`.
fn compute_with<T: Send, E: Send>(
    py: Python<'_>,
    system: &str,
    params: Vec<(String, f64)>,
    run: &Run,
    x0: Option<Vec<f64>>,
    f: impl FnOnce(
        &LoadedSystem,
        &SpectrumConfig,
        &IntegratorConfig,
        &[f64],
        &mut Signals,
    ) -> Result<T, E>
    + Send,
    to_err: impl FnOnce(Python<'_>, E) -> PyErr,
) -> PyResult<Planned<T>> {
    let sys = load_system(py, system, params)?;
    let (cfg, integ, x0) = plan(py, &sys, run, x0)?;
    let mut signals = Signals::default();
    let r = py.detach(|| f(&sys, &cfg, &integ, &x0, &mut signals));
    if let Some(e) = signals.take() {
        return Err(e);
    }
    let v = r.map_err(|f| to_err(py, f))?;
    Ok((sys, cfg, x0, v))
}

/// A CLV record with its rows: `t`, `states` (rows × n), `vectors` (rows × K × n, the
/// Python side turns it to rows × n × K), `log_growth` (rows × K).
fn clv_record<'py>(py: Python<'py>, c: &Clv) -> PyResult<Bound<'py, PyAny>> {
    let d = pythonize(py, c).map_err(|e| plain(py, "Error", e))?;
    let (n, k) = (c.n, c.k);
    let rows =
        |v: &[f64], w: usize| -> Vec<Vec<f64>> { v.chunks(w.max(1)).map(|r| r.to_vec()).collect() };
    d.set_item("t", c.rows.t.clone())?;
    d.set_item("states", rows(&c.rows.states, n))?;
    let vectors: Vec<Vec<Vec<f64>>> = c
        .rows
        .vectors
        .chunks(n * k)
        .map(|r| r.chunks(n).map(|v| v.to_vec()).collect())
        .collect();
    d.set_item("vectors", vectors)?;
    d.set_item("log_growth", rows(&c.rows.log_growth, k))?;
    Ok(d)
}

/// Covariant Lyapunov vectors (Ginelli) along the window of a spectrum run.
#[pyfunction]
#[pyo3(signature = (system, params, x0, time, transient, dt, tau, exponents, integrator,
    rtol, atol, forward, backward, seed, frame = "auto", frame_seed = 1))]
#[allow(clippy::too_many_arguments)]
pub fn clv<'py>(
    py: Python<'py>,
    system: &str,
    params: Vec<(String, f64)>,
    x0: Option<Vec<f64>>,
    time: Option<f64>,
    transient: Option<f64>,
    dt: Option<f64>,
    tau: Option<f64>,
    exponents: Option<usize>,
    integrator: &str,
    rtol: f64,
    atol: f64,
    forward: Option<f64>,
    backward: Option<f64>,
    seed: u64,
    frame: &str,
    frame_seed: u64,
) -> PyResult<Bound<'py, PyAny>> {
    crate::errors::guard(py, || {
        let run = run_settings(
            py,
            time,
            transient,
            dt,
            tau,
            exponents,
            20,
            integrator,
            rtol,
            atol,
            (frame, frame_seed),
        )?;
        let (sys, _, x0, c) = compute_with(
            py,
            system,
            params,
            &run,
            x0,
            |sys, c, i, x0, obs| {
                let cfg = ClvConfig {
                    spectrum: c.clone(),
                    forward,
                    backward,
                    vectors: true,
                    seed,
                    ..ClvConfig::default()
                };
                sys.clv(&cfg, i, x0, obs)
            },
            |py, f: ClvFailure| {
                let partial = f
                    .partial
                    .and_then(|p| clv_record(py, &p).ok().map(|b| b.unbind()));
                numerical(py, &f.error, partial)
            },
        )?;
        let d = clv_record(py, &c)?;
        d.set_item("system", &sys.name)?;
        d.set_item("vars", &sys.vars)?;
        d.set_item("x0", x0)?;
        Ok(d)
    })
}

/// The Lyapunov spectrum of a system by the discrete QR method.
#[pyfunction]
#[pyo3(signature = (system, params, x0, time, transient, dt, tau, exponents, batches,
    integrator, rtol, atol, frame = "auto", frame_seed = 1))]
#[allow(clippy::too_many_arguments)]
pub fn lyapunov_spectrum<'py>(
    py: Python<'py>,
    system: &str,
    params: Vec<(String, f64)>,
    x0: Option<Vec<f64>>,
    time: Option<f64>,
    transient: Option<f64>,
    dt: Option<f64>,
    tau: Option<f64>,
    exponents: Option<usize>,
    batches: usize,
    integrator: &str,
    rtol: f64,
    atol: f64,
    frame: &str,
    frame_seed: u64,
) -> PyResult<Bound<'py, PyAny>> {
    crate::errors::guard(py, || {
        let run = run_settings(
            py,
            time,
            transient,
            dt,
            tau,
            exponents,
            batches,
            integrator,
            rtol,
            atol,
            (frame, frame_seed),
        )?;
        let (sys, cfg, x0, s) = compute(py, system, params, &run, x0, |sys, c, i, x0, obs| {
            sys.spectrum(c, i, x0, obs)
        })?;
        let d = pythonize(py, &s).map_err(|e| plain(py, "Error", e))?;
        // The convergence history (the CLI's --history CSV).
        d.set_item(
            "history",
            pythonize(py, &s.history).map_err(|e| plain(py, "Error", e))?,
        )?;
        d.set_item("system", &sys.name)?;
        d.set_item("vars", &sys.vars)?;
        d.set_item("x0", x0)?;
        d.set_item("time", cfg.time)?;
        d.set_item("transient", cfg.transient)?;
        d.set_item("tau", cfg.tau)?;
        Ok(d)
    })
}

/// The maximal exponent by the two-trajectory method (an independent check of the
/// spectrum's first exponent).
#[pyfunction]
#[pyo3(signature = (system, params, x0, time, transient, dt, tau, batches, integrator,
    rtol, atol))]
#[allow(clippy::too_many_arguments)]
pub fn max_exponent<'py>(
    py: Python<'py>,
    system: &str,
    params: Vec<(String, f64)>,
    x0: Option<Vec<f64>>,
    time: Option<f64>,
    transient: Option<f64>,
    dt: Option<f64>,
    tau: Option<f64>,
    batches: usize,
    integrator: &str,
    rtol: f64,
    atol: f64,
) -> PyResult<Bound<'py, PyAny>> {
    crate::errors::guard(py, || {
        let run = run_settings(
            py,
            time,
            transient,
            dt,
            tau,
            None,
            batches,
            integrator,
            rtol,
            atol,
            ("auto", tetherlyap_numerics::engine::DEFAULT_FRAME_SEED),
        )?;
        let (sys, _, x0, m) = compute(py, system, params, &run, x0, |sys, c, i, x0, obs| {
            sys.max_exponent(c, i, x0, obs)
        })?;
        let d = PyDict::new(py);
        d.set_item("system", &sys.name)?;
        d.set_item("value", m.value)?;
        d.set_item("stderr", m.stderr)?;
        d.set_item("time", m.time)?;
        d.set_item("steps", m.steps)?;
        d.set_item(
            "history",
            pythonize(py, &m.history).map_err(|e| plain(py, "Error", e))?,
        )?;
        d.set_item("x0", obj(py, x0))?;
        Ok(d.into_any())
    })
}
