//! Angles between covariant vectors, in the coordinates of `C` (`Q` is an isometry):
//! pairs, and the smallest principal angle between the expanding-plus-neutral subspace and
//! the rest; their summaries and a histogram.

/// Summary of an angle along the window (radians).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct AngleSummary {
    /// Smallest value (radians).
    pub min: f64,
    /// Time (or iteration) of the smallest value.
    pub at: f64,
    /// First percentile (radians; nearest rank from below).
    pub p01: f64,
    /// Mean (radians).
    pub mean: f64,
}

/// The angle between `v_i` and `v_j` (1-based, `i < j`) along the window.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PairAngle {
    /// First vector (1-based).
    pub i: usize,
    /// Second vector (1-based).
    pub j: usize,
    /// Its summary (radians).
    #[serde(flatten)]
    pub summary: AngleSummary,
}

/// A histogram of an angle along the window, in degrees.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Histogram {
    /// What it counts: `"subspace"` (the principal angle) or `"smallest pair"`.
    pub of: &'static str,
    /// Bin edges (degrees, ascending from 0, then log-spaced up to 90), `counts.len() + 1`
    /// of them.
    pub edges_degrees: Vec<f64>,
    /// Rows in each bin.
    pub counts: Vec<u64>,
}

/// The angles of a CLV run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Angles {
    /// Number `m` of expanding-plus-neutral vectors (`v_1 … v_m`).
    pub split: usize,
    /// The smallest principal angle between `span(v_1..v_m)` and `span(v_{m+1}..v_K)`
    /// (`None` when `m` is 0 or `K`). With `K < n` the second space is part of the
    /// contracting one, so the angle bounds the true one from above.
    pub subspace: Option<AngleSummary>,
    /// The smallest angle between any two vectors at each time, summarised.
    pub smallest_pair: Option<AngleSummary>,
    /// Every pair `i < j`.
    pub pairs: Vec<PairAngle>,
    /// Histogram of the subspace angle (or of the smallest pair angle without one).
    pub histogram: Histogram,
}

/// Bins of the histogram per decade of degrees (log-spaced, so that near-tangencies of
/// 10⁻⁴° and angles of 60° both show), and decades below 90° covered; a first bin from 0
/// takes anything smaller.
const PER_DECADE: usize = 4;
const DECADES: usize = 7;

/// The angle between unit vectors `u` and `w` regardless of sign, accurate when small:
/// `2 asin(|u ∓ w| / 2)`.
pub(crate) fn unsigned_angle(u: &[f64], w: &[f64]) -> f64 {
    let dot: f64 = u.iter().zip(w).map(|(a, b)| a * b).sum();
    let s = if dot < 0.0 { -1.0 } else { 1.0 };
    let d: f64 = u
        .iter()
        .zip(w)
        .map(|(a, b)| (a - s * b) * (a - s * b))
        .sum();
    2.0 * (d.sqrt() / 2.0).min(1.0).asin()
}

/// Summary of `values` at `times`; `None` if empty.
pub(crate) fn summarise(values: &mut [f64], times: &[f64]) -> Option<AngleSummary> {
    if values.is_empty() {
        return None;
    }
    let (mut min, mut at) = (f64::INFINITY, f64::NAN);
    for (&v, &t) in values.iter().zip(times) {
        if v < min {
            (min, at) = (v, t);
        }
    }
    let mean = values.iter().sum::<f64>() / values.len() as f64;
    let rank = (0.01 * (values.len() - 1) as f64).floor() as usize;
    let (_, p01, _) = values.select_nth_unstable_by(rank, |a, b| a.total_cmp(b));
    Some(AngleSummary {
        min,
        at,
        p01: *p01,
        mean,
    })
}

/// A histogram of `values` (radians) in log-spaced bins of degrees ([`PER_DECADE`] a
/// decade from 90° down [`DECADES`] decades, and one from 0 below that).
pub(crate) fn histogram(of: &'static str, values: &[f64]) -> Histogram {
    let steps = PER_DECADE * DECADES;
    let mut edges = vec![0.0];
    edges.extend(
        (0..=steps)
            .rev()
            .map(|b| 90.0 * 10f64.powf(-(b as f64) / PER_DECADE as f64)),
    );
    let mut counts = vec![0u64; edges.len() - 1];
    for &v in values {
        let d = v.to_degrees();
        let b = edges[1..]
            .partition_point(|&e| e <= d)
            .min(counts.len() - 1);
        counts[b] += 1;
    }
    Histogram {
        of,
        edges_degrees: edges,
        counts,
    }
}

/// Relative change of `σ_max²` at which the power iteration stops: the angle is then
/// good to about half of it, far below the `f32` the pair angles are kept in.
const POWER_TOLERANCE: f64 = 1e-10;

/// `acos x` for `x` in `[0, 1]` (radians), to about 1e-11 absolute: `π/2 − asin x` up to
/// ½ and `2 asin √((1 − x)/2)` above, with `asin z` (`z ≤ ½`) from its Taylor series to
/// `z²⁹` (the first term left out is below 1e-11). Five times faster than the library's,
/// and as exact as the pair angles (kept in `f32`) need.
pub(crate) fn acos_unit(x: f64) -> f64 {
    // (2n)! / (4ⁿ (n!)² (2n + 1)) for n = 1..=14, the coefficients of z^(2n+1).
    const C: [f64; 14] = [
        1.0 / 6.0,
        3.0 / 40.0,
        15.0 / 336.0,
        105.0 / 3456.0,
        945.0 / 42240.0,
        10395.0 / 599040.0,
        135135.0 / 9676800.0,
        2027025.0 / 175472640.0,
        34459425.0 / 3530096640.0,
        654729075.0 / 78033715200.0,
        13749310575.0 / 1880240947200.0,
        316234143225.0 / 49049763840000.0,
        7905853580625.0 / 1377317368627200.0,
        213458046676875.0 / 41443725674496000.0,
    ];
    let asin = |z: f64| {
        let z2 = z * z;
        let mut p = 0.0;
        for c in C.iter().rev() {
            p = p * z2 + c;
        }
        z + z * z2 * p
    };
    if x <= 0.5 {
        std::f64::consts::FRAC_PI_2 - asin(x)
    } else {
        2.0 * asin(((1.0 - x) / 2.0).sqrt())
    }
}

/// Scratch for the principal angle between the leading `m` coordinates and the span of
/// the columns `m..K` of an upper-triangular `C` (packed by columns).
pub(crate) struct Principal {
    k: usize,
    m: usize,
    /// `X = T L⁻¹` (`m × (K - m)`, column-major), `T` the top rows, `L` the bottom block.
    x: Vec<f64>,
    /// Power iteration's vector (length `K - m`), warm from the previous time.
    v: Vec<f64>,
    w: Vec<f64>,
}

impl Principal {
    pub(crate) fn new(k: usize, m: usize) -> Self {
        let p = k - m;
        Principal {
            k,
            m,
            x: vec![0.0; m * p],
            v: vec![1.0 / (p as f64).sqrt(); p],
            w: vec![0.0; m],
        }
    }

    /// The smallest principal angle (radians): `atan(1 / σ_max(T L⁻¹))`, since for
    /// `f = C_F a` the tangent of its angle to the leading coordinates is `|L a| / |T a|`.
    pub(crate) fn angle(&mut self, c: &super::upper::Upper) -> f64 {
        let (k, m) = (self.k, self.m);
        let p = k - m;
        // X L = T, column by column: X_c = (T_c - Σ_{c' < c} X_c' L_c'c) / L_cc.
        for cc in 0..p {
            let j = m + cc;
            let (done, rest) = self.x.split_at_mut(cc * m);
            let xc = &mut rest[..m];
            for (r, x) in xc.iter_mut().enumerate() {
                *x = c.at(r, j);
            }
            for c2 in 0..cc {
                let l = c.at(m + c2, j);
                if l != 0.0 {
                    let x2 = &done[c2 * m..(c2 + 1) * m];
                    xc.iter_mut().zip(x2).for_each(|(a, b)| *a -= l * b);
                }
            }
            let inv = 1.0 / c.at(j, j);
            xc.iter_mut().for_each(|a| *a *= inv);
        }
        // σ_max by power iteration on XᵀX.
        let mut sigma2 = 0.0;
        for _ in 0..500 {
            for (r, w) in self.w.iter_mut().enumerate() {
                *w = (0..p).map(|cc| self.x[cc * m + r] * self.v[cc]).sum();
            }
            for cc in 0..p {
                self.v[cc] = self.x[cc * m..(cc + 1) * m]
                    .iter()
                    .zip(&self.w)
                    .map(|(a, b)| a * b)
                    .sum();
            }
            let norm = self.v.iter().map(|a| a * a).sum::<f64>().sqrt();
            if !(norm > 0.0 && norm.is_finite()) {
                self.v.fill(1.0 / (p as f64).sqrt());
                return std::f64::consts::FRAC_PI_2;
            }
            self.v.iter_mut().for_each(|a| *a /= norm);
            let converged = (norm - sigma2).abs() <= POWER_TOLERANCE * norm;
            sigma2 = norm;
            if converged {
                break;
            }
        }
        (1.0 / sigma2.sqrt()).atan()
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_fast_acos_matches_the_library() {
        let mut worst = 0.0f64;
        for i in 0..=200_000 {
            let x = i as f64 / 200_000.0;
            worst = worst.max((super::acos_unit(x) - x.acos()).abs());
        }
        assert!(worst < 2e-11, "worst error {worst:e}");
    }
}
