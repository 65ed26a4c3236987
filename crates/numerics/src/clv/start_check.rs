//! The convergence check at the window's start: with a check frame that started twice as
//! far before the window, `v_i` becomes the direction of the check's forward flag
//! `span(q'_1..q'_i)` that lies in the backward subspace `span(v_i..v_K)`.

use super::angles::unsigned_angle;
use crate::linalg::Householder;

/// Vectors checked when `K` is larger than this: the first and last [`ENDS`].
const ALL_UP_TO: usize = 64;
/// See [`ALL_UP_TO`].
const ENDS: usize = 8;

/// The angle each start vector moves (`v`: unit CLVs, `q`: the check's orthonormal frame,
/// both column-major `n × K`).
pub(crate) fn moves(n: usize, k: usize, v: &[f64], q: &[f64]) -> Vec<Option<f64>> {
    (0..k)
        .map(|i| (k <= ALL_UP_TO || i < ENDS || i + ENDS >= k).then(|| one(n, k, i, v, q)))
        .collect()
}

/// The move of `v_i` (0-based): the unit `w` of `span(v_i..v_K)` nearest the check's
/// `span(q'_0..q'_i)`, projected there; its angle to `v_i`.
fn one(n: usize, k: usize, i: usize, v: &[f64], q: &[f64]) -> f64 {
    let m = k - i;
    let mut u = v[i * n..k * n].to_vec();
    let mut rd = vec![0.0; m];
    Householder::new(n, m).factor(&mut u, &mut rd);
    // W = Q'ᵀ U over the check's first i + 1 columns: (i + 1) × m, column-major.
    let f = i + 1;
    let mut w = vec![0.0; f * m];
    for c in 0..m {
        for r in 0..f {
            w[c * f + r] = dot(&q[r * n..(r + 1) * n], &u[c * n..(c + 1) * n]);
        }
    }
    // The largest right singular vector of W by power iteration from e_0 (v_i itself).
    let mut a = vec![0.0; m];
    a[0] = 1.0;
    let mut wa = vec![0.0; f];
    let mut last = 0.0;
    for _ in 0..2000 {
        for r in 0..f {
            wa[r] = (0..m).map(|c| w[c * f + r] * a[c]).sum();
        }
        for c in 0..m {
            a[c] = dot(&w[c * f..(c + 1) * f], &wa);
        }
        let norm = dot(&a, &a).sqrt();
        if norm.is_nan() || norm <= 0.0 {
            return std::f64::consts::FRAC_PI_2;
        }
        a.iter_mut().for_each(|x| *x /= norm);
        if (norm - last).abs() <= 1e-15 * norm {
            break;
        }
        last = norm;
    }
    for r in 0..f {
        wa[r] = (0..m).map(|c| w[c * f + r] * a[c]).sum();
    }
    // Its projection on the check's flag, in state space.
    let mut proj = vec![0.0; n];
    for r in 0..f {
        let qr = &q[r * n..(r + 1) * n];
        proj.iter_mut().zip(qr).for_each(|(p, x)| *p += wa[r] * x);
    }
    let norm = dot(&proj, &proj).sqrt();
    if norm.is_nan() || norm <= 0.0 {
        return std::f64::consts::FRAC_PI_2;
    }
    proj.iter_mut().for_each(|x| *x /= norm);
    unsigned_angle(&proj, &v[i * n..(i + 1) * n])
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
