//! The rotor commands of a scenario: the open-loop `[rotors]` schedule or the
//! `[controller]` (gains with their defaults, setpoints), checked key by key.

use super::schema::ControllerFile;
use super::{Check, ScenarioError};
use crate::controller::{CascadePid, Gains, Setpoints, Waypoint};
use crate::schedule::RotorSchedule;

pub(super) fn build_schedule(
    rows_in: &[Vec<f64>],
    c: &Check<'_>,
) -> Result<RotorSchedule, ScenarioError> {
    let mut rows: Vec<(f64, [f64; 4])> = Vec::new();
    if rows_in.is_empty() {
        return Err(c.fail(
            "rotors.schedule",
            "needs at least one row [t, rpm1, rpm2, rpm3, rpm4]",
        ));
    }
    for (i, row) in rows_in.iter().enumerate() {
        let key = format!("rotors.schedule[{i}]");
        if row.len() != 5 {
            return Err(c.fail(
                &key,
                format!(
                    "expected 5 numbers [t, rpm1, rpm2, rpm3, rpm4], got {}",
                    row.len()
                ),
            ));
        }
        let t = c.finite(&key, row[0])?;
        if let Some((tp, _)) = rows.last()
            && t <= *tp
        {
            return Err(c.fail(&key, format!("times must increase: {t} s after {tp} s")));
        }
        let mut rpm = [0.0; 4];
        for k in 0..4 {
            rpm[k] = c.non_negative(&format!("{key}[{}]", k + 1), row[k + 1])?;
        }
        rows.push((t, rpm));
    }
    Ok(RotorSchedule::new(rows))
}

pub(super) fn build_controller(
    k: &ControllerFile,
    c: &Check<'_>,
) -> Result<CascadePid, ScenarioError> {
    let d = Gains::default();
    let gain = |key: &str, v: Option<[f64; 3]>, def: [f64; 3]| {
        c.each(
            &format!("controller.{key}"),
            v.unwrap_or(def),
            Check::non_negative,
        )
    };
    let gains = Gains {
        position_kp: gain("position_kp", k.position_kp, d.position_kp)?,
        position_ki: gain("position_ki", k.position_ki, d.position_ki)?,
        position_kd: gain("position_kd", k.position_kd, d.position_kd)?,
        integral_limit: gain("integral_limit", k.integral_limit, d.integral_limit)?,
        attitude_kp: gain("attitude_kp", k.attitude_kp, d.attitude_kp)?,
        attitude_ki: gain("attitude_ki", k.attitude_ki, d.attitude_ki)?,
        attitude_kd: gain("attitude_kd", k.attitude_kd, d.attitude_kd)?,
        max_tilt: c.positive("controller.max_tilt", k.max_tilt.unwrap_or(d.max_tilt))?,
    };
    if gains.max_tilt >= std::f64::consts::FRAC_PI_2 {
        return Err(c.fail("controller.max_tilt", "must be below π/2"));
    }
    if k.setpoints.is_empty() {
        return Err(c.fail(
            "controller.setpoints",
            "needs at least one row [t, x, y, z, ψ]",
        ));
    }
    let mut rows: Vec<Waypoint> = Vec::new();
    for (i, row) in k.setpoints.iter().enumerate() {
        let key = format!("controller.setpoints[{i}]");
        if row.len() != 5 {
            return Err(c.fail(
                &key,
                format!("expected 5 numbers [t, x, y, z, ψ], got {}", row.len()),
            ));
        }
        for (j, v) in row.iter().enumerate() {
            c.finite(&format!("{key}[{j}]"), *v)?;
        }
        if let Some(p) = rows.last()
            && row[0] <= p.t
        {
            return Err(c.fail(
                &key,
                format!("times must increase: {} s after {} s", row[0], p.t),
            ));
        }
        rows.push(Waypoint {
            t: row[0],
            position: [row[1], row[2], row[3]],
            yaw: row[4],
        });
    }
    let smoothing = c.non_negative("controller.smoothing", k.smoothing.unwrap_or(0.0))?;
    Ok(CascadePid {
        gains,
        setpoints: Setpoints::new(rows).smoothed(smoothing),
    })
}
