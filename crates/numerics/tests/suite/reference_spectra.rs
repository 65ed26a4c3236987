//! Every method against the published spectra of the reference systems.

use tetherlyap_numerics::reference_systems::{Henon, Linear, Logistic, Lorenz, Rossler};
use tetherlyap_numerics::{
    IntegratorConfig, Spectrum, SpectrumConfig, Tangents, flow_max_exponent, flow_spectrum,
    map_max_exponent, map_spectrum,
};

fn close(what: &str, got: f64, want: f64, tol: f64) {
    assert!(
        (got - want).abs() <= tol,
        "{what}: got {got}, want {want} ± {tol}"
    );
}

/// A reference flow: its spectrum from a given integrator, and what it must be.
struct Reference {
    name: &'static str,
    run: fn(&IntegratorConfig, Tangents) -> Spectrum,
    /// Exponents (published or closed-form) and tolerances.
    want: &'static [(f64, f64)],
    /// The sum of the exponents (`= mean trace of the Jacobian`) and its tolerance.
    sum: (f64, f64),
    /// Largest `|sum − mean trace|`.
    residual: f64,
}

/// Block-diagonal with shear: eigenvalues 0.3 ± 2i, −0.5, −1.2, so the exponents are the
/// real parts (a closed form).
fn linear() -> Linear {
    Linear {
        n: 4,
        a: vec![
            0.3, 2.0, 0.0, 0.0, //
            -2.0, 0.3, 0.0, 0.0, //
            1.0, 0.0, -0.5, 0.0, //
            0.0, 3.0, 0.0, -1.2,
        ],
    }
}

/// The reference problems every integrator must pass (diffsol's rule). Lorenz at T = 2e4
/// (statistical error of λ1 about 1.5e-3) and Rössler at T = 1e5 against the published
/// spectra (Sprott 2003), the linear flow against its eigenvalues.
const REFERENCES: &[Reference] = &[
    Reference {
        name: "Lorenz",
        run: |integ, tangents| {
            let cfg = SpectrumConfig {
                transient: 100.0,
                time: 2e4,
                tau: 0.1,
                tangents,
                ..Default::default()
            };
            flow_spectrum(&Lorenz::default(), 0.0, &[1.0; 3], &cfg, integ, &mut ()).unwrap()
        },
        want: &[(0.9056, 0.005), (0.0, 0.002), (-14.5723, 0.01)],
        sum: (-(10.0 + 1.0 + 8.0 / 3.0), 1e-3),
        residual: 1e-3,
    },
    Reference {
        name: "Rössler",
        run: |integ, tangents| {
            let cfg = SpectrumConfig {
                transient: 1000.0,
                time: 1e5,
                tau: 1.0,
                tangents,
                ..Default::default()
            };
            flow_spectrum(
                &Rossler::default(),
                0.0,
                &[1.0, 1.0, 0.0],
                &cfg,
                integ,
                &mut (),
            )
            .unwrap()
        },
        want: &[(0.0714, 0.002), (0.0, 0.002), (-5.3943, 0.01)],
        sum: (0.0714 - 5.3943, 0.012),
        residual: 1e-4,
    },
    Reference {
        name: "linear",
        run: |integ, tangents| {
            let cfg = SpectrumConfig {
                transient: 10.0,
                time: 2000.0,
                tau: 0.5,
                escape_radius: f64::INFINITY,
                tangents,
                ..Default::default()
            };
            flow_spectrum(&linear(), 0.0, &[1e-3; 4], &cfg, integ, &mut ()).unwrap()
        },
        want: &[(0.3, 5e-3), (0.3, 5e-3), (-0.5, 5e-3), (-1.2, 5e-3)],
        sum: (0.6 - 1.7, 1e-6),
        residual: 1e-6,
    },
];

/// Runs every reference problem with `integ`, with the tangents propagated both ways: the
/// Jacobian (the sum rule checked against `trace J`) and directional derivatives. With a
/// fixed step the two give the same exponents to rounding (the state is the same, `J·Q`
/// only rounds differently); an adaptive step's error control sees the tangents, so there
/// the rounding moves the steps and the directional run is checked against the published
/// values on its own.
fn passes_every_reference(integ: IntegratorConfig) {
    passes_with_sum_slack(integ, 0.0);
}

/// As [`passes_every_reference`], the sum rule's tolerances widened to `slack`: the
/// implicit scheme's tangent is its discrete step's derivative, whose `ln |det|` differs
/// from `∫ trace J` by the scheme's own error (`O(h²)`).
fn passes_with_sum_slack(integ: IntegratorConfig, slack: f64) {
    for r in REFERENCES {
        let s = (r.run)(&integ, Tangents::Jacobian);
        eprintln!(
            "{} {integ:?}: {:?} se {:?} sum {} tr {:?} steps {}",
            r.name, s.exponents, s.stderr, s.sum, s.mean_trace, s.steps
        );
        let what = |q: &str| format!("{} with {integ:?}: {q}", r.name);
        assert_eq!(s.tangents, Tangents::Jacobian);
        // Adaptive runs of the chaotic references take millions of steps (~10 s each):
        // their directional run is left to the fixed step, where it must agree to rounding.
        // The implicit stepper forms the Jacobian in either mode: there the directional
        // run is the same computation, checked on the linear flow alone.
        let implicit = matches!(integ, IntegratorConfig::Sdirk2 { .. });
        let fixed = integ.fixed_steps(1.0).is_some();
        if (fixed && !implicit) || r.name == "linear" {
            let d = (r.run)(&integ, Tangents::Directional);
            assert_eq!(d.tangents, Tangents::Directional);
            assert_eq!(
                (d.mean_trace, d.residual),
                (None, None),
                "{}",
                what("trace")
            );
            if fixed {
                assert_eq!(d.steps, s.steps, "{}", what("directional steps"));
                for (a, b) in d.exponents.iter().zip(&s.exponents) {
                    close(
                        &what("directional = Jacobian"),
                        *a,
                        *b,
                        1e-9 * b.abs().max(1.0),
                    );
                }
            }
            for (i, (got, (want, tol))) in d.exponents.iter().zip(r.want).enumerate() {
                close(&what(&format!("directional λ{}", i + 1)), *got, *want, *tol);
            }
        }
        assert_eq!(s.exponents.len(), r.want.len(), "{}", what("count"));
        for (i, (got, (want, tol))) in s.exponents.iter().zip(r.want).enumerate() {
            close(&what(&format!("λ{}", i + 1)), *got, *want, *tol);
        }
        close(&what("sum"), s.sum, r.sum.0, r.sum.1.max(slack));
        close(
            &what("sum − mean trace"),
            s.residual.unwrap(),
            0.0,
            r.residual.max(slack),
        );
        assert!(
            s.stderr.iter().all(|e| e.is_finite() && *e >= 0.0),
            "{}",
            what("stderr")
        );
    }
}

#[test]
fn rk4_passes_every_reference() {
    passes_every_reference(IntegratorConfig::Rk4 { dt: 0.01 });
}

#[test]
fn dopri5_passes_every_reference() {
    passes_every_reference(IntegratorConfig::Dopri5 {
        rtol: 1e-9,
        atol: 1e-12,
        h_max: f64::INFINITY,
    });
}

/// The implicit stepper: second order, so a finer step than RK4's for the same exponent
/// tolerances; its sum rule holds to its discretisation error (4e-3 on Lorenz at this h).
#[test]
fn sdirk2_passes_every_reference() {
    passes_with_sum_slack(IntegratorConfig::Sdirk2 { dt: 0.005 }, 6e-3);
}

#[test]
fn lorenz_details() {
    let cfg = SpectrumConfig {
        transient: 100.0,
        time: 2e4,
        tau: 0.1,
        ..Default::default()
    };
    let integ = IntegratorConfig::Rk4 { dt: 0.01 };
    let s = flow_spectrum(&Lorenz::default(), 0.0, &[1.0; 3], &cfg, &integ, &mut ()).unwrap();
    // The trace of the Lorenz Jacobian is constant: the quadrature must give it exactly.
    close(
        "mean trace",
        s.mean_trace.unwrap(),
        -(10.0 + 1.0 + 8.0 / 3.0),
        1e-9,
    );
    close("Kaplan–Yorke", s.kaplan_yorke.unwrap(), 2.0621, 0.002);
    assert!(s.stderr.iter().all(|e| *e > 0.0 && *e < 0.01));
}

#[test]
fn henon() {
    let cfg = SpectrumConfig {
        transient: 1000.0,
        time: 1e6,
        tau: 1.0,
        ..Default::default()
    };
    let s = map_spectrum(&Henon::default(), 0, &[0.1, 0.1], &cfg, &mut ()).unwrap();
    eprintln!(
        "{:?} se {:?} sum {} tr {}",
        s.exponents,
        s.stderr,
        s.sum,
        s.mean_trace.unwrap()
    );
    close("λ1", s.exponents[0], 0.41922, 1e-3);
    close("λ2", s.exponents[1], -1.62319, 1e-3);
    close("sum", s.sum, 0.3f64.ln(), 1e-9);
    close("mean ln|det|", s.mean_trace.unwrap(), 0.3f64.ln(), 1e-9);
}

#[test]
fn logistic() {
    let cfg = SpectrumConfig {
        transient: 1000.0,
        time: 1e6,
        tau: 1.0,
        ..Default::default()
    };
    let s = map_spectrum(&Logistic::default(), 0, &[0.3], &cfg, &mut ()).unwrap();
    eprintln!("{:?} se {:?}", s.exponents, s.stderr);
    close("λ", s.exponents[0], 2f64.ln(), 1e-3);
}

#[test]
fn partial_spectrum_matches_the_leading_exponents() {
    let cfg = SpectrumConfig {
        transient: 100.0,
        time: 5000.0,
        tau: 0.1,
        exponents: Some(1),
        ..Default::default()
    };
    let integ = IntegratorConfig::Rk4 { dt: 0.01 };
    let one = flow_spectrum(&Lorenz::default(), 0.0, &[1.0; 3], &cfg, &integ, &mut ()).unwrap();
    let all = flow_spectrum(
        &Lorenz::default(),
        0.0,
        &[1.0; 3],
        &SpectrumConfig {
            exponents: None,
            ..cfg.clone()
        },
        &integ,
        &mut (),
    )
    .unwrap();
    // Same trajectory, same first Gram–Schmidt vector: identical up to rounding.
    close(
        "λ1 partial vs full",
        one.exponents[0],
        all.unsorted[0],
        1e-9,
    );
    assert_eq!(one.residual, None);
    assert_eq!(one.kaplan_yorke, None);
    // Fewer exponents than variables: directional tangents, no Jacobian, no trace.
    assert_eq!(
        (one.tangents, one.mean_trace),
        (Tangents::Directional, None)
    );
    assert_eq!(all.tangents, Tangents::Jacobian);
}

#[test]
fn two_trajectory_agrees_with_qr_flow() {
    let cfg = SpectrumConfig {
        transient: 100.0,
        time: 2e4,
        tau: 0.1,
        ..Default::default()
    };
    let integ = IntegratorConfig::Rk4 { dt: 0.01 };
    let m = flow_max_exponent(&Lorenz::default(), 0.0, &[1.0; 3], &cfg, &integ, &mut ()).unwrap();
    eprintln!("two-trajectory {} ± {}", m.value, m.stderr);
    close("two-trajectory λ1", m.value, 0.9056, 0.01);
}

#[test]
fn two_trajectory_agrees_with_qr_maps() {
    let cfg = SpectrumConfig {
        transient: 1000.0,
        time: 1e6,
        tau: 1.0,
        ..Default::default()
    };
    let m = map_max_exponent(&Henon::default(), 0, &[0.1, 0.1], &cfg, &mut ()).unwrap();
    close("Hénon two-trajectory", m.value, 0.41922, 2e-3);
    let m = map_max_exponent(&Logistic::default(), 0, &[0.3], &cfg, &mut ()).unwrap();
    close("logistic two-trajectory", m.value, 2f64.ln(), 2e-3);
}
