//! Stability analysis checks: at the hover equilibrium the exponents are the real parts of
//! the linearisation's eigenvalues and their sum is the mean trace; a free rigid body's
//! exponents go to zero with the horizon; Case 1 is analysed per phase, its phases along the
//! flight window's own path.

use crate::support;

use nalgebra::DMatrix;
use tetherlyap_model::analysis::{AnalysisSettings, analyze};
use tetherlyap_model::scenario::{Scenario, ScenarioFile, TetherFile};
use tetherlyap_model::trim::hover_rpm;
use tetherlyap_numerics::jacobian::jacobian;
use tetherlyap_numerics::{Flow, Tangents};

/// Hovering at the trim of 100 m (the paper preset changed by `extra`) for `duration` s.
fn hover(extra: fn(&mut ScenarioFile), duration: f64) -> Scenario {
    let base = support::paper(extra);
    let rpm = hover_rpm(&base.model, 100.0).unwrap().rpm;
    support::paper(|f| {
        extra(f);
        f.rotors = support::schedule(&[[0.0, rpm, rpm, rpm, rpm]]);
        f.initial.state = vec![0.0, 0.0, 100.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        f.environment.ground = false;
        f.sim.duration = duration;
        f.sim.dt = 0.01;
        f.sim.output_dt = 0.1;
        f.phase.clear();
    })
}

#[test]
fn hover_exponents_are_the_real_parts_of_the_eigenvalues() {
    let t = 1000.0;
    let s = hover(|_| {}, t);
    let a = analyze(
        &s,
        &AnalysisSettings {
            tau: 0.5,
            ..Default::default()
        },
        &mut (),
    )
    .unwrap();
    let spec = a.flight.spectrum.as_ref().unwrap();
    // The linearisation at the equilibrium.
    let j = jacobian(&s.model, 0.0, &s.x0).unwrap();
    let m = DMatrix::from_row_slice(12, 12, &j);
    let mut re: Vec<f64> = m.complex_eigenvalues().iter().map(|c| c.re).collect();
    re.sort_by(|x, y| y.total_cmp(x));
    eprintln!("exponents {:?}\neigen re  {re:?}", spec.exponents);
    // Zero eigenvalues come in Jordan chains (positions, attitude): polynomial growth
    // leaves a finite-time bias of order k ln(T)/T ≈ 0.02 at T = 1000 s.
    for (l, e) in spec.exponents.iter().zip(&re) {
        assert!((l - e).abs() < 0.02, "{l} vs {e}");
    }
    let trace: f64 = (0..12).map(|i| j[i * 12 + i]).sum();
    assert!(
        (spec.mean_trace.unwrap() - trace).abs() < 1e-9,
        "{} vs {trace}",
        spec.mean_trace.unwrap()
    );
    assert!(
        (spec.sum - spec.mean_trace.unwrap()).abs() < 1e-6,
        "{} vs {}",
        spec.sum,
        spec.mean_trace.unwrap()
    );
}

#[test]
fn free_rigid_body_hover_exponents_vanish_with_the_horizon() {
    let free = |f: &mut ScenarioFile| {
        f.tether = TetherFile::None;
        support::no_drag(f);
    };
    let mut largest = Vec::new();
    for t in [50.0, 500.0] {
        let s = hover(free, t);
        let a = analyze(
            &s,
            &AnalysisSettings {
                tau: 0.5,
                ..Default::default()
            },
            &mut (),
        )
        .unwrap();
        let spec = a.flight.spectrum.unwrap();
        let m = spec.exponents.iter().map(|l| l.abs()).fold(0.0, f64::max);
        eprintln!("T = {t}: max |λ| = {m}");
        largest.push(m);
    }
    // Polynomial growth: the finite-time exponents fall like ln(T)/T, far faster than a
    // true exponential rate would allow.
    assert!(largest[1] < 0.35 * largest[0], "{largest:?}");
    assert!(largest[1] < 0.03, "{largest:?}");
}

#[test]
fn case_1_is_analysed_per_phase_after_lift_off() {
    let s = Scenario::paper().unwrap();
    let a = analyze(&s, &AnalysisSettings::default(), &mut ()).unwrap();
    assert!(a.airborne.0 > 14.0 && a.airborne.1 > 100.0);
    let takeoff = &a.phases[0];
    assert_eq!(takeoff.name, "takeoff");
    assert!(takeoff.start >= a.airborne.0 && takeoff.note.contains("lift-off"));
    let landing = a.phases.iter().find(|p| p.name == "landing").unwrap();
    assert!(landing.end <= a.airborne.1 && landing.note.contains("touchdown"));
    for w in std::iter::once(&a.flight).chain(&a.phases) {
        let spec = w.spectrum.as_ref().unwrap();
        assert_eq!(spec.exponents.len(), 12);
        assert!(
            (spec.sum - spec.mean_trace.unwrap()).abs() < 1e-4,
            "{}: {} vs {}",
            w.name,
            spec.sum,
            spec.mean_trace.unwrap()
        );
    }
}

#[test]
fn case_1s_phases_tile_its_flight_along_one_path() {
    // The phases are computed along the flight window's own path: where they tile it,
    // their time-weighted mean traces add up to the flight's (the same integrals of
    // trace J over the same steps) and so do their sums of exponents (each ln |det| of the
    // same discrete tangent maps), to rounding: 1e-15 here, where phases re-integrated
    // from the simulated trajectory's rows missed by 7e-11.
    let s = Scenario::paper().unwrap();
    let a = analyze(&s, &AnalysisSettings::default(), &mut ()).unwrap();
    let span = |w: &tetherlyap_model::analysis::WindowResult| w.end - w.start;
    assert!((a.phases[0].start - a.flight.start).abs() < 1e-9);
    for pair in a.phases.windows(2) {
        assert!(
            (pair[0].end - pair[1].start).abs() < 1e-9,
            "{} {}",
            pair[0].end,
            pair[1].start
        );
    }
    assert!((a.phases.last().unwrap().end - a.flight.end).abs() < 1e-9);
    let flight = a.flight.spectrum.as_ref().unwrap();
    let weighted = |f: fn(&tetherlyap_numerics::Spectrum) -> f64| -> f64 {
        a.phases
            .iter()
            .map(|p| span(p) * f(p.spectrum.as_ref().unwrap()))
            .sum()
    };
    let whole = span(&a.flight);
    let trace = weighted(|s| s.mean_trace.unwrap());
    assert!(
        (trace - whole * flight.mean_trace.unwrap()).abs() < 1e-13 * trace.abs(),
        "{trace} vs {}",
        whole * flight.mean_trace.unwrap()
    );
    let sum = weighted(|s| s.sum);
    assert!(
        (sum - whole * flight.sum).abs() < 1e-13 * sum.abs(),
        "{sum} vs {}",
        whole * flight.sum
    );
}

#[test]
fn fewer_exponents_by_directional_tangents_are_the_full_analysis_leading_channels() {
    // Case 1 on a lumped-mass cable (3 nodes: 30 states), the first 3 s after lift-off.
    let s = support::paper(|f| {
        f.tether = support::lumped_mass(120.0, 1e5, 3);
        f.sim.duration = 18.5;
        f.phase.clear();
    });
    let n = s.model.dim();
    assert_eq!(n, 30);
    let run = |exponents, tangents| {
        let settings = AnalysisSettings {
            exponents,
            tangents,
            ..Default::default()
        };
        analyze(&s, &settings, &mut ()).unwrap().flight
    };
    let full = run(None, Tangents::Auto);
    let full_spectrum = full.spectrum.as_ref().unwrap();
    assert_eq!(full_spectrum.tangents, Tangents::Jacobian);
    assert!(
        full.channel_run.is_none(),
        "a full spectrum is its own channel run"
    );
    let twelve = run(Some(12), Tangents::Auto);
    let twelve_spectrum = twelve.spectrum.as_ref().unwrap();
    assert_eq!(
        (twelve_spectrum.tangents, twelve_spectrum.mean_trace),
        (Tangents::Directional, None)
    );
    let one = run(Some(1), Tangents::Jacobian);
    let one_spectrum = one.spectrum.as_ref().unwrap();
    assert!(one_spectrum.mean_trace.is_some() && one_spectrum.residual.is_none());
    let all_directional = run(None, Tangents::Directional);
    // Gram–Schmidt is sequential: column j sees only columns 1..j, so the first K channel
    // exponents (the identity frame's) do not depend on how many more columns are carried.
    // The state is the same and J·Q only rounds differently.
    let same = |a: &[f64], b: &[f64], what: &str| {
        for (i, (x, y)) in a.iter().zip(b).enumerate() {
            assert!(
                (x - y).abs() <= 1e-8 * y.abs().max(1.0),
                "{what}: channel {i}: {x} vs {y}"
            );
        }
    };
    let channels = full.channels().unwrap();
    assert_eq!(twelve.channels().unwrap().len(), 12);
    same(twelve.channels().unwrap(), &channels[..12], "K = 12");
    same(one.channels().unwrap(), &channels[..1], "K = 1");
    assert_eq!(all_directional.channels().unwrap().len(), n);
    same(
        all_directional.channels().unwrap(),
        channels,
        "directional, K = n",
    );
    // The full Jacobian run keeps the sum rule.
    let r = full_spectrum.residual.unwrap();
    assert!(
        r.abs() < 0.1 * full_spectrum.sum.abs(),
        "residual {r}, sum {}",
        full_spectrum.sum
    );
}

#[test]
fn an_exponent_count_outside_one_to_n_is_a_settings_error() {
    let s = Scenario::paper().unwrap();
    for k in [0, 13] {
        let settings = AnalysisSettings {
            exponents: Some(k),
            ..Default::default()
        };
        let e = analyze(&s, &settings, &mut ()).unwrap_err().to_string();
        assert!(e.contains(&k.to_string()) && e.contains("12"), "{e}");
    }
}

/// Asks the run to stop once `fraction` of it is done.
struct StopAt(f64);

impl tetherlyap_numerics::Observer for StopAt {
    fn progress(&mut self, done: f64, total: f64) {
        if done >= self.0 * total {
            self.0 = -1.0;
        }
    }
    fn interrupted(&mut self) -> bool {
        self.0 < 0.0
    }
}

#[test]
fn an_interrupted_analysis_keeps_the_finished_phases_and_the_flight_so_far() {
    let s = Scenario::paper().unwrap();
    let f = tetherlyap_model::analysis::analyze_keeping(
        &s,
        &AnalysisSettings::default(),
        &mut StopAt(0.5),
    )
    .unwrap_err();
    assert!(
        matches!(
            f.error,
            tetherlyap_model::analysis::AnalysisError::Interrupted { .. }
        ),
        "{}",
        f.error
    );
    let a = f.partial.expect("what was finished");
    let flight = a.flight.spectrum.as_ref().expect("the flight so far");
    assert!(a.flight.note.contains("incomplete"), "{}", a.flight.note);
    let reached = a.flight.start + flight.time;
    assert!(
        reached < a.airborne.1 && reached > a.airborne.0,
        "{reached}"
    );
    let mut incomplete = 0;
    for p in &a.phases {
        match &p.spectrum {
            Some(_) if p.note.contains("incomplete") => {
                incomplete += 1;
                assert!((p.end - reached).abs() < 1e-9, "{}: {}", p.name, p.end);
            }
            Some(sp) => {
                assert!(p.end <= reached + 1e-9, "{}", p.name);
                assert!((sp.time - (p.end - p.start)).abs() < 1e-9);
            }
            None => {
                assert!(p.start >= reached - 1e-9, "{}", p.name);
                assert!(
                    p.note.contains("the run stopped at"),
                    "{}: {}",
                    p.name,
                    p.note
                );
            }
        }
    }
    assert_eq!(incomplete, 1, "the phase running when the run stopped");
    assert!(a.phases[0].spectrum.is_some() && a.phases.last().unwrap().spectrum.is_none());
}

#[test]
fn a_ten_node_cable_keeps_the_sum_rule_to_1e_4_at_rk4s_fourth_order() {
    // Issue 15's aim: the full spectrum of Case 1 with a 10-node cable (72 states; the sum
    // is about −2500/s, from the stiff axial modes) with a residual below 1e-4. Over the
    // first 2 s of flight the residual falls sixteenfold per halved step (RK4's order),
    // to 3.4e-4 at 0.5 ms and 2.1e-5 at 0.25 ms (1 s on one core: the bench
    // `analyze_lumped_mass_17s`).
    let residual = |dt: f64| {
        let s = support::paper(|f| {
            f.tether = support::lumped_mass(120.0, 1e5, 10);
            f.sim.duration = 17.0;
            f.sim.dt = dt;
            f.phase.clear();
        });
        assert_eq!(s.model.dim(), 72);
        let flight = analyze(&s, &AnalysisSettings::default(), &mut ())
            .unwrap()
            .flight
            .spectrum
            .unwrap();
        assert_eq!(flight.tangents, Tangents::Jacobian);
        assert!(flight.sum < -2000.0, "{}", flight.sum);
        flight.residual.unwrap()
    };
    let (coarse, fine) = (residual(5e-4), residual(2.5e-4));
    assert!(fine.abs() < 1e-4, "residual {fine:e} at 0.25 ms");
    let ratio = coarse / fine;
    assert!(
        (10.0..25.0).contains(&ratio),
        "{coarse:e} / {fine:e} = {ratio}"
    );
}

#[test]
fn a_frame_spread_past_rounding_is_cut_finer_and_the_spectrum_does_not_depend_on_tau() {
    // Case 1 with a 10-node cable under ground friction, 40 s: over τ = 0.1 s the frame's
    // columns spread past 1/ε (the grounded nodes' ramps, μ g / v_c = 490/s, against the
    // vehicle's slow modes; an R_jj fell to zero 19.5 s into the full flight before
    // intervals were cut finer). The pieces' ln R_jj add up to the interval's, so the
    // spectrum at τ = 0.1 s is the one at τ = 0.05 s: the 32 exponents above −1/s to
    // 1e-8, the stiff tail within its standard errors (it moves by up to 0.2/s between the
    // two: the grounded nodes' tail is that sensitive to rounding; a 1e-12 nudge of one
    // state moves it by 1/s and leaves the leading 32 as they are).
    let spectrum = |tau: f64| {
        let s = support::paper(|f| {
            let mut t = support::lumped_mass(120.0, 1e5, 10);
            if let TetherFile::LumpedMass(l) = &mut t {
                l.ground_friction = 0.5;
            }
            f.tether = t;
            f.sim.duration = 40.0;
            f.phase.clear();
        });
        let settings = AnalysisSettings {
            tau,
            ..AnalysisSettings::default()
        };
        analyze(&s, &settings, &mut ())
            .unwrap()
            .flight
            .spectrum
            .unwrap()
    };
    let (coarse, fine) = (spectrum(0.1), spectrum(0.05));
    assert!(coarse.pieces > 1, "τ = 0.1 s was never cut finer");
    assert_eq!(coarse.exponents.len(), 72);
    let leading = coarse.exponents.iter().filter(|&&l| l > -1.0).count();
    assert_eq!(leading, 32);
    for j in 0..72 {
        let (a, b) = (coarse.exponents[j], fine.exponents[j]);
        let se = coarse.stderr[j].hypot(fine.stderr[j]);
        assert!(a.is_finite(), "λ{} = {a}", j + 1);
        let within = if j < leading { 1e-8 } else { 3.0 * se };
        assert!(
            (a - b).abs() <= within,
            "λ{}: {a} at τ = 0.1 s, {b} at 0.05 s (± {se})",
            j + 1
        );
    }
    let (r1, r2) = (coarse.residual.unwrap(), fine.residual.unwrap());
    assert!((r1 - r2).abs() < 1e-8 * coarse.sum.abs(), "{r1} vs {r2}");
}
