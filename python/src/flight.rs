//! Flight logs: a PX4 ULog file or logged columns on an even grid, and the per-phase,
//! per-channel stability the CLI's `flightlog` reports.

use crate::errors::{obj, plain, raise};
use numpy::{IntoPyArray, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use pythonize::pythonize;
use tetherlyap_flightlog::table::{NonFinite, read_columns_with};
use tetherlyap_flightlog::ulog::{self, UlogError};
use tetherlyap_flightlog::{CHANNELS, FlightLog, detect_phases, phase_stability};
use tetherlyap_flightlog::{LogFormat, dataflash, flights, log_start, longest, tlog};
use tetherlyap_numerics::Phase;

fn ulog_error(py: Python<'_>, e: &UlogError) -> PyErr {
    let offset = match e {
        UlogError::CorruptDefinitions { offset, .. } => Some(*offset),
        _ => None,
    };
    raise(
        py,
        "LogError",
        e.to_string(),
        &[("offset", obj(py, offset))],
    )
}

fn log_dict<'py>(py: Python<'py>, log: &FlightLog) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("t", log.t.clone().into_pyarray(py))?;
    for (name, c) in CHANNELS.iter().zip(&log.channels) {
        d.set_item(*name, c.clone().into_pyarray(py))?;
    }
    d.set_item("dt", log.dt())?;
    Ok(d)
}

/// Reads a PX4 ULog file onto an even grid: `t` and the six channels as numpy arrays,
/// with what was damaged, skipped or dropped. A damaged file is refused (a `LogError`
/// with the byte `offset`) unless `allow_truncated`.
/// What the file at `path` holds by its content: `ulog`, `dataflash` or `csv`.
#[pyfunction]
pub fn log_format(path: std::path::PathBuf) -> &'static str {
    LogFormat::detect(&path).as_str()
}

#[pyfunction]
#[pyo3(signature = (path, dt = None, max_gap = None, allow_truncated = false, flight = None))]
pub fn read_ulog<'py>(
    py: Python<'py>,
    path: std::path::PathBuf,
    dt: Option<f64>,
    max_gap: Option<f64>,
    allow_truncated: bool,
    flight: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    crate::errors::guard(py, || {
        let shown = path.display().to_string();
        for (name, v) in [("dt", dt), ("max_gap", max_gap)] {
            if let Some(v) = v
                && !(v > 0.0 && v.is_finite())
            {
                return Err(plain(
                    py,
                    "SettingsError",
                    format!("{name} = {v}: expected a positive time in seconds"),
                ));
            }
        }
        let format = LogFormat::detect(&path);
        let f = py
            .detach(|| match format {
                LogFormat::Dataflash => dataflash::read_flight(&path).map(|d| d.samples),
                LogFormat::Tlog => tlog::read_flight(&path).map(|d| d.samples),
                _ => ulog::read(&path),
            })
            .map_err(|e| ulog_error(py, &e))?;
        if !allow_truncated {
            // A DataFlash log resynchronises past garbage, as pymavlink does (`.skipped`).
            if let Some(d) = f.skipped.first().filter(|_| format == LogFormat::Ulog) {
                return Err(raise(
                    py,
                    "LogError",
                    format!(
                        "{shown}: {} damaged record(s), the first: {}; allow_truncated=True skips them and reads on",
                        f.skipped.len(),
                        d.what
                    ),
                    &[("offset", obj(py, d.offset))],
                ));
            }
            if let Some(d) = &f.damage {
                return Err(raise(
                    py,
                    "LogError",
                    format!(
                        "{shown}: {} ({} of {} bytes read); allow_truncated=True uses the data before it",
                        d.what, d.offset, f.bytes
                    ),
                    &[("offset", obj(py, d.offset))],
                ));
            }
        }
        // The flights, as the CLI's --flight: the longest (the first of equals) by default.
        let all = flights(&f, max_gap);
        let chosen = match flight {
            Some(n) if n == 0 || n > all.len() => {
                return Err(plain(
                    py,
                    "SettingsError",
                    format!(
                        "flight = {n}: {shown} holds {} flight(s), numbered from 1",
                        all.len()
                    ),
                ));
            }
            Some(n) => Some(n),
            None => longest(&all),
        };
        let made = match chosen {
            Some(n) => FlightLog::from_flight(&f, &all[n - 1], dt, max_gap),
            None => FlightLog::from_ulog(&f, dt, max_gap),
        };
        let (log, origin) = made.map_err(|e| {
            raise(
                py,
                "LogError",
                format!("{shown}: {e}"),
                &[("offset", py.None())],
            )
        })?;
        let d = log_dict(py, &log)?;
        d.set_item("source", shown)?;
        d.set_item("time_origin", origin)?;
        let damage = |x: &ulog::Damage| -> PyResult<Bound<'py, PyDict>> {
            let e = PyDict::new(py);
            e.set_item("offset", x.offset)?;
            e.set_item("what", &x.what)?;
            Ok(e)
        };
        d.set_item("damage", f.damage.as_ref().map(damage).transpose()?)?;
        let skipped = f.skipped.iter().map(damage).collect::<PyResult<Vec<_>>>()?;
        d.set_item("skipped", PyList::new(py, skipped)?)?;
        d.set_item("non_finite_dropped", f.non_finite)?;
        let first = log_start(&f);
        let listed = all
            .iter()
            .map(|x| {
                let e = PyDict::new(py);
                e.set_item("start", x.start - first)?;
                e.set_item("end", x.end - first)?;
                e.set_item("duration", x.duration())?;
                e.set_item("samples", x.samples)?;
                Ok(e)
            })
            .collect::<PyResult<Vec<_>>>()?;
        d.set_item("flights", PyList::new(py, listed)?)?;
        d.set_item("flight", chosen)?;
        Ok(d)
    })
}

/// The columns read from a CSV file (numpy arrays) and the lines of the rows left out.
type CsvColumns<'py> = (Vec<Bound<'py, numpy::PyArray1<f64>>>, Vec<usize>);

/// Named numeric columns of a CSV file, read by the library's reader (the CLI's): the
/// columns in the order of `names` and the lines of the rows left out (with
/// `drop_non_finite`); an error names the file, the line and the column.
#[pyfunction]
#[pyo3(signature = (path, names, drop_non_finite = false))]
pub fn read_csv_columns<'py>(
    py: Python<'py>,
    path: std::path::PathBuf,
    names: Vec<String>,
    drop_non_finite: bool,
) -> PyResult<CsvColumns<'py>> {
    crate::errors::guard(py, || {
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        let mode = if drop_non_finite {
            NonFinite::DropRow
        } else {
            NonFinite::Refuse
        };
        let c = read_columns_with(&path, &names, mode)
            .map_err(|e| raise(py, "LogError", e.to_string(), &[("offset", py.None())]))?;
        Ok((
            c.cols.into_iter().map(|v| v.into_pyarray(py)).collect(),
            c.dropped,
        ))
    })
}

/// Logged columns (`t` and x, y, z, φ, θ, ψ) onto an even grid (`dt`: resample).
#[pyfunction]
#[pyo3(signature = (t, channels, dt = None, max_gap = None))]
pub fn log_from_columns<'py>(
    py: Python<'py>,
    t: PyReadonlyArray1<'py, f64>,
    channels: Vec<PyReadonlyArray1<'py, f64>>,
    dt: Option<f64>,
    max_gap: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    crate::errors::guard(py, || {
        let t = t.as_slice().map_err(|e| plain(py, "LogError", e))?;
        let cols = channels
            .iter()
            .map(|c| c.as_slice().map_err(|e| plain(py, "LogError", e)))
            .collect::<PyResult<Vec<_>>>()?;
        let Ok(cols) = <[&[f64]; 6]>::try_from(cols) else {
            return Err(plain(
                py,
                "LogError",
                "expected six channels: x, y, z, phi, theta, psi",
            ));
        };
        let log = FlightLog::from_columns(t, cols, dt, max_gap)
            .map_err(|e| raise(py, "LogError", e.to_string(), &[("offset", py.None())]))?;
        log_dict(py, &log)
    })
}

/// Per-phase, per-channel stability of an evenly sampled log: `phases` as
/// `(name, start, end)` (s), with `detect` adding the phases found in the altitude.
#[pyfunction]
#[pyo3(signature = (t, channels, phases, detect))]
pub fn log_stability<'py>(
    py: Python<'py>,
    t: PyReadonlyArray1<'py, f64>,
    channels: Vec<PyReadonlyArray1<'py, f64>>,
    phases: Vec<(String, f64, f64)>,
    detect: bool,
) -> PyResult<Bound<'py, PyDict>> {
    crate::errors::guard(py, || {
        let t = t.as_slice().map_err(|e| plain(py, "LogError", e))?.to_vec();
        let cols = channels
            .iter()
            .map(|c| {
                c.as_slice()
                    .map(<[f64]>::to_vec)
                    .map_err(|e| plain(py, "LogError", e))
            })
            .collect::<PyResult<Vec<_>>>()?;
        let Ok(channels) = <[Vec<f64>; 6]>::try_from(cols) else {
            return Err(plain(
                py,
                "LogError",
                "expected six channels: x, y, z, phi, theta, psi",
            ));
        };
        if t.len() < 10 || channels.iter().any(|c| c.len() != t.len()) {
            return Err(plain(
                py,
                "LogError",
                format!(
                    "expected at least 10 samples, with every channel as long as t ({})",
                    t.len()
                ),
            ));
        }
        let log = FlightLog { t, channels };
        let (t0, t1) = (log.t[0], log.t[log.t.len() - 1]);
        let mut list: Vec<(String, f64, f64)> = phases;
        let mut detection = None;
        if detect {
            match detect_phases(&log.t, &log.channels[2]) {
                Ok(found) => list.extend(found.into_iter().map(|p| (p.name, p.start, p.end))),
                Err(why) => detection = Some(why.to_string()),
            }
        }
        if list.is_empty() {
            list.push(("all".into(), t0, t1));
        }
        let phases: Vec<Phase> = list
            .iter()
            .map(|(name, a, b)| Phase {
                name: name.clone(),
                start: *a,
                end: *b,
            })
            .collect();
        // The library's rule (at least MIN_PHASE_SAMPLES samples), as the CLI applies it.
        let results = py
            .detach(|| phase_stability(&log, &phases))
            .map_err(|e| plain(py, "SettingsError", e))?;
        let dt = log.dt();
        let out = PyDict::new(py);
        let phase_list = PyList::empty(py);
        for ((name, a, b), r) in list.iter().zip(&results) {
            let p = PyDict::new(py);
            p.set_item("name", name)?;
            p.set_item("start", a)?;
            p.set_item("end", b)?;
            let ch = PyDict::new(py);
            for (key, c) in CHANNELS.iter().zip(r) {
                let v = pythonize(py, c).map_err(|e| plain(py, "Error", e))?;
                v.set_item("lyapunov", obj(py, c.lyapunov(dt)))?;
                ch.set_item(*key, v)?;
            }
            p.set_item("channels", ch)?;
            phase_list.append(p)?;
        }
        out.set_item("phases", phase_list)?;
        out.set_item("dt", dt)?;
        out.set_item("phase_detection_failed", detection)?;
        Ok(out)
    })
}
