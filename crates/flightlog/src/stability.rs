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

/// One reason an estimate cannot be believed (the rule behind
/// [`ChannelStability::reliable`], defined here once for the CLI, Python and the report).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case", tag = "reason")]
pub enum Unreliable {
    /// There is no estimate.
    NoEstimate {
        /// Why.
        why: String,
    },
    /// The divergence fit is not a slope: R² below [`MIN_R2`].
    PoorFit {
        /// The fit's R².
        r2: f64,
    },
    /// The series decorrelates within one sample: the exponent measures the noise.
    NoiseLike,
    /// The series is periodic: the slope is its phase drift.
    Periodic {
        /// Share of the power in the spectral lines.
        line_share: f64,
    },
}

impl std::fmt::Display for Unreliable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Unreliable::NoEstimate { why } => write!(f, "no estimate: {why}"),
            Unreliable::PoorFit { r2 } => write!(f, "R² {r2:.3} below {MIN_R2}: not a slope"),
            Unreliable::NoiseLike => write!(f, "noise-like: decorrelates within one sample"),
            Unreliable::Periodic { line_share } => write!(
                f,
                "periodic: {:.0} % of the power in spectral lines, the slope is the phase drift",
                100.0 * line_share
            ),
        }
    }
}

impl ChannelStability {
    /// The exponent per unit time (1/s) at sampling interval `dt` (s).
    pub fn lyapunov(&self, dt: f64) -> Option<f64> {
        self.estimate.as_ref().ok().map(|(_, d)| d.per_sample / dt)
    }

    /// Why the estimate cannot be believed; empty exactly when [`Self::reliable`].
    pub fn unreliable_because(&self) -> Vec<Unreliable> {
        let mut why = Vec::new();
        match &self.estimate {
            Err(e) => why.push(Unreliable::NoEstimate { why: e.to_string() }),
            Ok((_, d)) if d.r2 < MIN_R2 => why.push(Unreliable::PoorFit { r2: d.r2 }),
            Ok(_) => {}
        }
        if self.noise_like {
            why.push(Unreliable::NoiseLike);
        }
        if self.periodicity.periodic {
            why.push(Unreliable::Periodic {
                line_share: self.periodicity.line_share,
            });
        }
        why
    }
}

/// Whether an estimate can be believed: the rule behind [`ChannelStability::reliable`].
fn is_reliable(
    estimate: &Result<(RosensteinSettings, Divergence), NoEstimate>,
    noise_like: bool,
    periodic: bool,
) -> bool {
    !noise_like && !periodic && estimate.as_ref().is_ok_and(|(_, d)| d.r2 >= MIN_R2)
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
    let reliable = is_reliable(&estimate, noise_like, periodicity.periodic);
    ChannelStability {
        samples: x.len(),
        std,
        estimate,
        noise_like,
        periodicity,
        reliable,
    }
}

/// The fewest samples of the log a phase must hold for its channels' estimates.
pub const MIN_PHASE_SAMPLES: usize = 10;

/// A phase whose window holds too few of the log's samples (or is not a window).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "phase {name} = ({start}, {end}) s: {samples} samples of the log ({log_start:.3}–{log_end:.3} s) fall in it; at least {MIN_PHASE_SAMPLES} are needed"
)]
pub struct PhaseWindowError {
    /// The phase's name.
    pub name: String,
    /// Its start (s).
    pub start: f64,
    /// Its end (s).
    pub end: f64,
    /// The log's samples inside it.
    pub samples: usize,
    /// The log's first time (s).
    pub log_start: f64,
    /// The log's last time (s).
    pub log_end: f64,
}

/// The stability of every channel over each phase of `log`, in the phases' order; every
/// phase is checked first (a finite window `start < end` holding at least
/// [`MIN_PHASE_SAMPLES`] samples), so nothing is computed for a request that fails.
pub fn phase_stability(
    log: &crate::FlightLog,
    phases: &[tetherlyap_numerics::Phase],
) -> Result<Vec<[ChannelStability; 6]>, PhaseWindowError> {
    let (log_start, log_end) = (
        log.t.first().copied().unwrap_or(f64::NAN),
        log.t.last().copied().unwrap_or(f64::NAN),
    );
    for p in phases {
        let samples = log.window(p.start, p.end).len();
        let window = p.start.partial_cmp(&p.end) == Some(std::cmp::Ordering::Less);
        if !window || samples < MIN_PHASE_SAMPLES {
            return Err(PhaseWindowError {
                name: p.name.clone(),
                start: p.start,
                end: p.end,
                samples,
                log_start,
                log_end,
            });
        }
    }
    Ok(phases
        .iter()
        .map(|p| {
            let w = log.window(p.start, p.end);
            std::array::from_fn(|c| channel_stability(&log.channels[c][w.clone()]))
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// White noise: the numerics' reference series.
    fn noise(n: usize) -> Vec<f64> {
        tetherlyap_numerics::reference_systems::white_noise(n, 7)
    }

    #[test]
    fn the_reasons_are_empty_exactly_when_the_estimate_is_reliable() {
        let sine: Vec<f64> = (0..3000).map(|i| (0.05 * i as f64).sin()).collect();
        let constant = vec![2.0; 500];
        for (name, x, want) in [
            ("constant", constant, "no estimate"),
            ("noise", noise(2000), "noise-like"),
            ("sine", sine, "periodic"),
        ] {
            let c = channel_stability(&x);
            let why = c.unreliable_because();
            assert!(!c.reliable, "{name}");
            assert!(
                why.iter().any(|w| w.to_string().starts_with(want)),
                "{name}: {why:?}"
            );
        }
    }

    #[test]
    fn a_phase_with_too_few_samples_is_refused_before_anything_is_computed() {
        let t: Vec<f64> = (0..100).map(|i| i as f64 * 0.1).collect();
        let log = crate::FlightLog {
            channels: std::array::from_fn(|_| noise(100)),
            t,
        };
        let phase = |name: &str, start, end| tetherlyap_numerics::Phase {
            name: name.into(),
            start,
            end,
        };
        let e =
            phase_stability(&log, &[phase("ok", 0.0, 5.0), phase("short", 2.0, 2.5)]).unwrap_err();
        assert_eq!((e.name.as_str(), e.samples), ("short", 6));
        let e = phase_stability(&log, &[phase("reversed", 5.0, 1.0)]).unwrap_err();
        assert_eq!(e.name, "reversed");
        let ok = phase_stability(&log, &[phase("ok", 0.0, 5.0)]).unwrap();
        assert_eq!(ok.len(), 1);
        assert_eq!(ok[0][0].samples, 51);
    }
}
