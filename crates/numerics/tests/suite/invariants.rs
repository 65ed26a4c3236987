//! Invariants that hold for every system: a non-autonomous flow's exponent equals the time
//! average of its growth rate, the sum equals the mean trace, and a Hamiltonian spectrum
//! comes in ± pairs.

use tetherlyap_numerics::expr::{ExprSystem, SystemKind};
use tetherlyap_numerics::{
    Flow, InitialFrame, IntegratorConfig, RhsError, Scalar, SpectrumConfig, flow_spectrum,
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

/// `ẋ = −x³`, `ẏ = y cos t`, `ż = x − z`: trace J = −3x² + cos t − 1 changes with the
/// state and the time, and along `x(t) = x₀/√(1 + 2x₀²t)` its integral is closed,
/// `∫₀ᵀ trace J dt = −(3/2) ln(1 + 2x₀²T) + sin T − T` — which is also `ln det Φ(T)`
/// (Liouville), so `T·Σλ` must equal it too. Three states: RK4 takes the fixed-size path.
struct Drift;

impl Flow for Drift {
    fn dim(&self) -> usize {
        3
    }
    fn rhs<T: Scalar>(&self, t: f64, x: &[T], dx: &mut [T]) -> Result<(), RhsError> {
        dx[0] = -(x[0] * x[0] * x[0]);
        dx[1] = x[1] * t.cos();
        dx[2] = x[0] - x[2];
        Ok(())
    }
}

#[test]
fn the_trace_integral_is_the_closed_form_for_every_number_of_steps_between_qrs() {
    let (x0, time) = (1.0, 4.2);
    let exact = -1.5 * (1.0 + 2.0 * x0 * x0 * time).ln() + time.sin() - time;
    // The errors of T·mean_trace and T·Σλ with m RK4 steps of dt per QR interval.
    let errors = |m: u32, dt: f64| {
        let cfg = SpectrumConfig {
            transient: 0.0,
            time,
            tau: dt * f64::from(m),
            escape_radius: f64::INFINITY,
            ..Default::default()
        };
        let integ = IntegratorConfig::Rk4 { dt };
        let s = flow_spectrum(&Drift, 0.0, &[x0, 1.0, 1.0], &cfg, &integ, &mut ()).unwrap();
        assert_eq!(
            s.steps,
            (time / dt).round() as u64,
            "{m} steps per interval"
        );
        (
            s.mean_trace.unwrap() * s.time - exact,
            s.sum * s.time - exact,
        )
    };
    // 1 step per QR interval (RK4's own weights on the trace), 2 and 4 (Simpson's rule over
    // the step points), 3, 5 and 7 (with the 3/8 rule on the last three), 10.
    for m in [1, 2, 3, 4, 5, 7, 10] {
        let (trace, sum) = errors(m, 0.01);
        // Simpson's rule at the step misses by about 1e-8 here, a second-order rule by 1e-4.
        assert!(trace.abs() < 5e-8, "m = {m}: trace off by {trace:e}");
        assert!(sum.abs() < 5e-9, "m = {m}: sum off by {sum:e}");
        // Fourth order: half the step, a sixteenth of the error.
        let (half, _) = errors(m, 0.005);
        let ratio = trace / half;
        assert!(
            (12.0..20.0).contains(&ratio),
            "m = {m}: error ratio {ratio}"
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
    // docs/numerics.md: with the identity as initial frame and no aligning transient, the i-th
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
            initial_frame: InitialFrame::Given(vec![1.0, 1.0, 1.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0]),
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
