//! Several windows along one trajectory (`flow_windows`): each window's exponents against
//! closed forms, Liouville's sum rule and its tiling, a run of its own, and the edges (a
//! failure midway, an interruption, bad windows, a gap between windows).

use tetherlyap_numerics::reference_systems::{Linear, Lorenz, Rossler};
use tetherlyap_numerics::{
    Flow, IntegratorConfig, NumericalError, Observer, RhsError, Scalar, Spectrum, SpectrumConfig,
    Window, WindowsFailure, flow_spectrum, flow_windows,
};

fn cfg(k: Option<usize>) -> SpectrumConfig {
    SpectrumConfig {
        transient: 0.0,
        tau: 0.1,
        exponents: k,
        align_during_transient: false,
        ..Default::default()
    }
}

/// The windows of a Lorenz run from `x0` with `k` exponents.
fn lorenz(
    windows: &[Window],
    x0: [f64; 3],
    k: Option<usize>,
    integ: IntegratorConfig,
    obs: &mut dyn Observer,
) -> Result<Vec<Spectrum>, WindowsFailure> {
    flow_windows(&Lorenz::default(), 0.0, &x0, windows, &cfg(k), &integ, obs)
}

fn w(start: f64, end: f64) -> Window {
    Window::new(start, end)
}

const INTEGRATORS: [IntegratorConfig; 3] = [
    IntegratorConfig::Rk4 { dt: 0.01 },
    IntegratorConfig::Sdirk2 { dt: 0.002 },
    IntegratorConfig::Dopri5 {
        rtol: 1e-10,
        atol: 1e-12,
        h_max: f64::INFINITY,
    },
];

#[test]
fn every_window_of_a_normal_linear_flow_has_the_eigenvalues_real_parts() {
    // A decaying rotation (−0.1 ± 2i) beside a decay (−0.5): e^{At} is a scaled rotation on
    // the first block, so over any window, from any frame, the exponents are exactly
    // −0.1, −0.1, −0.5, and the mean trace is trace A = −0.7.
    let sys = Linear {
        n: 3,
        a: vec![-0.1, 2.0, 0.0, -2.0, -0.1, 0.0, 0.0, 0.0, -0.5],
    };
    let windows = [w(0.0, 3.0), w(0.0, 1.5), w(1.5, 3.0), w(0.73, 2.41)];
    for integ in INTEGRATORS {
        let spectra = flow_windows(
            &sys,
            0.0,
            &[1.0, 0.0, 1.0],
            &windows,
            &cfg(None),
            &integ,
            &mut (),
        )
        .unwrap();
        // SDIRK2 is second order: its discrete rotation decays by O((hω)³) per step.
        let tol = if matches!(integ, IntegratorConfig::Sdirk2 { .. }) {
            2e-4
        } else {
            1e-7
        };
        for (s, win) in spectra.iter().zip(&windows) {
            for (got, want) in s.exponents.iter().zip([-0.1, -0.1, -0.5]) {
                assert!(
                    (got - want).abs() < tol,
                    "{integ:?} {win:?}: {:?}",
                    s.exponents
                );
            }
            assert!((s.time - (win.end - win.start)).abs() < 1e-9, "{}", s.time);
            assert!((s.mean_trace.unwrap() + 0.7).abs() < 1e-12);
        }
    }
}

#[test]
fn windows_that_tile_a_window_carry_its_sum_of_exponents() {
    // Lorenz: trace J = −(σ + 1 + β) everywhere, so each window's sum is −41/3 to the
    // integration error; and the tiles' time-weighted sums add up to the whole window's
    // (each is ln |det| of the same discrete tangent maps) to rounding.
    let windows = [w(0.0, 200.0), w(0.0, 80.0), w(80.0, 200.0)];
    let integ = IntegratorConfig::Rk4 { dt: 0.005 };
    let on_attractor = [-4.9, -3.7, 24.7];
    let s = lorenz(&windows, on_attractor, None, integ, &mut ()).unwrap();
    for sp in &s {
        assert!((sp.sum + 41.0 / 3.0).abs() < 1e-4, "{}", sp.sum);
        assert!(sp.residual.unwrap().abs() < 1e-4);
    }
    let whole = 200.0 * s[0].sum;
    let tiles = 80.0 * s[1].sum + 120.0 * s[2].sum;
    assert!(
        (whole - tiles).abs() < 1e-9 * whole.abs(),
        "{whole} vs {tiles}"
    );
    // The whole window's positive exponent is Lorenz's (0.9056), loosely at 200 s.
    assert!(
        (s[0].exponents[0] - 0.9056).abs() < 0.1,
        "{:?}",
        s[0].exponents
    );
}

#[test]
fn a_window_is_a_run_of_its_own_from_the_trajectorys_state_at_its_start() {
    let sys = Lorenz::default();
    let integ = IntegratorConfig::Rk4 { dt: 0.005 };
    let x0 = [1.0, 1.0, 1.0];
    for k in [Some(2), None] {
        let windows = [w(0.0, 12.0), w(0.0, 5.0), w(5.0, 12.0)];
        let s = lorenz(&windows, x0, k, integ, &mut ()).unwrap();
        // The first window steps as a run of its own: the same numbers, bit for bit.
        let alone = |t0: f64, x: &[f64], time: f64| {
            let c = SpectrumConfig { time, ..cfg(k) };
            flow_spectrum(&sys, t0, x, &c, &integ, &mut ()).unwrap()
        };
        let first = alone(0.0, &x0, 12.0);
        assert_eq!(s[0].final_state, first.final_state);
        if k.is_some() {
            assert_eq!(s[0].exponents, first.exponents);
        } else {
            // A lone full frame of 3 takes the fixed-size path, whose frame arithmetic
            // (directional stages) rounds differently: the same to rounding.
            for (a, b) in s[0].exponents.iter().zip(&first.exponents) {
                assert!((a - b).abs() < 1e-12 * b.abs().max(1.0), "{a} vs {b}");
            }
        }
        // A window sharing the first one's start and frame: the same numbers, its time
        // summed from the shared QR times.
        let short = alone(0.0, &x0, 5.0);
        assert_eq!(s[1].final_state, short.final_state);
        for (a, b) in s[1].exponents.iter().zip(&short.exponents) {
            assert!((a - b).abs() < 1e-13 * b.abs().max(1.0), "{a} vs {b}");
        }
        // The later window: a run from the trajectory's state at 5 (its steps end at QR
        // times equal to rounding; chaos amplifies that over 7 s).
        let later = alone(5.0, &s[1].final_state, 7.0);
        for (a, b) in s[2].exponents.iter().zip(&later.exponents) {
            assert!(
                (a - b).abs() < 1e-8,
                "{:?} vs {:?}",
                s[2].exponents,
                later.exponents
            );
        }
    }
}

#[test]
fn a_gap_between_windows_moves_the_state_alone() {
    let integ = IntegratorConfig::Rk4 { dt: 0.005 };
    let windows = [w(0.0, 2.0), w(5.0, 7.0)];
    let s = lorenz(&windows, [1.0, 1.0, 1.0], None, integ, &mut ()).unwrap();
    assert_eq!(s.len(), 2);
    for sp in &s {
        assert!((sp.sum + 41.0 / 3.0).abs() < 1e-4, "{}", sp.sum);
        assert!((sp.time - 2.0).abs() < 1e-12);
    }
    assert!((s[1].final_time - 7.0).abs() < 1e-12);
}

/// `dx/dt = 1`, `dy/dt = −y`, defined only for `x < 0.955`.
struct Ramp;

impl Flow for Ramp {
    fn dim(&self) -> usize {
        2
    }
    fn rhs<T: Scalar>(&self, _t: f64, x: &[T], dx: &mut [T]) -> Result<(), RhsError> {
        if x[0].re() >= 0.955 {
            return Err(RhsError::new(std::io::Error::other("out of domain")));
        }
        dx[0] = T::from(1.0);
        dx[1] = -x[1];
        Ok(())
    }
}

#[test]
fn a_failure_midway_keeps_the_finished_windows_and_the_running_ones_so_far() {
    let windows = [w(0.0, 2.0), w(0.0, 0.5), w(0.6, 2.0), w(1.2, 2.0)];
    for integ in INTEGRATORS {
        let f = flow_windows(
            &Ramp,
            0.0,
            &[0.0, 1.0],
            &windows,
            &cfg(None),
            &integ,
            &mut (),
        )
        .unwrap_err();
        assert!(
            matches!(f.error, NumericalError::System { .. }),
            "{}",
            f.error
        );
        assert!(f.reached > 0.8 && f.reached < 0.955, "{}", f.reached);
        let (whole, done) = f.spectra[0].clone().expect("partial");
        assert!(
            !done && whole.time > 0.7 && whole.time < 0.955,
            "{}",
            whole.time
        );
        // dy/dt = −y: the exponents are 0 and −1 over any part.
        assert!(
            (whole.exponents[1] + 1.0).abs() < 1e-6,
            "{:?}",
            whole.exponents
        );
        // It ends where its last interval did, state and time together (x = t).
        assert_eq!(whole.final_time, f.reached);
        assert!(
            (whole.final_state[0] - whole.final_time).abs() < 1e-9,
            "{:?} at {}",
            whole.final_state,
            whole.final_time
        );
        let (short, done) = f.spectra[1].clone().expect("complete");
        assert!(done && (short.time - 0.5).abs() < 1e-12);
        let (late, done) = f.spectra[2].clone().expect("partial");
        assert!(
            !done && late.time > 0.1 && late.time < 0.36,
            "{}",
            late.time
        );
        assert!(f.spectra[3].is_none());
    }
}

struct StopAfter(usize);

impl Observer for StopAfter {
    fn interrupted(&mut self) -> bool {
        self.0 = self.0.saturating_sub(1);
        self.0 == 0
    }
}

#[test]
fn an_interruption_keeps_what_was_finished() {
    let integ = IntegratorConfig::Rk4 { dt: 0.01 };
    let windows = [w(0.0, 10.0), w(0.0, 1.0), w(9.0, 10.0)];
    let mut obs = StopAfter(30);
    let f = lorenz(&windows, [1.0, 1.0, 1.0], None, integ, &mut obs).unwrap_err();
    assert!(
        matches!(f.error, NumericalError::Interrupted { .. }),
        "{}",
        f.error
    );
    assert!(f.reached > 1.0 && f.reached < 9.0, "{}", f.reached);
    assert!(f.spectra[1].as_ref().is_some_and(|(_, done)| *done));
    assert!(
        f.spectra[0]
            .as_ref()
            .is_some_and(|(s, done)| !done && s.time > 1.0)
    );
    assert!(f.spectra[2].is_none());
}

#[test]
fn bad_windows_are_refused_before_the_run() {
    let sys = Lorenz::default();
    let integ = IntegratorConfig::Rk4 { dt: 0.01 };
    let x0 = [1.0, 1.0, 1.0];
    let run = |ws: &[Window]| flow_windows(&sys, 1.0, &x0, ws, &cfg(None), &integ, &mut ());
    let e = run(&[w(0.5, 3.0)]).unwrap_err();
    assert!(e.error.to_string().contains("window start"), "{}", e.error);
    assert!(e.spectra.iter().all(Option::is_none));
    let e = run(&[w(1.0, 3.0), w(2.0, 2.05)]).unwrap_err();
    assert!(
        matches!(e.error, NumericalError::TimeTooShort { .. }),
        "{}",
        e.error
    );
    let e = run(&[w(1.0, f64::NAN)]).unwrap_err();
    assert!(
        matches!(e.error, NumericalError::TimeTooShort { .. }),
        "{}",
        e.error
    );
    let e = run(&[w(f64::INFINITY, 3.0)]).unwrap_err();
    assert!(e.error.to_string().contains("window start"), "{}", e.error);
    assert!(run(&[]).unwrap().is_empty());
}

#[test]
fn windows_carry_their_own_mean_trace_where_the_trace_varies() {
    // Rössler: trace J = a + x − c changes along the orbit (from about −5.5 to +10 on the
    // attractor), so each window's sum of exponents is its own time average of the trace,
    // not a constant: the tiles' sums differ from each other, each equals its window's
    // mean trace to the integration error, and their time-weighted sums add up to the
    // whole window's to rounding.
    let windows = [w(0.0, 300.0), w(0.0, 130.0), w(130.0, 300.0)];
    let integ = IntegratorConfig::Rk4 { dt: 0.005 };
    let on_attractor = [1.0, -8.0, 0.02];
    let s = flow_windows(
        &Rossler::default(),
        0.0,
        &on_attractor,
        &windows,
        &cfg(None),
        &integ,
        &mut (),
    )
    .unwrap();
    for sp in &s {
        let trace = sp.mean_trace.unwrap();
        assert!((sp.sum - trace).abs() < 1e-4, "{} vs {trace}", sp.sum);
    }
    // The tiles' mean traces are not the same number (the check would pass trivially for
    // a constant trace).
    let (a, b) = (s[1].mean_trace.unwrap(), s[2].mean_trace.unwrap());
    assert!((a - b).abs() > 1e-3, "{a} {b}");
    let whole = 300.0 * s[0].sum;
    let tiles = 130.0 * s[1].sum + 170.0 * s[2].sum;
    assert!(
        (whole - tiles).abs() < 1e-9 * whole.abs(),
        "{whole} vs {tiles}"
    );
}
