//! Stability of one channel of a logged phase from the data: Rosenstein's maximal exponent
//! with automatic settings (capped on short records) and the standard deviation (Fig. 23).

use tetherlyap_numerics::series::{
    AutoRequest, Divergence, RosensteinSettings, choose_embedding, lag_from_autocorrelation,
    rosenstein,
};

/// One channel of one phase.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ChannelStability {
    /// Number of samples.
    pub samples: usize,
    /// Sample standard deviation (m or rad).
    pub std: f64,
    /// The estimate and its settings, or why there is none.
    pub estimate: Result<(RosensteinSettings, Divergence), String>,
    /// The series decorrelates within one sample (autocorrelation below 1/e at lag 1):
    /// white-noise-like, so the exponent measures the noise, not the dynamics.
    pub noise_like: bool,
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
        Err("the channel is constant".to_string())
    } else {
        // The library's one policy for automatic settings, as `lyap-series` uses it.
        choose_embedding(x, &AutoRequest::default())
            .and_then(|s| {
                lag_acf = s.lag_acf;
                rosenstein(x, &s.settings).map(|d| (s.settings, d))
            })
            .map_err(|e| e.to_string())
    };
    let noise_like = std > 0.0 && lag_acf.unwrap_or_else(|| lag_from_autocorrelation(x)) == 1;
    ChannelStability {
        samples: x.len(),
        std,
        estimate,
        noise_like,
    }
}
