//! Eckmann's spectrum from a scalar series (Eckmann, Kamphorst, Ruelle & Ciliberto 1986):
//! at each point a linear map fitted by least squares to its neighbours' evolution `m`
//! samples ahead, written as a companion matrix, chained along the orbit with QR.

use super::SeriesError;
use super::cancel::Cancel;
use super::neighbours::chebyshev_neighbours;
use crate::linalg::{Householder, tangent_product};

/// How the fitted maps are chained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Chain {
    /// Along the orbit: the map at `i` is followed by the map at `i + m` (Eckmann et al.);
    /// the `m` interleaved orbits are averaged.
    Orbit,
    /// The map at `i` is followed by the map at `i + 1`, as nolds's `lyap_e` does (the same
    /// as `Orbit` when `m = 1`).
    EverySample,
}

/// Where neighbours are searched (Chebyshev distance, as in nolds).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Search {
    /// In the delay vectors of the fit, `(x_i, x_{i+m}, …)` (`matrix_dim` coordinates).
    Delay,
    /// In the full lag-1 window `(x_i, x_{i+1}, …, x_{i+(d−1)m})` (nolds; needs
    /// `(d − 1) m + 1 ≤ 16`).
    Window,
}

/// Settings of Eckmann's method.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct EckmannSettings {
    /// Number of exponents `d` (the dimension of the fitted maps).
    pub matrix_dim: usize,
    /// Step `m` (samples) between the coordinates of a delay vector and of one map.
    pub step: usize,
    /// Minimum number of neighbours per fit (all at the distance of the last one count).
    pub min_nb: usize,
    /// Theiler window (samples): neighbours need `|i − j| > w`.
    pub theiler: usize,
    /// How the maps are chained.
    pub chain: Chain,
    /// Where neighbours are searched.
    pub search: Search,
}

impl EckmannSettings {
    /// The settings of nolds's `lyap_e(emb_dim, matrix_dim, min_nb, min_tsep)`
    /// (`min_nb = None`: nolds's default `min(2d, d + 4)`).
    pub fn nolds(
        emb_dim: usize,
        matrix_dim: usize,
        min_nb: Option<usize>,
        min_tsep: usize,
    ) -> Result<Self, SeriesError> {
        if matrix_dim < 2 || emb_dim < matrix_dim || !(emb_dim - 1).is_multiple_of(matrix_dim - 1) {
            return Err(SeriesError::EckmannDims {
                emb_dim,
                matrix_dim,
            });
        }
        Ok(Self {
            matrix_dim,
            step: (emb_dim - 1) / (matrix_dim - 1),
            min_nb: min_nb.unwrap_or((2 * matrix_dim).min(matrix_dim + 4)),
            theiler: min_tsep,
            chain: Chain::EverySample,
            search: Search::Window,
        })
    }

    /// Our default: delay search and orbit chaining, `min_nb = min(2d, d + 4)`.
    pub fn new(matrix_dim: usize, step: usize, theiler: usize) -> Self {
        Self {
            matrix_dim,
            step,
            min_nb: (2 * matrix_dim).min(matrix_dim + 4),
            theiler,
            chain: Chain::Orbit,
            search: Search::Delay,
        }
    }

    /// Automatic settings from an embedding choice: `d` exponents with the step chosen so
    /// that the delay vector spans one embedding lag `L`, `step = max(1, round(L/(d − 1)))`
    /// (`L` itself for `d = 1`): short steps keep each fitted map close to linear.
    pub fn automatic(matrix_dim: usize, lag: usize, theiler: usize) -> Self {
        let step = if matrix_dim > 1 {
            ((lag as f64 / (matrix_dim - 1) as f64).round() as usize).max(1)
        } else {
            lag.max(1)
        };
        Self::new(matrix_dim, step, theiler)
    }

    fn search_dim(&self) -> usize {
        match self.search {
            Search::Delay => self.matrix_dim,
            Search::Window => (self.matrix_dim - 1) * self.step + 1,
        }
    }

    fn search_lag(&self) -> usize {
        match self.search {
            Search::Delay => self.step,
            Search::Window => 1,
        }
    }
}

/// Eckmann's result.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct EckmannResult {
    /// Exponents per sample, largest first.
    pub per_sample: Vec<f64>,
    /// Number of fitted maps that entered each exponent's mean.
    pub counts: Vec<usize>,
    /// Number of reference points (fits).
    pub n: usize,
    /// Mean number of neighbours per fit.
    pub mean_neighbours: f64,
}

/// Least squares `min ‖X a − β‖` by modified Gram–Schmidt on the `k × d` matrix `X`
/// (column-major in `xs`); `false` when `X` is rank-deficient.
fn least_squares(xs: &mut [f64], beta: &mut [f64], d: usize, r: &mut [f64], a: &mut [f64]) -> bool {
    let k = beta.len();
    let scale = xs.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for j in 0..d {
        let (done, rest) = xs.split_at_mut(j * k);
        let col = &mut rest[..k];
        for (i, qi) in done.chunks_exact(k).enumerate() {
            let dot: f64 = qi.iter().zip(col.iter()).map(|(p, q)| p * q).sum();
            r[i * d + j] = dot;
            col.iter_mut().zip(qi).for_each(|(c, q)| *c -= dot * q);
        }
        let norm = col.iter().map(|v| v * v).sum::<f64>().sqrt();
        if norm.is_nan() || norm <= 1e-12 * scale * (k as f64).sqrt() {
            return false;
        }
        r[j * d + j] = norm;
        col.iter_mut().for_each(|c| *c /= norm);
        let dot: f64 = col.iter().zip(beta.iter()).map(|(p, q)| p * q).sum();
        beta.iter_mut()
            .zip(col.iter())
            .for_each(|(b, q)| *b -= dot * q);
        a[j] = dot;
    }
    for j in (0..d).rev() {
        let s: f64 = (j + 1..d).map(|c| r[j * d + c] * a[c]).sum();
        a[j] = (a[j] - s) / r[j * d + j];
    }
    true
}

/// Eckmann's method on the series `x`.
pub fn eckmann(x: &[f64], s: &EckmannSettings) -> Result<EckmannResult, SeriesError> {
    eckmann_cancellable(x, s, &Cancel::never())
}

/// [`eckmann`], stopping when `cancel` asks.
pub fn eckmann_cancellable(
    x: &[f64],
    s: &EckmannSettings,
    cancel: &Cancel<'_>,
) -> Result<EckmannResult, SeriesError> {
    super::check_series(x)?;
    let (d, m) = (s.matrix_dim, s.step);
    if d == 0 || m == 0 || s.min_nb < d {
        return Err(SeriesError::EckmannSettings {
            matrix_dim: d,
            step: m,
            min_nb: s.min_nb,
        });
    }
    // A point i needs x up to i + d·m (its map's image).
    let span = d * m;
    let span_search = (s.search_dim() - 1) * s.search_lag();
    if x.len() <= span.max(span_search) + s.min_nb + 2 * s.theiler + 1 {
        return Err(SeriesError::TooShortForEckmann {
            samples: x.len(),
            matrix_dim: d,
            step: m,
            min_nb: s.min_nb,
            theiler: s.theiler,
        });
    }
    // Window and delay vectors span (d − 1)·m ≤ d·m samples.
    let count = x.len() - span;
    let hoods = chebyshev_neighbours(
        x,
        count,
        s.search_dim(),
        s.search_lag(),
        s.min_nb,
        s.theiler,
        cancel,
    )?;

    let mut sums = vec![0.0; d];
    let mut counts = vec![0usize; d];
    let chains = match s.chain {
        Chain::Orbit => m,
        Chain::EverySample => 1,
    };
    let stride = match s.chain {
        Chain::Orbit => m,
        Chain::EverySample => 1,
    };
    let mut qr = Householder::new(d, d);
    let (mut t, mut tq, mut diag) = (vec![0.0; d * d], vec![0.0; d * d], vec![0.0; d]);
    let (mut r, mut a) = (vec![0.0; d * d], vec![0.0; d]);
    let (mut xs, mut beta) = (Vec::new(), Vec::new());
    let mut total_nb = 0usize;
    for start in 0..chains {
        let mut q = vec![0.0; d * d];
        (0..d).for_each(|c| q[c * d + c] = 1.0);
        let mut i = start;
        while i < count {
            let hood = &hoods[i];
            total_nb += hood.len();
            xs.clear();
            for c in 0..d {
                xs.extend(hood.iter().map(|&j| x[j + c * m] - x[i + c * m]));
            }
            beta.clear();
            beta.extend(hood.iter().map(|&j| x[j + d * m] - x[i + d * m]));
            if least_squares(&mut xs, &mut beta, d, &mut r, &mut a) {
                // Companion matrix (row-major): shift, then the fitted row.
                t.fill(0.0);
                for row in 0..d - 1 {
                    t[row * d + row + 1] = 1.0;
                }
                t[(d - 1) * d..].copy_from_slice(&a);
                tangent_product(d, &t, &q, &mut tq);
                qr.factor(&mut tq, &mut diag);
                for (c, &v) in diag.iter().enumerate() {
                    if v > 0.0 {
                        sums[c] += v.ln();
                        counts[c] += 1;
                    }
                }
                if diag.iter().all(|v| *v > 0.0) {
                    q.copy_from_slice(&tq);
                }
            }
            i += stride;
        }
    }
    let per_sample = sums
        .iter()
        .zip(&counts)
        .map(|(s, &c)| {
            if c > 0 {
                s / c as f64 / m as f64
            } else {
                f64::NEG_INFINITY
            }
        })
        .collect();
    Ok(EckmannResult {
        per_sample,
        counts,
        n: count,
        mean_neighbours: total_nb as f64 / count as f64,
    })
}
