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

/// Our Euler angles from Z-Y-X Euler angles in NED (roll `r`, pitch `p`, yaw `y` in rad,
/// body FRD → NED, yaw clockwise from north: ArduPilot's `ATT` and EKF angles), through
/// their quaternion and [`px4_quaternion_to_euler`].
pub fn ned_euler_to_euler(r: f64, p: f64, y: f64) -> [f64; 3] {
    let (sr, cr) = (0.5 * r).sin_cos();
    let (sp, cp) = (0.5 * p).sin_cos();
    let (sy, cy) = (0.5 * y).sin_cos();
    px4_quaternion_to_euler([
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    ])
}

/// A PX4 attitude quaternion `[w, x, y, z]` (body FRD → NED) from our Euler angles
/// `[φ, θ, ψ]` (rad): the inverse of [`px4_quaternion_to_euler`], `R_q = T R D` (both
/// `T` and `D` are their own inverses), then the quaternion of `R_q` (Shepperd's method,
/// `w ≥ 0`).
pub fn euler_to_px4_quaternion(e: [f64; 3]) -> [f64; 4] {
    let [(sf, cf), (st, ct), (sp, cp)] = e.map(f64::sin_cos);
    // Our R = Rz(ψ) Ry(θ) Rx(φ), body FLU → ENU.
    let r = [
        [cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf],
        [sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf],
        [-st, ct * sf, ct * cf],
    ];
    let rows = [r[1], r[0], r[2].map(|v| -v)];
    let m = rows.map(|row| [row[0], -row[1], -row[2]]);
    let tr = m[0][0] + m[1][1] + m[2][2];
    let q = if tr > 0.0 {
        let s = 2.0 * (1.0 + tr).sqrt();
        [
            0.25 * s,
            (m[2][1] - m[1][2]) / s,
            (m[0][2] - m[2][0]) / s,
            (m[1][0] - m[0][1]) / s,
        ]
    } else if m[0][0] > m[1][1] && m[0][0] > m[2][2] {
        let s = 2.0 * (1.0 + m[0][0] - m[1][1] - m[2][2]).sqrt();
        [
            (m[2][1] - m[1][2]) / s,
            0.25 * s,
            (m[0][1] + m[1][0]) / s,
            (m[0][2] + m[2][0]) / s,
        ]
    } else if m[1][1] > m[2][2] {
        let s = 2.0 * (1.0 + m[1][1] - m[0][0] - m[2][2]).sqrt();
        [
            (m[0][2] - m[2][0]) / s,
            (m[0][1] + m[1][0]) / s,
            0.25 * s,
            (m[1][2] + m[2][1]) / s,
        ]
    } else {
        let s = 2.0 * (1.0 + m[2][2] - m[0][0] - m[1][1]).sqrt();
        [
            (m[1][0] - m[0][1]) / s,
            (m[0][2] + m[2][0]) / s,
            (m[1][2] + m[2][1]) / s,
            0.25 * s,
        ]
    };
    if q[0] < 0.0 { q.map(|v| -v) } else { q }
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

    /// Our angles → PX4 quaternion → our angles is the identity (away from θ = ±π/2), over
    /// a grid of attitudes that visits each branch of the matrix-to-quaternion formula.
    #[test]
    fn our_angles_round_trip_through_a_px4_quaternion() {
        for i in 0..9 {
            for j in 0..7 {
                for k in 0..12 {
                    let e = [
                        -3.0 + 0.7 * i as f64,
                        -1.4 + 0.45 * j as f64,
                        -3.1 + 0.55 * k as f64,
                    ];
                    let q = euler_to_px4_quaternion(e);
                    let n: f64 = q.iter().map(|v| v * v).sum();
                    assert!((n - 1.0).abs() < 1e-12, "{q:?}");
                    let b = px4_quaternion_to_euler(q);
                    for c in 0..3 {
                        let d = (b[c] - e[c]).rem_euclid(std::f64::consts::TAU);
                        assert!(
                            d.min(std::f64::consts::TAU - d) < 1e-9,
                            "{e:?} → {q:?} → {b:?}"
                        );
                    }
                }
            }
        }
    }

    /// Euler angles in NED give the quaternion's angles: each axis alone as the rotations
    /// above, and a combination as the product of its three rotations.
    #[test]
    fn ned_euler_angles_in_our_frame() {
        let close = |a: [f64; 3], b: [f64; 3]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12);
        let h = std::f64::consts::FRAC_PI_2;
        assert!(close(ned_euler_to_euler(0.0, 0.0, 0.0), [0.0, 0.0, h]));
        assert!(close(ned_euler_to_euler(0.2, 0.0, 0.0), [0.2, 0.0, h]));
        assert!(close(ned_euler_to_euler(0.0, 0.3, 0.0), [0.0, -0.3, h]));
        assert!(close(
            ned_euler_to_euler(0.0, 0.0, 0.4),
            [0.0, 0.0, h - 0.4]
        ));
        // Yaw 30° east of north, pitch 10° up, roll 5° right: ours is yaw 60°, pitch −10°,
        // roll 5°, the same Z-Y-X convention with the axes renamed.
        let d = f64::to_radians;
        let e = ned_euler_to_euler(d(5.0), d(10.0), d(30.0));
        assert!(close(e, [d(5.0), d(-10.0), d(60.0)]), "{e:?}");
    }
}
