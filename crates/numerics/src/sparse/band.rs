//! LU with partial pivoting of a banded matrix (the LAPACK `gbtrf` scheme, row-major):
//! `n l (l + u)` operations instead of `n³/3`, for the Newton matrix `I − c J` of a
//! system whose [`Sparsity`] orders its states along a chain.

use super::{Pattern, Sparsity};

/// The band factorisation of `I − c J` in a [`Sparsity`]'s order, reused: `factor_shifted`
/// once, then `solve` any number of right-hand sides (given and returned in the system's
/// own state order). Scratch is sized at construction.
#[derive(Debug, Clone)]
pub struct BandLu {
    n: usize,
    lower: usize,
    upper: usize,
    /// Row width: `l` multipliers, the diagonal, `u` entries and `l` of pivoting fill.
    width: usize,
    band: Vec<f64>,
    /// The multipliers of column `j` (rows `j + 1 … j + l`), contiguous: `l` per column.
    mult: Vec<f64>,
    piv: Vec<usize>,
    order: Vec<usize>,
    position: Vec<usize>,
    x: Vec<f64>,
}

impl BandLu {
    /// Scratch for the matrices of `sparsity` (its bandwidths in its order).
    pub fn new(sparsity: &Sparsity) -> Self {
        let n = sparsity.pattern.dim();
        let (lower, upper) = sparsity.bandwidths();
        let width = 2 * lower + upper + 1;
        let mut position = vec![0; n];
        for (a, &s) in sparsity.order.iter().enumerate() {
            position[s] = a;
        }
        Self {
            n,
            lower,
            upper,
            width,
            band: vec![0.0; n * width],
            mult: vec![0.0; n * lower],
            piv: vec![0; n],
            order: sparsity.order.clone(),
            position,
            x: vec![0.0; n],
        }
    }

    /// Lower and upper bandwidths (in the banding order).
    pub fn bandwidths(&self) -> (usize, usize) {
        (self.lower, self.upper)
    }

    /// Index of entry `(i, c)` (banding positions) in the row-major band.
    #[inline(always)]
    fn at(&self, i: usize, c: usize) -> usize {
        i * self.width + c + self.lower - i
    }

    /// Factors `I − c J`, `J` given by its `values` on `pattern` (the one of the
    /// [`Sparsity`] this was made for); `Err(a)` if the pivot at banding position `a` is
    /// zero or not finite (singular to working precision).
    pub fn factor_shifted(
        &mut self,
        pattern: &Pattern,
        values: &[f64],
        c: f64,
    ) -> Result<(), usize> {
        let n = self.n;
        self.band.fill(0.0);
        for a in 0..n {
            let k = self.at(a, a);
            self.band[k] = 1.0;
        }
        for i in 0..n {
            let pi = self.position[i];
            for (&j, v) in pattern.row(i).iter().zip(&values[pattern.row_range(i)]) {
                let k = self.at(pi, self.position[j]);
                self.band[k] -= c * v;
            }
        }
        self.factor()
    }

    fn factor(&mut self) -> Result<(), usize> {
        let (n, l, u, w) = (self.n, self.lower, self.upper, self.width);
        for j in 0..n {
            let last = (j + l).min(n - 1);
            let mut p = j;
            let mut best = self.band[self.at(j, j)].abs();
            for i in j + 1..=last {
                let v = self.band[self.at(i, j)].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            if !(best > 0.0 && best.is_finite()) {
                return Err(j);
            }
            self.piv[j] = p;
            let cmax = (j + l + u).min(n - 1);
            if p != j {
                for c in j..=cmax {
                    let (a, b) = (self.at(j, c), self.at(p, c));
                    self.band.swap(a, b);
                }
            }
            let inv = 1.0 / self.band[self.at(j, j)];
            let (pj0, pj1) = (self.at(j, j + 1), self.at(j, cmax) + 1);
            let (top, rest) = self.band.split_at_mut((j + 1) * w);
            let pivot_row = &top[pj0..pj1];
            let mult = &mut self.mult[j * l..(j + 1) * l];
            for i in j + 1..=last {
                let base = (i - j - 1) * w;
                let m_at = base + j + l - i;
                let m = rest[m_at] * inv;
                mult[i - j - 1] = m;
                if m != 0.0 {
                    let row = &mut rest[m_at + 1..m_at + 1 + pivot_row.len()];
                    for (r, p) in row.iter_mut().zip(pivot_row) {
                        *r -= m * p;
                    }
                }
            }
        }
        Ok(())
    }

    /// Solves `(I − c J) x = b` in place (`b` becomes `x`), in the system's state order.
    pub fn solve(&mut self, b: &mut [f64]) {
        let (n, l, u) = (self.n, self.lower, self.upper);
        let mut x = std::mem::take(&mut self.x);
        x.resize(n, 0.0);
        for (xa, &s) in x.iter_mut().zip(&self.order) {
            *xa = b[s];
        }
        for j in 0..n {
            x.swap(j, self.piv[j]);
            let xj = x[j];
            if xj != 0.0 {
                let last = (j + l).min(n - 1);
                let mult = &self.mult[j * l..j * l + (last - j)];
                for (v, m) in x[j + 1..=last].iter_mut().zip(mult) {
                    *v -= m * xj;
                }
            }
        }
        for i in (0..n).rev() {
            let cmax = (i + l + u).min(n - 1);
            let d = self.at(i, i);
            let row = &self.band[d + 1..d + 1 + (cmax - i)];
            let s = dot(row, &x[i + 1..=cmax]);
            x[i] = (x[i] - s) / self.band[d];
        }
        for (xa, &s) in x.iter().zip(&self.order) {
            b[s] = *xa;
        }
        self.x = x;
    }

    /// Solves for `k` right-hand sides at once, `b` column-major `n × k` (each column a
    /// vector in the system's state order), in place: the vectors move together, so each
    /// operation of the elimination is a `k`-long update.
    pub fn solve_many(&mut self, b: &mut [f64], k: usize) {
        let (n, l, u) = (self.n, self.lower, self.upper);
        if k <= 1 || n == 0 {
            if k == 1 {
                self.solve(b);
            }
            return;
        }
        let mut x = std::mem::take(&mut self.x);
        x.clear();
        x.resize(n * k, 0.0);
        for (a, &s) in self.order.iter().enumerate() {
            for c in 0..k {
                x[a * k + c] = b[c * n + s];
            }
        }
        for j in 0..n {
            let p = self.piv[j];
            if p != j {
                for c in 0..k {
                    x.swap(j * k + c, p * k + c);
                }
            }
            let last = (j + l).min(n - 1);
            let (head, tail) = x.split_at_mut((j + 1) * k);
            let xj = &head[j * k..];
            let mult = &self.mult[j * l..j * l + (last - j)];
            for (m, xi) in mult.iter().zip(tail.chunks_exact_mut(k)) {
                if *m != 0.0 {
                    for (v, w) in xi.iter_mut().zip(xj) {
                        *v -= m * w;
                    }
                }
            }
        }
        for i in (0..n).rev() {
            let cmax = (i + l + u).min(n - 1);
            let d = self.at(i, i);
            let row = &self.band[d + 1..d + 1 + (cmax - i)];
            let inv = 1.0 / self.band[d];
            let (head, tail) = x.split_at_mut((i + 1) * k);
            let xi = &mut head[i * k..];
            for (a, xc) in row.iter().zip(tail.chunks_exact(k)) {
                for (v, w) in xi.iter_mut().zip(xc) {
                    *v -= a * w;
                }
            }
            for v in xi.iter_mut() {
                *v *= inv;
            }
        }
        for (a, &s) in self.order.iter().enumerate() {
            for c in 0..k {
                b[c * n + s] = x[a * k + c];
            }
        }
        self.x = x;
    }
}

/// `a · b` (equal lengths) in four interleaved partial sums: independent additions, so
/// the back substitution is not bound by the latency of one long chain.
#[inline(always)]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let (ac, ar) = a.as_chunks::<4>();
    let (bc, br) = b.as_chunks::<4>();
    let mut acc = [0.0; 4];
    for (x, y) in ac.iter().zip(bc) {
        for i in 0..4 {
            acc[i] += x[i] * y[i];
        }
    }
    let mut s = (acc[0] + acc[1]) + (acc[2] + acc[3]);
    for (x, y) in ar.iter().zip(br) {
        s += x * y;
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    /// A random `n × n` matrix with bandwidths `(l, u)` in the order `order`, as a pattern
    /// and values (row by row), plus the dense `I − c J`.
    fn banded(
        n: usize,
        l: usize,
        u: usize,
        order: &[usize],
        seed: u64,
    ) -> (Sparsity, Vec<f64>, DMatrix<f64>) {
        let noise = crate::reference_systems::white_noise(n * n, seed);
        let mut rows = vec![Vec::new(); n];
        for a in 0..n {
            for b in a.saturating_sub(l)..(a + u + 1).min(n) {
                rows[order[a]].push(order[b]);
            }
        }
        let pattern = Pattern::from_rows(&rows).unwrap();
        let mut values = vec![0.0; pattern.nnz()];
        let c = 0.7;
        let mut m = DMatrix::identity(n, n);
        for i in 0..n {
            for (k, &j) in pattern.row_range(i).zip(pattern.row(i)) {
                // Large entries, so the pivots are not on the diagonal.
                values[k] = 20.0 * (noise[i * n + j] - 0.5);
                m[(i, j)] -= c * values[k];
            }
        }
        (Sparsity::new(pattern, order.to_vec()).unwrap(), values, m)
    }

    #[test]
    fn solves_like_a_dense_lu_in_any_order() {
        for &(n, l, u) in &[
            (1, 0, 0),
            (5, 1, 1),
            (30, 3, 2),
            (40, 11, 8),
            (12, 0, 4),
            (9, 8, 8),
        ] {
            // The banding order: the reverse, with neighbours swapped.
            let mut order: Vec<usize> = (0..n).rev().collect();
            for pair in order.chunks_exact_mut(2) {
                pair.swap(0, 1);
            }
            let (s, values, m) = banded(n, l, u, &order, (n * 100 + l) as u64);
            let mut lu = BandLu::new(&s);
            assert_eq!(lu.bandwidths(), (l, u));
            lu.factor_shifted(&s.pattern, &values, 0.7).unwrap();
            let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin() + 0.1).collect();
            let mut x = b.clone();
            lu.solve(&mut x);
            let want = m.clone().lu().solve(&DVector::from_vec(b.clone())).unwrap();
            let scale = want.amax().max(1.0);
            for (got, v) in x.iter().zip(want.iter()) {
                assert!(
                    (got - v).abs() < 1e-10 * scale,
                    "n {n} l {l} u {u}: {got} vs {v}"
                );
            }
            // Several right-hand sides at once give the same vectors.
            let rhs: Vec<f64> = (0..3 * n).map(|i| (i as f64 * 0.37).sin() + 0.1).collect();
            let mut many = rhs.clone();
            lu.solve_many(&mut many, 3);
            for c in 0..3 {
                let mut one = rhs[c * n..(c + 1) * n].to_vec();
                lu.solve(&mut one);
                for (p, q) in many[c * n..(c + 1) * n].iter().zip(&one) {
                    assert!((p - q).abs() < 1e-12 * scale, "{p} vs {q}");
                }
            }
            // And the residual of the original system.
            let r = &m * DVector::from_vec(x) - DVector::from_vec(b);
            assert!(r.amax() < 1e-10 * scale, "residual {}", r.amax());
        }
    }

    #[test]
    fn a_singular_matrix_names_its_column() {
        // I − J = [[1, 1], [1, 1]]: the second pivot vanishes.
        let p = Pattern::from_rows(&[vec![1], vec![0]]).unwrap();
        let s = Sparsity::natural(p);
        let mut lu = BandLu::new(&s);
        // Values in storage order: (0,0) (0,1) (1,0) (1,1).
        assert_eq!(
            lu.factor_shifted(&s.pattern, &[0.0, -1.0, -1.0, 0.0], 1.0),
            Err(1)
        );
        assert_eq!(
            lu.factor_shifted(&s.pattern, &[1.0, 0.0, 0.0, 0.0], 1.0),
            Err(0)
        );
        assert!(
            lu.factor_shifted(&s.pattern, &[0.5, 0.0, 0.0, 0.0], 1.0)
                .is_ok()
        );
    }
}
