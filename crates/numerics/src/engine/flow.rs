//! The QR (Benettin) executor for continuous flows.

use super::accumulate::{Accumulator, kaplan_yorke, sort_desc};
use super::refine::{Cut, Frames};
use super::{Failure, FrameUsed, Observer, Spectrum, SpectrumConfig, Throttle};
use crate::error::{NumericalError, StateDump};
use crate::integrate::{
    Augmented, FixedTangent, IntegratorConfig, StateOnly, Stepper, Tangents, WithTangent,
};
use crate::linalg::Householder;
use crate::system::Flow;

/// Re-orthonormalises the tangent part of `y` and writes `ln R_jj`.
pub(crate) fn reorthonormalise(
    qr: &mut Householder,
    t: f64,
    n: usize,
    y: &mut [f64],
    r: &mut [f64],
    ln_r: &mut [f64],
) -> Result<(), NumericalError> {
    let (x, q) = y.split_at_mut(n);
    reorthonormalise_frame(qr, t, x, q, r, ln_r)
}

/// Re-orthonormalises the frame `q` (of the state `x`) and writes `ln R_jj`.
pub(crate) fn reorthonormalise_frame(
    qr: &mut Householder,
    t: f64,
    x: &[f64],
    q: &mut [f64],
    r: &mut [f64],
    ln_r: &mut [f64],
) -> Result<(), NumericalError> {
    qr.factor(q, r);
    ln_diagonal(t, x, r, ln_r)
}

/// `ln R_jj` of the diagonal `r` into `ln_r`, or the error of a degenerate frame at `(t, x)`:
/// an `R_jj` that is zero, subnormal (rounding too: its logarithm would be garbage) or not
/// finite.
pub(crate) fn ln_diagonal(
    t: f64,
    x: &[f64],
    r: &[f64],
    ln_r: &mut [f64],
) -> Result<(), NumericalError> {
    for (j, (&rj, l)) in r.iter().zip(ln_r.iter_mut()).enumerate() {
        if !(rj >= f64::MIN_POSITIVE && rj.is_finite()) {
            return Err(NumericalError::TangentDegenerate {
                t,
                index: j,
                length: rj,
                state: StateDump(x.to_vec()),
            });
        }
        *l = rj.ln();
    }
    Ok(())
}

/// The first `k` Lyapunov exponents of a flow from `(t0, x0)` by the discrete QR method.
///
/// The state and `k` tangent vectors are integrated together (by the exact Jacobian or
/// directional derivatives, both by automatic differentiation); every `tau` the frame is
/// re-orthonormalised by Householder QR with a positive diagonal and `ln R_jj` is
/// accumulated. With the Jacobian formed ([`Tangents::Jacobian`]) `trace J` is integrated
/// by the same quadrature, so `sum - mean_trace` measures the integration error of the
/// variational equation; with directional derivatives no matrix is formed and the cost
/// per step is `⌈k/8⌉` right-hand-side passes.
pub fn flow_spectrum<S: Flow + ?Sized>(
    sys: &S,
    t0: f64,
    x0: &[f64],
    cfg: &SpectrumConfig,
    integrator: &IntegratorConfig,
    obs: &mut dyn Observer,
) -> Result<Spectrum, Failure> {
    let n = sys.dim();
    let k = cfg.validate(n, x0)?;
    integrator.validate()?;
    integrator.check_work(cfg.transient + cfg.time)?;
    let mode = cfg.tangents.resolve(k, n);
    // A small system with a full frame runs in stack arrays of constant length.
    macro_rules! fixed {
        ($($dim:literal)*) => {
            match n {
                $($dim if k == n => {
                    let tangent = FixedTangent::<S, $dim>::new(sys, mode);
                    return run(sys, tangent, mode, t0, x0, cfg, integrator, obs);
                })*
                _ => {}
            }
        };
    }
    crate::integrate::with_fixed_dims!(fixed);
    let tangent = WithTangent::new(sys, k, mode);
    run(sys, tangent, mode, t0, x0, cfg, integrator, obs)
}

/// The executor's loop over any tangent system (checked settings).
#[allow(clippy::too_many_arguments)]
fn run<S: Flow + ?Sized, A: Augmented>(
    sys: &S,
    mut tangent: A,
    mode: Tangents,
    t0: f64,
    x0: &[f64],
    cfg: &SpectrumConfig,
    integrator: &IntegratorConfig,
    obs: &mut dyn Observer,
) -> Result<Spectrum, Failure> {
    let n = sys.dim();
    let k = tangent.len() / n - 1;
    let shape = Shape {
        n,
        k,
        tangents: mode,
        frame: cfg.initial_frame.resolve(n, k),
    };
    let total = cfg.transient + cfg.time;
    let mut throttle = Throttle::new(total);
    let mut qr = Householder::new(n, k);
    let mut r = vec![0.0; k];
    let mut ln_r = vec![0.0; k];
    let mut y = vec![0.0; n * (1 + k)];
    y[..n].copy_from_slice(x0);
    y[n..].copy_from_slice(&cfg.frame(n, k));
    let mut t = t0;
    let mut stepper = integrator.build();
    let mut cut = Cut::new(integrator);
    let mut ln_sum = vec![0.0; k];
    let mut frames = Frames {
        n,
        k,
        frames: 1,
        qr: &mut qr,
        r: &mut r,
        ln_r: &mut ln_r,
        ln_sum: &mut ln_sum,
    };
    let mut discard = 0.0;
    let mut transient_steps = 0;

    // Transient: align the frame (or just move the state).
    if cfg.transient > 0.0 {
        let m = (cfg.transient / cfg.tau).ceil().max(1.0);
        let dtau = cfg.transient / m;
        if cfg.align_during_transient {
            for i in 1..=(m as u64) {
                let t_end = t0 + i as f64 * dtau;
                transient_steps += cut.advance(
                    &mut stepper,
                    &mut tangent,
                    &mut t,
                    &mut y,
                    t_end,
                    &mut discard,
                    cfg.escape_radius,
                    &mut frames,
                )?;
                stepper.invalidate();
                throttle.tick(t - t0, obs)?;
            }
        } else {
            let mut state = StateOnly::new(sys);
            let mut s2 = integrator.build();
            let t_end = t0 + cfg.transient;
            transient_steps += s2.advance(
                &mut state,
                &mut t,
                &mut y[..n],
                t_end,
                &mut discard,
                cfg.escape_radius,
            )?;
        }
    }

    // Accumulation.
    let intervals = (cfg.time / cfg.tau).round().max(1.0) as u64;
    let dtau = cfg.time / intervals as f64;
    let start = t;
    let mut acc = Accumulator::new(k, intervals, cfg.batches, cfg.history_points);
    let mut trace_integral = 0.0;
    let mut steps = 0;
    // The time and state of the last QR, where a failed interval's partial result ends (a
    // stepper that fails midway may leave `t` or `y` past it).
    let (mut t_done, mut x_done) = (t, y[..n].to_vec());
    let fail = |error: NumericalError, acc: Accumulator, trace: f64, steps, t, x: &[f64]| Failure {
        error,
        partial: (acc.intervals_done() > 0).then(|| {
            let trace = mode.tracks_trace().then_some(trace);
            Box::new(finish(acc, shape, trace, steps, transient_steps, t, x))
        }),
    };
    for i in 1..=intervals {
        let t_end = start + i as f64 * dtau;
        let mut trace_here = 0.0;
        let advanced = cut.advance(
            &mut stepper,
            &mut tangent,
            &mut t,
            &mut y,
            t_end,
            &mut trace_here,
            cfg.escape_radius,
            &mut frames,
        );
        match advanced {
            Ok(s) => steps += s,
            Err(e) => {
                acc.cut_into(cut.last);
                return Err(fail(e, acc, trace_integral, steps, t_done, &x_done));
            }
        }
        t_done = t;
        x_done.copy_from_slice(&y[..n]);
        stepper.invalidate();
        trace_integral += trace_here;
        acc.add(dtau, frames.ln_sum);
        acc.cut_into(cut.last);
        if let Err(e) = throttle.tick(cfg.transient + (t - start), obs) {
            return Err(fail(e, acc, trace_integral, steps, t_done, &x_done));
        }
    }
    obs.progress(total, total);
    Ok(finish(
        acc,
        shape,
        mode.tracks_trace().then_some(trace_integral),
        steps,
        transient_steps,
        t,
        &y[..n],
    ))
}

/// What a run computed, for its [`Spectrum`]: `k` of `n` exponents, by these tangents,
/// from this frame.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Shape {
    pub n: usize,
    pub k: usize,
    pub tangents: Tangents,
    pub frame: FrameUsed,
}

/// Turns an accumulator into a [`Spectrum`].
pub(crate) fn finish(
    acc: Accumulator,
    shape: Shape,
    trace_integral: Option<f64>,
    steps: u64,
    transient_steps: u64,
    t: f64,
    x: &[f64],
) -> Spectrum {
    let Shape {
        n,
        k,
        tangents,
        frame,
    } = shape;
    let (unsorted, unsorted_stderr, sum_stderr) = acc.estimates();
    let (exponents, stderr) = sort_desc(&unsorted, &unsorted_stderr);
    let sum: f64 = exponents.iter().sum();
    let time = acc.elapsed();
    let mean_trace = trace_integral.map(|tr| tr / time);
    let intervals = acc.intervals_done();
    let pieces = acc.pieces();
    Spectrum {
        kaplan_yorke: kaplan_yorke(&exponents, k == n),
        residual: mean_trace.filter(|_| k == n).map(|m| sum - m),
        tangents,
        frame,
        exponents,
        unsorted,
        stderr,
        unsorted_stderr,
        sum,
        sum_stderr,
        mean_trace,
        time,
        steps,
        transient_steps,
        intervals,
        pieces,
        history: acc.into_history(),
        final_time: t,
        final_state: x.to_vec(),
    }
}
