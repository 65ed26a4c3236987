//! The winch (docs/model.md §4.5) against what does not come from its code: its two
//! limits (a locked drum is `fixed-length`; a stiff, fast loop on the drone's tension is
//! `constant-tension`), the energy balance with the cable's potential energy integrated
//! over its shape, the loop's characteristic polynomial written out by hand against the
//! AD Jacobian, a tension step against the closed-form second-order response, and its
//! travel limits as errors with the time and state.

use crate::support;

use tetherlyap_model::frames::body_to_earth;
use tetherlyap_model::scenario::{Scenario, ScenarioFile, WinchFile};
use tetherlyap_model::simulate::{Trajectory, simulate};
use tetherlyap_model::tether::{FixedLength, Tether};
use tetherlyap_model::winch::TensionSensor;

/// `paper-flight-winch` changed by `change`, checked and built.
pub(crate) fn winch_flight(change: impl FnOnce(&mut ScenarioFile)) -> Scenario {
    let mut f = ScenarioFile::preset("paper-flight-winch").unwrap();
    change(&mut f);
    f.build("test").unwrap()
}

/// Largest difference of the rigid-body states between two runs over the same rows.
pub(crate) fn largest_difference(a: &Trajectory, b: &Trajectory) -> f64 {
    assert_eq!(a.t.len(), b.t.len());
    a.states
        .iter()
        .zip(&b.states)
        .flat_map(|(x, y)| x[..12].iter().zip(&y[..12]).map(|(p, q)| (p - q).abs()))
        .fold(0.0, f64::max)
}

pub(crate) fn run(s: &Scenario) -> Trajectory {
    simulate(&s.model, &s.x0, &s.sim, &mut ()).unwrap()
}

/// A hover at `(3, 0, 100)` m that moves to `(10, 0, 90)` m between 5 and 15 s, in light
/// turbulence, from rest in the air: 20 s.
pub(crate) fn airborne(f: &mut ScenarioFile) {
    let c = f.controller.as_mut().unwrap();
    c.setpoints = vec![
        vec![0.0, 3.0, 0.0, 100.0, 0.0],
        vec![5.0, 3.0, 0.0, 100.0, 0.0],
        vec![15.0, 10.0, 0.0, 90.0, 0.3],
    ];
    f.initial.state = vec![3.0, 0.0, 100.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    f.sim = tetherlyap_model::scenario::SimFile {
        duration: 20.0,
        dt: 0.002,
        output_dt: 0.02,
        integrator: Default::default(),
    };
    f.phase.clear();
}

#[test]
fn a_locked_drum_is_the_fixed_length_cable() {
    let locked = winch_flight(|f| {
        airborne(f);
        f.tether = support::fixed_length(100.2, 2e5);
        f.winch.as_mut().unwrap().locked = true;
    });
    let fixed = winch_flight(|f| {
        airborne(f);
        f.tether = support::fixed_length(100.2, 2e5);
        f.winch = None;
    });
    let (a, b) = (run(&locked), run(&fixed));
    let d = largest_difference(&a, &b);
    assert!(d < 1e-6, "locked drum vs fixed-length: {d}");
    // The cable is loaded: the comparison is not of two slack cables.
    assert!(a.outputs.iter().all(|o| o.tether.tension > 10.0));
    // A drum too heavy to turn (J = 1e9 kg·m²) is the same limit reached by the dynamics.
    let heavy = winch_flight(|f| {
        airborne(f);
        f.tether = support::fixed_length(100.2, 2e5);
        f.winch.as_mut().unwrap().inertia = 1e9;
    });
    let d = largest_difference(&run(&heavy), &b);
    assert!(d < 1e-6, "immovable drum vs fixed-length: {d}");
}

/// The unstretched length (m) at which the fixed-length cable pulls `tension` (N) at the
/// drone at `pos`, by bisection.
pub(crate) fn length_for_tension(c: FixedLength, pos: [f64; 3], tension: f64) -> f64 {
    let (mut lo, mut hi) = (90.0, 140.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        let t = c.load_at_length(pos, mid).unwrap().0.tension;
        // Paying out slackens the cable.
        if t > tension { lo = mid } else { hi = mid }
    }
    0.5 * (lo + hi)
}

/// The loop's stiffness: a drum of `J` (kg·m²) and the gains `k_p`, `k_i` (1/s), `k_d` (s)
/// (M = J/r² and the gains shrink the tension's error as 1/k_p), with a filter of 0.1 ms.
const STIFFER: [(f64, f64, f64, f64); 3] = [
    (1e-4, 30.0, 1e3, 0.03),
    (1e-5, 100.0, 1e4, 0.01),
    (1e-6, 300.0, 1e5, 0.003),
];

/// The elastic catenary's length (m, EA = 2e5 N) that holds 2 N (the preset's setpoint)
/// at the winch with the drone at `(3, 0, h)`: the hanging cable's weight more at the drone.
pub(crate) fn winch_length(h: f64) -> f64 {
    let lambda = support::cable_weight();
    let cable = FixedLength::new(lambda, 100.0, 2e5).with_ground(true);
    length_for_tension(cable, [3.0, 0.0, h], 2.0 + lambda * h)
}

#[test]
fn a_stiff_fast_loop_on_the_drones_tension_is_the_constant_tension_winch() {
    // Both at 0.1 ms (the stiffest loop's step), so that the integrator's error is the same.
    let tension = 18.0;
    let baseline = winch_flight(|f| {
        airborne(f);
        f.tether = support::constant_tension(tension);
        f.winch = None;
        f.sim.dt = 1e-4;
    });
    let want = run(&baseline);
    let lambda = baseline.model.tether.weight_per_length().unwrap();
    // Nearly inextensible (the constant-tension cable is), paid out to 18 N at the drone.
    let ea = 1e9;
    let cable = FixedLength::new(lambda, 100.0, ea).with_ground(true);
    let l0 = length_for_tension(cable, [3.0, 0.0, 100.0], tension);
    let mut differences = Vec::new();
    for &(inertia, kp, ki, kd) in &STIFFER {
        let s = winch_flight(|f| {
            airborne(f);
            f.tether = support::fixed_length(l0, ea);
            let w = f.winch.as_mut().unwrap();
            *w = WinchFile::new(tension);
            w.sensor = TensionSensor::Drone;
            (w.inertia, w.kp, w.ki, w.kd) = (inertia, kp, ki, kd);
            (w.viscous, w.coulomb) = (0.0, 0.0);
            w.derivative_filter = 1e-4;
            (w.torque_max, w.speed_max) = (1e6, 1e6);
            f.sim.dt = 1e-4;
        });
        let got = run(&s);
        // The drum does turn: the flight pays several metres out.
        let travel = drum_travel(&got);
        assert!(travel > 1.0, "travel {travel} m");
        differences.push(largest_difference(&got, &want));
    }
    // Each stiffer loop is closer, and the stiffest within 1e-6 over the 20 s.
    for w in differences.windows(2) {
        assert!(w[1] < 0.2 * w[0], "{differences:?}");
    }
    assert!(differences[2] < 1e-6, "{differences:?}");
}

/// The energy of `s`'s model at `(t, x)` (J): the vehicle's kinetic and potential, the
/// cable's energy (the elastic catenary's potential by quadrature of its shape; the
/// lumped-mass chain's written out in [`crate::winch_lumped_mass::cable_energy`]) and the
/// drum's kinetic energy; and the power (W) into it: thrust and rotor torques, the air's
/// drag, the winch motor, and (apart) the drum's friction loss and the cable's dampers'.
pub(crate) fn energy_and_power(s: &Scenario, t: f64, x: &[f64]) -> (f64, [f64; 5]) {
    let m = &s.model;
    let veh = &m.vehicle;
    let (v, w) = ([x[6], x[7], x[8]], [x[9], x[10], x[11]]);
    let kinetic = 0.5 * veh.mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
        + 0.5 * (0..3).map(|k| veh.inertia[k] * w[k] * w[k]).sum::<f64>();
    let potential = veh.mass * m.env.gravity * x[2];
    let wo = m.winch_offset();
    let (length, rate) = (x[wo], x[wo + 1]);
    let (cable_energy, dampers) = match &m.tether {
        Tether::FixedLength(cable) => (
            FixedLength { length, ..*cable }
                .potential_energy([x[0], x[1], x[2]])
                .unwrap(),
            0.0,
        ),
        Tether::LumpedMass(cable) => crate::winch_lumped_mass::cable_energy(m, cable, x),
        _ => panic!("a cable a winch drives"),
    };
    let winch = m.winch.as_ref().unwrap();
    let omega = rate / winch.radius;
    let drum = 0.5 * winch.inertia * omega * omega;
    let u = m.rotors.mix(m.command(t, x));
    let thrust = u[0] * v[2] + u[1] * w[0] + u[2] * w[1] + u[3] * w[2];
    let r1 = body_to_earth(x[3], x[4], x[5]);
    let wind = m.wind.velocity(t);
    let wb: Vec<f64> = (0..3)
        .map(|k| (0..3).map(|i| r1[i][k] * wind[i]).sum())
        .collect();
    let mut aero = 0.0;
    for k in 0..3 {
        let rel = v[k] - wb[k];
        let drag = rel * veh.drag_linear[k] + rel.abs() * rel * veh.drag_quadratic[k];
        aero -= drag * v[k] + veh.drag_rotational[k] * w[k] * w[k];
    }
    let st = m.winch_state(t, x).unwrap().unwrap();
    let motor = -st.torque * omega;
    let friction = st.friction * omega;
    (
        kinetic + potential + cable_energy + drum,
        [thrust, aero, motor, friction, dampers],
    )
}

/// The energy balance of a run of `s` sampled every `sim.output_dt`: the change of energy,
/// the work put in (thrust, air, motor, less the drum's friction and the cable's dampers),
/// the work done (the sum of the powers' magnitudes) and the motor's work (J), each power
/// by Simpson's rule.
pub(crate) struct Balance {
    pub change: f64,
    pub input: f64,
    pub done: f64,
    pub motor: f64,
}

pub(crate) fn balance(s: &Scenario, traj: &Trajectory) -> Balance {
    let rows: Vec<(f64, [f64; 5])> = traj
        .t
        .iter()
        .zip(&traj.states)
        .map(|(t, x)| energy_and_power(s, *t, x))
        .collect();
    let n = rows.len() - 1;
    assert_eq!(n % 2, 0, "Simpson's rule needs an even number of intervals");
    let h = s.sim.output_dt;
    let simpson = |f: &dyn Fn(&[f64; 5]) -> f64| -> f64 {
        (0..=n)
            .map(|i| {
                let c = if i == 0 || i == n {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                c * f(&rows[i].1)
            })
            .sum::<f64>()
            * h
            / 3.0
    };
    Balance {
        change: rows[n].0 - rows[0].0,
        input: simpson(&|p| p[0] + p[1] + p[2] - p[3] - p[4]),
        done: simpson(&|p| p.iter().map(|v| v.abs()).sum()),
        motor: simpson(&|p| p[2]).abs(),
    }
}

#[test]
fn the_motors_work_less_the_friction_is_the_change_of_energy_plus_the_air_and_thrust_work() {
    // The airborne move in a steady wind, without turbulence or noise (whose held samples
    // would make the power jump); a milder Coulomb regularisation for the quadrature.
    // A climb of 2 m to a hover at (3, 0, 100) m, from a cable at 2 N (its setpoint) at
    // the winch; no setpoint corners (the controller's feed-forward would jump there).
    let l0 = winch_length(98.0);
    let s = winch_flight(|f| {
        climb_in_wind(f);
        f.tether = support::fixed_length(l0, 2e5);
        f.winch.as_mut().unwrap().coulomb_speed = 0.5;
        f.sim.duration = 10.0;
        f.sim.dt = 1e-3;
        f.sim.output_dt = 1e-3;
    });
    let traj = run(&s);
    // 1e-8 of the work done (the issue asks for 1e-6): tight enough that the strain term of
    // the drum's pull, T_w²/(2EA) times the length paid out (2e-5 J here), would show.
    let Balance { done, motor, .. } = assert_balanced(&s, &traj, 1e-8);
    // The drum did real work: the test is not of a winch standing still.
    assert!(motor > 1e-3 * done, "motor work {motor} J of {done} J");
}

/// The drum's travel over a flight: the longest less the shortest length paid out (m).
pub(crate) fn drum_travel(traj: &Trajectory) -> f64 {
    let lengths = traj.outputs.iter().map(|o| o.winch.unwrap().length);
    lengths.clone().fold(f64::MIN, f64::max) - lengths.fold(f64::MAX, f64::min)
}

/// Airborne at 98 m, a climb of 2 m to a hover at (3, 0, 100) m in a steady wind of
/// (2, −1, 0) m/s, no turbulence, no sensor noise.
pub(crate) fn climb_in_wind(f: &mut ScenarioFile) {
    airborne(f);
    f.controller.as_mut().unwrap().setpoints = vec![vec![0.0, 3.0, 0.0, 100.0, 0.0]];
    f.initial.state[2] = 98.0;
    f.wind.dryden = None;
    f.wind.steady = [2.0, -1.0, 0.0];
    f.sensors = None;
}

/// The flight's energy [`balance`], its residual `|ΔE − work in|` asserted within
/// `tolerance` of the work done.
pub(crate) fn assert_balanced(s: &Scenario, traj: &Trajectory, tolerance: f64) -> Balance {
    let b = balance(s, traj);
    let residual = (b.change - b.input).abs();
    eprintln!(
        "ΔE = {} J, work in {} J, residual {residual} J of {} J done, motor {} J",
        b.change, b.input, b.done, b.motor
    );
    assert!(
        residual <= tolerance * b.done,
        "ΔE = {} J, work in {} J, residual {residual} J of {} J done",
        b.change,
        b.input,
        b.done
    );
    b
}

/// The winch's block of the AD Jacobian at a hover (the drone's states held) has the roots
/// of the loop's characteristic polynomial, written out by hand from the drum's equation
/// and the control law: with `M = J/r²`, `b = (c + τ_c/ω_c)/r²`, the cable's stiffness at
/// the winch `k = −∂T_w/∂L` and the pull's `k_P = k (1 + T_w/EA)` (both by central
/// differences of the catenary), and the filter's `1/τ_d`,
/// `(M s² + b s + k_P + k_p k)(s + 1/τ_d) s + k_d k s²/τ_d + k_i k (s + 1/τ_d) = 0`.
#[test]
fn the_hover_linearisation_has_the_tension_loops_characteristic_roots() {
    use nalgebra::DMatrix;
    use tetherlyap_numerics::jacobian::jacobian;
    // The preset's hover: 2 N at the winch under 100 m of vertical cable.
    let l0 = winch_length(100.0);
    let s = winch_flight(|f| {
        airborne(f);
        f.tether = support::fixed_length(l0, 2e5);
    });
    let m = &s.model;
    let w = m.winch.clone().unwrap();
    let (off, nw) = (m.winch_offset(), w.states());
    assert_eq!(nw, 4);
    let x = s.x0.clone();
    let n = tetherlyap_numerics::Flow::dim(m);
    let j = jacobian(m, 1.0, &x).unwrap();
    let block = DMatrix::from_fn(nw, nw, |r, c| j[(off + r) * n + off + c]);
    let mut eig: Vec<(f64, f64)> = block
        .complex_eigenvalues()
        .iter()
        .map(|c| (c.re, c.im))
        .collect();
    // The cable's stiffness at the winch by central differences of the solve.
    let Tether::FixedLength(cable) = &m.tether else {
        panic!()
    };
    let drone = [x[0], x[1], x[2]];
    let l = x[off];
    let tw = |l: f64| cable.load_at_length(drone, l).unwrap().1;
    let dl = 1e-5;
    let k = -(tw(l + dl) - tw(l - dl)) / (2.0 * dl);
    let ea = cable.stiffness;
    let kp_pull = k * (1.0 + tw(l) / ea);
    let r = w.radius;
    let mass = w.inertia / (r * r);
    let b = (w.viscous + w.coulomb / w.coulomb_speed) / (r * r);
    let fd = 1.0 / w.derivative_filter;
    // Expanded: M s⁴ + (b + M fd) s³ + (k_P + k_p k + b fd + k_d k fd) s²
    //           + ((k_P + k_p k) fd + k_i k) s + k_i k fd.
    let c = [
        (b + mass * fd) / mass,
        (kp_pull + w.kp * k + b * fd + w.kd * k * fd) / mass,
        ((kp_pull + w.kp * k) * fd + w.ki * k) / mass,
        w.ki * k * fd / mass,
    ];
    let mut comp = DMatrix::zeros(4, 4);
    for i in 0..4 {
        comp[(0, i)] = -c[i];
    }
    for i in 1..4 {
        comp[(i, i - 1)] = 1.0;
    }
    let want: Vec<(f64, f64)> = comp
        .complex_eigenvalues()
        .iter()
        .map(|c| (c.re, c.im))
        .collect();
    for w in &want {
        let (i, d) = eig
            .iter()
            .enumerate()
            .map(|(i, e)| (i, (e.0 - w.0).hypot(e.1 - w.1)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        assert!(
            d < 1e-5 * w.0.hypot(w.1),
            "root {w:?}: nearest {:?}",
            eig[i]
        );
        eig.remove(i);
    }
    // The preset's hover (docs/model.md §4.5): the 2 N at the winch leave the cable's
    // lower part sagging, k ≈ 105 N/m (not EA/L = 2,000 N/m); the loop is stable, its slow
    // pair (the integral's, near −0.93 ± 2.37i) damped with ζ > 0.3.
    assert!((k - 105.0).abs() < 5.0, "k = {k} N/m");
    assert!(want.iter().all(|w| w.0 < -0.5), "{want:?}");
    assert!(want.iter().all(|w| -w.0 / w.0.hypot(w.1) > 0.3), "{want:?}");
}

/// A second-order winch loop (proportional only, no derivative, no Coulomb friction) on a
/// linear cable `T = T₀ − k (L − L₀)` steps its setpoint: the overshoot is
/// `exp(−ζπ/√(1 − ζ²))` and the 2 % settling time the envelope's, `ln(50/√(1 − ζ²))/(ζ ω_n)`,
/// of `M L̈ + b L̇ + k (1 + k_p) L = …`.
#[test]
fn a_tension_step_has_the_closed_form_second_order_response() {
    use tetherlyap_model::winch::Winch;
    let (t0, k, l0) = (10.0, 500.0, 50.0);
    let w = Winch {
        radius: 0.05,
        inertia: 0.005,
        torque_max: 1e6,
        speed_max: 1e6,
        viscous: 0.05,
        coulomb: 0.0,
        coulomb_speed: 1.0,
        length_min: 1.0,
        length_max: 100.0,
        kp: 3.0,
        ki: 0.0,
        kd: 0.0,
        derivative_filter: 0.01,
        feedforward: true,
        setpoint: vec![(0.0, t0), (1e-9, t0 + 1.0)],
        sensor: TensionSensor::Winch,
        locked: false,
    };
    let tension = |l: f64| t0 - k * (l - l0);
    let rhs = |t: f64, x: &[f64; 3]| -> [f64; 3] {
        let y = tension(x[0]);
        let mut d = [0.0; 3];
        w.rhs(t, x, y, y, &mut d).unwrap();
        d
    };
    // RK4 at 0.1 ms over 3 s.
    let (dt, steps) = (1e-4, 30_000);
    let mut x = [l0, 0.0, 0.0];
    let mut ys = Vec::with_capacity(steps + 1);
    for i in 0..steps {
        let t = i as f64 * dt;
        let k1 = rhs(t, &x);
        let a = |k: &[f64; 3], h: f64| std::array::from_fn(|j| x[j] + h * k[j]);
        let k2 = rhs(t + dt / 2.0, &a(&k1, dt / 2.0));
        let k3 = rhs(t + dt / 2.0, &a(&k2, dt / 2.0));
        let k4 = rhs(t + dt, &a(&k3, dt));
        for j in 0..3 {
            x[j] += dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
        ys.push(tension(x[0]));
    }
    let r = w.radius;
    let mass = w.inertia / (r * r);
    let b = w.viscous / (r * r);
    let stiff = k * (1.0 + w.kp);
    let wn = (stiff / mass).sqrt();
    let zeta = b / (2.0 * (mass * stiff).sqrt());
    assert!(zeta > 0.1 && zeta < 0.7, "ζ = {zeta}");
    // Final value: k (1 + k_p) ΔT / (k + k_p k) = ΔT.
    let final_value = t0 + 1.0;
    let peak = ys.iter().cloned().fold(f64::MIN, f64::max);
    let overshoot = (peak - final_value) / 1.0;
    let want = (-zeta * std::f64::consts::PI / (1.0 - zeta * zeta).sqrt()).exp();
    assert!(
        (overshoot - want).abs() < 1e-3 * want,
        "overshoot {overshoot} vs {want}"
    );
    let last_out = ys
        .iter()
        .rposition(|y| (y - final_value).abs() > 0.02)
        .unwrap();
    let settle = (last_out + 1) as f64 * dt;
    let envelope = (50.0 / (1.0 - zeta * zeta).sqrt()).ln() / (zeta * wn);
    // The response first stays within 2 % at or before the envelope does.
    assert!(
        settle <= envelope + dt,
        "settled {settle} s, envelope {envelope} s"
    );
    assert!(
        settle > 0.7 * envelope,
        "settled {settle} s, envelope {envelope} s"
    );
}

#[test]
fn a_winch_refuses_what_it_cannot_drive_naming_the_key() {
    let build = |change: &dyn Fn(&mut ScenarioFile)| {
        let mut f = ScenarioFile::preset("paper-flight-winch").unwrap();
        change(&mut f);
        f.build("test").unwrap_err()
    };
    let e = build(&|f| f.tether = support::constant_tension(20.0));
    assert_eq!(e.key, "winch");
    assert!(e.message.contains("fixed-length"), "{e}");
    let e = build(&|f| f.tether = support::fixed_length(300.0, 2e5));
    assert_eq!(e.key, "tether.length");
    assert!(e.message.contains("winch.length_max"), "{e}");
    let e = build(&|f| {
        f.winch.as_mut().unwrap().tension =
            tetherlyap_model::scenario::WinchSetpoint::Schedule(vec![
                vec![0.0, 2.0],
                vec![0.0, 3.0],
            ]);
    });
    assert_eq!(e.key, "winch.tension[1]");
    let e = build(&|f| f.winch.as_mut().unwrap().inertia = -1.0);
    assert_eq!(e.key, "winch.inertia");
    // From text: a key the table does not have, by name.
    let text = ScenarioFile::preset("paper-flight-winch")
        .unwrap()
        .to_toml()
        .replace("[winch]\n", "[winch]\ngain = 3.0\n");
    let e = Scenario::from_toml(&text, "w.toml").unwrap_err();
    assert!(e.to_string().contains("gain"), "{e}");
}

#[test]
fn a_drum_run_to_its_travel_limit_stops_with_the_time_and_state() {
    // The vehicle climbs to 100 m but the drum holds 60 m: empty at the climb.
    let s = winch_flight(|f| f.winch.as_mut().unwrap().length_max = 60.0);
    let failure = simulate(&s.model, &s.x0, &s.sim, &mut ()).unwrap_err();
    let text = failure.error.to_string();
    assert!(
        text.contains("drum is empty") && text.contains("winch.length_max"),
        "{text}"
    );
    let (t, state) = failure.error.time_and_state().unwrap();
    assert!(t > 5.0 && t < 20.0, "t = {t}");
    // The last good state: within a step of the limit.
    assert!(state[s.model.winch_offset()] > 59.9, "{state:?}");
    // What finished is kept.
    assert!(failure.partial.t.len() > 100);
    // A setpoint that reels in hard when the vehicle stands at the winch's foot: the
    // cable's end.
    let s = winch_flight(|f| {
        f.tether = support::fixed_length(3.0, 2e5);
        f.winch.as_mut().unwrap().length_min = 2.9;
        f.winch.as_mut().unwrap().tension =
            tetherlyap_model::scenario::WinchSetpoint::Constant(90.0);
    });
    let failure = simulate(&s.model, &s.x0, &s.sim, &mut ()).unwrap_err();
    assert!(
        failure.error.to_string().contains("cable in to its end"),
        "{}",
        failure.error
    );
}
