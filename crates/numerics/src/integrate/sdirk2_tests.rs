//! SDIRK2's tests: closed forms, finite differences of the step, order, the band path
//! against the dense one, and the errors.
use super::*;
use crate::engine::{SpectrumConfig, flow_spectrum};
use crate::error::RhsError;
use crate::integrate::{IntegratorConfig, StateOnly, Tangents, WithTangent};
use crate::reference_systems::{Linear, Lorenz};
use crate::system::Flow;

/// The stability function of the scheme, `R(z) = (1 + (1 − 2γ) z)/(1 − γ z)²`.
fn r(z: f64) -> f64 {
    (1.0 + (1.0 - 2.0 * GAMMA) * z) / (1.0 - GAMMA * z).powi(2)
}

#[test]
fn a_stiff_linear_flow_has_the_closed_form_exponents_of_the_scheme() {
    // Eigenvalues −1 and −1000 (with a coupling); at h = 0.01 RK4 is unstable
    // (|h λ| = 10 > 2.79), the scheme is not: its exponents are ln |R(h λ)| / h.
    let sys = Linear {
        n: 2,
        a: vec![-1.0, 0.5, 0.0, -1000.0],
    };
    let h = 0.01;
    let cfg = SpectrumConfig {
        transient: 0.0,
        time: 50.0,
        tau: 0.5,
        escape_radius: f64::INFINITY,
        ..Default::default()
    };
    let integ = IntegratorConfig::Sdirk2 { dt: h };
    let s = flow_spectrum(&sys, 0.0, &[1e-3, 1e-3], &cfg, &integ, &mut ()).unwrap();
    let want = [r(-h).abs().ln() / h, r(-1000.0 * h).abs().ln() / h];
    for (got, want) in s.exponents.iter().zip(want) {
        assert!((got - want).abs() < 1e-9 * want.abs(), "{got} vs {want}");
    }
    // L-stable: the unresolved mode is damped, not followed, so the discrete sum is
    // not the mean trace (−1001) — the residual says so.
    assert!((s.exponents[0] + 1.0).abs() < 1e-4);
    assert!(s.residual.unwrap() > 800.0);
    let rk4 = IntegratorConfig::Rk4 { dt: h };
    assert!(flow_spectrum(&sys, 0.0, &[1e-3, 1e-3], &cfg, &rk4, &mut ()).is_err());
}

#[test]
fn the_tangent_is_the_derivative_of_the_discrete_step() {
    let sys = Lorenz::default();
    let x0 = [1.5, -2.0, 20.0];
    let (h, span) = (0.01, 0.05);
    let mut y = vec![0.0; 12];
    y[..3].copy_from_slice(&x0);
    for j in 0..3 {
        y[3 + 4 * j] = 1.0;
    }
    let (mut t, mut tr) = (0.0, 0.0);
    let mut aug = WithTangent::new(&sys, 3, Tangents::Jacobian);
    Sdirk2::new(h)
        .advance(&mut aug, &mut t, &mut y, span, &mut tr, 1e9)
        .unwrap();
    let flow = |x: [f64; 3]| {
        let mut x = x.to_vec();
        let (mut t, mut tr) = (0.0, 0.0);
        Sdirk2::new(h)
            .advance(
                &mut StateOnly::new(&sys),
                &mut t,
                &mut x,
                span,
                &mut tr,
                1e9,
            )
            .unwrap();
        x
    };
    let eps = 1e-6;
    for j in 0..3 {
        let (mut up, mut down) = (x0, x0);
        up[j] += eps;
        down[j] -= eps;
        let (a, b) = (flow(up), flow(down));
        for i in 0..3 {
            let fd = (a[i] - b[i]) / (2.0 * eps);
            let got = y[3 + 3 * j + i];
            assert!(
                (got - fd).abs() < 1e-6 * fd.abs().max(1.0),
                "∂x{i}/∂x{j}: {got} vs {fd}"
            );
        }
    }
    // The state is the state-only run's, to the Newton tolerance.
    for (u, v) in y[..3].iter().zip(flow(x0)) {
        assert!((u - v).abs() < 1e-9);
    }
}

/// `dy/dt = −y²`, whose stage equations `hγ Y² + Y − a = 0` have closed-form roots.
struct Riccati;

impl Flow for Riccati {
    fn dim(&self) -> usize {
        1
    }
    fn rhs<T: crate::scalar::Scalar>(&self, _t: f64, x: &[T], d: &mut [T]) -> Result<(), RhsError> {
        d[0] = -(x[0] * x[0]);
        Ok(())
    }
}

#[test]
fn newton_converges_the_stages_to_their_closed_form_roots() {
    // A long step (hγx ≈ 0.3) on a nonlinear flow: Newton, on the matrix of the step's
    // start, converges linearly and stops on its rate estimate; the step must still be
    // the exact root of both stage equations.
    let (x0, h) = (10.0, 0.1);
    let hg = h * GAMMA;
    let root = |a: f64| (-1.0 + (1.0 + 4.0 * hg * a).sqrt()) / (2.0 * hg);
    let y1 = root(x0);
    let want = root(x0 - (h - hg) * y1 * y1);
    let mut x = vec![x0];
    let (mut t, mut tr) = (0.0, 0.0);
    Sdirk2::new(h)
        .advance(
            &mut StateOnly::new(&Riccati),
            &mut t,
            &mut x,
            h,
            &mut tr,
            1e9,
        )
        .unwrap();
    assert!((x[0] - want).abs() < 1e-10, "{} vs {want}", x[0]);
}

#[test]
fn second_order_on_a_smooth_flow() {
    // Halving h quarters the error at t = 1 (against an RK4 run at h = 1e-4).
    let sys = Lorenz::default();
    let run = |h: f64, rk: bool| {
        let mut x = vec![1.5, -2.0, 20.0];
        let (mut t, mut tr) = (0.0, 0.0);
        let mut aug = StateOnly::new(&sys);
        if rk {
            crate::integrate::Rk4::new(h)
                .advance(&mut aug, &mut t, &mut x, 1.0, &mut tr, 1e9)
                .unwrap();
        } else {
            Sdirk2::new(h)
                .advance(&mut aug, &mut t, &mut x, 1.0, &mut tr, 1e9)
                .unwrap();
        }
        x
    };
    let exact = run(1e-4, true);
    let err = |h: f64| {
        run(h, false)
            .iter()
            .zip(&exact)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    let ratio = err(0.002) / err(0.001);
    assert!((3.6..4.4).contains(&ratio), "error ratio {ratio}");
}

/// A chain of `m` unit masses joined by stiff springs and dampers between fixed walls,
/// states `[x₁ v₁ x₂ v₂ …]`: `A` is banded (three below and above the diagonal).
fn stiff_chain(m: usize) -> Linear {
    let (k, c, n) = (1e6, 5.0, 2 * m);
    let mut a = vec![0.0; n * n];
    for i in 0..m {
        a[2 * i * n + 2 * i + 1] = 1.0;
        let row = (2 * i + 1) * n;
        a[row + 2 * i] = -2.0 * k;
        a[row + 2 * i + 1] = -2.0 * c;
        for j in [i.wrapping_sub(1), i + 1] {
            if j < m {
                a[row + 2 * j] = k;
                a[row + 2 * j + 1] = c;
            }
        }
    }
    Linear { n, a }
}

/// The same flow declaring less: no sparsity (the dense path), or its pattern without its
/// second-order states (the band path).
struct Declaring<'a>(&'a Linear, &'static str);
impl crate::system::Flow for Declaring<'_> {
    fn dim(&self) -> usize {
        self.0.n
    }
    fn rhs<T: crate::scalar::Scalar>(
        &self,
        t: f64,
        x: &[T],
        d: &mut [T],
    ) -> Result<(), crate::error::RhsError> {
        self.0.rhs(t, x, d)
    }
    fn sparsity(&self) -> Option<crate::sparse::Sparsity> {
        let full = self.0.sparsity()?;
        (self.1 == "band").then(|| crate::sparse::Sparsity::natural(full.pattern))
    }
}

#[test]
fn the_band_path_is_the_dense_one_and_keeps_the_closed_form_sum() {
    // 20 masses, frequencies up to 2000 rad/s: RK4 at h = 0.005 is unstable (hω = 10).
    use crate::system::Flow;
    let sys = stiff_chain(20);
    let n = sys.n;
    let h = 0.005;
    let cfg = SpectrumConfig {
        transient: 0.0,
        time: 4.0,
        tau: 0.01,
        escape_radius: f64::INFINITY,
        ..Default::default()
    };
    let integ = IntegratorConfig::Sdirk2 { dt: h };
    let x0: Vec<f64> = (0..n).map(|i| 1e-3 * (i as f64).sin()).collect();
    let reduced = flow_spectrum(&sys, 0.0, &x0, &cfg, &integ, &mut ()).unwrap();
    let band = flow_spectrum(&Declaring(&sys, "band"), 0.0, &x0, &cfg, &integ, &mut ()).unwrap();
    let dense = flow_spectrum(&Declaring(&sys, "dense"), 0.0, &x0, &cfg, &integ, &mut ()).unwrap();
    // The same numbers up to rounding, which the contracted directions of the frame
    // amplify by about e^{(λ₁ − λₖ) τ} (hence the short τ).
    for other in [&band, &reduced] {
        assert!((other.sum - dense.sum).abs() < 1e-9 * dense.sum.abs());
        for (b, d) in other.exponents.iter().zip(&dense.exponents) {
            assert!((b - d).abs() < 1e-6 * d.abs().max(1.0), "{b} vs {d}");
        }
    }
    // Σ λ = ln |det R(hA)| / h = Σ ln |R(hλᵢ)| / h over the eigenvalues of A, in
    // closed form whatever the frame (every step multiplies volumes by det R(hA)).
    let eig = nalgebra::DMatrix::from_row_slice(n, n, &sys.a).complex_eigenvalues();
    let want: f64 = eig
        .iter()
        .map(|&l| {
            let z = l * h;
            let r = (z * (1.0 - 2.0 * GAMMA) + 1.0) / ((z * -GAMMA + 1.0) * (z * -GAMMA + 1.0));
            r.norm().ln() / h
        })
        .sum();
    assert!(
        (reduced.sum - want).abs() < 1e-8 * want.abs()
            && (band.sum - want).abs() < 1e-8 * want.abs(),
        "{} vs {want}",
        band.sum
    );
    // And the stepper did take the band path.
    let mut stepper = Sdirk2::new(h);
    let (mut t, mut tr, mut y) = (0.0, 0.0, x0.clone());
    stepper
        .advance(&mut StateOnly::new(&sys), &mut t, &mut y, h, &mut tr, 1e9)
        .unwrap();
    assert_eq!(stepper.linear_algebra(), Some("reduced"));
    let mut band_stepper = Sdirk2::new(h);
    band_stepper
        .advance(
            &mut StateOnly::new(&Declaring(&sys, "band")),
            &mut t,
            &mut y,
            2.0 * h,
            &mut tr,
            1e9,
        )
        .unwrap();
    assert_eq!(band_stepper.linear_algebra(), Some("band"));
    assert!(stepper.is_banded());
    let mut dense_stepper = Sdirk2::new(h);
    dense_stepper
        .advance(
            &mut StateOnly::new(&Declaring(&sys, "dense")),
            &mut t,
            &mut y,
            2.0 * h,
            &mut tr,
            1e9,
        )
        .unwrap();
    assert!(!dense_stepper.is_banded());
    assert_eq!(sys.dim(), n);
}

/// A flow whose declared pattern leaves out a non-zero.
struct Liar;
impl crate::system::Flow for Liar {
    fn dim(&self) -> usize {
        40
    }
    fn rhs<T: crate::scalar::Scalar>(
        &self,
        _t: f64,
        x: &[T],
        d: &mut [T],
    ) -> Result<(), crate::error::RhsError> {
        for i in 0..40 {
            d[i] = -x[i];
        }
        d[3] += x[30] * 2.0;
        Ok(())
    }
    fn sparsity(&self) -> Option<crate::sparse::Sparsity> {
        let rows = vec![Vec::new(); 40];
        Some(crate::sparse::Sparsity::natural(
            crate::sparse::Pattern::from_rows(&rows).unwrap(),
        ))
    }
}

/// The error of SDIRK2 (h = 0.01) advancing `sys` from `x0` over `[t0, t1]`.
fn sdirk2_error<S: crate::system::Flow>(sys: &S, x0: Vec<f64>, t0: f64, t1: f64) -> NumericalError {
    let (mut x, mut t, mut tr) = (x0, t0, 0.0);
    Sdirk2::new(0.01)
        .advance(&mut StateOnly::new(sys), &mut t, &mut x, t1, &mut tr, 1e9)
        .unwrap_err()
}

#[test]
fn a_declared_pattern_that_misses_a_non_zero_is_an_error() {
    let e = sdirk2_error(&Liar, vec![1.0; 40], 0.0, 0.1);
    assert!(e.to_string().contains("misses ∂f3/∂x30"), "{e}");
}

/// A chain that declares `ẋ₂ᵢ = x₂ᵢ₊₁` but has `ẋ₀ = 2 x₁`.
struct FalseVelocity;
impl crate::system::Flow for FalseVelocity {
    fn dim(&self) -> usize {
        40
    }
    fn rhs<T: crate::scalar::Scalar>(
        &self,
        _t: f64,
        x: &[T],
        d: &mut [T],
    ) -> Result<(), crate::error::RhsError> {
        for i in 0..20 {
            d[2 * i] = x[2 * i + 1];
            d[2 * i + 1] = -x[2 * i] - x[2 * i + 1];
        }
        d[0] = x[1] * 2.0;
        Ok(())
    }
    fn sparsity(&self) -> Option<crate::sparse::Sparsity> {
        let rows: Vec<Vec<usize>> = (0..40)
            .map(|i| if i % 2 == 0 { vec![i + 1] } else { vec![i - 1] })
            .collect();
        let pairs = (0..20).map(|i| (2 * i, 2 * i + 1)).collect();
        crate::sparse::Sparsity::natural(crate::sparse::Pattern::from_rows(&rows).unwrap())
            .with_second_order(pairs)
            .ok()
    }
}

#[test]
fn a_declared_velocity_that_is_not_one_is_an_error() {
    let e = sdirk2_error(&FalseVelocity, vec![1.0; 40], 0.0, 0.1);
    assert!(e.to_string().contains("declares ẋ0 = x1"), "{e}");
    assert!(e.to_string().contains("= 2e0"), "{e}");
    // A defect of the system's declaration, not of the step: no advice about dt.
    assert!(matches!(e, NumericalError::Declaration { .. }), "{e}");
    assert!(!e.to_string().contains("smaller dt"), "{e}");
}

/// `dx/dt = −1000 sign(x)`: near 0 the stage equation has no solution (the root jumps
/// across zero), so Newton cannot converge at any sub-step.
struct Relay;
impl crate::system::Flow for Relay {
    fn dim(&self) -> usize {
        1
    }
    fn rhs<T: crate::scalar::Scalar>(
        &self,
        _t: f64,
        x: &[T],
        d: &mut [T],
    ) -> Result<(), crate::error::RhsError> {
        d[0] = T::from(if x[0].re() > 0.0 { -1e3 } else { 1e3 });
        Ok(())
    }
}

#[test]
fn a_step_newton_cannot_solve_is_an_error_with_time_and_state() {
    let mut x = vec![1e-3];
    let (mut t, mut tr) = (0.25, 0.0);
    let e = Sdirk2::new(0.01)
        .advance(
            &mut StateOnly::new(&Relay),
            &mut t,
            &mut x,
            0.5,
            &mut tr,
            1e9,
        )
        .unwrap_err();
    match &e {
        NumericalError::ImplicitStep { t, reason, state } => {
            assert_eq!(*t, 0.25);
            assert_eq!(state.0, vec![1e-3]);
            assert!(reason.contains("Newton did not converge"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("try a smaller dt"), "{e}");
    // Nothing was written: the state is the last good one.
    assert_eq!((t, x[0]), (0.25, 1e-3));
}
