//! Lyapunov exponents from a measured scalar time series: delay embedding with the lag from
//! the autocorrelation and the dimension from false nearest neighbours or Cao's method, a Theiler window
//! from the mean period of the power spectrum, nearest neighbours by k-d tree, and the
//! maximal exponent by Rosenstein's method (Rosenstein, Collins & De Luca 1993) and by
//! Kantz's (1994), and the spectrum by Eckmann's method (Eckmann et al. 1986).

mod auto;
mod cancel;
mod cao;
mod eckmann;
mod embedding;
mod estimate;
mod groups;
mod kantz;
mod neighbours;
pub mod nolds;
mod periodicity;
mod rosenstein;

pub use auto::{
    AutoChoice, AutoRequest, CAO_SAMPLES, DimCriterion, LagCriterion, auto_settings,
    choose_embedding,
};
pub use cancel::Cancel;
pub use cao::{Cao, cao};
pub use eckmann::{Chain, EckmannResult, EckmannSettings, Search, eckmann, eckmann_cancellable};
pub use embedding::{
    Embedding, false_nearest_fraction, lag_from_autocorrelation, lag_from_mutual_information,
    mean_period, mutual_information,
};
pub use estimate::{
    EckmannEstimate, Estimate, EstimateRequest, Method, eckmann_settings, estimate,
    estimate_cancellable,
};
pub use kantz::{kantz, kantz_cancellable};
pub use neighbours::{
    FILL_DIMENSION, NOISE_REFERENCES, Sampling, TREE_DIMS, nearest_brute, nearest_kdtree,
};
pub use periodicity::{MIN_CYCLES, PERIODIC_LINE_SHARE, Periodicity, periodicity};
pub use rosenstein::{Divergence, RosensteinSettings, rosenstein, rosenstein_cancellable};

/// Why a time-series estimate failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SeriesError {
    /// An embedding dimension or lag of zero.
    #[error("embedding dimension and lag must be ≥ 1, got m = {dim}, lag = {lag}")]
    BadEmbedding {
        /// Dimension.
        dim: usize,
        /// Lag (samples).
        lag: usize,
    },
    /// Too few samples to embed.
    #[error("{samples} samples cannot be embedded with m = {dim}, lag = {lag}")]
    TooShortToEmbed {
        /// Samples in the series.
        samples: usize,
        /// Dimension.
        dim: usize,
        /// Lag (samples).
        lag: usize,
    },
    /// Too few embedded points for a divergence curve of `steps` with the window.
    #[error(
        "{points} embedded points are too few for a divergence curve of {steps} steps with a Theiler window of {theiler}"
    )]
    TooShortForCurve {
        /// Embedded points.
        points: usize,
        /// Curve length (samples).
        steps: usize,
        /// Theiler window (samples).
        theiler: usize,
    },
    /// A step of the divergence curve has no pair at a positive distance.
    #[error("the divergence curve has empty steps (identical points?)")]
    EmptyCurveSteps,
    /// A fit range outside the curve.
    #[error("fit range {start}:{end} must satisfy a + 2 ≤ b ≤ trajectory length {steps}")]
    FitRange {
        /// First step.
        start: usize,
        /// One past the last step.
        end: usize,
        /// Curve length.
        steps: usize,
    },
    /// A point has too few neighbours outside the Theiler window.
    #[error(
        "point {point} has fewer than {needed} neighbours outside a Theiler window of {theiler}"
    )]
    TooFewNeighbours {
        /// The point's index.
        point: usize,
        /// Neighbours needed.
        needed: usize,
        /// Theiler window (samples).
        theiler: usize,
    },
    /// No point has a neighbour outside the Theiler window.
    #[error("no neighbours outside the Theiler window")]
    NoNeighbours,
    /// Kantz's radius is not positive.
    #[error("the neighbourhood radius must be positive, got {eps}")]
    BadRadius {
        /// The radius.
        eps: f64,
    },
    /// No reference point has a neighbour within Kantz's radius.
    #[error("no reference point has a neighbour within ε = {eps:.3e}")]
    NoneWithinRadius {
        /// The radius.
        eps: f64,
    },
    /// A neighbour search in more dimensions than the k-d tree holds.
    #[error("neighbour search in {dim} dimensions: at most 16 are supported")]
    TooManyDimensions {
        /// The dimension asked for.
        dim: usize,
    },
    /// The k-d tree could not be built.
    #[error("k-d tree: {0}")]
    Tree(String),
    /// The caller asked the estimate to stop (Ctrl-C).
    #[error("interrupted")]
    Interrupted,
    /// Eckmann's dimensions do not fit together.
    #[error(
        "emb_dim − 1 = {} must be a multiple of matrix_dim − 1 = {} (matrix_dim ≥ 2)",
        *emb_dim as i64 - 1,
        *matrix_dim as i64 - 1
    )]
    EckmannDims {
        /// Embedding dimension.
        emb_dim: usize,
        /// Matrix dimension.
        matrix_dim: usize,
    },
    /// Eckmann's settings are out of range.
    #[error(
        "Eckmann needs matrix_dim ≥ 1, step ≥ 1 and min_nb ≥ matrix_dim, got {matrix_dim}, {step}, {min_nb}"
    )]
    EckmannSettings {
        /// Matrix dimension.
        matrix_dim: usize,
        /// Step (samples).
        step: usize,
        /// Minimum neighbours.
        min_nb: usize,
    },
    /// Too few samples for Eckmann's fits.
    #[error(
        "{samples} samples are too few for matrix_dim {matrix_dim}, step {step}, {min_nb} neighbours and a Theiler window of {theiler}"
    )]
    TooShortForEckmann {
        /// Samples.
        samples: usize,
        /// Matrix dimension.
        matrix_dim: usize,
        /// Step (samples).
        step: usize,
        /// Minimum neighbours.
        min_nb: usize,
        /// Theiler window (samples).
        theiler: usize,
    },
    /// Cao's settings are out of range.
    #[error("Cao's method needs 1 ≤ d_max ≤ 15 and lag ≥ 1, got d_max = {d_max}, lag = {lag}")]
    CaoSettings {
        /// Largest dimension.
        d_max: usize,
        /// Lag (samples).
        lag: usize,
    },
    /// Too few samples for Cao's statistics at dimension `dim`.
    #[error("{samples} samples are too few for Cao's statistics at d = {dim} with lag {lag}")]
    TooShortForCao {
        /// Samples.
        samples: usize,
        /// Dimension.
        dim: usize,
        /// Lag (samples).
        lag: usize,
    },
    /// Every nearest neighbour coincides with its point.
    #[error("every nearest neighbour at d = {dim} coincides with its point")]
    CaoCoincident {
        /// Dimension.
        dim: usize,
    },
    /// Cao's E1 never reaches the threshold.
    #[error(
        "Cao's E1 never reaches 0.9 up to d = {d_max} (noise-like data?); give the embedding dimension"
    )]
    CaoNoDimension {
        /// Largest dimension tried.
        d_max: usize,
    },
    /// The series does not change: there are no dynamics to measure.
    #[error("the series is constant ({value} at all {n} samples): no dynamics to measure")]
    Constant {
        /// Its value.
        value: f64,
        /// Number of samples.
        n: usize,
    },
    /// A setting out of its range.
    #[error("{name} = {value}: expected {expected}")]
    BadSetting {
        /// The setting (as the Python keyword names it).
        name: &'static str,
        /// The value given.
        value: String,
        /// What is accepted.
        expected: String,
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
