//! The small-system path: a state of `N` variables (`N` in [`FIXED_DIMS`]) with a full
//! frame of `N` tangent vectors, in stack arrays of constant length, so that the steppers'
//! loops, the dual pass and the frame product have compile-time bounds and touch no heap.

use super::augmented::workspace;
use super::{Augmented, KernelSpan, Rk4Kernel, Rk4Span, Stages, Tangents};
use crate::error::{NumericalError, RhsError, check_state, system_failure};
use crate::jacobian::{JacobianWorkspace, Lane};
use crate::scalar::Jet;
use crate::system::Flow;

/// Calls the macro `$m` with the fixed dimensions: the one place they are listed.
macro_rules! with_fixed_dims {
    ($m:ident) => {
        $m!(3 4 12)
    };
}
pub(crate) use with_fixed_dims;

macro_rules! dims_array {
    ($($dim:literal)*) => {
        [$($dim),*]
    };
}

/// The dimensions that take the fixed-size path: 3 (Lorenz, Rössler and most textbook
/// flows), 4 (hyperchaotic flows) and 12 (the rigid-body vehicle). Each size is compiled
/// for every system, so only sizes that are run often are listed (`engine::flow` matches
/// on these).
pub const FIXED_DIMS: &[usize] = &with_fixed_dims!(dims_array);

/// The state with a full frame of `N` tangent vectors, `y = [x, q_1, …, q_N]`, evaluated
/// in one dual pass of `Jet<N>`: seeded with unit vectors (the Jacobian, then `J·Q` and
/// `trace J`) or with the frame's columns (`J·Q` directly, no trace). Its RK4 steps with
/// [`Tangents::Jacobian`] seed unit vectors at the step points only and integrate the trace
/// by Simpson's rule over them (docs/numerics.md).
pub struct FixedTangent<'a, S: Flow + ?Sized, const N: usize> {
    sys: &'a S,
    jacobian: bool,
    ws: Option<JacobianWorkspace>,
}

impl<'a, S: Flow + ?Sized, const N: usize> FixedTangent<'a, S, N> {
    /// Wraps a flow of dimension `N`; `mode` must be resolved (`Jacobian` or
    /// `Directional`).
    pub fn new(sys: &'a S, mode: Tangents) -> Self {
        debug_assert_eq!(sys.dim(), N);
        Self {
            sys,
            jacobian: mode == Tangents::Jacobian,
            ws: None,
        }
    }
}

/// A point of the augmented system: the state and its frame by rows, `q[i][j]` being
/// component `i` of tangent vector `j` — so a row is the derivative part of the dual
/// number of state `i`, seeded and read without a transpose.
#[derive(Clone, Copy)]
struct Point<const N: usize> {
    x: [f64; N],
    q: [[f64; N]; N],
}

impl<const N: usize> Point<N> {
    const ZERO: Self = Self {
        x: [0.0; N],
        q: [[0.0; N]; N],
    };

    /// Reads `y = [x, q_1, …, q_N]`.
    #[inline(always)]
    fn load(y: &[f64]) -> Self {
        let mut p = Self::ZERO;
        p.x.copy_from_slice(&y[..N]);
        for (i, row) in p.q.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = y[N * (1 + j) + i];
            }
        }
        p
    }

    /// Writes `y = [x, q_1, …, q_N]`.
    #[inline(always)]
    fn store(&self, y: &mut [f64]) {
        y[..N].copy_from_slice(&self.x);
        for (i, row) in self.q.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                y[N * (1 + j) + i] = *v;
            }
        }
    }

    /// Every component `v` becomes `g(v, o)` with `o` the matching one of `other`.
    #[inline(always)]
    fn update(&mut self, other: &Self, g: impl Fn(f64, f64) -> f64) {
        for (v, o) in self.x.iter_mut().zip(&other.x) {
            *v = g(*v, *o);
        }
        for (c, oc) in self.q.iter_mut().zip(&other.q) {
            for (v, o) in c.iter_mut().zip(oc) {
                *v = g(*v, *o);
            }
        }
    }
}

impl<S: Flow + ?Sized, const N: usize> FixedTangent<'_, S, N> {
    /// The augmented field at `p` into `d`: with `jac` the Jacobian is formed (unit seeds),
    /// multiplied into the frame and its trace returned; without, the dual numbers are
    /// seeded with the frame's columns (`J·Q` directly) and 0 is returned.
    #[inline(always)]
    fn field(&self, jac: bool, t: f64, p: &Point<N>, d: &mut Point<N>) -> Result<f64, RhsError> {
        let fd = self.pass(t, &p.x, (!jac).then_some(&p.q))?;
        for i in 0..N {
            d.x[i] = fd[i].re;
        }
        if !jac {
            for i in 0..N {
                d.q[i] = fd[i].du;
            }
            return Ok(0.0);
        }
        // fd[i].du[l] = dF_i/dx_l: row i of J·Q is Σ_l J_il (row l of Q), summed over l in
        // order as a dot product would.
        let mut trace = 0.0;
        for i in 0..N {
            trace += fd[i].du[i];
        }
        for i in 0..N {
            let mut row = [0.0; N];
            for l in 0..N {
                let a = fd[i].du[l];
                for j in 0..N {
                    row[j] += a * p.q[l][j];
                }
            }
            d.q[i] = row;
        }
        Ok(trace)
    }

    /// One dual pass at `(t, x)`, seeded with the frame's rows or, without one, with unit
    /// vectors (the Jacobian).
    #[inline(always)]
    fn pass(
        &self,
        t: f64,
        x: &[f64; N],
        rows: Option<&[[f64; N]; N]>,
    ) -> Result<[Jet<N>; N], RhsError> {
        let mut xd = [Jet::<N>::from(0.0); N];
        for i in 0..N {
            xd[i].re = x[i];
            match rows {
                Some(q) => xd[i].du = q[i],
                None => xd[i].du[i] = 1.0,
            }
        }
        let mut fd = [Jet::<N>::from(0.0); N];
        self.sys.rhs(t, &xd, &mut fd)?;
        Ok(fd)
    }

    /// `trace J` at `(t, x)` alone (one dual pass with unit seeds).
    #[inline(always)]
    fn trace_at(&self, t: f64, x: &[f64; N]) -> Result<f64, RhsError> {
        let fd = self.pass(t, x, None)?;
        Ok((0..N).map(|i| fd[i].du[i]).sum())
    }

    /// RK4 on stack points; `y` holds the last completed step, also when a step fails.
    fn rk4(&self, run: &Rk4Span, y: &mut [f64], trace: &mut f64) -> Result<(), NumericalError> {
        let mut p = Point::<N>::load(y);
        let kernel = |stages| self.sys.rk4_kernel(stages).filter(|k| k.dim() == N);
        let out = match (self.jacobian, run.steps) {
            // Two steps or more: the Jacobian at the step points only, for Simpson's rule.
            (true, 2..) => match kernel(Stages::StepPoints) {
                Some(k) => self.rk4_compiled(&k, true, run, &mut p, trace),
                None => self.rk4_loop::<STEP_POINTS>(run, &mut p, trace),
            },
            (true, _) => self.rk4_loop::<EVERY_STAGE>(run, &mut p, trace),
            (false, _) => match kernel(Stages::Directional) {
                Some(k) => self.rk4_compiled(&k, false, run, &mut p, trace),
                None => self.rk4_loop::<DIRECTIONAL>(run, &mut p, trace),
            },
        };
        p.store(y);
        out
    }

    /// [`super::Rk4`]'s loop, component for component, with the stages' tangents and the
    /// trace quadrature set by `TRACE`: [`DIRECTIONAL`] (no trace), [`EVERY_STAGE`] (the
    /// Jacobian at every stage, RK4's own weights on the trace) or [`STEP_POINTS`] (the
    /// Jacobian at the first stage of every step, the step point, and directional
    /// derivatives at the other three; `∫ trace J dt` by [`simpson_weight`] over the step
    /// points, with one more trace at the span's end).
    // Each mode is its own function: one loop's registers and code, not three inlined.
    #[inline(never)]
    fn rk4_loop<const TRACE: u8>(
        &self,
        run: &Rk4Span,
        p: &mut Point<N>,
        trace: &mut f64,
    ) -> Result<(), NumericalError> {
        let (h, hh, h6) = (run.h, 0.5 * run.h, run.h / 6.0);
        let (mut k1, mut k2, mut k3, mut k4) = (Point::ZERO, Point::ZERO, Point::ZERO, Point::ZERO);
        let mut ys;
        // Σ wᵢ trace(tᵢ) over the step points (STEP_POINTS).
        let mut weighted = 0.0;
        for i in 0..run.steps {
            let ti = run.t0 + i as f64 * h;
            // A failure inside the system stops with the state at the start of the step.
            let fail = |e, x: &[f64; N]| system_failure(ti, x, e);
            let x0 = p.x;
            let tr1 = self
                .field(TRACE != DIRECTIONAL, ti, p, &mut k1)
                .map_err(|e| fail(e, &x0))?;
            ys = *p;
            ys.update(&k1, |y, k| y + hh * k);
            let tr2 = self
                .field(TRACE == EVERY_STAGE, ti + hh, &ys, &mut k2)
                .map_err(|e| fail(e, &x0))?;
            ys = *p;
            ys.update(&k2, |y, k| y + hh * k);
            k1.update(&k2, |a, k| a + 2.0 * k); // k1 now accumulates the weighted sum
            let tr3 = self
                .field(TRACE == EVERY_STAGE, ti + hh, &ys, &mut k3)
                .map_err(|e| fail(e, &x0))?;
            ys = *p;
            ys.update(&k3, |y, k| y + h * k);
            k1.update(&k3, |a, k| a + 2.0 * k);
            let tr4 = self
                .field(TRACE == EVERY_STAGE, ti + h, &ys, &mut k4)
                .map_err(|e| fail(e, &x0))?;
            k1.update(&k4, |a, k| a + k);
            p.update(&k1, |y, k| y + h6 * k);
            match TRACE {
                EVERY_STAGE => *trace += h6 * (tr1 + 2.0 * (tr2 + tr3) + tr4),
                STEP_POINTS => weighted += simpson_weight(i, run.steps) * tr1,
                _ => {}
            }
            let tn = if i + 1 == run.steps {
                run.t_end
            } else {
                ti + h
            };
            check_state(tn, &p.x, run.escape)?;
        }
        if TRACE == STEP_POINTS {
            let m = run.steps;
            let last = self
                .trace_at(run.t_end, &p.x)
                .map_err(|e| system_failure(run.t_end, &p.x, e))?;
            *trace += h * (weighted + simpson_weight(m, m) * last);
        }
        Ok(())
    }
}

impl<S: Flow + ?Sized, const N: usize> FixedTangent<'_, S, N> {
    /// [`Self::rk4_loop`] (with [`STEP_POINTS`] if `jacobian`, else [`DIRECTIONAL`]) by the
    /// system's compiled kernel, in chunks of steps whose traces are weighted here in the
    /// loop's order: the same results to the last bit.
    fn rk4_compiled(
        &self,
        kernel: &Rk4Kernel<'_>,
        jacobian: bool,
        run: &Rk4Span,
        p: &mut Point<N>,
        trace: &mut f64,
    ) -> Result<(), NumericalError> {
        const CHUNK: u64 = 64;
        let mut traces = [0.0; CHUNK as usize];
        let mut weighted = 0.0;
        let mut i = 0;
        while i < run.steps {
            let span = KernelSpan {
                t0: run.t0,
                h: run.h,
                bound: run.escape.min(f64::MAX),
                from: i,
                to: run.steps.min(i + CHUNK),
            };
            let q = p.q.as_flattened_mut();
            let Some(done) = kernel.steps(&span, &mut p.x, q, &mut traces) else {
                // Lengths that do not fit, the same at every call: so at the first, with
                // nothing run, and the loop takes the whole span.
                return match jacobian {
                    true => self.rk4_loop::<STEP_POINTS>(run, p, trace),
                    false => self.rk4_loop::<DIRECTIONAL>(run, p, trace),
                };
            };
            let taken = if done < span.to { done + 1 } else { done };
            if jacobian {
                for s in i..taken {
                    weighted += simpson_weight(s, run.steps) * traces[(s - i) as usize];
                }
            }
            if done < span.to {
                // The kernel's test is `check_state`'s: this reports its failure.
                let tn = if done + 1 == run.steps {
                    run.t_end
                } else {
                    run.t0 + done as f64 * run.h + run.h
                };
                check_state(tn, &p.x, run.escape)?;
            }
            i = taken;
        }
        if jacobian {
            let m = run.steps;
            let last = self
                .trace_at(run.t_end, &p.x)
                .map_err(|e| system_failure(run.t_end, &p.x, e))?;
            *trace += run.h * (weighted + simpson_weight(m, m) * last);
        }
        Ok(())
    }
}

/// [`FixedTangent::rk4_loop`]'s stages: directional tangents, no trace.
const DIRECTIONAL: u8 = 0;
/// The Jacobian at every stage; the trace by RK4's weights.
const EVERY_STAGE: u8 = 1;
/// The Jacobian at the step points; the trace by Simpson's rule over them.
const STEP_POINTS: u8 = 2;

/// The weight (in units of the step) of step point `i` of `m ≥ 2` equal steps in the
/// composite rule that integrates to fourth order from the step points alone: Simpson's
/// 1/3 rule over pairs of steps, and for odd `m` Simpson's 3/8 rule over the last three.
fn simpson_weight(i: u64, m: u64) -> f64 {
    /// Composite Simpson over `s` (even, ≥ 0) steps.
    fn pairs(i: u64, s: u64) -> f64 {
        match i {
            _ if s == 0 || i > s => 0.0,
            _ if i == 0 || i == s => 1.0 / 3.0,
            _ if i % 2 == 1 => 4.0 / 3.0,
            _ => 2.0 / 3.0,
        }
    }
    if m.is_multiple_of(2) {
        return pairs(i, m);
    }
    let s = m - 3;
    let tail = match i.checked_sub(s) {
        Some(0) | Some(3) => 3.0 / 8.0,
        Some(1) | Some(2) => 9.0 / 8.0,
        _ => 0.0,
    };
    pairs(i, s) + tail
}

impl<S: Flow + ?Sized, const N: usize> Augmented for FixedTangent<'_, S, N> {
    #[inline(always)]
    fn len(&self) -> usize {
        N * (1 + N)
    }
    #[inline(always)]
    fn state_len(&self) -> usize {
        N
    }
    #[inline(always)]
    fn eval(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<f64, RhsError> {
        let mut d = Point::ZERO;
        let trace = self.field(self.jacobian, t, &Point::load(y), &mut d)?;
        d.store(dy);
        Ok(trace)
    }
    fn rk4_steps(
        &mut self,
        run: &Rk4Span,
        y: &mut [f64],
        trace_integral: &mut f64,
    ) -> Option<Result<(), NumericalError>> {
        Some(self.rk4(run, y, trace_integral))
    }
    fn state_rhs(&mut self, t: f64, x: &[f64], f: &mut [f64]) -> Result<(), RhsError> {
        self.sys.rhs(t, x, f)
    }
    fn state_lanes(&mut self, t: f64, x: &[Lane], f: &mut [Lane]) -> Result<(), RhsError> {
        self.sys.rhs(t, x, f)
    }
    fn state_jacobian(
        &mut self,
        t: f64,
        x: &[f64],
        f: &mut [f64],
        jac: &mut [f64],
    ) -> Result<f64, RhsError> {
        workspace(&mut self.ws, N).eval(self.sys, t, x, f, jac)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::WithTangent;
    use crate::reference_systems::{Lorenz, Rossler};

    /// The fixed-size path evaluates the same augmented field as the general one, in both
    /// modes, and its trace is the Jacobian's.
    fn same_field<S: Flow, const N: usize>(sys: &S, x: [f64; N]) {
        let mut y = vec![0.0; N * (1 + N)];
        y[..N].copy_from_slice(&x);
        for (i, v) in y[N..].iter_mut().enumerate() {
            *v = ((i * 7 + 3) % 11) as f64 / 5.0 - 1.0;
        }
        for mode in [Tangents::Jacobian, Tangents::Directional] {
            let (mut a, mut b) = (vec![0.0; y.len()], vec![0.0; y.len()]);
            let ta = FixedTangent::<S, N>::new(sys, mode)
                .eval(0.3, &y, &mut a)
                .unwrap();
            let tb = WithTangent::new(sys, N, mode)
                .eval(0.3, &y, &mut b)
                .unwrap();
            assert!((ta - tb).abs() < 1e-12, "{mode:?}: trace {ta} vs {tb}");
            for (u, v) in a.iter().zip(&b) {
                assert!(
                    (u - v).abs() < 1e-12 * v.abs().max(1.0),
                    "{mode:?}: {u} vs {v}"
                );
            }
        }
        let jac = crate::jacobian::jacobian(sys, 0.3, &x).unwrap();
        let trace: f64 = (0..N).map(|i| jac[i * N + i]).sum();
        let mut a = vec![0.0; y.len()];
        let t = FixedTangent::<S, N>::new(sys, Tangents::Jacobian)
            .eval(0.3, &y, &mut a)
            .unwrap();
        assert!((t - trace).abs() < 1e-12);
    }

    #[test]
    fn the_step_point_weights_integrate_cubics_exactly() {
        // ∫₀ᵐ t^d dt = m^(d+1)/(d+1) for d ≤ 3 from the values at 0, 1, …, m.
        for m in 2..=13u64 {
            for d in 0..=3 {
                let sum: f64 = (0..=m)
                    .map(|i| simpson_weight(i, m) * (i as f64).powi(d))
                    .sum();
                let exact = (m as f64).powi(d + 1) / (d + 1) as f64;
                assert!(
                    (sum - exact).abs() < 1e-12 * exact,
                    "m = {m}, degree {d}: {sum} vs {exact}"
                );
            }
        }
    }

    /// A span of steps on the fixed path: the state to the last bit of the general loop's
    /// (the same arithmetic), the frame to rounding (its stages are directional), the
    /// trace integral to the quadratures' difference (Lorenz's trace is constant: none).
    #[test]
    fn a_span_of_fixed_steps_matches_the_general_loop() {
        use crate::integrate::{Rk4, Stepper};
        let sys = Lorenz::default();
        let mut y = vec![1.5, -2.0, 20.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
        let mut z = y.clone();
        let (mut ta, mut tb, mut tra, mut trb) = (0.0, 0.0, 0.0, 0.0);
        let mut fixed = FixedTangent::<Lorenz, 3>::new(&sys, Tangents::Jacobian);
        let mut general = WithTangent::new(&sys, 3, Tangents::Jacobian);
        Rk4::new(0.01)
            .advance(&mut fixed, &mut ta, &mut y, 0.1, &mut tra, 1e9)
            .unwrap();
        Rk4::new(0.01)
            .advance(&mut general, &mut tb, &mut z, 0.1, &mut trb, 1e9)
            .unwrap();
        assert_eq!(y[..3], z[..3]);
        for (a, b) in y[3..].iter().zip(&z[3..]) {
            assert!((a - b).abs() < 1e-13 * b.abs().max(1.0), "{a} vs {b}");
        }
        let exact = -(10.0 + 1.0 + 8.0 / 3.0) * 0.1;
        assert!((tra - exact).abs() < 1e-14 && (trb - exact).abs() < 1e-14);
    }

    #[test]
    fn fixed_path_matches_the_general_one() {
        same_field(&Lorenz::default(), [1.5, -2.0, 20.0]);
        same_field(&Rossler::default(), [0.5, -1.0, 0.2]);
    }
}
