//! Small dense kernels on column-major buffers, allocation-free: the tangent product
//! `J·Q`, Householder QR with a positive diagonal, `ln |det A|`, and an LU factorisation
//! (row-major, for the implicit stepper's Newton matrix).

mod rows;

/// The tangent product `out = J · Q`: `J` row-major `n × n` (as
/// [`JacobianWorkspace`](crate::jacobian::JacobianWorkspace) writes it), `Q` and `out`
/// column-major `n × k`. Dimensions up to 12 use unrolled kernels.
#[inline]
pub fn tangent_product(n: usize, jac: &[f64], q: &[f64], out: &mut [f64]) {
    match n {
        1 => fixed::<1>(jac, q, out),
        2 => fixed::<2>(jac, q, out),
        3 => fixed::<3>(jac, q, out),
        4 => fixed::<4>(jac, q, out),
        5 => fixed::<5>(jac, q, out),
        6 => fixed::<6>(jac, q, out),
        7 => fixed::<7>(jac, q, out),
        8 => fixed::<8>(jac, q, out),
        9 => fixed::<9>(jac, q, out),
        10 => fixed::<10>(jac, q, out),
        11 => fixed::<11>(jac, q, out),
        12 => fixed::<12>(jac, q, out),
        _ => dynamic(n, jac, q, out),
    }
}

#[inline(always)]
fn fixed<const N: usize>(jac: &[f64], q: &[f64], out: &mut [f64]) {
    let rows: &[[f64; N]] = jac[..N * N].as_chunks::<N>().0;
    for (qc, oc) in q.chunks_exact(N).zip(out.chunks_exact_mut(N)) {
        let qc: &[f64; N] = qc.try_into().unwrap();
        for (row, o) in rows.iter().zip(oc.iter_mut()) {
            let mut s = 0.0;
            for l in 0..N {
                s += row[l] * qc[l];
            }
            *o = s;
        }
    }
}

fn dynamic(n: usize, jac: &[f64], q: &[f64], out: &mut [f64]) {
    for (qc, oc) in q.chunks_exact(n).zip(out.chunks_exact_mut(n)) {
        for (row, o) in jac.chunks_exact(n).zip(oc.iter_mut()) {
            *o = row.iter().zip(qc).map(|(a, b)| a * b).sum();
        }
    }
}

/// Householder QR of an `n × k` matrix (`k ≤ n`), in place: scratch sized once.
#[derive(Debug, Clone)]
pub struct Householder {
    n: usize,
    k: usize,
    q: Vec<f64>,
    beta: Vec<f64>,
    /// The row-wise kernel's scratch, for frames of [`rows::MIN_ROWS`] rows or more and
    /// [`rows::MIN_COLUMNS`] columns or more.
    rows: Option<rows::RowScratch>,
}

impl Householder {
    /// Scratch for `n × k` matrices.
    pub fn new(n: usize, k: usize) -> Self {
        assert!(k <= n, "QR needs k <= n");
        Self {
            n,
            k,
            q: vec![0.0; n * k],
            beta: vec![0.0; k],
            rows: (n >= rows::MIN_ROWS && k >= rows::MIN_COLUMNS)
                .then(|| rows::RowScratch::new(n, k)),
        }
    }

    /// The row-wise kernel on this frame, if it is large enough for it.
    fn by_rows(&mut self, a: &mut [f64], r_diag: &mut [f64], r_packed: Option<&mut [f64]>) -> bool {
        let Some(s) = self.rows.as_mut() else {
            return false;
        };
        let job = rows::Job {
            n: self.n,
            k: self.k,
            beta: &mut self.beta,
            a,
            r_diag,
            r_packed,
        };
        rows::factor(s, job);
        true
    }

    /// Factors `a = Q R` and overwrites `a` with the thin, orthonormal `Q` (`n × k`);
    /// writes the diagonal of `R` into `r_diag`, made non-negative by flipping the sign of
    /// the matching column of `Q` (so `Q` equals what Gram–Schmidt gives).
    pub fn factor(&mut self, a: &mut [f64], r_diag: &mut [f64]) {
        // The small square frames are factored by the same code with constant bounds,
        // which the compiler unrolls (the arithmetic, and so every bit, is the same); large
        // ones by rows (the same numbers).
        if self.by_rows(a, r_diag, None) {
            return;
        }
        let (q, beta) = (&mut self.q, &mut self.beta);
        match (self.n, self.k) {
            (3, 3) => factor_into(3, 3, q, beta, a, r_diag, None),
            (4, 4) => factor_into(4, 4, q, beta, a, r_diag, None),
            (n, k) => factor_into(n, k, q, beta, a, r_diag, None),
        }
    }

    /// [`Householder::factor`] that also writes the whole upper triangle of `R` (with the
    /// same positive diagonal) into `r_packed`, packed by columns: `R_ij` (`i ≤ j`) at
    /// `j (j + 1) / 2 + i`, `k (k + 1) / 2` numbers.
    pub fn factor_full(&mut self, a: &mut [f64], r_diag: &mut [f64], r_packed: &mut [f64]) {
        if self.by_rows(a, r_diag, Some(&mut *r_packed)) {
            return;
        }
        let (q, beta, r) = (&mut self.q, &mut self.beta, Some(r_packed));
        match (self.n, self.k) {
            (3, 3) => factor_into(3, 3, q, beta, a, r_diag, r),
            (4, 4) => factor_into(4, 4, q, beta, a, r_diag, r),
            (n, k) => factor_into(n, k, q, beta, a, r_diag, r),
        }
    }
}

/// [`Householder::factor`] with the sizes as arguments, `q` and `beta` its scratch.
#[inline(always)]
fn factor_into(
    n: usize,
    k: usize,
    q: &mut [f64],
    beta: &mut [f64],
    a: &mut [f64],
    r_diag: &mut [f64],
    mut r_packed: Option<&mut [f64]>,
) {
    debug_assert_eq!(a.len(), n * k);
    // Factorisation: the reflector of column j is stored in a[j*n + j .. (j+1)*n], its
    // 2/vᵀv in beta[j] (0: no reflector).
    for j in 0..k {
        let (left, right) = a.split_at_mut((j + 1) * n);
        let col = &mut left[j * n + j..];
        let alpha = col[0];
        beta[j] = 0.0;
        if j + 1 == n {
            // The last row of a square matrix: R's corner is the entry itself (the sign is
            // made positive below), with no reflector.
            r_diag[j] = alpha;
            continue;
        }
        let tail: f64 = col[1..].iter().map(|v| v * v).sum();
        let norm = (alpha * alpha + tail).sqrt();
        if norm == 0.0 || !norm.is_finite() {
            r_diag[j] = norm;
            col.fill(0.0);
            continue;
        }
        let sign = if alpha >= 0.0 { 1.0 } else { -1.0 };
        col[0] = alpha + sign * norm;
        let vtv = col[0] * col[0] + tail;
        beta[j] = 2.0 / vtv;
        r_diag[j] = -sign * norm;
        for c in 0..(k - j - 1) {
            let other = &mut right[c * n + j..(c + 1) * n];
            let w: f64 = col.iter().zip(other.iter()).map(|(v, o)| v * o).sum();
            let f = beta[j] * w;
            for (o, v) in other.iter_mut().zip(col.iter()) {
                *o -= f * v;
            }
        }
    }
    // R above its diagonal: column c's rows above c, before Q overwrites them.
    if let Some(rp) = r_packed.as_deref_mut() {
        for c in 0..k {
            let base = c * (c + 1) / 2;
            rp[base..base + c].copy_from_slice(&a[c * n..c * n + c]);
        }
    }
    // Thin Q = H_0 ... H_{k-1} [I; 0], accumulated backwards.
    q.fill(0.0);
    for j in 0..k {
        q[j * n + j] = 1.0;
    }
    for j in (0..k).rev() {
        let v = &a[j * n + j..(j + 1) * n];
        if beta[j] == 0.0 {
            continue;
        }
        for c in j..k {
            let qc = &mut q[c * n + j..(c + 1) * n];
            let w: f64 = v.iter().zip(qc.iter()).map(|(a, b)| a * b).sum();
            let f = beta[j] * w;
            for (q, vv) in qc.iter_mut().zip(v) {
                *q -= f * vv;
            }
        }
    }
    for j in 0..k {
        let qc = &q[j * n..(j + 1) * n];
        let out = &mut a[j * n..(j + 1) * n];
        if make_positive(j, k, r_diag, r_packed.as_deref_mut()) {
            for (o, q) in out.iter_mut().zip(qc) {
                *o = -q;
            }
        } else {
            for (o, q) in out.iter_mut().zip(qc) {
                *o = *q;
            }
        }
    }
}

/// Makes `R_jj` positive, in `r_diag` and the packed `R` (whose row `j` flips with it);
/// returns whether it was negative, so that `Q`'s column `j` must flip.
fn make_positive(j: usize, k: usize, r_diag: &mut [f64], r_packed: Option<&mut [f64]>) -> bool {
    let negative = r_diag[j] < 0.0;
    if let Some(rp) = r_packed {
        rp[j * (j + 1) / 2 + j] = r_diag[j].abs();
        if negative {
            for c in j + 1..k {
                rp[c * (c + 1) / 2 + j] = -rp[c * (c + 1) / 2 + j];
            }
        }
    }
    if negative {
        r_diag[j] = -r_diag[j];
    }
    negative
}

/// `ln |det A|` of a column-major `n × n` matrix by LU with partial pivoting; `a` is
/// destroyed. Returns `-inf` for a singular matrix.
pub fn ln_abs_det(n: usize, a: &mut [f64]) -> f64 {
    let mut acc = 0.0;
    for j in 0..n {
        let mut p = j;
        let mut best = a[j * n + j].abs();
        for i in (j + 1)..n {
            let v = a[j * n + i].abs();
            if v > best {
                best = v;
                p = i;
            }
        }
        if best == 0.0 {
            return f64::NEG_INFINITY;
        }
        if p != j {
            for c in j..n {
                a.swap(c * n + j, c * n + p);
            }
        }
        let piv = a[j * n + j];
        acc += piv.abs().ln();
        for i in (j + 1)..n {
            let l = a[j * n + i] / piv;
            if l != 0.0 {
                for c in (j + 1)..n {
                    a[c * n + i] -= l * a[c * n + j];
                }
            }
        }
    }
    acc
}

/// LU factorisation with partial pivoting of a row-major `n × n` matrix, in place and
/// reused: `factor` once, then `solve` any number of right-hand sides.
#[derive(Debug, Clone, Default)]
pub struct Lu {
    n: usize,
    a: Vec<f64>,
    piv: Vec<usize>,
}

impl Lu {
    /// An empty factorisation (sized on the first `factor`).
    pub fn new() -> Self {
        Self::default()
    }

    /// Factors the row-major `n × n` matrix `m` (copied); `Err(j)` if column `j` has no
    /// non-zero pivot (the matrix is singular to working precision).
    pub fn factor(&mut self, n: usize, m: &[f64]) -> Result<(), usize> {
        if self.n != n || self.a.len() != n * n {
            self.n = n;
            self.a = vec![0.0; n * n];
            self.piv = vec![0; n];
        }
        self.a.copy_from_slice(&m[..n * n]);
        lu_in_place(n, &mut self.a, &mut self.piv)
    }

    /// Solves `M x = b` in place (`b` becomes `x`) with the last factorisation.
    pub fn solve(&self, b: &mut [f64]) {
        let (n, a) = (self.n, &self.a);
        for j in 0..n {
            b.swap(j, self.piv[j]);
        }
        for i in 0..n {
            let row = &a[i * n..i * n + i];
            let s: f64 = row.iter().zip(&b[..i]).map(|(l, x)| l * x).sum();
            b[i] -= s;
        }
        for i in (0..n).rev() {
            let row = &a[i * n..(i + 1) * n];
            let s: f64 = row[i + 1..]
                .iter()
                .zip(&b[i + 1..n])
                .map(|(u, x)| u * x)
                .sum();
            b[i] = (b[i] - s) / row[i];
        }
    }
}

/// LU with partial pivoting of the row-major `n × n` matrix `a` in place (the
/// multipliers below the diagonal, `U` on and above it; `piv[j]` the row swapped with `j`
/// at step `j`); `Err(j)` if column `j` has no non-zero finite pivot.
pub(crate) fn lu_in_place(n: usize, a: &mut [f64], piv: &mut [usize]) -> Result<(), usize> {
    for j in 0..n {
        let mut p = j;
        let mut best = a[j * n + j].abs();
        for i in (j + 1)..n {
            let v = a[i * n + j].abs();
            if v > best {
                best = v;
                p = i;
            }
        }
        if !(best > 0.0 && best.is_finite()) {
            return Err(j);
        }
        piv[j] = p;
        if p != j {
            for c in 0..n {
                a.swap(j * n + c, p * n + c);
            }
        }
        let inv = 1.0 / a[j * n + j];
        let (top, rest) = a[..n * n].split_at_mut((j + 1) * n);
        let pivot_row = &top[j * n..(j + 1) * n];
        for row in rest.chunks_exact_mut(n) {
            let l = row[j] * inv;
            row[j] = l;
            if l != 0.0 {
                for (r, u) in row[j + 1..].iter_mut().zip(&pivot_row[j + 1..]) {
                    *r -= l * u;
                }
            }
        }
    }
    Ok(())
}

/// Solves `M X = B` in place for `k` right-hand sides, `B` row-major `n × k` (row `i`
/// holds the `i`-th component of every vector), with `M` factored by [`lu_in_place`]:
/// each operation is a `k`-long update. Inlined, so a caller that passes constant sizes
/// (a 3 × 3 block) gets the loops unrolled.
#[inline(always)]
pub(crate) fn lu_solve_rows(n: usize, a: &[f64], piv: &[usize], b: &mut [f64], k: usize) {
    for (j, &p) in piv[..n].iter().enumerate() {
        if p != j {
            for c in 0..k {
                b.swap(j * k + c, p * k + c);
            }
        }
    }
    for i in 1..n {
        let (head, tail) = b.split_at_mut(i * k);
        let bi = &mut tail[..k];
        for (j, bj) in head.chunks_exact(k).enumerate() {
            let l = a[i * n + j];
            if l != 0.0 {
                bi.iter_mut().zip(bj).for_each(|(v, w)| *v -= l * w);
            }
        }
    }
    for i in (0..n).rev() {
        let (head, tail) = b[..n * k].split_at_mut((i + 1) * k);
        let bi = &mut head[i * k..];
        for (j, bj) in tail.chunks_exact(k).enumerate() {
            let u = a[i * n + i + 1 + j];
            if u != 0.0 {
                bi.iter_mut().zip(bj).for_each(|(v, w)| *v -= u * w);
            }
        }
        let inv = 1.0 / a[i * n + i];
        bi.iter_mut().for_each(|v| *v *= inv);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    fn pseudo_random(n: usize, seed: u64) -> Vec<f64> {
        crate::reference_systems::white_noise(n, seed)
            .iter()
            .map(|u| 2.0 * u - 1.0)
            .collect()
    }

    #[test]
    fn the_full_r_reconstructs_the_matrix_with_the_same_q_and_diagonal() {
        for &(n, k) in &[(1, 1), (3, 3), (4, 4), (5, 2), (12, 12), (20, 7), (6, 6)] {
            let a0 = pseudo_random(n * k, (n * 17 + k) as u64);
            let (mut a, mut b) = (a0.clone(), a0.clone());
            let (mut d, mut d2, mut rp) = (vec![0.0; k], vec![0.0; k], vec![0.0; k * (k + 1) / 2]);
            Householder::new(n, k).factor(&mut a, &mut d);
            Householder::new(n, k).factor_full(&mut b, &mut d2, &mut rp);
            assert_eq!(a, b, "the same Q");
            assert_eq!(d, d2, "the same diagonal");
            let q = DMatrix::from_column_slice(n, k, &b);
            let r = DMatrix::from_fn(
                k,
                k,
                |i, j| if i <= j { rp[j * (j + 1) / 2 + i] } else { 0.0 },
            );
            let err = (&q * &r - DMatrix::from_column_slice(n, k, &a0))
                .abs()
                .max();
            assert!(err < 1e-13, "n {n} k {k}: |QR - A| = {err}");
            for j in 0..k {
                assert_eq!(rp[j * (j + 1) / 2 + j], d[j]);
            }
        }
    }

    #[test]
    fn the_row_wise_kernel_gives_the_column_codes_bits() {
        // Large frames go by rows; the column-by-column code is the reference, number for
        // number, with a zero column and a repeated one among the cases.
        for &(n, k) in &[(13, 13), (20, 8), (40, 40), (41, 9), (16, 16)] {
            let mut a0 = pseudo_random(n * k, (n * 13 + k) as u64);
            if k > 3 {
                a0[2 * n..3 * n].fill(0.0);
                let (head, tail) = a0.split_at_mut(3 * n);
                tail[..n].copy_from_slice(&head[..n]);
            }
            let (mut a, mut b) = (a0.clone(), a0.clone());
            let p = k * (k + 1) / 2;
            let (mut d, mut d2, mut rp, mut rp2) =
                (vec![0.0; k], vec![0.0; k], vec![0.0; p], vec![0.0; p]);
            let mut h = Householder::new(n, k);
            assert!(h.rows.is_some());
            h.factor_full(&mut a, &mut d, &mut rp);
            let (mut q, mut beta) = (vec![0.0; n * k], vec![0.0; k]);
            factor_into(n, k, &mut q, &mut beta, &mut b, &mut d2, Some(&mut rp2));
            // `==`: equal numbers (an exact zero may differ in sign, nothing else).
            assert_eq!(a, b, "Q, n {n} k {k}");
            assert_eq!(d, d2, "diagonal, n {n} k {k}");
            assert_eq!(rp, rp2, "R, n {n} k {k}");
            let mut a3 = a0.clone();
            h.factor(&mut a3, &mut d2);
            assert_eq!(a3, a, "factor and factor_full, n {n} k {k}");
        }
    }

    #[test]
    fn qr_reconstructs_and_is_orthonormal() {
        for &(n, k) in &[(1, 1), (3, 3), (5, 2), (12, 12), (20, 7)] {
            let a0 = pseudo_random(n * k, (n * 31 + k) as u64);
            let mut a = a0.clone();
            let mut r = vec![0.0; k];
            Householder::new(n, k).factor(&mut a, &mut r);
            let q = DMatrix::from_column_slice(n, k, &a);
            let qtq = q.transpose() * &q;
            assert!((qtq - DMatrix::identity(k, k)).amax() < 1e-13);
            assert!(r.iter().all(|&d| d > 0.0));
            // Oracle: nalgebra's QR, its diagonal made positive.
            let nq = DMatrix::from_column_slice(n, k, &a0).qr();
            let rr = nq.r();
            for j in 0..k {
                assert!((rr[(j, j)].abs() - r[j]).abs() < 1e-12 * r[j].max(1.0));
            }
            // Q^T A is upper triangular with our diagonal.
            let rt = q.transpose() * DMatrix::from_column_slice(n, k, &a0);
            for j in 0..k {
                assert!((rt[(j, j)] - r[j]).abs() < 1e-12);
                for i in (j + 1)..k {
                    assert!(rt[(i, j)].abs() < 1e-12);
                }
            }
        }
    }

    #[test]
    fn qr_matches_gram_schmidt_frame() {
        // With a positive diagonal, Q is exactly the Gram–Schmidt basis.
        let n = 4;
        let a0 = pseudo_random(n * n, 7);
        let mut a = a0.clone();
        let mut r = vec![0.0; n];
        Householder::new(n, n).factor(&mut a, &mut r);
        let mut gs: Vec<Vec<f64>> = Vec::new();
        for j in 0..n {
            let mut v = a0[j * n..(j + 1) * n].to_vec();
            for u in &gs {
                let d: f64 = u.iter().zip(&v).map(|(a, b)| a * b).sum();
                for (vi, ui) in v.iter_mut().zip(u) {
                    *vi -= d * ui;
                }
            }
            let nv = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            assert!((nv - r[j]).abs() < 1e-12);
            v.iter_mut().for_each(|x| *x /= nv);
            for i in 0..n {
                assert!((v[i] - a[j * n + i]).abs() < 1e-12);
            }
            gs.push(v);
        }
    }

    #[test]
    fn ln_det_matches_nalgebra() {
        for n in [1, 2, 3, 6, 12] {
            let a0 = pseudo_random(n * n, n as u64);
            let expect = DMatrix::from_column_slice(n, n, &a0)
                .determinant()
                .abs()
                .ln();
            let mut a = a0.clone();
            assert!((ln_abs_det(n, &mut a) - expect).abs() < 1e-11);
        }
        let mut sing = vec![1.0, 2.0, 2.0, 4.0];
        assert_eq!(ln_abs_det(2, &mut sing), f64::NEG_INFINITY);
    }

    #[test]
    fn tangent_product_matches_nalgebra() {
        for n in [1, 3, 5, 12, 13, 20] {
            let a = pseudo_random(n * n, 1);
            let b = pseudo_random(n * 3, 2);
            let mut out = vec![0.0; n * 3];
            tangent_product(n, &a, &b, &mut out);
            let e = DMatrix::from_row_slice(n, n, &a) * DMatrix::from_column_slice(n, 3, &b);
            for (x, y) in out.iter().zip(e.iter()) {
                assert!((x - y).abs() < 1e-13);
            }
        }
    }

    #[test]
    fn lu_solves_against_the_product() {
        // A fixed non-symmetric matrix that needs pivoting (zero leading entry).
        let n = 5;
        let m: Vec<f64> = (0..n * n)
            .map(|k| {
                let (i, j) = (k / n, k % n);
                if i == 0 && j == 0 {
                    0.0
                } else {
                    ((i * 7 + j * 3) % 11) as f64 - 4.0 + if i == j { 9.0 } else { 0.0 }
                }
            })
            .collect();
        let x: Vec<f64> = (0..n).map(|i| 1.0 - 0.3 * i as f64).collect();
        let mut b: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| m[i * n + j] * x[j]).sum())
            .collect();
        let mut lu = Lu::new();
        lu.factor(n, &m).unwrap();
        lu.solve(&mut b);
        for (u, v) in b.iter().zip(&x) {
            assert!((u - v).abs() < 1e-12, "{u} vs {v}");
        }
        let singular = vec![1.0, 2.0, 2.0, 4.0];
        assert_eq!(lu.factor(2, &singular), Err(1));
    }
}
