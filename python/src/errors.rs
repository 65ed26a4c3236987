//! Library errors as the Python exceptions of `tetherlyap.errors`, with the library's
//! messages and their fields as attributes (`.t`, `.state`, `.key`, `.offset`, …).

use pyo3::BoundObject;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use tetherlyap_model::simulate::SimError;
use tetherlyap_numerics::NumericalError;

/// An exception of class `class` (in `tetherlyap.errors`) with `message` and attributes.
pub fn raise(py: Python<'_>, class: &str, message: String, attrs: &[(&str, Py<PyAny>)]) -> PyErr {
    let make = || -> PyResult<PyErr> {
        let cls = py.import("tetherlyap.errors")?.getattr(class)?;
        let kwargs = PyDict::new(py);
        for (k, v) in attrs {
            kwargs.set_item(*k, v)?;
        }
        let obj = cls.call((message.clone(),), Some(&kwargs))?;
        Ok(PyErr::from_value(obj))
    };
    make().unwrap_or_else(|e| e)
}

/// A Python object from anything convertible.
pub fn obj<'py, T: IntoPyObject<'py>>(py: Python<'py>, v: T) -> Py<PyAny> {
    match v.into_pyobject(py) {
        Ok(b) => b.into_any().unbind(),
        Err(_) => py.None(),
    }
}

/// The time and state a numerical failure carries, where it has them.
pub fn numerical_fields(e: &NumericalError) -> (Option<f64>, Option<Vec<f64>>) {
    match e.time_and_state() {
        Some((t, state)) => (Some(t), Some(state.to_vec())),
        None => (None, None),
    }
}

/// `NumericalError` (or `KeyboardInterrupt`'s stand-in, `Interrupted`) for an engine
/// error; `partial` is what the run finished.
pub fn numerical(py: Python<'_>, e: &NumericalError, partial: Option<Py<PyAny>>) -> PyErr {
    let (t, state) = numerical_fields(e);
    let class = match e {
        NumericalError::Interrupted { .. } => "Interrupted",
        NumericalError::Setting { .. }
        | NumericalError::StateLength { .. }
        | NumericalError::NonFiniteInitial { .. }
        | NumericalError::ExponentCount { .. }
        | NumericalError::TimeTooShort { .. }
        | NumericalError::FrameLength { .. }
        | NumericalError::RtolBelowPrecision { .. }
        | NumericalError::WorkLimit(_) => "SettingsError",
        _ => "NumericalError",
    };
    let mut attrs = vec![("t", obj(py, t)), ("state", obj(py, state))];
    if let Some(p) = partial {
        attrs.push(("partial", p));
    }
    raise(py, class, e.to_string(), &attrs)
}

/// `NumericalError` for a failed simulation, with its time, state and the rows finished.
pub fn simulation(py: Python<'_>, e: &SimError, partial: Option<Py<PyAny>>) -> PyErr {
    let (t, state) = match e {
        SimError::Numerical(n) => return numerical(py, n, partial),
        SimError::SingularEuler { t, state, .. } | SimError::Tether { t, state, .. } => {
            (Some(*t), Some(state.clone()))
        }
    };
    let mut attrs = vec![("t", obj(py, t)), ("state", obj(py, state))];
    if let Some(p) = partial {
        attrs.push(("partial", p));
    }
    raise(py, "NumericalError", e.to_string(), &attrs)
}

/// A plain error of `class` with the library's message.
pub fn plain(py: Python<'_>, class: &str, e: impl std::fmt::Display) -> PyErr {
    raise(py, class, e.to_string(), &[])
}

/// Runs a binding's body so that no Rust panic crosses into Python: a panic (a bug of
/// ours) becomes `tetherlyap.errors.InternalError` with its message and location, which
/// `except Exception` catches, instead of pyo3's `PanicException` (a `BaseException`).
pub fn guard<T>(py: Python<'_>, body: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(body)) {
        Ok(result) => result,
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic without a message".into());
            Err(raise(
                py,
                "InternalError",
                format!("internal error (a bug of tetherlyap; please report it): {what}"),
                &[],
            ))
        }
    }
}
