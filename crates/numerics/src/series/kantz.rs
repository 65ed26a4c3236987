//! Kantz's maximal exponent (Kantz 1994): the divergence averaged over all neighbours within
//! `ε` of each reference point (outside the Theiler window; at most [`MAX_NEIGHBOURS`], the
//! nearest), then over reference points.

use super::SeriesError;
use super::cancel::Cancel;
use super::embedding::Embedding;
use super::groups::Groups;
use super::neighbours::{Sampling, nearest_sampled, padded, tree_size};
use super::rosenstein::{Divergence, RosensteinSettings, choose_fit_range, line_fit};
use kiddo::{ImmutableKdTree, SquaredEuclidean};

/// The most neighbours a reference point's average takes (the nearest; ties by index):
/// bounds the work where a flat stretch or quantised data puts thousands of points within ε.
pub const MAX_NEIGHBOURS: usize = 256;

/// Calls `f(i, hood)` for each reference point `i` of `refs` with its neighbours within
/// `√eps2` among the `usable` points, outside the Theiler window, nearest first, at most
/// [`MAX_NEIGHBOURS`]; stops when `cancel` asks.
#[allow(clippy::too_many_arguments)]
fn within<const K: usize>(
    points: &[f64],
    dim: usize,
    usable: usize,
    refs: &[usize],
    eps2: f64,
    theiler: usize,
    cancel: &Cancel<'_>,
    f: &mut dyn FnMut(usize, &[usize]),
) -> Result<(), SeriesError> {
    let pts: Vec<[f64; K]> = padded(&points[..usable * dim], dim);
    let groups = Groups::new(&pts);
    let Ok(tree) = ImmutableKdTree::<f64, K>::new_from_slice(&groups.unique) else {
        return brute(points, dim, usable, refs, eps2, theiler, cancel, f);
    };
    let (mut cand, mut hood) = (Vec::new(), Vec::new());
    for (k, &i) in refs.iter().enumerate() {
        if k % 32 == 0 {
            cancel.check()?;
        }
        let p = &pts[i];
        cand.clear();
        for q in tree
            .query(p)
            .within::<SquaredEuclidean<f64>>(eps2)
            .unsorted()
            .execute()
        {
            let d = q.distance;
            groups.each_outside(q.item as usize, i, theiler, MAX_NEIGHBOURS, |j| {
                cand.push((d, j))
            });
        }
        cand.sort_by(|a: &(f64, usize), b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        hood.clear();
        hood.extend(cand.iter().take(MAX_NEIGHBOURS).map(|c| c.1));
        f(i, &hood);
    }
    Ok(())
}

/// As [`within`], by exhaustive search (more than 16 dimensions).
#[allow(clippy::too_many_arguments)]
fn brute(
    points: &[f64],
    dim: usize,
    usable: usize,
    refs: &[usize],
    eps2: f64,
    theiler: usize,
    cancel: &Cancel<'_>,
    f: &mut dyn FnMut(usize, &[usize]),
) -> Result<(), SeriesError> {
    let (mut cand, mut hood) = (Vec::new(), Vec::new());
    for &i in refs {
        cancel.check()?;
        let a = &points[i * dim..(i + 1) * dim];
        cand.clear();
        for j in (0..usable).filter(|&j| j.abs_diff(i) > theiler) {
            let b = &points[j * dim..(j + 1) * dim];
            let d = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>();
            if d <= eps2 {
                cand.push((d, j));
            }
        }
        cand.sort_by(|a: &(f64, usize), b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        hood.clear();
        hood.extend(cand.iter().take(MAX_NEIGHBOURS).map(|c| c.1));
        f(i, &hood);
    }
    Ok(())
}

/// Kantz's method with neighbourhood radius `eps` (`None`: the median
/// nearest-neighbour distance). The fit works as in Rosenstein's method.
pub fn kantz(
    x: &[f64],
    s: &RosensteinSettings,
    eps: Option<f64>,
) -> Result<(Divergence, f64), SeriesError> {
    kantz_cancellable(x, s, eps, &Cancel::never())
}

/// [`kantz`], stopping when `cancel` asks; over the reference points of a bounded search
/// where the delay vectors fill the embedding space (as [`super::rosenstein_cancellable`]).
pub fn kantz_cancellable(
    x: &[f64],
    s: &RosensteinSettings,
    eps: Option<f64>,
    cancel: &Cancel<'_>,
) -> Result<(Divergence, f64), SeriesError> {
    super::check_series(x)?;
    let e = Embedding::new(x, s.dim, s.lag)?;
    let k_len = s.trajectory_len.max(2);
    let count = e.count();
    if count <= k_len + 2 * s.theiler + 2 {
        return Err(SeriesError::TooShortForCurve {
            points: count,
            steps: k_len,
            theiler: s.theiler,
        });
    }
    let usable = count - k_len + 1;
    let m = s.dim;
    if let Some(v) = eps.filter(|v| v.is_nan() || *v <= 0.0) {
        return Err(SeriesError::BadRadius { eps: v });
    }
    // The reference points (and the median radius) of the bounded nearest-neighbour search.
    let (nn, sampling): (_, Sampling) =
        nearest_sampled(&e.points[..usable * m], m, s.theiler, cancel)?;
    let refs: Vec<usize> = nn.iter().map(|(i, _)| *i).collect();
    let eps = match eps {
        Some(v) => v,
        None => {
            let mut d: Vec<f64> = nn
                .iter()
                .filter_map(|(_, j)| *j)
                .map(|(_, d2)| d2.sqrt())
                .collect();
            if d.is_empty() {
                return Err(SeriesError::NoNeighbours);
            }
            d.sort_by(f64::total_cmp);
            d[d.len() / 2]
        }
    };
    let mut sums = vec![0.0; k_len];
    let mut counts = vec![0usize; k_len];
    let mut refs_found = 0;
    let mut accumulate = |i: usize, hood: &[usize]| {
        if hood.is_empty() {
            return;
        }
        refs_found += 1;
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
    };
    tree_size!(
        m,
        K => within::<K>(&e.points, m, usable, &refs, eps * eps, s.theiler, cancel, &mut accumulate),
        _ => brute(&e.points, m, usable, &refs, eps * eps, s.theiler, cancel, &mut accumulate)
    )?;
    if refs_found == 0 {
        return Err(SeriesError::NoneWithinRadius { eps });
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
            n: refs_found,
            sampling,
        },
        eps,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tree_neighbourhoods_match_exhaustive_search_with_ties() {
        // Flat, then a 4-level quantised orbit: neighbourhoods are mostly exact ties, many
        // beyond the cap, which both searches must resolve the same way.
        let mut v: f64 = 0.2;
        let x: Vec<f64> = (0..1500)
            .map(|i| {
                v = 3.9 * v * (1.0 - v);
                if i < 600 {
                    0.5
                } else {
                    (v * 4.0).floor() / 4.0 + 1e-3 * v
                }
            })
            .collect();
        // 5 is padded to the tree of 6.
        for dim in [1, 3, 5] {
            let e = Embedding::new(&x, dim, 1).unwrap();
            let usable = e.count() - 5;
            let (mut a, mut b) = (Vec::new(), Vec::new());
            let eps2 = 0.01;
            let refs: Vec<usize> = (0..usable).collect();
            let never = Cancel::never();
            tree_size!(
                dim,
                K => within::<K>(&e.points, dim, usable, &refs, eps2, 4, &never, &mut |i: usize, h: &[usize]| {
                    a.push((i, h.to_vec()))
                }),
                _ => unreachable!()
            )
            .unwrap();
            brute(
                &e.points,
                dim,
                usable,
                &refs,
                eps2,
                4,
                &never,
                &mut |i: usize, h: &[usize]| b.push((i, h.to_vec())),
            )
            .unwrap();
            assert_eq!(a, b, "dim {dim}");
            assert!(a.iter().all(|(_, h)| h.len() <= MAX_NEIGHBOURS));
            assert_eq!(a[0].1.len(), MAX_NEIGHBOURS);
        }
    }
}
