//! The cascade PID: it flies the `paper-flight` preset along its setpoints; at hover its
//! closed-loop linearisation (by automatic differentiation) has the eigenvalues of the
//! loop's characteristic polynomials, written out by hand from the control law; the AD
//! Jacobian of the closed loop equals central finite differences; integrals windup-free on
//! the ground.

use crate::support;

use nalgebra::DMatrix;
use tetherlyap_model::scenario::{Scenario, TetherFile};
use tetherlyap_model::simulate::simulate;
use tetherlyap_numerics::Flow;
use tetherlyap_numerics::jacobian::{central_differences, jacobian};

/// `paper-flight` in still air, without noise, cable or drag.
fn clean() -> Scenario {
    support::paper_flight(|f| {
        f.wind.dryden.as_mut().unwrap().w20 = 0.0;
        let n = f.sensors.as_mut().unwrap();
        n.position_noise = 0.0;
        n.attitude_noise = 0.0;
        f.tether = TetherFile::None;
        support::no_drag(f);
    })
}

fn roots(monic_desc: &[f64]) -> Vec<(f64, f64)> {
    // Companion matrix of s^n + c1 s^(n−1) + … + cn.
    let n = monic_desc.len();
    let mut m = DMatrix::zeros(n, n);
    for k in 0..n {
        m[(0, k)] = -monic_desc[k];
    }
    for k in 1..n {
        m[(k, k - 1)] = 1.0;
    }
    m.complex_eigenvalues()
        .iter()
        .map(|c| (c.re, c.im))
        .collect()
}

#[test]
fn hover_linearisation_has_the_loops_characteristic_roots() {
    let s = clean();
    let n = s.model.dim();
    assert_eq!(n, 15, "12 rigid-body states and 3 position integrals");
    let mut x = s.x0.clone();
    x[2] = 100.0;
    let j = jacobian(&s.model, 30.0, &x).unwrap();
    let eig: Vec<(f64, f64)> = DMatrix::from_row_slice(n, n, &j)
        .complex_eigenvalues()
        .iter()
        .map(|c| (c.re, c.im))
        .collect();
    // From the control law: z: s³ + kd s² + kp s + ki; x and y (through the attitude loop
    // with ka_p, ka_d): s⁵ + ka_d s⁴ + ka_p s³ + ka_p(kd s² + kp s + ki); yaw: s² + 6 s + 9.
    let (kp, ki, kd) = (1.0, 0.2, 2.0);
    let (ap, ad) = (36.0, 12.0);
    let mut want = roots(&[3.0, 2.0, 1.0]);
    for _ in 0..2 {
        want.extend(roots(&[ad, ap, ap * kd, ap * kp, ap * ki]));
    }
    want.extend([(-3.0, 0.0), (-3.0, 0.0)]);
    assert_eq!(want.len(), n);
    let mut unused = eig.clone();
    for w in &want {
        let (k, d) = unused
            .iter()
            .enumerate()
            .map(|(k, e)| (k, ((e.0 - w.0).powi(2) + (e.1 - w.1).powi(2)).sqrt()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        // The double yaw root splits like √ε under rounding.
        assert!(
            d < 1e-6,
            "root {w:?}: nearest eigenvalue {:?} at {d}",
            unused[k]
        );
        unused.remove(k);
    }
}

#[test]
fn closed_loop_jacobian_matches_finite_differences() {
    // With the cable, drag, turbulence and noise on, away from the equilibrium.
    let s = Scenario::preset("paper-flight").unwrap();
    let n = s.model.dim();
    let x: Vec<f64> = (0..n)
        .map(|k| match k {
            2 => 60.0,
            3..=5 => 0.05 * (k as f64 - 3.5),
            12.. => 0.3,
            _ => 0.1 * (k as f64 + 1.0).sin(),
        })
        .collect();
    let t = 10.013;
    let j = jacobian(&s.model, t, &x).unwrap();
    let fd = central_differences(&s.model, t, &x, 1e-6).unwrap();
    for c in 0..n {
        for r in 0..n {
            let (fd, ad) = (fd[r * n + c], j[r * n + c]);
            assert!(
                (fd - ad).abs() < 1e-5 * (1.0 + ad.abs()),
                "∂f{r}/∂x{c}: AD {ad}, FD {fd}"
            );
        }
    }
}

#[test]
fn the_preset_flight_follows_its_setpoints() {
    let s = Scenario::preset("paper-flight").unwrap();
    let traj = simulate(&s.model, &s.x0, &s.sim, &mut ()).unwrap();
    let at = |t: f64| {
        let k = traj.t.iter().position(|v| *v >= t).unwrap();
        &traj.states[k]
    };
    // Hover at 100 m within 0.3 m, 0.3 m laterally, in light turbulence with noise.
    for t in [30.0, 45.0, 70.0, 90.0] {
        let x = at(t);
        assert!(
            (x[2] - 100.0).abs() < 0.3 && x[0].abs() < 0.3 && x[1].abs() < 0.3,
            "t {t}: {x:?}"
        );
    }
    // The yaw turn to 1 rad ends within 0.05 rad, and the vehicle lands by 114 s.
    assert!((at(60.0)[5] - 1.0).abs() < 0.05, "{:?}", at(60.0));
    let touchdown = traj.events.iter().find_map(|e| match e {
        tetherlyap_model::simulate::Event::Touchdown(t) => Some(*t),
        _ => None,
    });
    assert!(
        matches!(touchdown, Some(t) if t > 100.0 && t < 114.0),
        "{touchdown:?}"
    );
    // Resting on the ground, the integrals are held at zero (no windup before lift-off).
    let off = s.model.controller_offset();
    assert!(traj.states.last().unwrap()[off..].iter().all(|v| *v == 0.0));
}
