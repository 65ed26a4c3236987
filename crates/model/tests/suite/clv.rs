//! Covariant Lyapunov vectors of the tethered vehicle: at a closed-loop hover (an
//! equilibrium) they lie in the invariant subspaces of the linearisation's eigenvalues
//! (nalgebra's, not ours); along a flight the channel shares are a partition of each vector
//! and do not depend on the order of the states.

use crate::support;

use nalgebra::DMatrix;
use tetherlyap_model::analysis::clv::{ClvSettings, flight_clv};
use tetherlyap_model::analysis::{AnalysisSettings, analyze};
use tetherlyap_model::scenario::TetherFile;
use tetherlyap_numerics::clv::ClvConfig;
use tetherlyap_numerics::jacobian::jacobian;
use tetherlyap_numerics::reference_systems::Linear;
use tetherlyap_numerics::{Flow, IntegratorConfig, SpectrumConfig, flow_clv};

#[test]
fn hover_clvs_lie_in_the_invariant_subspaces_of_the_linearisation() {
    // The paper's flight in still air, without noise, cable or drag, held at 100 m: the
    // closed loop's equilibrium, whose tangent flow is its Jacobian's.
    let s = support::paper_flight(|f| {
        f.wind.dryden.as_mut().unwrap().w20 = 0.0;
        let n = f.sensors.as_mut().unwrap();
        n.position_noise = 0.0;
        n.attitude_noise = 0.0;
        f.tether = TetherFile::None;
        support::no_drag(f);
    });
    let n = s.model.dim();
    let mut x = s.x0.clone();
    x[2] = 100.0;
    let j = jacobian(&s.model, 30.0, &x).unwrap();
    let jm = DMatrix::from_row_slice(n, n, &j);
    let eig = jm.complex_eigenvalues();
    // Groups of eigenvalues with one real part (x and y are the same loop; yaw's root is
    // double): the real invariant subspace of a group is the kernel of Π (J − λ).
    let mut groups: Vec<(f64, Vec<(f64, f64)>)> = Vec::new();
    for e in eig.iter() {
        match groups.iter_mut().find(|g| (g.0 - e.re).abs() < 1e-6) {
            Some(g) => g.1.push((e.re, e.im)),
            None => groups.push((e.re, vec![(e.re, e.im)])),
        }
    }
    groups.sort_by(|a, b| b.0.total_cmp(&a.0));
    let linear = Linear { n, a: j.clone() };
    let cfg = ClvConfig {
        spectrum: SpectrumConfig {
            transient: 1000.0,
            time: 20.0,
            tau: 0.1,
            ..SpectrumConfig::default()
        },
        backward: Some(500.0),
        vectors: true,
        ..ClvConfig::default()
    };
    let x0: Vec<f64> = (0..n).map(|i| 0.1 * (i as f64 + 1.0).sin()).collect();
    let clv = flow_clv(
        &linear,
        0.0,
        &x0,
        &cfg,
        &IntegratorConfig::Rk4 { dt: 0.005 },
        &mut (),
    )
    .unwrap();
    let mut i = 0;
    for (re, members) in &groups {
        // p(J) = Π over the group's eigenvalues (a complex pair as J² − 2 Re λ J + |λ|²).
        let mut p = DMatrix::<f64>::identity(n, n);
        let mut pending_pair = false;
        for &(r, im) in members {
            if im.abs() < 1e-9 {
                p = &p * (&jm - DMatrix::identity(n, n) * r);
            } else if im > 0.0 || !pending_pair {
                // Each pair once (its two members have ± im).
                if im > 0.0 {
                    let q =
                        &jm * &jm - &jm * (2.0 * r) + DMatrix::identity(n, n) * (r * r + im * im);
                    p = &p * q;
                }
                pending_pair = im > 0.0;
            }
        }
        let scale = p.norm();
        for _ in 0..members.len() {
            for row in [0, clv.rows.len() / 2, clv.rows.len() - 1] {
                let v = nalgebra::DVector::from_column_slice(
                    &clv.rows.vectors[row * n * n + i * n..row * n * n + (i + 1) * n],
                );
                let off = (&p * &v).norm() / scale;
                assert!(
                    off < 1e-7,
                    "v{} (exponent {:.4}, eigenvalue group at {re:.4}) leaves its invariant subspace: {off:e}",
                    i + 1,
                    clv.exponents[i]
                );
            }
            assert!(
                (clv.exponents[i] - re).abs() < 0.05,
                "v{}: exponent {} against the real part {re}",
                i + 1,
                clv.exponents[i]
            );
            i += 1;
        }
    }
    assert_eq!(i, n);
}

#[test]
fn flight_shares_partition_each_vector_and_name_the_channels() {
    let s = support::paper(|_| {});
    let settings = AnalysisSettings::default();
    let a = analyze(&s, &settings, &mut ()).unwrap();
    let f = flight_clv(&s, &a, settings.tau, &ClvSettings::default(), &mut ()).unwrap();
    assert_eq!(f.groups, ["x", "y", "z", "phi", "theta", "psi"]);
    assert_eq!(f.clv.k, 12);
    for w in std::iter::once(&f.flight).chain(f.phases.iter().flatten()) {
        for (i, (si, sc)) in w.shares.iter().zip(&w.scaled).enumerate() {
            let (a, b): (f64, f64) = (si.iter().sum(), sc.iter().sum());
            assert!(
                (a - 1.0).abs() < 1e-12 && (b - 1.0).abs() < 1e-12,
                "{} v{}: {a} {b}",
                w.name,
                i + 1
            );
            assert!(
                si.iter()
                    .chain(sc)
                    .all(|&x| (0.0..=1.0 + 1e-12).contains(&x))
            );
        }
        assert!(w.start >= f.clv.window[0] - 1e-9 && w.end <= f.clv.window[1] + 1e-9);
        assert!(f.groups.contains(&w.leading_channel));
    }
    // The CLV window leaves a span after lift-off and two before touchdown.
    assert!(
        (f.clv.window[0] - a.flight.start - 3.0).abs() < 0.11,
        "{:?}",
        f.clv.window
    );
    assert!(
        (a.flight.end - f.clv.window[1] - 6.0).abs() < 0.11,
        "{:?}",
        f.clv.window
    );
    // The leading subspace's shares sum to 1 too, in both units.
    for w in std::iter::once(&f.flight).chain(f.phases.iter().flatten()) {
        let (a, b): (f64, f64) = (
            w.leading_shares.iter().sum(),
            w.leading_shares_scaled.iter().sum(),
        );
        assert!(
            (a - 1.0).abs() < 1e-9 && (b - 1.0).abs() < 1e-9,
            "{} {a} {b}",
            w.name
        );
        eprintln!(
            "{} {:?} {:?} {} {:?} {}",
            w.name,
            w.exponents,
            w.leading,
            w.leading_channel,
            w.leading_shares,
            w.leading_channel_scaled
        );
    }
    eprintln!("{:?}", f.clv.convergence);
}

#[test]
fn a_flight_too_short_for_the_spans_is_refused_by_name() {
    let s = support::paper(|_| {});
    let settings = AnalysisSettings::default();
    let a = analyze(&s, &settings, &mut ()).unwrap();
    let e = flight_clv(&s, &a, settings.tau, &ClvSettings { span: 60.0 }, &mut ()).unwrap_err();
    assert!(e.to_string().contains("clv span"), "{e}");
    let e = flight_clv(
        &s,
        &a,
        settings.tau,
        &ClvSettings { span: f64::NAN },
        &mut (),
    )
    .unwrap_err();
    assert!(e.to_string().contains("clv span"), "{e}");
}
