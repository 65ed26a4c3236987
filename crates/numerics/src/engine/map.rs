//! The QR (Benettin) executor for discrete maps.

use super::accumulate::Accumulator;
use super::flow::{Shape, finish};
use super::{Failure, Observer, Spectrum, SpectrumConfig, Throttle};
use crate::error::{NumericalError, check_state, system_failure};
use crate::integrate::Tangents;
use crate::jacobian::JacobianWorkspace;
use crate::linalg::{Householder, ln_abs_det, tangent_product};
use crate::system::{AsFunction, Map};

/// A map's state and frame iterated together (scratch sized once).
pub(crate) struct MapState<'a, M: Map + ?Sized> {
    func: AsFunction<'a, M>,
    n: usize,
    ws: JacobianWorkspace,
    jac: Vec<f64>,
    lu: Vec<f64>,
    next: Vec<f64>,
    q_next: Vec<f64>,
}

impl<'a, M: Map + ?Sized> MapState<'a, M> {
    /// Scratch for `sys` with a frame of `k` vectors.
    pub(crate) fn new(sys: &'a M, k: usize) -> Self {
        let n = sys.dim();
        Self {
            func: AsFunction(sys),
            n,
            ws: JacobianWorkspace::new(n),
            jac: vec![0.0; n * n],
            lu: vec![0.0; n * n],
            next: vec![0.0; n],
            q_next: vec![0.0; n * k],
        }
    }

    /// One iteration of state and frame; returns `ln |det Dg|` if asked.
    #[inline]
    pub(crate) fn iterate(
        &mut self,
        it: u64,
        y: &mut [f64],
        with_det: bool,
        escape: f64,
    ) -> Result<f64, NumericalError> {
        let n = self.n;
        let (x, q) = y.split_at_mut(n);
        self.ws
            .eval(&self.func, it as f64, x, &mut self.next, &mut self.jac)
            .map_err(|e| system_failure(it as f64, x, e))?;
        tangent_product(n, &self.jac, q, &mut self.q_next);
        q.copy_from_slice(&self.q_next);
        x.copy_from_slice(&self.next);
        check_state((it + 1) as f64, x, escape)?;
        if with_det {
            self.lu.copy_from_slice(&self.jac);
            Ok(ln_abs_det(n, &mut self.lu))
        } else {
            Ok(0.0)
        }
    }
}

/// The first `k` Lyapunov exponents (per iteration) of a map from `(n0, x0)`.
///
/// `cfg.transient`, `cfg.time` and `cfg.tau` count iterations. `mean_trace` is the mean of
/// `ln |det Dg|`, which the sum of a full spectrum must equal.
pub fn map_spectrum<M: Map + ?Sized>(
    sys: &M,
    n0: u64,
    x0: &[f64],
    cfg: &SpectrumConfig,
    obs: &mut dyn Observer,
) -> Result<Spectrum, Failure> {
    let n = sys.dim();
    let k = cfg.validate(n, x0)?;
    let shape = Shape {
        n,
        k,
        tangents: Tangents::Jacobian,
        frame: cfg.initial_frame.resolve(n, k),
    };
    let transient = cfg.transient.round() as u64;
    let iterations = cfg.time.round() as u64;
    let tau = (cfg.tau.round() as u64).max(1);
    let intervals = iterations.div_ceil(tau);
    let total = (transient + iterations) as f64;
    let mut throttle = Throttle::new(total);
    let mut st = MapState::new(sys, k);
    let mut qr = Householder::new(n, k);
    let mut r = vec![0.0; k];
    let mut ln_r = vec![0.0; k];
    let mut y = vec![0.0; n * (1 + k)];
    y[..n].copy_from_slice(x0);
    y[n..].copy_from_slice(&cfg.frame(n, k));
    let mut it = n0;
    for i in 0..transient {
        st.iterate(it, &mut y, false, cfg.escape_radius)?;
        it += 1;
        if cfg.align_during_transient && ((i + 1) % tau == 0 || i + 1 == transient) {
            super::flow::reorthonormalise(&mut qr, it as f64, n, &mut y, &mut r, &mut ln_r)?;
        }
        throttle.tick((i + 1) as f64, obs)?;
    }
    if !cfg.align_during_transient {
        y[n..].copy_from_slice(&cfg.frame(n, k));
    }
    let mut acc = Accumulator::new(k, intervals, cfg.batches, cfg.history_points);
    let mut det_sum = 0.0;
    let mut done = 0u64;
    // A failure keeps the intervals finished, if any.
    let fail = |error, acc: Accumulator, det_sum, done, it: u64, y: &[f64]| Failure {
        error,
        partial: (acc.intervals_done() > 0).then(|| {
            Box::new(finish(
                acc,
                shape,
                Some(det_sum),
                done,
                transient,
                it as f64,
                &y[..n],
            ))
        }),
    };
    for _ in 0..intervals {
        let len = tau.min(iterations - done);
        let mut failed = None;
        let mut det_here = 0.0;
        for _ in 0..len {
            match st.iterate(it, &mut y, true, cfg.escape_radius) {
                Ok(d) => det_here += d,
                Err(e) => {
                    failed = Some(e);
                    break;
                }
            }
            it += 1;
        }
        let step_result = match failed {
            Some(e) => Err(e),
            None => super::flow::reorthonormalise(&mut qr, it as f64, n, &mut y, &mut r, &mut ln_r),
        };
        if let Err(error) = step_result {
            return Err(fail(error, acc, det_sum, done, it, &y));
        }
        det_sum += det_here;
        done += len;
        acc.add(len as f64, &ln_r);
        if let Err(error) = throttle.tick((transient + done) as f64, obs) {
            return Err(fail(error, acc, det_sum, done, it, &y));
        }
    }
    obs.progress(total, total);
    Ok(finish(
        acc,
        shape,
        Some(det_sum),
        done,
        transient,
        it as f64,
        &y[..n],
    ))
}
