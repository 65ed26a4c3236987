//! Covariant Lyapunov vectors against closed forms, published spectra, the flow
//! direction, the covariance property by an independent integrator, and hostile input.

use tetherlyap_numerics::clv::ClvConfig;
use tetherlyap_numerics::reference_systems::{Henon, Linear, Lorenz, Lorenz96};
use tetherlyap_numerics::{
    Flow, IntegratorConfig, Map, NumericalError, RhsError, Scalar, SpectrumConfig, flow_clv,
    map_clv,
};

fn config(transient: f64, time: f64, tau: f64) -> ClvConfig {
    ClvConfig {
        spectrum: SpectrumConfig {
            transient,
            time,
            tau,
            ..SpectrumConfig::default()
        },
        vectors: true,
        ..ClvConfig::default()
    }
}

/// The unsigned angle between two vectors (radians).
/// The unsigned angle between two vectors (radians), accurate when small:
/// `2 asin(|û ∓ ŵ| / 2)`.
fn angle(u: &[f64], w: &[f64]) -> f64 {
    let dot: f64 = u.iter().zip(w).map(|(a, b)| a * b).sum();
    let nu = u.iter().map(|a| a * a).sum::<f64>().sqrt();
    let nw = w.iter().map(|a| a * a).sum::<f64>().sqrt();
    let s = dot.signum();
    let d: f64 = u
        .iter()
        .zip(w)
        .map(|(a, b)| (a / nu - s * b / nw).powi(2))
        .sum();
    2.0 * (d.sqrt() / 2.0).min(1.0).asin()
}

fn vector(clv: &tetherlyap_numerics::Clv, row: usize, i: usize) -> &[f64] {
    let (n, k) = (clv.n, clv.k);
    &clv.rows.vectors[row * n * k + i * n..row * n * k + (i + 1) * n]
}

#[test]
fn a_non_normal_linear_flow_has_its_eigenvectors_as_clvs_where_gram_schmidt_has_not() {
    // ẋ = −x + 5y, ẏ = −2y: eigenvalue −1 along (1, 0), −2 along (5, −1).
    let sys = Linear {
        n: 2,
        a: vec![-1.0, 5.0, 0.0, -2.0],
    };
    let mut cfg = config(80.0, 20.0, 0.1);
    // The vectors converge like e^{-(λ1 - λ2) s} = e^{-s} over a span s.
    cfg.backward = Some(40.0);
    let clv = flow_clv(
        &sys,
        0.0,
        &[1.0, 1.0],
        &cfg,
        &IntegratorConfig::Rk4 { dt: 0.01 },
        &mut (),
    )
    .unwrap();
    assert!(clv.complete);
    for row in 0..clv.rows.len() {
        let a1 = angle(vector(&clv, row, 0), &[1.0, 0.0]);
        let a2 = angle(vector(&clv, row, 1), &[5.0, -1.0]);
        assert!(a1 < 1e-10 && a2 < 1e-10, "row {row}: {a1:e} {a2:e}");
    }
    // The Gram–Schmidt second vector is (0, 1), far from the eigenvector.
    assert!(angle(&[0.0, 1.0], &[5.0, -1.0]) > 1.0);
    // RK4's growth factor per step misses e^{λh} by (λh)^5/120: 2.7e-9 per unit time.
    assert!((clv.exponents[0] + 1.0).abs() < 1e-8, "{:?}", clv.exponents);
    assert!((clv.exponents[1] + 2.0).abs() < 1e-8, "{:?}", clv.exponents);
    // Two vectors at a constant angle: the pair's summary is that angle.
    let want = angle(&[1.0, 0.0], &[5.0, -1.0]);
    let pair = clv.angles.pairs[0].summary;
    assert!((pair.min - want).abs() < 1e-6 && (pair.mean - want).abs() < 1e-6);
    assert!(clv.convergence.worst < 1e-9, "{:?}", clv.convergence);
}

#[test]
fn lorenz_clvs_are_the_flow_direction_covariant_and_pseudo_hyperbolic() {
    let sys = Lorenz::default();
    let dt = 0.001;
    let cfg = config(40.0, 20.0, 0.01);
    let clv = flow_clv(
        &sys,
        0.0,
        &[1.0, 1.0, 20.0],
        &cfg,
        &IntegratorConfig::Rk4 { dt },
        &mut (),
    )
    .unwrap();
    assert_eq!((clv.forward_span, clv.backward_span), (20.0, 20.0));
    let mut worst_flow = 0.0f64;
    let mut worst_cov = 0.0f64;
    for row in 0..clv.rows.len() {
        let x = &clv.rows.states[row * 3..row * 3 + 3];
        let mut f = [0.0; 3];
        sys.rhs(0.0, x, &mut f).unwrap();
        worst_flow = worst_flow.max(angle(vector(&clv, row, 1), &f));
        if row + 1 < clv.rows.len() && row % 50 == 0 {
            // Covariance: carry v_i over one interval by central differences of the flow,
            // integrated state-only at a hundredth of the step by our RK4's formula
            // written here again.
            for i in 0..3 {
                let v = vector(&clv, row, i);
                let eps = 1e-6;
                let plus: Vec<f64> = x.iter().zip(v).map(|(a, b)| a + eps * b).collect();
                let minus: Vec<f64> = x.iter().zip(v).map(|(a, b)| a - eps * b).collect();
                let (p, m) = (flow_by_hand(&plus, 0.01), flow_by_hand(&minus, 0.01));
                let moved: Vec<f64> = p.iter().zip(&m).map(|(a, b)| a - b).collect();
                worst_cov = worst_cov.max(angle(&moved, vector(&clv, row + 1, i)));
            }
        }
    }
    assert!(worst_flow < 1e-6, "v2 against f(x): {worst_flow:e}");
    assert!(worst_cov < 1e-6, "covariance: {worst_cov:e}");
    assert_eq!(clv.angles.split, 2, "{:?}", clv.gram_schmidt);
    let sub = clv.angles.subspace.unwrap();
    assert!(sub.min > 0.05, "span(v1, v2) and v3 come close: {sub:?}");
    assert!(clv.convergence.worst < 1e-8, "{:?}", clv.convergence);
}

/// Lorenz's flow over `time` by classic RK4 at `time / 100`, written out here.
fn flow_by_hand(x0: &[f64], time: f64) -> Vec<f64> {
    let f = |s: &[f64]| {
        let (x, y, z) = (s[0], s[1], s[2]);
        [10.0 * (y - x), x * (28.0 - z) - y, x * y - 8.0 / 3.0 * z]
    };
    let h = time / 100.0;
    let mut s = [x0[0], x0[1], x0[2]];
    for _ in 0..100 {
        let k1 = f(&s);
        let a: Vec<f64> = (0..3).map(|i| s[i] + 0.5 * h * k1[i]).collect();
        let k2 = f(&a);
        let b: Vec<f64> = (0..3).map(|i| s[i] + 0.5 * h * k2[i]).collect();
        let k3 = f(&b);
        let c: Vec<f64> = (0..3).map(|i| s[i] + h * k3[i]).collect();
        let k4 = f(&c);
        for i in 0..3 {
            s[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    s.to_vec()
}

#[test]
fn lorenz_covariant_exponents_over_1e4_are_the_published_spectrum() {
    let cfg = ClvConfig {
        spectrum: SpectrumConfig {
            transient: 100.0,
            time: 1e4,
            tau: 0.1,
            ..SpectrumConfig::default()
        },
        ..ClvConfig::default()
    };
    let clv = flow_clv(
        &Lorenz::default(),
        0.0,
        &[1.0, 1.0, 20.0],
        &cfg,
        &IntegratorConfig::Rk4 { dt: 0.01 },
        &mut (),
    )
    .unwrap();
    // Viswanath (1998).
    let published = [0.9056, 0.0, -14.5723];
    for (c, p) in clv.exponents.iter().zip(published) {
        assert!((c - p).abs() < 1e-2, "{:?}", clv.exponents);
    }
    assert!(clv.rows.vectors.is_empty(), "vectors only when asked for");
}

#[test]
fn henon_clvs_are_carried_by_the_jacobian_sum_to_ln_b_and_touch() {
    let sys = Henon::default();
    let cfg = ClvConfig {
        spectrum: SpectrumConfig {
            transient: 200.0,
            time: 1e5,
            tau: 1.0,
            ..SpectrumConfig::default()
        },
        vectors: true,
        ..ClvConfig::default()
    };
    let clv = map_clv(&sys, 0, &[0.1, 0.1], &cfg, &mut ()).unwrap();
    assert_eq!(clv.rows.len(), 100_001);
    let (mut worst, mut at) = (0.0f64, 0);
    for row in 0..clv.rows.len() - 1 {
        let x = &clv.rows.states[row * 2..row * 2 + 2];
        // Rounding is amplified where the two vectors nearly touch: scale by their angle.
        let apart = angle(vector(&clv, row, 0), vector(&clv, row, 1));
        for i in 0..2 {
            let v = vector(&clv, row, i);
            // The Hénon Jacobian by hand: [[−2 a x, 1], [b, 0]].
            let jv = [-2.0 * 1.4 * x[0] * v[0] + v[1], 0.3 * v[0]];
            let e = angle(&jv, vector(&clv, row + 1, i)) * apart.min(1.0);
            if e > worst {
                (worst, at) = (e, row);
            }
        }
    }
    assert!(
        worst < 1e-13,
        "J v_i(n) against v_i(n+1), times their angle: {worst:e} at {at}"
    );
    let sum: f64 = clv.exponents.iter().sum();
    assert!((sum - 0.3f64.ln()).abs() < 1e-3, "{sum} against ln 0.3");
    let pair = clv.angles.pairs[0].summary;
    assert!(
        pair.min < 1e-3,
        "no near-tangency in 1e5 iterates: {pair:?}"
    );
    assert_eq!(clv.angles.split, 1);
    // With K = 2 the subspace angle is the pair angle (kept as f32 for its percentiles).
    let sub = clv.angles.subspace.unwrap();
    assert!(
        (sub.min - pair.min).abs() < 1e-6 * pair.min,
        "{sub:?} {pair:?}"
    );
}

#[test]
fn the_same_seed_gives_the_same_vectors_and_another_seed_the_same_directions() {
    // Spans of 40: the start's memory fades like e^{-0.9 · 40} at least.
    let mut cfg = config(80.0, 10.0, 0.05);
    let run = |cfg: &ClvConfig| {
        flow_clv(
            &Lorenz::default(),
            0.0,
            &[1.0, 1.0, 20.0],
            cfg,
            &IntegratorConfig::Rk4 { dt: 0.005 },
            &mut (),
        )
        .unwrap()
    };
    let a = run(&cfg);
    assert_eq!(a, run(&cfg));
    cfg.seed = 99;
    let b = run(&cfg);
    let mid = a.rows.len() / 2;
    for i in 0..3 {
        assert!(angle(vector(&a, mid, i), vector(&b, mid, i)) < 1e-10);
    }
}

#[test]
fn fewer_vectors_than_states_are_the_leading_clvs() {
    let sys = Lorenz::default();
    let full = flow_clv(
        &sys,
        0.0,
        &[1.0, 1.0, 20.0],
        &config(80.0, 10.0, 0.01),
        &IntegratorConfig::Rk4 { dt: 0.002 },
        &mut (),
    )
    .unwrap();
    let mut cfg = config(80.0, 10.0, 0.01);
    cfg.spectrum.exponents = Some(2);
    let two = flow_clv(
        &sys,
        0.0,
        &[1.0, 1.0, 20.0],
        &cfg,
        &IntegratorConfig::Rk4 { dt: 0.002 },
        &mut (),
    )
    .unwrap();
    assert_eq!(two.k, 2);
    for row in (0..full.rows.len()).step_by(97) {
        for i in 0..2 {
            let a = angle(vector(&full, row, i), vector(&two, row, i));
            assert!(a < 1e-7, "row {row} v{}: {a:e}", i + 1);
        }
    }
}

/// `ẋ = x`: leaves `|x| ≤ e^12` at `t = 12`.
struct Growth;
impl Flow for Growth {
    fn dim(&self) -> usize {
        2
    }
    fn rhs<T: Scalar>(&self, _t: f64, x: &[T], d: &mut [T]) -> Result<(), RhsError> {
        d[0] = x[0];
        d[1] = -x[1];
        Ok(())
    }
}

#[test]
fn hostile_settings_are_refused_before_running() {
    let sys = Lorenz::default();
    let rk4 = IntegratorConfig::Rk4 { dt: 0.01 };
    let x0 = [1.0, 1.0, 20.0];
    let mut cfg = config(10.0, 10.0, 0.1);
    cfg.spectrum.exponents = Some(4);
    let e = flow_clv(&sys, 0.0, &x0, &cfg, &rk4, &mut ()).unwrap_err();
    assert!(
        matches!(e.error, NumericalError::ExponentCount { k: 4, n: 3 }),
        "{e}"
    );
    let mut cfg = config(10.0, 10.0, 0.1);
    cfg.forward = Some(11.0);
    let e = flow_clv(&sys, 0.0, &x0, &cfg, &rk4, &mut ()).unwrap_err();
    assert!(e.to_string().contains("forward span"), "{e}");
    let mut cfg = config(10.0, 10.0, 0.1);
    cfg.backward = Some(-1.0);
    let e = flow_clv(&sys, 0.0, &x0, &cfg, &rk4, &mut ()).unwrap_err();
    assert!(e.to_string().contains("backward span"), "{e}");
    let cfg = config(10.0, 0.01, 0.1);
    let e = flow_clv(&sys, 0.0, &x0, &cfg, &rk4, &mut ()).unwrap_err();
    assert!(
        matches!(e.error, NumericalError::TimeTooShort { .. }),
        "{e}"
    );
    // 100 states, all vectors, 1.2e5 intervals: 4.8 GB of R factors.
    let big = Linear {
        n: 100,
        a: (0..10_000)
            .map(|i| if i % 101 == 0 { -1.0 } else { 0.0 })
            .collect(),
    };
    let mut cfg = config(0.0, 1.2e4, 0.1);
    cfg.backward = Some(0.0);
    let e = flow_clv(&big, 0.0, &[1.0; 100], &cfg, &rk4, &mut ()).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("max_memory") && msg.contains("GB"), "{msg}");
    assert!(e.partial.is_none());
}

#[test]
fn a_blow_up_in_the_backward_span_keeps_the_window_and_names_the_time() {
    let mut cfg = config(20.0, 6.0, 0.1);
    cfg.backward = Some(5.0);
    cfg.spectrum.escape_radius = 30f64.exp();
    // Window [20, 26]; the run to 26 + 2 * 5 = 36 leaves at t = 30.
    let e = flow_clv(
        &Growth,
        0.0,
        &[1.0, 1.0],
        &cfg,
        &IntegratorConfig::Rk4 { dt: 0.01 },
        &mut (),
    )
    .unwrap_err();
    let (t, _) = e.error.time_and_state().expect("a time");
    assert!((29.9..=30.11).contains(&t), "{e}");
    let p = e.partial.expect("the finished window");
    assert!(!p.complete);
    assert_eq!(p.window, [20.0, 26.0]);
    // The intervals finished after the window, up to the escape.
    let finished = (t - 26.0) / 0.1;
    assert!(
        (p.backward_span / 0.1 - finished.floor()).abs() < 1e-6,
        "{}",
        p.backward_span
    );
    // v2 is converged at the window's end to e^{-2 · 4} only: the check says so.
    assert!(
        (p.exponents[0] - 1.0).abs() < 1e-9 && (p.exponents[1] + 1.0).abs() < 1e-4,
        "{p:?}"
    );
    assert!(
        p.convergence.end[1] > 1e-5,
        "the check says so: {:?}",
        p.convergence
    );
    // A blow-up inside the window keeps the part before it.
    let mut cfg = config(20.0, 12.0, 0.1);
    cfg.spectrum.escape_radius = 30f64.exp();
    let e = flow_clv(
        &Growth,
        0.0,
        &[1.0, 1.0],
        &cfg,
        &IntegratorConfig::Rk4 { dt: 0.01 },
        &mut (),
    )
    .unwrap_err();
    let p = e.partial.expect("the window's first part");
    assert!((29.8..=30.01).contains(&p.window[1]), "{:?}", p.window);
    assert_eq!(p.backward_span, 0.0);
}

#[test]
fn a_map_that_blows_up_before_the_window_keeps_nothing() {
    struct Doubling;
    impl Map for Doubling {
        fn dim(&self) -> usize {
            1
        }
        fn next<T: Scalar>(&self, _n: u64, x: &[T], out: &mut [T]) {
            out[0] = x[0] * 2.0;
        }
    }
    let mut cfg = config(100.0, 10.0, 1.0);
    cfg.spectrum.escape_radius = 1e6;
    let e = map_clv(&Doubling, 0, &[1.0], &cfg, &mut ()).unwrap_err();
    assert!(matches!(e.error, NumericalError::Escaped { .. }), "{e}");
    assert!(e.partial.is_none());
}

#[test]
fn lorenz96_covariant_exponents_sum_to_minus_n() {
    // trace J = −N everywhere, so every volume shrinks like e^{−N t}: the covariant
    // exponents of a long window sum to −N up to the log of the edges' volumes over T.
    let sys = Lorenz96 {
        n: 10,
        forcing: 8.0,
    };
    let mut x0 = vec![8.0; 10];
    x0[0] += 0.01;
    let cfg = config(40.0, 400.0, 0.05);
    let clv = flow_clv(
        &sys,
        0.0,
        &x0,
        &cfg,
        &IntegratorConfig::Rk4 { dt: 0.01 },
        &mut (),
    )
    .unwrap();
    let sum: f64 = clv.exponents.iter().sum();
    assert!((sum + 10.0).abs() < 0.05, "{sum} {:?}", clv.exponents);
    let gs: f64 = clv.gram_schmidt.iter().sum();
    // RK4 at dt = 0.01 misses the volume contraction by 6.5e-6.
    assert!((gs + 10.0).abs() < 1e-4, "Gram–Schmidt sum {gs}");
    assert!(
        clv.exponents[0] > 0.5,
        "chaotic at F = 8: {:?}",
        clv.exponents
    );
}
