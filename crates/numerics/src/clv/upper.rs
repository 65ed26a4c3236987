//! The backward pass's upper-triangular `C` (`K × K`, unit columns), held by rows so that
//! its updates run across columns: `C ← R⁻¹ C` and the columns' dot products. Each entry's
//! sums are formed in the order a column-by-column back substitution forms them.

use crate::engine::gaussians;

/// An upper-triangular `K × K` with unit columns, row-major (zeros below the diagonal).
#[derive(Debug, Clone)]
pub(crate) struct Upper {
    pub k: usize,
    /// Entry `(r, c)` at `r K + c`.
    pub a: Vec<f64>,
    /// Column norms' scratch.
    norms: Vec<f64>,
}

impl Upper {
    /// A seeded random start: Gaussian entries on and above the diagonal, unit columns.
    pub(crate) fn random(k: usize, seed: u64) -> Self {
        let g = gaussians(k * (k + 1) / 2, seed);
        let mut a = vec![0.0; k * k];
        for c in 0..k {
            let col = &g[c * (c + 1) / 2..c * (c + 1) / 2 + c + 1];
            let norm = col.iter().map(|v| v * v).sum::<f64>().sqrt();
            for (r, v) in col.iter().enumerate() {
                a[r * k + c] = v / norm;
            }
        }
        Upper {
            k,
            a,
            norms: vec![0.0; k],
        }
    }

    /// Entry `(r, c)`.
    #[inline]
    pub(crate) fn at(&self, r: usize, c: usize) -> f64 {
        self.a[r * self.k + c]
    }

    /// Column `c`'s rows `0..=c`.
    pub(crate) fn column(&self, c: usize) -> Vec<f64> {
        (0..=c).map(|r| self.at(r, c)).collect()
    }

    /// One backward step, `C ← R⁻¹ C` with unit columns (`R` packed by columns, `R_ij` at
    /// `j (j + 1) / 2 + i`); writes `ln |Φ v_i|` over the interval, `-ln |R⁻¹ c_i|`, into
    /// `growth`.
    pub(crate) fn step_back(&mut self, r: &[f64], growth: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                // SAFETY: the processor has AVX-512F (checked just above).
                return unsafe { self.step_back_avx512(r, growth) };
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the processor has AVX2 (checked just above).
                return unsafe { self.step_back_avx2(r, growth) };
            }
        }
        self.step_back_here(r, growth)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    fn step_back_avx512(&mut self, r: &[f64], growth: &mut [f64]) {
        self.step_back_here(r, growth)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn step_back_avx2(&mut self, r: &[f64], growth: &mut [f64]) {
        self.step_back_here(r, growth)
    }

    #[inline(always)]
    fn step_back_here(&mut self, r: &[f64], growth: &mut [f64]) {
        let k = self.k;
        let a = &mut self.a[..k * k];
        // Rows from the bottom: row l takes R's row l against the rows below, already
        // solved, the nearest last (as back substitution down a column does), then its
        // diagonal.
        for l in (0..k).rev() {
            let (top, below) = a.split_at_mut((l + 1) * k);
            let row = &mut top[l * k..];
            for m in (l + 1..k).rev() {
                let coef = r[m * (m + 1) / 2 + l];
                let xm = &below[(m - l - 1) * k + m..(m - l) * k];
                row[m..]
                    .iter_mut()
                    .zip(xm)
                    .for_each(|(v, x)| *v -= coef * x);
            }
            let d = r[l * (l + 1) / 2 + l];
            row[l..].iter_mut().for_each(|v| *v /= d);
        }
        let norms = &mut self.norms[..k];
        norms.fill(-0.0);
        for l in 0..k {
            let row = &a[l * k + l..(l + 1) * k];
            norms[l..]
                .iter_mut()
                .zip(row)
                .for_each(|(s, v)| *s += v * v);
        }
        norms.iter_mut().for_each(|s| *s = s.sqrt());
        for l in 0..k {
            let row = &mut a[l * k + l..(l + 1) * k];
            row.iter_mut().zip(&norms[l..]).for_each(|(v, s)| *v /= s);
        }
        for (g, s) in growth.iter_mut().zip(norms.iter()) {
            *g = -s.ln();
        }
    }

    /// The columns' dot products `c_a · c_b` for `a < b` into `gram` (row-major `K × K`,
    /// the strict upper triangle written), each summed over rows `0..=a` in order.
    pub(crate) fn gram(&self, gram: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                // SAFETY: the processor has AVX-512F (checked just above).
                return unsafe { self.gram_avx512(gram) };
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the processor has AVX2 (checked just above).
                return unsafe { self.gram_avx2(gram) };
            }
        }
        self.gram_here(gram)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    fn gram_avx512(&self, gram: &mut [f64]) {
        self.gram_here(gram)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn gram_avx2(&self, gram: &mut [f64]) {
        self.gram_here(gram)
    }

    #[inline(always)]
    fn gram_here(&self, gram: &mut [f64]) {
        let k = self.k;
        let a = &self.a[..k * k];
        gram[..k * k].fill(-0.0);
        for l in 0..k {
            let row = &a[l * k..(l + 1) * k];
            for i in l..k {
                let ci = row[i];
                gram[i * k + i + 1..(i + 1) * k]
                    .iter_mut()
                    .zip(&row[i + 1..])
                    .for_each(|(g, v)| *g += ci * v);
            }
        }
    }
}
