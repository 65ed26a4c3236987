//! The exact (AD) Jacobian of the full model against central finite differences, for each
//! tether model, with wind, drag and motor lag.

use crate::support;

use support::Lcg;

use tetherlyap_model::scenario::{GustFile, ScenarioFile, TetherFile};
use tetherlyap_numerics::jacobian::{central_differences, jacobian};
use tetherlyap_numerics::system::VectorFunction;

fn check<F: VectorFunction>(f: &F, t: f64, x: &[f64], label: &str) {
    check_with_step(f, t, x, label, 1e-6);
}

/// The AD Jacobian of `f` at `(t, x)` against central differences of step `h`.
pub(crate) fn check_with_step<F: VectorFunction>(f: &F, t: f64, x: &[f64], label: &str, h: f64) {
    let n = x.len();
    let jac = jacobian(f, t, x).unwrap();
    let fd = central_differences(f, t, x, h).unwrap();
    for j in 0..n {
        for i in 0..n {
            let (fd, ad) = (fd[i * n + j], jac[i * n + j]);
            let tol = 1e-5 * (1.0 + ad.abs());
            assert!(
                (fd - ad).abs() <= tol,
                "{label}: d f{i}/d x{j}: AD {ad}, FD {fd} at {x:?}"
            );
        }
    }
}

/// A change to the paper preset.
type Change = fn(&mut ScenarioFile);

#[test]
fn ad_jacobian_matches_finite_differences_for_every_tether() {
    let variants: Vec<(&str, Change)> = vec![
        ("none", |f| f.tether = TetherFile::None),
        ("paper-catenary", |_| {}),
        ("constant-tension", |f| {
            f.tether = support::constant_tension(60.0)
        }),
        ("fixed-length", |f| {
            f.tether = support::fixed_length(110.0, 2e5)
        }),
        ("motor lag + wind", |f| {
            f.vehicle.motor_time_constant = 0.05;
            f.wind.steady = [3.0, -2.0, 0.5];
            f.wind.gust = Some(GustFile {
                start: 0.0,
                duration: 10.0,
                amplitude: [2.0, 1.0, -1.0],
            });
        }),
    ];
    let mut r = Lcg(11);
    for (label, change) in variants {
        let s = support::paper(change);
        for _ in 0..50 {
            let mut x: Vec<f64> = vec![
                r.uniform(-20.0, 20.0),
                r.uniform(-20.0, 20.0),
                r.uniform(30.0, 100.0),
                r.uniform(-0.4, 0.4),
                r.uniform(-0.4, 0.4),
                r.uniform(-3.0, 3.0),
            ];
            x.extend((0..6).map(|_| r.uniform(-2.0, 2.0)));
            if s.x0.len() == 16 {
                x.extend((0..4).map(|_| r.uniform(900.0, 1200.0)));
            }
            check(&s.model, r.uniform(0.0, 8.0), &x, label);
        }
    }
}

#[test]
fn ad_jacobian_matches_finite_differences_for_the_lumped_mass_tether() {
    let s = support::paper(|f| {
        f.tether = support::lumped_mass(97.0, 2e4, 6);
        f.wind.steady = [2.0, 1.0, 0.0];
        f.initial.state = vec![
            20.0, -10.0, 95.0, 0.1, -0.1, 0.3, 0.5, 0.2, -0.1, 0.05, 0.02, -0.03,
        ];
    });
    assert_eq!(s.x0.len(), 12 + 36);
    // A cable shorter than the chord (97 m for 97.6 m): every segment is stretched by
    // several centimetres, so the load is smooth within the ±1 mm perturbations used here.
    let mut r = Lcg(5);
    for _ in 0..20 {
        let x: Vec<f64> = r.perturb_past_body(&s.x0, 1e-3);
        check(&s.model, 3.0, &x, "lumped-mass");
    }
}
