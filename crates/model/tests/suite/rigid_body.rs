//! The torque-free rigid body (no rotors, tether, gravity, drag or ground): kinetic energy
//! and angular momentum in E are conserved, and spin about the intermediate principal axis
//! is unstable while spin about the others is stable (the tennis-racket theorem).

use crate::support;

use tetherlyap_model::frames::{body_to_earth, mul};
use tetherlyap_model::scenario::{Scenario, TetherFile};
use tetherlyap_model::simulate::simulate;

fn free_body(state: [f64; 12], duration: f64) -> Scenario {
    support::paper(|f| {
        f.tether = TetherFile::None;
        f.environment.gravity = 0.0;
        f.environment.ground = false;
        support::no_drag(f);
        f.rotors = support::schedule(&[[0.0; 5]]);
        f.initial.state = state.to_vec();
        f.sim.duration = duration;
        f.sim.dt = 0.001;
        f.sim.output_dt = 0.1;
        f.phase.clear();
    })
}

/// Inertias of the paper preset (Table 1): Iyy > Ixx > Izz, so x is the intermediate axis.
const I: [f64; 3] = [0.287, 0.314, 0.147];

fn energy_and_momentum(x: &[f64]) -> (f64, [f64; 3]) {
    let w = [x[9], x[10], x[11]];
    let e = 0.5 * (0..3).map(|k| I[k] * w[k] * w[k]).sum::<f64>();
    let r1 = body_to_earth(x[3], x[4], x[5]);
    (e, mul(&r1, [I[0] * w[0], I[1] * w[1], I[2] * w[2]]))
}

#[test]
fn energy_and_angular_momentum_are_conserved() {
    let s = free_body(
        [
            0.0, 0.0, 50.0, 0.1, -0.2, 0.3, 0.5, -0.2, 0.1, 0.05, 0.03, 1.0,
        ],
        100.0,
    );
    let traj = simulate(&s.model, &s.x0, &s.sim, &mut ()).unwrap();
    let (e0, l0) = energy_and_momentum(&traj.states[0]);
    let l0n = l0.iter().map(|v| v * v).sum::<f64>().sqrt();
    for x in &traj.states {
        let (e, l) = energy_and_momentum(x);
        assert!(
            ((e - e0) / e0).abs() < 1e-9,
            "energy drift {}",
            (e - e0) / e0
        );
        for k in 0..3 {
            assert!(
                ((l[k] - l0[k]) / l0n).abs() < 1e-9,
                "momentum drift {:?} vs {:?}",
                l,
                l0
            );
        }
    }
    // No force: the centre of mass moves uniformly.
    let last = traj.states.last().unwrap();
    let r1 = body_to_earth(0.1, -0.2, 0.3);
    let v0 = mul(&r1, [0.5, -0.2, 0.1]);
    assert!((last[0] - 100.0 * v0[0]).abs() < 1e-8);
}

/// At rest 50 m up, spinning at body rates `w` (rad/s).
fn spin(w: [f64; 3]) -> [f64; 12] {
    [
        0.0, 0.0, 50.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, w[0], w[1], w[2],
    ]
}

/// Largest deviation of the two transverse body rates from zero over the run.
fn wobble(state: [f64; 12], axes: [usize; 2]) -> f64 {
    let s = free_body(state, 30.0);
    let traj = simulate(&s.model, &s.x0, &s.sim, &mut ()).unwrap();
    traj.states
        .iter()
        .map(|x| x[9 + axes[0]].abs().max(x[9 + axes[1]].abs()))
        .fold(0.0, f64::max)
}

#[test]
fn intermediate_axis_is_unstable_the_others_stable() {
    // Spin 1 rad/s with a 1e-6 rad/s perturbation of the transverse rates.
    // About x (intermediate), level attitude: grows like e^{0.286 t}.
    let x = wobble(spin([1.0, 1e-6, 1e-6]), [1, 2]);
    // About z (smallest inertia), level attitude.
    let z = wobble(spin([1e-6, 1e-6, 1.0]), [0, 1]);
    // About y (largest inertia), rolled 90° so that body y points up (no Euler singularity).
    let y = wobble(
        {
            let mut x = spin([1e-6, 1.0, 1e-6]);
            x[3] = std::f64::consts::FRAC_PI_2;
            x
        },
        [0, 2],
    );
    assert!(x > 1e-3, "intermediate axis should be unstable: wobble {x}");
    assert!(z < 1e-5, "minor axis should be stable: wobble {z}");
    assert!(y < 1e-5, "major axis should be stable: wobble {y}");
}
