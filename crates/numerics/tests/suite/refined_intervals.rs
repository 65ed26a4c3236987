//! A frame that degenerates within one re-orthonormalisation interval (`R_jj` rounding to
//! zero) is integrated again with the interval cut finer (`engine/refine.rs`): the
//! exponents of linear flows with a fast decay then match the closed form of the
//! integrator's own multipliers, and the same run at a short interval (never cut).

use tetherlyap_numerics::reference_systems::Linear;
use tetherlyap_numerics::{
    IntegratorConfig, Map, NumericalError, Scalar, SpectrumConfig, Window, flow_spectrum,
    flow_windows, map_spectrum,
};

/// RK4's multiplier over one step `h` on `ẋ = a x`: `1 + z + z²/2 + z³/6 + z⁴/24`, `z = h a`.
fn rk4_multiplier(h: f64, a: f64) -> f64 {
    let z = h * a;
    1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0
}

fn cfg(tau: f64) -> SpectrumConfig {
    SpectrumConfig {
        transient: 0.0,
        time: 4.0,
        tau,
        align_during_transient: false,
        ..Default::default()
    }
}

/// `ẋ = A x` with a decay of 5000/s: over 1 s it contracts the frame by `e^{-5000}`, below
/// the smallest double, so an uncut interval of 1 s has `R_22 = 0`. A diagonal `A` and a
/// non-normal one (a position and a velocity under a 5000/s friction, as a node on the
/// ground: `ẋ = v`, `v̇ = −5000 v`).
fn systems() -> [(Linear, [f64; 2]); 2] {
    [
        (
            Linear {
                n: 2,
                a: vec![-1.0, 0.0, 0.0, -5000.0],
            },
            [-1.0, -5000.0],
        ),
        (
            Linear {
                n: 2,
                a: vec![0.0, 1.0, 0.0, -5000.0],
            },
            [0.0, -5000.0],
        ),
    ]
}

#[test]
fn a_frame_contracted_past_double_precision_is_cut_finer_and_matches_the_closed_form() {
    let dt = 1e-4;
    let integ = IntegratorConfig::Rk4 { dt };
    for (sys, rates) in systems() {
        let long = flow_spectrum(&sys, 0.0, &[1.0, 1.0], &cfg(1.0), &integ, &mut ()).unwrap();
        let short = flow_spectrum(&sys, 0.0, &[1.0, 1.0], &cfg(0.05), &integ, &mut ()).unwrap();
        // The integrator's exponents: ln|R(h a)|/h, exactly what the QR method measures.
        let want: Vec<f64> = rates
            .iter()
            .map(|&a| rk4_multiplier(dt, a).ln() / dt)
            .collect();
        for (s, label) in [(&long, "τ = 1"), (&short, "τ = 0.05")] {
            for (got, want) in s.exponents.iter().zip(&want) {
                assert!(
                    (got - want).abs() < 1e-9 * (1.0 + want.abs()),
                    "{label}: {:?} vs {want:?}",
                    s.exponents
                );
            }
            // Liouville: the sum is the trace of A.
            assert!((s.sum - want.iter().sum::<f64>()).abs() < 1e-9 * 5000.0);
        }
        // Four intervals of 1 s each, cut into pieces: the accumulation is per interval.
        assert_eq!(long.intervals, 4);
        assert_eq!(long.steps, 40_000);
    }
}

#[test]
fn windows_and_an_adaptive_integrator_cut_their_intervals_too() {
    let dopri = IntegratorConfig::Dopri5 {
        rtol: 1e-10,
        atol: 1e-12,
        h_max: f64::INFINITY,
    };
    for (sys, rates) in systems() {
        // Windows of 4 s and 2 s at τ = 1 s, RK4 at 1e-4 s: the closed form as above.
        let windows = [Window::new(0.0, 4.0), Window::new(1.0, 3.0)];
        let spectra = flow_windows(
            &sys,
            0.0,
            &[1.0, 1.0],
            &windows,
            &cfg(1.0),
            &IntegratorConfig::Rk4 { dt: 1e-4 },
            &mut (),
        )
        .unwrap();
        let want: Vec<f64> = rates
            .iter()
            .map(|&a| rk4_multiplier(1e-4, a).ln() / 1e-4)
            .collect();
        for s in &spectra {
            for (got, want) in s.exponents.iter().zip(&want) {
                assert!(
                    (got - want).abs() < 1e-9 * (1.0 + want.abs()),
                    "{:?}",
                    s.exponents
                );
            }
        }
        // Dormand–Prince follows e^{at} itself, to its tolerance.
        let s = flow_spectrum(&sys, 0.0, &[1.0, 1.0], &cfg(1.0), &dopri, &mut ()).unwrap();
        for (got, want) in s.exponents.iter().zip(rates) {
            assert!(
                (got - want).abs() < 1e-5 * (1.0 + want.abs()),
                "{:?}",
                s.exponents
            );
        }
    }
}

/// `x ↦ (x/2, 10⁻¹⁶¹ y)`: over an interval of two iterations the frame's second column
/// shrinks to 10⁻³²², a subnormal double that keeps two significant bits of it.
struct Crushing;

impl Map for Crushing {
    fn dim(&self) -> usize {
        2
    }
    fn next<T: Scalar>(&self, _n: u64, x: &[T], out: &mut [T]) {
        out[0] = x[0] * 0.5;
        out[1] = x[1] * 1e-161;
    }
}

#[test]
fn a_subnormal_diagonal_is_a_degenerate_frame_where_intervals_are_not_cut() {
    // A map's interval is its iterations: it is not cut, and a subnormal R_22 (whose
    // logarithm would be rounding) stops the run with the time and the column.
    let c = SpectrumConfig {
        transient: 0.0,
        time: 10.0,
        tau: 2.0,
        align_during_transient: false,
        ..Default::default()
    };
    let e = map_spectrum(&Crushing, 0, &[1.0, 1.0], &c, &mut ()).unwrap_err();
    match e.error {
        NumericalError::TangentDegenerate {
            t, index, length, ..
        } => {
            assert_eq!((t, index), (2.0, 1), "{e}");
            assert!(length > 0.0 && length < f64::MIN_POSITIVE, "{length:e}");
        }
        other => panic!("{other}"),
    }
    // One iteration per interval keeps R_22 = 10⁻¹⁶¹, normal: the exponents are exact.
    let s = map_spectrum(
        &Crushing,
        0,
        &[1.0, 1.0],
        &SpectrumConfig { tau: 1.0, ..c },
        &mut (),
    )
    .unwrap();
    assert!(
        (s.exponents[0] - 0.5f64.ln()).abs() < 1e-12,
        "{:?}",
        s.exponents
    );
    assert!(
        (s.exponents[1] - 1e-161f64.ln()).abs() < 1e-9,
        "{:?}",
        s.exponents
    );
}
