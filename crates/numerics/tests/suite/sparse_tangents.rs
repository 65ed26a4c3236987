//! Tangents through a declared sparse pattern (coloured passes, `J · Q` over the
//! non-zeros) against the dense Jacobian of the same system, the sum rule's closed form,
//! and a pattern that misses a non-zero.

use tetherlyap_numerics::error::RhsError;
use tetherlyap_numerics::reference_systems::Lorenz96;
use tetherlyap_numerics::sparse::{Pattern, Sparsity};
use tetherlyap_numerics::{
    Flow, IntegratorConfig, Scalar, SpectrumConfig, Tangents, flow_spectrum,
};

/// Lorenz-96 without its pattern (the dense path), or with a pattern that drops the
/// `x_{i+1}` column (wrong).
struct Declared {
    inner: Lorenz96,
    wrong: bool,
}

impl Flow for Declared {
    fn dim(&self) -> usize {
        self.inner.n
    }
    fn rhs<T: Scalar>(&self, t: f64, x: &[T], d: &mut [T]) -> Result<(), RhsError> {
        self.inner.rhs(t, x, d)
    }
    fn sparsity(&self) -> Option<Sparsity> {
        let n = self.inner.n;
        self.wrong.then(|| {
            let rows: Vec<Vec<usize>> = (0..n)
                .map(|i| vec![(i + n - 2) % n, (i + n - 1) % n])
                .collect();
            Sparsity::natural(Pattern::from_rows(&rows).unwrap())
        })
    }
}

fn setup() -> (Lorenz96, Vec<f64>, SpectrumConfig, IntegratorConfig) {
    let sys = Lorenz96::default();
    let mut x0 = vec![8.0; sys.n];
    x0[0] += 0.01;
    let cfg = SpectrumConfig {
        transient: 5.0,
        time: 20.0,
        tau: 0.05,
        tangents: Tangents::Jacobian,
        ..SpectrumConfig::default()
    };
    (sys, x0, cfg, IntegratorConfig::Rk4 { dt: 0.01 })
}

#[test]
fn the_sparse_tangents_give_the_dense_jacobians_numbers_and_the_trace() {
    let (sys, x0, cfg, rk4) = setup();
    assert!(sys.sparsity().is_some_and(|s| s.pattern.nnz() == 4 * sys.n));
    let sparse = flow_spectrum(&sys, 0.0, &x0, &cfg, &rk4, &mut ()).unwrap();
    let dense_sys = Declared {
        inner: sys,
        wrong: false,
    };
    let dense = flow_spectrum(&dense_sys, 0.0, &x0, &cfg, &rk4, &mut ()).unwrap();
    // The same entries summed in the same order: the same numbers.
    assert_eq!(sparse.unsorted, dense.unsorted);
    assert_eq!(sparse.mean_trace, dense.mean_trace);
    // trace J = −N everywhere (a closed form), and the exponents sum to it up to RK4's
    // error in the tangent's determinant at dt = 0.01 (3e-5 here).
    let trace = sparse.mean_trace.unwrap();
    assert!((trace + 40.0).abs() < 1e-9, "mean trace {trace}");
    assert!((sparse.sum + 40.0).abs() < 1e-4, "sum {}", sparse.sum);
}

#[test]
fn a_pattern_that_misses_a_non_zero_is_an_error_naming_it() {
    let (sys, x0, cfg, rk4) = setup();
    let wrong = Declared {
        inner: sys,
        wrong: true,
    };
    let err = flow_spectrum(&wrong, 0.0, &x0, &cfg, &rk4, &mut ())
        .unwrap_err()
        .to_string();
    assert!(err.contains("pattern misses ∂f"), "{err}");
}
