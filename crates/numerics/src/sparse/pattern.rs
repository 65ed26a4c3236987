//! Which entries of an `n × n` Jacobian can be non-zero, and a state order that makes it
//! banded.

/// The sparsity pattern of an `n × n` matrix: for each row, the columns that may hold a
/// non-zero (compressed sparse rows, sorted, the diagonal always included).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Pattern {
    row_start: Vec<usize>,
    cols: Vec<usize>,
    diag: Vec<usize>,
}

impl Pattern {
    /// From each row's columns (any order, repeats allowed; the diagonal is added). An
    /// error names the first column out of range.
    pub fn from_rows(rows: &[Vec<usize>]) -> Result<Self, String> {
        let n = rows.len();
        let (mut row_start, mut cols, mut diag) = (vec![0], Vec::new(), Vec::with_capacity(n));
        for (i, row) in rows.iter().enumerate() {
            if let Some(&j) = row.iter().find(|&&j| j >= n) {
                return Err(format!(
                    "row {i} of the Jacobian pattern names column {j}, but the system has {n} states"
                ));
            }
            let mut r = row.clone();
            r.push(i);
            r.sort_unstable();
            r.dedup();
            let at = cols.len() + r.binary_search(&i).expect("the diagonal was added");
            diag.push(at);
            cols.extend(r);
            row_start.push(cols.len());
        }
        Ok(Self {
            row_start,
            cols,
            diag,
        })
    }

    /// The full pattern of an `n × n` matrix.
    pub fn dense(n: usize) -> Self {
        let rows: Vec<Vec<usize>> = (0..n).map(|_| (0..n).collect()).collect();
        Self::from_rows(&rows).expect("columns are in range")
    }

    /// Number of rows (and columns).
    pub fn dim(&self) -> usize {
        self.row_start.len() - 1
    }

    /// Number of entries that may be non-zero.
    pub fn nnz(&self) -> usize {
        self.cols.len()
    }

    /// The columns of row `i`, sorted.
    pub fn row(&self, i: usize) -> &[usize] {
        &self.cols[self.row_start[i]..self.row_start[i + 1]]
    }

    /// Storage range of row `i` (indices into a values array on this pattern).
    pub fn row_range(&self, i: usize) -> std::ops::Range<usize> {
        self.row_start[i]..self.row_start[i + 1]
    }

    /// Storage index of the diagonal entry of row `i`.
    pub fn diagonal(&self, i: usize) -> usize {
        self.diag[i]
    }

    /// Whether entry `(i, j)` is in the pattern.
    pub fn contains(&self, i: usize, j: usize) -> bool {
        self.row(i).binary_search(&j).is_ok()
    }

    /// A colouring of the columns such that no two columns of one colour share a row
    /// (greedy, in column order): `(colour of each column, number of colours)`. All columns
    /// of one colour can be seeded in one directional derivative.
    pub fn colour_columns(&self) -> (Vec<usize>, usize) {
        let n = self.dim();
        let mut col_rows: Vec<Vec<usize>> = vec![Vec::new(); n];
        for i in 0..n {
            for &j in self.row(i) {
                col_rows[j].push(i);
            }
        }
        let mut colour = vec![usize::MAX; n];
        let mut used = Vec::new();
        let mut count = 0;
        for j in 0..n {
            used.clear();
            used.resize(count + 1, false);
            for &i in &col_rows[j] {
                for &other in self.row(i) {
                    if colour[other] != usize::MAX {
                        used[colour[other]] = true;
                    }
                }
            }
            let c = used
                .iter()
                .position(|u| !u)
                .expect("one more colour is free");
            colour[j] = c;
            count = count.max(c + 1);
        }
        (colour, count)
    }

    /// `out = J · Q` for `J` given by its `values` on this pattern and `Q`, `out`
    /// column-major `n × k`.
    ///
    /// A row is taken against up to four columns of `Q` at once: their sums
    /// are independent, so they do not wait on each other's additions, and each is formed
    /// in the row's order, exactly as one column at a time would form it.
    pub fn product(&self, values: &[f64], q: &[f64], out: &mut [f64]) {
        let n = self.dim();
        if n == 0 {
            return;
        }
        let k = q.len() / n;
        for c0 in (0..k).step_by(PRODUCT_COLUMNS) {
            let w = (k - c0).min(PRODUCT_COLUMNS);
            // The chunk's columns, padded with the last one (its sums are dropped).
            let cols: [&[f64]; PRODUCT_COLUMNS] =
                std::array::from_fn(|c| &q[(c0 + c.min(w - 1)) * n..][..n]);
            for i in 0..n {
                let r = self.row_range(i);
                let mut acc = [-0.0f64; PRODUCT_COLUMNS];
                for (&j, v) in self.cols[r.clone()].iter().zip(&values[r]) {
                    for (a, col) in acc.iter_mut().zip(&cols) {
                        *a += v * col[j];
                    }
                }
                for (c, a) in acc[..w].iter().enumerate() {
                    out[(c0 + c) * n + i] = *a;
                }
            }
        }
    }
}

impl Pattern {
    /// `out = J · Q` as [`Pattern::product`], to the same bits, for many columns: `Q` is
    /// transposed into `qt` (the `k` values of a state together), each row of `J·Q` formed
    /// as contiguous `axpy`s over its non-zeros (which vectorise), and transposed back
    /// through `ot`; each entry still sums its row's terms in the row's order from `-0`.
    /// `qt` and `ot` are scratch, grown to `n·k` on first use.
    pub fn product_rows(
        &self,
        values: &[f64],
        q: &[f64],
        out: &mut [f64],
        qt: &mut Vec<f64>,
        ot: &mut Vec<f64>,
    ) {
        let n = self.dim();
        if n == 0 {
            return;
        }
        let k = q.len() / n;
        qt.resize(n * k, 0.0);
        ot.resize(n * k, 0.0);
        for (c, col) in q.chunks_exact(n).enumerate() {
            for (j, &v) in col.iter().enumerate() {
                qt[j * k + c] = v;
            }
        }
        for (i, row) in ot.chunks_exact_mut(k).enumerate() {
            row.fill(-0.0);
            let r = self.row_range(i);
            for (&j, &v) in self.cols[r.clone()].iter().zip(&values[r]) {
                for (a, b) in row.iter_mut().zip(&qt[j * k..(j + 1) * k]) {
                    *a += v * b;
                }
            }
        }
        for (c, col) in out.chunks_exact_mut(n).enumerate() {
            for (i, o) in col.iter_mut().enumerate() {
                *o = ot[i * k + c];
            }
        }
    }
}

/// How many columns [`Pattern::product`] carries through a row together.
const PRODUCT_COLUMNS: usize = 4;

/// A Jacobian pattern together with an order of the states (`order[a]` is the state at
/// position `a`) in which the matrix is banded.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Sparsity {
    /// Which entries may be non-zero, in the system's own state order.
    pub pattern: Pattern,
    /// The banding order: a permutation of `0..n`.
    pub order: Vec<usize>,
    /// Second-order states `(p, v)`: `ṗ = x_v` exactly (row `p` of the Jacobian is the
    /// unit vector `e_v` everywhere), so the Newton matrix can be reduced to the other
    /// states ([`ReducedLu`](super::ReducedLu)). Empty: none declared.
    pub second_order: Vec<(usize, usize)>,
}

impl Sparsity {
    /// A pattern with its banding order; an error if `order` is not a permutation of the
    /// pattern's states.
    pub fn new(pattern: Pattern, order: Vec<usize>) -> Result<Self, String> {
        let n = pattern.dim();
        let mut seen = vec![false; n];
        if order.len() != n {
            return Err(format!(
                "the banding order has {} states, the pattern {n}",
                order.len()
            ));
        }
        for &s in &order {
            if s >= n || std::mem::replace(&mut seen[s], true) {
                return Err(format!(
                    "the banding order is not a permutation of 0..{n} (state {s})"
                ));
            }
        }
        Ok(Self {
            pattern,
            order,
            second_order: Vec::new(),
        })
    }

    /// The same sparsity with the second-order states `pairs` (`(p, v)`: `ṗ = x_v`); an
    /// error if a state is out of range, a position is named twice or is itself a
    /// velocity, or the pattern lets `ṗ` depend on anything but `x_v`.
    pub fn with_second_order(mut self, pairs: Vec<(usize, usize)>) -> Result<Self, String> {
        let n = self.pattern.dim();
        let mut is_position = vec![false; n];
        for &(p, v) in &pairs {
            if p >= n || v >= n || p == v {
                return Err(format!(
                    "the second-order pair ({p}, {v}) is not two distinct states of 0..{n}"
                ));
            }
            if std::mem::replace(&mut is_position[p], true) {
                return Err(format!("state {p} is named as a position twice"));
            }
            if let Some(&j) = self.pattern.row(p).iter().find(|&&j| j != p && j != v) {
                return Err(format!(
                    "state {p} is declared ẋ{p} = x{v}, but the pattern lets it depend on x{j}"
                ));
            }
        }
        if let Some(&(p, v)) = pairs.iter().find(|&&(_, v)| is_position[v]) {
            return Err(format!(
                "the velocity x{v} of position x{p} is itself declared a position"
            ));
        }
        self.second_order = pairs;
        Ok(self)
    }

    /// The pattern in the states' own order.
    pub fn natural(pattern: Pattern) -> Self {
        let order = (0..pattern.dim()).collect();
        Self {
            pattern,
            order,
            second_order: Vec::new(),
        }
    }

    /// Lower and upper bandwidths of the matrix in the banding order.
    pub fn bandwidths(&self) -> (usize, usize) {
        let n = self.pattern.dim();
        let mut position = vec![0; n];
        for (a, &s) in self.order.iter().enumerate() {
            position[s] = a;
        }
        let (mut lower, mut upper) = (0, 0);
        for i in 0..n {
            let pi = position[i];
            for &j in self.pattern.row(i) {
                let pj = position[j];
                lower = lower.max(pi.saturating_sub(pj));
                upper = upper.max(pj.saturating_sub(pi));
            }
        }
        (lower, upper)
    }

    /// Whether a band LU (about `n l (l + u)` operations) is worth it over a dense one
    /// (`n³/3`): by at least a factor of four.
    pub fn band_pays(&self) -> bool {
        let n = self.pattern.dim() as f64;
        let (l, u) = self.bandwidths();
        let (l, u) = (l as f64, u as f64);
        4.0 * n * (l.max(1.0)) * (l + u + 1.0) < n * n * n / 3.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn second_order_states_that_cannot_be_are_refused() {
        // 0 → 1, 2 → 3 (ẋ₀ = x₁, ẋ₂ = x₃), row 1 and 3 on everything.
        let rows = vec![vec![1], vec![0, 1, 2, 3], vec![3], vec![0, 1, 2, 3]];
        let s = Sparsity::natural(Pattern::from_rows(&rows).unwrap());
        assert!(s.clone().with_second_order(vec![(0, 1), (2, 3)]).is_ok());
        let refuse = |pairs: Vec<(usize, usize)>, says: &str| {
            let e = s.clone().with_second_order(pairs).unwrap_err();
            assert!(e.contains(says), "{e}");
        };
        refuse(vec![(0, 4)], "not two distinct states");
        refuse(vec![(1, 1)], "not two distinct states");
        refuse(vec![(0, 1), (0, 1)], "named as a position twice");
        refuse(vec![(1, 0)], "depend on x2");
        refuse(vec![(0, 2), (2, 3)], "depend on x1");
        // ẋ₀ = x₁ with x₁ itself a position (row 1 depends on 0 alone in this pattern).
        let chain = vec![vec![1], vec![2], Vec::new()];
        let s = Sparsity::natural(Pattern::from_rows(&chain).unwrap());
        let e = s.with_second_order(vec![(0, 1), (1, 2)]).unwrap_err();
        assert!(e.contains("itself declared a position"), "{e}");
    }

    fn tridiagonal(n: usize) -> Pattern {
        let rows: Vec<Vec<usize>> = (0..n)
            .map(|i| {
                [i.wrapping_sub(1), i + 1]
                    .into_iter()
                    .filter(|&j| j < n)
                    .collect()
            })
            .collect();
        Pattern::from_rows(&rows).unwrap()
    }

    #[test]
    fn rows_are_sorted_with_their_diagonal() {
        let p = Pattern::from_rows(&[vec![2, 1, 2], vec![], vec![0]]).unwrap();
        assert_eq!(p.row(0), &[0, 1, 2]);
        assert_eq!(p.row(1), &[1]);
        assert_eq!(p.row(2), &[0, 2]);
        assert_eq!(p.nnz(), 6);
        assert_eq!(p.diagonal(2), 5);
        assert!(p.contains(2, 0) && !p.contains(1, 0));
        let e = Pattern::from_rows(&[vec![0], vec![5]]).unwrap_err();
        assert!(e.contains("row 1") && e.contains("column 5"), "{e}");
    }

    #[test]
    fn a_colouring_never_puts_two_columns_of_one_row_together() {
        // Tridiagonal: three colours (i mod 3), whatever n.
        let p = tridiagonal(50);
        let (colour, count) = p.colour_columns();
        assert_eq!(count, 3);
        // A pseudo-random pattern: the defining property holds row by row.
        let noise = crate::reference_systems::white_noise(40 * 40, 3);
        let rows: Vec<Vec<usize>> = (0..40)
            .map(|i| (0..40).filter(|&j| noise[i * 40 + j] < 0.1).collect())
            .collect();
        for p in [p, Pattern::from_rows(&rows).unwrap(), Pattern::dense(7)] {
            let (colour, count) = p.colour_columns();
            for i in 0..p.dim() {
                let mut seen: Vec<usize> = p.row(i).iter().map(|&j| colour[j]).collect();
                seen.sort_unstable();
                let len = seen.len();
                seen.dedup();
                assert_eq!(seen.len(), len, "row {i} has two columns of one colour");
                assert!(seen.iter().all(|&c| c < count));
            }
        }
        assert_eq!(colour.len(), 50);
        assert_eq!(Pattern::dense(7).colour_columns().1, 7);
    }

    #[test]
    fn bandwidths_follow_the_order() {
        let p = tridiagonal(6);
        assert_eq!(Sparsity::natural(p.clone()).bandwidths(), (1, 1));
        // Interleaving the two halves puts states 2 and 3 three apart.
        let s = Sparsity::new(p, vec![0, 3, 1, 4, 2, 5]).unwrap();
        assert_eq!(s.bandwidths(), (3, 3));
        let bad = Sparsity::new(tridiagonal(3), vec![0, 0, 1]).unwrap_err();
        assert!(bad.contains("not a permutation"), "{bad}");
        assert!(Sparsity::new(tridiagonal(3), vec![0, 1]).is_err());
        assert!(Sparsity::natural(tridiagonal(200)).band_pays());
        assert!(!Sparsity::natural(Pattern::dense(200)).band_pays());
    }

    #[test]
    fn the_product_is_the_dense_one() {
        let p = Pattern::from_rows(&[vec![1], vec![0, 2], vec![]]).unwrap();
        // Values in storage order: row 0 (0, 1), row 1 (0, 1, 2), row 2 (2).
        let v = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let q = [1.0, 0.5, -1.0, 0.0, 1.0, 2.0];
        let mut out = [0.0; 6];
        p.product(&v, &q, &mut out);
        assert_eq!(out, [2.0, 0.0, -6.0, 2.0, 14.0, 12.0]);
    }

    #[test]
    fn the_product_is_the_dense_one_for_any_number_of_columns() {
        // Widths around the columns carried together: fewer, as many, one more, several.
        let n = 23;
        let noise = crate::reference_systems::white_noise(n * n + n * 9, 5);
        let rows: Vec<Vec<usize>> = (0..n)
            .map(|i| (0..n).filter(|j| noise[i * n + j] < 0.3).collect())
            .collect();
        let p = Pattern::from_rows(&rows).unwrap();
        let values: Vec<f64> = (0..p.nnz()).map(|e| noise[e] - 0.5).collect();
        let mut dense = vec![0.0; n * n];
        for i in 0..n {
            for (e, &j) in p.row_range(i).zip(p.row(i)) {
                dense[i * n + j] = values[e];
            }
        }
        for k in [
            1,
            PRODUCT_COLUMNS,
            PRODUCT_COLUMNS + 1,
            2 * PRODUCT_COLUMNS + 1,
        ] {
            let q: Vec<f64> = noise[n * n..n * n + n * k].to_vec();
            let mut out = vec![f64::NAN; n * k];
            p.product(&values, &q, &mut out);
            for c in 0..k {
                for i in 0..n {
                    let want: f64 = (0..n).map(|j| dense[i * n + j] * q[c * n + j]).sum();
                    let got = out[c * n + i];
                    assert!(
                        (got - want).abs() < 1e-13,
                        "k {k}, ({i}, {c}): {got} vs {want}"
                    );
                }
            }
            // By rows, through the transposes: the same bits.
            let (mut qt, mut ot) = (Vec::new(), Vec::new());
            let mut rows = vec![f64::NAN; n * k];
            p.product_rows(&values, &q, &mut rows, &mut qt, &mut ot);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&rows), bits(&out), "k {k}");
        }
    }
}
