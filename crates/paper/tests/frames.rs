//! The log conversions (tetherlyap-flightlog) against the model's rotation
//! (tetherlyap-model): a PX4 attitude turned into our Euler angles, rotated by the
//! model's `R1`, points the body's nose where the quaternion itself points it.

use tetherlyap_flightlog::frames::{ned_to_enu, px4_quaternion_to_euler};
use tetherlyap_model::frames::body_to_earth;

#[test]
fn a_px4_attitude_points_the_models_nose_where_px4_points_it() {
    for q in [
        [0.9, 0.1, -0.2, 0.3],
        [0.2, -0.7, 0.4, 0.5],
        [1.0, 0.0, 0.0, 0.0],
    ] {
        let [phi, theta, psi] = px4_quaternion_to_euler(q);
        let r = body_to_earth(phi, theta, psi);
        // Body forward (x) in ENU from both sides.
        let n = q.iter().map(|v: &f64| v * v).sum::<f64>().sqrt();
        let [w, x, y, z] = q.map(|v| v / n);
        let fwd_ned = [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y + w * z),
            2.0 * (x * z - w * y),
        ];
        let fwd = ned_to_enu(fwd_ned);
        assert!(
            (0..3).all(|k| (r[k][0] - fwd[k]).abs() < 1e-12),
            "{r:?} {fwd:?}"
        );
    }
}

#[test]
fn the_logs_channels_are_the_models_first_six_states() {
    assert_eq!(
        tetherlyap_flightlog::CHANNELS,
        tetherlyap_model::quadrotor::CHANNEL_NAMES
    );
}
