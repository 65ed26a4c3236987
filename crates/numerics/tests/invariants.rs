//! Invariants that hold for every system: a non-autonomous flow's exponent equals the time
//! average of its growth rate, the sum equals the mean trace, and a Hamiltonian spectrum
//! comes in ± pairs.

use tetherlyap_numerics::expr::{ExprSystem, SystemKind};
use tetherlyap_numerics::{
    Flow, IntegratorConfig, RhsError, Scalar, SpectrumConfig, flow_spectrum,
};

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
    fn rhs<T: Scalar>(&self, t: f64, x: &[T], dx: &mut [T]) -> Result<(), RhsError> {
        dx[0] = x[0] * (self.a + self.b * t.cos());
        Ok(())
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
        assert!(
            (s.mean_trace.unwrap() + 0.3).abs() < 1e-6,
            "{}",
            s.mean_trace.unwrap()
        );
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
        s.mean_trace.unwrap().abs() < 1e-12 && s.sum.abs() < 1e-4,
        "{}",
        s.sum
    );
}

#[test]
fn channel_exponents_follow_the_state_order_from_the_identity_frame() {
    // docs/model.md §8: with the identity as initial frame and no aligning transient, the i-th
    // Gram–Schmidt exponent belongs to the i-th state. For a diagonal linear flow the
    // frame never mixes, so the channel exponents are the diagonal, in state order, while
    // the spectrum is the same numbers sorted.
    use tetherlyap_numerics::reference_systems::Linear;
    let sys = Linear {
        n: 3,
        a: vec![-1.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0, -0.2],
    };
    let cfg = SpectrumConfig {
        transient: 5.0,
        time: 50.0,
        tau: 0.5,
        align_during_transient: false,
        escape_radius: f64::INFINITY,
        ..Default::default()
    };
    let s = flow_spectrum(
        &sys,
        0.0,
        &[1.0, 1.0, 1.0],
        &cfg,
        &IntegratorConfig::Rk4 { dt: 0.01 },
        &mut (),
    )
    .unwrap();
    for (got, want) in s.unsorted.iter().zip([-1.0, 0.5, -0.2]) {
        assert!((got - want).abs() < 1e-9, "{:?}", s.unsorted);
    }
    assert!((s.exponents[0] - 0.5).abs() < 1e-9 && (s.exponents[2] + 1.0).abs() < 1e-9);
    // With an aligning transient the frame turns towards the Oseledets directions: the
    // Gram–Schmidt order is then the sorted one.
    let aligned = flow_spectrum(
        &sys,
        0.0,
        &[1.0, 1.0, 1.0],
        &SpectrumConfig {
            align_during_transient: true,
            initial_frame: Some(vec![1.0, 1.0, 1.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0]),
            ..cfg
        },
        &IntegratorConfig::Rk4 { dt: 0.01 },
        &mut (),
    )
    .unwrap();
    assert!(
        (aligned.unsorted[0] - 0.5).abs() < 1e-4,
        "{:?}",
        aligned.unsorted
    );
}
