//! The small-system path: a state of `N` variables (`N` in [`FIXED_DIMS`]) with a full
//! frame of `N` tangent vectors, in stack arrays of constant length, so that the steppers'
//! loops, the dual pass and the frame product have compile-time bounds and touch no heap.

use super::augmented::workspace;
use super::{Augmented, Tangents};
use crate::error::RhsError;
use crate::jacobian::{JacobianWorkspace, Lane};
use crate::scalar::Jet;
use crate::system::Flow;

/// Calls the macro `$m` with the fixed dimensions: the one place they are listed.
macro_rules! with_fixed_dims {
    ($m:ident) => {
        $m!(3 4 12)
    };
}
pub(crate) use with_fixed_dims;

macro_rules! dims_array {
    ($($dim:literal)*) => {
        [$($dim),*]
    };
}

/// The dimensions that take the fixed-size path: 3 (Lorenz, Rössler and most textbook
/// flows), 4 (hyperchaotic flows) and 12 (the rigid-body vehicle). Each size is compiled
/// for every system, so only sizes that are run often are listed (`engine::flow` matches
/// on these).
pub const FIXED_DIMS: &[usize] = &with_fixed_dims!(dims_array);

/// The state with a full frame of `N` tangent vectors, `y = [x, q_1, …, q_N]`, evaluated
/// in one dual pass of `Jet<N>`: seeded with unit vectors (the Jacobian, then `J·Q` and
/// `trace J`) or with the frame's columns (`J·Q` directly, no trace).
pub struct FixedTangent<'a, S: Flow + ?Sized, const N: usize> {
    sys: &'a S,
    jacobian: bool,
    ws: Option<JacobianWorkspace>,
}

impl<'a, S: Flow + ?Sized, const N: usize> FixedTangent<'a, S, N> {
    /// Wraps a flow of dimension `N`; `mode` must be resolved (`Jacobian` or
    /// `Directional`).
    pub fn new(sys: &'a S, mode: Tangents) -> Self {
        debug_assert_eq!(sys.dim(), N);
        Self {
            sys,
            jacobian: mode == Tangents::Jacobian,
            ws: None,
        }
    }
}

impl<S: Flow + ?Sized, const N: usize> Augmented for FixedTangent<'_, S, N> {
    #[inline(always)]
    fn len(&self) -> usize {
        N * (1 + N)
    }
    #[inline(always)]
    fn state_len(&self) -> usize {
        N
    }
    #[inline(always)]
    fn eval(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<f64, RhsError> {
        let (x, q) = y[..N * (1 + N)].split_at(N);
        let (dx, dq) = dy[..N * (1 + N)].split_at_mut(N);
        let mut xd = [Jet::<N>::from(0.0); N];
        for i in 0..N {
            xd[i].re = x[i];
            if self.jacobian {
                xd[i].du[i] = 1.0;
            } else {
                for j in 0..N {
                    xd[i].du[j] = q[j * N + i];
                }
            }
        }
        let mut fd = [Jet::<N>::from(0.0); N];
        self.sys.rhs(t, &xd, &mut fd)?;
        for i in 0..N {
            dx[i] = fd[i].re;
        }
        if !self.jacobian {
            for j in 0..N {
                for i in 0..N {
                    dq[j * N + i] = fd[i].du[j];
                }
            }
            return Ok(0.0);
        }
        // fd[i].du[l] = dF_i/dx_l: (J·Q)_{ij} = Σ_l J_il Q_lj.
        let mut trace = 0.0;
        for i in 0..N {
            trace += fd[i].du[i];
        }
        for j in 0..N {
            let col = &q[j * N..j * N + N];
            for i in 0..N {
                let mut s = 0.0;
                for l in 0..N {
                    s += fd[i].du[l] * col[l];
                }
                dq[j * N + i] = s;
            }
        }
        Ok(trace)
    }
    fn state_rhs(&mut self, t: f64, x: &[f64], f: &mut [f64]) -> Result<(), RhsError> {
        self.sys.rhs(t, x, f)
    }
    fn state_lanes(&mut self, t: f64, x: &[Lane], f: &mut [Lane]) -> Result<(), RhsError> {
        self.sys.rhs(t, x, f)
    }
    fn state_jacobian(
        &mut self,
        t: f64,
        x: &[f64],
        f: &mut [f64],
        jac: &mut [f64],
    ) -> Result<f64, RhsError> {
        workspace(&mut self.ws, N).eval(self.sys, t, x, f, jac)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::WithTangent;
    use crate::reference_systems::{Lorenz, Rossler};

    /// The fixed-size path evaluates the same augmented field as the general one, in both
    /// modes, and its trace is the Jacobian's.
    fn same_field<S: Flow, const N: usize>(sys: &S, x: [f64; N]) {
        let mut y = vec![0.0; N * (1 + N)];
        y[..N].copy_from_slice(&x);
        for (i, v) in y[N..].iter_mut().enumerate() {
            *v = ((i * 7 + 3) % 11) as f64 / 5.0 - 1.0;
        }
        for mode in [Tangents::Jacobian, Tangents::Directional] {
            let (mut a, mut b) = (vec![0.0; y.len()], vec![0.0; y.len()]);
            let ta = FixedTangent::<S, N>::new(sys, mode)
                .eval(0.3, &y, &mut a)
                .unwrap();
            let tb = WithTangent::new(sys, N, mode)
                .eval(0.3, &y, &mut b)
                .unwrap();
            assert!((ta - tb).abs() < 1e-12, "{mode:?}: trace {ta} vs {tb}");
            for (u, v) in a.iter().zip(&b) {
                assert!(
                    (u - v).abs() < 1e-12 * v.abs().max(1.0),
                    "{mode:?}: {u} vs {v}"
                );
            }
        }
        let jac = crate::jacobian::jacobian(sys, 0.3, &x).unwrap();
        let trace: f64 = (0..N).map(|i| jac[i * N + i]).sum();
        let mut a = vec![0.0; y.len()];
        let t = FixedTangent::<S, N>::new(sys, Tangents::Jacobian)
            .eval(0.3, &y, &mut a)
            .unwrap();
        assert!((t - trace).abs() < 1e-12);
    }

    #[test]
    fn fixed_path_matches_the_general_one() {
        same_field(&Lorenz::default(), [1.5, -2.0, 20.0]);
        same_field(&Rossler::default(), [0.5, -1.0, 0.2]);
    }
}
