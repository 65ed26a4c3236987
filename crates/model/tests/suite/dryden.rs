//! Dryden turbulence against its specification (MIL-F-8785C): the sample variance and the
//! correlation of long runs, read at two simulation time steps — the level must not depend
//! on the step.

use tetherlyap_model::air::{Dryden, DrydenSpec};

fn stats(series: &[f64], lag: usize) -> (f64, f64) {
    let n = series.len();
    let mean = series.iter().sum::<f64>() / n as f64;
    let var = series.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
    let cov = (0..n - lag)
        .map(|i| (series[i] - mean) * (series[i + lag] - mean))
        .sum::<f64>()
        / (n - lag) as f64;
    (var, cov / var)
}

#[test]
fn variance_and_correlation_match_the_specification_at_two_steps() {
    let spec = DrydenSpec {
        w20: 15.4,
        altitude: 10.0,
        airspeed: 10.0,
        seed: 7,
    };
    let sc = spec.scales();
    let duration = 20_000.0;
    let d = Dryden::generate(spec, duration);
    for dt in [0.01, 0.1] {
        let n = (duration / dt) as usize;
        for k in 0..3 {
            let s: Vec<f64> = (0..n).map(|i| d.velocity(i as f64 * dt)[k]).collect();
            let tau = sc.length[k] / spec.airspeed;
            let lag = (tau / dt).round() as usize;
            let (var, rho) = stats(&s, lag);
            let want_var = sc.sigma[k].powi(2);
            // At one correlation length: e^{-1} (u) or (1 − 1/2) e^{-1} (v, w).
            let want_rho = if k == 0 {
                (-1f64).exp()
            } else {
                0.5 * (-1f64).exp()
            };
            assert!(
                (var / want_var - 1.0).abs() < 0.1,
                "dt {dt}, component {k}: variance {var} vs {want_var}"
            );
            assert!(
                (rho - want_rho).abs() < 0.05,
                "dt {dt}, component {k}: correlation at L/V {rho} vs {want_rho}"
            );
        }
    }
}

#[test]
fn scales_follow_the_low_altitude_formulas() {
    let sc = DrydenSpec {
        w20: 15.4,
        altitude: 100.0,
        airspeed: 10.0,
        seed: 0,
    }
    .scales();
    let h_ft = 100.0 / 0.3048;
    let f: f64 = 0.177 + 0.000823 * h_ft;
    assert!((sc.length[2] - 100.0).abs() < 1e-9);
    assert!((sc.length[0] - h_ft / f.powf(1.2) * 0.3048).abs() < 1e-9);
    assert!((sc.sigma[2] - 1.54).abs() < 1e-12);
    assert!((sc.sigma[0] - 1.54 / f.powf(0.4)).abs() < 1e-12);
}

#[test]
fn same_seed_same_turbulence() {
    let spec = DrydenSpec {
        w20: 7.7,
        altitude: 50.0,
        airspeed: 5.0,
        seed: 3,
    };
    let (a, b) = (Dryden::generate(spec, 100.0), Dryden::generate(spec, 100.0));
    assert_eq!(a.velocity(37.3), b.velocity(37.3));
    let c = Dryden::generate(DrydenSpec { seed: 4, ..spec }, 100.0);
    assert_ne!(a.velocity(37.3), c.velocity(37.3));
}

/// A longer run sees the same turbulence over the time both cover: each component has
/// its own random stream (before, the v and w samples followed all of u's, so lengthening
/// a run changed its wind from the start, and with it the whole flight).
#[test]
fn a_longer_realisation_starts_with_the_shorter_one() {
    let spec = DrydenSpec {
        w20: 7.7,
        altitude: 100.0,
        airspeed: 5.0,
        seed: 11,
    };
    let short = Dryden::generate(spec, 60.0);
    let long = Dryden::generate(spec, 300.0);
    for k in 0..6000 {
        let t = k as f64 * 0.01;
        assert_eq!(short.velocity(t), long.velocity(t), "t = {t}");
    }
    // And the components are not copies of one another.
    let v = long.velocity(12.3);
    assert!(v[0] != v[1] && v[1] != v[2]);
}
