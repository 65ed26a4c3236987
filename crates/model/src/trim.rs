//! Vertical trim above the winch: the hover rotor speed for an altitude, or the
//! equilibrium altitude for a rotor speed (docs/model.md §10), with the tether load there.

use crate::quadrotor::Quadrotor;
use crate::rotors::RPM_TO_RAD_S;

/// A vertical equilibrium at `(0, 0, altitude)`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TrimPoint {
    /// Altitude (m).
    pub altitude: f64,
    /// Speed of each of the four rotors (rpm).
    pub rpm: f64,
    /// Total thrust (N).
    pub thrust: f64,
    /// Downward pull of the tether at the drone (N).
    pub tether_pull: f64,
    /// Tension at the drone (N).
    pub tension: f64,
    /// Paid-out length (m).
    pub cable_length: f64,
}

/// Why no trim exists.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrimError {
    /// The tether cannot be solved at a height the search needs.
    #[error("at (0, 0, {h}) m: {error}")]
    Tether {
        /// Height (m).
        h: f64,
        /// The failure.
        error: crate::tether::TetherError,
    },
    /// The altitude must be positive.
    #[error("altitude must be positive, got {0} m")]
    BadAltitude(f64),
    /// The rotor speed is outside the vehicle's limits.
    #[error("{rpm} rpm is outside the rotor limits [{min}, {max}] rpm")]
    OutOfLimits {
        /// Requested speed (rpm).
        rpm: f64,
        /// Lowest (rpm).
        min: f64,
        /// Highest (rpm).
        max: f64,
    },
    /// The thrust does not lift the vehicle at all.
    #[error("at {rpm} rpm the thrust ({thrust:.3} N) does not lift the vehicle ({weight:.3} N)")]
    CannotLift {
        /// Speed (rpm).
        rpm: f64,
        /// Thrust (N).
        thrust: f64,
        /// Weight plus the tether's pull just above the ground (N).
        weight: f64,
    },
    /// The tether's pull does not grow enough with height to stop the climb.
    #[error(
        "no equilibrium altitude below {limit} m at {rpm} rpm: the {model} tether's pull does not grow with height enough to balance the thrust"
    )]
    NoEquilibrium {
        /// Speed (rpm).
        rpm: f64,
        /// Search limit (m).
        limit: f64,
        /// Tether model.
        model: &'static str,
    },
}

/// The tether's downward pull at `(0, 0, h)`, with a lumped-mass tether represented by its
/// static limit (the elastic catenary).
fn pull(model: &Quadrotor, h: f64) -> Result<(f64, crate::tether::TetherLoad<f64>), TrimError> {
    let load = model
        .tether
        .static_equivalent()
        .load([0.0, 0.0, h])
        .map_err(|error| TrimError::Tether { h, error })?;
    Ok((-load.force[2], load))
}

fn point(model: &Quadrotor, h: f64, rpm: f64) -> Result<TrimPoint, TrimError> {
    let (p, load) = pull(model, h)?;
    let w = rpm * RPM_TO_RAD_S;
    Ok(TrimPoint {
        altitude: h,
        rpm,
        thrust: model.rotors.total_thrust(w),
        tether_pull: p,
        tension: load.tension,
        cable_length: load.length,
    })
}

/// What holding the vehicle at an altitude above the winch asks of its rotors.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct HoverDemand {
    /// Altitude (m).
    pub altitude: f64,
    /// Thrust needed: the vehicle's weight plus the tether's downward pull there (N).
    pub needed: f64,
    /// The most the four rotors give, at the vehicle's `rpm_max` (N).
    pub available: f64,
}

impl HoverDemand {
    /// Whether the rotors can hold the altitude at all.
    pub fn feasible(&self) -> bool {
        self.available >= self.needed
    }
}

/// The thrust needed to hover at `altitude` (m) above the winch and the most available.
pub fn hover_demand(model: &Quadrotor, altitude: f64) -> Result<HoverDemand, TrimError> {
    if !(altitude > 0.0 && altitude.is_finite()) {
        return Err(TrimError::BadAltitude(altitude));
    }
    let needed = model.vehicle.mass * model.env.gravity + pull(model, altitude)?.0;
    let available = model
        .rotors
        .total_thrust(model.vehicle.rpm_max * RPM_TO_RAD_S);
    Ok(HoverDemand {
        altitude,
        needed,
        available,
    })
}

/// The rotor speed that holds the vehicle at `altitude` above the winch.
pub fn hover_rpm(model: &Quadrotor, altitude: f64) -> Result<TrimPoint, TrimError> {
    if !(altitude > 0.0 && altitude.is_finite()) {
        return Err(TrimError::BadAltitude(altitude));
    }
    let weight = model.vehicle.mass * model.env.gravity + pull(model, altitude)?.0;
    let rpm = model.rotors.hover_speed(weight) / RPM_TO_RAD_S;
    let (min, max) = (model.vehicle.rpm_min, model.vehicle.rpm_max);
    if rpm < min || rpm > max {
        return Err(TrimError::OutOfLimits { rpm, min, max });
    }
    point(model, altitude, rpm)
}

/// The altitude at which all four rotors at `rpm` balance weight and tether pull.
pub fn equilibrium_altitude(model: &Quadrotor, rpm: f64) -> Result<TrimPoint, TrimError> {
    let (min, max) = (model.vehicle.rpm_min, model.vehicle.rpm_max);
    if !(rpm >= min && rpm <= max) {
        return Err(TrimError::OutOfLimits { rpm, min, max });
    }
    let w = rpm * RPM_TO_RAD_S;
    let thrust = model.rotors.total_thrust(w);
    let mg = model.vehicle.mass * model.env.gravity;
    let f = |h: f64| -> Result<f64, TrimError> { Ok(thrust - mg - pull(model, h)?.0) };
    // The search stays where the tether can reach (a winch's tension holds a limited
    // height of cable).
    let (mut lo, mut hi) = (1e-9, model.tether.max_height().min(1e5));
    if f(lo)? <= 0.0 {
        return Err(TrimError::CannotLift {
            rpm,
            thrust,
            weight: mg + pull(model, lo)?.0,
        });
    }
    if f(hi)? > 0.0 {
        return Err(TrimError::NoEquilibrium {
            rpm,
            limit: hi,
            model: model.tether.name(),
        });
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid)? > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-13 * hi {
            break;
        }
    }
    point(model, 0.5 * (lo + hi), rpm)
}
