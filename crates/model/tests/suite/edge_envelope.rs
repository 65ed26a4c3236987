//! Flights a new user flies first, at the edges of the envelope (issue 9). Each section is
//! named after what broke:
//! 1. wind from the ground — the paper catenary's horizontal tension was unbounded at
//!    z → 0 beside the winch ("trajectory escaped" at lift-off in 6 m/s wind);
//! 2. a grounded vehicle slid with the wind (positions not held while resting);
//! 3. a constant-tension winch made lift-off chatter every step (the cable was left out of
//!    the lift-off condition);
//! 4. the end of the simulation was reported as a touchdown;
//! 5. `paper-flight` crashed at −5 m/s with a rotor saturated;
//! 6. a shortened run was refused because its phases reached beyond it;
//! 7. the lumped-mass tension converged like 1/N (the drone's half segment left out);
//! 8. fixed-length and the lumped-mass start put the cable under ground;
//! 9. fixed-length reported the unstretched length as the cable length;
//! 12. Dryden's `u` lay along east whatever the mean wind;
//! 13. SDIRK2 stopped as a cable of many nodes was picked up off the ground (the segment
//!     damper's force jumped where a segment turned taut, the ground's where a node
//!     lifted off: a stage equation with no solution).
//!
//! Items 10 (lyap's step) and 11 (phase detection) are tested in the CLI and the
//! flight-log module.

use crate::support;
use tetherlyap_model::analysis::{AirborneEnd, AnalysisError, AnalysisSettings, analyze};

use tetherlyap_model::scenario::{DrydenFile, PhaseFile, Scenario, ScenarioFile, TetherFile};
use tetherlyap_model::simulate::{Event, SimError, simulate};
use tetherlyap_model::tether::{
    ConstantTension, FixedLength, LumpedMass, PaperCatenary, Tether, TetherError,
};
use tetherlyap_numerics::Flow;

/// The paper's cable: λ = ρ s g (N/m).
const LAMBDA: f64 = 2000.0 * std::f64::consts::PI * 1.5e-3 * 1.5e-3 * 9.81;

// ---- 1. Wind from the ground --------------------------------------------------------

#[test]
fn wind_from_the_ground_flies_with_every_tether() {
    let models = [
        TetherFile::PaperCatenary(support::cable()),
        support::constant_tension(10.0),
        support::fixed_length(120.0, 2e5),
        support::lumped_mass(120.0, 2e5, 8),
        TetherFile::None,
    ];
    for tether in models {
        let name = tether.model_name();
        let s = support::paper(|f| {
            f.wind.steady = [6.0, 6.0, 0.0];
            f.sim.duration = 60.0;
            f.tether = tether;
        });
        let traj = match simulate(&s.model, &s.x0, &s.sim, &mut ()) {
            Ok(t) => t,
            // A winch whose tension cannot hold the cable up stops the flight for that
            // physical reason, after the vehicle has climbed.
            Err(f) => match f.error {
                SimError::Tether {
                    error: TetherError::TensionTooLow { h, .. },
                    ..
                } => {
                    assert!(h > 50.0, "{name}: stopped at {h} m");
                    f.partial
                }
                e => panic!("{name}: {e}"),
            },
        };
        let lift_offs = traj
            .events
            .iter()
            .filter(|e| matches!(e, Event::LiftOff(_)))
            .count();
        assert_eq!(lift_offs, 1, "{name}: {:?}", traj.events);
        let top = traj.states.iter().map(|x| x[2]).fold(0.0, f64::max);
        let drift = traj.states.last().map(|x| x[0].hypot(x[1])).unwrap();
        assert!(
            top > 50.0 && drift > 5.0,
            "{name}: top {top} m, drift {drift} m"
        );
    }
}

/// Central-difference check of a tether load's force (f64) against its dual-number
/// derivatives, at `pos`.
fn check_force_derivatives(t: &Tether, pos: [f64; 3], label: &str) {
    use tetherlyap_numerics::Jet;
    for j in 0..3 {
        let mut p = pos.map(|v| Jet::<1>::new(v, [0.0]));
        p[j] = Jet::new(pos[j], [1.0]);
        let ad = t.load(p).unwrap().force.map(|f| f.du[0]);
        let h = 1e-6 * pos[j].abs().max(1.0);
        let (mut a, mut b) = (pos, pos);
        a[j] += h;
        b[j] -= h;
        let (fa, fb) = (t.load(a).unwrap().force, t.load(b).unwrap().force);
        for i in 0..3 {
            let fd = (fa[i] - fb[i]) / (2.0 * h);
            assert!(
                (fd - ad[i]).abs() < 1e-5 * (1.0 + ad[i].abs()),
                "{label}: ∂F{i}/∂x{j} AD {} FD {fd} at {pos:?}",
                ad[i]
            );
        }
    }
}

#[test]
fn constant_tension_on_the_ground_is_the_mooring_line_solution() {
    // Checked against the geometry, not the formulas of the code: the hanging part is a
    // catenary of parameter a = H/λ with its vertex on the ground, passing through the
    // drone; the tension at the drone is the winch's.
    let td = 20.0;
    let c = Tether::ConstantTension(ConstantTension::new(LAMBDA, td).with_ground(true));
    for &(d, h) in &[(60.0, 5.0), (30.0, 0.5), (80.0, 20.0)] {
        let l = c.load([d * 0.6, d * 0.8, h]).unwrap();
        let (hz, v) = (l.horizontal, -l.force[2]);
        let a = hz / LAMBDA;
        let r = a * (v / hz).asinh(); // horizontal span of the hanging part
        assert!(r < d, "({d}, {h}): the cable should touch down");
        assert!(
            (a * ((r / a).cosh() - 1.0) - h).abs() < 1e-9 * h.max(1.0),
            "{l:?}"
        );
        assert!((hz.hypot(v) - td).abs() < 1e-9 * td);
        // Paid-out length: on the ground d − r, hanging a sinh(r/a).
        assert!((l.length - (d - r + a * (r / a).sinh())).abs() < 1e-9 * d);
        check_force_derivatives(&c, [d * 0.6, d * 0.8, h], "constant-tension grounded");
    }
    // Without ground contact the same winch holds the free catenary (it dips below z = 0).
    let free = ConstantTension::new(LAMBDA, td)
        .load([60.0, 0.0, 5.0])
        .unwrap();
    let grounded = c.load([60.0, 0.0, 5.0]).unwrap();
    assert!(free.horizontal < grounded.horizontal);
    // Continuity where the vertex reaches the winch: d = r_g.
    let h = 10.0;
    let a = td / LAMBDA - h;
    let rg = a * (1.0 + h / a).acosh();
    let (lo, hi) = (
        c.load([rg - 1e-6, 0.0, h]).unwrap(),
        c.load([rg + 1e-6, 0.0, h]).unwrap(),
    );
    assert!(
        (lo.horizontal - hi.horizontal).abs() < 1e-6,
        "{lo:?} {hi:?}"
    );
    assert!((lo.force[2] - hi.force[2]).abs() < 1e-6);
    // Resting on the ground at the winch the cable pulls straight down; beside it, flat.
    assert_eq!(c.load([0.0, 0.0, 0.0]).unwrap().force, [0.0, 0.0, -td]);
    let flat = c.load([3.0, 4.0, 0.0]).unwrap();
    assert!((flat.force[0] + 0.6 * td).abs() < 1e-12 && flat.force[2] == 0.0);
}

#[test]
fn paper_catenary_pays_out_near_the_ground() {
    let c = Tether::PaperCatenary(PaperCatenary::new(LAMBDA).with_ground(true));
    // Continuous where h/d = 1/acosh 2 (the branch boundary), bounded as h → 0.
    let d = 50.0;
    let hb = d / 2f64.acosh();
    let (lo, hi) = (
        c.load([d, 0.0, hb - 1e-7]).unwrap(),
        c.load([d, 0.0, hb + 1e-7]).unwrap(),
    );
    assert!(
        (lo.horizontal - hi.horizontal).abs() < 1e-5,
        "{lo:?} {hi:?}"
    );
    assert!((lo.force[2] - hi.force[2]).abs() < 1e-5);
    assert!((lo.tension - hi.tension).abs() < 1e-5);
    for h in [1.0, 1e-2, 1e-6] {
        let l = c.load([d, 0.0, h]).unwrap();
        assert!((l.horizontal - LAMBDA * h).abs() < 1e-12, "{l:?}");
        assert!((l.tension - 2.0 * LAMBDA * h).abs() < 1e-12);
    }
    // The paper's own branch where it applies: unchanged (no ground flag = the paper).
    let paper = PaperCatenary::new(LAMBDA).load([10.0, 0.0, 100.0]);
    assert_eq!(c.load([10.0, 0.0, 100.0]).unwrap(), paper);
    check_force_derivatives(&c, [30.0, 10.0, 5.0], "paper-catenary grounded");
}

/// The static shape of an elastic cable marched from the drone with the tension `(H, V)`
/// there (fine steps in unstretched arc length, the tension's vertical part losing λ per
/// metre): `(r, z)` where it reaches `V = 0` (or the winch's end), and the unstretched
/// length hanging. An independent check of the closed forms.
fn march(lam: f64, l0: f64, ea: f64, d: f64, h: f64, hz: f64, v: f64) -> (f64, f64, f64) {
    let n = 400_000;
    let ds = l0 / n as f64;
    let (mut r, mut z, mut vv) = (d, h, v);
    let mut s = 0.0;
    for _ in 0..n {
        if vv <= 0.0 {
            break;
        }
        // Midpoint rule on the tension direction over the step.
        let vm = vv - 0.5 * lam * ds.min(vv / lam);
        let step = ds.min(vv / lam);
        let t = hz.hypot(vm);
        r -= step * (1.0 + t / ea) * hz / t;
        z -= step * (1.0 + t / ea) * vm / t;
        vv -= lam * step;
        s += step;
    }
    (r, z, s)
}

#[test]
fn fixed_length_cable_lies_on_the_ground_instead_of_under_it() {
    let (l0, ea) = (120.0, 2e5);
    let c = FixedLength::new(LAMBDA, l0, ea).with_ground(true);
    for &(d, h) in &[(40.0, 85.0), (100.0, 25.0), (112.0, 10.0)] {
        let l = c.load([d, 0.0, h]).unwrap();
        let (hz, v) = (l.horizontal, -l.force[2]);
        assert!(v < LAMBDA * l0, "({d}, {h}): should touch down, {l:?}");
        // March the cable down from the drone to its touchdown; the rest (L0 − hanging)
        // lies on the ground stretched by H/EA and must end at the winch.
        let (r, z, hanging) = march(LAMBDA, l0, ea, d, h, hz, v);
        assert!(z.abs() < 1e-5 * h, "({d}, {h}): touchdown at z = {z}");
        let rest = (l0 - hanging) * (1.0 + hz / ea);
        assert!((r - rest).abs() < 1e-5 * d, "({d}, {h}): r {r} vs {rest}");
        assert!((c.grounded_length([d, 0.0, h]) - (l0 - hanging)).abs() < 1e-4);
        check_force_derivatives(
            &Tether::FixedLength(c),
            [d * 0.8, d * 0.6, h],
            "fixed-length grounded",
        );
    }
    // 120 m of cable at 100 m above the winch: 20 m lie slack on the ground, the rest
    // hangs straight down: the pull is the weight of 100 m of cable (not 15.26 N).
    let above = c.load([0.0, 0.0, 100.0]).unwrap();
    assert!((-above.force[2] - LAMBDA * 100.0).abs() < 1e-3, "{above:?}");
    assert!(above.horizontal.abs() < 1e-12);
    // Continuity across V = λL0 (vertex at the winch): find the height where the free
    // solution takes over at d = 70 m and compare the loads just below and above it.
    let v_at = |h: f64| -c.load([70.0, 0.0, h]).unwrap().force[2] - LAMBDA * l0;
    let (mut lo, mut hi) = (60.0, 98.0);
    assert!(v_at(lo) < 0.0 && v_at(hi) > 0.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if v_at(mid) < 0.0 { lo = mid } else { hi = mid }
    }
    let (a, b) = (
        c.load([70.0, 0.0, lo - 1e-6]).unwrap(),
        c.load([70.0, 0.0, hi + 1e-6]).unwrap(),
    );
    assert!((a.horizontal - b.horizontal).abs() < 1e-3, "{a:?} {b:?}");
    assert!((a.force[2] - b.force[2]).abs() < 1e-3, "{a:?} {b:?}");
}

#[test]
fn trim_with_slack_on_the_ground() {
    let s = support::paper(|f| {
        f.tether = support::fixed_length(120.0, 2e5);
    });
    let p = tetherlyap_model::trim::hover_rpm(&s.model, 100.0).unwrap();
    assert!((p.tether_pull - LAMBDA * 100.0).abs() < 1e-3, "{p:?}");
}

// ---- 2. A grounded vehicle stays put -----------------------------------------------------

#[test]
fn grounded_vehicle_stays_put_in_wind() {
    for dt in [0.01, 0.002] {
        let s = support::paper(|f| {
            f.tether = TetherFile::None;
            f.wind.steady = [6.0, 0.0, 0.0];
            f.rotors = support::schedule(&[[0.0, 0.0, 0.0, 0.0, 0.0]]);
            f.sim.duration = 100.0;
            f.sim.dt = dt;
            f.sim.output_dt = 0.1;
            f.phase.clear();
            f.initial.state = vec![1.5, -2.0, 0.0, 0.0, 0.0, 0.7, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        });
        let traj = simulate(&s.model, &s.x0, &s.sim, &mut ()).unwrap();
        for x in &traj.states {
            assert_eq!(&x[..6], &[1.5, -2.0, 0.0, 0.0, 0.0, 0.7], "dt {dt}");
        }
    }
}

// ---- 3. Constant-tension lift-off ---------------------------------------------------------

#[test]
fn constant_tension_winch_that_cannot_be_lifted_says_so_once() {
    // 14 N at the drone: the paper preset's 10,800 rpm give mg + 13.87 N, short of it.
    let s = support::paper(|f| {
        f.tether = support::constant_tension(14.0);
    });
    let traj = simulate(&s.model, &s.x0, &s.sim, &mut ()).unwrap();
    assert!(
        traj.events.is_empty(),
        "{:?}",
        &traj.events[..4.min(traj.events.len())]
    );
    assert!(traj.never_lifted_off());
    let margin = traj.ground_margin.unwrap();
    assert!(margin < 0.0 && margin > -1.0, "{margin}");
    match analyze(&s, &AnalysisSettings::default(), &mut ()) {
        Err(AnalysisError::NeverAirborne { margin: m }) => assert_eq!(m, margin),
        other => panic!("{other:?}"),
    }
    // 10 N: one lift-off, when the thrust exceeds mg + 10 N, then a climb.
    let s = support::paper(|f| {
        f.tether = support::constant_tension(10.0);
        f.sim.duration = 30.0;
    });
    let traj = simulate(&s.model, &s.x0, &s.sim, &mut ()).unwrap();
    assert_eq!(traj.events.len(), 1, "{:?}", traj.events);
    assert!(traj.states.last().unwrap()[2] > 10.0);
}

// ---- 4. Touchdown only when it touches down -----------------------------------------------

#[test]
fn end_of_simulation_is_not_a_touchdown() {
    for tether in [
        TetherFile::PaperCatenary(support::cable()),
        TetherFile::None,
    ] {
        let name = tether.model_name();
        let s = support::paper(|f| {
            f.sim.duration = 50.0;
            f.tether = tether;
        });
        let a = analyze(&s, &AnalysisSettings::default(), &mut ()).unwrap();
        assert_eq!(a.airborne_end, AirborneEnd::EndOfSimulation, "{name}");
        assert_eq!(a.airborne.1, 50.0);
        assert!(a.trajectory.states.last().unwrap()[2] > 10.0);
    }
    let s = Scenario::paper().unwrap();
    let a = analyze(&s, &AnalysisSettings::default(), &mut ()).unwrap();
    assert_eq!(a.airborne_end, AirborneEnd::Touchdown);
}

/// A vehicle that hops: started 0.3 m up and falling at 2 m/s, it touches the ground at
/// once, then the climb lifts it off again. The flight is the longest airborne span, not
/// the hop (before, every later phase had "no airborne part").
#[test]
fn a_hop_after_lift_off_is_not_the_flight() {
    let overrides = [
        ("tether.model", toml::Value::from("constant-tension")),
        ("tether.tension", 18.0.into()),
        (
            "initial.state",
            toml::Value::Array(
                [0.0, 0.0, 0.3, 0.0, 0.0, 0.0, 0.0, 0.0, -2.0, 0.0, 0.0, 0.0]
                    .map(toml::Value::from)
                    .to_vec(),
            ),
        ),
        ("sim.duration", 80.0.into()),
        (
            "phase",
            toml::Value::Array(vec![
                toml::from_str::<toml::Table>("name = \"hover\"\nstart = 30.0\nend = 80.0")
                    .unwrap()
                    .into(),
            ]),
        ),
    ];
    let o: Vec<_> = overrides
        .iter()
        .map(|(k, v)| tetherlyap_model::scenario::overrides::Override::new(*k, v.clone()))
        .collect();
    let s = Scenario::preset_with("paper-flight", &o, "test").unwrap();
    let a = analyze(
        &s,
        &AnalysisSettings {
            exponents: Some(1),
            ..Default::default()
        },
        &mut (),
    )
    .unwrap();
    let spans = tetherlyap_model::analysis::airborne_spans(&a.trajectory);
    assert!(spans.len() >= 2, "{spans:?}");
    assert!(spans[0].0 == 0.0 && spans[0].1 < 1.0, "the hop: {spans:?}");
    let longest = spans.iter().map(|s| s.1 - s.0).fold(0.0, f64::max);
    assert_eq!(a.airborne.1 - a.airborne.0, longest);
    assert!(
        a.airborne.0 < 30.0 && a.airborne.1 == 80.0,
        "{:?}",
        a.airborne
    );
    let hover = &a.phases[0];
    assert!(hover.spectrum.is_some(), "{:?}", hover.note);
    assert!(a.flight.note.contains("airborne"), "{}", a.flight.note);
}

// ---- 5. A landing, not a crash --------------------------------------------------------

#[test]
fn paper_flight_lands_gently_without_saturating() {
    let s = support::paper_flight(|f| {
        f.sim.output_dt = 0.002;
    });
    let traj = simulate(&s.model, &s.x0, &s.sim, &mut ()).unwrap();
    let touchdown = traj
        .events
        .iter()
        .find_map(|e| match e {
            Event::Touchdown(t) => Some(*t),
            _ => None,
        })
        .expect("a touchdown");
    assert!(touchdown > 113.0 && touchdown < 114.0, "{touchdown}");
    // Vertical speed in E just before the touchdown: ż = R1[2]·v.
    let k = traj.t.iter().position(|&t| t >= touchdown).unwrap() - 1;
    let x = &traj.states[k];
    let r1 = tetherlyap_model::frames::body_to_earth(x[3], x[4], x[5]);
    let zdot: f64 = (0..3).map(|j| r1[2][j] * x[6 + j]).sum();
    assert!(zdot > -0.5 && zdot < 0.0, "touchdown at {zdot} m/s");
    // No rotor saturated for more than 0.1 s outside the first second.
    let (lo, hi) = (s.model.vehicle.rpm_min, s.model.vehicle.rpm_max);
    for rotor in 0..4 {
        let mut run = 0.0;
        for (i, o) in traj.outputs.iter().enumerate() {
            let sat =
                !traj.on_ground[i] && (o.rpm[rotor] <= lo + 1e-6 || o.rpm[rotor] >= hi - 1e-6);
            run = if sat && traj.t[i] > 1.0 {
                run + 0.002
            } else {
                0.0
            };
            assert!(
                run <= 0.1,
                "rotor {} saturated at {} s",
                rotor + 1,
                traj.t[i]
            );
        }
    }
}

// ---- 6. Shortening a run -----------------------------------------------------------------

#[test]
fn shortening_a_run_clips_and_drops_phases() {
    let s = support::paper(|f| {
        f.sim.duration = 70.0;
    });
    let names: Vec<(&str, f64, f64)> = s
        .phases
        .iter()
        .map(|p| (p.name.as_str(), p.start, p.end))
        .collect();
    assert_eq!(names, [("takeoff", 0.0, 60.0), ("hover", 60.0, 70.0)]);
    assert_eq!(s.notes.len(), 2, "{:?}", s.notes);
    assert!(s.notes[0].contains("`hover`") && s.notes[0].contains("clipped"));
    assert!(s.notes[1].contains("`landing`") && s.notes[1].contains("dropped"));
    let mut f = ScenarioFile::paper();
    f.phase = vec![PhaseFile {
        name: "bad".into(),
        start: 30.0,
        end: 30.0,
    }];
    let e = f.build("test").unwrap_err();
    assert!(
        e.key == "phase[0]" && e.message.contains("start < end"),
        "{e}"
    );
}

// ---- 7. Lumped-mass tension ----------------------------------------------------------

#[test]
fn lumped_mass_tension_converges_like_one_over_n_squared() {
    let (drone, l0, ea) = ([30.0, 40.0, 85.0], 100.0, 2e5);
    let cat = FixedLength::new(LAMBDA, l0, ea).load(drone).unwrap();
    // Irvine's elastic catenary for this cable (the value the issue quotes).
    assert!((cat.tension - 19.4704).abs() < 1e-4, "{cat:?}");
    let mut errors = Vec::new();
    for n in [5, 10, 20, 40] {
        let lm = LumpedMass {
            lambda: LAMBDA,
            length: l0,
            stiffness: ea,
            ..LumpedMass::reference(n)
        };
        let x = lm.initial_nodes(drone);
        let mut dn = vec![0.0; lm.states()];
        let load = lm.dynamics(drone, [0.0; 3], &x, [0.0; 3], &mut dn);
        let force_err = (0..3)
            .map(|k| (load.force[k] - cat.force[k]).powi(2))
            .sum::<f64>()
            .sqrt();
        // The reported tension is the magnitude of the force on the drone.
        let f = load.force;
        assert!((load.tension - (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt()).abs() < 1e-9);
        errors.push([
            (load.tension - cat.tension).abs(),
            (load.horizontal - cat.horizontal).abs(),
            force_err,
        ]);
    }
    for w in errors.windows(2) {
        for (q, (now, before)) in w[1].iter().zip(&w[0]).enumerate() {
            let ratio = now / before;
            // Each doubling of N divides the error by about 4 ((N + 1)² segments).
            assert!(ratio > 0.15 && ratio < 0.35, "quantity {q}: {errors:?}");
        }
    }
}

// ---- 8. No cable underground -----------------------------------------------------------

#[test]
fn lumped_mass_starts_in_equilibrium_with_its_ground_springs() {
    // 130 m of cable to a drone at (40, 0, 60): part of it rests on the ground.
    let s = support::paper(|f| {
        f.tether = support::lumped_mass(130.0, 2e5, 12);
        f.initial.state = vec![40.0, 0.0, 60.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    });
    let off = s.model.tether_offset();
    let nodes = &s.x0[off..off + 36];
    assert!(nodes.chunks(3).any(|p| p[2] <= 0.0), "{nodes:?}");
    assert!(nodes.chunks(3).all(|p| p[2] > -1e-3), "{nodes:?}");
    let mut dx = vec![0.0; s.x0.len()];
    s.model.rhs(0.0, &s.x0, &mut dx).unwrap();
    let acc = dx[off + 36..off + 72]
        .iter()
        .map(|a| a.abs())
        .fold(0.0, f64::max);
    assert!(acc < 1e-6, "net node acceleration {acc} m/s²");
}

// ---- 9. Fixed-length cable length ---------------------------------------------------------

#[test]
fn fixed_length_reports_the_stretched_length() {
    let (l0, ea) = (100.0, 2e4);
    let c = FixedLength::new(LAMBDA, l0, ea);
    let (d, h) = (60.0, 80.3); // chord 100.24 m > L0: taut
    let l = c.load([d, 0.0, h]).unwrap();
    let chord = d.hypot(h);
    assert!(l.length > chord, "{} vs chord {chord}", l.length);
    // ∫ (1 + T/EA) ds by the midpoint rule along the cable from the drone.
    let n = 200_000;
    let ds = l0 / n as f64;
    let arc: f64 = (0..n)
        .map(|i| {
            let v = -l.force[2] - LAMBDA * (i as f64 + 0.5) * ds;
            ds * (1.0 + l.horizontal.hypot(v) / ea)
        })
        .sum();
    assert!((l.length - arc).abs() < 1e-8 * arc, "{} vs {arc}", l.length);
    let s = support::paper(|f| {
        f.tether = support::fixed_length(100.0, 2e4);
    });
    assert_eq!(s.model.tether.unstretched_length(), Some(100.0));
}

// ---- 12. Dryden along the mean wind -------------------------------------------------------

#[test]
fn dryden_turbulence_is_laid_along_the_mean_wind() {
    let s = support::paper(|f| {
        f.wind.steady = [0.0, 6.0, 0.0];
        f.wind.dryden = Some(DrydenFile {
            w20: 7.7,
            altitude: 100.0,
            airspeed: None,
        });
    });
    let d = s.model.wind.turbulence.clone().unwrap();
    assert_eq!(d.along, [0.0, 1.0]);
    assert_eq!(d.spec.airspeed, 6.0);
    // The same realisation laid along east: (u, v, w) → north wind is (−v, u, w).
    let east = d.clone().aligned_with([0.0; 3]);
    for t in [1.0, 7.3, 40.0] {
        let (a, b) = (d.velocity(t), east.velocity(t));
        assert!((a[0] + b[1]).abs() < 1e-12 && (a[1] - b[0]).abs() < 1e-12 && a[2] == b[2]);
    }
}

// ---- 13. A cable of many nodes picked up off the ground -------------------------------

#[test]
fn sdirk2_picks_a_long_cable_up_off_the_ground() {
    // Case 1 lifts off at 15 s; by 27 s (N = 40) and 19 s (N = 80) nodes have lifted off
    // and segments turned taut, each of which stopped Newton before.
    for (nodes, seconds) in [(40, 27.0), (80, 19.0)] {
        let s = support::paper(|f| {
            f.tether = support::lumped_mass(120.0, 1e5, nodes);
            f.sim.integrator = tetherlyap_numerics::FixedStep::Sdirk2;
            f.sim.duration = seconds;
        });
        let traj = simulate(&s.model, &s.x0, &s.sim, &mut ())
            .unwrap_or_else(|f| panic!("N = {nodes}: {}", f.error));
        let off = s.model.tether_offset();
        let last = traj.states.last().unwrap();
        let lifted = (0..nodes).filter(|i| last[off + 3 * i + 2] > 0.0).count();
        assert!(last[2] > 5.0, "N = {nodes}: the drone is at {} m", last[2]);
        assert!(
            lifted > 5 && lifted < nodes,
            "N = {nodes}: {lifted} nodes off the ground"
        );
    }
}

/// The cable's fastest axial mode against the eigenvalues of the exact Jacobian at its
/// hanging state, and RK4's step limit against its stability polynomial there.
#[test]
fn item_9_the_fastest_cable_mode_is_the_jacobians_and_bounds_rk4() {
    use tetherlyap_model::tether::Tether;
    // (nalgebra's eigenvalues of the 132 × 132 Jacobian at N = 20 do not converge.)
    for nodes in [3, 5, 10] {
        let s = support::paper(|f| {
            f.tether = support::lumped_mass(120.0, 1e5, nodes);
            f.initial.state = vec![0.0, 0.0, 100.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
            f.environment.ground = false;
        });
        let Tether::LumpedMass(lm) = &s.model.tether else {
            panic!("a lumped-mass cable")
        };
        let n = tetherlyap_numerics::Flow::dim(&s.model);
        let j = tetherlyap_numerics::jacobian::jacobian(&s.model, 0.0, &s.x0).unwrap();
        let eig = nalgebra::DMatrix::from_row_slice(n, n, &j).complex_eigenvalues();
        let fastest = eig.iter().map(|c| c.norm()).fold(0.0, f64::max);
        let predicted = lm.fastest_rate();
        eprintln!("N = {nodes}: |λ| {fastest:.1} (Jacobian), {predicted:.1} (formula)");
        assert!(
            (fastest / predicted - 1.0).abs() < 0.05,
            "N = {nodes}: {fastest} vs {predicted}"
        );
        // At the limit RK4's stability polynomial is 1 on the Jacobian's fast (cable) modes,
        // to the formula's accuracy: stable a little below, unstable a little above. (The
        // slow modes include the open-loop vehicle's slightly unstable ones, which RK4
        // follows as it should.)
        let worst = |h: f64| {
            eig.iter()
                .filter(|l| l.norm() > 0.5 * fastest)
                .map(|l| {
                    let z = l * h;
                    (nalgebra::Complex::new(1.0, 0.0)
                        + z
                        + z * z / 2.0
                        + z * z * z / 6.0
                        + z * z * z * z / 24.0)
                        .norm()
                })
                .fold(0.0, f64::max)
        };
        let h = lm.rk4_step_limit();
        assert!(
            worst(0.9 * h) <= 1.0 + 1e-9,
            "N = {nodes}: {}",
            worst(0.9 * h)
        );
        assert!(worst(1.1 * h) > 1.0, "N = {nodes}: {}", worst(1.1 * h));
    }
}
