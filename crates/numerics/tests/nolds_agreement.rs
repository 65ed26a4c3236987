//! Agreement with the peer a user would otherwise use: nolds 0.6.2 `lyap_r` (Rosenstein,
//! `fit="poly"`) on the same Lorenz x series with the same embedding, Theiler window and
//! trajectory length. The series and nolds's value were written by
//! `python3 benches/peers/nolds_rosenstein.py 4000 crates/numerics/tests/data`.

use tetherlyap_numerics::series::{RosensteinSettings, rosenstein};

#[test]
fn rosenstein_agrees_with_nolds_lyap_r() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data");
    let x: Vec<f64> = std::fs::read_to_string(format!("{dir}/lorenz_x_4000.csv"))
        .unwrap()
        .lines()
        .map(|l| l.trim().parse().unwrap())
        .collect();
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
