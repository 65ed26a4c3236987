//! Accumulation of `ln R_ii` into exponents, batch means, convergence history and the
//! Kaplan–Yorke dimension.

/// Running estimates against time since the start of accumulation.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct History {
    /// Times since the start of accumulation.
    pub t: Vec<f64>,
    /// Running estimate of each exponent at each time (one row per time).
    pub values: Vec<Vec<f64>>,
}

/// Accumulates the logarithmic growth of `k` tangent directions over `intervals`
/// re-orthonormalisation intervals.
pub(crate) struct Accumulator {
    k: usize,
    intervals: u64,
    done: u64,
    elapsed: f64,
    sums: Vec<f64>,
    batches: usize,
    batch_sums: Vec<f64>,
    batch_time: Vec<f64>,
    stride: u64,
    next_log: u64,
    history: History,
    pieces: u64,
}

impl Accumulator {
    pub(crate) fn new(k: usize, intervals: u64, batches: usize, history_points: usize) -> Self {
        let batches = batches.max(1).min(intervals.max(1) as usize);
        let stride = intervals.div_ceil(history_points.max(1) as u64).max(1);
        Self {
            k,
            intervals,
            done: 0,
            elapsed: 0.0,
            sums: vec![0.0; k],
            batches,
            batch_sums: vec![0.0; k * batches],
            batch_time: vec![0.0; batches],
            stride,
            pieces: 1,
            next_log: 1,
            history: History::default(),
        }
    }

    /// Adds one interval of length `dt` with growth logarithms `ln_r`.
    #[inline]
    /// Notes that intervals were cut into `pieces` pieces (the most so far is kept).
    pub(crate) fn cut_into(&mut self, pieces: u64) {
        self.pieces = self.pieces.max(pieces);
    }

    /// The most pieces an interval was cut into.
    pub(crate) fn pieces(&self) -> u64 {
        self.pieces
    }

    pub(crate) fn add(&mut self, dt: f64, ln_r: &[f64]) {
        let b = ((self.done as u128 * self.batches as u128) / self.intervals as u128) as usize;
        let b = b.min(self.batches - 1);
        for (j, &l) in ln_r.iter().enumerate() {
            self.sums[j] += l;
            self.batch_sums[b * self.k + j] += l;
        }
        self.batch_time[b] += dt;
        self.elapsed += dt;
        self.done += 1;
        // Rows at geometrically spaced counts (for log-time plots) and evenly spaced ones.
        let log_row = self.done >= self.next_log;
        if log_row {
            self.next_log = (self.next_log as f64 * 1.1).ceil() as u64;
        }
        if log_row || self.done.is_multiple_of(self.stride) || self.done == self.intervals {
            self.history.t.push(self.elapsed);
            self.history
                .values
                .push(self.sums.iter().map(|s| s / self.elapsed).collect());
        }
    }

    pub(crate) fn intervals_done(&self) -> u64 {
        self.done
    }

    pub(crate) fn elapsed(&self) -> f64 {
        self.elapsed
    }

    /// Exponents in accumulation order, their batch-means standard errors, and the
    /// standard error of their sum (from the batches' sums).
    pub(crate) fn estimates(&self) -> (Vec<f64>, Vec<f64>, f64) {
        let values: Vec<f64> = self.sums.iter().map(|s| s / self.elapsed).collect();
        let used: Vec<usize> = (0..self.batches)
            .filter(|&b| self.batch_time[b] > 0.0)
            .collect();
        // The standard error of a batch mean of `f(batch)`.
        let stderr_of = |f: &dyn Fn(usize) -> f64| {
            let m = used.len();
            if m < 2 {
                return f64::NAN;
            }
            let est: Vec<f64> = used.iter().map(|&b| f(b)).collect();
            let mean = est.iter().sum::<f64>() / m as f64;
            let var = est.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / (m - 1) as f64;
            (var / m as f64).sqrt()
        };
        let stderr = (0..self.k)
            .map(|j| stderr_of(&|b| self.batch_sums[b * self.k + j] / self.batch_time[b]))
            .collect();
        let sum_stderr = stderr_of(&|b| {
            self.batch_sums[b * self.k..(b + 1) * self.k]
                .iter()
                .sum::<f64>()
                / self.batch_time[b]
        });
        (values, stderr, sum_stderr)
    }

    pub(crate) fn into_history(self) -> History {
        self.history
    }
}

/// Kaplan–Yorke dimension `j + (λ_1 + … + λ_j) / |λ_{j+1}|` of exponents sorted
/// descending, `j` the largest index with a non-negative partial sum. `None` when the
/// computed exponents do not reach a negative partial sum and `complete` is false (a
/// partial spectrum does not determine it).
pub fn kaplan_yorke(sorted: &[f64], complete: bool) -> Option<f64> {
    let first = *sorted.first()?;
    if first < 0.0 {
        return Some(0.0);
    }
    let mut cum = 0.0;
    for (j, &l) in sorted.iter().enumerate() {
        if cum + l < 0.0 {
            return Some(j as f64 + cum / l.abs());
        }
        cum += l;
    }
    complete.then_some(sorted.len() as f64)
}

/// Sorts exponents descending, carrying their standard errors along.
pub(crate) fn sort_desc(values: &[f64], stderr: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let mut idx: Vec<usize> = (0..values.len()).collect();
    idx.sort_by(|&a, &b| values[b].total_cmp(&values[a]));
    (
        idx.iter().map(|&i| values[i]).collect(),
        idx.iter().map(|&i| stderr[i]).collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kaplan_yorke_of_known_spectra() {
        // Lorenz: 2 + 0.9056 / 14.5723.
        let d = kaplan_yorke(&[0.9056, 0.0, -14.5723], true).unwrap();
        assert!((d - (2.0 + 0.9056 / 14.5723)).abs() < 1e-12);
        assert_eq!(kaplan_yorke(&[-0.1, -1.0], true), Some(0.0));
        assert_eq!(kaplan_yorke(&[0.5, 0.1], true), Some(2.0));
        assert_eq!(kaplan_yorke(&[0.5, 0.1], false), None);
        // Hénon: 1 + 0.41922 / 1.62319.
        let d = kaplan_yorke(&[0.41922, -1.62319], true).unwrap();
        assert!((d - 1.258267).abs() < 1e-5);
    }

    #[test]
    fn batch_means_of_iid_increments() {
        // Increments with known variance: the standard error must match sigma/sqrt(N).
        let n = 20_000u64;
        let mut acc = Accumulator::new(1, n, 20, 100);
        let mut s = 12345u64;
        for _ in 0..n {
            // Uniform(-1, 1): variance 1/3.
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0;
            acc.add(1.0, &[u]);
        }
        let (v, se, _) = acc.estimates();
        let expect = (1.0f64 / 3.0 / n as f64).sqrt();
        assert!(v[0].abs() < 5.0 * expect);
        assert!(
            (se[0] / expect - 1.0).abs() < 0.5,
            "{} vs {}",
            se[0],
            expect
        );
        let h = acc.into_history();
        assert!(h.t.len() >= 100 && h.t.len() < 200, "{}", h.t.len());
        assert!(h.t.windows(2).all(|w| w[1] > w[0]));
        assert_eq!(*h.t.last().unwrap(), n as f64);
    }

    #[test]
    fn the_sums_standard_error_counts_correlated_exponents_once() {
        // Two exponents: the second is minus the first (the sum is exactly zero in every
        // batch), then the second is independent of the first (variances add).
        let n = 20_000u64;
        let (mut anti, mut indep) = (
            Accumulator::new(2, n, 20, 10),
            Accumulator::new(2, n, 20, 10),
        );
        let mut s = 99u64;
        let mut draw = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        for _ in 0..n {
            let (a, b) = (draw(), draw());
            anti.add(1.0, &[a, -a]);
            indep.add(1.0, &[a, b]);
        }
        let (_, _, zero) = anti.estimates();
        assert!(zero.abs() < 1e-15, "{zero}");
        let (_, se, sum) = indep.estimates();
        let want = se[0].hypot(se[1]);
        assert!((sum / want - 1.0).abs() < 0.5, "{sum} vs {want}");
    }
}
