//! Classical fourth-order Runge–Kutta with a fixed step.

use super::{Augmented, Stepper, check_augmented, ensure_len};
use crate::error::NumericalError;

/// Fixed-step RK4; scratch is sized on first use and reused.
#[derive(Debug, Clone)]
pub struct Rk4 {
    dt: f64,
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    ys: Vec<f64>,
}

impl Rk4 {
    /// RK4 with step `dt` (time units).
    pub fn new(dt: f64) -> Self {
        Self {
            dt,
            k1: Vec::new(),
            k2: Vec::new(),
            k3: Vec::new(),
            k4: Vec::new(),
            ys: Vec::new(),
        }
    }

    /// The nominal step (time units).
    pub fn dt(&self) -> f64 {
        self.dt
    }
}

impl Stepper for Rk4 {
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
        for b in [
            &mut self.k1,
            &mut self.k2,
            &mut self.k3,
            &mut self.k4,
            &mut self.ys,
        ] {
            ensure_len(b, len);
        }
        let span = t_end - *t;
        if span <= 0.0 {
            return Ok(0);
        }
        // Equal steps that land exactly on t_end.
        let m = ((span / self.dt) - 1e-9).ceil().max(1.0);
        let h = span / m;
        let t0 = *t;
        let steps = m as u64;
        for i in 0..steps {
            let ti = t0 + i as f64 * h;
            let tr1 = sys.eval(ti, y, &mut self.k1);
            for ((s, &yv), &k) in self.ys.iter_mut().zip(y.iter()).zip(&self.k1) {
                *s = yv + 0.5 * h * k;
            }
            let tr2 = sys.eval(ti + 0.5 * h, &self.ys, &mut self.k2);
            for ((s, &yv), &k) in self.ys.iter_mut().zip(y.iter()).zip(&self.k2) {
                *s = yv + 0.5 * h * k;
            }
            let tr3 = sys.eval(ti + 0.5 * h, &self.ys, &mut self.k3);
            for ((s, &yv), &k) in self.ys.iter_mut().zip(y.iter()).zip(&self.k3) {
                *s = yv + h * k;
            }
            let tr4 = sys.eval(ti + h, &self.ys, &mut self.k4);
            let h6 = h / 6.0;
            for (j, yv) in y.iter_mut().enumerate() {
                *yv += h6 * (self.k1[j] + 2.0 * (self.k2[j] + self.k3[j]) + self.k4[j]);
            }
            *trace_integral += h6 * (tr1 + 2.0 * (tr2 + tr3) + tr4);
            let tn = if i + 1 == steps { t_end } else { ti + h };
            check_augmented(tn, y, sys.state_len(), escape)?;
        }
        *t = t_end;
        Ok(steps)
    }

    fn invalidate(&mut self) {}
}
