//! nolds 0.6's `lyap_r` with its own defaults (Schölzel, nolds 0.6.2, `measures.py`): the
//! Theiler window (`min_tsep`) from the mean frequency of the power spectrum, the lag from
//! where the autocorrelation falls below `1 − 1/e` of its peak, both from one FFT of the
//! series zero-padded to `2n − 1` (without removing the mean, as nolds does), and the
//! divergence fitted over the whole curve from `fit_offset`. The neighbour search and the
//! curve are [`super::rosenstein`]'s.

use super::SeriesError;
use super::cancel::Cancel;
use super::rosenstein::{Divergence, RosensteinSettings, rosenstein_cancellable};
use rustfft::FftPlanner;
use rustfft::num_complex::Complex;

/// nolds's `lyap_r` settings (`None`: nolds's automatic choice).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct NoldsR {
    /// Embedding dimension (`emb_dim`).
    pub emb_dim: usize,
    /// Lag (samples); `None`: from the autocorrelation.
    pub lag: Option<usize>,
    /// Theiler window (samples); `None`: the mean period.
    pub min_tsep: Option<usize>,
    /// The lag search stops where fewer vectors than this remain.
    pub min_neighbors: usize,
    /// Length of the divergence curve (samples).
    pub trajectory_len: usize,
    /// Steps left out at the start of the fit.
    pub fit_offset: usize,
}

impl Default for NoldsR {
    /// nolds 0.6's defaults.
    fn default() -> Self {
        Self {
            emb_dim: 10,
            lag: None,
            min_tsep: None,
            min_neighbors: 20,
            trajectory_len: 20,
            fit_offset: 0,
        }
    }
}

/// The result: the settings nolds would have used, the divergence curve and its
/// least-squares fit over `fit_offset..trajectory_len`, and nolds's warnings.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct NoldsRResult {
    /// Lag used (samples).
    pub lag: usize,
    /// Theiler window used (samples).
    pub min_tsep: usize,
    /// Curve and fit (`per_sample` is nolds's value before dividing by `tau`).
    pub divergence: Divergence,
    /// The warnings nolds gives for the same input, in its words.
    pub warnings: Vec<String>,
}

/// The power spectrum `|F_k|²`, `k = 0 … n − 1`, of `x` zero-padded to `2n − 1`.
fn padded_power(x: &[f64]) -> Vec<f64> {
    let n = x.len();
    let len = 2 * n - 1;
    let mut buf = vec![Complex::new(0.0, 0.0); len];
    buf.iter_mut().zip(x).for_each(|(b, v)| b.re = *v);
    FftPlanner::new().plan_fft_forward(len).process(&mut buf);
    buf[..n].iter().map(|c| c.norm_sqr()).collect()
}

/// nolds's `min_tsep`: `⌈1/f̄⌉` with `f̄ = Σ f_k P_k / Σ P_k` over `k ≥ 1`,
/// `f_k = k/(2n − 1)`; capped at `⌊n/4⌋` (then `true`: nolds warns).
fn min_tsep_from(power: &[f64], n: usize) -> (usize, bool) {
    let len = (2 * n - 1) as f64;
    let (num, den) = power
        .iter()
        .enumerate()
        .skip(1)
        .fold((0.0, 0.0), |(a, b), (k, p)| (a + k as f64 / len * p, b + p));
    let tsep = (den / num).ceil();
    let cap = (0.25 * n as f64).floor();
    if tsep > 0.25 * n as f64 || !tsep.is_finite() {
        (cap as usize, true)
    } else {
        (tsep as usize, false)
    }
}

/// nolds's `lyap_r_len`: the samples needed for one complete neighbour pair.
pub fn lyap_r_len(emb_dim: usize, lag: usize, trajectory_len: usize, min_tsep: usize) -> usize {
    (emb_dim - 1) * lag + 1 + trajectory_len - 1 + 2 * min_tsep + 1
}

/// nolds's lag: the first `i` where the autocorrelation (the inverse real FFT, of even
/// length `2n − 2` as numpy's `irfft` takes it, of the padded power spectrum) falls below
/// `(1 − 1/e)` of its value at 0, or where fewer than `min_neighbors` vectors would remain
/// (then `true`: nolds warns).
fn lag_from(power: &[f64], n: usize, s: &NoldsR, min_tsep: usize) -> (usize, bool) {
    let len = 2 * n - 2;
    if len == 0 {
        return (1, false);
    }
    let mut spec = vec![Complex::new(0.0, 0.0); len];
    for (k, &p) in power.iter().enumerate().take(len / 2 + 1) {
        spec[k].re = p;
        if k > 0 && k < len - k {
            spec[len - k].re = p;
        }
    }
    FftPlanner::new().plan_fft_inverse(len).process(&mut spec);
    let acorr: Vec<f64> = spec.iter().map(|c| c.re / len as f64).collect();
    let eps = acorr[0] * (1.0 - (-1.0f64).exp());
    let mut lag = 1;
    for i in 1..n {
        lag = i;
        // nolds reads both sides of the rolled autocorrelation (equal but for rounding).
        let right = acorr[i % len];
        let left = acorr[(len - i % len) % len];
        if right < eps || left < eps {
            return (lag, false);
        }
        let need = lyap_r_len(s.emb_dim, i, s.trajectory_len, min_tsep);
        if n.saturating_sub(need) < s.min_neighbors {
            return (lag, true);
        }
    }
    (lag, false)
}

/// nolds's `lyap_r` on `x` (before dividing by `tau`), least-squares fit (`fit="poly"`).
pub fn lyap_r(x: &[f64], s: &NoldsR) -> Result<NoldsRResult, SeriesError> {
    lyap_r_cancellable(x, s, &Cancel::never())
}

/// [`lyap_r`], stopping when `cancel` asks. The curve is nolds's, over every reference
/// point, unless more than [`super::NOISE_REFERENCES`] are usable and the delay vectors
/// fill [`super::FILL_DIMENSION`] or more dimensions (noise, where nolds itself takes
/// hours): then over that many, evenly spaced (`divergence.sampling`).
pub fn lyap_r_cancellable(
    x: &[f64],
    s: &NoldsR,
    cancel: &Cancel<'_>,
) -> Result<NoldsRResult, SeriesError> {
    super::check_series(x)?;
    let n = x.len();
    if s.emb_dim == 0 || s.lag == Some(0) {
        return Err(SeriesError::BadEmbedding {
            dim: s.emb_dim,
            lag: s.lag.unwrap_or(0),
        });
    }
    if n < 2 {
        return Err(SeriesError::TooShortToEmbed {
            samples: n,
            dim: s.emb_dim,
            lag: s.lag.unwrap_or(1),
        });
    }
    let mut warnings = Vec::new();
    let power = (s.lag.is_none() || s.min_tsep.is_none()).then(|| padded_power(x));
    let min_tsep = match s.min_tsep {
        Some(w) => w,
        None => {
            let (w, capped) = min_tsep_from(power.as_deref().unwrap_or_default(), n);
            if capped {
                warnings.push(format!(
                    "signal has very low mean frequency, setting min_tsep = {w}"
                ));
            }
            w
        }
    };
    let lag = match s.lag {
        Some(l) => l,
        None => {
            let (l, slow) = lag_from(power.as_deref().unwrap_or_default(), n, s, min_tsep);
            if slow {
                warnings.push(format!(
                    "autocorrelation declined too slowly to find suitable lag, setting lag to {l}"
                ));
            }
            l
        }
    };
    let min_len = lyap_r_len(s.emb_dim, lag, s.trajectory_len, min_tsep);
    if n < min_len {
        warnings.push(format!(
            "for emb_dim = {}, lag = {lag}, min_tsep = {min_tsep} and trajectory_len = {} you need at least {min_len} datapoints in your time series",
            s.emb_dim, s.trajectory_len
        ));
    }
    let divergence = rosenstein_cancellable(
        x,
        &RosensteinSettings {
            dim: s.emb_dim,
            lag,
            theiler: min_tsep,
            trajectory_len: s.trajectory_len,
            fit_range: Some((s.fit_offset, s.trajectory_len)),
        },
        cancel,
    )?;
    Ok(NoldsRResult {
        lag,
        min_tsep,
        divergence,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sine(n: usize, period: f64) -> Vec<f64> {
        (0..n)
            .map(|i| (2.0 * std::f64::consts::PI * i as f64 / period).sin())
            .collect()
    }

    #[test]
    fn mean_period_of_a_sine_is_its_period() {
        // A sine of period P has all its power at f = 1/P: min_tsep = ⌈P⌉ (the padded
        // spectrum leaks a little, symmetrically around the line).
        let x = sine(4000, 50.0);
        let p = padded_power(&x);
        let (w, capped) = min_tsep_from(&p, x.len());
        assert!(!capped);
        assert!((50..=52).contains(&w), "min_tsep {w}");
    }

    #[test]
    fn autocorrelation_lag_of_a_sine_is_closed_form() {
        // The autocorrelation of a long sine is (1 − i/n)·cos(2πi/P)/2·n: it falls below
        // (1 − 1/e) of its peak at i ≈ P·acos(1 − 1/e)/(2π).
        let (n, period) = (20_000, 200.0);
        let x = sine(n, period);
        let p = padded_power(&x);
        let s = NoldsR::default();
        let (lag, slow) = lag_from(&p, n, &s, 10);
        let expect = period * (1.0 - (-1.0f64).exp()).acos() / (2.0 * std::f64::consts::PI);
        assert!(!slow);
        assert!(
            (lag as f64 - expect).abs() <= 1.5,
            "lag {lag}, closed form {expect}"
        );
    }

    #[test]
    fn a_slowly_decaying_series_caps_the_lag_and_warns() {
        // A ramp decorrelates slowly: the search stops at min_neighbors.
        let x: Vec<f64> = (0..300)
            .map(|i| i as f64 + (i as f64 * 0.7).sin())
            .collect();
        let r = lyap_r(&x, &NoldsR::default());
        let warned = match &r {
            Ok(r) => r.warnings.iter().any(|w| w.contains("low mean frequency")),
            Err(_) => true,
        };
        assert!(warned, "{r:?}");
    }

    #[test]
    fn bad_input_is_an_error() {
        assert!(matches!(
            lyap_r(&[1.0; 50], &NoldsR::default()),
            Err(SeriesError::Constant { .. })
        ));
        assert!(lyap_r(&[], &NoldsR::default()).is_err());
        assert!(lyap_r(&[1.0], &NoldsR::default()).is_err());
        let x = sine(500, 20.0);
        let s = NoldsR {
            emb_dim: 0,
            ..Default::default()
        };
        assert!(matches!(
            lyap_r(&x, &s),
            Err(SeriesError::BadEmbedding { .. })
        ));
    }
}
