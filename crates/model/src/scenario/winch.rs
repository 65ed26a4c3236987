//! The `[winch]` table of a scenario, checked key by key into a [`Winch`].

use super::schema::{TetherFile, WinchFile, WinchSetpoint};
use super::{Check, ScenarioError};
use crate::winch::Winch;

/// The winch of `w` driving `tether`, whose paid-out length `tether.length` is the drum's
/// initial one (m).
pub(super) fn build_winch(
    w: &WinchFile,
    tether: &TetherFile,
    c: &Check<'_>,
) -> Result<Winch, ScenarioError> {
    let length = match tether {
        TetherFile::FixedLength(cable) => cable.length,
        TetherFile::LumpedMass(cable) => cable.length,
        other => {
            return Err(c.fail(
                "winch",
                format!(
                    "a winch pays out an elastic cable: needs tether.model = \"fixed-length\" or \"lumped-mass\", not \"{}\"",
                    other.model_name()
                ),
            ));
        }
    };
    let setpoint = match &w.tension {
        WinchSetpoint::Constant(t) => vec![(0.0, c.positive("winch.tension", *t)?)],
        WinchSetpoint::Schedule(rows) => {
            if rows.is_empty() {
                return Err(c.fail("winch.tension", "needs at least one row [t, T]"));
            }
            let mut out: Vec<(f64, f64)> = Vec::new();
            for (i, row) in rows.iter().enumerate() {
                let key = format!("winch.tension[{i}]");
                let &[t, tension] = row.as_slice() else {
                    return Err(c.fail(
                        &key,
                        format!("expected 2 numbers [t (s), T (N)], got {}", row.len()),
                    ));
                };
                let t = c.finite(&key, t)?;
                if let Some((tp, _)) = out.last()
                    && t <= *tp
                {
                    return Err(c.fail(&key, format!("times must increase: {t} s after {tp} s")));
                }
                out.push((t, c.positive(&format!("{key}[1]"), tension)?));
            }
            out
        }
    };
    let length_min = c.non_negative("winch.length_min", w.length_min)?;
    let length_max = c.positive("winch.length_max", w.length_max)?;
    if !(length_min < length && length < length_max) {
        return Err(c.fail(
            "tether.length",
            format!(
                "the drum's initial paid-out length {length} m must lie between winch.length_min = {length_min} m and winch.length_max = {length_max} m"
            ),
        ));
    }
    Ok(Winch {
        radius: c.positive("winch.radius", w.radius)?,
        inertia: c.positive("winch.inertia", w.inertia)?,
        torque_max: c.positive("winch.torque_max", w.torque_max)?,
        speed_max: c.positive("winch.speed_max", w.speed_max)?,
        viscous: c.non_negative("winch.viscous", w.viscous)?,
        coulomb: c.non_negative("winch.coulomb", w.coulomb)?,
        coulomb_speed: c.positive("winch.coulomb_speed", w.coulomb_speed)?,
        length_min,
        length_max,
        kp: c.non_negative("winch.kp", w.kp)?,
        ki: c.non_negative("winch.ki", w.ki)?,
        kd: c.non_negative("winch.kd", w.kd)?,
        derivative_filter: c.positive("winch.derivative_filter", w.derivative_filter)?,
        feedforward: w.feedforward,
        setpoint,
        sensor: w.sensor,
        locked: w.locked,
    })
}
