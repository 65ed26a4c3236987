//! Householder QR of larger frames with the matrix held by rows, so that every inner loop
//! runs along a row, across columns: `w_c += v_i a_ic` and `a_ic -= f_c v_i`. Each column's
//! sums are still formed in row order, one product at a time, so the arithmetic (and every
//! number, up to the sign of an exact zero) is that of the column-by-column code in
//! [`super`]; only the loops are turned round, and run over whole rows, so that the
//! compiler does several columns in one instruction. The widest vector unit
//! the processor has is chosen at run time (AVX-512, AVX2 or the baseline SSE2); no fused
//! multiply–add is used, so the numbers are the same on every machine.

/// Frames with at least this many rows take the row-wise kernel (smaller ones are
/// unrolled column by column) ...
pub(crate) const MIN_ROWS: usize = 13;

/// ... if they have at least this many columns (narrow rows are too short to pay).
pub(crate) const MIN_COLUMNS: usize = 8;

/// Scratch of the row-wise kernel: the matrix and `Q` by rows, and one row of sums.
#[derive(Debug, Clone, Default)]
pub(crate) struct RowScratch {
    m: Vec<f64>,
    q: Vec<f64>,
    w: Vec<f64>,
    /// The reflector being applied, gathered from its column.
    v: Vec<f64>,
}

impl RowScratch {
    /// Scratch for `n × k` matrices.
    pub(crate) fn new(n: usize, k: usize) -> Self {
        Self {
            m: vec![0.0; n * k],
            q: vec![0.0; n * k],
            w: vec![0.0; k],
            v: vec![0.0; n],
        }
    }
}

/// The arguments of one factorisation (so that the dispatching wrappers stay short).
pub(crate) struct Job<'a> {
    pub n: usize,
    pub k: usize,
    pub beta: &'a mut [f64],
    pub a: &'a mut [f64],
    pub r_diag: &'a mut [f64],
    pub r_packed: Option<&'a mut [f64]>,
}

/// Factors `job.a` (column-major `n × k`) as [`super::Householder::factor_full`] does.
pub(crate) fn factor(s: &mut RowScratch, job: Job<'_>) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: the processor has AVX-512F (checked just above).
            return unsafe { factor_avx512(s, job) };
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor has AVX2 (checked just above).
            return unsafe { factor_avx2(s, job) };
        }
    }
    factor_rows(s, job)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn factor_avx512(s: &mut RowScratch, job: Job<'_>) {
    factor_rows(s, job)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn factor_avx2(s: &mut RowScratch, job: Job<'_>) {
    factor_rows(s, job)
}

/// `w[c] = Σ_i v[i] rows[i][col0 + c]`, summed in row order one product at a time;
/// `rows` holds `v.len()` rows of `k`. Four rows go through each pass over `w`.
#[inline(always)]
fn accumulate(w: &mut [f64], v: &[f64], rows: &[f64], k: usize, col0: usize) {
    let len = w.len();
    let row = |i: usize| &rows[i * k + col0..i * k + col0 + len];
    let (v0, r0) = (v[0], row(0));
    w.iter_mut().zip(r0).for_each(|(a, r)| *a = v0 * r);
    let mut i = 1;
    while i + 4 <= v.len() {
        let (r0, r1, r2, r3) = (row(i), row(i + 1), row(i + 2), row(i + 3));
        let (v0, v1, v2, v3) = (v[i], v[i + 1], v[i + 2], v[i + 3]);
        for c in 0..len {
            w[c] = w[c] + v0 * r0[c] + v1 * r1[c] + v2 * r2[c] + v3 * r3[c];
        }
        i += 4;
    }
    for (i, &vi) in v.iter().enumerate().skip(i) {
        w.iter_mut().zip(row(i)).for_each(|(a, r)| *a += vi * r);
    }
}

/// `rows[i][col0 + c] -= f[c] v[i]` for the `v.len()` rows of `k` in `rows`.
#[inline(always)]
fn update(rows: &mut [f64], f: &[f64], v: &[f64], k: usize, col0: usize) {
    let len = f.len();
    let mut chunks = rows.chunks_exact_mut(4 * k);
    let mut i = 0;
    for block in &mut chunks {
        let (a, rest) = block.split_at_mut(k);
        let (b, rest) = rest.split_at_mut(k);
        let (c_, d) = rest.split_at_mut(k);
        let (a, b, c_, d) = (
            &mut a[col0..col0 + len],
            &mut b[col0..col0 + len],
            &mut c_[col0..col0 + len],
            &mut d[col0..col0 + len],
        );
        let (v0, v1, v2, v3) = (v[i], v[i + 1], v[i + 2], v[i + 3]);
        for c in 0..len {
            let fc = f[c];
            a[c] -= fc * v0;
            b[c] -= fc * v1;
            c_[c] -= fc * v2;
            d[c] -= fc * v3;
        }
        i += 4;
    }
    for (row, &vi) in chunks.into_remainder().chunks_exact_mut(k).zip(&v[i..]) {
        row[col0..col0 + len]
            .iter_mut()
            .zip(f)
            .for_each(|(r, fc)| *r -= fc * vi);
    }
}

#[inline(always)]
fn factor_rows(s: &mut RowScratch, job: Job<'_>) {
    let Job {
        n,
        k,
        beta,
        a,
        r_diag,
        mut r_packed,
    } = job;
    let (m, q, w) = (&mut s.m[..n * k], &mut s.q[..n * k], &mut s.w[..k]);
    let s_v = &mut s.v;
    for c in 0..k {
        for i in 0..n {
            m[i * k + c] = a[c * n + i];
        }
    }
    for j in 0..k {
        let alpha = m[j * k + j];
        beta[j] = 0.0;
        if j + 1 == n {
            r_diag[j] = alpha;
            continue;
        }
        let mut tail = -0.0;
        for i in j + 1..n {
            let v = m[i * k + j];
            tail += v * v;
        }
        let norm = (alpha * alpha + tail).sqrt();
        if norm == 0.0 || !norm.is_finite() {
            r_diag[j] = norm;
            for i in j..n {
                m[i * k + j] = 0.0;
            }
            continue;
        }
        let sign = if alpha >= 0.0 { 1.0 } else { -1.0 };
        let v0 = alpha + sign * norm;
        m[j * k + j] = v0;
        beta[j] = 2.0 / (v0 * v0 + tail);
        r_diag[j] = -sign * norm;
        if j + 1 == k {
            continue;
        }
        let v = &mut s_v[j..n];
        for (i, vi) in (j..n).zip(v.iter_mut()) {
            *vi = m[i * k + j];
        }
        // Whole rows, so that every loop has the same length: the sums of columns up to
        // j are dropped, and those columns take `x - 0 · v`, unchanged.
        accumulate(w, v, &m[j * k..], k, 0);
        w[..=j].fill(0.0);
        w.iter_mut().for_each(|x| *x *= beta[j]);
        update(&mut m[j * k..], w, v, k, 0);
    }
    if let Some(rp) = r_packed.as_deref_mut() {
        for c in 0..k {
            let base = c * (c + 1) / 2;
            for i in 0..c {
                rp[base + i] = m[i * k + c];
            }
        }
    }
    q.fill(0.0);
    for j in 0..k {
        q[j * k + j] = 1.0;
    }
    for j in (0..k).rev() {
        if beta[j] == 0.0 {
            continue;
        }
        let v = &mut s_v[j..n];
        for (i, vi) in (j..n).zip(v.iter_mut()) {
            *vi = m[i * k + j];
        }
        // Whole rows again: Q's columns before j are zero in these rows.
        accumulate(w, v, &q[j * k..], k, 0);
        w[..j].fill(0.0);
        w.iter_mut().for_each(|x| *x *= beta[j]);
        update(&mut q[j * k..], w, v, k, 0);
    }
    for j in 0..k {
        let out = &mut a[j * n..(j + 1) * n];
        if super::make_positive(j, k, r_diag, r_packed.as_deref_mut()) {
            for (i, o) in out.iter_mut().enumerate() {
                *o = -q[i * k + j];
            }
        } else {
            for (i, o) in out.iter_mut().enumerate() {
                *o = q[i * k + j];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_vector_width_gives_the_same_bits() {
        // The dispatched kernel (the widest unit here) against the baseline build.
        let (n, k) = (40, 40);
        let a0: Vec<f64> = (0..n * k)
            .map(|i| ((i * 7919) % 1013) as f64 / 101.3 - 5.0)
            .collect();
        let run = |wide: bool| {
            let mut s = RowScratch::new(n, k);
            let (mut a, mut beta, mut d, mut rp) = (
                a0.clone(),
                vec![0.0; k],
                vec![0.0; k],
                vec![0.0; k * (k + 1) / 2],
            );
            let job = Job {
                n,
                k,
                beta: &mut beta,
                a: &mut a,
                r_diag: &mut d,
                r_packed: Some(&mut rp),
            };
            if wide {
                factor(&mut s, job)
            } else {
                factor_rows(&mut s, job)
            }
            [a, d, rp]
                .concat()
                .iter()
                .map(|x| x.to_bits())
                .collect::<Vec<_>>()
        };
        assert_eq!(run(true), run(false));
    }
}
