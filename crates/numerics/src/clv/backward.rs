//! The backward pass: `C_{j-1} = R_j⁻¹ C_j` with unit columns from a seeded random
//! upper-triangular start; growth rates, angles, vectors and the convergence check.

use super::angles::{Principal, acos_unit, histogram, summarise, unsigned_angle};
use super::forward::Recorder;
use super::upper::Upper;
use super::{Angles, Clv, ClvConfig, ClvFailure, Convergence, PairAngle, Rows};
use crate::error::NumericalError;

/// Computes the vectors from what the forward pass kept; a failed pass gives a partial
/// result over what it finished.
pub(crate) fn finish(
    rec: Recorder,
    cfg: &ClvConfig,
    failure: Option<NumericalError>,
) -> Result<Clv, ClvFailure> {
    let plan = &rec.plan;
    match failure {
        None => Ok(solve(&rec, cfg, plan.nw, plan.nb, 2 * plan.nb, true)),
        Some(error) if rec.done == 0 => Err(ClvFailure {
            error,
            partial: None,
        }),
        Some(error) => {
            let nw = plan.nw.min(rec.done);
            let after = rec.done - nw;
            let partial = solve(&rec, cfg, nw, plan.nb.min(after), after, false);
            Err(ClvFailure {
                error,
                partial: Some(Box::new(partial)),
            })
        }
    }
}

/// Scales `v` to unit length; returns the length it had.
fn normalise(v: &mut [f64]) -> f64 {
    let norm = v.iter().map(|a| a * a).sum::<f64>().sqrt();
    v.iter_mut().for_each(|a| *a /= norm);
    norm
}

/// The vectors over `nw` window intervals with production and check backward spans of
/// `nb` and `nbc` intervals.
fn solve(rec: &Recorder, cfg: &ClvConfig, nw: usize, nb: usize, nbc: usize, complete: bool) -> Clv {
    let plan = &rec.plan;
    let (n, k, tau) = (plan.n, plan.k, plan.tau);
    let p = plan.packed();
    let r_of = |j: usize| &rec.r[(j - 1) * p..j * p];
    let mut growth = vec![0.0; k];

    // The check's backward pass, from twice as far, to the window's end only.
    let mut c_check = Upper::random(k, cfg.seed.wrapping_add(1));
    for j in (nw + 1..=nw + nbc).rev() {
        c_check.step_back(r_of(j), &mut growth);
    }

    // The production pass, from the end of its backward span to the window's start.
    let mut c = Upper::random(k, cfg.seed);
    for j in (nw + 1..=nw + nb).rev() {
        c.step_back(r_of(j), &mut growth);
    }
    let end: Vec<f64> = (0..k)
        .map(|i| unsigned_angle(&c.column(i), &c_check.column(i)))
        .collect();
    let mut gram = vec![0.0; k * k];

    let (unsorted, stderr, _) = rec.acc.estimates();
    let split = cfg.split.unwrap_or_else(|| {
        unsorted
            .iter()
            .zip(&stderr)
            .take_while(|(l, s)| **l >= -3.0 * if s.is_finite() { **s } else { 0.0 })
            .count()
    });
    let split = split.min(k);
    let mut principal = (split > 0 && split < k).then(|| Principal::new(k, split));
    let npairs = k * (k - 1) / 2;
    let mut pair_values = vec![0f32; npairs * (nw + 1)];
    let mut subspace = vec![0.0; if principal.is_some() { nw + 1 } else { 0 }];
    let mut smallest = vec![0.0; if npairs > 0 { nw + 1 } else { 0 }];
    let mut log_growth = vec![0.0; nw * k];
    let row_j: Vec<usize> = (0..=nw)
        .filter(|&j| plan.is_row(j))
        .take(rec.row_t.len())
        .collect();
    let mut vectors = if plan.vectors {
        rec.row_q[..row_j.len() * n * k].to_vec()
    } else {
        Vec::new()
    };
    let mut next_row = row_j.len();
    let mut vcol = vec![0.0; n];
    for j in (0..=nw).rev() {
        // c is C_j here.
        let mut pair = 0;
        let mut small = f64::INFINITY;
        if npairs > 0 {
            c.gram(&mut gram);
        }
        for a in 0..k {
            for b in a + 1..k {
                let angle = pair_angle(&c, gram[a * k + b], a, b);
                pair_values[pair * (nw + 1) + j] = angle as f32;
                small = small.min(angle);
                pair += 1;
            }
        }
        if npairs > 0 {
            smallest[j] = small;
        }
        if let Some(pr) = principal.as_mut() {
            subspace[j] = pr.angle(&c);
        }
        if next_row > 0 && row_j[next_row - 1] == j {
            next_row -= 1;
            if plan.vectors {
                let block = &mut vectors[next_row * n * k..(next_row + 1) * n * k];
                frame_times_c(n, k, block, &c, &mut vcol);
            }
        }
        if j > 0 {
            c.step_back(r_of(j), &mut growth);
            log_growth[(j - 1) * k..j * k].copy_from_slice(&growth);
        }
    }
    // c is C_0: the start's vectors, and the check's forward frame there.
    let mut v_start = rec.q_start.clone();
    frame_times_c(n, k, &mut v_start, &c, &mut vcol);
    let start = super::start_check::moves(n, k, &v_start, &rec.check_start);

    let window_time = nw as f64 * tau;
    let exponents: Vec<f64> = (0..k)
        .map(|i| (0..nw).map(|j| log_growth[j * k + i]).sum::<f64>() / window_time)
        .collect();
    let mut cum = vec![0.0; k];
    let mut row_growth = Vec::with_capacity(row_j.len() * k);
    let mut jj = 0;
    for &j in &row_j {
        while jj < j {
            for i in 0..k {
                cum[i] += log_growth[jj * k + i];
            }
            jj += 1;
        }
        row_growth.extend_from_slice(&cum);
    }

    let times: Vec<f64> = (0..=nw).map(|j| rec.row_t[0] + j as f64 * tau).collect();
    let mut pairs = Vec::with_capacity(npairs);
    let mut pair = 0;
    for a in 0..k {
        for b in a + 1..k {
            let mut vals: Vec<f64> = pair_values[pair * (nw + 1)..(pair + 1) * (nw + 1)]
                .iter()
                .map(|&v| v as f64)
                .collect();
            if let Some(summary) = summarise(&mut vals, &times) {
                pairs.push(PairAngle {
                    i: a + 1,
                    j: b + 1,
                    summary,
                });
            }
            pair += 1;
        }
    }
    let histogram = if principal.is_some() {
        histogram("subspace", &subspace)
    } else {
        histogram("smallest pair", &smallest)
    };
    let angles = Angles {
        split,
        subspace: summarise(&mut subspace, &times),
        smallest_pair: summarise(&mut smallest, &times),
        pairs,
        histogram,
    };
    let worst = start
        .iter()
        .flatten()
        .chain(&end)
        .fold(0.0f64, |a, &b| a.max(b));
    let rows = Rows {
        t: rec.row_t[..row_j.len()].to_vec(),
        states: rec.row_x[..row_j.len() * n].to_vec(),
        vectors,
        log_growth: row_growth,
    };
    Clv {
        n,
        k,
        window: [rec.row_t[0], rec.row_t[0] + window_time],
        tau,
        intervals: nw as u64,
        forward_span: plan.nf as f64 * tau,
        backward_span: nb as f64 * tau,
        exponents,
        gram_schmidt: unsorted,
        gram_schmidt_stderr: stderr,
        angles,
        convergence: Convergence {
            forward_span: plan.nc as f64 * tau,
            backward_span: nbc as f64 * tau,
            start,
            end,
            worst,
        },
        frame: plan.frame,
        tangents: rec.tangents,
        memory_bytes: plan.bytes(),
        complete,
        rows,
    }
}

/// The angle between columns `a < b` of `C` whose dot product is `dot`: `acos |dot|` where
/// that is well conditioned, `2 asin(|c_a ∓ c_b| / 2)` when the angle is small (below
/// about 18°, where `acos` would lose digits).
#[inline]
fn pair_angle(c: &Upper, dot: f64, a: usize, b: usize) -> f64 {
    if dot.abs() < 0.95 {
        return acos_unit(dot.abs());
    }
    let s = dot.signum();
    let mut d = -0.0;
    for r in 0..=a {
        let e = c.at(r, a) - s * c.at(r, b);
        d += e * e;
    }
    for r in a + 1..=b {
        d += c.at(r, b) * c.at(r, b);
    }
    2.0 * (d.sqrt() / 2.0).min(1.0).asin()
}

/// Overwrites the column-major `n × K` frame `q` with `Q C` (unit columns).
fn frame_times_c(n: usize, k: usize, q: &mut [f64], c: &Upper, col: &mut [f64]) {
    // Column i of Q C uses columns 0..=i of Q: go from the last so those are still Q's.
    for i in (0..k).rev() {
        col.fill(0.0);
        for l in 0..=i {
            let w = c.at(l, i);
            let ql = &q[l * n..(l + 1) * n];
            col.iter_mut().zip(ql).for_each(|(a, b)| *a += w * b);
        }
        normalise(col);
        q[i * n..(i + 1) * n].copy_from_slice(col);
    }
}
