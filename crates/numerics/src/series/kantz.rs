//! Kantz's maximal exponent (Kantz 1994): the divergence averaged over all neighbours within
//! `ε` of each reference point (outside the Theiler window), then over reference points.

use super::SeriesError;
use super::embedding::Embedding;
use super::neighbours::nearest_kdtree;
use super::rosenstein::{Divergence, RosensteinSettings, choose_fit_range, line_fit};
use kiddo::{ImmutableKdTree, SquaredEuclidean};

fn within<const K: usize>(
    points: &[f64],
    usable: usize,
    eps2: f64,
    theiler: usize,
) -> Vec<Vec<usize>> {
    let pts: Vec<[f64; K]> = points
        .chunks_exact(K)
        .map(|c| c.try_into().unwrap())
        .collect();
    let Ok(tree) = ImmutableKdTree::<f64, K>::new_from_slice(&pts[..usable]) else {
        return vec![Vec::new(); usable];
    };
    (0..usable)
        .map(|i| {
            tree.query(&pts[i])
                .within::<SquaredEuclidean<f64>>(eps2)
                .unsorted()
                .execute()
                .iter()
                .map(|q| q.item as usize)
                .filter(|&j| j.abs_diff(i) > theiler)
                .collect()
        })
        .collect()
}

fn brute(points: &[f64], dim: usize, usable: usize, eps2: f64, theiler: usize) -> Vec<Vec<usize>> {
    (0..usable)
        .map(|i| {
            (0..usable)
                .filter(|&j| j.abs_diff(i) > theiler)
                .filter(|&j| {
                    let (a, b) = (
                        &points[i * dim..(i + 1) * dim],
                        &points[j * dim..(j + 1) * dim],
                    );
                    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>() <= eps2
                })
                .collect()
        })
        .collect()
}

/// Kantz's method with neighbourhood radius `eps` (`None`: the median
/// nearest-neighbour distance). The fit works as in Rosenstein's method.
pub fn kantz(
    x: &[f64],
    s: &RosensteinSettings,
    eps: Option<f64>,
) -> Result<(Divergence, f64), SeriesError> {
    super::check_series(x)?;
    let e = Embedding::new(x, s.dim, s.lag)?;
    let k_len = s.trajectory_len.max(2);
    let count = e.count();
    if count <= k_len + 2 * s.theiler + 2 {
        return Err(SeriesError::TooShort(format!(
            "{count} embedded points are too few for {k_len} steps with a Theiler window of {}",
            s.theiler
        )));
    }
    let usable = count - k_len + 1;
    let m = s.dim;
    let eps = match eps {
        Some(v) if v > 0.0 => v,
        Some(v) => {
            return Err(SeriesError::Setting(format!(
                "the neighbourhood radius must be positive, got {v}"
            )));
        }
        None => {
            let mut d: Vec<f64> = nearest_kdtree(&e.points[..usable * m], m, s.theiler)
                .iter()
                .flatten()
                .map(|(_, d2)| d2.sqrt())
                .collect();
            if d.is_empty() {
                return Err(SeriesError::TooShort(
                    "no neighbours outside the Theiler window".into(),
                ));
            }
            d.sort_by(f64::total_cmp);
            d[d.len() / 2]
        }
    };
    macro_rules! dispatch {
        ($($k:literal)*) => {
            match m {
                $($k => within::<$k>(&e.points, usable, eps * eps, s.theiler),)*
                _ => brute(&e.points, m, usable, eps * eps, s.theiler),
            }
        };
    }
    let hoods = dispatch!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16);
    let mut sums = vec![0.0; k_len];
    let mut counts = vec![0usize; k_len];
    let mut refs = 0;
    for (i, hood) in hoods.iter().enumerate() {
        if hood.is_empty() {
            continue;
        }
        refs += 1;
        for k in 0..k_len {
            let a = &e.points[(i + k) * m..(i + k + 1) * m];
            let mean: f64 = hood
                .iter()
                .map(|&j| {
                    let b = &e.points[(j + k) * m..(j + k + 1) * m];
                    a.iter()
                        .zip(b)
                        .map(|(p, q)| (p - q) * (p - q))
                        .sum::<f64>()
                        .sqrt()
                })
                .sum::<f64>()
                / hood.len() as f64;
            if mean > 0.0 {
                sums[k] += mean.ln();
                counts[k] += 1;
            }
        }
    }
    if refs == 0 {
        return Err(SeriesError::TooShort(format!(
            "no reference point has a neighbour within ε = {eps:.3e}"
        )));
    }
    let curve: Vec<f64> = sums
        .iter()
        .zip(&counts)
        .map(|(s, c)| s / (*c).max(1) as f64)
        .collect();
    let fit_range = choose_fit_range(s.fit_range, &curve)?;
    let (slope, icpt, r2) = line_fit(&curve, fit_range.0, fit_range.1);
    Ok((
        Divergence {
            curve,
            fit_range,
            per_sample: slope,
            intercept: icpt,
            r2,
            n: refs,
        },
        eps,
    ))
}
