//! Delay embedding and its parameters.

use super::SeriesError;
use super::cancel::Cancel;
use super::neighbours::nearest_sampled;
use rustfft::FftPlanner;
use rustfft::num_complex::Complex;

/// Delay vectors `(x_i, x_{i+L}, …, x_{i+(m−1)L})`, stored flat with stride `m`.
#[derive(Debug, Clone, PartialEq)]
pub struct Embedding {
    /// Dimension `m`.
    pub dim: usize,
    /// Lag `L` (samples).
    pub lag: usize,
    /// The vectors, `len = m · count`.
    pub points: Vec<f64>,
}

impl Embedding {
    /// Embeds `x` (needs `(m − 1) L + 1 ≤ n`).
    pub fn new(x: &[f64], dim: usize, lag: usize) -> Result<Self, SeriesError> {
        if dim == 0 || lag == 0 {
            return Err(SeriesError::BadEmbedding { dim, lag });
        }
        let span = (dim - 1) * lag;
        if x.len() <= span {
            return Err(SeriesError::TooShortToEmbed {
                samples: x.len(),
                dim,
                lag,
            });
        }
        let count = x.len() - span;
        let mut points = Vec::with_capacity(count * dim);
        for i in 0..count {
            for k in 0..dim {
                points.push(x[i + k * lag]);
            }
        }
        Ok(Self { dim, lag, points })
    }

    /// Number of vectors.
    pub fn count(&self) -> usize {
        self.points.len() / self.dim
    }
}

/// The lag (samples) at which the autocorrelation first falls below `1/e` (at least 1).
pub fn lag_from_autocorrelation(x: &[f64]) -> usize {
    let n = x.len();
    let mean = x.iter().sum::<f64>() / n as f64;
    let var: f64 = x.iter().map(|v| (v - mean).powi(2)).sum();
    if var == 0.0 {
        return 1;
    }
    let limit = (-1f64).exp();
    for lag in 1..n / 2 {
        let c: f64 = (0..n - lag)
            .map(|i| (x[i] - mean) * (x[i + lag] - mean))
            .sum();
        if c / var < limit {
            return lag;
        }
    }
    1
}

/// Average mutual information (nats) between `x_t` and `x_{t+lag}`, from a 2-D histogram
/// with `bins` equal bins over the range of `x`.
pub fn mutual_information(x: &[f64], lag: usize, bins: usize) -> f64 {
    let n = x.len().saturating_sub(lag);
    if n == 0 || bins < 2 {
        return 0.0;
    }
    let (lo, hi) = x
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    if hi <= lo {
        return 0.0;
    }
    let bin = |v: f64| (((v - lo) / (hi - lo) * bins as f64) as usize).min(bins - 1);
    let mut joint = vec![0usize; bins * bins];
    let (mut pa, mut pb) = (vec![0usize; bins], vec![0usize; bins]);
    for i in 0..n {
        let (a, b) = (bin(x[i]), bin(x[i + lag]));
        joint[a * bins + b] += 1;
        pa[a] += 1;
        pb[b] += 1;
    }
    let nf = n as f64;
    let mut mi = 0.0;
    for a in 0..bins {
        for b in 0..bins {
            let c = joint[a * bins + b];
            if c > 0 {
                let p = c as f64 / nf;
                mi += p * (p / (pa[a] as f64 / nf * pb[b] as f64 / nf)).ln();
            }
        }
    }
    mi
}

/// The lag (samples) of the first local minimum of the average mutual information
/// (Fraser & Swinney 1986), with `√(n/5)` bins (at most 64); 1 if there is none before
/// `n/10`.
pub fn lag_from_mutual_information(x: &[f64]) -> usize {
    let bins = ((x.len() as f64 / 5.0).sqrt() as usize).clamp(4, 64);
    let mut prev = mutual_information(x, 1, bins);
    for lag in 2..(x.len() / 10).max(3) {
        let cur = mutual_information(x, lag, bins);
        if cur > prev {
            return lag - 1;
        }
        prev = cur;
    }
    1
}

/// Mean period (samples) from the power spectrum: `1 / f̄` with `f̄ = Σ f P(f) / Σ P(f)` over
/// the positive frequencies (cycles per sample).
pub fn mean_period(x: &[f64]) -> f64 {
    let n = x.len();
    let mean = x.iter().sum::<f64>() / n as f64;
    let mut buf: Vec<Complex<f64>> = x.iter().map(|v| Complex::new(v - mean, 0.0)).collect();
    FftPlanner::new().plan_fft_forward(n).process(&mut buf);
    let (mut num, mut den) = (0.0, 0.0);
    for (k, c) in buf.iter().enumerate().take(n / 2 + 1).skip(1) {
        let p = c.norm_sqr();
        num += k as f64 / n as f64 * p;
        den += p;
    }
    if num > 0.0 { den / num } else { n as f64 }
}

/// Fraction of false nearest neighbours (Kennel et al. 1992) when going from dimension `m`
/// to `m + 1`: a neighbour is false if the added coordinate separates it by more than
/// `ratio` times the distance in `m` dimensions (ratio 10 is customary). Over every point,
/// or over the bounded sample of a search where the points fill the space (noise).
pub fn false_nearest_fraction(
    x: &[f64],
    dim: usize,
    lag: usize,
    theiler: usize,
    ratio: f64,
) -> Result<f64, SeriesError> {
    false_nearest_cancellable(x, dim, lag, theiler, ratio, &Cancel::never())
}

/// [`false_nearest_fraction`], stopping when `cancel` asks.
pub(crate) fn false_nearest_cancellable(
    x: &[f64],
    dim: usize,
    lag: usize,
    theiler: usize,
    ratio: f64,
    cancel: &Cancel<'_>,
) -> Result<f64, SeriesError> {
    let e = Embedding::new(x, dim + 1, lag)?;
    // The first m coordinates of the (m+1)-embedding are the m-embedding of the same points.
    let low: Vec<f64> = e
        .points
        .chunks_exact(dim + 1)
        .flat_map(|p| p[..dim].iter().copied())
        .collect();
    let (nn, _) = nearest_sampled(&low, dim, theiler, cancel)?;
    let (mut false_n, mut total) = (0usize, 0usize);
    for &(i, j) in &nn {
        let Some((j, d2)) = j else { continue };
        let d = d2.sqrt();
        if d == 0.0 {
            continue;
        }
        let extra = (e.points[i * (dim + 1) + dim] - e.points[j * (dim + 1) + dim]).abs();
        total += 1;
        if extra / d > ratio {
            false_n += 1;
        }
    }
    Ok(if total == 0 {
        1.0
    } else {
        false_n as f64 / total as f64
    })
}
