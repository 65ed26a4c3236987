//! PX4's frames in ours: positions from NED (north, east, down) to the earth frame E
//! (x = east, y = north, z = up, origin at the winch), attitude quaternions (body FRD →
//! NED) to our Z-Y-X Euler angles (body x forward, y left, z up). docs/model.md §1 has
//! the model's side; a test in the paper crate checks these against the model's own
//! rotation matrix.

/// A PX4 position in NED (north, east, down; m) in our E frame: x = east, y = north,
/// z = up.
pub fn ned_to_enu(p: [f64; 3]) -> [f64; 3] {
    [p[1], p[0], -p[2]]
}

/// Our Euler angles `[φ, θ, ψ]` (rad; body x forward, y left, z up in E = east, north,
/// up) from a PX4 attitude quaternion `[w, x, y, z]` (Hamilton, body FRD → NED):
/// `R = T R_q D` with `T` swapping NED to ENU and `D = diag(1, −1, −1)` (FLU → FRD),
/// then the Z-Y-X angles of `R`. Level and heading north gives `[0, 0, π/2]`.
pub fn px4_quaternion_to_euler(q: [f64; 4]) -> [f64; 3] {
    let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    let [w, x, y, z] = q.map(|v| v / n);
    // Body FRD → NED.
    let r = [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
        ],
        [
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
        ],
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ];
    // Rows: NED → ENU swaps north/east and flips down; columns: FLU → FRD flips y and z.
    let rows = [r[1], r[0], r[2].map(|v| -v)];
    let m = rows.map(|row| [row[0], -row[1], -row[2]]);
    [
        m[2][1].atan2(m[2][2]),
        (-m[2][0]).clamp(-1.0, 1.0).asin(),
        m[1][0].atan2(m[0][0]),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn px4_attitudes_in_our_frame() {
        let e = |q: [f64; 4]| px4_quaternion_to_euler(q);
        let close = |a: [f64; 3], b: [f64; 3]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12);
        let h = std::f64::consts::FRAC_PI_2;
        // Level, nose north: our yaw is π/2 (counter-clockwise from east).
        assert!(close(e([1.0, 0.0, 0.0, 0.0]), [0.0, 0.0, h]));
        // PX4 yaw ψ_N (clockwise from north) is π/2 − ψ_N here; roll is the same; PX4's
        // nose-up pitch is our negative pitch (ours tips the nose down).
        let (a, b, c) = (0.2f64, 0.3f64, 0.4f64);
        let about = |axis: usize, ang: f64| {
            let mut q = [(ang / 2.0).cos(), 0.0, 0.0, 0.0];
            q[axis + 1] = (ang / 2.0).sin();
            q
        };
        assert!(close(e(about(0, a)), [a, 0.0, h]));
        assert!(close(e(about(1, b)), [0.0, -b, h]));
        assert!(close(e(about(2, c)), [0.0, 0.0, h - c]));
        assert_eq!(ned_to_enu([1.0, 2.0, 3.0]), [2.0, 1.0, -3.0]);
    }
}
