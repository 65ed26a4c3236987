//! Agreement with the peer a user would otherwise use: nolds 0.6.2 `lyap_r` (Rosenstein,
//! `fit="poly"`) on the same Lorenz x series with the same embedding, Theiler window and
//! trajectory length. The series and nolds's value were written by
//! `python3 benches/peers/nolds_rosenstein.py 4000 crates/numerics/tests/data`; nolds's
//! `lyap_e` (Eckmann) spectrum on it by `python3 benches/peers/nolds_eckmann.py`.

use tetherlyap_numerics::series::{EckmannSettings, RosensteinSettings, eckmann, rosenstein};

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data");

fn lorenz_fixture() -> Vec<f64> {
    std::fs::read_to_string(format!("{DIR}/lorenz_x_4000.csv"))
        .unwrap()
        .lines()
        .map(|l| l.trim().parse().unwrap())
        .collect()
}

#[test]
fn eckmann_agrees_with_nolds_lyap_e() {
    let x = lorenz_fixture();
    let nolds: Vec<f64> = std::fs::read_to_string(format!("{DIR}/nolds_lyap_e_4000.txt"))
        .unwrap()
        .split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect();
    let s = EckmannSettings::nolds(10, 4, Some(8), 160).unwrap();
    let ours = eckmann(&x, &s).unwrap().per_sample;
    assert_eq!(ours.len(), nolds.len());
    for (a, b) in ours.iter().zip(&nolds) {
        // The issue asks for 1 %; least squares by Gram–Schmidt vs SVD differ in rounding.
        assert!(
            (a - b).abs() < 1e-8 * b.abs().max(1e-3),
            "ours {ours:?}, nolds {nolds:?}"
        );
    }
}

#[test]
fn rosenstein_agrees_with_nolds_lyap_r() {
    let dir = DIR;
    let x = lorenz_fixture();
    let nolds: f64 = std::fs::read_to_string(format!("{dir}/nolds_lyap_r_4000.txt"))
        .unwrap()
        .trim()
        .trim_start_matches("np.float64(")
        .trim_end_matches(')')
        .parse()
        .unwrap();
    let s = RosensteinSettings {
        dim: 10,
        lag: 10,
        theiler: 160,
        trajectory_len: 20,
        fit_range: Some((0, 20)),
    };
    let ours = rosenstein(&x, &s).unwrap().per_sample;
    // The issue asks for 1 %; the same algorithm on the same data agrees to rounding.
    assert!(
        (ours / nolds - 1.0).abs() < 1e-9,
        "ours {ours}, nolds {nolds}"
    );
}
