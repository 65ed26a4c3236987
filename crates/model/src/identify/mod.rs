//! Parameter identification from bench data (paper section 5.1): inertias from a bifilar
//! pendulum (eq. 29) and rotor coefficients from thrust and torque measurements (eq. 9).

mod bifilar;
mod rotor;
mod sinusoid;

pub use bifilar::{Bifilar, Measured, PAPER_TABLE_1, implied_mass, inertia};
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
    /// Not enough data.
    #[error("{0}")]
    Data(String),
    /// The fit did not converge.
    #[error("the sinusoid fit did not converge: {0}")]
    NoFit(String),
}
