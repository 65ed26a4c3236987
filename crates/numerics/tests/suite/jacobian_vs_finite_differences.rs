//! The AD Jacobian against central finite differences on random states, for the
//! reference systems and for compiled expressions using every built-in function.

use tetherlyap_numerics::expr::{ExprSystem, SystemKind};
use tetherlyap_numerics::jacobian::jacobian;
use tetherlyap_numerics::reference_systems::{Henon, Logistic, Lorenz, Rossler};
use tetherlyap_numerics::system::{AsFunction, VectorFunction};

struct Lcg(u64);
impl Lcg {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// Central differences with step `h_j = 1e-5 max(1, |x_j|)`: truncation error O(h²),
/// rounding O(eps/h), so agreement to ~1e-7 relative is expected and 1e-6 required.
fn check<F: VectorFunction>(f: &F, s: f64, x: &[f64]) {
    let n = x.len();
    let jac = jacobian(f, s, x).unwrap();
    let mut fp = vec![0.0; n];
    let mut fm = vec![0.0; n];
    for j in 0..n {
        let h = 1e-5 * x[j].abs().max(1.0);
        let mut xp = x.to_vec();
        let mut xm = x.to_vec();
        xp[j] += h;
        xm[j] -= h;
        f.eval(s, &xp, &mut fp).unwrap();
        f.eval(s, &xm, &mut fm).unwrap();
        for i in 0..n {
            let fd = (fp[i] - fm[i]) / (2.0 * h);
            let ad = jac[i * n + j];
            let scale = 1.0 + ad.abs() + fp[i].abs();
            assert!(
                (fd - ad).abs() <= 1e-6 * scale,
                "d f{i}/d x{j} at {x:?}: AD {ad}, FD {fd}"
            );
        }
    }
}

#[test]
fn reference_systems() {
    let mut r = Lcg(1);
    for _ in 0..200 {
        let x: Vec<f64> = (0..3).map(|_| r.uniform(-30.0, 30.0)).collect();
        check(&Lorenz::default(), 0.0, &x);
        check(&Rossler::default(), 0.0, &x);
        let y: Vec<f64> = (0..2).map(|_| r.uniform(-1.5, 1.5)).collect();
        check(&AsFunction(&Henon::default()), 0.0, &y);
        check(
            &AsFunction(&Logistic::default()),
            0.0,
            &[r.uniform(0.0, 1.0)],
        );
    }
}

#[test]
fn every_expression_function() {
    let sys = ExprSystem::new(
        SystemKind::Flow,
        vec!["a".into(), "b".into(), "c".into()],
        vec![("k".into(), 0.7)],
        &[
            ("a", "sin(a) * cos(b) + tan(c / 3) - asin(a / 4) + acos(b / 4) * atan(c)"),
            ("b", "sinh(a / 2) + cosh(b / 3) * tanh(c) + exp(-a^2) + ln(2 + b^2) - log10(3 + c^2)"),
            ("c", "sqrt(1 + a^2) * cbrt(2 + b) + abs(c - 0.1) + atan2(a, 1.5 + b) + min(a, b) * max(b, c) + pow(1.5 + c^2, k) + a ** 3 / (1 + b^2) + 2^(a/3) + t * c"),
        ],
    )
    .unwrap();
    let mut r = Lcg(7);
    for _ in 0..300 {
        let x: Vec<f64> = (0..3).map(|_| r.uniform(-1.5, 1.5)).collect();
        check(&sys, 0.3, &x);
    }
}
