//! Alexander's two-stage SDIRK (`γ = 1 − 1/√2`): second order, L-stable and stiffly
//! accurate, with a fixed step, for stiff systems (a lumped-mass cable at the rigid body's
//! step). Each stage solves `Y = a + hγ f(t + c h, Y)` by Newton's method on a dense LU of
//! `I − hγ J`, `J` exact by automatic differentiation. The tangent vectors go through the
//! same discrete step exactly, as the derivative of the converged stages,
//!
//! `dY₁ = (I − hγ J(Y₁))⁻¹ dx`,  `dY₂ = (I − hγ J(Y₂))⁻¹ (dx + h(1 − γ) J(Y₁) dY₁)`,
//!
//! each stage's factorisation reused for all `k` vectors, and `∫ trace J` is taken by the
//! scheme's own weights `(1 − γ, γ)`.

use super::{Augmented, Stepper, check_augmented, ensure_len, steps_within};
use crate::error::{NumericalError, StateDump, system_failure};
use crate::linalg::{Lu, tangent_product};

/// The diagonal coefficient `γ = 1 − 1/√2`.
const GAMMA: f64 = 1.0 - std::f64::consts::FRAC_1_SQRT_2;
/// Newton stops when its update is below this relative to `1 + max |Y|`.
const NEWTON_TOL: f64 = 1e-11;
/// Newton iterations on one matrix before it is rebuilt at the current iterate.
const NEWTON_ITER: usize = 10;

/// Fixed-step SDIRK2; scratch is sized on first use and reused.
#[derive(Debug, Clone)]
pub struct Sdirk2 {
    dt: f64,
    /// The Newton matrix's factorisation and the `hγ` it was built for (0: none).
    newton: Lu,
    newton_hg: f64,
    lu1: Lu,
    lu2: Lu,
    jac: Vec<f64>,
    j1: Vec<f64>,
    m: Vec<f64>,
    f: Vec<f64>,
    f1: Vec<f64>,
    a: Vec<f64>,
    y1: Vec<f64>,
    y2: Vec<f64>,
    r: Vec<f64>,
    dy1: Vec<f64>,
    tmp: Vec<f64>,
}

impl Sdirk2 {
    /// SDIRK2 with step `dt` (time units).
    pub fn new(dt: f64) -> Self {
        Self {
            dt,
            newton: Lu::new(),
            newton_hg: 0.0,
            lu1: Lu::new(),
            lu2: Lu::new(),
            jac: Vec::new(),
            j1: Vec::new(),
            m: Vec::new(),
            f: Vec::new(),
            f1: Vec::new(),
            a: Vec::new(),
            y1: Vec::new(),
            y2: Vec::new(),
            r: Vec::new(),
            dy1: Vec::new(),
            tmp: Vec::new(),
        }
    }

    /// The nominal step (time units).
    pub fn dt(&self) -> f64 {
        self.dt
    }
}

/// Factors `I − hg · jac` (row-major `n × n`, built in the scratch `m`) into `lu`; a
/// singular matrix is an error of the step from `(ti, x)`.
fn factor_newton(
    lu: &mut Lu,
    m: &mut [f64],
    hg: f64,
    jac: &[f64],
    ti: f64,
    x: &[f64],
) -> Result<(), NumericalError> {
    let n = x.len();
    for (k, (mk, jk)) in m.iter_mut().zip(jac).enumerate() {
        *mk = if k % (n + 1) == 0 { 1.0 } else { 0.0 } - hg * jk;
    }
    lu.factor(n, m).map_err(|c| singular(ti, x, c))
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
        for b in [&mut self.jac, &mut self.j1, &mut self.m] {
            ensure_len(b, n * n);
        }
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
        ensure_len(&mut self.tmp, n * k);
        let span = t_end - *t;
        if span <= 0.0 {
            return Ok(0);
        }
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
    /// when the step succeeds).
    fn step<A: Augmented>(
        &mut self,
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
        if self.newton_hg != hg {
            sys.state_jacobian(ti, x, &mut self.f, &mut self.jac)
                .map_err(fail)?;
            factor_newton(&mut self.newton, &mut self.m, hg, &self.jac, ti, x)?;
            self.newton_hg = hg;
        }
        // Stage 1: Y₁ = x + hγ f(t + γh, Y₁), from the explicit predictor with the last
        // `f` evaluated (at or near x).
        self.a.copy_from_slice(x);
        for j in 0..n {
            self.y1[j] = x[j] + hg * self.f[j];
        }
        self.newton(sys, ti, ti + hg, x, true)?;
        let tr1 = if k > 0 {
            sys.state_jacobian(ti + hg, &self.y1, &mut self.f1, &mut self.j1)
                .map_err(fail)?
        } else {
            sys.state_rhs(ti + hg, &self.y1, &mut self.f1)
                .map_err(fail)?;
            0.0
        };
        // Stage 2: Y₂ = x + h(1 − γ) f(Y₁) + hγ f(t + h, Y₂).
        for j in 0..n {
            self.a[j] = x[j] + (h - hg) * self.f1[j];
            self.y2[j] = self.a[j] + hg * self.f1[j];
        }
        self.newton(sys, ti, ti + h, x, false)?;
        if k > 0 {
            let tr2 = sys
                .state_jacobian(ti + h, &self.y2, &mut self.f, &mut self.jac)
                .map_err(fail)?;
            factor_newton(&mut self.lu1, &mut self.m, hg, &self.j1, ti, x)?;
            factor_newton(&mut self.lu2, &mut self.m, hg, &self.jac, ti, x)?;
            // dY₁ = M₁⁻¹ q, then q ← M₂⁻¹ (q + h(1 − γ) J₁ dY₁).
            self.dy1.copy_from_slice(q);
            for c in self.dy1.chunks_exact_mut(n) {
                self.lu1.solve(c);
            }
            tangent_product(n, &self.j1, &self.dy1, &mut self.tmp);
            for (qc, tc) in q.chunks_exact_mut(n).zip(self.tmp.chunks_exact(n)) {
                for (v, w) in qc.iter_mut().zip(tc) {
                    *v += (h - hg) * w;
                }
                self.lu2.solve(qc);
            }
            *trace_integral += (h - hg) * tr1 + hg * tr2;
            // M₂ is the next step's Newton matrix (J at the new state).
            std::mem::swap(&mut self.newton, &mut self.lu2);
        }
        x.copy_from_slice(&self.y2);
        Ok(())
    }
}

impl Sdirk2 {
    /// Solves stage `Y = a + hγ f(tc, Y)` (into `y1` for the first stage, `y2` for the
    /// second) by simplified Newton on the current matrix, rebuilding it at the iterate
    /// once if the iteration stalls or diverges. `ti`, `x`: the step's start, for errors.
    fn newton<A: Augmented>(
        &mut self,
        sys: &mut A,
        ti: f64,
        tc: f64,
        x: &[f64],
        first: bool,
    ) -> Result<(), NumericalError> {
        let n = x.len();
        let hg = self.newton_hg;
        let mut last = f64::INFINITY;
        for attempt in 0..2 {
            for _ in 0..NEWTON_ITER {
                let yv = if first { &mut self.y1 } else { &mut self.y2 };
                sys.state_rhs(tc, yv, &mut self.f)
                    .map_err(|e| system_failure(ti, x, e))?;
                for j in 0..n {
                    self.r[j] = self.a[j] + hg * self.f[j] - yv[j];
                }
                self.newton.solve(&mut self.r);
                let (mut step, mut size) = (0.0f64, 0.0f64);
                for j in 0..n {
                    yv[j] += self.r[j];
                    step = step.max(self.r[j].abs());
                    size = size.max(yv[j].abs());
                }
                if !step.is_finite() {
                    break;
                }
                if step <= NEWTON_TOL * (1.0 + size) {
                    return Ok(());
                }
                if step > last {
                    break;
                }
                last = step;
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
            sys.state_jacobian(tc, yv, &mut self.f, &mut self.jac)
                .map_err(|e| system_failure(ti, x, e))?;
            factor_newton(&mut self.newton, &mut self.m, hg, &self.jac, ti, x)?;
            last = f64::INFINITY;
        }
        unreachable!("the loop returns on its second attempt")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::{SpectrumConfig, flow_spectrum};
    use crate::integrate::{IntegratorConfig, StateOnly, Tangents, WithTangent};
    use crate::reference_systems::{Linear, Lorenz};

    /// The stability function of the scheme, `R(z) = (1 + (1 − 2γ) z)/(1 − γ z)²`.
    fn r(z: f64) -> f64 {
        (1.0 + (1.0 - 2.0 * GAMMA) * z) / (1.0 - GAMMA * z).powi(2)
    }

    #[test]
    fn a_stiff_linear_flow_has_the_closed_form_exponents_of_the_scheme() {
        // Eigenvalues −1 and −1000 (with a coupling); at h = 0.01 RK4 is unstable
        // (|h λ| = 10 > 2.79), the scheme is not: its exponents are ln |R(h λ)| / h.
        let sys = Linear {
            n: 2,
            a: vec![-1.0, 0.5, 0.0, -1000.0],
        };
        let h = 0.01;
        let cfg = SpectrumConfig {
            transient: 0.0,
            time: 50.0,
            tau: 0.5,
            escape_radius: f64::INFINITY,
            ..Default::default()
        };
        let integ = IntegratorConfig::Sdirk2 { dt: h };
        let s = flow_spectrum(&sys, 0.0, &[1e-3, 1e-3], &cfg, &integ, &mut ()).unwrap();
        let want = [r(-h).abs().ln() / h, r(-1000.0 * h).abs().ln() / h];
        for (got, want) in s.exponents.iter().zip(want) {
            assert!((got - want).abs() < 1e-9 * want.abs(), "{got} vs {want}");
        }
        // L-stable: the unresolved mode is damped, not followed, so the discrete sum is
        // not the mean trace (−1001) — the residual says so.
        assert!((s.exponents[0] + 1.0).abs() < 1e-4);
        assert!(s.residual.unwrap() > 800.0);
        let rk4 = IntegratorConfig::Rk4 { dt: h };
        assert!(flow_spectrum(&sys, 0.0, &[1e-3, 1e-3], &cfg, &rk4, &mut ()).is_err());
    }

    #[test]
    fn the_tangent_is_the_derivative_of_the_discrete_step() {
        let sys = Lorenz::default();
        let x0 = [1.5, -2.0, 20.0];
        let (h, span) = (0.01, 0.05);
        let mut y = vec![0.0; 12];
        y[..3].copy_from_slice(&x0);
        for j in 0..3 {
            y[3 + 4 * j] = 1.0;
        }
        let (mut t, mut tr) = (0.0, 0.0);
        let mut aug = WithTangent::new(&sys, 3, Tangents::Jacobian);
        Sdirk2::new(h)
            .advance(&mut aug, &mut t, &mut y, span, &mut tr, 1e9)
            .unwrap();
        let flow = |x: [f64; 3]| {
            let mut x = x.to_vec();
            let (mut t, mut tr) = (0.0, 0.0);
            Sdirk2::new(h)
                .advance(
                    &mut StateOnly::new(&sys),
                    &mut t,
                    &mut x,
                    span,
                    &mut tr,
                    1e9,
                )
                .unwrap();
            x
        };
        let eps = 1e-6;
        for j in 0..3 {
            let (mut up, mut down) = (x0, x0);
            up[j] += eps;
            down[j] -= eps;
            let (a, b) = (flow(up), flow(down));
            for i in 0..3 {
                let fd = (a[i] - b[i]) / (2.0 * eps);
                let got = y[3 + 3 * j + i];
                assert!(
                    (got - fd).abs() < 1e-6 * fd.abs().max(1.0),
                    "∂x{i}/∂x{j}: {got} vs {fd}"
                );
            }
        }
        // The state is the state-only run's, to the Newton tolerance.
        for (u, v) in y[..3].iter().zip(flow(x0)) {
            assert!((u - v).abs() < 1e-9);
        }
    }

    #[test]
    fn second_order_on_a_smooth_flow() {
        // Halving h quarters the error at t = 1 (against an RK4 run at h = 1e-4).
        let sys = Lorenz::default();
        let run = |h: f64, rk: bool| {
            let mut x = vec![1.5, -2.0, 20.0];
            let (mut t, mut tr) = (0.0, 0.0);
            let mut aug = StateOnly::new(&sys);
            if rk {
                crate::integrate::Rk4::new(h)
                    .advance(&mut aug, &mut t, &mut x, 1.0, &mut tr, 1e9)
                    .unwrap();
            } else {
                Sdirk2::new(h)
                    .advance(&mut aug, &mut t, &mut x, 1.0, &mut tr, 1e9)
                    .unwrap();
            }
            x
        };
        let exact = run(1e-4, true);
        let err = |h: f64| {
            run(h, false)
                .iter()
                .zip(&exact)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
        };
        let ratio = err(0.002) / err(0.001);
        assert!((3.6..4.4).contains(&ratio), "error ratio {ratio}");
    }

    /// `dx/dt = −1000 sign(x)`: near 0 the stage equation has no solution (the root jumps
    /// across zero), so Newton cannot converge at any sub-step.
    struct Relay;
    impl crate::system::Flow for Relay {
        fn dim(&self) -> usize {
            1
        }
        fn rhs<T: crate::scalar::Scalar>(
            &self,
            _t: f64,
            x: &[T],
            d: &mut [T],
        ) -> Result<(), crate::error::RhsError> {
            d[0] = T::from(if x[0].re() > 0.0 { -1e3 } else { 1e3 });
            Ok(())
        }
    }

    #[test]
    fn a_step_newton_cannot_solve_is_an_error_with_time_and_state() {
        let mut x = vec![1e-3];
        let (mut t, mut tr) = (0.25, 0.0);
        let e = Sdirk2::new(0.01)
            .advance(
                &mut StateOnly::new(&Relay),
                &mut t,
                &mut x,
                0.5,
                &mut tr,
                1e9,
            )
            .unwrap_err();
        match &e {
            NumericalError::ImplicitStep { t, reason, state } => {
                assert_eq!(*t, 0.25);
                assert_eq!(state.0, vec![1e-3]);
                assert!(reason.contains("Newton did not converge"), "{reason}");
            }
            other => panic!("{other:?}"),
        }
        assert!(e.to_string().contains("try a smaller dt"), "{e}");
        // Nothing was written: the state is the last good one.
        assert_eq!((t, x[0]), (0.25, 1e-3));
    }
}
