//! Nearest neighbours in an embedding, excluding temporal neighbours `|i − j| ≤ w` (the
//! Theiler window). A k-d tree for dimensions up to 16 (brute force above), and a
//! brute-force oracle for tests; k nearest in the Chebyshev distance (Eckmann, Cao).
//!
//! The tree is compiled for the sizes in [`TREE_DIMS`] only (each size is a separate copy
//! of the tree's code); a dimension between two of them is padded with zero coordinates
//! to the next, which leaves every distance, so every answer, exactly as it was.

use super::SeriesError;
use super::cancel::{Cancel, Stopped};
use super::groups::Groups;
use kiddo::{Chebyshev, ImmutableKdTree, SquaredEuclidean};
use rayon::prelude::*;
use std::num::NonZero;

/// For each point, its nearest neighbour `j` with `|i − j| > theiler` and the squared
/// distance, by exhaustive search (O(n²): the test oracle).
pub fn nearest_brute(points: &[f64], dim: usize, theiler: usize) -> Vec<Option<(usize, f64)>> {
    let n = points.len() / dim;
    (0..n)
        .map(|i| {
            let a = &points[i * dim..(i + 1) * dim];
            (0..n)
                .filter(|&j| i.abs_diff(j) > theiler)
                .map(|j| {
                    let b = &points[j * dim..(j + 1) * dim];
                    (
                        j,
                        a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>(),
                    )
                })
                .min_by(|x, y| x.1.total_cmp(&y.1).then(x.0.cmp(&y.0)))
        })
        .collect()
}

/// The dimensions the k-d tree is compiled for; others up to 16 are padded to the next.
pub const TREE_DIMS: [usize; 9] = [1, 2, 3, 4, 6, 8, 10, 12, 16];

/// Runs `$body` with the const `$k` set to the tree size for dimension `$dim` (the next
/// of [`TREE_DIMS`]), or `$other` above 16.
macro_rules! tree_size {
    ($dim:expr, $k:ident => $body:expr, _ => $other:expr) => {
        match $dim {
            1 => {
                const $k: usize = 1;
                $body
            }
            2 => {
                const $k: usize = 2;
                $body
            }
            3 => {
                const $k: usize = 3;
                $body
            }
            4 => {
                const $k: usize = 4;
                $body
            }
            5 | 6 => {
                const $k: usize = 6;
                $body
            }
            7 | 8 => {
                const $k: usize = 8;
                $body
            }
            9 | 10 => {
                const $k: usize = 10;
                $body
            }
            11 | 12 => {
                const $k: usize = 12;
                $body
            }
            13..=16 => {
                const $k: usize = 16;
                $body
            }
            _ => $other,
        }
    };
}
pub(crate) use tree_size;

/// Flat points of dimension `dim` as `[f64; K]` (`K ≥ dim`), zero-padded.
pub(crate) fn padded<const K: usize>(points: &[f64], dim: usize) -> Vec<[f64; K]> {
    debug_assert!(dim <= K);
    points
        .chunks_exact(dim)
        .map(|c| {
            let mut p = [0.0; K];
            p[..dim].copy_from_slice(c);
            p
        })
        .collect()
}

fn dist2<const K: usize>(a: &[f64; K], b: &[f64; K]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

/// Most reference points a neighbour statistic averages over where the points fill the
/// embedding space ([`FILL_DIMENSION`]): evenly spaced over the series.
pub const NOISE_REFERENCES: usize = 20_000;

/// The dimension of the cloud of delay vectors at the scale of nearest neighbours
/// (estimated on a probe) from which a search is bounded: a k-d tree's query then
/// approaches a scan of the series, and at that scale the data have no low-dimensional
/// structure for a nearest-neighbour method to follow (noise, or noise on a signal).
pub const FILL_DIMENSION: f64 = 4.0;

/// Points probed to estimate the fill dimension.
const PROBE: usize = 256;

/// Over which points a neighbour statistic was taken.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Sampling {
    /// Points that could be reference points.
    pub usable: usize,
    /// Reference points searched (all, or [`NOISE_REFERENCES`] evenly spaced).
    pub reference_points: usize,
    /// The cloud's estimated dimension at the nearest neighbours' scale, where it was
    /// probed (more than [`NOISE_REFERENCES`] usable points).
    pub fill_dimension: Option<f64>,
}

impl Sampling {
    /// Every point a reference point.
    fn all(n: usize) -> Self {
        Self {
            usable: n,
            reference_points: n,
            fill_dimension: None,
        }
    }

    /// Whether fewer than all points were searched.
    pub fn bounded(&self) -> bool {
        self.reference_points < self.usable
    }
}

/// Nearest neighbours outside the Theiler window, by k-d tree over distinct vectors.
struct Searcher<const K: usize> {
    pts: Vec<[f64; K]>,
    groups: Groups<K>,
    tree: ImmutableKdTree<f64, K>,
    theiler: usize,
}

impl<const K: usize> Searcher<K> {
    fn new(points: &[f64], dim: usize, theiler: usize) -> Option<Self> {
        let pts: Vec<[f64; K]> = padded(points, dim);
        // The tree holds each distinct vector once; a group answers with its smallest
        // member outside the window, which is the brute-force tie-break (nearest, then
        // lowest index).
        let groups = Groups::new(&pts);
        let tree = ImmutableKdTree::<f64, K>::new_from_slice(&groups.unique).ok()?;
        Some(Self {
            pts,
            groups,
            tree,
            theiler,
        })
    }

    fn best_of(
        &self,
        i: usize,
        found: &mut dyn Iterator<Item = (f64, usize)>,
    ) -> Option<(usize, f64)> {
        found
            .filter_map(|(d, g)| {
                self.groups
                    .first_outside(g, i, self.theiler)
                    .map(|j| (j, d))
            })
            .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
    }

    /// The nearest neighbour of point `i`; `prev` is point `i − 1`'s, if known.
    fn nearest(&self, i: usize, prev: Option<(usize, f64)>) -> Option<(usize, f64)> {
        let (n, gn) = (self.pts.len(), self.groups.unique.len());
        // Neighbours travel along trajectories: the successor of the previous point's
        // neighbour is usually close to the answer, so every point within its distance is
        // a short list (a few temporal neighbours and the true nearest one). Where it is
        // not close (maps, projections that do not fix the future) the radius would hold
        // many points: then a few nearest are asked for instead.
        let guess = prev
            .map(|(j, d2)| (j + 1, d2))
            .filter(|&(c, _)| c < n && c.abs_diff(i) > self.theiler);
        if let Some((c, d2_prev)) = guess {
            let r = dist2(&self.pts[i], &self.pts[c]);
            if r <= 16.0 * d2_prev {
                let found = self
                    .tree
                    .query(&self.pts[i])
                    .within::<SquaredEuclidean<f64>>(r)
                    .unsorted()
                    .execute();
                let best =
                    self.best_of(i, &mut found.iter().map(|q| (q.distance, q.item as usize)));
                if best.is_some() {
                    return best;
                }
            }
        }
        // Otherwise ask for more candidates until one lies outside the Theiler window.
        let mut k = 9.min(gn);
        loop {
            let found = self
                .tree
                .query(&self.pts[i])
                .nearest_n::<SquaredEuclidean<f64>>(NonZero::new(k.max(1)).unwrap())
                .execute();
            let best = self.best_of(i, &mut found.iter().map(|q| (q.distance, q.item as usize)));
            if best.is_some() || k >= gn {
                return best;
            }
            k = (2 * k).min(gn);
        }
    }

    /// The `k` nearest distances (squared, ascending, positive) of point `i` outside the
    /// Theiler window, fewer if the series has fewer.
    fn nearest_distances(&self, i: usize, k: usize) -> Vec<f64> {
        let gn = self.groups.unique.len();
        let mut ask = (k + 1).min(gn);
        loop {
            let found = self
                .tree
                .query(&self.pts[i])
                .nearest_n::<SquaredEuclidean<f64>>(NonZero::new(ask.max(1)).unwrap())
                .execute();
            let mut d: Vec<f64> = Vec::with_capacity(k);
            for q in &found {
                if q.distance > 0.0 {
                    self.groups
                        .each_outside(q.item as usize, i, self.theiler, k, |_| d.push(q.distance));
                }
            }
            if d.len() >= k || ask >= gn {
                d.truncate(k);
                return d;
            }
            ask = (2 * ask).min(gn);
        }
    }

    /// The cloud's dimension at the scale of nearest neighbours, from [`PROBE`] evenly
    /// spaced points: Levina and Bickel's maximum-likelihood estimate (NIPS 2004) with
    /// their `k` = 10 nearest distances `T₁ ≤ … ≤ T₁₀`, `1/D = ⟨ln(T₁₀/T_j)⟩_{j<10}`, the
    /// inverses averaged over the probe (MacKay and Ghahramani's correction).
    fn fill_dimension(&self) -> f64 {
        const K: usize = 10;
        let n = self.pts.len();
        let (mut inverse, mut count) = (0.0, 0usize);
        for p in 0..PROBE {
            let d = self.nearest_distances(p * n / PROBE, K);
            if d.len() < K {
                continue;
            }
            let last = 0.5 * d[K - 1].ln();
            inverse += d[..K - 1].iter().map(|t| last - 0.5 * t.ln()).sum::<f64>() / (K - 1) as f64;
            count += 1;
        }
        if count == 0 || inverse <= 0.0 {
            // No distinct neighbours to measure: nothing for a tree to exploit either.
            f64::INFINITY
        } else {
            count as f64 / inverse
        }
    }

    /// The nearest neighbour of each of `refs` (ascending), searched in parallel blocks,
    /// each the exact answer (ties to the lowest index), so that the result does not
    /// depend on the split; stops with `Interrupted` when the caller asks.
    fn search(
        &self,
        refs: &[usize],
        cancel: &Cancel<'_>,
    ) -> Result<Vec<Option<(usize, f64)>>, SeriesError> {
        const BLOCK: usize = 4096;
        // Asked every this many queries: milliseconds even on noise of a million samples.
        const ASK: usize = 32;
        let stopped = Stopped::default();
        let out: Vec<Option<(usize, f64)>> = refs
            .par_chunks(BLOCK)
            .flat_map_iter(|block| {
                let mut out: Vec<Option<(usize, f64)>> = Vec::with_capacity(block.len());
                for (k, &i) in block.iter().enumerate() {
                    if k % ASK == 0 && stopped.poll(cancel) {
                        break;
                    }
                    let prev = match (k.checked_sub(1).map(|p| block[p]), out.last()) {
                        (Some(p), Some(found)) if p + 1 == i => *found,
                        _ => None,
                    };
                    out.push(self.nearest(i, prev));
                }
                out
            })
            .collect();
        if stopped.seen() {
            return Err(SeriesError::Interrupted);
        }
        Ok(out)
    }
}

/// The reference points of a search over `n` points: all of them, unless there are more
/// than [`NOISE_REFERENCES`] and they fill [`FILL_DIMENSION`] or more dimensions.
fn references(n: usize, fill: impl FnOnce() -> f64) -> (Vec<usize>, Sampling) {
    if n <= NOISE_REFERENCES {
        return ((0..n).collect(), Sampling::all(n));
    }
    let d = fill();
    if d < FILL_DIMENSION {
        return (
            (0..n).collect(),
            Sampling {
                fill_dimension: Some(d),
                ..Sampling::all(n)
            },
        );
    }
    let refs = (0..NOISE_REFERENCES)
        .map(|k| k * n / NOISE_REFERENCES)
        .collect();
    (
        refs,
        Sampling {
            usable: n,
            reference_points: NOISE_REFERENCES,
            fill_dimension: Some(d),
        },
    )
}

/// Nearest neighbours of the reference points (all, or a bounded sample where the points
/// fill the embedding space: [`references`]): `(i, neighbour)` pairs, ascending in `i`.
pub(crate) type Pairs = Vec<(usize, Option<(usize, f64)>)>;

fn bounded<const K: usize>(
    points: &[f64],
    dim: usize,
    theiler: usize,
    cancel: &Cancel<'_>,
) -> Result<(Pairs, Sampling), SeriesError> {
    let n = points.len() / dim;
    let Some(s) = Searcher::<K>::new(points, dim, theiler) else {
        cancel.check()?;
        let nn = nearest_brute(points, dim, theiler);
        return Ok((nn.into_iter().enumerate().collect(), Sampling::all(n)));
    };
    let (refs, sampling) = references(n, || s.fill_dimension());
    let found = s.search(&refs, cancel)?;
    Ok((refs.into_iter().zip(found).collect(), sampling))
}

/// The nearest neighbour outside the Theiler window of each reference point of the
/// `dim`-dimensional `points` (dimensions 1–16; brute force above): every point, or
/// [`NOISE_REFERENCES`] evenly spaced ones where more are usable and the cloud fills
/// [`FILL_DIMENSION`] or more dimensions (white noise: there each query nears a scan).
pub(crate) fn nearest_sampled(
    points: &[f64],
    dim: usize,
    theiler: usize,
    cancel: &Cancel<'_>,
) -> Result<(Pairs, Sampling), SeriesError> {
    tree_size!(dim, K => bounded::<K>(points, dim, theiler, cancel), _ => {
        cancel.check()?;
        let nn = nearest_brute(points, dim, theiler);
        let n = nn.len();
        Ok((nn.into_iter().enumerate().collect(), Sampling::all(n)))
    })
}

/// As [`nearest_brute`], with a k-d tree (dimensions 1–16): every point, exact.
pub fn nearest_kdtree(points: &[f64], dim: usize, theiler: usize) -> Vec<Option<(usize, f64)>> {
    let n = points.len() / dim;
    let all: Vec<usize> = (0..n).collect();
    tree_size!(dim, K => match Searcher::<K>::new(points, dim, theiler) {
        Some(s) => s.search(&all, &Cancel::never()).expect("never cancelled"),
        None => nearest_brute(points, dim, theiler),
    }, _ => nearest_brute(points, dim, theiler))
}

/// The most neighbours a Chebyshev list holds (unless `min_nb` is larger): where more are
/// tied at the distance of the `min_nb`-th, those with the lowest indices are kept, so that
/// a flat stretch or coarsely quantised data cannot make the lists quadratic in length.
pub const MAX_TIED_NEIGHBOURS: usize = 64;

/// Neighbour lists by k-d tree: for each point the `min_nb` nearest outside the Theiler
/// window, plus any at the same distance as the last (at most [`MAX_TIED_NEIGHBOURS`]).
fn chebyshev_lists<const K: usize>(
    pts: &[[f64; K]],
    min_nb: usize,
    theiler: usize,
    cancel: &Cancel<'_>,
) -> Result<Vec<Vec<usize>>, SeriesError> {
    let n = pts.len();
    let groups = Groups::new(pts);
    let gn = groups.unique.len();
    let cap = min_nb.max(MAX_TIED_NEIGHBOURS);
    let tree = ImmutableKdTree::<f64, K>::new_from_slice(&groups.unique)
        .map_err(|e| SeriesError::Tree(format!("{e:?}")))?;
    let cheb = |a: &[f64; K], b: &[f64; K]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    };
    // Members outside the Theiler window of the groups found (at most `cap` from each),
    // nearest first, ties by index; returns the farthest group distance seen.
    let gather =
        |i: usize, found: &mut dyn Iterator<Item = (f64, usize)>, v: &mut Vec<(f64, usize)>| {
            v.clear();
            let mut far = f64::NEG_INFINITY;
            for (d, g) in found {
                far = far.max(d);
                groups.each_outside(g, i, theiler, cap, |j| v.push((d, j)));
            }
            v.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            far
        };
    // The list from gathered candidates: the `min_nb` nearest and their ties, up to `cap`.
    let list = |v: &[(f64, usize)]| {
        let r = v[min_nb - 1].0;
        let h: Vec<usize> = v
            .iter()
            .take_while(|q| q.0 <= r)
            .take(cap)
            .map(|q| q.1)
            .collect();
        (h, r)
    };
    let mut out: Vec<Vec<usize>> = Vec::with_capacity(n);
    let mut guess: Vec<(f64, usize)> = Vec::new();
    let mut cand: Vec<(f64, usize)> = Vec::new();
    let mut prev_r = f64::INFINITY;
    for (i, p) in pts.iter().enumerate() {
        if i % 256 == 0 {
            cancel.check()?;
        }
        // As in `Searcher::nearest`: the successors of the previous point's neighbours bound the
        // radius where they stay close (flows); otherwise a few nearest are asked for.
        guess.clear();
        if let Some(prev) = out.last() {
            guess.extend(
                prev.iter()
                    .map(|j| j + 1)
                    .filter(|&c| c < n && c.abs_diff(i) > theiler)
                    .map(|c| (cheb(p, &pts[c]), c)),
            );
        }
        if guess.len() >= min_nb {
            guess.sort_by(|a, b| a.0.total_cmp(&b.0));
            let r = guess[min_nb - 1].0;
            if r <= 4.0 * prev_r {
                let found = tree
                    .query(p)
                    .within::<Chebyshev<f64>>(r * (1.0 + 1e-12))
                    .unsorted()
                    .execute();
                gather(
                    i,
                    &mut found.iter().map(|q| (q.distance, q.item as usize)),
                    &mut cand,
                );
                if cand.len() >= min_nb {
                    let (h, r) = list(&cand);
                    prev_r = r;
                    out.push(h);
                    continue;
                }
            }
        }
        let mut k = (min_nb + 8).min(gn);
        loop {
            let found = tree
                .query(p)
                .nearest_n::<Chebyshev<f64>>(NonZero::new(k.max(1)).unwrap())
                .execute();
            let far = gather(
                i,
                &mut found.iter().map(|q| (q.distance, q.item as usize)),
                &mut cand,
            );
            // Enough, with no tie possibly hidden beyond the k groups asked for.
            if cand.len() >= min_nb && (k >= gn || far > cand[min_nb - 1].0) {
                let (h, r) = list(&cand);
                prev_r = r;
                out.push(h);
                break;
            }
            if k >= gn {
                return Err(SeriesError::TooFewNeighbours {
                    point: i,
                    needed: min_nb,
                    theiler,
                });
            }
            k = (2 * k).min(gn);
        }
    }
    Ok(out)
}

/// For the `count` delay vectors `(x_i, x_{i+L}, …)` of dimension `dim` (1–16): the
/// `min_nb` nearest in the Chebyshev distance outside the Theiler window, plus any tied
/// with the last, nearest first.
pub(crate) fn chebyshev_neighbours(
    x: &[f64],
    count: usize,
    dim: usize,
    lag: usize,
    min_nb: usize,
    theiler: usize,
    cancel: &Cancel<'_>,
) -> Result<Vec<Vec<usize>>, SeriesError> {
    tree_size!(dim, K => {
        let pts: Vec<[f64; K]> = (0..count)
            .map(|i| std::array::from_fn(|c| if c < dim { x[i + c * lag] } else { 0.0 }))
            .collect();
        chebyshev_lists::<K>(&pts, min_nb, theiler, cancel)
    }, _ => Err(SeriesError::TooManyDimensions { dim }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_dimension_takes_the_next_listed_tree() {
        for d in 1..=16usize {
            let k = tree_size!(d, K => K, _ => 0);
            assert_eq!(k, *TREE_DIMS.iter().find(|&&t| t >= d).unwrap(), "dim {d}");
        }
        assert_eq!(tree_size!(17usize, K => K, _ => 0), 0);
    }

    #[test]
    fn kdtree_matches_brute_force() {
        for dim in [1, 2, 3, 5, 9, 13] {
            let pts = crate::reference_systems::white_noise(300 * dim, 3 + dim as u64);
            for w in [0, 3, 40] {
                let a = nearest_brute(&pts, dim, w);
                let b = nearest_kdtree(&pts, dim, w);
                for (x, y) in a.iter().zip(&b) {
                    let (x, y) = (x.unwrap(), y.unwrap());
                    assert!(
                        (x.1 - y.1).abs() < 1e-12,
                        "dim {dim}, w {w}: {x:?} vs {y:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn chebyshev_neighbours_match_brute_force() {
        // A smooth orbit (so the successor guess is exercised) plus a rough one.
        let x: Vec<f64> = (0..2000)
            .map(|i| (0.05 * i as f64).sin() + 0.3 * (0.173 * i as f64).cos())
            .collect();
        for (dim, lag, k, w) in [(1, 1, 1, 0), (3, 4, 5, 10), (5, 2, 8, 30)] {
            let count = x.len() - dim * lag;
            let got = chebyshev_neighbours(&x, count, dim, lag, k, w, &Cancel::never()).unwrap();
            for (i, hood) in got.iter().enumerate() {
                let d = |j: usize| {
                    (0..dim)
                        .map(|c| (x[i + c * lag] - x[j + c * lag]).abs())
                        .fold(0.0, f64::max)
                };
                let mut all: Vec<f64> = (0..count).filter(|j| j.abs_diff(i) > w).map(d).collect();
                all.sort_by(f64::total_cmp);
                let r = all[k - 1];
                let want = all.iter().filter(|v| **v <= r).count();
                assert_eq!(hood.len(), want, "dim {dim}, point {i}");
                assert!(hood.iter().all(|&j| d(j) <= r && j.abs_diff(i) > w));
            }
        }
    }

    /// Brute-force Chebyshev lists with the documented tie rule: the `k` nearest by
    /// (distance, index), their ties, at most `max(k, MAX_TIED_NEIGHBOURS)`.
    fn cheb_brute(
        x: &[f64],
        count: usize,
        dim: usize,
        lag: usize,
        k: usize,
        w: usize,
    ) -> Vec<Vec<usize>> {
        (0..count)
            .map(|i| {
                let d = |j: usize| {
                    (0..dim)
                        .map(|c| (x[i + c * lag] - x[j + c * lag]).abs())
                        .fold(0.0, f64::max)
                };
                let mut all: Vec<(f64, usize)> = (0..count)
                    .filter(|j| j.abs_diff(i) > w)
                    .map(|j| (d(j), j))
                    .collect();
                all.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                let r = all[k - 1].0;
                all.iter()
                    .take_while(|q| q.0 <= r)
                    .take(k.max(MAX_TIED_NEIGHBOURS))
                    .map(|q| q.1)
                    .collect()
            })
            .collect()
    }

    /// A flat stretch, then coarsely quantised chaos (a 3-bit ADC): exact ties everywhere.
    fn tied_series(n: usize) -> Vec<f64> {
        let mut v: f64 = 0.3;
        (0..n)
            .map(|i| {
                if i < n / 2 {
                    0.5
                } else {
                    v = 3.9 * v * (1.0 - v);
                    (v * 8.0).floor() / 8.0
                }
            })
            .collect()
    }

    #[test]
    fn ties_give_the_brute_force_answer() {
        let x = tied_series(1200);
        for dim in [1, 2, 4] {
            for w in [0, 5] {
                let pts: Vec<f64> = (0..x.len() - dim)
                    .flat_map(|i| x[i..i + dim].to_vec())
                    .collect();
                assert_eq!(
                    nearest_kdtree(&pts, dim, w),
                    nearest_brute(&pts, dim, w),
                    "dim {dim}, w {w}"
                );
            }
        }
        for (dim, lag, k, w) in [(1, 1, 1, 0), (2, 1, 4, 3), (3, 2, 70, 10)] {
            let count = x.len() - dim * lag;
            let got = chebyshev_neighbours(&x, count, dim, lag, k, w, &Cancel::never()).unwrap();
            let want = cheb_brute(&x, count, dim, lag, k, w);
            assert_eq!(got, want, "dim {dim}, k {k}");
            assert!(got.iter().all(|h| h.len() <= k.max(MAX_TIED_NEIGHBOURS)));
            // The flat half has hundreds of ties: the cap is what bounds the lists.
            assert_eq!(got[0].len(), k.max(MAX_TIED_NEIGHBOURS));
        }
    }
}
