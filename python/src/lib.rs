//! `tetherlyap._core`: the Python extension, thin conversions over the numerics and model
//! crates (numpy arrays in, plain dicts and numpy arrays out, the library's errors as the
//! exceptions of `tetherlyap.errors`). The GIL is released during every computation, and
//! long runs stop on Ctrl-C. The public, documented API is the `tetherlyap` package
//! around it.

use pyo3::prelude::*;

mod envelope;
mod errors;
mod flight;
mod interrupt;
mod scenario;
mod series;
mod sweep;
mod systems;

/// The extension module.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(series::nolds_lyap_r, m)?)?;
    m.add_function(wrap_pyfunction!(series::nolds_lyap_e, m)?)?;
    m.add_function(wrap_pyfunction!(series::kernel_seconds_lyap_r, m)?)?;
    m.add_function(wrap_pyfunction!(series::lyap_series, m)?)?;
    m.add_function(wrap_pyfunction!(systems::lyapunov_spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(systems::clv, m)?)?;
    m.add_function(wrap_pyfunction!(systems::max_exponent, m)?)?;
    m.add_class::<scenario::Scenario>()?;
    m.add_function(wrap_pyfunction!(scenario::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::analyze, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::trim, m)?)?;
    m.add_function(wrap_pyfunction!(flight::read_ulog, m)?)?;
    m.add_function(wrap_pyfunction!(flight::log_format, m)?)?;
    m.add_function(wrap_pyfunction!(flight::log_from_columns, m)?)?;
    m.add_function(wrap_pyfunction!(flight::read_csv_columns, m)?)?;
    // Names defined once, in the core.
    m.add(
        "PRESETS",
        tetherlyap_model::scenario::preset::NAMES.to_vec(),
    )?;
    m.add("CHANNELS", tetherlyap_flightlog::CHANNELS.to_vec())?;
    m.add_function(wrap_pyfunction!(flight::log_stability, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::run_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(envelope::run_envelope, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::read_sweep_folder, m)?)?;
    m.add_function(wrap_pyfunction!(panic_through_the_guard, m)?)?;
    m.add_function(wrap_pyfunction!(set_limits, m)?)?;
    m.add_function(wrap_pyfunction!(limits, m)?)?;
    Ok(())
}

/// Sets the process-wide limits on one run's work and memory (those given; `None` keeps
/// one): integration steps, and bytes for tables and grids.
#[pyfunction]
#[pyo3(signature = (max_steps = None, max_bytes = None))]
fn set_limits(py: Python<'_>, max_steps: Option<f64>, max_bytes: Option<f64>) -> PyResult<()> {
    errors::guard(py, || {
        for (name, v) in [("max_steps", max_steps), ("max_memory", max_bytes)] {
            if let Some(v) = v
                && !(v > 0.0 && v.is_finite())
            {
                return Err(errors::plain(
                    py,
                    "SettingsError",
                    format!("{name} = {v}: expected a positive number"),
                ));
            }
        }
        tetherlyap_numerics::limits::set(max_steps.unwrap_or(0.0), max_bytes.unwrap_or(0.0));
        Ok(())
    })
}

/// The limits in force: `(max_steps, max_bytes)`.
#[pyfunction]
fn limits() -> (f64, f64) {
    (
        tetherlyap_numerics::limits::max_steps(),
        tetherlyap_numerics::limits::max_bytes(),
    )
}

/// Panics inside the guard every binding runs in: the test that no panic reaches Python
/// as pyo3's `PanicException` (it must arrive as `tetherlyap.errors.InternalError`).
#[pyfunction]
fn panic_through_the_guard(py: Python<'_>) -> PyResult<()> {
    errors::guard(py, || panic!("a deliberate panic (the guard's test)"))
}
