//! The winch paying out the lumped-mass cable (docs/model.md §4.5, `tether/pay_out.rs`)
//! against what does not come from its code: the scaled chain's Lagrangian written out
//! here and differentiated by central differences (the drum's pull, the nodes'
//! accelerations), the energy balance with the chain's energy summed from the states,
//! the pull at rest against the tension at the winch and against the elastic catenary's
//! pull, and a locked drum against the cable without a winch.

use crate::support::{self, Lcg};
use crate::winch::{
    Balance, airborne, assert_balanced, climb_in_wind, drum_travel, largest_difference,
    length_for_tension, run, winch_flight,
};

use tetherlyap_model::frames::body_to_earth;
use tetherlyap_model::quadrotor::Quadrotor;
use tetherlyap_model::scenario::{ScenarioFile, TetherFile, WinchSetpoint};
use tetherlyap_model::tether::{FixedLength, LumpedMass, Tether};
use tetherlyap_model::winch::drum_pull;

/// Node `i`'s position (0 the winch, `n + 1` the drone) from the node positions `p`.
fn node(p: &[f64], drone: [f64; 3], n: usize, i: usize) -> [f64; 3] {
    match i {
        0 => [0.0; 3],
        _ if i == n + 1 => drone,
        _ => [p[3 * (i - 1)], p[3 * (i - 1) + 1], p[3 * (i - 1) + 2]],
    }
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The scaled chain's Lagrangian `KE − V` (J) with `length` (m) paid out: node masses
/// `λ L/(g (N + 1))`, gravity on the nodes and on the drone's half segment, the taut
/// segments' springs `½ (EA/l_s) δ²`; positions `p`, velocities `v` (3N each).
fn lagrangian(c: &LumpedMass, p: &[f64], v: &[f64], drone: [f64; 3], length: f64) -> f64 {
    let n = c.nodes;
    let ls = length / (n + 1) as f64;
    let mass = c.lambda / c.gravity * ls;
    let kinetic: f64 = v.iter().map(|w| 0.5 * mass * w * w).sum();
    let gravity: f64 = (1..=n)
        .map(|i| mass * c.gravity * node(p, drone, n, i)[2])
        .sum::<f64>()
        + 0.5 * mass * c.gravity * drone[2];
    let springs: f64 = (1..=n + 1)
        .map(|j| {
            let l = norm(sub(node(p, drone, n, j), node(p, drone, n, j - 1)));
            let stretch = (l - ls).max(0.0);
            0.5 * c.stiffness / ls * stretch * stretch
        })
        .sum();
    kinetic - gravity - springs
}

/// Each segment's damper tension `c δ̇_j` (N; 0 when slack; uncapped: the states used keep
/// within the cap), unit vector, and stretch rate `δ̇_j = ℓ̇_j − L̇/(N + 1)` (m/s).
fn dampers(
    c: &LumpedMass,
    p: &[f64],
    v: &[f64],
    drone: ([f64; 3], [f64; 3]),
    length: f64,
    rate: f64,
) -> Vec<(f64, [f64; 3], f64)> {
    let n = c.nodes;
    let n1 = (n + 1) as f64;
    let damper = 2.0 * c.damping_ratio * (c.stiffness * c.lambda / c.gravity).sqrt();
    (1..=n + 1)
        .map(|j| {
            let d = sub(node(p, drone.0, n, j), node(p, drone.0, n, j - 1));
            let l = norm(d);
            let e = d.map(|x| x / l);
            let dv = sub(node(v, drone.1, n, j), node(v, drone.1, n, j - 1));
            let stretch_rate = dot(e, dv) - rate / n1;
            let force = if l > length / n1 {
                damper * stretch_rate
            } else {
                0.0
            };
            (force, e, stretch_rate)
        })
        .collect()
}

/// The lumped-mass chain's energy `KE + V` (J) and its dampers' dissipation (W) in the
/// model's state `x`, written out from the states (the cable in the air: no ground term).
pub(crate) fn cable_energy(m: &Quadrotor, c: &LumpedMass, x: &[f64]) -> (f64, f64) {
    let n = c.nodes;
    let (off, wo) = (m.tether_offset(), m.winch_offset());
    let (length, rate) = (x[wo], x[wo + 1]);
    let (p, v) = (&x[off..off + 3 * n], &x[off + 3 * n..off + 6 * n]);
    let drone = [x[0], x[1], x[2]];
    let r1 = body_to_earth(x[3], x[4], x[5]);
    let drone_vel: [f64; 3] = std::array::from_fn(|i| (0..3).map(|k| r1[i][k] * x[6 + k]).sum());
    let ls = length / (n + 1) as f64;
    let mass = c.lambda / c.gravity * ls;
    let kinetic: f64 = v.iter().map(|w| 0.5 * mass * w * w).sum();
    let energy = 2.0 * kinetic - lagrangian(c, p, v, drone, length);
    let dissipation: f64 = dampers(c, p, v, (drone, drone_vel), length, rate)
        .iter()
        .map(|(d, _, rate)| d * rate)
        .sum();
    (energy, dissipation)
}

/// A cable of 5 nodes in the air without drag, every segment stretched (a chord of 100 m
/// with 99 m paid out), nodes moved by up to 5 cm and moving at up to 0.2 m/s.
fn taut_state(r: &mut Lcg) -> (LumpedMass, Vec<f64>, Vec<f64>, [f64; 3], [f64; 3]) {
    let c = LumpedMass {
        cd_normal: 0.0,
        cd_tangential: 0.0,
        ground: false,
        ..LumpedMass::reference(5)
    };
    let drone = [60.0, 0.0, 80.0];
    let n = c.nodes;
    let mut p = Vec::new();
    for i in 1..=n {
        let f = i as f64 / (n + 1) as f64;
        p.extend(drone.map(|x| x * f + r.uniform(-0.05, 0.05)));
    }
    let v: Vec<f64> = (0..3 * n).map(|_| r.uniform(-0.2, 0.2)).collect();
    let drone_vel = [
        r.uniform(-0.2, 0.2),
        r.uniform(-0.2, 0.2),
        r.uniform(-0.2, 0.2),
    ];
    (c, p, v, drone, drone_vel)
}

#[test]
fn the_drums_pull_and_the_nodes_accelerations_are_the_scaled_chains_lagrangian() {
    let mut r = Lcg(7);
    for _ in 0..10 {
        let (c, p, v, drone, drone_vel) = taut_state(&mut r);
        let n = c.nodes;
        let (length, rate) = (99.0, r.uniform(-2.0, 2.0));
        let mut state = p.clone();
        state.extend(&v);
        let mut dn = vec![0.0; 6 * n];
        let got = c.paid_out(drone, drone_vel, &state, length, rate, [0.0; 3], &mut dn);
        let damp = dampers(&c, &p, &v, (drone, drone_vel), length, rate);
        // Within the cap: the damper never outpulls the spring here.
        for (j, (d, _, _)) in damp.iter().enumerate() {
            let a = node(&p, drone, n, j + 1);
            let b = node(&p, drone, n, j);
            let stretch = norm(sub(a, b)) - length / (n + 1) as f64;
            assert!(d.abs() < c.stiffness / (length / (n + 1) as f64) * stretch);
        }
        // The pull: ∂(KE − V)/∂L at fixed positions and velocities, plus Σ d_j/(N + 1).
        let h = 1e-4;
        let dl = (lagrangian(&c, &p, &v, drone, length + h)
            - lagrangian(&c, &p, &v, drone, length - h))
            / (2.0 * h);
        let want = dl + damp.iter().map(|(d, _, _)| d).sum::<f64>() / (n + 1) as f64;
        assert!(
            (got.pull - want).abs() < 1e-6 * (1.0 + want.abs()),
            "pull {} vs the Lagrangian's {want}",
            got.pull
        );
        // The tension at the winch is the first segment's.
        let first = norm(node(&p, drone, n, 1));
        let spring = c.stiffness / (length / (n + 1) as f64) * (first - length / (n + 1) as f64);
        assert!((got.winch_tension - spring - damp[0].0).abs() < 1e-9 * spring);
        // Each node: m v̇ = −∂V/∂x − (dampers) − ṁ v, the mass paid out joining at rest.
        let mass = c.lambda / c.gravity * length / (n + 1) as f64;
        let mass_rate = c.lambda / c.gravity * rate / (n + 1) as f64;
        for i in 0..3 * n {
            let mut q = p.clone();
            q[i] += h;
            let up = lagrangian(&c, &q, &v, drone, length);
            q[i] -= 2.0 * h;
            let down = lagrangian(&c, &q, &v, drone, length);
            let (k, k3) = (i / 3, i % 3);
            let damper = damp[k + 1].0 * damp[k + 1].1[k3] - damp[k].0 * damp[k].1[k3];
            let want = ((up - down) / (2.0 * h) + damper - mass_rate * v[i]) / mass;
            let a = dn[3 * n + i];
            assert!(
                (a - want).abs() < 1e-5 * (1.0 + want.abs()),
                "node {} axis {k3}: {a} vs {want}",
                k + 1
            );
        }
    }
}

#[test]
fn at_rest_the_pull_is_the_tension_at_the_winch_and_the_elastic_catenarys() {
    // The envelope theorem: along equilibria dV/dL is the boundary term at the winch.
    let drone = [40.0, 0.0, 70.0];
    let length = 85.0;
    let catenary = FixedLength::new(0.14, length, 2e4);
    let (_, tw) = catenary.load_at_length(drone, length).unwrap();
    let want = drum_pull(tw, 2e4);
    let mut gaps = Vec::new();
    for nodes in [10, 20, 40] {
        let c = LumpedMass {
            length,
            ground: false,
            ..LumpedMass::reference(nodes)
        };
        let x = c.initial_nodes(drone);
        let mut dn = vec![0.0; x.len()];
        let got = c.paid_out(drone, [0.0; 3], &x, length, 0.0, [0.0; 3], &mut dn);
        // In equilibrium: the nodes do not accelerate.
        let worst = dn.iter().fold(0.0_f64, |w, a| w.max(a.abs()));
        assert!(worst < 1e-5, "a node accelerates at {worst} m/s²");
        let at_winch = drum_pull(got.winch_tension, 2e4);
        eprintln!(
            "N = {nodes}: pull {} N, at the winch {at_winch} N, catenary {want} N",
            got.pull
        );
        gaps.push(((got.pull - at_winch).abs(), (got.pull - want).abs()));
    }
    for w in gaps.windows(2) {
        assert!(w[1].0 < 0.6 * w[0].0 && w[1].1 < 0.6 * w[0].1, "{gaps:?}");
    }
    assert!(gaps[2].1 < 1e-2 * want, "{gaps:?} of {want} N");
}

/// `paper-flight-winch` on a lumped-mass cable of `nodes` nodes.
fn lumped(f: &mut ScenarioFile, length: f64, nodes: usize) {
    f.tether = support::lumped_mass(length, 2e4, nodes);
}

#[test]
fn a_locked_drum_is_the_lumped_mass_cable() {
    let cable = |f: &mut ScenarioFile| {
        airborne(f);
        lumped(f, 100.2, 5);
    };
    let locked = winch_flight(|f| {
        cable(f);
        f.winch.as_mut().unwrap().locked = true;
    });
    let free = winch_flight(|f| {
        cable(f);
        f.winch = None;
    });
    let (a, b) = (run(&locked), run(&free));
    let d = largest_difference(&a, &b);
    assert!(d < 1e-6, "locked drum vs lumped-mass: {d}");
    // The cable is loaded: the comparison is not of two slack cables.
    let least = a
        .outputs
        .iter()
        .map(|o| o.tether.tension)
        .fold(f64::MAX, f64::min);
    assert!(least > 5.0, "least tension {least} N");
}

/// The climb of the energy test on a 5-node cable (EA = 2e4 N) without drag, held at 10 N
/// at the winch (taut throughout: a segment turning slack is a corner no step resolves),
/// at the step `dt` (s).
fn energy_flight(damping_ratio: f64, dt: f64) -> tetherlyap_model::scenario::Scenario {
    let lambda = support::cable_weight();
    let catenary = FixedLength::new(lambda, 100.0, 2e4).with_ground(true);
    let l0 = length_for_tension(catenary, [3.0, 0.0, 98.0], 10.0 + lambda * 98.0);
    winch_flight(|f| {
        climb_in_wind(f);
        lumped(f, l0, 5);
        if let TetherFile::LumpedMass(c) = &mut f.tether {
            (c.cd_normal, c.cd_tangential) = (0.0, 0.0);
            c.damping_ratio = damping_ratio;
        }
        let w = f.winch.as_mut().unwrap();
        w.coulomb_speed = 0.5;
        w.tension = WinchSetpoint::Constant(10.0);
        f.sim.duration = 10.0;
        f.sim.dt = dt;
        f.sim.output_dt = dt;
    })
}

#[test]
fn the_motors_work_less_the_losses_is_the_change_of_the_chains_and_vehicles_energy() {
    let s = energy_flight(0.3, 1e-3);
    let m = &s.model;
    let Tether::LumpedMass(c) = &m.tether else {
        panic!("the lumped-mass cable")
    };
    let traj = run(&s);
    // Taut throughout (the losses are then the dampers' c δ̇² written out here).
    let (n, off, wo) = (c.nodes, m.tether_offset(), m.winch_offset());
    for x in &traj.states {
        let drone = [x[0], x[1], x[2]];
        for j in 1..=n + 1 {
            let p = &x[off..off + 3 * n];
            let l = norm(sub(node(p, drone, n, j), node(p, drone, n, j - 1)));
            assert!(l > x[wo] / (n + 1) as f64, "segment {j} slack");
        }
    }
    // 1e-8 of the work done (the issue asks 1e-6): the mass paid out entering at rest
    // (`ṁ v`) is worth some 0.1 J here, the dampers' share of the pay-out rate more.
    let Balance { done, motor, .. } = assert_balanced(&s, &traj, 1e-8);
    assert!(motor > 0.1 * done, "motor work {motor} J of {done} J");
    let travel = drum_travel(&traj);
    assert!(travel > 1.0, "the drum moved {travel} m");
}

#[test]
fn the_ad_jacobian_through_the_pay_out_matches_finite_differences() {
    // A cable shorter than the chord (97 m for 100 m): every segment stretched, so the
    // load is smooth within the perturbations; the drum turning both ways.
    let s = winch_flight(|f| {
        airborne(f);
        lumped(f, 97.0, 4);
        f.wind.steady = [2.0, 1.0, 0.0];
    });
    let wo = s.model.winch_offset();
    let mut r = Lcg(3);
    for _ in 0..10 {
        let mut x: Vec<f64> = r.perturb_past_body(&s.x0, 1e-3);
        x[wo + 1] = r.uniform(-1.0, 1.0);
        for v in &mut x[6..12] {
            *v = r.uniform(-0.5, 0.5);
        }
        // A step of 1e-5: the derivative filter (τ_d = 10 ms) scales the tension's
        // rounding (a 600 N segment) a hundredfold, beyond 1e-6's reach.
        crate::jacobian::check_with_step(&s.model, 3.0, &x, "lumped-mass winch", 1e-5);
    }
}

#[test]
fn the_preset_flight_on_a_lumped_mass_cable_pays_out_as_the_elastic_catenary_does() {
    // The climb from the pad to the hover at 100 m, SDIRK2 at 2 ms (the 3 m cable's
    // segments at the start are stiff), the drum paying out some 97 m.
    let fly = |nodes: Option<usize>| {
        let s = winch_flight(|f| {
            f.sim.duration = 40.0;
            f.sim.integrator = tetherlyap_numerics::FixedStep::Sdirk2;
            f.phase.clear();
            if let Some(n) = nodes {
                let TetherFile::FixedLength(c) = f.tether else {
                    panic!("the preset's elastic catenary")
                };
                f.tether = TetherFile::LumpedMass(tetherlyap_model::scenario::LumpedMassFile::new(
                    c.cable,
                    c.length,
                    c.stiffness,
                    n,
                ));
            }
        });
        let traj = run(&s);
        let last = traj.outputs.last().unwrap().winch.unwrap();
        (last.length, last.measured, traj.states.last().unwrap()[2])
    };
    let catenary = fly(None);
    let chain = fly(Some(10));
    eprintln!("catenary {catenary:?}, chain {chain:?}");
    // Both at the hover, holding their 2 N at the winch.
    assert!((catenary.2 - 100.0).abs() < 0.5 && (chain.2 - 100.0).abs() < 0.5);
    assert!((chain.1 - 2.0).abs() < 0.05, "{chain:?}");
    assert!(
        (chain.0 - catenary.0).abs() < 0.05,
        "{chain:?} vs {catenary:?}"
    );
}
