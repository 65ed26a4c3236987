//! Parameter identification from bench data (paper section 5.1): inertias from a bifilar
//! pendulum (eq. 29) and rotor coefficients from thrust and torque measurements (eq. 9).

mod bifilar;
mod rotor;
mod sinusoid;

pub use bifilar::{
    Bifilar, InertiaRecord, Measured, PAPER_TABLE_1, Table1Row, implied_mass, inertia,
    table1_masses,
};
pub use rotor::{Fit, RotorBench, RotorFit, fit_rotor};
pub use sinusoid::{SineFit, fit_damped_sine};

/// Two-sided 95 % Student-t quantile for `dof` degrees of freedom.
pub(crate) fn t95(dof: usize) -> f64 {
    use statrs::distribution::{ContinuousCDF, StudentsT};
    StudentsT::new(0.0, 1.0, dof.max(1) as f64)
        .map(|t| t.inverse_cdf(0.975))
        .unwrap_or(f64::NAN)
}

/// Why an identification failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IdentifyError {
    /// Too few samples for the sinusoid fit.
    #[error("need at least 10 samples with a time each, got {samples}")]
    SineTooShort {
        /// Samples given.
        samples: usize,
    },
    /// The record is shorter than one and a half periods.
    #[error(
        "the signal crosses its mean only {crossings} times: record at least one and a half periods"
    )]
    TooFewCrossings {
        /// Mean crossings found.
        crossings: usize,
    },
    /// The sinusoid fit's normal equations are singular.
    #[error("the sinusoid fit did not converge: singular normal equations")]
    Singular,
    /// The fitted frequency is not a positive number.
    #[error("the sinusoid fit did not converge: ω = {omega}")]
    BadFrequency {
        /// The fitted ω (rad/s).
        omega: f64,
    },
    /// Too few bench samples.
    #[error("need at least 3 samples of rpm and thrust (and torque, if given), got {samples}")]
    BenchTooShort {
        /// Samples given (rpm column).
        samples: usize,
    },
    /// A propeller radius or air density that is not positive.
    #[error("radius and air density must be positive, got {radius} m and {air_density} kg/m³")]
    BadGeometry {
        /// Radius (m).
        radius: f64,
        /// Air density (kg/m³).
        air_density: f64,
    },
    /// No sample turns the rotor (or Ω² underflows).
    #[error("every sample is at 0 rpm (or so slow that Ω² underflows to 0)")]
    NoRotation,
}
