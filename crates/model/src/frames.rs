//! Frames and Euler angles (docs/model.md §1): earth frame E (z up, origin at the winch), body
//! frame B; `R1 = Rz(ψ) Ry(θ) Rx(φ)` maps body to earth, `R2` maps body rates to Euler-angle
//! rates (singular at θ = ±90°).

use tetherlyap_numerics::Scalar;

/// A 3×3 matrix, row-major.
pub type Mat3<T> = [[T; 3]; 3];

/// `R1(φ, θ, ψ)`, body → earth (eq. 4).
#[inline]
pub fn body_to_earth<T: Scalar>(phi: T, theta: T, psi: T) -> Mat3<T> {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = psi.sin_cos();
    [
        [ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp],
        [ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp],
        [-st, sf * ct, cf * ct],
    ]
}

/// `m · v`.
#[inline]
pub fn mul<T: Scalar>(m: &Mat3<T>, v: [T; 3]) -> [T; 3] {
    [
        m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
        m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
        m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2],
    ]
}

/// `mᵀ · v` (earth → body for a rotation).
#[inline]
pub fn mul_transpose<T: Scalar>(m: &Mat3<T>, v: [T; 3]) -> [T; 3] {
    [
        m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
        m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
        m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2],
    ]
}

/// `a × b`.
#[inline]
pub fn cross<T: Scalar>(a: [T; 3], b: [T; 3]) -> [T; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Euler-angle rates from body rates, `[φ̇, θ̇, ψ̇] = R2 [p, q, r]` (eq. 5).
/// `cos θ` must not vanish: the caller checks the singularity.
#[inline]
pub fn euler_rates<T: Scalar>(phi: T, theta: T, w: [T; 3]) -> [T; 3] {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let tt = st / ct;
    [
        w[0] + (w[1] * sf + w[2] * cf) * tt,
        w[1] * cf - w[2] * sf,
        (w[1] * sf + w[2] * cf) / ct,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_is_orthonormal_and_matches_elementary_rotations() {
        let r = body_to_earth(0.3, -0.4, 1.1);
        for i in 0..3 {
            for j in 0..3 {
                let d: f64 = (0..3).map(|k| r[i][k] * r[j][k]).sum();
                assert!((d - f64::from(u8::from(i == j))).abs() < 1e-14);
            }
        }
        // Pure yaw ψ turns x_B into (cos ψ, sin ψ, 0).
        let r = body_to_earth(0.0, 0.0, 0.5);
        let x = mul(&r, [1.0, 0.0, 0.0]);
        assert!((x[0] - 0.5f64.cos()).abs() < 1e-15 && (x[1] - 0.5f64.sin()).abs() < 1e-15);
        // Pure pitch θ > 0 tips the nose down: x_B gets a negative z.
        let x = mul(&body_to_earth(0.0, 0.2, 0.0), [1.0, 0.0, 0.0]);
        assert!(x[2] < 0.0);
    }

    #[test]
    fn euler_rates_invert_the_angular_velocity_map() {
        // ω_B = R2⁻¹ [φ̇, θ̇, ψ̇] written out (the standard E matrix).
        let (phi, theta) = (0.4f64, -0.7f64);
        let rates = [0.2, -0.3, 0.5];
        let w = [
            rates[0] - theta.sin() * rates[2],
            phi.cos() * rates[1] + phi.sin() * theta.cos() * rates[2],
            -phi.sin() * rates[1] + phi.cos() * theta.cos() * rates[2],
        ];
        let back = euler_rates(phi, theta, w);
        for k in 0..3 {
            assert!((back[k] - rates[k]).abs() < 1e-14);
        }
    }
}
