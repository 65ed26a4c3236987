//! Exact Jacobians by forward-mode automatic differentiation (dual numbers).
//!
//! One pass of the right-hand side in [`Dual64`] per input direction gives one column of
//! the Jacobian; the real parts give the value itself, so no separate `f64` pass is needed.

use crate::scalar::Dual64;
use crate::system::VectorFunction;

/// Reusable scratch for Jacobians of an `n`-dimensional function (allocated once).
#[derive(Debug, Clone)]
pub struct JacobianWorkspace {
    xd: Vec<Dual64>,
    fd: Vec<Dual64>,
}

impl JacobianWorkspace {
    /// Scratch for dimension `n`.
    pub fn new(n: usize) -> Self {
        Self {
            xd: vec![Dual64::from(0.0); n],
            fd: vec![Dual64::from(0.0); n],
        }
    }

    /// Evaluates `value = F(s, x)` and the Jacobian `jac = dF/dx` (column-major `n × n`,
    /// `jac[j * n + i] = dF_i/dx_j`). Returns the trace of the Jacobian.
    pub fn eval<F: VectorFunction + ?Sized>(
        &mut self,
        func: &F,
        s: f64,
        x: &[f64],
        value: &mut [f64],
        jac: &mut [f64],
    ) -> f64 {
        let n = x.len();
        debug_assert_eq!(self.xd.len(), n);
        debug_assert_eq!(jac.len(), n * n);
        for (xd, &xi) in self.xd.iter_mut().zip(x) {
            *xd = Dual64::new(xi, 0.0);
        }
        let mut trace = 0.0;
        for j in 0..n {
            self.xd[j].eps = 1.0;
            func.eval(s, &self.xd, &mut self.fd);
            self.xd[j].eps = 0.0;
            let col = &mut jac[j * n..(j + 1) * n];
            for (c, fd) in col.iter_mut().zip(&self.fd) {
                *c = fd.eps;
            }
            trace += col[j];
            if j == 0 {
                for (v, fd) in value.iter_mut().zip(&self.fd) {
                    *v = fd.re;
                }
            }
        }
        if n == 0 {
            func.eval(s, &self.xd, &mut self.fd);
        }
        trace
    }
}

/// Convenience: the Jacobian of `func` at `(s, x)` as a fresh column-major vector.
pub fn jacobian<F: VectorFunction + ?Sized>(func: &F, s: f64, x: &[f64]) -> Vec<f64> {
    let n = x.len();
    let mut ws = JacobianWorkspace::new(n);
    let mut value = vec![0.0; n];
    let mut jac = vec![0.0; n * n];
    ws.eval(func, s, x, &mut value, &mut jac);
    jac
}
