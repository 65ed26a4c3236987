//! Issue 29, items 1 and 2: an analysis of `K < n` exponents has exactly `K` channels (and
//! Δγ over those), never panics, and its spectrum is the `K` largest exponents: taken from a
//! seeded random frame (aligned from lift-off before every later window), while the channel
//! exponents keep the identity frame.

use crate::support;

use tetherlyap_model::analysis::{Analysis, AnalysisSettings, WindowResult, analyze};
use tetherlyap_model::scenario::Scenario;
use tetherlyap_numerics::{Flow, FrameUsed};

fn run(s: &Scenario, k: Option<usize>) -> Analysis {
    let settings = AnalysisSettings {
        exponents: k,
        ..Default::default()
    };
    analyze(s, &settings, &mut ()).unwrap()
}

fn windows(a: &Analysis) -> impl Iterator<Item = &WindowResult> {
    std::iter::once(&a.flight).chain(&a.phases)
}

#[test]
fn item_1_every_exponent_count_has_its_own_channels_and_delta_gamma() {
    let s = Scenario::paper().unwrap();
    let n = s.model.dim();
    let full = run(&s, None);
    for k in 1..=n {
        let a = run(&s, Some(k));
        let json = serde_json::to_value(&a).expect("serialises");
        let named = k.min(6);
        assert_eq!(
            json["channels"].as_object().unwrap().len(),
            named,
            "K = {k}"
        );
        assert_eq!(json["channels_all"].as_array().unwrap().len(), k, "K = {k}");
        assert_eq!(json["spectrum"].as_array().unwrap().len(), k, "K = {k}");
        let dg = json["delta_gamma"].as_array().unwrap();
        assert_eq!(dg.len(), 3, "three phases, three pairs");
        for d in dg {
            assert_eq!(d["channels_percent"].as_object().unwrap().len(), named);
            assert_eq!(d["spectrum_percent"].as_array().unwrap().len(), k);
        }
        // The channel exponents are the identity frame's first K: the full analysis's.
        for (w, f) in windows(&a).zip(windows(&full)) {
            let (got, want) = (w.channels().unwrap(), f.channels().unwrap());
            assert_eq!(got.len(), k);
            for (x, y) in got.iter().zip(want) {
                assert!(
                    (x - y).abs() <= 1e-8 * y.abs().max(1.0),
                    "K = {k}: {x} vs {y}"
                );
            }
            let frame = w.spectrum.as_ref().unwrap().frame;
            if k < n {
                assert_eq!(frame, FrameUsed::Random { seed: 1 }, "K = {k}");
                assert!(w.note.contains("random (seed 1)"), "{}", w.note);
            } else {
                assert_eq!(frame, FrameUsed::Identity);
            }
        }
    }
}

/// Asserts that the leading `K` exponents of every window agree with the full spectrum's:
/// within three standard errors, plus the finite-time terms that no standard error sees —
/// the bias `ln(T)/T` of Jordan chains (positions and attitude grow polynomially) and the
/// cost `ln(n)/(2T)` of a random vector's initial projection on the leading direction.
fn agree(what: &str, part: &Analysis, full: &Analysis, n: usize) {
    for (a, b) in windows(part).zip(windows(full)) {
        let (sa, sb) = (a.spectrum.as_ref().unwrap(), b.spectrum.as_ref().unwrap());
        let t = a.end - a.start;
        for i in 0..sa.exponents.len() {
            let tol = 3.0 * sa.stderr[i].hypot(sb.stderr[i]) + (t.ln() + 0.5 * (n as f64).ln()) / t;
            let (x, y) = (sa.exponents[i], sb.exponents[i]);
            assert!(
                (x - y).abs() <= tol,
                "{what}, window {}, λ{}: {x} vs the full spectrum's {y} (tolerance {tol})",
                a.name,
                i + 1
            );
        }
    }
}

#[test]
fn item_2_on_the_paper_preset_the_leading_k_of_every_k_agree_with_the_full_spectrum() {
    let s = Scenario::paper().unwrap();
    let n = s.model.dim();
    let full = run(&s, None);
    for k in 1..n {
        agree(&format!("K = {k}"), &run(&s, Some(k)), &full, n);
    }
}

#[test]
fn item_2_on_a_ten_node_cable_the_leading_k_agree_with_the_full_spectrum() {
    // 72 states; 4.7 s airborne.
    let s = support::paper(|f| {
        f.tether = support::lumped_mass(120.0, 1e5, 10);
        f.sim.duration = 20.0;
        f.phase.clear();
    });
    let n = s.model.dim();
    let full = run(&s, None);
    for k in [1, 2, 3, 6, 12, 24] {
        agree(&format!("K = {k}"), &run(&s, Some(k)), &full, n);
    }
}

#[test]
fn item_2_a_two_node_cable_gives_its_largest_exponent_with_one() {
    // The case: with the identity frame K = 1 gave the x channel's −0.00188 where
    // the full spectrum's λ1 is 0.92.
    let s = support::paper(|f| {
        f.tether = support::lumped_mass(120.0, 1e5, 2);
        f.sim.duration = 20.0;
        f.phase.clear();
    });
    let n = s.model.dim();
    let full = run(&s, None);
    let one = run(&s, Some(1));
    let l1 = one.flight.spectrum.as_ref().unwrap().exponents[0];
    assert!(l1 > 0.5, "λ1 = {l1}");
    agree("K = 1", &one, &full, n);
}
