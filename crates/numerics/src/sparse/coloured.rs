//! A sparse Jacobian by coloured forward-mode passes: the columns of one colour share no
//! row, so one dual direction seeded on all of them gives each of their entries apart;
//! [`LANES`] colours per pass, `⌈colours / LANES⌉` passes in all instead of `⌈n / LANES⌉`.

use super::Pattern;
use crate::error::RhsError;
use crate::jacobian::{LANES, Lane};

/// Reusable scratch for the Jacobian on one [`Pattern`] (allocated once).
#[derive(Debug, Clone)]
pub struct ColouredJacobian {
    /// Storage index of each row's diagonal entry (for the trace).
    diag: Vec<usize>,
    /// Inputs of each pass, seeded once (each evaluation writes only the real parts).
    passes: Vec<Vec<Lane>>,
    /// For each pass, the entries it yields: (storage index, row, lane).
    yields: Vec<Vec<(usize, usize, usize)>>,
    fd: Vec<Lane>,
}

impl ColouredJacobian {
    /// Scratch for Jacobians with the non-zeros of `pattern`.
    pub fn new(pattern: &Pattern) -> Self {
        let n = pattern.dim();
        let (colour, colours) = pattern.colour_columns();
        let npass = colours.div_ceil(LANES).max(1);
        let passes = (0..npass)
            .map(|p| {
                colour
                    .iter()
                    .map(|&c| {
                        let mut e = [0.0; LANES];
                        if c / LANES == p {
                            e[c % LANES] = 1.0;
                        }
                        Lane::new(0.0, e)
                    })
                    .collect()
            })
            .collect();
        let mut yields = vec![Vec::new(); npass];
        for i in 0..n {
            for (k, &j) in pattern.row_range(i).zip(pattern.row(i)) {
                yields[colour[j] / LANES].push((k, i, colour[j] % LANES));
            }
        }
        Self {
            diag: (0..n).map(|i| pattern.diagonal(i)).collect(),
            passes,
            yields,
            fd: vec![Lane::from(0.0); n],
        }
    }

    /// Number of dual passes per Jacobian.
    pub fn passes(&self) -> usize {
        self.passes.len()
    }

    /// Evaluates `value = F(x)` and the Jacobian's `values` on the pattern (storage order)
    /// with `func` (`F` in dual numbers); returns the Jacobian's trace, or `func`'s error.
    /// Exact if every non-zero of `∂F/∂x` lies in the pattern.
    pub fn eval(
        &mut self,
        mut func: impl FnMut(&[Lane], &mut [Lane]) -> Result<(), RhsError>,
        x: &[f64],
        value: &mut [f64],
        values: &mut [f64],
    ) -> Result<f64, RhsError> {
        for (p, xd) in self.passes.iter_mut().enumerate() {
            for (l, &xj) in xd.iter_mut().zip(x) {
                l.re = xj;
            }
            func(xd, &mut self.fd)?;
            for &(k, i, lane) in &self.yields[p] {
                values[k] = self.fd[i].du[lane];
            }
            if p == 0 {
                for (v, fd) in value.iter_mut().zip(&self.fd) {
                    *v = fd.re;
                }
            }
        }
        Ok(self.diag.iter().map(|&k| values[k]).sum())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::jacobian::jacobian;
    use crate::reference_systems::Lorenz96;
    use crate::system::Flow;

    #[test]
    fn equals_the_dense_jacobian_on_lorenz_96() {
        // dx_i/dt = (x_{i+1} − x_{i−2}) x_{i−1} − x_i + F, cyclic: four columns per row.
        let sys = Lorenz96 {
            n: 23,
            forcing: 8.0,
        };
        let n = sys.n;
        let rows: Vec<Vec<usize>> = (0..n)
            .map(|i| vec![(i + 1) % n, (i + n - 1) % n, (i + n - 2) % n])
            .collect();
        let pattern = Pattern::from_rows(&rows).unwrap();
        let mut cj = ColouredJacobian::new(&pattern);
        assert!(cj.passes() < n.div_ceil(LANES), "{} passes", cj.passes());
        let x: Vec<f64> = (0..n).map(|i| (i as f64 * 1.3).sin() * 3.0).collect();
        let (mut value, mut values) = (vec![0.0; n], vec![0.0; pattern.nnz()]);
        let trace = cj
            .eval(|xd, fd| sys.rhs(0.0, xd, fd), &x, &mut value, &mut values)
            .unwrap();
        let dense = jacobian(&sys, 0.0, &x).unwrap();
        for i in 0..n {
            for j in 0..n {
                let got = if pattern.contains(i, j) {
                    values[pattern.row_range(i)][pattern.row(i).binary_search(&j).unwrap()]
                } else {
                    0.0
                };
                assert_eq!(got, dense[i * n + j], "({i}, {j})");
            }
        }
        assert_eq!(trace, -(n as f64));
        let mut f = vec![0.0; n];
        sys.rhs(0.0, &x, &mut f).unwrap();
        assert_eq!(value, f);
    }
}
