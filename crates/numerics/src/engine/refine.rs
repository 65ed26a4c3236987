//! Re-orthonormalisation intervals cut finer where a frame degenerates (docs/numerics.md).
//!
//! Over one interval `τ` a tangent frame's columns grow apart like `e^{(λ1 − λj) τ}`. The
//! QR's `R_jj` carries an error of about `ε R_11`, so past a spread of `1/ε ≈ 10¹⁶` the
//! contracted columns are rounding: `R_jj` reads as noise at `ε R_11` (the smallest
//! exponents saturate near `(λ1 + ln ε/τ)`), or as zero, or below the smallest normal
//! double; a tangent may overflow. So an interval whose frame spreads beyond
//! [`SPREAD`] (`R_jj/R_11`, the `ln R_jj` then good to 1e-8 relative), or degenerates,
//! is integrated again from its start with the interval cut into twice as many pieces,
//! each re-orthonormalised, until it passes or the pieces are single steps (where the
//! integrator's own multiplier is what there is to measure: a finest piece is accepted
//! at any spread, and fails only if it degenerates). The pieces' `ln R_jj` add up to the
//! interval's (the QR of a product of propagators is the product of the pieces' QRs),
//! so the accumulation is unchanged; a run keeps the finer cut from then on.

use super::flow::reorthonormalise_frame;
use crate::error::NumericalError;
use crate::integrate::{AnyStepper, Augmented, IntegratorConfig, Stepper, steps_within};
use crate::linalg::Householder;

/// The most pieces an interval of an adaptive integrator is cut into.
const MOST_PIECES: u64 = 1024;

/// The smallest `R_jj/R_11` of a frame over one piece that is not cut finer.
pub(crate) const SPREAD: f64 = 1e-8;

/// Why an attempt at an interval did not pass.
enum Attempt {
    /// The frame spread beyond [`SPREAD`] over a piece (a finer cut resolves it).
    Coarse,
    /// The frame degenerated, or the integration failed.
    Failed(NumericalError),
}

/// How finely the intervals are cut, and the interval's start kept for a retry.
#[derive(Debug)]
pub(crate) struct Cut {
    /// Pieces an interval is cut into from now on (1 until a frame spreads past
    /// [`SPREAD`]; an interval of fewer steps takes one piece per step).
    pieces: u64,
    /// Pieces the last interval advanced took.
    pub last: u64,
    /// The fixed step, if the integrator has one (pieces are whole steps).
    dt: Option<f64>,
    saved: Vec<f64>,
}

/// The scratch of a piece's re-orthonormalisation: `frames` frames of `k` columns of
/// length `n` after the state in `y`, their `ln R_jj` summed into `ln_sum` (`frames × k`).
pub(crate) struct Frames<'a> {
    pub n: usize,
    pub k: usize,
    pub frames: usize,
    pub qr: &'a mut Householder,
    pub r: &'a mut [f64],
    pub ln_r: &'a mut [f64],
    pub ln_sum: &'a mut [f64],
}

impl Cut {
    /// An uncut interval for `integrator`.
    pub(crate) fn new(integrator: &IntegratorConfig) -> Self {
        let dt = match *integrator {
            IntegratorConfig::Rk4 { dt } | IntegratorConfig::Sdirk2 { dt } => Some(dt),
            IntegratorConfig::Dopri5 { .. } => None,
        };
        Self {
            pieces: 1,
            last: 1,
            dt,
            saved: Vec::new(),
        }
    }

    /// Advances `(t, y)` to `t_end`, re-orthonormalising every frame after each piece and
    /// summing `ln R_jj` into `f.ln_sum` (zeroed first) and `∫ trace J` into `trace`
    /// (zeroed first); on a degenerate frame, again from the start with twice the pieces.
    /// Returns the steps taken.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn advance<A: Augmented>(
        &mut self,
        stepper: &mut AnyStepper,
        sys: &mut A,
        t: &mut f64,
        y: &mut [f64],
        t_end: f64,
        trace: &mut f64,
        escape: f64,
        f: &mut Frames<'_>,
    ) -> Result<u64, NumericalError> {
        let t0 = *t;
        let span = t_end - t0;
        // Pieces are whole steps of the span's own step, and at most one step each.
        let whole = self.dt.map(|dt| steps_within(dt, span));
        let most = whole.unwrap_or(MOST_PIECES);
        self.saved.clear();
        self.saved.extend_from_slice(y);
        loop {
            let pieces = self.pieces.min(most);
            let finest = pieces == most;
            match pieces_run(
                stepper,
                sys,
                t,
                y,
                t0,
                t_end,
                (pieces, finest),
                whole,
                trace,
                escape,
                f,
            ) {
                Ok(steps) => {
                    self.last = pieces;
                    return Ok(steps);
                }
                Err(Attempt::Coarse)
                | Err(Attempt::Failed(NumericalError::TangentDegenerate { .. }))
                    if !finest =>
                {
                    self.pieces = 2 * pieces;
                    *t = t0;
                    y.copy_from_slice(&self.saved);
                    stepper.invalidate();
                }
                Err(Attempt::Failed(e)) => return Err(e),
                Err(Attempt::Coarse) => unreachable!("the finest cut is never coarse"),
            }
        }
    }
}

/// One attempt at an interval in `pieces` pieces (of whole steps, the span holding
/// `whole` steps, for a fixed-step integrator), `finest` if it cannot be cut finer.
#[allow(clippy::too_many_arguments)]
fn pieces_run<A: Augmented>(
    stepper: &mut AnyStepper,
    sys: &mut A,
    t: &mut f64,
    y: &mut [f64],
    t0: f64,
    t_end: f64,
    (pieces, finest): (u64, bool),
    whole: Option<u64>,
    trace: &mut f64,
    escape: f64,
    f: &mut Frames<'_>,
) -> Result<u64, Attempt> {
    *trace = 0.0;
    f.ln_sum.fill(0.0);
    let span = t_end - t0;
    let mut steps = 0;
    for i in 1..=pieces {
        let end = if i == pieces {
            t_end
        } else {
            match whole {
                Some(s) => t0 + ((i * s) / pieces) as f64 * (span / s as f64),
                None => t0 + span * i as f64 / pieces as f64,
            }
        };
        let mut here = 0.0;
        steps += stepper
            .advance(sys, t, y, end, &mut here, escape)
            .map_err(Attempt::Failed)?;
        *trace += here;
        let (x, frames) = y.split_at_mut(f.n);
        let size = f.n * f.k;
        for slot in 0..f.frames {
            let q = &mut frames[slot * size..(slot + 1) * size];
            reorthonormalise_frame(f.qr, *t, x, q, f.r, f.ln_r).map_err(Attempt::Failed)?;
            // A degenerate column (zero, subnormal) is an error from the QR above.
            let (least, most) =
                f.r.iter()
                    .fold((f64::INFINITY, 0.0_f64), |(a, b), &v| (a.min(v), b.max(v)));
            if least < SPREAD * most && !finest {
                return Err(Attempt::Coarse);
            }
            for (s, l) in f.ln_sum[slot * f.k..(slot + 1) * f.k]
                .iter_mut()
                .zip(f.ln_r.iter())
            {
                *s += l;
            }
        }
        if i < pieces {
            stepper.invalidate();
        }
    }
    Ok(steps)
}
