//! One error for the paper's layer: the model's, the flight logs' and the sweeps',
//! wrapped (each stays structured underneath).

use tetherlyap_flightlog::{FlightLogError, PhaseError, ulog::UlogError};

/// Any error of the paper crate.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The model (scenario, simulation, analysis, trim, identification).
    #[error(transparent)]
    Model(#[from] tetherlyap_model::Error),
    /// A flight log cannot be put on a grid.
    #[error(transparent)]
    FlightLog(#[from] FlightLogError),
    /// A ULog file cannot be read.
    #[error(transparent)]
    Ulog(#[from] UlogError),
    /// No flight phases in an altitude profile.
    #[error(transparent)]
    Phases(#[from] PhaseError),
}

/// `Result` with the paper's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;
