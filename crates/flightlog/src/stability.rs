//! Stability of one channel of a logged phase from the data: Rosenstein's maximal exponent
//! with automatic settings (capped on short records) and the standard deviation (Fig. 23).

use tetherlyap_numerics::series::{
    AutoRequest, Divergence, Periodicity, RosensteinSettings, SeriesError, choose_embedding,
    lag_from_autocorrelation, periodicity, rosenstein,
};

/// Smallest R² of a divergence fit that counts as a slope.
pub const MIN_R2: f64 = 0.8;

/// Why a channel has no exponent.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NoEstimate {
    /// Every sample is the same.
    #[error("the channel is constant")]
    Constant,
    /// The estimator refused the series (too short, too flat, …).
    #[error(transparent)]
    Series(#[from] SeriesError),
}

/// The estimate serialised as `{"Ok": [settings, divergence]}` or `{"Err": "why"}`.
fn estimate_record<S: serde::Serializer>(
    e: &Result<(RosensteinSettings, Divergence), NoEstimate>,
    ser: S,
) -> Result<S::Ok, S::Error> {
    use serde::Serialize;
    e.as_ref().map_err(|e| e.to_string()).serialize(ser)
}

/// One channel of one phase.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ChannelStability {
    /// Number of samples.
    pub samples: usize,
    /// Sample standard deviation (m or rad).
    pub std: f64,
    /// The estimate and its settings, or why there is none.
    #[serde(serialize_with = "estimate_record")]
    pub estimate: Result<(RosensteinSettings, Divergence), NoEstimate>,
    /// The series decorrelates within one sample (autocorrelation below 1/e at lag 1):
    /// white-noise-like, so the exponent measures the noise, not the dynamics.
    pub noise_like: bool,
    /// How much of the series' power sits in spectral lines: a periodic signal's slope
    /// is its phase drift, not chaos.
    pub periodicity: Periodicity,
    /// Whether the exponent can be believed: an estimate with R² ≥ [`MIN_R2`], from a
    /// series neither noise-like nor periodic.
    pub reliable: bool,
}

impl ChannelStability {
    /// The exponent per unit time (1/s) at sampling interval `dt` (s).
    pub fn lyapunov(&self, dt: f64) -> Option<f64> {
        self.estimate.as_ref().ok().map(|(_, d)| d.per_sample / dt)
    }
}

/// The stability of the series `x`.
pub fn channel_stability(x: &[f64]) -> ChannelStability {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n.max(1.0);
    let std = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0)).sqrt();
    let mut lag_acf = None;
    let estimate = if std == 0.0 {
        Err(NoEstimate::Constant)
    } else {
        // The library's one policy for automatic settings, as `lyap-series` uses it.
        choose_embedding(x, &AutoRequest::default())
            .and_then(|s| {
                lag_acf = s.lag_acf;
                rosenstein(x, &s.settings).map(|d| (s.settings, d))
            })
            .map_err(NoEstimate::from)
    };
    let noise_like = std > 0.0 && lag_acf.unwrap_or_else(|| lag_from_autocorrelation(x)) == 1;
    let periodicity = periodicity(x);
    let reliable = !noise_like
        && !periodicity.periodic
        && estimate.as_ref().is_ok_and(|(_, d)| d.r2 >= MIN_R2);
    ChannelStability {
        samples: x.len(),
        std,
        estimate,
        noise_like,
        periodicity,
        reliable,
    }
}
