//! The forward pass: the QR frame along the trajectory, its `R` factors stored over the
//! window and the backward span, the frame at the output rows, and the check frame.

use super::ClvConfig;
use crate::Observer;
use crate::engine::accumulate::Accumulator;
use crate::engine::flow::{ln_diagonal, reorthonormalise_frame};
use crate::engine::map::MapState;
use crate::engine::{FrameUsed, InitialFrame, Tangents, Throttle, random_frame};
use crate::error::NumericalError;
use crate::integrate::{
    Augmented, FixedTangent, IntegratorConfig, StateOnly, Stepper, WithTangent,
};
use crate::linalg::Householder;
use crate::system::{Flow, Map};

/// The check frame's seed is the production frame's plus this (another random frame).
const CHECK_SEED: u64 = 0x5eed_c1f0;

/// The grid of QR times, relative to the window's start: index `j` at `start + j tau`.
#[derive(Debug, Clone)]
pub(crate) struct Plan {
    pub n: usize,
    pub k: usize,
    /// QR interval (time units, or iterations).
    pub tau: f64,
    /// Iterations per interval (maps).
    pub tau_iterations: u64,
    /// The window's start (time, or iteration).
    pub start: f64,
    /// Intervals in the window.
    pub nw: usize,
    /// Intervals of the forward span.
    pub nf: usize,
    /// Intervals before the window where the check frame starts (`2 nf`, or fewer if the
    /// transient is shorter).
    pub nc: usize,
    /// Intervals of the backward span; `2 nb` are integrated for the check.
    pub nb: usize,
    /// Output every `stride` QR times.
    pub stride: usize,
    /// Keep the vectors at the rows.
    pub vectors: bool,
    /// The production frame's initial frame, and what it is.
    pub initial: InitialFrame,
    pub frame: FrameUsed,
}

impl Plan {
    /// Checks the settings (and the memory the run will take) for a system of dimension `n`.
    pub(crate) fn new(
        n: usize,
        x0: &[f64],
        cfg: &ClvConfig,
        is_map: bool,
    ) -> Result<Plan, NumericalError> {
        let sc = &cfg.spectrum;
        let k = sc.validate(n, x0)?;
        let setting = |name, expected, value| NumericalError::Setting {
            name,
            expected,
            value,
        };
        let (tau, nw, tau_iterations) = if is_map {
            let tau = sc.tau.round().max(1.0);
            let nw = (sc.time / tau).round().max(1.0);
            (tau, nw as usize, tau as u64)
        } else {
            let nw = (sc.time / sc.tau).round().max(1.0);
            (sc.time / nw, nw as usize, 0)
        };
        let transient = if is_map {
            sc.transient.round()
        } else {
            sc.transient
        };
        let forward = cfg.forward.unwrap_or(transient / 2.0);
        if !(forward >= 0.0 && forward <= transient * (1.0 + 1e-12)) {
            return Err(setting(
                "the forward span (clv-forward)",
                "between 0 and the transient (the frame starts inside it)",
                forward,
            ));
        }
        let backward = cfg.backward.unwrap_or(forward);
        if !(backward >= 0.0 && backward.is_finite()) {
            return Err(setting(
                "the backward span (clv-backward)",
                "non-negative and finite",
                backward,
            ));
        }
        if cfg.stride == 0 {
            return Err(setting("the row stride", "at least 1", 0.0));
        }
        // `auto` is a random frame even for K = n: the identity's columns may start in
        // invariant coordinate subspaces and then never order themselves by exponent,
        // which the backward pass's upper-triangular C needs.
        let initial = match &sc.initial_frame {
            InitialFrame::Auto { seed } => InitialFrame::Random { seed: *seed },
            other => other.clone(),
        };
        let nf = (forward / tau).round() as usize;
        let available = (transient / tau + 1e-9).floor() as usize;
        let nf = nf.min(available);
        let nb = (backward / tau).round() as usize;
        let plan = Plan {
            n,
            k,
            tau,
            tau_iterations,
            start: transient,
            nw,
            nf,
            nc: (2 * nf).min(available),
            nb,
            stride: cfg.stride,
            vectors: cfg.vectors,
            frame: initial.resolve(n, k),
            initial,
        };
        crate::limits::check_steps(
            (plan.nc + nw + 2 * nb) as f64,
            &format!(
                "covariant vectors over {} QR intervals",
                plan.nc + nw + 2 * nb
            ),
        )
        .map_err(NumericalError::WorkLimit)?;
        crate::limits::check_bytes(
            plan.bytes(),
            &format!(
                "covariant vectors ({k} of {n}) over {} + {} QR intervals{}",
                nw,
                2 * nb,
                if cfg.vectors {
                    format!(", with the vectors at {} rows", plan.rows())
                } else {
                    String::new()
                }
            ),
        )
        .map_err(NumericalError::WorkLimit)?;
        Ok(plan)
    }

    /// Length of the integration after `t0` (time units).
    pub(crate) fn span(&self) -> f64 {
        self.start + (self.nw + 2 * self.nb) as f64 * self.tau
    }

    /// Numbers in a packed upper-triangular `K × K`.
    pub(crate) fn packed(&self) -> usize {
        self.k * (self.k + 1) / 2
    }

    /// Number of output rows.
    pub(crate) fn rows(&self) -> usize {
        self.nw / self.stride + 1 + usize::from(!self.nw.is_multiple_of(self.stride))
    }

    /// Whether grid index `j` (`0..=nw`) is an output row.
    pub(crate) fn is_row(&self, j: usize) -> bool {
        j <= self.nw && (j.is_multiple_of(self.stride) || j == self.nw)
    }

    /// Bytes the storage takes: `R` over the window and twice the backward span, the rows
    /// (states, growth, frames or vectors), the pair angles (f32) and per-interval growth.
    pub(crate) fn bytes(&self) -> f64 {
        let (n, k) = (self.n as f64, self.k as f64);
        let intervals = (self.nw + 2 * self.nb) as f64;
        let rows = self.rows() as f64;
        let per_row = n + k + 1.0 + if self.vectors { n * k } else { 0.0 };
        8.0 * (self.packed() as f64 * intervals + rows * per_row + self.nw as f64 * k + 4.0 * n * k)
            + 4.0 * (self.nw as f64 + 1.0) * k * (k - 1.0) / 2.0
    }
}

/// What the forward pass keeps.
pub(crate) struct Recorder {
    pub plan: Plan,
    /// `R_j` packed, for `j = 1..=done` (interval `j` ends at grid index `j`).
    pub r: Vec<f64>,
    /// The window's Gram–Schmidt exponents.
    pub acc: Accumulator,
    /// Output rows: times, states, frames (`n K` a row, when vectors are kept).
    pub row_t: Vec<f64>,
    pub row_x: Vec<f64>,
    pub row_q: Vec<f64>,
    /// The frame at the window's start, and the check frame there.
    pub q_start: Vec<f64>,
    pub check_start: Vec<f64>,
    /// Last grid index whose QR finished (`0`: the window's start).
    pub done: usize,
    pub tangents: Tangents,
}

impl Recorder {
    fn new(plan: &Plan, cfg: &ClvConfig, tangents: Tangents) -> Self {
        let (n, k) = (plan.n, plan.k);
        let rows = plan.rows();
        Recorder {
            r: Vec::with_capacity(plan.packed() * (plan.nw + 2 * plan.nb)),
            acc: Accumulator::new(k, plan.nw as u64, cfg.spectrum.batches, 1),
            row_t: Vec::with_capacity(rows),
            row_x: Vec::with_capacity(rows * n),
            row_q: Vec::with_capacity(if plan.vectors { rows * n * k } else { 0 }),
            q_start: Vec::new(),
            check_start: Vec::new(),
            done: 0,
            tangents,
            plan: plan.clone(),
        }
    }

    /// Grid index `j ≥ 1` finished at `t` with state `x`, frame `q` (after its QR), `R`
    /// packed `rp` and its diagonal's logarithms `ln_r`.
    fn finished(&mut self, j: usize, t: f64, x: &[f64], q: &[f64], rp: &[f64], ln_r: &[f64]) {
        self.r.extend_from_slice(rp);
        if j <= self.plan.nw {
            self.acc.add(self.plan.tau, ln_r);
        }
        self.row(j, t, x, q);
        self.done = j;
    }

    /// Keeps the row of grid index `j` if it is one.
    fn row(&mut self, j: usize, t: f64, x: &[f64], q: &[f64]) {
        if self.plan.is_row(j) {
            self.row_t.push(t);
            self.row_x.extend_from_slice(x);
            if self.plan.vectors {
                self.row_q.extend_from_slice(q);
            }
        }
    }
}

/// The forward pass's outcome: what it kept, and the error that stopped it (if any).
pub(crate) type Outcome = (Recorder, Option<NumericalError>);

/// The forward pass of a flow from `(t0, x0)`.
pub(crate) fn flow<S: Flow + ?Sized>(
    sys: &S,
    t0: f64,
    x0: &[f64],
    cfg: &ClvConfig,
    plan: &Plan,
    integrator: &IntegratorConfig,
    obs: &mut dyn Observer,
) -> Result<Outcome, NumericalError> {
    let (n, k) = (plan.n, plan.k);
    let sparse = crate::integrate::sparse_pattern(sys).is_some();
    let mode = tangents(cfg.spectrum.tangents, n, k, sparse);
    macro_rules! fixed {
        ($($dim:literal)*) => {
            match n {
                $($dim if k == n => {
                    let make = || FixedTangent::<S, $dim>::new(sys, mode);
                    return flow_with(sys, make, mode, t0, x0, cfg, plan, integrator, obs);
                })*
                _ => {}
            }
        };
    }
    crate::integrate::with_fixed_dims!(fixed);
    let make = || WithTangent::new(sys, k, mode);
    flow_with(sys, make, mode, t0, x0, cfg, plan, integrator, obs)
}

/// [`flow`] with the window's tangent system chosen.
#[allow(clippy::too_many_arguments)]
fn flow_with<S: Flow + ?Sized, A: Augmented>(
    sys: &S,
    make: impl Fn() -> A,
    mode: Tangents,
    t0: f64,
    x0: &[f64],
    cfg: &ClvConfig,
    plan: &Plan,
    integrator: &IntegratorConfig,
    obs: &mut dyn Observer,
) -> Result<Outcome, NumericalError> {
    let (n, k, tau) = (plan.n, plan.k, plan.tau);
    let escape = cfg.spectrum.escape_radius;
    let start = t0 + plan.start;
    let at = |j: i64| start + j as f64 * tau;
    let total = (plan.nc + plan.nw + 2 * plan.nb) as f64;
    let mut throttle = Throttle::new(total);
    let mut work = 0.0;
    let mut rec = Recorder::new(plan, cfg, mode);
    let mut qr = Householder::new(n, k);
    let (mut rd, mut ln_r, mut rp) = (vec![0.0; k], vec![0.0; k], vec![0.0; plan.packed()]);
    let mut discard = 0.0;
    let mut t = t0;
    let mut x = x0.to_vec();
    let production = plan.initial.build(n, k);
    let check = random_frame(n, k, check_seed(plan.frame));

    // The state alone up to where the check frame starts.
    let t_check = at(-(plan.nc as i64));
    if t_check > t {
        let mut state = StateOnly::new(sys);
        integrator
            .build()
            .advance(&mut state, &mut t, &mut x, t_check, &mut discard, escape)?;
    }
    let mut q_main = production.clone();
    if matches!(integrator, IntegratorConfig::Rk4 { .. }) {
        // Fixed RK4 steps move the state alike whatever frame rides along (the same steps,
        // the same value arithmetic): each frame gets its own run of the window's tangent
        // system, along the same trajectory to the bit.
        let mut yc = [x.as_slice(), check.as_slice()].concat();
        let mut x_from = x.clone();
        let (mut sys_c, mut stepper) = (make(), integrator.build());
        for j in -(plan.nc as i64) + 1..=0 {
            if j == -(plan.nf as i64) + 1 {
                x_from.copy_from_slice(&yc[..n]);
            }
            stepper.advance(&mut sys_c, &mut t, &mut yc, at(j), &mut discard, escape)?;
            let (xs, q) = yc.split_at_mut(n);
            reorthonormalise_frame(&mut qr, t, xs, q, &mut rd, &mut ln_r)?;
            stepper.invalidate();
            work += 1.0;
            throttle.tick(work, obs)?;
        }
        rec.check_start = yc[n..].to_vec();
        let mut ym = [x_from.as_slice(), production.as_slice()].concat();
        let (mut sys_m, mut stepper) = (make(), integrator.build());
        let mut tm = at(-(plan.nf as i64));
        for j in -(plan.nf as i64) + 1..=0 {
            stepper.advance(&mut sys_m, &mut tm, &mut ym, at(j), &mut discard, escape)?;
            let (xs, q) = ym.split_at_mut(n);
            reorthonormalise_frame(&mut qr, tm, xs, q, &mut rd, &mut ln_r)?;
            stepper.invalidate();
        }
        debug_assert_eq!(ym[..n], yc[..n], "the two frames' trajectories part");
        x.copy_from_slice(&ym[..n]);
        q_main.copy_from_slice(&ym[n..]);
    } else {
        // An adaptive or implicit stepper's steps may depend on the frame: both frames in
        // one augmented system (one trajectory), the check frame alone first.
        if plan.nc > plan.nf {
            let mut y = [x.as_slice(), check.as_slice()].concat();
            let mut sys_c = WithTangent::new(sys, k, mode);
            let mut stepper = integrator.build();
            for j in -(plan.nc as i64) + 1..=-(plan.nf as i64) {
                stepper.advance(&mut sys_c, &mut t, &mut y, at(j), &mut discard, escape)?;
                let (xs, q) = y.split_at_mut(n);
                reorthonormalise_frame(&mut qr, t, xs, q, &mut rd, &mut ln_r)?;
                stepper.invalidate();
                work += 1.0;
                throttle.tick(work, obs)?;
            }
            x.copy_from_slice(&y[..n]);
            rec.check_start = y[n..].to_vec();
        } else {
            rec.check_start = check.clone();
        }
        if plan.nf > 0 {
            let mut y = [
                x.as_slice(),
                rec.check_start.as_slice(),
                production.as_slice(),
            ]
            .concat();
            let mut both = WithTangent::new(sys, 2 * k, mode);
            let mut stepper = integrator.build();
            for j in -(plan.nf as i64) + 1..=0 {
                stepper.advance(&mut both, &mut t, &mut y, at(j), &mut discard, escape)?;
                let (xs, frames) = y.split_at_mut(n);
                let (qc, qm) = frames.split_at_mut(n * k);
                reorthonormalise_frame(&mut qr, t, xs, qc, &mut rd, &mut ln_r)?;
                reorthonormalise_frame(&mut qr, t, xs, qm, &mut rd, &mut ln_r)?;
                stepper.invalidate();
                work += 1.0;
                throttle.tick(work, obs)?;
            }
            x.copy_from_slice(&y[..n]);
            rec.check_start = y[n..n + n * k].to_vec();
            q_main.copy_from_slice(&y[n + n * k..]);
        }
    }
    rec.q_start = q_main.clone();
    rec.row(0, t, &x, &q_main);

    // The window and twice the backward span, R stored.
    let mut y = [x.as_slice(), q_main.as_slice()].concat();
    let mut main = make();
    let mut stepper = integrator.build();
    let end = plan.nw + 2 * plan.nb;
    for j in 1..=end {
        let step = stepper
            .advance(
                &mut main,
                &mut t,
                &mut y,
                at(j as i64),
                &mut discard,
                escape,
            )
            .and_then(|_| {
                let (xs, q) = y.split_at_mut(n);
                qr.factor_full(q, &mut rd, &mut rp);
                ln_diagonal(t, xs, &rd, &mut ln_r)
            });
        if let Err(e) = step {
            return Ok((rec, Some(e)));
        }
        stepper.invalidate();
        let (xs, q) = y.split_at(n);
        rec.finished(j, t, xs, q, &rp, &ln_r);
        work += 1.0;
        if let Err(e) = throttle.tick(work, obs) {
            return Ok((rec, Some(e)));
        }
    }
    obs.progress(total, total);
    Ok((rec, None))
}

/// The forward pass of a map from `(n0, x0)`.
pub(crate) fn map<M: Map + ?Sized>(
    sys: &M,
    n0: u64,
    x0: &[f64],
    cfg: &ClvConfig,
    plan: &Plan,
    obs: &mut dyn Observer,
) -> Result<Outcome, NumericalError> {
    let (n, k) = (plan.n, plan.k);
    let escape = cfg.spectrum.escape_radius;
    let per = plan.tau_iterations;
    let start = n0 + plan.start as u64;
    let total = (plan.nc + plan.nw + 2 * plan.nb) as f64;
    let mut throttle = Throttle::new(total);
    let mut work = 0.0;
    let mut rec = Recorder::new(plan, cfg, Tangents::Jacobian);
    let mut qr = Householder::new(n, k);
    let (mut rd, mut ln_r, mut rp) = (vec![0.0; k], vec![0.0; k], vec![0.0; plan.packed()]);
    let mut st = MapState::new(sys, k);
    let mut it = n0;
    // The state alone up to where the check frame starts (frames ride along unused).
    let mut y = [x0, &plan.initial.build(n, k)].concat();
    let check_from = start - plan.nc as u64 * per;
    while it < check_from {
        st.iterate(it, &mut y, false, escape)?;
        it += 1;
    }
    let production = plan.initial.build(n, k);
    let mut yc = [
        &y[..n],
        random_frame(n, k, check_seed(plan.frame)).as_slice(),
    ]
    .concat();
    let mut ym = [&y[..n], production.as_slice()].concat();
    // Maps are exact: the production frame starts on the check frame's iterate and the two
    // stay on the same iterates when iterated apart.
    for j in -(plan.nc as i64) + 1..=0 {
        let main_too = j > -(plan.nf as i64);
        if j == -(plan.nf as i64) + 1 {
            ym[..n].copy_from_slice(&yc[..n]);
        }
        for _ in 0..per {
            if main_too {
                st.iterate(it, &mut ym, false, escape)?;
            }
            st.iterate(it, &mut yc, false, escape)?;
            it += 1;
        }
        let (xs, q) = yc.split_at_mut(n);
        reorthonormalise_frame(&mut qr, it as f64, xs, q, &mut rd, &mut ln_r)?;
        if main_too {
            let (xs, q) = ym.split_at_mut(n);
            reorthonormalise_frame(&mut qr, it as f64, xs, q, &mut rd, &mut ln_r)?;
        }
        work += 1.0;
        throttle.tick(work, obs)?;
    }
    ym[..n].copy_from_slice(&yc[..n]);
    rec.check_start = yc[n..].to_vec();
    rec.q_start = ym[n..].to_vec();
    let (xs, q) = ym.split_at(n);
    rec.row(0, it as f64, xs, q);
    for j in 1..=plan.nw + 2 * plan.nb {
        let mut step = Ok(());
        for _ in 0..per {
            if let Err(e) = st.iterate(it, &mut ym, false, escape) {
                step = Err(e);
                break;
            }
            it += 1;
        }
        let step = step.and_then(|_| {
            let (xs, q) = ym.split_at_mut(n);
            qr.factor_full(q, &mut rd, &mut rp);
            ln_diagonal(it as f64, xs, &rd, &mut ln_r)
        });
        if let Err(e) = step {
            return Ok((rec, Some(e)));
        }
        let (xs, q) = ym.split_at(n);
        rec.finished(j, it as f64, xs, q, &rp, &ln_r);
        work += 1.0;
        if let Err(e) = throttle.tick(work, obs) {
            return Ok((rec, Some(e)));
        }
    }
    obs.progress(total, total);
    Ok((rec, None))
}

/// How the tangents are propagated: [`Tangents::Auto`] takes the Jacobian where the
/// fixed-size path runs (a full frame of at most 12) or where the system declares a sparse
/// pattern and more than one dual pass of vectors is asked (its non-zeros only), and
/// directional derivatives otherwise, since a CLV run needs no trace (a dense `J · Q` is
/// `n³` a stage).
fn tangents(asked: Tangents, n: usize, k: usize, sparse: bool) -> Tangents {
    match asked {
        Tangents::Auto if n > 12 && sparse && k > crate::jacobian::LANES => Tangents::Jacobian,
        Tangents::Auto if n > 12 => Tangents::Directional,
        other => other.resolve(k, n),
    }
}

/// The check frame's seed: another than the production frame's.
fn check_seed(frame: FrameUsed) -> u64 {
    match frame {
        FrameUsed::Random { seed } => seed.wrapping_add(CHECK_SEED),
        _ => CHECK_SEED,
    }
}
