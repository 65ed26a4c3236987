//! Which entries of the tethered quadrotor's Jacobian can be non-zero, with a lumped-mass
//! cable, and the order of the states that makes it banded: node after node along the
//! chain from the winch (each node's position, then its velocity), then the vehicle (the
//! rigid body, the motors, the controller). Node `i`'s acceleration depends on nodes
//! `i − 1 … i + 1`; the last node's also on the drone's position and velocity (the body's
//! first nine states); the body's accelerations on the last node; the vehicle's states
//! on one another. With 12 vehicle states the bandwidths are 14 below and 11 above the
//! diagonal, whatever the number of nodes. The nodes' positions are second-order states
//! (`ṙ = v`), so the Newton matrix reduces to the velocities and the vehicle, block
//! tridiagonal with a 3 × 3 block per node.

use crate::quadrotor::Quadrotor;
use crate::tether::Tether;
use tetherlyap_numerics::Flow;
use tetherlyap_numerics::sparse::{Pattern, Sparsity};

/// The body states the drone's position and velocity in E depend on: `x y z φ θ ψ u v w`.
const DRONE_KINEMATICS: std::ops::Range<usize> = 0..9;
/// The body states the tether's force enters: the accelerations `u̇ v̇ ẇ`.
const BODY_ACCELERATIONS: std::ops::Range<usize> = 6..9;

/// The sparsity of `model`'s Jacobian with a lumped-mass cable (`None` for the other
/// tethers, whose few states make a dense Jacobian the right one, and for a cable paid out
/// by a winch, whose pull on the drum and whose length every node depends on: a dense
/// row and column that no band holds).
pub fn of(model: &Quadrotor) -> Option<Sparsity> {
    let Tether::LumpedMass(cable) = &model.tether else {
        return None;
    };
    if model.winch.is_some() {
        return None;
    }
    let nodes = cable.nodes;
    if nodes == 0 {
        return None;
    }
    let n = Flow::dim(model);
    let off = model.tether_offset();
    let pos = |i: usize| off + 3 * i..off + 3 * i + 3;
    let vel = |i: usize| off + 3 * nodes + 3 * i..off + 3 * nodes + 3 * i + 3;
    let vehicle: Vec<usize> = (0..off).chain(model.controller_offset()..n).collect();
    let mut rows = vec![Vec::new(); n];
    for &r in &vehicle {
        rows[r].extend(&vehicle);
    }
    for r in BODY_ACCELERATIONS {
        rows[r].extend(pos(nodes - 1).chain(vel(nodes - 1)));
    }
    for i in 0..nodes {
        for (r, v) in pos(i).zip(vel(i)) {
            rows[r].push(v);
        }
        let near = i.saturating_sub(1)..(i + 2).min(nodes);
        for r in vel(i) {
            for j in near.clone() {
                rows[r].extend(pos(j).chain(vel(j)));
            }
            if i + 1 == nodes {
                rows[r].extend(DRONE_KINEMATICS);
            }
        }
    }
    let pattern = Pattern::from_rows(&rows).expect("every column is a state");
    let order = (0..nodes)
        .flat_map(|i| pos(i).chain(vel(i)))
        .chain(vehicle)
        .collect();
    let second_order = (0..nodes).flat_map(|i| pos(i).zip(vel(i))).collect();
    Some(
        Sparsity::new(pattern, order)
            .and_then(|s| s.with_second_order(second_order))
            .expect("the order lists every state once, and ṙ = v"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{LumpedMassFile, ScenarioFile, TetherFile};
    use crate::simulate::simulate;
    use tetherlyap_numerics::jacobian::jacobian;

    fn with_cable(
        mut f: ScenarioFile,
        nodes: usize,
        motor_lag: f64,
        seconds: f64,
    ) -> crate::scenario::Scenario {
        let cable = *f.tether.cable().unwrap();
        f.tether = TetherFile::LumpedMass(LumpedMassFile::new(cable, 120.0, 1e5, nodes));
        f.vehicle.motor_time_constant = motor_lag;
        f.sim.duration = seconds;
        // RK4 at 2 ms is unstable beyond about 30 nodes of this cable (refused).
        if nodes > 25 {
            f.sim.integrator = tetherlyap_numerics::FixedStep::Sdirk2;
        }
        f.build("test").unwrap()
    }

    /// Every non-zero of the exact Jacobian, at states along a flight (on the ground,
    /// lifting off, the cable partly lying and partly slack) and at perturbed copies of
    /// them (other slack and contact switches), lies in the declared pattern.
    fn pattern_holds(s: &crate::scenario::Scenario) -> usize {
        let model = &s.model;
        let sp = model
            .sparsity()
            .expect("a lumped-mass cable declares its sparsity");
        let traj = simulate(model, &s.x0, &s.sim, &mut ()).unwrap();
        let n = model.dim();
        let noise = tetherlyap_numerics::reference_systems::white_noise(n * 8, 11);
        let mut checked = 0;
        for (k, (t, x)) in traj.t.iter().zip(&traj.states).enumerate().step_by(7) {
            for copy in 0..2 {
                let mut x = x.clone();
                if copy == 1 {
                    for (i, v) in x.iter_mut().enumerate() {
                        *v += 0.3 * (noise[(k * n + i) % noise.len()] - 0.5);
                    }
                }
                let jac = jacobian(model, *t, &x).unwrap();
                for &(p, v) in &sp.second_order {
                    assert_eq!((jac[p * n + p], jac[p * n + v]), (0.0, 1.0), "ṙ = v at {p}");
                }
                for i in 0..n {
                    for j in 0..n {
                        if jac[i * n + j] != 0.0 {
                            assert!(sp.pattern.contains(i, j), "∂f{i}/∂x{j} at t = {t}");
                        }
                    }
                }
                checked += 1;
            }
        }
        checked
    }

    #[test]
    fn the_pattern_holds_every_non_zero_of_the_jacobian() {
        let paper = with_cable(ScenarioFile::paper(), 6, 0.0, 8.0);
        assert!(pattern_holds(&paper) > 20);
        // With the flight controller, turbulence, sensor noise and motor lag.
        let flight = with_cable(crate::scenario::preset::paper_flight(), 5, 0.03, 4.0);
        assert!(pattern_holds(&flight) > 10);
    }

    #[test]
    fn the_band_does_not_grow_with_the_nodes() {
        for nodes in [5, 40] {
            let s = with_cable(ScenarioFile::paper(), nodes, 0.0, 1.0);
            let sp = s.model.sparsity().unwrap();
            assert_eq!(sp.bandwidths(), (14, 11), "N = {nodes}");
            assert!(sp.band_pays() == (nodes == 40));
        }
        let lag = with_cable(crate::scenario::preset::paper_flight(), 10, 0.03, 1.0);
        // Body, motors and controller: the vehicle's block is dense, and is the band.
        let vehicle = lag.model.dim() - 60;
        assert!(vehicle > 16, "{vehicle} vehicle states");
        let band = lag.model.sparsity().unwrap().bandwidths();
        assert_eq!(band, (vehicle - 1, vehicle - 1));
    }

    /// The model declaring its pattern but not its second-order states: the band path, or
    /// the dense one where a band does not pay (the 26-state vehicle of the flight tests).
    struct BandOnly<'a>(&'a Quadrotor);
    impl Flow for BandOnly<'_> {
        fn dim(&self) -> usize {
            self.0.dim()
        }
        fn rhs<T: tetherlyap_numerics::Scalar>(
            &self,
            t: f64,
            x: &[T],
            d: &mut [T],
        ) -> Result<(), tetherlyap_numerics::RhsError> {
            self.0.rhs(t, x, d)
        }
        fn sparsity(&self) -> Option<Sparsity> {
            let s = self.0.sparsity()?;
            Sparsity::new(s.pattern, s.order).ok()
        }
    }

    #[test]
    fn the_reduced_newton_matrix_gives_the_band_paths_spectrum() {
        use tetherlyap_numerics::engine::{SpectrumConfig, flow_spectrum};
        use tetherlyap_numerics::integrate::IntegratorConfig;
        // The cable hanging in the wind from a hovering drone, partly on the ground.
        let s = with_cable(ScenarioFile::paper(), 20, 0.0, 1.0);
        let sp = s.model.sparsity().unwrap();
        assert_eq!(sp.second_order.len(), 60);
        let reduced = tetherlyap_numerics::sparse::ReducedLu::new(&sp);
        assert_eq!(reduced.reduced_dim(), s.model.dim() - 60);
        // One 3 × 3 block per node (the first split 1 + 5 by the search), the vehicle's
        // nine kinematic states, then the rest of the vehicle.
        let mut want = vec![1, 5];
        want.extend([3; 18]);
        want.extend([9, s.model.dim() - 60 - 69]);
        assert_eq!(reduced.block_sizes(), want);
        let cfg = SpectrumConfig {
            transient: 0.0,
            time: 0.4,
            tau: 0.02,
            exponents: Some(8),
            ..Default::default()
        };
        let integ = IntegratorConfig::Sdirk2 { dt: 0.002 };
        // And in flight under the cascade PID with motor lag (a 26-state vehicle block),
        // from a state 3 s into the flight tests.
        let flight = with_cable(crate::scenario::preset::paper_flight(), 10, 0.03, 3.0);
        let traj = simulate(&flight.model, &flight.x0, &flight.sim, &mut ()).unwrap();
        let (t3, x3) = (*traj.t.last().unwrap(), traj.states.last().unwrap().clone());
        for (model, t0, x0) in [(&s.model, 0.0, s.x0.clone()), (&flight.model, t3, x3)] {
            use tetherlyap_numerics::integrate::Stepper;
            let mut stepper = tetherlyap_numerics::integrate::Sdirk2::new(0.002);
            let (mut t, mut x, mut tr) = (t0, x0.clone(), 0.0);
            let mut sys = tetherlyap_numerics::integrate::StateOnly::new(model);
            stepper
                .advance(&mut sys, &mut t, &mut x, t0 + 0.002, &mut tr, 1e9)
                .unwrap();
            assert_eq!(stepper.linear_algebra(), Some("reduced"));
            let a = flow_spectrum(model, t0, &x0, &cfg, &integ, &mut ()).unwrap();
            let b = flow_spectrum(&BandOnly(model), t0, &x0, &cfg, &integ, &mut ()).unwrap();
            for (x, y) in a.exponents.iter().zip(&b.exponents) {
                assert!((x - y).abs() < 1e-6 * y.abs().max(1.0), "{x} vs {y}");
            }
            assert!((a.sum - b.sum).abs() < 1e-8 * b.sum.abs().max(1.0));
        }
    }
}
