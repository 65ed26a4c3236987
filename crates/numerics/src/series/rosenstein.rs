//! Rosenstein's maximal exponent: the mean logarithmic divergence of nearest neighbours
//! against time, and the slope of its linear part.

use super::SeriesError;
use super::cancel::Cancel;
use super::embedding::Embedding;
use super::neighbours::{Sampling, nearest_sampled};
use rayon::prelude::*;

/// Settings; `None` means automatic.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct RosensteinSettings {
    /// Embedding dimension (serialised as `emb_dim`, as nolds and the CLI name it).
    #[serde(rename = "emb_dim")]
    pub dim: usize,
    /// Lag (samples).
    pub lag: usize,
    /// Theiler window (samples).
    pub theiler: usize,
    /// Length of the divergence curve (samples).
    pub trajectory_len: usize,
    /// Fit range `[a, b)` in steps of the curve; `None`: automatic.
    pub fit_range: Option<(usize, usize)>,
}

/// The divergence curve and its fit.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Divergence {
    /// `⟨ln d_i(k)⟩` for `k = 0 … trajectory_len − 1`.
    pub curve: Vec<f64>,
    /// Fit range `[a, b)`.
    pub fit_range: (usize, usize),
    /// Slope: the exponent per sample.
    pub per_sample: f64,
    /// Intercept of the fit.
    pub intercept: f64,
    /// R² of the fit.
    pub r2: f64,
    /// Number of reference points used (with a neighbour).
    pub n: usize,
    /// Over which points the curve was averaged: all, or a bounded sample where the delay
    /// vectors fill the embedding space (noise).
    pub sampling: Sampling,
}

pub(crate) fn line_fit(y: &[f64], a: usize, b: usize) -> (f64, f64, f64) {
    let xs: Vec<f64> = (a..b).map(|k| k as f64).collect();
    let ys = &y[a..b];
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxx: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    let sxy: f64 = xs.iter().zip(ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let slope = sxy / sxx;
    let icpt = my - slope * mx;
    let ss_res: f64 = xs
        .iter()
        .zip(ys)
        .map(|(x, y)| (y - icpt - slope * x).powi(2))
        .sum();
    let ss_tot: f64 = ys.iter().map(|y| (y - my).powi(2)).sum();
    (
        slope,
        icpt,
        if ss_tot > 0.0 {
            1.0 - ss_res / ss_tot
        } else {
            1.0
        },
    )
}

/// The requested fit range, checked against the curve, or the automatic one.
pub(crate) fn choose_fit_range(
    requested: Option<(usize, usize)>,
    curve: &[f64],
) -> Result<(usize, usize), SeriesError> {
    let k_len = curve.len();
    match requested {
        Some((a, b)) if a + 2 <= b && b <= k_len => Ok((a, b)),
        Some((a, b)) => Err(SeriesError::FitRange {
            start: a,
            end: b,
            steps: k_len,
        }),
        None => Ok(auto_range(curve)),
    }
}

/// The automatic fit range: from where the curve has risen by 10 % of its total rise to
/// where it first reaches 70 % (the exponential-growth part before saturation), at least
/// 4 points.
fn auto_range(curve: &[f64]) -> (usize, usize) {
    let d0 = curve[0];
    let top = curve.iter().copied().fold(f64::MIN, f64::max);
    let rise = top - d0;
    let a = curve
        .iter()
        .position(|v| *v >= d0 + 0.1 * rise)
        .unwrap_or(0);
    let b = curve
        .iter()
        .position(|v| *v >= d0 + 0.7 * rise)
        .unwrap_or(curve.len() - 1)
        + 1;
    // At least 4 points, inside the curve.
    let b = b.max(a + 4).min(curve.len());
    (a.min(b.saturating_sub(4)), b)
}

/// Rosenstein's method on the series `x`.
pub fn rosenstein(x: &[f64], s: &RosensteinSettings) -> Result<Divergence, SeriesError> {
    rosenstein_cancellable(x, s, &Cancel::never())
}

/// [`rosenstein`], stopping with [`SeriesError::Interrupted`] when `cancel` asks. The
/// curve averages over every reference point, unless more than
/// [`super::NOISE_REFERENCES`] are usable and the delay vectors fill
/// [`super::FILL_DIMENSION`] or more dimensions (noise): then over that many, evenly
/// spaced, each with its exact nearest neighbour among all points (`sampling` says which).
pub fn rosenstein_cancellable(
    x: &[f64],
    s: &RosensteinSettings,
    cancel: &Cancel<'_>,
) -> Result<Divergence, SeriesError> {
    super::check_series(x)?;
    let e = Embedding::new(x, s.dim, s.lag)?;
    let k_len = s.trajectory_len.max(2);
    let count = e.count();
    // As nolds: at least 2w + 2 points with a whole curve ahead, so that each has a
    // candidate outside its Theiler window.
    if count + 1 < k_len + 2 * s.theiler + 2 {
        return Err(SeriesError::TooShortForCurve {
            points: count,
            steps: k_len,
            theiler: s.theiler,
        });
    }
    // Neighbours among the points that still have k_len successors.
    let usable = count - k_len + 1;
    let (nn, sampling) = nearest_sampled(&e.points[..usable * s.dim], s.dim, s.theiler, cancel)?;
    let m = s.dim;
    let pairs: Vec<(usize, usize)> = nn
        .iter()
        .filter_map(|&(i, j)| j.map(|(j, _)| (i, j)))
        .collect();
    // Steps are summed in blocks, one block per task, each step's sum over the pairs in
    // their order: the same numbers, bit for bit, on any number of threads. Within a
    // block the squared differences of the two orbits are formed once per sample and
    // summed per step in coordinate order, as the distance of the embedded vectors is.
    const BLOCK: usize = 32;
    let lag = s.lag;
    let span = (m - 1) * lag;
    let per_step: Vec<(f64, usize)> = (0..k_len.div_ceil(BLOCK))
        .into_par_iter()
        .flat_map_iter(|b| {
            let (k0, k1) = (b * BLOCK, ((b + 1) * BLOCK).min(k_len));
            let mut sums = vec![(0.0, 0usize); k1 - k0];
            let mut sq = vec![0.0; k1 - k0 + span];
            for &(i, j) in &pairs {
                for (t, v) in sq.iter_mut().enumerate() {
                    let d = x[i + k0 + t] - x[j + k0 + t];
                    *v = d * d;
                }
                for (k, acc) in sums.iter_mut().enumerate() {
                    let d2: f64 = (0..m).map(|c| sq[k + c * lag]).sum();
                    if d2 > 0.0 {
                        acc.0 += 0.5 * d2.ln();
                        acc.1 += 1;
                    }
                }
            }
            sums
        })
        .collect();
    let (sums, counts): (Vec<f64>, Vec<usize>) = per_step.into_iter().unzip();
    let curve: Vec<f64> = sums
        .iter()
        .zip(&counts)
        .map(|(s, c)| if *c > 0 { s / *c as f64 } else { f64::NAN })
        .collect();
    if curve.iter().any(|v| !v.is_finite()) {
        return Err(SeriesError::EmptyCurveSteps);
    }
    let fit_range = choose_fit_range(s.fit_range, &curve)?;
    let (slope, icpt, r2) = line_fit(&curve, fit_range.0, fit_range.1);
    Ok(Divergence {
        curve,
        fit_range,
        per_sample: slope,
        intercept: icpt,
        r2,
        n: pairs.len(),
        sampling,
    })
}
