//! Lyapunov exponents from a measured scalar time series: delay embedding with the lag from
//! the autocorrelation and the dimension from false nearest neighbours or Cao's method, a Theiler window
//! from the mean period of the power spectrum, nearest neighbours by k-d tree, and the
//! maximal exponent by Rosenstein's method (Rosenstein, Collins & De Luca 1993) and by
//! Kantz's (1994), and the spectrum by Eckmann's method (Eckmann et al. 1986).

mod auto;
mod cao;
mod eckmann;
mod embedding;
mod groups;
mod kantz;
mod neighbours;
mod rosenstein;

pub use auto::{
    AutoChoice, AutoRequest, CAO_SAMPLES, DimCriterion, LagCriterion, auto_settings,
    choose_embedding,
};
pub use cao::{Cao, cao};
pub use eckmann::{Chain, EckmannResult, EckmannSettings, Search, eckmann};
pub use embedding::{
    Embedding, false_nearest_fraction, lag_from_autocorrelation, lag_from_mutual_information,
    mean_period, mutual_information,
};
pub use kantz::kantz;
pub use neighbours::{nearest_brute, nearest_kdtree};
pub use rosenstein::{Divergence, RosensteinSettings, rosenstein};

/// Why a time-series estimate failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SeriesError {
    /// The series is too short for the settings.
    #[error("{0}")]
    TooShort(String),
    /// A setting is out of range.
    #[error("{0}")]
    Setting(String),
    /// The series does not change: there are no dynamics to measure.
    #[error("the series is constant ({value} at all {n} samples): no dynamics to measure")]
    Constant {
        /// Its value.
        value: f64,
        /// Number of samples.
        n: usize,
    },
    /// A sample is NaN or infinite.
    #[error("sample {index} is {value}: the series must be finite")]
    NonFinite {
        /// Index of the first such sample (from 0).
        index: usize,
        /// Its value.
        value: f64,
    },
}

/// Refuses a series no estimator can use: a non-finite sample, or no variation at all.
pub fn check_series(x: &[f64]) -> Result<(), SeriesError> {
    if let Some((index, &value)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(SeriesError::NonFinite { index, value });
    }
    if let Some(&first) = x.first()
        && x.iter().all(|&v| v == first)
    {
        return Err(SeriesError::Constant {
            value: first,
            n: x.len(),
        });
    }
    Ok(())
}
