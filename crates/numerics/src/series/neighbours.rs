//! Nearest neighbours in an embedding, excluding temporal neighbours `|i − j| ≤ w` (the
//! Theiler window). A k-d tree for dimensions up to 16 (brute force above), and a
//! brute-force oracle for tests.

use kiddo::{ImmutableKdTree, SquaredEuclidean};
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

fn dist2<const K: usize>(a: &[f64; K], b: &[f64; K]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

fn kdtree<const K: usize>(points: &[f64], theiler: usize) -> Vec<Option<(usize, f64)>> {
    let pts: Vec<[f64; K]> = points
        .chunks_exact(K)
        .map(|c| c.try_into().unwrap())
        .collect();
    let n = pts.len();
    let Ok(tree) = ImmutableKdTree::<f64, K>::new_from_slice(&pts) else {
        return nearest_brute(points, K, theiler);
    };
    let mut out: Vec<Option<(usize, f64)>> = Vec::with_capacity(n);
    for i in 0..n {
        // Neighbours travel along trajectories: the successor of the previous point's
        // neighbour is usually close to the answer, so every point within its distance is
        // a short list (a few temporal neighbours and the true nearest one).
        let guess = out
            .last()
            .copied()
            .flatten()
            .map(|(j, _)| j + 1)
            .filter(|&c| c < n && c.abs_diff(i) > theiler);
        if let Some(c) = guess {
            let r = dist2(&pts[i], &pts[c]);
            let found = tree
                .query(&pts[i])
                .within::<SquaredEuclidean<f64>>(r)
                .unsorted()
                .execute();
            let best = found
                .iter()
                .filter(|q| (q.item as usize).abs_diff(i) > theiler)
                .min_by(|a, b| a.distance.total_cmp(&b.distance).then(a.item.cmp(&b.item)));
            if let Some(b) = best {
                out.push(Some((b.item as usize, b.distance)));
                continue;
            }
        }
        // Otherwise ask for more candidates until one lies outside the Theiler window.
        let mut k = (2 * theiler + 8).min(n);
        let found = loop {
            let found = tree
                .query(&pts[i])
                .nearest_n::<SquaredEuclidean<f64>>(NonZero::new(k.max(1)).unwrap())
                .execute();
            let best = found
                .iter()
                .filter(|r| (r.item as usize).abs_diff(i) > theiler)
                .min_by(|a, b| a.distance.total_cmp(&b.distance).then(a.item.cmp(&b.item)))
                .map(|b| (b.item as usize, b.distance));
            if best.is_some() || k >= n {
                break best;
            }
            k = (2 * k).min(n);
        };
        out.push(found);
    }
    out
}

/// As [`nearest_brute`], with a k-d tree (dimensions 1–16).
pub fn nearest_kdtree(points: &[f64], dim: usize, theiler: usize) -> Vec<Option<(usize, f64)>> {
    macro_rules! dispatch {
        ($($k:literal)*) => {
            match dim {
                $($k => kdtree::<$k>(points, theiler),)*
                _ => nearest_brute(points, dim, theiler),
            }
        };
    }
    dispatch!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kdtree_matches_brute_force() {
        let mut s = 3u64;
        for dim in [1, 2, 3, 5, 9] {
            let pts: Vec<f64> = (0..300 * dim)
                .map(|_| {
                    s = s
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    (s >> 11) as f64 / (1u64 << 53) as f64
                })
                .collect();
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
}
