//! Period of a recorded oscillation: a damped sinusoid `c + A e^{−δt} sin(ωt + φ)` fitted
//! by Levenberg–Marquardt, started from the zero crossings, with standard errors from the
//! covariance `s² (JᵀJ)⁻¹` of the fit.

use super::IdentifyError;

/// The fitted oscillation.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SineFit {
    /// Angular frequency ω (rad/s).
    pub omega: f64,
    /// Its standard error (rad/s).
    pub omega_sigma: f64,
    /// Period 2π/ω (s).
    pub period: f64,
    /// Amplitude at t = t0 (signal units).
    pub amplitude: f64,
    /// Decay rate δ (1/s).
    pub decay: f64,
    /// Residual standard deviation (signal units).
    pub residual_std: f64,
    /// Coefficient of determination.
    pub r2: f64,
}

fn model(p: &[f64; 5], t: f64) -> f64 {
    let [c, a, d, w, ph] = *p;
    c + a * (-d * t).exp() * (w * t + ph).sin()
}

fn grad(p: &[f64; 5], t: f64) -> [f64; 5] {
    let [_, a, d, w, ph] = *p;
    let e = (-d * t).exp();
    let (s, co) = (w * t + ph).sin_cos();
    [1.0, e * s, -t * a * e * s, a * e * t * co, a * e * co]
}

/// Solves the 5×5 system `m x = b` by Gaussian elimination with partial pivoting.
fn solve5(mut m: [[f64; 5]; 5], mut b: [f64; 5]) -> Option<[f64; 5]> {
    for c in 0..5 {
        let p = (c..5).max_by(|&i, &j| m[i][c].abs().total_cmp(&m[j][c].abs()))?;
        if m[p][c].abs() < 1e-300 {
            return None;
        }
        m.swap(c, p);
        b.swap(c, p);
        for r in (c + 1)..5 {
            let f = m[r][c] / m[c][c];
            for k in c..5 {
                m[r][k] -= f * m[c][k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = [0.0; 5];
    for c in (0..5).rev() {
        let s: f64 = ((c + 1)..5).map(|k| m[c][k] * x[k]).sum();
        x[c] = (b[c] - s) / m[c][c];
    }
    Some(x)
}

/// Fits a damped sinusoid to samples `(t, y)` (at least three half-periods).
pub fn fit_damped_sine(t: &[f64], y: &[f64]) -> Result<SineFit, IdentifyError> {
    let n = t.len();
    if n < 10 || y.len() != n {
        return Err(IdentifyError::SineTooShort { samples: n });
    }
    let t0 = t[0];
    let ts: Vec<f64> = t.iter().map(|v| v - t0).collect();
    let mean = y.iter().sum::<f64>() / n as f64;
    // Start: zero crossings of y − mean give the half-period.
    let crossings: Vec<f64> = (1..n)
        .filter(|&i| (y[i - 1] - mean) * (y[i] - mean) < 0.0)
        .map(|i| {
            let (a, b) = (y[i - 1] - mean, y[i] - mean);
            ts[i - 1] + (ts[i] - ts[i - 1]) * a / (a - b)
        })
        .collect();
    if crossings.len() < 3 {
        return Err(IdentifyError::TooFewCrossings {
            crossings: crossings.len(),
        });
    }
    let half = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    let w0 = std::f64::consts::PI / half;
    let amp = y.iter().map(|v| (v - mean).abs()).fold(0.0, f64::max);
    // Phase from the first crossing (rising or falling).
    let rising = y
        .iter()
        .position(|v| (v - mean).abs() > 1e-12 * amp.max(1e-300))
        .is_some_and(|i| {
            let k = (i..n).find(|&k| ts[k] > crossings[0]).unwrap_or(i);
            y[k] > mean
        });
    let ph0 = -w0 * crossings[0] + if rising { 0.0 } else { std::f64::consts::PI };
    let mut p = [mean, amp, 0.0, w0, ph0];
    let cost = |p: &[f64; 5]| -> f64 {
        ts.iter()
            .zip(y)
            .map(|(t, v)| (v - model(p, *t)).powi(2))
            .sum()
    };
    let mut c = cost(&p);
    let mut lambda = 1e-3;
    for _ in 0..200 {
        let mut jtj = [[0.0; 5]; 5];
        let mut jtr = [0.0; 5];
        for (t, v) in ts.iter().zip(y) {
            let g = grad(&p, *t);
            let r = v - model(&p, *t);
            for i in 0..5 {
                jtr[i] += g[i] * r;
                for k in 0..5 {
                    jtj[i][k] += g[i] * g[k];
                }
            }
        }
        let mut improved = false;
        for _ in 0..20 {
            let mut m = jtj;
            for i in 0..5 {
                m[i][i] *= 1.0 + lambda;
            }
            let Some(step) = solve5(m, jtr) else { break };
            let cand = [
                p[0] + step[0],
                p[1] + step[1],
                p[2] + step[2],
                p[3] + step[3],
                p[4] + step[4],
            ];
            let cc = cost(&cand);
            if cc < c {
                improved = (c - cc) > 1e-15 * c;
                p = cand;
                c = cc;
                lambda = (lambda / 3.0).max(1e-12);
                break;
            }
            lambda *= 4.0;
        }
        if !improved {
            break;
        }
    }
    // Covariance s² (JᵀJ)⁻¹ at the optimum: the ω entry.
    let mut jtj = [[0.0; 5]; 5];
    for t in &ts {
        let g = grad(&p, *t);
        for i in 0..5 {
            for k in 0..5 {
                jtj[i][k] += g[i] * g[k];
            }
        }
    }
    let s2 = c / (n - 5) as f64;
    let Some(col) = solve5(jtj, [0.0, 0.0, 0.0, 1.0, 0.0]) else {
        return Err(IdentifyError::Singular);
    };
    let ss_tot: f64 = y.iter().map(|v| (v - mean).powi(2)).sum();
    let omega = p[3].abs();
    if !(omega.is_finite() && omega > 0.0) {
        return Err(IdentifyError::BadFrequency { omega });
    }
    Ok(SineFit {
        omega,
        omega_sigma: (s2 * col[3]).sqrt(),
        period: 2.0 * std::f64::consts::PI / omega,
        amplitude: p[1].abs(),
        decay: p[2],
        residual_std: s2.sqrt(),
        r2: 1.0 - c / ss_tot,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_a_noisy_damped_oscillation_within_its_uncertainty() {
        // 3.738 rad/s (Table 1's Ixx), decaying, offset, with Gaussian-like noise.
        let (w, d, a, c) = (3.738, 0.05, 0.2, 0.01);
        let mut s = 42u64;
        let mut noise = || {
            let mut acc = 0.0;
            for _ in 0..12 {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                acc += (s >> 11) as f64 / (1u64 << 53) as f64;
            }
            (acc - 6.0) * 0.005
        };
        let t: Vec<f64> = (0..2000).map(|i| i as f64 * 0.01).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|t| c + a * (-d * t).exp() * (w * t + 0.7).sin() + noise())
            .collect();
        let f = fit_damped_sine(&t, &y).unwrap();
        assert!((f.omega - w).abs() < 3.0 * f.omega_sigma.max(1e-6), "{f:?}");
        assert!(f.omega_sigma < 1e-3 && f.omega_sigma > 0.0, "{f:?}");
        assert!((f.decay - d).abs() < 0.01 && f.r2 > 0.99, "{f:?}");
        assert!((f.residual_std - 0.005).abs() < 0.001, "{f:?}");
    }

    #[test]
    fn too_short_a_record_is_an_error() {
        let t: Vec<f64> = (0..50).map(|i| i as f64 * 0.01).collect();
        let y: Vec<f64> = t.iter().map(|t| (t * 1.0).sin()).collect();
        assert!(matches!(
            fit_damped_sine(&t, &y),
            Err(IdentifyError::TooFewCrossings { .. })
        ));
    }
}
