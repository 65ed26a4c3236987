//! One error type for the whole model crate: each layer's own error, wrapped, so that a
//! library user's `?` works across scenario building, simulation, analysis and flight
//! identification (like diffsol's `DiffsolError`); flight logs and the paper wrap it in
//! turn. The layers' errors stay structured underneath.

use crate::analysis::AnalysisError;
use crate::identify::IdentifyError;
use crate::scenario::ScenarioError;
use crate::simulate::{SimError, SimFailure};
use crate::tether::TetherError;
use crate::trim::TrimError;
use tetherlyap_numerics::NumericalError;
use tetherlyap_numerics::series::SeriesError;

/// Any error of the model crate.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A scenario value is out of range or missing (names the key).
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A simulation failed (with the time and state).
    #[error(transparent)]
    Simulation(#[from] SimError),
    /// A simulation stopped early; what finished is kept.
    #[error(transparent)]
    SimulationStopped(#[from] Box<SimFailure>),
    /// An analysis failed.
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
    /// A tether solve failed.
    #[error(transparent)]
    Tether(#[from] TetherError),
    /// No trim (hover) point.
    #[error(transparent)]
    Trim(#[from] TrimError),
    /// A parameter identification failed.
    #[error(transparent)]
    Identify(#[from] IdentifyError),
    /// A time-series estimate failed.
    #[error(transparent)]
    Series(#[from] SeriesError),
    /// A numerical routine failed.
    #[error(transparent)]
    Numerical(#[from] NumericalError),
}

/// `Result` with the model's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;
