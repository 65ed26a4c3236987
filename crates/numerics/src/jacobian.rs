//! Exact Jacobians by forward-mode automatic differentiation in vector (chunk) mode.
//!
//! The right-hand side is evaluated in dual numbers carrying [`LANES`] directional
//! derivatives at once ([`Lane`]); `ceil(n / LANES)` passes give the whole Jacobian, and
//! the real parts of the first pass give the value itself. One pass per chunk rather
//! than per column amortises the primal arithmetic (and, for compiled expressions, the
//! instruction dispatch) over several columns.

use crate::error::RhsError;
use crate::scalar::Jet;
use crate::system::VectorFunction;

/// Directional derivatives carried per pass. Eight, not four: a 40-node cable's coloured
/// Jacobian (21 colours) takes 3 passes instead of 6, and its cost fell by a fifth
/// (`model/benches/model.rs`, `coloured_jacobian/lumped-mass-40`: 55 → 45 µs); a lane's
/// arithmetic is its own, so the derivatives do not depend on the count.
pub const LANES: usize = 8;

/// The dual number of one pass: a value and [`LANES`] derivatives.
pub type Lane = Jet<LANES>;

/// Reusable scratch for Jacobians of an `n`-dimensional function (allocated once).
#[derive(Debug, Clone)]
pub struct JacobianWorkspace {
    /// Inputs of each pass: the seeds (unit derivatives of that chunk's columns) are set
    /// once here; each evaluation only writes the real parts.
    passes: Vec<Vec<Lane>>,
    fd: Vec<Lane>,
}

impl JacobianWorkspace {
    /// Scratch for dimension `n`.
    pub fn new(n: usize) -> Self {
        let passes = (0..n.div_ceil(LANES))
            .map(|c| {
                (0..n)
                    .map(|j| {
                        let lane = j.wrapping_sub(c * LANES);
                        if lane < LANES {
                            let mut e = [0.0; LANES];
                            e[lane] = 1.0;
                            Lane::new(0.0, e)
                        } else {
                            Lane::from(0.0)
                        }
                    })
                    .collect()
            })
            .collect();
        Self {
            passes,
            fd: vec![Lane::from(0.0); n],
        }
    }

    /// Evaluates `value = F(s, x)` and the Jacobian `jac = dF/dx`, row-major `n × n`
    /// (`jac[i * n + j] = dF_i/dx_j`). Returns the trace of the Jacobian, or the
    /// function's error.
    pub fn eval<F: VectorFunction + ?Sized>(
        &mut self,
        func: &F,
        s: f64,
        x: &[f64],
        value: &mut [f64],
        jac: &mut [f64],
    ) -> Result<f64, RhsError> {
        let n = x.len();
        debug_assert_eq!(self.fd.len(), n);
        debug_assert_eq!(jac.len(), n * n);
        if n == 0 {
            return Ok(0.0);
        }
        for (c, xd) in self.passes.iter_mut().enumerate() {
            let c0 = c * LANES;
            let width = LANES.min(n - c0);
            for (l, &xj) in xd.iter_mut().zip(x) {
                l.re = xj;
            }
            func.eval(s, xd, &mut self.fd)?;
            for (i, fd) in self.fd.iter().enumerate() {
                let row = &mut jac[i * n + c0..i * n + c0 + width];
                copy_small(row, &fd.du);
            }
            if c == 0 {
                for (v, fd) in value.iter_mut().zip(&self.fd) {
                    *v = fd.re;
                }
            }
        }
        Ok((0..n).map(|i| jac[i * n + i]).sum())
    }
}

/// Copies `src[..dst.len()]` (at most [`LANES`] values) with constant-length moves: a
/// runtime-length copy of a few values would otherwise become a call to `memcpy`.
#[inline(always)]
fn copy_small(dst: &mut [f64], src: &[f64; LANES]) {
    match dst.len() {
        4 => dst.copy_from_slice(&src[..4]),
        3 => dst.copy_from_slice(&src[..3]),
        2 => dst.copy_from_slice(&src[..2]),
        1 => dst[0] = src[0],
        n => dst.copy_from_slice(&src[..n]),
    }
}

/// The Jacobian of `func` at `(s, x)` by central differences with steps
/// `h_j = rel_step · max(1, |x_j|)`, row-major: an independent check of [`jacobian`]
/// (truncation error O(h²), rounding O(ε/h)).
pub fn central_differences<F: VectorFunction + ?Sized>(
    func: &F,
    s: f64,
    x: &[f64],
    rel_step: f64,
) -> Result<Vec<f64>, RhsError> {
    let n = x.len();
    let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
    let mut jac = vec![0.0; n * n];
    let mut xs = x.to_vec();
    for j in 0..n {
        let h = rel_step * x[j].abs().max(1.0);
        xs[j] = x[j] + h;
        func.eval(s, &xs, &mut fp)?;
        xs[j] = x[j] - h;
        func.eval(s, &xs, &mut fm)?;
        xs[j] = x[j];
        for i in 0..n {
            jac[i * n + j] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    Ok(jac)
}

/// Convenience: the Jacobian of `func` at `(s, x)`, row-major, freshly allocated.
pub fn jacobian<F: VectorFunction + ?Sized>(
    func: &F,
    s: f64,
    x: &[f64],
) -> Result<Vec<f64>, RhsError> {
    let n = x.len();
    let mut ws = JacobianWorkspace::new(n);
    let mut value = vec![0.0; n];
    let mut jac = vec![0.0; n * n];
    ws.eval(func, s, x, &mut value, &mut jac)?;
    Ok(jac)
}
