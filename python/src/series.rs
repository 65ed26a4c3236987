//! Time-series estimators: nolds's `lyap_r` and `lyap_e` with nolds's defaults, and the
//! native `lyap_series` (the CLI's `lyap-series`), over `tetherlyap_numerics::series`.

use crate::errors::plain;
use numpy::PyReadonlyArray1;
use pyo3::prelude::*;
use pythonize::pythonize;
use tetherlyap_numerics::series::{
    AutoRequest, DimCriterion, EckmannSettings, EstimateRequest, LagCriterion, Method, SeriesError,
    eckmann, estimate,
    nolds::{NoldsR, lyap_r},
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
        let r = py
            .detach(|| lyap_r(x, &s))
            .map_err(|e| series_error(py, e))?;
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
        let r = py
            .detach(|| eckmann(x, &s))
            .map_err(|e| series_error(py, e))?;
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
        let r = py
            .detach(|| estimate(x, dt, &req))
            .map_err(|e| series_error(py, e))?;
        out(py, &r)
    })
}
