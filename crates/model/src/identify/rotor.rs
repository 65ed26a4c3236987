//! Rotor coefficients from bench data: least squares through the origin of thrust and
//! torque against `Ω²` (`F = k_F Ω²`, `M = k_M Ω²`), then `C_T = k_F/(ρ_a π R⁴)` and
//! `C_M = k_M/(ρ_a π R⁵)` (eq. 9 with `A = πR²`), with R², standard errors and 95 %
//! confidence intervals (Student t, n − 1 degrees of freedom).

use super::{IdentifyError, t95};
use crate::rotors::RPM_TO_RAD_S;

/// Bench samples.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct RotorBench {
    /// Rotor speed (rpm).
    pub rpm: Vec<f64>,
    /// Thrust (N).
    pub thrust: Vec<f64>,
    /// Torque (N·m), if the bench measured it (without it there is no `k_M`, `C_M`).
    pub torque: Option<Vec<f64>>,
}

/// A one-parameter fit `y = k x`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Fit {
    /// The coefficient.
    pub k: f64,
    /// Its standard error.
    pub se: f64,
    /// 95 % confidence interval.
    pub ci95: (f64, f64),
    /// `1 − SS_res / SS_tot` (about the mean of y).
    pub r2: f64,
}

/// The rotor identification.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RotorFit {
    /// `k_F` (N·s²).
    pub k_f: Fit,
    /// `k_M` (N·m·s²), with a torque column.
    pub k_m: Option<Fit>,
    /// `C_T` with its interval (the `k_F` fit scaled).
    pub ct: Fit,
    /// `C_M` with its interval, with a torque column.
    pub cm: Option<Fit>,
    /// Residuals of thrust (N) and torque (N·m, with a torque column), per sample.
    pub residuals: (Vec<f64>, Option<Vec<f64>>),
    /// Samples used.
    pub n: usize,
}

fn through_origin(x: &[f64], y: &[f64]) -> Fit {
    let sxx: f64 = x.iter().map(|v| v * v).sum();
    let k = x.iter().zip(y).map(|(a, b)| a * b).sum::<f64>() / sxx;
    let n = x.len();
    let ss_res: f64 = x.iter().zip(y).map(|(a, b)| (b - k * a).powi(2)).sum();
    let mean = y.iter().sum::<f64>() / n as f64;
    let ss_tot: f64 = y.iter().map(|b| (b - mean).powi(2)).sum();
    let se = (ss_res / (n - 1) as f64 / sxx).sqrt();
    let t = t95(n - 1);
    Fit {
        k,
        se,
        ci95: (k - t * se, k + t * se),
        r2: 1.0 - ss_res / ss_tot,
    }
}

fn scaled(f: &Fit, s: f64) -> Fit {
    Fit {
        k: f.k * s,
        se: f.se * s,
        ci95: (f.ci95.0 * s, f.ci95.1 * s),
        r2: f.r2,
    }
}

/// Fits the bench data for a propeller of `radius` (m) in air of `air_density` (kg/m³).
pub fn fit_rotor(b: &RotorBench, radius: f64, air_density: f64) -> Result<RotorFit, IdentifyError> {
    let n = b.rpm.len();
    if n < 3 || b.thrust.len() != n || b.torque.as_ref().is_some_and(|t| t.len() != n) {
        return Err(IdentifyError::BenchTooShort { samples: n });
    }
    if !(radius > 0.0 && air_density > 0.0) {
        return Err(IdentifyError::BadGeometry {
            radius,
            air_density,
        });
    }
    let w2: Vec<f64> = b.rpm.iter().map(|r| (r * RPM_TO_RAD_S).powi(2)).collect();
    if w2.iter().all(|v| *v == 0.0) {
        return Err(IdentifyError::NoRotation);
    }
    let k_f = through_origin(&w2, &b.thrust);
    let k_m = b.torque.as_ref().map(|t| through_origin(&w2, t));
    let area = std::f64::consts::PI * radius * radius;
    let residuals = (
        w2.iter()
            .zip(&b.thrust)
            .map(|(x, y)| y - k_f.k * x)
            .collect(),
        b.torque
            .as_ref()
            .zip(k_m.as_ref())
            .map(|(t, k)| w2.iter().zip(t).map(|(x, y)| y - k.k * x).collect()),
    );
    Ok(RotorFit {
        ct: scaled(&k_f, 1.0 / (air_density * area * radius * radius)),
        cm: k_m
            .as_ref()
            .map(|k| scaled(k, 1.0 / (air_density * area * radius.powi(3)))),
        k_f,
        k_m,
        residuals,
        n,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_known_coefficients_and_covers_them() {
        // Synthetic bench: k_F = 2.5e-5, k_M = 4e-7, noise 0.05 N and 0.002 N·m.
        let (kf, km) = (2.5e-5, 4e-7);
        let mut s = 7u64;
        let mut noise = |sd: f64| {
            let mut acc = 0.0;
            for _ in 0..12 {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                acc += (s >> 11) as f64 / (1u64 << 53) as f64;
            }
            (acc - 6.0) * sd
        };
        let mut b = RotorBench {
            torque: Some(Vec::new()),
            ..Default::default()
        };
        for i in 0..60 {
            let rpm = 2000.0 + 150.0 * i as f64;
            let w2 = (rpm * RPM_TO_RAD_S).powi(2);
            b.rpm.push(rpm);
            b.thrust.push(kf * w2 + noise(0.05));
            b.torque.as_mut().unwrap().push(km * w2 + noise(0.002));
        }
        let f = fit_rotor(&b, 0.226, 1.225).unwrap();
        assert!(f.k_f.ci95.0 < kf && kf < f.k_f.ci95.1, "{:?}", f.k_f);
        let k_m = f.k_m.unwrap();
        assert!(k_m.ci95.0 < km && km < k_m.ci95.1, "{k_m:?}");
        assert!(f.k_f.r2 > 0.999 && k_m.r2 > 0.99);
        // Without the torque column: the same thrust fit, no moment coefficients.
        let thrust_only = RotorBench {
            torque: None,
            ..b.clone()
        };
        let g = fit_rotor(&thrust_only, 0.226, 1.225).unwrap();
        assert_eq!(g.k_f, f.k_f);
        assert!(g.k_m.is_none() && g.cm.is_none() && g.residuals.1.is_none());
        // eq. 9 inverted: C_T = k_F / (ρ π R⁴).
        let ct = kf / (1.225 * std::f64::consts::PI * 0.226f64.powi(4));
        assert!((f.ct.k / ct - 1.0).abs() < 0.01);
        // The t quantile at 59 dof.
        assert!((t95(59) - 2.0010).abs() < 1e-3);
    }
}
