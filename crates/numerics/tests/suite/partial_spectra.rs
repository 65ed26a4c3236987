//! Issue 29, item 2: a partial spectrum (`k < n`) gives the `k` largest exponents, whatever
//! invariant coordinate subspaces the system has: it starts from a seeded random
//! orthonormal frame, not from the first `k` unit vectors.

use tetherlyap_numerics::reference_systems::{Linear, Lorenz};
use tetherlyap_numerics::{
    FrameUsed, InitialFrame, IntegratorConfig, Map, Scalar, SpectrumConfig, Window, flow_spectrum,
    flow_windows, map_spectrum,
};

/// `ẋ = diag(−1, −0.5, 0.3) x`: decoupled, its largest exponent in the last coordinate.
fn decoupled() -> Linear {
    Linear {
        n: 3,
        a: vec![-1.0, 0.0, 0.0, 0.0, -0.5, 0.0, 0.0, 0.0, 0.3],
    }
}

fn cfg(k: usize, transient: f64) -> SpectrumConfig {
    SpectrumConfig {
        transient,
        time: 40.0,
        tau: 0.5,
        exponents: Some(k),
        escape_radius: f64::INFINITY,
        ..Default::default()
    }
}

const RK4: IntegratorConfig = IntegratorConfig::Rk4 { dt: 0.01 };

#[test]
fn item_2_a_partial_spectrum_finds_the_largest_exponent_in_the_last_coordinate() {
    let sys = decoupled();
    let x0 = [1.0, 1.0, 1.0];
    for transient in [0.0, 10.0] {
        let one = flow_spectrum(&sys, 0.0, &x0, &cfg(1, transient), &RK4, &mut ()).unwrap();
        assert_eq!(one.frame, FrameUsed::Random { seed: 1 });
        // Without a transient the random vector's initial projection costs ln|cos|/T.
        let tol = if transient > 0.0 { 1e-6 } else { 0.1 };
        assert!(
            (one.exponents[0] - 0.3).abs() < tol,
            "transient {transient}: {:?}",
            one.exponents
        );
        let two = flow_spectrum(&sys, 0.0, &x0, &cfg(2, transient), &RK4, &mut ()).unwrap();
        assert!(
            (two.exponents[0] - 0.3).abs() < tol && (two.exponents[1] + 0.5).abs() < tol,
            "{:?}",
            two.exponents
        );
    }
    // The identity frame, asked for, gives the first coordinate's exponent: what a partial
    // spectrum returned before.
    let identity = flow_spectrum(
        &sys,
        0.0,
        &x0,
        &SpectrumConfig {
            initial_frame: InitialFrame::Identity,
            ..cfg(1, 10.0)
        },
        &RK4,
        &mut (),
    )
    .unwrap();
    assert!((identity.exponents[0] + 1.0).abs() < 1e-6);
    assert_eq!(identity.frame, FrameUsed::Identity);
    // A full spectrum keeps the identity frame (its sorted spectrum does not depend on it).
    let full = flow_spectrum(&sys, 0.0, &x0, &cfg(3, 10.0), &RK4, &mut ()).unwrap();
    assert_eq!(full.frame, FrameUsed::Identity);
    for (got, want) in full.exponents.iter().zip([0.3, -0.5, -1.0]) {
        assert!((got - want).abs() < 1e-6, "{:?}", full.exponents);
    }
}

#[test]
fn item_2_a_window_of_a_partial_run_finds_it_too_and_aligns_before_its_start() {
    let sys = decoupled();
    let c = SpectrumConfig {
        exponents: Some(1),
        ..cfg(1, 0.0)
    };
    let windows = [
        Window::new(0.0, 20.0),
        Window::new(10.0, 20.0).aligned_from(0.0),
        Window::new(10.0, 20.0).with_frame(InitialFrame::Identity),
    ];
    let s = flow_windows(&sys, 0.0, &[1.0; 3], &windows, &c, &RK4, &mut ()).unwrap();
    assert!(
        (s[0].exponents[0] - 0.3).abs() < 0.2,
        "{:?}",
        s[0].exponents
    );
    // Aligned for 10 s before the window, the random vector has turned onto the last axis
    // (its other components shrank by e^{-8}): the window's exponent is exact.
    assert!(
        (s[1].exponents[0] - 0.3).abs() < 1e-3,
        "{:?}",
        s[1].exponents
    );
    assert!(
        (s[2].exponents[0] + 1.0).abs() < 1e-6,
        "{:?}",
        s[2].exponents
    );
    assert_eq!(s[2].frame, FrameUsed::Identity);
    // The aligned window accumulates over its own 10 s only.
    assert!((s[1].time - 10.0).abs() < 1e-9 && s[1].intervals == 20);
}

/// `x ↦ diag(0.5, 0.8, 2) x`: a map with its largest exponent (ln 2) in the last coordinate.
struct DecoupledMap;

impl Map for DecoupledMap {
    fn dim(&self) -> usize {
        3
    }
    fn next<T: Scalar>(&self, _n: u64, x: &[T], out: &mut [T]) {
        // From the fixed point 0 the state stays there; the tangent map is the diagonal.
        out[0] = x[0] * 0.5;
        out[1] = x[1] * 0.8;
        out[2] = x[2] * 2.0;
    }
}

#[test]
fn item_2_a_partial_spectrum_of_a_map_finds_it_too() {
    let c = SpectrumConfig {
        transient: 10.0,
        time: 100.0,
        tau: 1.0,
        exponents: Some(1),
        escape_radius: f64::INFINITY,
        ..Default::default()
    };
    let s = map_spectrum(&DecoupledMap, 0, &[0.0; 3], &c, &mut ()).unwrap();
    assert!(
        (s.exponents[0] - 2f64.ln()).abs() < 1e-6,
        "{:?}",
        s.exponents
    );
}

#[test]
fn item_2_on_lorenz_the_leading_k_of_every_k_agree_with_the_full_spectrum() {
    let c = |k| SpectrumConfig {
        transient: 100.0,
        time: 2000.0,
        tau: 0.1,
        exponents: Some(k),
        ..Default::default()
    };
    let run = |k| flow_spectrum(&Lorenz::default(), 0.0, &[1.0; 3], &c(k), &RK4, &mut ()).unwrap();
    let full = run(3);
    for k in 1..3 {
        let part = run(k);
        for i in 0..k {
            let se = part.stderr[i].hypot(full.stderr[i]);
            assert!(
                (part.exponents[i] - full.exponents[i]).abs() <= se,
                "K = {k}, λ{}: {} vs {} (s.e. {se})",
                i + 1,
                part.exponents[i],
                full.exponents[i]
            );
        }
    }
}
