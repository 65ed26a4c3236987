//! Cao's method for the embedding dimension (Cao 1997): how much nearest neighbours in `d`
//! dimensions separate when a coordinate is added, averaged over the series.

use super::SeriesError;
use super::cancel::Cancel;
use super::neighbours::chebyshev_neighbours;

/// Cao's statistics for `d = 1 … d_max`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Cao {
    /// `E1(d) = E(d + 1) / E(d)`: tends to 1 once `d` is large enough.
    pub e1: Vec<f64>,
    /// `E2(d) = E*(d + 1) / E*(d)`: 1 for every `d` on random data, not on deterministic.
    pub e2: Vec<f64>,
    /// The chosen dimension: the first `d` with `E1(d) ≥ threshold`.
    pub dim: Option<usize>,
}

/// `E(d)` and `E*(d)` (Chebyshev distance, Theiler window `w`).
fn e_and_star(
    x: &[f64],
    d: usize,
    lag: usize,
    w: usize,
    cancel: &Cancel<'_>,
) -> Result<(f64, f64), SeriesError> {
    let count = x.len().saturating_sub(d * lag);
    if count < 2 * w + 3 {
        return Err(SeriesError::TooShortForCao {
            samples: x.len(),
            dim: d + 1,
            lag,
        });
    }
    let hoods = chebyshev_neighbours(x, count, d, lag, 1, w, cancel)?;
    let (mut sum_a, mut sum_star, mut used) = (0.0, 0.0, 0usize);
    for (i, hood) in hoods.iter().enumerate() {
        let j = hood[0];
        let dist_d = (0..d)
            .map(|c| (x[i + c * lag] - x[j + c * lag]).abs())
            .fold(0.0, f64::max);
        if dist_d == 0.0 {
            continue;
        }
        let extra = (x[i + d * lag] - x[j + d * lag]).abs();
        sum_a += dist_d.max(extra) / dist_d;
        sum_star += extra;
        used += 1;
    }
    if used == 0 {
        return Err(SeriesError::CaoCoincident { dim: d });
    }
    Ok((sum_a / used as f64, sum_star / used as f64))
}

/// Cao's `E1` and `E2` for `d = 1 … d_max` (`d_max ≤ 15`) at lag `lag`, with the
/// dimension chosen at `E1 ≥ threshold` (0.9 is customary).
pub fn cao(
    x: &[f64],
    d_max: usize,
    lag: usize,
    theiler: usize,
    threshold: f64,
) -> Result<Cao, SeriesError> {
    cao_cancellable(x, d_max, lag, theiler, threshold, &Cancel::never())
}

/// [`cao`], stopping when `cancel` asks.
pub(crate) fn cao_cancellable(
    x: &[f64],
    d_max: usize,
    lag: usize,
    theiler: usize,
    threshold: f64,
    cancel: &Cancel<'_>,
) -> Result<Cao, SeriesError> {
    if d_max == 0 || d_max > 15 || lag == 0 {
        return Err(SeriesError::CaoSettings { d_max, lag });
    }
    let es = (1..=d_max + 1)
        .map(|d| e_and_star(x, d, lag, theiler, cancel))
        .collect::<Result<Vec<_>, _>>()?;
    let e1: Vec<f64> = es.windows(2).map(|w| w[1].0 / w[0].0).collect();
    let e2: Vec<f64> = es.windows(2).map(|w| w[1].1 / w[0].1).collect();
    let dim = e1.iter().position(|v| *v >= threshold).map(|p| p + 1);
    Ok(Cao { e1, e2, dim })
}
