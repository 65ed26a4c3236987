//! Time-series estimators: nolds's `lyap_r` and `lyap_e` with nolds's defaults, and the
//! native `lyap_series` (the CLI's `lyap-series`), over `tetherlyap_numerics::series`.

use crate::errors::plain;
use numpy::PyReadonlyArray1;
use pyo3::prelude::*;
use pythonize::pythonize;
use std::sync::atomic::{AtomicBool, Ordering};
use tetherlyap_numerics::series::{
    AutoRequest, Cancel, DimCriterion, EckmannSettings, EstimateRequest, LagCriterion, Method,
    SeriesError, eckmann_cancellable, estimate_cancellable,
    nolds::{NoldsR, lyap_r, lyap_r_cancellable},
};

/// The series as a slice (the Python layer passes a C-contiguous float64 array).
fn slice<'a>(py: Python<'_>, x: &'a PyReadonlyArray1<'_, f64>) -> PyResult<&'a [f64]> {
    x.as_slice().map_err(|e| {
        plain(
            py,
            "SeriesError",
            format!("data: {e} (pass a contiguous array)"),
        )
    })
}

fn series_error(py: Python<'_>, e: SeriesError) -> PyErr {
    plain(py, "SeriesError", e)
}

/// Runs an estimate without the GIL, stoppable by Ctrl-C: it runs on a worker thread (its
/// searches ask a flag every few dozen queries) while this, Python's main thread (the only
/// one that runs signal handlers), looks at the signals every 10 ms; the
/// `KeyboardInterrupt` is raised once the estimate has stopped.
fn interruptible<T: Send>(
    py: Python<'_>,
    run: impl FnOnce(&Cancel<'_>) -> Result<T, SeriesError> + Send,
) -> PyResult<T> {
    let stop = AtomicBool::new(false);
    let mut raised: Option<PyErr> = None;
    let r = py.detach(|| {
        std::thread::scope(|scope| {
            let ask = || stop.load(Ordering::Relaxed);
            let worker = scope.spawn(move || run(&Cancel::new(&ask)));
            while !worker.is_finished() {
                std::thread::sleep(std::time::Duration::from_millis(10));
                if raised.is_none()
                    && let Err(e) = Python::attach(|py| py.check_signals())
                {
                    raised = Some(e);
                    stop.store(true, Ordering::Relaxed);
                }
            }
            worker.join()
        })
    });
    if let Some(e) = raised {
        return Err(e);
    }
    match r {
        Ok(r) => r.map_err(|e| series_error(py, e)),
        // A panic of the worker: the guard around every binding reports it.
        Err(p) => std::panic::resume_unwind(p),
    }
}

fn out<'py, T: serde::Serialize>(py: Python<'py>, v: &T) -> PyResult<Bound<'py, PyAny>> {
    pythonize(py, v).map_err(|e| plain(py, "Error", format!("result conversion: {e}")))
}

/// nolds's `lyap_r` before the fit mode and `tau`: settings used, curve, least-squares fit.
#[pyfunction]
#[pyo3(signature = (data, emb_dim, lag, min_tsep, min_neighbors, trajectory_len, fit_offset))]
#[allow(clippy::too_many_arguments)]
pub fn nolds_lyap_r<'py>(
    py: Python<'py>,
    data: PyReadonlyArray1<'py, f64>,
    emb_dim: usize,
    lag: Option<usize>,
    min_tsep: Option<usize>,
    min_neighbors: usize,
    trajectory_len: usize,
    fit_offset: usize,
) -> PyResult<Bound<'py, PyAny>> {
    crate::errors::guard(py, || {
        let x = slice(py, &data)?;
        let s = NoldsR {
            emb_dim,
            lag,
            min_tsep,
            min_neighbors,
            trajectory_len,
            fit_offset,
        };
        let r = interruptible(py, |cancel| lyap_r_cancellable(x, &s, cancel))?;
        out(py, &r)
    })
}

/// Seconds per call of the Rust kernel behind `nolds_lyap_r`, timed inside Rust over
/// `repeats` calls on `data` (for the call-overhead benchmark, benches/peers/python_bindings.py).
#[pyfunction]
#[pyo3(signature = (data, emb_dim, lag, min_tsep, trajectory_len, repeats))]
pub fn kernel_seconds_lyap_r(
    py: Python<'_>,
    data: PyReadonlyArray1<'_, f64>,
    emb_dim: usize,
    lag: Option<usize>,
    min_tsep: Option<usize>,
    trajectory_len: usize,
    repeats: usize,
) -> PyResult<f64> {
    crate::errors::guard(py, || {
        let x = slice(py, &data)?;
        let s = NoldsR {
            emb_dim,
            lag,
            min_tsep,
            trajectory_len,
            ..NoldsR::default()
        };
        let n = repeats.max(1);
        py.detach(|| {
            let start = std::time::Instant::now();
            for _ in 0..n {
                std::hint::black_box(lyap_r(std::hint::black_box(x), &s))?;
            }
            Ok(start.elapsed().as_secs_f64() / n as f64)
        })
        .map_err(|e| series_error(py, e))
    })
}

/// nolds's `lyap_e` (exponents per sample, before dividing by `tau`).
#[pyfunction]
#[pyo3(signature = (data, emb_dim, matrix_dim, min_nb, min_tsep))]
pub fn nolds_lyap_e<'py>(
    py: Python<'py>,
    data: PyReadonlyArray1<'py, f64>,
    emb_dim: usize,
    matrix_dim: usize,
    min_nb: Option<usize>,
    min_tsep: usize,
) -> PyResult<Bound<'py, PyAny>> {
    crate::errors::guard(py, || {
        let x = slice(py, &data)?;
        let s = EckmannSettings::nolds(emb_dim, matrix_dim, min_nb, min_tsep)
            .map_err(|e| series_error(py, e))?;
        let r = interruptible(py, |cancel| eckmann_cancellable(x, &s, cancel))?;
        let d = pythonize(py, &r).map_err(|e| plain(py, "Error", e))?;
        d.set_item("settings", out(py, &s)?)?;
        Ok(d)
    })
}

fn choice<T: Copy>(py: Python<'_>, name: &str, value: &str, known: &[(&str, T)]) -> PyResult<T> {
    known
        .iter()
        .find(|(k, _)| *k == value)
        .map(|(_, v)| *v)
        .ok_or_else(|| {
            let names: Vec<&str> = known.iter().map(|(k, _)| *k).collect();
            plain(
                py,
                "SettingsError",
                format!("{name} = {value:?}: expected one of {}", names.join(", ")),
            )
        })
}

/// Exponents of a series sampled every `dt` seconds: the settings by the library's one
/// policy where not given, then Rosenstein's, Kantz's or Eckmann's method.
#[pyfunction]
#[pyo3(signature = (data, dt, method, emb_dim, lag, theiler, trajectory_len, dim_method,
    lag_method, eps, fit_range, matrix_dim, min_nb, nolds, diagnostics))]
#[allow(clippy::too_many_arguments)]
pub fn lyap_series<'py>(
    py: Python<'py>,
    data: PyReadonlyArray1<'py, f64>,
    dt: f64,
    method: &str,
    emb_dim: Option<usize>,
    lag: Option<usize>,
    theiler: Option<usize>,
    trajectory_len: Option<usize>,
    dim_method: &str,
    lag_method: &str,
    eps: Option<f64>,
    fit_range: Option<(usize, usize)>,
    matrix_dim: Option<usize>,
    min_nb: Option<usize>,
    nolds: bool,
    diagnostics: bool,
) -> PyResult<Bound<'py, PyAny>> {
    crate::errors::guard(py, || {
        let x = slice(py, &data)?;
        let method = Method::from_name(method).ok_or_else(|| {
            plain(
                py,
                "SettingsError",
                format!("method = {method:?}: expected one of rosenstein, kantz, eckmann"),
            )
        })?;
        let req = EstimateRequest {
            method,
            auto: AutoRequest {
                dim: emb_dim,
                lag,
                theiler,
                trajectory_len,
                dim_criterion: choice(
                    py,
                    "dim_method",
                    dim_method,
                    &[
                        ("fnn", DimCriterion::FalseNeighbours),
                        ("cao", DimCriterion::Cao),
                    ],
                )?,
                lag_criterion: choice(
                    py,
                    "lag_method",
                    lag_method,
                    &[
                        ("acf", LagCriterion::Autocorrelation),
                        ("ami", LagCriterion::MutualInformation),
                    ],
                )?,
                cao: false,
                diagnostics,
            },
            eps,
            fit_range,
            matrix_dim,
            min_nb,
            nolds,
        };
        let r = interruptible(py, |cancel| estimate_cancellable(x, dt, &req, cancel))?;
        out(py, &r)
    })
}
