//! Adaptive Dormand–Prince 5(4) (Hairer, Nørsett & Wanner, *Solving ODEs I*, II.5) with
//! the error estimated over every component of the augmented vector, tangents included.

use super::{Augmented, Stepper, check_augmented, ensure_len};
use crate::error::{NumericalError, StateDump, system_failure};
use crate::wide::Wide;

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// Dormand–Prince 5(4) with FSAL and a standard step-size controller.
#[derive(Debug, Clone)]
pub struct Dopri5 {
    rtol: f64,
    atol: f64,
    h_max: f64,
    h: f64,
    k: [Vec<f64>; 7],
    ys: Vec<f64>,
    ynew: Vec<f64>,
    tr1: f64,
    fsal_valid: bool,
    rejected: u64,
}

impl Dopri5 {
    /// Dopri5 with relative and absolute tolerances and a largest step `h_max`.
    pub fn new(rtol: f64, atol: f64, h_max: f64) -> Self {
        Self {
            rtol,
            atol,
            h_max,
            h: 0.0,
            k: Default::default(),
            ys: Vec::new(),
            ynew: Vec::new(),
            tr1: 0.0,
            fsal_valid: false,
            rejected: 0,
        }
    }

    /// Steps rejected so far by the error control.
    pub fn rejected(&self) -> u64 {
        self.rejected
    }

    fn rms_scaled(&self, v: &[f64], y: &[f64]) -> f64 {
        let s: f64 = v
            .iter()
            .zip(y)
            .map(|(a, b)| {
                let e = a / (self.atol + self.rtol * b.abs());
                e * e
            })
            .sum();
        (s / v.len().max(1) as f64).sqrt()
    }

    /// Hairer's starting step (HNW I, II.4).
    fn initial_step<A: Augmented>(
        &mut self,
        sys: &mut A,
        t: f64,
        y: &[f64],
        span: f64,
    ) -> Result<f64, NumericalError> {
        let d0 = self.rms_scaled(y, y);
        let d1 = self.rms_scaled(&self.k[0], y);
        let h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        let h0 = h0.min(span);
        for ((s, &yv), &k) in self.ys.iter_mut().zip(y).zip(&self.k[0]) {
            *s = yv + h0 * k;
        }
        let (k0, rest) = self.k.split_at_mut(1);
        sys.eval(t + h0, &self.ys, &mut rest[0])
            .map_err(|e| system_failure(t, &y[..sys.state_len()], e))?;
        let diff: Vec<f64> = rest[0].iter().zip(&k0[0]).map(|(a, b)| a - b).collect();
        let d2 = self.rms_scaled(&diff, y) / h0;
        let m = d1.max(d2);
        let h1 = if m <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / m).powf(0.2)
        };
        Ok((100.0 * h0).min(h1).min(self.h_max))
    }
}

/// `ys = y0 + h · Σ_j a_j k_j`, the sum formed left to right (as the written-out stage
/// formula), in the copy `wide` names ([`Wide`]: the same bits).
#[inline(always)]
fn combine<const S: usize>(
    wide: Wide,
    ys: &mut [f64],
    y0: &[f64],
    h: f64,
    a: [f64; S],
    k: [&[f64]; S],
) {
    #[cfg(target_arch = "x86_64")]
    if wide == Wide::Avx2 {
        // SAFETY: `Wide::Avx2` is detected only where the processor has AVX2.
        unsafe { combine_avx2(ys, y0, h, a, k) };
        return;
    }
    let _ = wide;
    combine_body(ys, y0, h, a, k);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn combine_avx2<const S: usize>(ys: &mut [f64], y0: &[f64], h: f64, a: [f64; S], k: [&[f64]; S]) {
    combine_body(ys, y0, h, a, k);
}

#[inline(always)]
fn combine_body<const S: usize>(ys: &mut [f64], y0: &[f64], h: f64, a: [f64; S], k: [&[f64]; S]) {
    let n = ys.len();
    let y0 = &y0[..n];
    let k: [&[f64]; S] = k.map(|k| &k[..n]);
    for i in 0..n {
        let mut s = a[0] * k[0][i];
        for j in 1..S {
            s += a[j] * k[j][i];
        }
        ys[i] = y0[i] + h * s;
    }
}

impl Stepper for Dopri5 {
    fn advance<A: Augmented>(
        &mut self,
        sys: &mut A,
        t: &mut f64,
        y: &mut [f64],
        t_end: f64,
        trace_integral: &mut f64,
        escape: f64,
    ) -> Result<u64, NumericalError> {
        let len = sys.len();
        if self.k[0].len() != len {
            self.fsal_valid = false;
        }
        for b in self.k.iter_mut() {
            ensure_len(b, len);
        }
        ensure_len(&mut self.ys, len);
        ensure_len(&mut self.ynew, len);
        if !self.fsal_valid {
            self.tr1 = sys
                .eval(*t, y, &mut self.k[0])
                .map_err(|e| system_failure(*t, &y[..sys.state_len()], e))?;
            self.fsal_valid = true;
        }
        if self.h <= 0.0 {
            self.h = self.initial_step(sys, *t, y, t_end - *t)?;
        }
        let mut steps = 0;
        let mut last_rejected = false;
        while *t < t_end {
            let mut h = self.h.min(self.h_max);
            let landing = *t + h >= t_end - 1e-12 * t_end.abs().max(1.0);
            if landing {
                h = t_end - *t;
            }
            let tt = *t;
            let state_len = sys.state_len();
            // A failure inside the system stops with the state at the start of the step.
            let fail = |e| system_failure(tt, &y[..state_len], e);
            let [k1, k2, k3, k4, k5, k6, k7] = &mut self.k;
            // Every buffer cut to `len`: the loops below then check no index (and
            // vectorise), and each component is formed as before, to the last bit.
            let (k1, k2, k3, k4, k5, k6) = (
                &mut k1[..len],
                &mut k2[..len],
                &mut k3[..len],
                &mut k4[..len],
                &mut k5[..len],
                &mut k6[..len],
            );
            let k7 = &mut k7[..len];
            let y0 = &y[..len];
            let ys = &mut self.ys[..len];
            for i in 0..len {
                ys[i] = y0[i] + h * A21 * k1[i];
            }
            // b2 = 0: the second stage's trace does not enter the quadrature.
            sys.eval(tt + C2 * h, ys, k2).map_err(fail)?;
            let wide = Wide::detect();
            combine(wide, ys, y0, h, [A31, A32], [&*k1, &*k2]);
            let tr3 = sys.eval(tt + C3 * h, ys, k3).map_err(fail)?;
            combine(wide, ys, y0, h, [A41, A42, A43], [&*k1, &*k2, &*k3]);
            let tr4 = sys.eval(tt + C4 * h, ys, k4).map_err(fail)?;
            combine(
                wide,
                ys,
                y0,
                h,
                [A51, A52, A53, A54],
                [&*k1, &*k2, &*k3, &*k4],
            );
            let tr5 = sys.eval(tt + C5 * h, ys, k5).map_err(fail)?;
            combine(
                wide,
                ys,
                y0,
                h,
                [A61, A62, A63, A64, A65],
                [&*k1, &*k2, &*k3, &*k4, &*k5],
            );
            let tr6 = sys.eval(tt + h, ys, k6).map_err(fail)?;
            let ynew = &mut self.ynew[..len];
            combine(
                wide,
                ynew,
                y0,
                h,
                [B1, B3, B4, B5, B6],
                [&*k1, &*k3, &*k4, &*k5, &*k6],
            );
            let t_new = if landing { t_end } else { tt + h };
            let tr7 = sys.eval(t_new, ynew, k7).map_err(fail)?;
            let mut err2 = 0.0;
            let mut finite = true;
            for i in 0..len {
                let e = h
                    * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
                let sc = self.atol + self.rtol * y0[i].abs().max(ynew[i].abs());
                let r = e / sc;
                err2 += r * r;
                finite &= ynew[i].is_finite();
            }
            let err = (err2 / len.max(1) as f64).sqrt();
            if !finite || !err.is_finite() {
                // Retry smaller; if that is hopeless, report where it broke.
                self.h = 0.1 * h;
                self.rejected += 1;
                if self.h < 1e-12 * tt.abs().max(1.0) {
                    check_augmented(t_new, ynew, sys.state_len(), escape)?;
                    return Err(NumericalError::StepSizeUnderflow {
                        t: tt,
                        h,
                        state: StateDump(y[..sys.state_len()].to_vec()),
                    });
                }
                last_rejected = true;
                continue;
            }
            let fac = if err == 0.0 {
                10.0
            } else {
                (0.9 * err.powf(-0.2)).clamp(0.2, 10.0)
            };
            if err <= 1.0 {
                *trace_integral += h * (B1 * self.tr1 + B3 * tr3 + B4 * tr4 + B5 * tr5 + B6 * tr6);
                y.copy_from_slice(ynew);
                self.k.swap(0, 6);
                self.tr1 = tr7;
                *t = t_new;
                steps += 1;
                check_augmented(*t, y, sys.state_len(), escape)?;
                let grow = if last_rejected { fac.min(1.0) } else { fac };
                // A step shortened to land on t_end says nothing about the next one.
                if !(landing && h < self.h) {
                    self.h = h * grow;
                }
                last_rejected = false;
            } else {
                self.rejected += 1;
                self.h = h * fac;
                last_rejected = true;
                if self.h < 1e-12 * tt.abs().max(1.0) {
                    return Err(NumericalError::StepSizeUnderflow {
                        t: tt,
                        h: self.h,
                        state: StateDump(y[..sys.state_len()].to_vec()),
                    });
                }
            }
        }
        Ok(steps)
    }

    fn invalidate(&mut self) {
        self.fsal_valid = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_stage_combination_is_the_written_formula_to_the_bit_in_either_copy() {
        // Lengths around the vector widths, values of every size, an infinity and a NaN.
        let noise = crate::reference_systems::white_noise(6 * 37, 9);
        let mut noise: Vec<f64> = noise.iter().map(|x| (x - 0.5) * 1e6).collect();
        noise[3] = f64::INFINITY;
        noise[40] = f64::NAN;
        for n in [1, 2, 3, 4, 5, 8, 37] {
            let col = |c: usize| &noise[c * 37..c * 37 + n];
            let (y0, k) = (col(0), [col(1), col(2), col(3), col(4), col(5)]);
            let h = 0.37;
            let want: Vec<u64> = (0..n)
                .map(|i| {
                    let s = A61 * k[0][i]
                        + A62 * k[1][i]
                        + A63 * k[2][i]
                        + A64 * k[3][i]
                        + A65 * k[4][i];
                    (y0[i] + h * s).to_bits()
                })
                .collect();
            for wide in [Wide::detect(), Wide::Portable] {
                let mut ys = vec![0.0; n];
                combine(wide, &mut ys, y0, h, [A61, A62, A63, A64, A65], k);
                let got: Vec<u64> = ys.iter().map(|x| x.to_bits()).collect();
                assert_eq!(got, want, "n {n}, {wide:?}");
            }
        }
    }
}
