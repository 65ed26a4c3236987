//! Classical fourth-order Runge–Kutta with a fixed step.

use super::{Augmented, Stepper, check_augmented, ensure_len};
use crate::error::{NumericalError, system_failure};

/// The step RK4 takes over an interval `span` for a nominal step `dt`: `span/m` with
/// `m = ⌈span/dt⌉` equal steps, so that each interval ends exactly on its end (a `dt` that
/// does not divide `span` is shortened; one larger than `span` becomes `span`).
pub fn step_within(dt: f64, span: f64) -> f64 {
    span / steps_within(dt, span) as f64
}

/// The number of RK4 steps over `span` for a nominal step `dt` (see [`step_within`]).
pub fn steps_within(dt: f64, span: f64) -> u64 {
    // ⌈x⌉ by truncation: `f64::ceil` is a library call on baseline x86-64, once per QR
    // interval (`as` saturates, and takes NaN to 0).
    let x = (span / dt) - 1e-9;
    let whole = x as u64;
    let up = if (whole as f64) < x {
        whole.saturating_add(1)
    } else {
        whole
    };
    up.max(1)
}

/// A run of equal RK4 steps, as [`Rk4`] hands it to a system with its own fixed-size path
/// ([`Augmented::rk4_steps`]).
#[derive(Debug, Clone, Copy)]
pub struct Rk4Span {
    /// Start time (time units).
    pub t0: f64,
    /// Step (time units).
    pub h: f64,
    /// Number of steps.
    pub steps: u64,
    /// End time, `t0 + steps·h` up to rounding (time units): where the last step lands.
    pub t_end: f64,
    /// Escape radius the state is checked against after every step.
    pub escape: f64,
}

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
        let span = t_end - *t;
        if span <= 0.0 {
            return Ok(0);
        }
        // Equal steps that land exactly on t_end.
        let steps = steps_within(self.dt, span);
        let h = span / steps as f64;
        let state_len = sys.state_len();
        let y = &mut y[..len];
        let run = Rk4Span {
            t0: *t,
            h,
            steps,
            t_end,
            escape,
        };
        match sys.rk4_steps(&run, y, trace_integral) {
            Some(done) => done?,
            None => self.steps(sys, &run, y, trace_integral)?,
        }
        check_augmented(t_end, y, state_len, escape)?;
        *t = t_end;
        Ok(steps)
    }

    fn invalidate(&mut self) {}
}

impl Rk4 {
    /// The generic loop: `run.steps` steps on the flat vector `y`.
    fn steps<A: Augmented>(
        &mut self,
        sys: &mut A,
        run: &Rk4Span,
        y: &mut [f64],
        trace_integral: &mut f64,
    ) -> Result<(), NumericalError> {
        let len = y.len();
        for b in [
            &mut self.k1,
            &mut self.k2,
            &mut self.k3,
            &mut self.k4,
            &mut self.ys,
        ] {
            ensure_len(b, len);
        }
        let state_len = sys.state_len();
        let (t0, h, steps, t_end, escape) = (run.t0, run.h, run.steps, run.t_end, run.escape);
        let (hh, h6) = (0.5 * h, h / 6.0);
        let (k1, k2, k3) = (
            &mut self.k1[..len],
            &mut self.k2[..len],
            &mut self.k3[..len],
        );
        let (k4, ys) = (&mut self.k4[..len], &mut self.ys[..len]);
        for i in 0..steps {
            let ti = t0 + i as f64 * h;
            // A failure inside the system stops with the state at the start of the step.
            let fail = |e| system_failure(ti, &y[..state_len], e);
            let tr1 = sys.eval(ti, y, k1).map_err(fail)?;
            for j in 0..len {
                ys[j] = y[j] + hh * k1[j];
            }
            let tr2 = sys.eval(ti + hh, ys, k2).map_err(fail)?;
            for j in 0..len {
                ys[j] = y[j] + hh * k2[j];
                k1[j] += 2.0 * k2[j]; // k1 now accumulates the weighted sum
            }
            let tr3 = sys.eval(ti + hh, ys, k3).map_err(fail)?;
            for j in 0..len {
                ys[j] = y[j] + h * k3[j];
                k1[j] += 2.0 * k3[j];
            }
            let tr4 = sys.eval(ti + h, ys, k4).map_err(fail)?;
            for j in 0..len {
                y[j] += h6 * (k1[j] + k4[j]);
            }
            *trace_integral += h6 * (tr1 + 2.0 * (tr2 + tr3) + tr4);
            // The state is checked every step; tangents at re-orthonormalisation.
            let tn = if i + 1 == steps { t_end } else { ti + h };
            crate::error::check_state(tn, &y[..state_len], escape)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::steps_within;

    #[test]
    fn the_step_count_is_the_ceiling() {
        let reference = |dt: f64, span: f64| ((span / dt) - 1e-9).ceil().max(1.0) as u64;
        let cases = [
            (0.01, 0.1),
            (0.01, 0.1 + 1e-12),
            (0.01, 0.099),
            (0.3, 1.0),
            (0.25, 1.0),
            (2.0, 1.0),
            (1e-300, 1.0),
            (0.01, -1.0),
            (0.01, f64::NAN),
            (1e-3, 123.456_789),
        ];
        for (dt, span) in cases {
            assert_eq!(steps_within(dt, span), reference(dt, span), "{dt} {span}");
        }
        for i in 1..2000 {
            let span = i as f64 * 0.0137;
            assert_eq!(steps_within(0.01, span), reference(0.01, span), "{span}");
        }
    }
}
