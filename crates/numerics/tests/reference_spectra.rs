//! Every method against the published spectra of the reference systems.

use tetherlyap_numerics::reference_systems::{Henon, Linear, Logistic, Lorenz, Rossler};
use tetherlyap_numerics::{
    IntegratorConfig, SpectrumConfig, flow_max_exponent, flow_spectrum, map_max_exponent,
    map_spectrum,
};

fn close(what: &str, got: f64, want: f64, tol: f64) {
    assert!(
        (got - want).abs() <= tol,
        "{what}: got {got}, want {want} ± {tol}"
    );
}

/// The Lorenz checks every integrator must pass (T = 2e4: the statistical error of λ1 is
/// then about 1.5e-3, well inside the tolerance).
fn lorenz_with(integ: IntegratorConfig) -> tetherlyap_numerics::Spectrum {
    let cfg = SpectrumConfig {
        transient: 100.0,
        time: 2e4,
        tau: 0.1,
        ..Default::default()
    };
    let s = flow_spectrum(
        &Lorenz::default(),
        0.0,
        &[1.0, 1.0, 1.0],
        &cfg,
        &integ,
        &mut (),
    )
    .unwrap();
    eprintln!(
        "{integ:?}: {:?} se {:?} sum {}",
        s.exponents, s.stderr, s.sum
    );
    close("λ1", s.exponents[0], 0.9056, 0.005);
    close("λ2", s.exponents[1], 0.0, 0.002);
    close("λ3", s.exponents[2], -14.5723, 0.01);
    close("sum", s.sum, -(10.0 + 1.0 + 8.0 / 3.0), 1e-3);
    close("residual", s.residual.unwrap(), 0.0, 1e-3);
    close("Kaplan–Yorke", s.kaplan_yorke.unwrap(), 2.0621, 0.002);
    assert!(s.stderr.iter().all(|e| *e > 0.0 && *e < 0.01));
    s
}

#[test]
fn lorenz_rk4() {
    let s = lorenz_with(IntegratorConfig::Rk4 { dt: 0.01 });
    // The trace of the Lorenz Jacobian is constant: the quadrature must give it exactly.
    close("mean trace", s.mean_trace, -(10.0 + 1.0 + 8.0 / 3.0), 1e-9);
}

#[test]
fn lorenz_dopri5() {
    lorenz_with(IntegratorConfig::Dopri5 {
        rtol: 1e-8,
        atol: 1e-10,
        h_max: f64::INFINITY,
    });
}

#[test]
fn rossler() {
    let cfg = SpectrumConfig {
        transient: 1000.0,
        time: 1e5,
        tau: 1.0,
        ..Default::default()
    };
    let s = flow_spectrum(
        &Rossler::default(),
        0.0,
        &[1.0, 1.0, 0.0],
        &cfg,
        &IntegratorConfig::Dopri5 {
            rtol: 1e-8,
            atol: 1e-10,
            h_max: f64::INFINITY,
        },
        &mut (),
    )
    .unwrap();
    eprintln!(
        "{:?} se {:?} sum {} tr {} steps {}",
        s.exponents, s.stderr, s.sum, s.mean_trace, s.steps
    );
    close("λ1", s.exponents[0], 0.0714, 0.002);
    close("λ2", s.exponents[1], 0.0, 0.002);
    close("λ3", s.exponents[2], -5.3943, 0.01);
    close("residual", s.residual.unwrap(), 0.0, 1e-4);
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
        s.exponents, s.stderr, s.sum, s.mean_trace
    );
    close("λ1", s.exponents[0], 0.41922, 1e-3);
    close("λ2", s.exponents[1], -1.62319, 1e-3);
    close("sum", s.sum, 0.3f64.ln(), 1e-9);
    close("mean ln|det|", s.mean_trace, 0.3f64.ln(), 1e-9);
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
fn linear_flow_exponents_are_real_parts_of_eigenvalues() {
    // Block-diagonal A: eigenvalues 0.3 ± 2i, -0.5, -1.2 (with shear coupling).
    let a = vec![
        0.3, 2.0, 0.0, 0.0, //
        -2.0, 0.3, 0.0, 0.0, //
        1.0, 0.0, -0.5, 0.0, //
        0.0, 3.0, 0.0, -1.2,
    ];
    let sys = Linear { n: 4, a };
    for integ in [
        IntegratorConfig::Rk4 { dt: 0.01 },
        IntegratorConfig::Dopri5 {
            rtol: 1e-9,
            atol: 1e-12,
            h_max: f64::INFINITY,
        },
    ] {
        let cfg = SpectrumConfig {
            transient: 10.0,
            time: 2000.0,
            tau: 0.5,
            escape_radius: f64::INFINITY,
            ..Default::default()
        };
        let s = flow_spectrum(&sys, 0.0, &[1e-3; 4], &cfg, &integ, &mut ()).unwrap();
        eprintln!("{:?}", s.exponents);
        for (got, want) in s.exponents.iter().zip([0.3, 0.3, -0.5, -1.2]) {
            close("linear", *got, want, 5e-3);
        }
        close("sum", s.sum, 0.6 - 1.7, 1e-6);
    }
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
