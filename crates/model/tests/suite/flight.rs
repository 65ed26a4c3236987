//! Flights of the paper preset: the derived hover holds, Case 1 takes off, climbs to the
//! equilibrium and lands, and the ground is never passed.

use crate::support;

use tetherlyap_model::scenario::{Scenario, TetherFile};
use tetherlyap_model::simulate::{Event, SimSettings, simulate};
use tetherlyap_model::trim::{equilibrium_altitude, hover_rpm};

#[test]
fn derived_thrust_coefficient_gives_the_papers_hover() {
    let s = Scenario::paper().unwrap();
    let t = hover_rpm(&s.model, 100.0).unwrap();
    assert!((t.rpm - 10_800.0).abs() < 1e-8, "{t:?}");
    let a = equilibrium_altitude(&s.model, 10_800.0).unwrap();
    assert!((a.altitude - 100.0).abs() < 1e-8, "{a:?}");
    // The pull of a hanging cable is its weight λh.
    let lambda = 2000.0 * std::f64::consts::PI * 1.5e-3f64.powi(2) * 9.81;
    assert!((t.tether_pull - lambda * 100.0).abs() < 1e-9);
}

#[test]
fn trimmed_hover_holds_within_a_millimetre_for_60_s() {
    for tether in [
        TetherFile::PaperCatenary(support::cable()),
        TetherFile::None,
    ] {
        let name = tether.model_name();
        let base = support::paper(|f| f.tether = tether.clone());
        let rpm = hover_rpm(&base.model, 100.0).unwrap().rpm;
        let s = support::paper(|f| {
            f.tether = tether.clone();
            f.rotors = support::schedule(&[[0.0, rpm, rpm, rpm, rpm]]);
            f.initial.state = vec![0.0, 0.0, 100.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
            f.sim.duration = 60.0;
            f.phase.clear();
        });
        let traj = simulate(&s.model, &s.x0, &s.sim, &mut ()).unwrap();
        for x in &traj.states {
            let drift = (x[0].powi(2) + x[1].powi(2) + (x[2] - 100.0).powi(2)).sqrt();
            assert!(drift < 1e-3, "{name}: drift {drift} m");
        }
        assert_eq!(*traj.t.last().unwrap(), 60.0);
    }
}

#[test]
fn case_1_takes_off_hovers_and_lands() {
    let s = Scenario::paper().unwrap();
    let traj = simulate(&s.model, &s.x0, &s.sim, &mut ()).unwrap();
    let lift = traj.events.iter().find_map(|e| match e {
        Event::LiftOff(t) => Some(*t),
        _ => None,
    });
    let down = traj.events.iter().find_map(|e| match e {
        Event::Touchdown(t) => Some(*t),
        _ => None,
    });
    let lift = lift.expect("lifts off");
    let down = down.expect("touches down");
    // Lift-off when the thrust exceeds the weight: 10,800 √(mg / (mg + λh)) rpm on the ramp.
    assert!(lift > 10.0 && lift < 20.0, "lift-off at {lift} s");
    assert!(down > 100.0, "touchdown at {down} s");
    let top = traj.states.iter().map(|x| x[2]).fold(f64::MIN, f64::max);
    assert!(top > 95.0 && top < 140.0, "highest point {top} m");
    // Hover phase: near the 100 m equilibrium.
    let i = traj.t.iter().position(|&t| t >= 85.0).unwrap();
    assert!(
        (traj.states[i][2] - 100.0).abs() < 2.0,
        "z at 85 s: {}",
        traj.states[i][2]
    );
    assert!(traj.states.iter().all(|x| x[2] >= 0.0));
    let _ = SimSettings {
        duration: 1.0,
        dt: 0.1,
        output_dt: 0.1,
        integrator: Default::default(),
    };
}

#[test]
fn sdirk2_flies_the_rk4_flight_to_its_second_order() {
    // Case 1's rotor schedule started at 200 m (no ground events, whose timing is only
    // first order): SDIRK2 at h and h/2 against RK4 at h/8 (its error is O(h⁴), far
    // below). Order 2 means the error falls by 4 when the step is halved.
    let run = |integrator, dt: f64| {
        let s = support::paper(|f| {
            f.sim.duration = 12.0;
            f.sim.dt = dt;
            f.sim.output_dt = 0.5;
            f.sim.integrator = integrator;
            f.environment.ground = false;
            f.initial.state[2] = 200.0;
        });
        let traj = simulate(&s.model, &s.x0, &s.sim, &mut ()).unwrap();
        // The steps counted are the steps taken, whichever integrator ran.
        assert_eq!(traj.steps, (12.0 / dt).round() as u64);
        assert_eq!(traj.summary(&s.model).steps, traj.steps);
        traj
    };
    let h = 0.004;
    let reference = run(tetherlyap_numerics::FixedStep::Rk4, h / 8.0);
    let error = |dt: f64| {
        let b = run(tetherlyap_numerics::FixedStep::Sdirk2, dt);
        assert_eq!(b.t.len(), reference.t.len());
        let (x, y) = (b.states.last().unwrap(), reference.states.last().unwrap());
        x[..12]
            .iter()
            .zip(&y[..12])
            .map(|(u, v)| (u - v).abs())
            .fold(0.0, f64::max)
    };
    let (coarse, fine) = (error(h), error(h / 2.0));
    let z = reference.states.last().unwrap()[2];
    assert!(z > 0.0 && (z - 200.0).abs() > 10.0, "it flies: z = {z} m");
    let ratio = coarse / fine;
    assert!(
        (3.2..5.0).contains(&ratio),
        "error {coarse:e} at h, {fine:e} at h/2: ratio {ratio} (order 2 gives 4)"
    );
}
