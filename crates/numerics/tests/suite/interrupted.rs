//! An observer that asks a run to stop ends it with `Interrupted`, at the work done when it
//! asked, keeping the intervals finished; one that never asks changes nothing.

use tetherlyap_numerics::reference_systems::{Henon, Lorenz};
use tetherlyap_numerics::{
    IntegratorConfig, NumericalError, Observer, SpectrumConfig, flow_max_exponent, flow_spectrum,
    map_spectrum,
};

/// Asks to stop once `after` units of work are reported done.
struct StopAt {
    after: f64,
    seen: f64,
}

impl Observer for StopAt {
    fn progress(&mut self, done: f64, _total: f64) {
        self.seen = done;
    }
    fn interrupted(&mut self) -> bool {
        self.seen >= self.after
    }
}

#[test]
fn a_flow_spectrum_stops_where_asked_and_keeps_its_intervals() {
    let cfg = SpectrumConfig {
        transient: 10.0,
        time: 100.0,
        tau: 0.5,
        ..Default::default()
    };
    let int = IntegratorConfig::Rk4 { dt: 0.01 };
    let x0 = [1.0, 1.0, 1.0];
    let mut obs = StopAt {
        after: 40.0,
        seen: 0.0,
    };
    let f = flow_spectrum(&Lorenz::default(), 0.0, &x0, &cfg, &int, &mut obs).unwrap_err();
    let NumericalError::Interrupted { done } = f.error else {
        panic!("{f}")
    };
    assert!((40.0..41.0).contains(&done), "done {done}");
    let partial = f.partial.expect("the accumulated intervals are kept");
    assert!((partial.time - 30.0).abs() < 1.0, "kept {}", partial.time);
    // A never-asking observer gives the plain run.
    let mut never = StopAt {
        after: f64::INFINITY,
        seen: 0.0,
    };
    let a = flow_spectrum(&Lorenz::default(), 0.0, &x0, &cfg, &int, &mut never).unwrap();
    let b = flow_spectrum(&Lorenz::default(), 0.0, &x0, &cfg, &int, &mut ()).unwrap();
    assert_eq!(a.exponents, b.exponents);
}

#[test]
fn the_two_trajectory_run_and_a_map_stop_too() {
    let cfg = SpectrumConfig {
        transient: 10.0,
        time: 100.0,
        tau: 0.5,
        ..Default::default()
    };
    let int = IntegratorConfig::Rk4 { dt: 0.01 };
    let mut obs = StopAt {
        after: 20.0,
        seen: 0.0,
    };
    let e = flow_max_exponent(
        &Lorenz::default(),
        0.0,
        &[1.0, 1.0, 1.0],
        &cfg,
        &int,
        &mut obs,
    )
    .unwrap_err();
    assert!(matches!(e.error, NumericalError::Interrupted { .. }), "{e}");
    let cfg = SpectrumConfig {
        transient: 100.0,
        time: 10_000.0,
        tau: 1.0,
        ..Default::default()
    };
    let mut obs = StopAt {
        after: 5000.0,
        seen: 0.0,
    };
    let e = map_spectrum(&Henon::default(), 0, &[0.1, 0.1], &cfg, &mut obs).unwrap_err();
    assert!(matches!(e.error, NumericalError::Interrupted { .. }), "{e}");
    assert!(e.partial.is_some());
}
