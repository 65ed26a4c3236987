//! The linear algebra of an implicit step: the Jacobian `J` of the state and the Newton
//! matrix `I − c J` factored. Dense (`n²` values, `⌈n/8⌉` dual
//! passes, an `n³/3` LU), or, for a system that declares its [`Sparsity`] where a band
//! pays, sparse: the pattern's values by coloured passes and a band LU in the system's
//! banding order, or, for a system with second-order states where it is cheaper, the
//! block-tridiagonal LU of the matrix reduced to the other states.

use super::Augmented;
use crate::error::{NumericalError, RhsError, StateDump};
use crate::linalg::Lu;
use crate::sparse::{BandLu, ColouredJacobian, ReducedLu, Sparsity};

/// Dense or banded-sparse algebra for one system.
#[derive(Debug, Clone)]
pub(crate) enum NewtonAlgebra {
    /// Row-major `n × n` Jacobians and a dense LU.
    Dense {
        /// State dimension.
        n: usize,
    },
    /// Jacobian values on a pattern and a band LU, or the reduced one.
    Band {
        sparsity: Box<Sparsity>,
        coloured: Box<ColouredJacobian>,
        /// Factor the matrix reduced to the non-position states ([`ReducedLu`]).
        reduce: bool,
    },
}

/// Whether `sparsity` names second-order states and the reduced factorisation is both
/// cheaper than its band LU (`n l (l + u)`) and beats a dense LU (`n³/3`) by at least a
/// factor of four, as [`Sparsity::band_pays`] asks of a band.
fn reduced_pays(sparsity: &Sparsity) -> bool {
    if sparsity.second_order.is_empty() {
        return false;
    }
    let n = sparsity.pattern.dim();
    let (l, u) = sparsity.bandwidths();
    let cost = ReducedLu::new(sparsity).factor_cost();
    cost < n * l.max(1) * (l + u + 1) && 12 * cost < n * n * n
}

/// A factored Newton matrix.
#[derive(Debug, Clone)]
pub(crate) enum Factor {
    Dense { lu: Lu, m: Vec<f64> },
    Band(Box<BandLu>),
    Reduced(Box<ReducedLu>),
}

impl Factor {
    /// Solves `(I − c J) x = b` in place.
    pub(crate) fn solve(&mut self, b: &mut [f64]) {
        match self {
            Factor::Dense { lu, .. } => lu.solve(b),
            Factor::Band(lu) => lu.solve(b),
            Factor::Reduced(lu) => lu.solve(b),
        }
    }

    /// Solves for the columns of `b` (column-major, `n` rows) in place.
    pub(crate) fn solve_columns(&mut self, b: &mut [f64], n: usize) {
        match self {
            Factor::Dense { lu, .. } => b.chunks_exact_mut(n).for_each(|c| lu.solve(c)),
            Factor::Band(lu) => lu.solve_many(b, b.len() / n.max(1)),
            Factor::Reduced(lu) => lu.solve_many(b, b.len() / n.max(1)),
        }
    }
}

impl NewtonAlgebra {
    /// The algebra for `sys` (state `x` at `t`): banded when the system declares a
    /// sparsity in which a band LU pays, after checking at `x` that the declared pattern
    /// holds every non-zero of the Jacobian (an error names the first one it misses).
    pub(crate) fn for_system<A: Augmented>(
        sys: &mut A,
        t: f64,
        x: &[f64],
    ) -> Result<Self, NumericalError> {
        let n = x.len();
        let Some((sparsity, reduce)) = sys.state_sparsity().and_then(|s| {
            let reduce = reduced_pays(&s);
            (reduce || s.band_pays()).then_some((s, reduce))
        }) else {
            return Ok(NewtonAlgebra::Dense { n });
        };
        let bad = |reason: String| NumericalError::Declaration {
            t,
            reason,
            state: StateDump(x.to_vec()),
        };
        if sparsity.pattern.dim() != n {
            return Err(bad(format!(
                "the system's Jacobian pattern has {} states, the system {n}",
                sparsity.pattern.dim()
            )));
        }
        let (mut f, mut jac) = (vec![0.0; n], vec![0.0; n * n]);
        sys.state_jacobian(t, x, &mut f, &mut jac)
            .map_err(|e| crate::error::system_failure(t, x, e))?;
        for i in 0..n {
            for j in 0..n {
                let v = jac[i * n + j];
                if v != 0.0 && !sparsity.pattern.contains(i, j) {
                    return Err(bad(format!(
                        "the system's Jacobian pattern misses ∂f{i}/∂x{j} = {v:e}"
                    )));
                }
            }
        }
        for &(p, v) in &sparsity.second_order {
            let (d, e) = (jac[p * n + p], jac[p * n + v]);
            if d != 0.0 || e != 1.0 {
                return Err(bad(format!(
                    "the system declares ẋ{p} = x{v}, but ∂f{p}/∂x{p} = {d:e} and ∂f{p}/∂x{v} = {e:e}"
                )));
            }
        }
        let coloured = Box::new(ColouredJacobian::new(&sparsity.pattern));
        Ok(NewtonAlgebra::Band {
            sparsity: Box::new(sparsity),
            coloured,
            reduce,
        })
    }

    /// The linear algebra in use: `"dense"`, `"band"` or `"reduced"`.
    pub(crate) fn name(&self) -> &'static str {
        match self {
            NewtonAlgebra::Dense { .. } => "dense",
            NewtonAlgebra::Band { reduce: false, .. } => "band",
            NewtonAlgebra::Band { reduce: true, .. } => "reduced",
        }
    }

    /// State dimension.
    pub(crate) fn dim(&self) -> usize {
        match self {
            NewtonAlgebra::Dense { n } => *n,
            NewtonAlgebra::Band { sparsity, .. } => sparsity.pattern.dim(),
        }
    }

    /// Length of a Jacobian's storage.
    pub(crate) fn jacobian_len(&self) -> usize {
        match self {
            NewtonAlgebra::Dense { n } => n * n,
            NewtonAlgebra::Band { sparsity, .. } => sparsity.pattern.nnz(),
        }
    }

    /// An empty factorisation of the right kind.
    pub(crate) fn new_factor(&self) -> Factor {
        match self {
            NewtonAlgebra::Dense { n } => Factor::Dense {
                lu: Lu::new(),
                m: vec![0.0; n * n],
            },
            NewtonAlgebra::Band {
                sparsity,
                reduce: false,
                ..
            } => Factor::Band(Box::new(BandLu::new(sparsity))),
            NewtonAlgebra::Band { sparsity, .. } => {
                Factor::Reduced(Box::new(ReducedLu::new(sparsity)))
            }
        }
    }

    /// `f(t, x)` and the Jacobian into `jac` (this algebra's storage); returns its trace.
    pub(crate) fn jacobian<A: Augmented>(
        &mut self,
        sys: &mut A,
        t: f64,
        x: &[f64],
        f: &mut [f64],
        jac: &mut [f64],
    ) -> Result<f64, RhsError> {
        match self {
            NewtonAlgebra::Dense { .. } => sys.state_jacobian(t, x, f, jac),
            NewtonAlgebra::Band { coloured, .. } => {
                coloured.eval(|xd, fd| sys.state_lanes(t, xd, fd), x, f, jac)
            }
        }
    }

    /// Factors `I − c · jac` into `lu`; `Err(column)` if it is singular.
    pub(crate) fn factor(&self, lu: &mut Factor, c: f64, jac: &[f64]) -> Result<(), usize> {
        match (self, lu) {
            (NewtonAlgebra::Dense { n }, Factor::Dense { lu, m }) => {
                let n = *n;
                for (k, (mk, jk)) in m.iter_mut().zip(jac).enumerate() {
                    *mk = if k % (n + 1) == 0 { 1.0 } else { 0.0 } - c * jk;
                }
                lu.factor(n, m)
            }
            (NewtonAlgebra::Band { sparsity, .. }, Factor::Band(lu)) => {
                lu.factor_shifted(&sparsity.pattern, jac, c)
            }
            (NewtonAlgebra::Band { .. }, Factor::Reduced(lu)) => lu.factor_shifted(jac, c),
            _ => unreachable!("a factorisation is made by its own algebra"),
        }
    }
}
