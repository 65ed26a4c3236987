//! Limits on the work and memory a run may ask for, checked before any of it is done: a
//! setting that would take hours or allocate terabytes is refused with the number and the
//! setting that caused it. Process-wide, so that the command line can raise them once
//! (`--max-steps`, `--max-memory`).

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

/// Default largest number of integration steps (or map iterations) of one run.
pub const DEFAULT_STEPS: f64 = 2e9;
/// Default largest memory one run may allocate for its tables and grids (bytes): 4 GiB.
pub const DEFAULT_BYTES: f64 = 4.0 * 1024.0 * 1024.0 * 1024.0;

static STEPS: AtomicU64 = AtomicU64::new(DEFAULT_STEPS.to_bits());
/// Whether messages name settings by the command line's flags (else the library's keywords).
static FLAGS: AtomicBool = AtomicBool::new(false);
static BYTES: AtomicU64 = AtomicU64::new(DEFAULT_BYTES.to_bits());

/// The largest number of steps a run may take.
pub fn max_steps() -> f64 {
    f64::from_bits(STEPS.load(Ordering::Relaxed))
}

/// The largest memory a run may allocate (bytes).
pub fn max_bytes() -> f64 {
    f64::from_bits(BYTES.load(Ordering::Relaxed))
}

/// Sets the limits for the rest of the process (positive values).
pub fn set(steps: f64, bytes: f64) {
    if steps > 0.0 {
        STEPS.store(steps.to_bits(), Ordering::Relaxed);
    }
    if bytes > 0.0 {
        BYTES.store(bytes.to_bits(), Ordering::Relaxed);
    }
}

/// From now on, messages name settings by the command line's flags (`--max-gap`), not by
/// the library's keywords (`max_gap`): the CLI calls this once at start.
pub fn name_settings_as_flags() {
    FLAGS.store(true, Ordering::Relaxed);
}

/// Whether messages name settings by the command line's flags.
pub fn flag_names() -> bool {
    FLAGS.load(Ordering::Relaxed)
}

/// A setting as messages name it: `--max-gap` for the command line, `max_gap` for the
/// library and Python (`kebab` is the flag's name without its dashes).
pub fn setting(kebab: &str) -> String {
    if FLAGS.load(Ordering::Relaxed) {
        format!("--{kebab}")
    } else {
        kebab.replace('-', "_")
    }
}

/// How to raise a limit: the flag, or the library's call (`set_limits` in Python,
/// `limits::set` in Rust).
fn raise_with(kebab: &str, unit: &str) -> String {
    if FLAGS.load(Ordering::Relaxed) {
        format!("--{kebab}{unit}")
    } else {
        format!(
            "set_limits({}=…){} in Python, limits::set in Rust",
            kebab.replace('-', "_"),
            if unit.is_empty() { "" } else { " (GB)" }
        )
    }
}

/// Checks `steps` (a count, computed in `f64` so that huge values do not wrap) against
/// the limit; `what` names the setting that implies them.
pub fn check_steps(steps: f64, what: &str) -> Result<(), String> {
    let max = max_steps();
    if steps.is_nan() || steps > max {
        return Err(format!(
            "{what} implies {} steps, more than the limit of {} (raise it with {})",
            short(steps),
            short(max),
            raise_with("max-steps", "")
        ));
    }
    Ok(())
}

/// Checks `bytes` against the memory limit; `what` names the setting that implies them.
pub fn check_bytes(bytes: f64, what: &str) -> Result<(), String> {
    let max = max_bytes();
    if bytes.is_nan() || bytes > max {
        return Err(format!(
            "{what} needs {} of memory, more than the limit of {} (raise it with {})",
            size(bytes),
            size(max),
            raise_with("max-memory", " GB")
        ));
    }
    Ok(())
}

/// A count for people: `3.2e12`, `20000`.
fn short(v: f64) -> String {
    if v.abs() < 1e6 {
        format!("{v:.0}")
    } else {
        format!("{v:.2e}")
    }
}

/// A setting's value for a message: as written when it is of ordinary size, in exponent
/// form otherwise (never 300 digits).
pub fn show(v: f64) -> String {
    if v == 0.0 || (1e-4..1e9).contains(&v.abs()) || !v.is_finite() {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// A size for people: `4.0 GB`, `3.1e6 GB`.
fn size(bytes: f64) -> String {
    let gb = bytes / 1e9;
    if gb < 1e4 {
        format!("{gb:.1} GB")
    } else {
        format!("{gb:.2e} GB")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_beyond_the_limit_are_refused_with_the_setting() {
        assert!(check_steps(1e6, "x").is_ok());
        let e = check_steps(1e300, "sim.duration / sim.dt").unwrap_err();
        assert!(
            e.contains("sim.duration / sim.dt") && e.contains("1.00e300"),
            "{e}"
        );
        assert!(check_steps(f64::INFINITY, "x").is_err());
        assert!(check_bytes(f64::NAN, "x").is_err());
        let e = check_bytes(1e15, "the output table").unwrap_err();
        assert!(e.contains("1000000.0 GB") || e.contains("1.00e6 GB"), "{e}");
    }
}
