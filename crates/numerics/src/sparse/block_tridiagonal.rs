//! LU of a block-tridiagonal matrix (block Thomas): diagonal blocks `D_I`, the blocks
//! `L_I` left of them and `U_I` right of them, of any sizes. Eliminating block after
//! block, `D'_I = D_I − L_I D'_{I−1}⁻¹ U_{I−1}`, each `D'_I` factored with partial pivoting
//! inside the block: `Σ s³` operations for blocks of size `s`, where a band LU of the
//! same matrix pays `n l (l + u)` with the widest coupling setting the band everywhere.
//! There is no pivoting across blocks, so the matrix should be block diagonally dominant
//! or close to symmetric positive definite (`I − cJ` of a damped mechanical chain is); a
//! block that turns singular is reported, never divided by.

use crate::linalg::{lu_in_place, lu_solve_rows};

/// Storage, factorisation and solves of one block-tridiagonal matrix (sized at
/// construction; `factor` and `solve_rows` allocate nothing).
#[derive(Debug, Clone)]
pub struct BlockTridiagonal {
    /// First row of each block, and the dimension last (`blocks + 1` entries).
    start: Vec<usize>,
    /// Offsets of each block's `D`, `L` (0 for the first) and `U` (0 for the last).
    diag_at: Vec<usize>,
    low_at: Vec<usize>,
    up_at: Vec<usize>,
    diag: Vec<f64>,
    low: Vec<f64>,
    /// `U_I`, and after `factor`, `D'_I⁻¹ U_I`.
    up: Vec<f64>,

    /// Pivots of each row, local to its block.
    piv: Vec<usize>,
}

impl BlockTridiagonal {
    /// A zero matrix with diagonal blocks of `sizes` (each at least 1).
    pub fn new(sizes: &[usize]) -> Self {
        let nb = sizes.len();
        let mut start = vec![0; nb + 1];
        let (mut diag_at, mut low_at, mut up_at) = (vec![0; nb], vec![0; nb], vec![0; nb]);
        let (mut nd, mut nl, mut nu) = (0, 0, 0);
        for (i, &s) in sizes.iter().enumerate() {
            start[i + 1] = start[i] + s;
            diag_at[i] = nd;
            nd += s * s;
            if i > 0 {
                low_at[i] = nl;
                nl += s * sizes[i - 1];
            }
            if i + 1 < nb {
                up_at[i] = nu;
                nu += s * sizes[i + 1];
            }
        }
        Self {
            piv: vec![0; start[nb]],
            start,
            diag_at,
            low_at,
            up_at,
            diag: vec![0.0; nd],

            low: vec![0.0; nl],
            up: vec![0.0; nu],
        }
    }

    /// Number of rows (and columns).
    pub fn dim(&self) -> usize {
        *self.start.last().unwrap_or(&0)
    }

    /// Number of diagonal blocks.
    pub fn blocks(&self) -> usize {
        self.start.len() - 1
    }

    /// Size of block `i`.
    pub fn size(&self, i: usize) -> usize {
        self.start[i + 1] - self.start[i]
    }

    /// The block holding row `a`.
    fn block_of(&self, a: usize) -> usize {
        self.start.partition_point(|&s| s <= a) - 1
    }

    /// Multiply–add operations of one factorisation (the cost model against a band LU).
    pub fn factor_cost(&self) -> usize {
        (0..self.blocks())
            .map(|i| {
                let s = self.size(i);
                let next = if i + 1 < self.blocks() {
                    self.size(i + 1)
                } else {
                    0
                };
                let prev = if i > 0 { self.size(i - 1) } else { 0 };
                s * s * s / 3 + s * s * next + s * prev * s
            })
            .sum()
    }

    /// Where entry `(a, b)` lives, or `None` if it lies outside the three block diagonals.
    pub fn entry(&self, a: usize, b: usize) -> Option<Entry> {
        let (i, j) = (self.block_of(a), self.block_of(b));
        let (r, c) = (a - self.start[i], b - self.start[j]);
        if i == j {
            Some(Entry::Diag(self.diag_at[i] + r * self.size(i) + c))
        } else if j + 1 == i {
            Some(Entry::Low(self.low_at[i] + r * self.size(j) + c))
        } else if i + 1 == j {
            Some(Entry::Up(self.up_at[i] + r * self.size(j) + c))
        } else {
            None
        }
    }

    /// Sets every entry to zero (before filling and factoring again).
    pub fn clear(&mut self) {
        self.diag.fill(0.0);
        self.low.fill(0.0);
        self.up.fill(0.0);
    }

    /// Adds `v` to the entry at `e` (before `factor`).
    #[inline(always)]
    pub fn add(&mut self, e: Entry, v: f64) {
        match e {
            Entry::Diag(k) => self.diag[k] += v,
            Entry::Low(k) => self.low[k] += v,
            Entry::Up(k) => self.up[k] += v,
        }
    }

    /// Factors the matrix in place; `Err(a)` if the pivot of row `a` is zero or not
    /// finite (the matrix, or a Schur complement of its leading blocks, is singular).
    pub fn factor(&mut self) -> Result<(), usize> {
        let nb = self.blocks();
        for i in 0..nb {
            let s = self.size(i);
            let next = if i + 1 < nb { self.size(i + 1) } else { 0 };
            let at = self.diag_at[i];
            let d = &mut self.diag[at..at + s * s];
            if i > 0 {
                // D_I −= L_I W_{I−1}, W_{I−1} = D'_{I−1}⁻¹ U_{I−1} (p × s).
                let p = self.start[i] - self.start[i - 1];
                let l = &self.low[self.low_at[i]..self.low_at[i] + s * p];
                let w = &self.up[self.up_at[i - 1]..self.up_at[i - 1] + p * s];
                if (s, p) == (3, 3) {
                    sub_product(l, 3, w, d, 3);
                } else {
                    sub_product(l, p, w, d, s);
                }
            }
            let (r0, r1) = (self.start[i], self.start[i + 1]);
            let piv = &mut self.piv[r0..r1];
            lu_in_place(s, d, piv).map_err(|j| r0 + j)?;
            if i + 1 < nb {
                let u = &mut self.up[self.up_at[i]..self.up_at[i] + s * next];
                if (s, next) == (3, 3) {
                    lu_solve_rows(3, d, piv, u, 3);
                } else {
                    lu_solve_rows(s, d, piv, u, next);
                }
            }
        }
        Ok(())
    }

    /// Solves for `k` right-hand sides in place after `factor`, `x` row-major `dim × k`
    /// (row `a` holds the `a`-th component of every vector).
    pub fn solve_rows(&self, x: &mut [f64], k: usize) {
        if k == 1 {
            self.solve_body(x, 1);
        } else {
            self.solve_body(x, k);
        }
    }

    /// [`BlockTridiagonal::solve_rows`]' body, inlined with the sizes the caller knows
    /// (one vector; 3 × 3 blocks, a cable node's, unrolled).
    #[inline(always)]
    fn solve_body(&self, x: &mut [f64], k: usize) {
        let nb = self.blocks();
        for i in 0..nb {
            let (r0, r1, s) = (self.start[i], self.start[i + 1], self.size(i));
            let (head, tail) = x.split_at_mut(r0 * k);
            let xi = &mut tail[..s * k];
            let d = &self.diag[self.diag_at[i]..self.diag_at[i] + s * s];
            let piv = &self.piv[r0..r1];
            let p = if i > 0 { r0 - self.start[i - 1] } else { 0 };
            let l = &self.low[self.low_at[i]..self.low_at[i] + s * p];
            let prev = &head[(r0 - p) * k..];
            if (s, p) == (3, 3) {
                sub_product(l, 3, prev, xi, k);
                lu_solve_rows(3, d, piv, xi, k);
            } else {
                sub_product(l, p, prev, xi, k);
                lu_solve_rows(s, d, piv, xi, k);
            }
        }
        for i in (0..nb.saturating_sub(1)).rev() {
            let (r0, r1, s) = (self.start[i], self.start[i + 1], self.size(i));
            let next = self.size(i + 1);
            let (head, tail) = x.split_at_mut(r1 * k);
            let w = &self.up[self.up_at[i]..self.up_at[i] + s * next];
            if (s, next) == (3, 3) {
                sub_product(w, 3, &tail[..3 * k], &mut head[r0 * k..], k);
            } else {
                sub_product(w, next, &tail[..next * k], &mut head[r0 * k..], k);
            }
        }
    }
}

/// `y −= A x` for `A` row-major with `p` columns and `x`, `y` row-major with `k` columns.
#[inline(always)]
fn sub_product(a: &[f64], p: usize, x: &[f64], y: &mut [f64], k: usize) {
    if p == 0 {
        return;
    }
    for (yr, ar) in y.chunks_exact_mut(k).zip(a.chunks_exact(p)) {
        for (&aq, xq) in ar.iter().zip(x.chunks_exact(k)) {
            yr.iter_mut().zip(xq).for_each(|(v, w)| *v -= aq * w);
        }
    }
}

/// Where an entry of a [`BlockTridiagonal`] is stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Entry {
    /// In a diagonal block, at this index of their storage.
    Diag(usize),
    /// In a block left of the diagonal.
    Low(usize),
    /// In a block right of the diagonal.
    Up(usize),
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::Lu;
    use crate::reference_systems::white_noise;

    /// A random matrix on the blocks of `sizes`, diagonally dominant by `dominance`.
    fn random(sizes: &[usize], dominance: f64, seed: u64) -> (BlockTridiagonal, Vec<f64>) {
        let mut m = BlockTridiagonal::new(sizes);
        let n = m.dim();
        let noise = white_noise(n * n, seed);
        let mut dense = vec![0.0; n * n];
        for a in 0..n {
            for b in 0..n {
                if let Some(e) = m.entry(a, b) {
                    let v = noise[a * n + b] - 0.5 + if a == b { dominance } else { 0.0 };
                    m.add(e, v);
                    dense[a * n + b] = v;
                }
            }
        }
        (m, dense)
    }

    #[test]
    fn solves_like_a_dense_lu_for_blocks_of_any_size() {
        // Weak dominance, so the pivoting inside the blocks is exercised.
        for (sizes, seed) in [
            (vec![3usize; 8], 1u64),
            (vec![1, 5, 3, 3, 9, 7], 2),
            (vec![4], 3),
            (vec![2, 1, 1, 6], 4),
        ] {
            let (mut m, dense) = random(&sizes, 1.5, seed);
            let n = m.dim();
            m.factor().unwrap();
            let mut lu = Lu::new();
            lu.factor(n, &dense).unwrap();
            let k = 5;
            let b = white_noise(n * k, seed + 10);
            let mut rows = vec![0.0; n * k];
            for a in 0..n {
                for c in 0..k {
                    rows[a * k + c] = b[c * n + a];
                }
            }
            m.solve_rows(&mut rows, k);
            for c in 0..k {
                let mut want = b[c * n..(c + 1) * n].to_vec();
                lu.solve(&mut want);
                for a in 0..n {
                    let got = rows[a * k + c];
                    assert!(
                        (got - want[a]).abs() < 1e-10,
                        "{sizes:?} {a} {got} {}",
                        want[a]
                    );
                }
            }
        }
    }

    #[test]
    fn entries_outside_the_three_diagonals_have_no_place() {
        let m = BlockTridiagonal::new(&[2, 3, 1]);
        assert_eq!(m.entry(0, 5), None);
        assert!(matches!(m.entry(0, 4), Some(Entry::Up(_))));
        assert_eq!(m.entry(5, 0), None);
        assert!(matches!(m.entry(5, 2), Some(Entry::Low(_))));
        assert!(matches!(m.entry(1, 2), Some(Entry::Up(_))));
        assert!(matches!(m.entry(3, 4), Some(Entry::Diag(_))));
    }

    #[test]
    fn a_singular_block_is_reported_at_its_row() {
        // The second block's Schur complement is exactly zero in its second row.
        let mut m = BlockTridiagonal::new(&[1, 2]);
        for (a, b, v) in [
            (0, 0, 1.0),
            (1, 1, 1.0),
            (2, 2, 2.0),
            (2, 0, 1.0),
            (0, 2, 2.0),
        ] {
            let e = m.entry(a, b).unwrap();
            m.add(e, v);
        }
        assert_eq!(m.factor(), Err(2));
    }
}
