//! The right-hand side is a pure function of time and state: its value and its exact
//! Jacobian at a state are bit-identical whatever was evaluated before (other states, the
//! outputs, the tether's load), for every tether model, with and without ground contact.
//! The quasi-static tethers once warm-started their Newton solves from the previous call,
//! which made a call to `outputs()` between two steps move the next step's last bits.

use crate::support;

use support::Lcg;

use tetherlyap_model::quadrotor::Quadrotor;
use tetherlyap_model::scenario::ScenarioFile;
use tetherlyap_model::tether::{Tether, TetherError};
use tetherlyap_numerics::jacobian::jacobian;
use tetherlyap_numerics::system::VectorFunction;

/// A model shared between threads must be both.
const _: fn() = || {
    fn send_sync<T: Send + Sync>() {}
    send_sync::<Quadrotor>();
    send_sync::<Tether>();
};

/// A change to the paper preset.
type Change = fn(&mut ScenarioFile);

fn random_state(r: &mut Lcg, len: usize, low: bool) -> Vec<f64> {
    let (d, h) = if low { (80.0, 8.0) } else { (20.0, 100.0) };
    let mut x = vec![
        r.uniform(-d, d),
        r.uniform(-d, d),
        r.uniform(0.5, h),
        r.uniform(-0.4, 0.4),
        r.uniform(-0.4, 0.4),
        r.uniform(-3.0, 3.0),
    ];
    x.extend((0..6).map(|_| r.uniform(-2.0, 2.0)));
    x.resize(len, 1000.0);
    x
}

fn value(m: &Quadrotor, t: f64, x: &[f64]) -> Vec<u64> {
    let mut dx = vec![0.0; x.len()];
    m.eval(t, x, &mut dx).unwrap();
    dx.iter().map(|v| v.to_bits()).collect()
}

fn exact_jacobian(m: &Quadrotor, t: f64, x: &[f64]) -> Vec<u64> {
    jacobian(m, t, x)
        .unwrap()
        .iter()
        .map(|v| v.to_bits())
        .collect()
}

#[test]
fn the_rhs_does_not_depend_on_what_was_evaluated_before() {
    let variants: Vec<(&str, Change)> = vec![
        ("paper-catenary", |_| {}),
        ("constant-tension", |f| {
            f.tether = support::constant_tension(60.0)
        }),
        ("fixed-length", |f| {
            f.tether = support::fixed_length(110.0, 2e5)
        }),
    ];
    let mut r = Lcg(3);
    for (label, change) in variants {
        for ground in [false, true] {
            let s = support::paper(|f| {
                change(f);
                f.environment.ground = ground;
            });
            let m = &s.model;
            let n = s.x0.len();
            for low in [false, true] {
                let x = random_state(&mut r, n, low);
                let (v0, j0) = (value(m, 1.0, &x), exact_jacobian(m, 1.0, &x));
                // Anything else in between: far states, near states, outputs, loads.
                for _ in 0..20 {
                    let mut y = random_state(&mut r, n, !low);
                    value(m, 2.0, &y);
                    let _ = m.outputs(2.0, &y);
                    for (yi, xi) in y.iter_mut().zip(&x) {
                        *yi = xi + 1e-3 * (*yi - xi);
                    }
                    exact_jacobian(m, 1.5, &y);
                    let _ = m.tether_load(1.5, &y);
                }
                assert_eq!(value(m, 1.0, &x), v0, "{label}, ground {ground}: value");
                assert_eq!(
                    exact_jacobian(m, 1.0, &x),
                    j0,
                    "{label}, ground {ground}: Jacobian"
                );
            }
        }
    }
}

#[test]
fn a_lumped_mass_static_solve_that_fails_is_an_error_not_a_slack_cable() {
    let s = support::paper(|f| f.tether = support::lumped_mass(110.0, 2e5, 8));
    let t = &s.model.tether;
    assert!(matches!(t, Tether::LumpedMass(_)));
    // A drone below the ground has no cable hanging from it: slack, not an error.
    let below = t.load([10.0, 0.0, -1.0]).unwrap();
    assert_eq!(below.tension, 0.0);
    // A converged static solve is a load.
    let up = t.load([20.0, 0.0, 100.0]).unwrap();
    assert!(up.tension > 0.0);
    // A position where no equilibrium can be found is the solve's failure, named.
    match t.load([f64::NAN, 0.0, 50.0]) {
        Err(TetherError::NoConvergence { model, .. }) => assert_eq!(model, "lumped-mass"),
        other => panic!("expected NoConvergence, got {other:?}"),
    }
}
