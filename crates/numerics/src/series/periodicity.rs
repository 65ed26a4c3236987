//! Is a series (nearly) periodic? The share of its power in spectral lines: a periodic or
//! quasi-periodic signal puts almost all its variance into a few sharp peaks (a
//! fundamental and its harmonics), a chaotic or noisy one spreads it over a broad band.
//! Rosenstein's and Kantz's slopes on a periodic signal measure the drift of its phase
//! over a short fit range, not chaos: a pure sine over 3 s gives "λ = 2.6 1/s, R² = 0.999".

use rustfft::FftPlanner;
use rustfft::num_complex::Complex;

/// Above this share of the power in lines a series is called periodic.
pub const PERIODIC_LINE_SHARE: f64 = 0.8;

/// Harmonics of the strongest peak counted as lines (the fundamental included).
const HARMONICS: usize = 5;

/// Half-width of a line in frequency bins (a Hann window spreads a pure tone over ±2).
const LINE_HALF_WIDTH: usize = 2;

/// Fewest cycles of the strongest peak the record must hold to be called periodic: below
/// it, the peak is a trend (a ramp, part of one slow swing), not a period.
pub const MIN_CYCLES: usize = 3;

/// Periodicity of one series.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Periodicity {
    /// Share of the (Hann-windowed, mean-removed) power in the strongest peak and its
    /// first harmonics, each ±2 bins: near 1 for a periodic signal, small for broadband.
    pub line_share: f64,
    /// Period of the strongest peak (samples); `None` for a constant series.
    pub period: Option<f64>,
    /// `line_share ≥ PERIODIC_LINE_SHARE`, with at least [`MIN_CYCLES`] cycles of the
    /// peak in the record.
    pub periodic: bool,
}

/// The periodicity of `x` (at least 16 samples; shorter or constant series are not
/// called periodic).
pub fn periodicity(x: &[f64]) -> Periodicity {
    let n = x.len();
    let none = Periodicity {
        line_share: 0.0,
        period: None,
        periodic: false,
    };
    if n < 16 || x.iter().any(|v| !v.is_finite()) {
        return none;
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    let mut buf: Vec<Complex<f64>> = x
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let w = 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / (n - 1) as f64).cos();
            Complex::new((v - mean) * w, 0.0)
        })
        .collect();
    FftPlanner::new().plan_fft_forward(n).process(&mut buf);
    // One-sided power, the DC bin left out (the mean is removed; the window's leakage
    // into it is no signal).
    let half = n / 2;
    let power: Vec<f64> = buf[..=half].iter().map(|c| c.norm_sqr()).collect();
    let total: f64 = power[1..].iter().sum();
    if total.is_nan() || total <= 0.0 {
        return none;
    }
    let peak = (1..=half)
        .max_by(|&a, &b| power[a].total_cmp(&power[b]))
        .expect("at least 8 bins");
    let mut counted = vec![false; half + 1];
    let mut lines = 0.0;
    for h in 1..=HARMONICS {
        let centre = peak * h;
        if centre > half {
            break;
        }
        let lo = centre.saturating_sub(LINE_HALF_WIDTH).max(1);
        let hi = (centre + LINE_HALF_WIDTH).min(half);
        for k in lo..=hi {
            if !counted[k] {
                counted[k] = true;
                lines += power[k];
            }
        }
    }
    let line_share = lines / total;
    Periodicity {
        line_share,
        period: Some(n as f64 / peak as f64),
        periodic: line_share >= PERIODIC_LINE_SHARE && peak >= MIN_CYCLES,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::{Rk4, StateOnly, Stepper};
    use crate::reference_systems::Lorenz;

    #[test]
    fn a_sine_and_a_square_wave_are_periodic() {
        // 3 s at 100 Hz of a 1.3 Hz sine: not a whole number of periods.
        let sine: Vec<f64> = (0..300)
            .map(|i| (2.0 * std::f64::consts::PI * 1.3 * i as f64 * 0.01).sin())
            .collect();
        let p = periodicity(&sine);
        assert!(p.periodic && p.line_share > 0.95, "{p:?}");
        assert!(
            (p.period.unwrap() - 100.0 / 1.3).abs() < 100.0 / 1.3 * 0.05,
            "{p:?}"
        );
        // A square wave's power is in its odd harmonics.
        let square: Vec<f64> = sine.iter().map(|v| v.signum()).collect();
        let p = periodicity(&square);
        assert!(p.periodic, "{p:?}");
    }

    #[test]
    fn chaos_and_noise_are_not() {
        // Lorenz x: 50 s of transient, then 5000 samples every 0.01.
        let lorenz = Lorenz::default();
        let mut sys = StateOnly::new(&lorenz);
        let mut rk = Rk4::new(0.01);
        let (mut t, mut y, mut tr) = (0.0, vec![1.0, 1.0, 1.0], 0.0);
        rk.advance(&mut sys, &mut t, &mut y, 50.0, &mut tr, 1e9)
            .unwrap();
        let x: Vec<f64> = (1..=5000)
            .map(|i| {
                rk.advance(
                    &mut sys,
                    &mut t,
                    &mut y,
                    50.0 + i as f64 * 0.01,
                    &mut tr,
                    1e9,
                )
                .unwrap();
                y[0]
            })
            .collect();
        let p = periodicity(&x);
        assert!(!p.periodic && p.line_share < 0.5, "{p:?}");
        // A deterministic pseudo-random sequence: white, no lines.
        let mut v = 0.3f64;
        let noise: Vec<f64> = (0..4000)
            .map(|_| {
                v = 3.99 * v * (1.0 - v);
                v
            })
            .collect();
        let p = periodicity(&noise);
        assert!(!p.periodic && p.line_share < 0.1, "{p:?}");
        // A ramp or less than a cycle of a slow swing is a trend, not a period.
        let ramp: Vec<f64> = (0..300).map(|i| 0.1 * i as f64).collect();
        assert!(!periodicity(&ramp).periodic);
        let swing: Vec<f64> = (0..300).map(|i| (0.009 * i as f64).cos()).collect();
        assert!(!periodicity(&swing).periodic);
        // Constant and short series are not called periodic.
        assert!(!periodicity(&[2.0; 100]).periodic);
        assert!(!periodicity(&[1.0, -1.0, 1.0]).periodic);
    }
}
