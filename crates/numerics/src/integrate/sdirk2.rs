//! Alexander's two-stage SDIRK (`γ = 1 − 1/√2`): second order, L-stable and stiffly
//! accurate, with a fixed step, for stiff systems (a lumped-mass cable at the rigid body's
//! step). Each stage solves `Y = a + hγ f(t + c h, Y)` by Newton's method on an LU of
//! `I − hγ J` (dense, banded or reduced: `newton_matrix.rs`), `J` exact by automatic
//! differentiation. The tangent vectors go through the
//! same discrete step exactly, as the derivative of the converged stages,
//!
//! `dY₁ = (I − hγ J(Y₁))⁻¹ dx`,  `dY₂ = (I − hγ J(Y₂))⁻¹ (dx + h(1 − γ) J(Y₁) dY₁)`,
//!
//! each stage's factorisation reused for all `k` vectors (`hγ J(Y₁) dY₁ = dY₁ − dx`, so
//! no product by a Jacobian), and `∫ trace J` is taken by the scheme's own weights
//! `(1 − γ, γ)`.

use super::newton_matrix::{Factor, NewtonAlgebra};
use super::{Augmented, Stepper, check_augmented, ensure_len, steps_within};
use crate::error::{NumericalError, StateDump, system_failure};

/// The diagonal coefficient `γ = 1 − 1/√2`.
const GAMMA: f64 = 1.0 - std::f64::consts::FRAC_1_SQRT_2;
/// Newton stops when its update, or the part of it still to go as estimated from the
/// observed rate of convergence θ (`θ/(1 − θ)` times the update), is below this relative
/// to `1 + max |Y|`.
const NEWTON_TOL: f64 = 1e-11;
/// A Newton matrix made for `hγ` serves a step whose `hγ` differs by at most this,
/// relatively (equal steps that differ in their last bits, as `t1 − t0` gives them).
const HG_SLACK: f64 = 1e-9;
/// A stage that converged at a rate slower than this has the matrix rebuilt at the
/// next step's start (without tangents the matrix is otherwise kept from step to step).
const THETA_REFRESH: f64 = 0.3;
/// Newton iterations on one matrix before it is rebuilt at the current iterate.
const NEWTON_ITER: usize = 10;

/// The algebra chosen for the system and its three factorisations: the Newton matrix
/// and the two stages' (for the tangents).
#[derive(Debug, Clone)]
struct Linear {
    algebra: NewtonAlgebra,
    newton: Factor,
    lu1: Factor,
    lu2: Factor,
}

/// Fixed-step SDIRK2; scratch is sized on first use and reused.
#[derive(Debug, Clone)]
pub struct Sdirk2 {
    dt: f64,
    /// Made at the first step, from the system's declared sparsity.
    linear: Option<Box<Linear>>,
    /// The `hγ` the Newton matrix was built for (0: none).
    newton_hg: f64,
    /// A stage of the last step converged slower than [`THETA_REFRESH`].
    slow: bool,
    jac: Vec<f64>,
    j1: Vec<f64>,
    f: Vec<f64>,
    f1: Vec<f64>,
    a: Vec<f64>,
    y1: Vec<f64>,
    y2: Vec<f64>,
    r: Vec<f64>,
    dy1: Vec<f64>,
}

impl Sdirk2 {
    /// SDIRK2 with step `dt` (time units).
    pub fn new(dt: f64) -> Self {
        Self {
            dt,
            linear: None,
            newton_hg: 0.0,
            slow: false,
            jac: Vec::new(),
            j1: Vec::new(),
            f: Vec::new(),
            f1: Vec::new(),
            a: Vec::new(),
            y1: Vec::new(),
            y2: Vec::new(),
            r: Vec::new(),
            dy1: Vec::new(),
        }
    }

    /// The nominal step (time units).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Whether the Newton matrices are factored sparsely, as a band or reduced (after the
    /// first step of a system that declares a sparsity where that pays).
    pub fn is_banded(&self) -> bool {
        self.linear_algebra().is_some_and(|a| a != "dense")
    }

    /// The Newton matrices' linear algebra (after the first step): `"dense"`, `"band"`,
    /// or `"reduced"` (to the non-position states, block tridiagonal).
    pub fn linear_algebra(&self) -> Option<&'static str> {
        self.linear.as_ref().map(|l| l.algebra.name())
    }

    /// Chooses the algebra for `sys` at its first state (again if the dimension changed).
    fn prepare<A: Augmented>(
        &mut self,
        sys: &mut A,
        t: f64,
        x: &[f64],
    ) -> Result<(), NumericalError> {
        if self
            .linear
            .as_ref()
            .is_some_and(|l| l.algebra.dim() == x.len())
        {
            return Ok(());
        }
        let algebra = NewtonAlgebra::for_system(sys, t, x)?;
        let len = algebra.jacobian_len();
        for b in [&mut self.jac, &mut self.j1] {
            b.clear();
            b.resize(len, 0.0);
        }
        self.linear = Some(Box::new(Linear {
            newton: algebra.new_factor(),
            lu1: algebra.new_factor(),
            lu2: algebra.new_factor(),
            algebra,
        }));
        self.newton_hg = 0.0;
        Ok(())
    }
}

/// Factors `I − hg · jac` into `lu`; a singular matrix is an error of the step from
/// `(ti, x)`.
fn factor_newton(
    algebra: &NewtonAlgebra,
    lu: &mut Factor,
    hg: f64,
    jac: &[f64],
    ti: f64,
    x: &[f64],
) -> Result<(), NumericalError> {
    algebra.factor(lu, hg, jac).map_err(|c| singular(ti, x, c))
}

fn singular(t: f64, x: &[f64], column: usize) -> NumericalError {
    NumericalError::ImplicitStep {
        t,
        reason: format!("the Newton matrix I − hγJ is singular (column {column})"),
        state: StateDump(x.to_vec()),
    }
}

impl Stepper for Sdirk2 {
    fn advance<A: Augmented>(
        &mut self,
        sys: &mut A,
        t: &mut f64,
        y: &mut [f64],
        t_end: f64,
        trace_integral: &mut f64,
        escape: f64,
    ) -> Result<u64, NumericalError> {
        let (len, n) = (sys.len(), sys.state_len());
        let k = (len - n) / n.max(1);
        for b in [
            &mut self.f,
            &mut self.f1,
            &mut self.a,
            &mut self.y1,
            &mut self.y2,
            &mut self.r,
        ] {
            ensure_len(b, n);
        }
        ensure_len(&mut self.dy1, n * k);
        let span = t_end - *t;
        if span <= 0.0 {
            return Ok(0);
        }
        self.prepare(sys, *t, &y[..n])?;
        let steps = steps_within(self.dt, span);
        let h = span / steps as f64;
        let t0 = *t;
        for i in 0..steps {
            let ti = t0 + i as f64 * h;
            let (x, q) = y[..len].split_at_mut(n);
            self.step_or_halve(sys, ti, h, x, q, trace_integral, 0)?;
            let tn = if i + 1 == steps { t_end } else { ti + h };
            crate::error::check_state(tn, x, escape)?;
        }
        check_augmented(t_end, y, n, escape)?;
        *t = t_end;
        Ok(steps)
    }

    fn invalidate(&mut self) {
        self.newton_hg = 0.0;
    }
}

/// How many times a step whose Newton iteration fails is halved (into 2, 4, … 32 steps)
/// before the failure is reported: contact and slack switches make `f` non-smooth.
const MAX_HALVINGS: u32 = 5;

impl Sdirk2 {
    /// One step of `h` from `(ti, x, q)`, or, where Newton fails, two of `h/2` (each
    /// halved again as needed, at most [`MAX_HALVINGS`] deep). The tangents follow the
    /// steps actually taken.
    #[allow(clippy::too_many_arguments)]
    fn step_or_halve<A: Augmented>(
        &mut self,
        sys: &mut A,
        ti: f64,
        h: f64,
        x: &mut [f64],
        q: &mut [f64],
        trace_integral: &mut f64,
        depth: u32,
    ) -> Result<(), NumericalError> {
        match self.step(sys, ti, h, x, q, trace_integral) {
            Err(NumericalError::ImplicitStep { .. }) if depth < MAX_HALVINGS => {
                self.step_or_halve(sys, ti, 0.5 * h, x, q, trace_integral, depth + 1)?;
                self.step_or_halve(sys, ti + 0.5 * h, 0.5 * h, x, q, trace_integral, depth + 1)
            }
            other => other,
        }
    }

    /// One step of `h` from `(ti, x)` with the tangents `q` (`x`, `q` are written only
    /// when the step succeeds), with the prepared algebra.
    fn step<A: Augmented>(
        &mut self,
        sys: &mut A,
        ti: f64,
        h: f64,
        x: &mut [f64],
        q: &mut [f64],
        trace_integral: &mut f64,
    ) -> Result<(), NumericalError> {
        let mut lin = self.linear.take().expect("prepared before the first step");
        let out = self.step_with(&mut lin, sys, ti, h, x, q, trace_integral);
        self.linear = Some(lin);
        out
    }

    #[allow(clippy::too_many_arguments)]
    fn step_with<A: Augmented>(
        &mut self,
        lin: &mut Linear,
        sys: &mut A,
        ti: f64,
        h: f64,
        x: &mut [f64],
        q: &mut [f64],
        trace_integral: &mut f64,
    ) -> Result<(), NumericalError> {
        let n = x.len();
        let k = q.len() / n.max(1);
        let hg = h * GAMMA;
        let fail = |e| system_failure(ti, x, e);
        // Without tangents the matrix is kept until a stage converges slowly; with them,
        // each step ends with a fresh one (M₂).
        if std::mem::take(&mut self.slow) && k == 0 {
            self.newton_hg = 0.0;
        }
        if !(self.newton_hg > 0.0 && (self.newton_hg - hg).abs() <= HG_SLACK * hg) {
            lin.algebra
                .jacobian(sys, ti, x, &mut self.f, &mut self.jac)
                .map_err(fail)?;
            factor_newton(&lin.algebra, &mut lin.newton, hg, &self.jac, ti, x)?;
            self.newton_hg = hg;
        }
        // Stage 1: Y₁ = x + hγ f(t + γh, Y₁), from the explicit predictor with the last
        // `f` evaluated (at or near x).
        self.a.copy_from_slice(x);
        for j in 0..n {
            self.y1[j] = x[j] + hg * self.f[j];
        }
        self.newton(lin, sys, ti, ti + hg, hg, x, true)?;
        let tr1 = if k > 0 {
            lin.algebra
                .jacobian(sys, ti + hg, &self.y1, &mut self.f1, &mut self.j1)
                .map_err(fail)?
        } else {
            sys.state_rhs(ti + hg, &self.y1, &mut self.f1)
                .map_err(fail)?;
            0.0
        };
        // Stage 2: Y₂ = x + h(1 − γ) f(Y₁) + hγ f(t + h, Y₂). With tangents, M₁ =
        // I − hγJ(Y₁) is factored anyway: Newton uses it (nearer Y₂ than J(x)).
        for j in 0..n {
            self.a[j] = x[j] + (h - hg) * self.f1[j];
            self.y2[j] = self.a[j] + hg * self.f1[j];
        }
        if k > 0 {
            factor_newton(&lin.algebra, &mut lin.lu1, hg, &self.j1, ti, x)?;
            std::mem::swap(&mut lin.newton, &mut lin.lu1);
        }
        let rebuilt = self.newton(lin, sys, ti, ti + h, hg, x, false)?;
        if k > 0 {
            let tr2 = lin
                .algebra
                .jacobian(sys, ti + h, &self.y2, &mut self.f, &mut self.jac)
                .map_err(fail)?;
            // M₁ back into lu1: Newton's matrix, unless Newton rebuilt it.
            if rebuilt {
                factor_newton(&lin.algebra, &mut lin.lu1, hg, &self.j1, ti, x)?;
            } else {
                std::mem::swap(&mut lin.newton, &mut lin.lu1);
            }
            factor_newton(&lin.algebra, &mut lin.lu2, hg, &self.jac, ti, x)?;
            // dY₁ = M₁⁻¹ q, then q ← M₂⁻¹ (q + h(1 − γ) J₁ dY₁), where M₁ dY₁ = q gives
            // hγ J₁ dY₁ = dY₁ − q exactly: q + β (dY₁ − q), β = (1 − γ)/γ, with no
            // product by J₁ (its rounding, ε|q|β, is that of the sum itself).
            self.dy1.copy_from_slice(q);
            lin.lu1.solve_columns(&mut self.dy1, n);
            let beta = (h - hg) / hg;
            for (v, w) in q.iter_mut().zip(&self.dy1) {
                *v += beta * (w - *v);
            }
            lin.lu2.solve_columns(q, n);
            *trace_integral += (h - hg) * tr1 + hg * tr2;
            // M₂ is the next step's Newton matrix (J at the new state).
            std::mem::swap(&mut lin.newton, &mut lin.lu2);
        }
        x.copy_from_slice(&self.y2);
        Ok(())
    }
}

impl Sdirk2 {
    /// Solves stage `Y = a + hγ f(tc, Y)` (into `y1` for the first stage, `y2` for the
    /// second) by simplified Newton on the current matrix, rebuilding it at the iterate
    /// once if the iteration stalls or diverges (θ ≥ 1; then it returns `true`). `ti`, `x`: the
    /// step's start, for errors.
    #[allow(clippy::too_many_arguments)]
    fn newton<A: Augmented>(
        &mut self,
        lin: &mut Linear,
        sys: &mut A,
        ti: f64,
        tc: f64,
        hg: f64,
        x: &[f64],
        first: bool,
    ) -> Result<bool, NumericalError> {
        let n = x.len();
        let mut last = f64::INFINITY;
        for attempt in 0..2 {
            // The previous update's size, relative to `1 + max |Y|`.
            let mut previous = f64::NAN;
            for _ in 0..NEWTON_ITER {
                let yv = if first { &mut self.y1 } else { &mut self.y2 };
                sys.state_rhs(tc, yv, &mut self.f)
                    .map_err(|e| system_failure(ti, x, e))?;
                for j in 0..n {
                    self.r[j] = self.a[j] + hg * self.f[j] - yv[j];
                }
                lin.newton.solve(&mut self.r);
                let (mut step, mut size) = (0.0f64, 0.0f64);
                for j in 0..n {
                    yv[j] += self.r[j];
                    step = step.max(self.r[j].abs());
                    size = size.max(yv[j].abs());
                }
                let update = step / (1.0 + size);
                if !update.is_finite() {
                    break;
                }
                last = step;
                // Linear convergence at the rate θ leaves θ/(1 − θ) of the last update
                // still to go: stop when that, or the update itself, is below tolerance.
                let theta = update / previous; // NaN after the first update: no rate yet
                if theta >= 1.0 {
                    break;
                }
                if update <= NEWTON_TOL || theta / (1.0 - theta) * update <= NEWTON_TOL {
                    self.slow |= theta > THETA_REFRESH;
                    return Ok(attempt == 1);
                }
                previous = update;
            }
            if attempt == 1 {
                return Err(NumericalError::ImplicitStep {
                    t: ti,
                    reason: format!(
                        "Newton did not converge at t = {tc} (last update {last:e} after {} iterations)",
                        2 * NEWTON_ITER
                    ),
                    state: StateDump(x.to_vec()),
                });
            }
            // Rebuild the matrix at the current iterate (full Newton from here).
            let yv = if first { &self.y1 } else { &self.y2 };
            if !yv.iter().all(|v| v.is_finite()) {
                let restart = if first { &mut self.y1 } else { &mut self.y2 };
                restart.copy_from_slice(x);
            }
            let yv = if first { &self.y1 } else { &self.y2 };
            lin.algebra
                .jacobian(sys, tc, yv, &mut self.f, &mut self.jac)
                .map_err(|e| system_failure(ti, x, e))?;
            factor_newton(&lin.algebra, &mut lin.newton, hg, &self.jac, ti, x)?;
            self.newton_hg = hg;
            last = f64::INFINITY;
        }
        unreachable!("the loop returns on its second attempt")
    }
}

#[cfg(test)]
#[path = "sdirk2_tests.rs"]
mod tests;
