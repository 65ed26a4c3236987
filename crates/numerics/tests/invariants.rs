//! Invariants that hold for every system: a non-autonomous flow's exponent equals the time
//! average of its growth rate, the sum equals the mean trace, and a Hamiltonian spectrum
//! comes in ± pairs.

use tetherlyap_numerics::expr::{ExprSystem, SystemKind};
use tetherlyap_numerics::{Flow, IntegratorConfig, Scalar, SpectrumConfig, flow_spectrum};

/// `dx/dt = (a + b cos t) x`: λ = a exactly (the mean of the coefficient), and trace J is
/// the coefficient itself, so the mean trace is a too.
struct Periodic {
    a: f64,
    b: f64,
}

impl Flow for Periodic {
    fn dim(&self) -> usize {
        1
    }
    fn rhs<T: Scalar>(&self, t: f64, x: &[T], dx: &mut [T]) {
        dx[0] = x[0] * (self.a + self.b * t.cos());
    }
}

#[test]
fn non_autonomous_linear_flow() {
    let sys = Periodic { a: -0.3, b: 2.0 };
    let cfg = SpectrumConfig {
        transient: 0.0,
        time: 200.0 * std::f64::consts::PI, // 100 whole periods
        tau: 0.05,
        escape_radius: f64::INFINITY,
        ..Default::default()
    };
    for integ in [
        IntegratorConfig::Rk4 { dt: 0.01 },
        IntegratorConfig::Dopri5 {
            rtol: 1e-10,
            atol: 1e-12,
            h_max: 0.1,
        },
    ] {
        let s = flow_spectrum(&sys, 0.0, &[1.0], &cfg, &integ, &mut ()).unwrap();
        assert!(
            (s.exponents[0] + 0.3).abs() < 1e-6,
            "{integ:?}: {:?}",
            s.exponents
        );
        assert!((s.mean_trace + 0.3).abs() < 1e-6, "{}", s.mean_trace);
    }
}

#[test]
fn hamiltonian_spectrum_comes_in_pairs() {
    // Hénon–Heiles at energy 1/8 (chaotic sea).
    let sys = ExprSystem::new(
        SystemKind::Flow,
        ["x", "y", "px", "py"]
            .iter()
            .map(|s| s.to_string())
            .collect(),
        vec![],
        &[
            ("x", "px"),
            ("y", "py"),
            ("px", "-x - 2 * x * y"),
            ("py", "-y - x^2 + y^2"),
        ],
    )
    .unwrap();
    let cfg = SpectrumConfig {
        transient: 100.0,
        time: 5000.0,
        tau: 0.5,
        ..Default::default()
    };
    let integ = IntegratorConfig::Dopri5 {
        rtol: 1e-10,
        atol: 1e-12,
        h_max: 0.5,
    };
    let s = flow_spectrum(&sys, 0.0, &[0.0, -0.25, 0.42, 0.0], &cfg, &integ, &mut ()).unwrap();
    let l = &s.exponents;
    eprintln!("{l:?}");
    assert!(l[0] > 0.02, "the orbit should be chaotic: {l:?}");
    assert!((l[0] + l[3]).abs() < 2e-3, "{l:?}");
    assert!((l[1] + l[2]).abs() < 2e-3, "{l:?}");
    // Volume preservation: trace J = 0 and the sum vanishes.
    assert!(
        s.mean_trace.abs() < 1e-12 && s.sum.abs() < 1e-4,
        "{}",
        s.sum
    );
}
