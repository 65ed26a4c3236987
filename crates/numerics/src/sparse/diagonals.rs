//! `J · Q` by diagonals: the rows of a pattern grouped into runs of consecutive rows whose
//! non-zeros lie at the same offsets `j − i` (in the row's order). Over a run, a column of
//! `J·Q` is a sum of shifted products of contiguous slices (the DIA format), which
//! vectorises with neither the gathers of [`Pattern::product`] nor the transposes of
//! [`Pattern::product_rows`]. A banded matrix, or a periodic one such as Lorenz-96's, is a
//! few long runs (its interior) and short ones where the band wraps.

use super::Pattern;
use crate::wide::Wide;
use std::ops::Range;

/// Runs shorter than this on average make the diagonals slower than the other products.
const MIN_MEAN_RUN: usize = 4;

/// Most non-zeros a row may have: a row's terms are summed together in one pass (the
/// code is specialised for each count up to this). Wider bands are left to the other
/// products, which measure faster there (`benches/tangent_product.rs`).
const MAX_OFFSETS: usize = 8;

/// One run: rows `rows`, each with its non-zeros at `i + offsets[t]`, `t` in row order.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Run {
    rows: Range<usize>,
    offsets: Vec<isize>,
    /// Where the run's diagonals start in the diagonal values (`offsets.len()` slices of
    /// `rows.len()` values, one per offset).
    base: usize,
}

/// A pattern's rows as runs of equal offsets, with the values laid out by diagonal.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagonals {
    runs: Vec<Run>,
    /// The Jacobian's values by run, then offset, then row (scratch, `nnz` long).
    by_diagonal: Vec<f64>,
}

impl Diagonals {
    /// The runs of `pattern`, or `None` where they are too short on average to pay
    /// (fewer than four rows per run: a pattern with no band structure) or a row has
    /// more than eight non-zeros.
    pub fn new(pattern: &Pattern) -> Option<Self> {
        let n = pattern.dim();
        let offsets = |i: usize| -> Vec<isize> {
            pattern
                .row(i)
                .iter()
                .map(|&j| j as isize - i as isize)
                .collect()
        };
        let mut runs: Vec<Run> = Vec::new();
        let mut base = 0;
        for i in 0..n {
            let o = offsets(i);
            match runs.last_mut() {
                Some(r) if r.offsets == o => r.rows.end = i + 1,
                _ => {
                    if let Some(r) = runs.last() {
                        base += r.offsets.len() * r.rows.len();
                    }
                    runs.push(Run {
                        rows: i..i + 1,
                        offsets: o,
                        base,
                    });
                }
            }
        }
        let wide = runs.iter().any(|r| r.offsets.len() > MAX_OFFSETS);
        if n == 0 || wide || runs.len() * MIN_MEAN_RUN > n {
            return None;
        }
        Some(Self {
            runs,
            by_diagonal: vec![0.0; pattern.nnz()],
        })
    }

    /// Number of runs.
    pub fn runs(&self) -> usize {
        self.runs.len()
    }

    /// `out = J · Q` as [`Pattern::product`], to the same bits: each entry sums its row's
    /// terms in the row's order, starting from `-0`. `values` are on `pattern` (the one
    /// these diagonals were made from); `Q` and `out` are column-major `n × k`.
    pub fn product(&mut self, pattern: &Pattern, values: &[f64], q: &[f64], out: &mut [f64]) {
        let n = pattern.dim();
        debug_assert_eq!(values.len(), self.by_diagonal.len());
        for run in &self.runs {
            let len = run.rows.len();
            let m = run.offsets.len();
            let first = pattern.row_range(run.rows.start).start;
            let row_values = &values[first..first + m * len];
            let diag = &mut self.by_diagonal[run.base..run.base + m * len];
            for (r, row) in row_values.chunks_exact(m).enumerate() {
                for (t, &v) in row.iter().enumerate() {
                    diag[t * len + r] = v;
                }
            }
        }
        columns(&self.runs, &self.by_diagonal, n, q, out, Wide::detect());
    }
}

/// Every column of `out = J · Q`, run by run, in the code `wide` names.
fn columns(runs: &[Run], by_diagonal: &[f64], n: usize, q: &[f64], out: &mut [f64], wide: Wide) {
    #[cfg(target_arch = "x86_64")]
    if wide == Wide::Avx2 {
        // SAFETY: `Wide::Avx2` is detected only where the processor has AVX2.
        unsafe { columns_avx2(runs, by_diagonal, n, q, out) };
        return;
    }
    let _ = wide;
    columns_body(runs, by_diagonal, n, q, out);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn columns_avx2(runs: &[Run], by_diagonal: &[f64], n: usize, q: &[f64], out: &mut [f64]) {
    columns_body(runs, by_diagonal, n, q, out);
}

#[inline(always)]
fn columns_body(runs: &[Run], by_diagonal: &[f64], n: usize, q: &[f64], out: &mut [f64]) {
    for run in runs {
        let diag = &by_diagonal[run.base..run.base + run.offsets.len() * run.rows.len()];
        let from = |d: isize| (run.rows.start as isize + d) as usize;
        macro_rules! fused {
            ($($m:literal)*) => {
                match run.offsets.len() {
                    $($m => run_columns::<$m>(
                        run.rows.clone(),
                        diag,
                        std::array::from_fn(|t| from(run.offsets[t])),
                        n,
                        q,
                        out,
                    ),)*
                    m => unreachable!("Diagonals::new admits at most {MAX_OFFSETS} offsets, not {m}"),
                }
            };
        }
        fused!(1 2 3 4 5 6 7 8);
    }
}

/// One run's rows of every column: `o[r] = Σ_t diag_t[r] · q[starts[t] + r]`, summed in
/// `t`'s order from `-0`, the `M` terms of a row together (one pass, which vectorises
/// over `r`).
#[inline(always)]
fn run_columns<const M: usize>(
    rows: Range<usize>,
    diag: &[f64],
    starts: [usize; M],
    n: usize,
    q: &[f64],
    out: &mut [f64],
) {
    let len = rows.len();
    let d: [&[f64]; M] = std::array::from_fn(|t| &diag[t * len..][..len]);
    for (qc, oc) in q.chunks_exact(n).zip(out.chunks_exact_mut(n)) {
        let o = &mut oc[rows.clone()];
        let s: [&[f64]; M] = std::array::from_fn(|t| &qc[starts[t]..][..len]);
        for (r, a) in o.iter_mut().enumerate() {
            let mut acc = -0.0;
            for t in 0..M {
                acc += d[t][r] * s[t][r];
            }
            *a = acc;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bits(v: &[f64]) -> Vec<u64> {
        v.iter().map(|x| x.to_bits()).collect()
    }

    /// Lorenz-96's pattern: row `i` reads `i−2, i−1, i, i+1` (periodic).
    fn lorenz96(n: usize) -> Pattern {
        let rows: Vec<Vec<usize>> = (0..n)
            .map(|i| vec![(i + n - 2) % n, (i + n - 1) % n, i, (i + 1) % n])
            .collect();
        Pattern::from_rows(&rows).unwrap()
    }

    #[test]
    fn a_periodic_band_is_its_interior_and_the_wrapped_rows() {
        // Rows 0 and 1 wrap to the end (each its own offsets), row n−1 wraps to the start;
        // the interior is one run.
        let d = Diagonals::new(&lorenz96(40)).unwrap();
        assert_eq!(d.runs(), 4);
        // A pattern without structure is refused.
        let noise = crate::reference_systems::white_noise(30 * 30, 3);
        let rows: Vec<Vec<usize>> = (0..30)
            .map(|i| (0..30).filter(|j| noise[i * 30 + j] < 0.2).collect())
            .collect();
        assert!(Diagonals::new(&Pattern::from_rows(&rows).unwrap()).is_none());
        assert!(Diagonals::new(&Pattern::from_rows(&[]).unwrap()).is_none());
    }

    /// A chain of 3-vectors, each coupled to its neighbours (a lumped-mass cable's shape):
    /// neighbouring rows have different offsets, so there are no runs.
    fn chain(nodes: usize) -> Pattern {
        let n = 3 * nodes;
        let rows: Vec<Vec<usize>> = (0..n)
            .map(|i| {
                let node = i / 3;
                (node.saturating_sub(1) * 3..((node + 2) * 3).min(n)).collect()
            })
            .collect();
        Pattern::from_rows(&rows).unwrap()
    }

    #[test]
    fn patterns_without_long_runs_are_refused() {
        let wide_band: Vec<Vec<usize>> = (0..50)
            .map(|i: usize| (i.saturating_sub(4)..(i + 5).min(50)).collect())
            .collect();
        let wide_band = Pattern::from_rows(&wide_band).unwrap();
        for p in [lorenz96(5), Pattern::dense(8), chain(12), wide_band] {
            assert!(Diagonals::new(&p).is_none(), "{p:?}");
        }
    }

    #[test]
    fn the_product_by_diagonals_has_the_gathers_bits() {
        // Periodic and banded patterns against the row-by-row product, one to nine columns.
        let band = |n: usize, below: usize, above: usize| -> Pattern {
            let rows: Vec<Vec<usize>> = (0..n)
                .map(|i| (i.saturating_sub(below)..(i + above + 1).min(n)).collect())
                .collect();
            Pattern::from_rows(&rows).unwrap()
        };
        let patterns = [
            lorenz96(40),
            lorenz96(16),
            band(37, 3, 1),
            band(100, 1, 1),
            band(60, 4, 3),
            band(9, 0, 0),
        ];
        for (p_at, p) in patterns.iter().enumerate() {
            let n = p.dim();
            let noise = crate::reference_systems::white_noise(p.nnz() + 9 * n, 11 + p_at as u64);
            // Values of every sign and size, a zero and an infinity among them.
            let mut values: Vec<f64> = noise[..p.nnz()].iter().map(|x| (x - 0.5) * 1e3).collect();
            values[0] = 0.0;
            values[p.nnz() / 2] = f64::INFINITY;
            let mut d = Diagonals::new(p).expect("these patterns have bands");
            for k in [1, 4, 9] {
                let q = &noise[p.nnz()..p.nnz() + n * k];
                let mut want = vec![f64::NAN; n * k];
                p.product(&values, q, &mut want);
                let mut got = vec![f64::NAN; n * k];
                d.product(p, &values, q, &mut got);
                assert_eq!(bits(&got), bits(&want), "pattern {p_at}, k {k}");
                // The portable code, where the processor has wide vectors (or again).
                let mut portable = vec![f64::NAN; n * k];
                columns(&d.runs, &d.by_diagonal, n, q, &mut portable, Wide::Portable);
                assert_eq!(bits(&portable), bits(&want), "pattern {p_at}, k {k}");
            }
        }
    }
}
