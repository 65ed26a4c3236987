//! Finite-time spectra of several windows along one trajectory: the state is integrated
//! once, and each window start carries its own tangent frame.
//!
//! The accumulated `Σ ln R_jj` of the discrete QR method does not depend on how often the
//! frame is re-orthonormalised (the diagonal of a product of upper-triangular factors is
//! the product of their diagonals), so every frame is re-orthonormalised at the union of
//! the windows' own QR times, and each window's exponents are those of a run of its own
//! along the same trajectory. Windows whose frames start together from the same initial
//! frame share one.
//!
//! A window's frame may start before the window ([`Window::align_from`]): it is carried and
//! re-orthonormalised from there, and its `ln R_jj` accumulated from the window's start, so
//! that a random frame has turned towards the fastest directions when the window begins.

use super::accumulate::Accumulator;
use super::flow::{Shape, finish};
use super::refine::{Cut, Frames};
use super::{InitialFrame, Observer, Spectrum, SpectrumConfig, Throttle};
use crate::error::NumericalError;
use crate::integrate::{IntegratorConfig, StateOnly, Stepper, WithTangent};
use crate::linalg::Householder;
use crate::system::Flow;

/// A window of a [`flow_windows`] run, `start < end` (time units).
#[derive(Debug, Clone, PartialEq)]
pub struct Window {
    /// Start (time units), at or after the run's start.
    pub start: f64,
    /// End (time units), at least one `tau` after the start.
    pub end: f64,
    /// Where its tangent frame starts (time units, at or after the run's start and at or
    /// before `start`): from there to `start` the frame is only aligned.
    pub align_from: f64,
    /// Its initial frame (`None`: the configuration's `initial_frame`).
    pub frame: Option<InitialFrame>,
}

impl Window {
    /// The window `[start, end]`, its frame the configuration's, started at `start`.
    pub fn new(start: f64, end: f64) -> Self {
        Self {
            start,
            end,
            align_from: start,
            frame: None,
        }
    }

    /// The same window with its frame started (and aligned) from `t` (time units).
    pub fn aligned_from(self, t: f64) -> Self {
        Self {
            align_from: t,
            ..self
        }
    }

    /// The same window from the initial frame `frame`.
    pub fn with_frame(self, frame: InitialFrame) -> Self {
        Self {
            frame: Some(frame),
            ..self
        }
    }
}

/// A [`flow_windows`] run that stopped early, with what it finished.
#[derive(Debug, Clone, PartialEq)]
pub struct WindowsFailure {
    /// Why it stopped.
    pub error: NumericalError,
    /// Time the trajectory reached (time units).
    pub reached: f64,
    /// Per window: `Some((spectrum, complete))` for a window that ended before the failure
    /// (`complete`) or had finished at least one interval (partial, over those); `None`
    /// for one not started or without a finished interval.
    pub spectra: Vec<Option<(Spectrum, bool)>>,
}

/// Two QR times closer than this fraction of the shortest interval are one.
const MERGE: f64 = 1e-6;

/// The windows' QR times, merged and sorted.
struct Schedule {
    /// Event times: every window's start and QR times (time units).
    times: Vec<f64>,
    /// The window whose own time each event is (the first in the list where several
    /// merged, so that the first window steps exactly as a run of its own).
    owner: Vec<usize>,
    /// Each window's first and last event.
    bounds: Vec<(usize, usize)>,
    /// The event at which each window's frame starts (its first event unless aligned).
    align: Vec<usize>,
    /// Each window's own QR interval (time units).
    dtau: Vec<f64>,
}

impl Schedule {
    fn new(windows: &[Window], tau: f64) -> Self {
        let mut times = Vec::new();
        let mut dtau = Vec::new();
        for (w, win) in windows.iter().enumerate() {
            let m = ((win.end - win.start) / tau).round().max(1.0) as u64;
            let d = (win.end - win.start) / m as f64;
            dtau.push(d);
            times.push((win.start, w));
            times.extend((1..=m).map(|i| (win.start + i as f64 * d, w)));
        }
        times.sort_by(|a, b| a.0.total_cmp(&b.0));
        let tol = MERGE * dtau.iter().copied().fold(f64::INFINITY, f64::min);
        // An aligning frame needs a QR time at its start and at least every `tau` up to its
        // window: the other windows' times where they are, equal gaps where they are not
        // (owned by no window, so that no window's own intervals change).
        let mut extra = Vec::new();
        for win in windows.iter().filter(|w| w.align_from < w.start) {
            let mut known: Vec<f64> = times
                .iter()
                .map(|p| p.0)
                .filter(|&t| t > win.align_from + tol && t < win.start - tol)
                .collect();
            known.push(win.start);
            let mut from = win.align_from;
            extra.push(from);
            for to in known {
                let m = ((to - from) / tau * (1.0 - 1e-9)).ceil().max(1.0) as u64;
                if m > 1 {
                    let d = (to - from) / m as f64;
                    extra.extend((1..m).map(|i| from + i as f64 * d));
                }
                from = to;
            }
        }
        times.extend(extra.into_iter().map(|t| (t, usize::MAX)));
        times.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let (mut events, mut owner) = (Vec::<f64>::new(), Vec::<usize>::new());
        let mut cluster_start = f64::NEG_INFINITY;
        for (t, w) in times {
            match (events.last_mut(), owner.last_mut()) {
                (Some(e), Some(o)) if t - cluster_start <= tol => {
                    if w < *o {
                        (*e, *o) = (t, w);
                    }
                }
                _ => {
                    cluster_start = t;
                    events.push(t);
                    owner.push(w);
                }
            }
        }
        let index = |t: f64| {
            let i = events.partition_point(|&e| e < t - tol);
            debug_assert!((events[i] - t).abs() <= tol);
            i
        };
        let bounds = windows
            .iter()
            .map(|w| (index(w.start), index(w.end)))
            .collect();
        let align = windows.iter().map(|w| index(w.align_from)).collect();
        Self {
            times: events,
            owner,
            bounds,
            align,
            dtau,
        }
    }

    /// The length of window `w`'s interval ending at event `j` (its own `dtau` between
    /// two of its own times, so that a window alone accumulates as a run of its own).
    fn interval(&self, w: usize, j: usize) -> f64 {
        if self.owner[j] == w && self.owner[j - 1] == w {
            self.dtau[w]
        } else {
            self.times[j] - self.times[j - 1]
        }
    }
}

/// One frame: the windows whose frames start at its event from the same initial frame
/// share it.
struct Group {
    start: usize,
    end: usize,
    frame: InitialFrame,
    windows: Vec<usize>,
}

/// A window being accumulated.
struct Running {
    acc: Accumulator,
    trace: f64,
    steps: u64,
}

/// The first `k` exponents over each window, along one trajectory from `(t0, x0)`.
///
/// As [`super::flow_spectrum`] with no transient and each window's initial frame (its own,
/// or `cfg.initial_frame`) at its `align_from`, accumulated from its start (`cfg.transient`,
/// `cfg.time` and `cfg.align_during_transient` are not used): each
/// window's frame sees the same state path, so its spectrum is that of a run of its own
/// from the trajectory's state at its start, and windows that tile another window carry
/// its sum of exponents between them (Liouville: both are the mean trace of `J` along the
/// same path). The integrator's steps end at every window's QR times.
pub fn flow_windows<S: Flow + ?Sized>(
    sys: &S,
    t0: f64,
    x0: &[f64],
    windows: &[Window],
    cfg: &SpectrumConfig,
    integrator: &IntegratorConfig,
    obs: &mut dyn Observer,
) -> Result<Vec<Spectrum>, WindowsFailure> {
    if windows.is_empty() {
        return Ok(Vec::new());
    }
    let early = |error| WindowsFailure {
        error,
        reached: t0,
        spectra: vec![None; windows.len()],
    };
    let n = sys.dim();
    let last = windows.iter().map(|w| w.end).fold(t0, f64::max);
    let check = SpectrumConfig {
        transient: 0.0,
        time: last - t0,
        ..cfg.clone()
    };
    let k = check.validate(n, x0).map_err(early)?;
    integrator.validate().map_err(early)?;
    integrator.check_work(last - t0).map_err(early)?;
    for w in windows {
        if !(w.align_from >= t0 && w.align_from <= w.start && w.start.is_finite()) {
            return Err(early(NumericalError::Setting {
                name: "window start",
                expected: "finite, its frame's start at or after the run's start and not after it",
                value: w.start,
            }));
        }
        if !(w.end - w.start >= cfg.tau && w.end.is_finite()) {
            return Err(early(NumericalError::TimeTooShort {
                time: w.end - w.start,
                tau: cfg.tau,
            }));
        }
        if let Some(f) = &w.frame {
            SpectrumConfig {
                initial_frame: f.clone(),
                ..check.clone()
            }
            .validate(n, x0)
            .map_err(early)?;
        }
    }
    let mode = cfg.tangents.resolve(k, n);
    let plan = Schedule::new(windows, cfg.tau);
    let (events, bounds) = (&plan.times, &plan.bounds);
    let mut groups: Vec<Group> = Vec::new();
    for (w, win) in windows.iter().enumerate() {
        let (s, e) = (plan.align[w], bounds[w].1);
        let frame = win.frame.as_ref().unwrap_or(&cfg.initial_frame);
        match groups
            .iter_mut()
            .find(|g| g.start == s && g.frame == *frame)
        {
            Some(g) => {
                g.end = g.end.max(e);
                g.windows.push(w);
            }
            None => groups.push(Group {
                start: s,
                end: e,
                frame: frame.clone(),
                windows: vec![w],
            }),
        }
    }
    groups.sort_by_key(|g| g.start);
    let intervals = |w: usize| (bounds[w].1 - bounds[w].0) as u64;
    let shapes: Vec<Shape> = windows
        .iter()
        .map(|win| Shape {
            n,
            k,
            tangents: mode,
            frame: win
                .frame
                .as_ref()
                .unwrap_or(&cfg.initial_frame)
                .resolve(n, k),
        })
        .collect();

    let mut qr = Householder::new(n, k);
    let (mut r, mut ln_r) = (vec![0.0; k], vec![0.0; k]);
    let mut y = x0.to_vec();
    let mut active: Vec<usize> = Vec::new();
    let mut running: Vec<Option<Running>> = (0..windows.len()).map(|_| None).collect();
    let mut done: Vec<Option<(Spectrum, bool)>> = vec![None; windows.len()];
    let mut stepper = integrator.build();
    let mut cut = Cut::new(integrator);
    let mut ln_sum: Vec<f64> = Vec::new();
    let mut throttle = Throttle::new(last - t0);
    let mut tangent: Option<WithTangent<S>> = None;
    let mut state = StateOnly::new(sys);
    let mut t = t0;
    // The time and state of the last event reached (a stepper that fails midway may leave
    // `t` or `y` past it).
    let (mut t_done, mut x_done) = (t0, x0.to_vec());
    let mut next_group = 0;
    let finish_running = |w: usize, run: Running, t: f64, x: &[f64]| {
        let trace = mode.tracks_trace().then_some(run.trace);
        finish(run.acc, shapes[w], trace, run.steps, 0, t, x)
    };

    for (j, &event) in events.iter().enumerate() {
        if j > 0 {
            let mut trace_here = 0.0;
            let frames = active.len();
            ln_sum.resize(frames * k, 0.0);
            let advanced = match tangent.as_mut() {
                Some(a) => cut.advance(
                    &mut stepper,
                    a,
                    &mut t,
                    &mut y,
                    event,
                    &mut trace_here,
                    cfg.escape_radius,
                    &mut Frames {
                        n,
                        k,
                        frames,
                        qr: &mut qr,
                        r: &mut r,
                        ln_r: &mut ln_r,
                        ln_sum: &mut ln_sum,
                    },
                ),
                None => stepper.advance(
                    &mut state,
                    &mut t,
                    &mut y,
                    event,
                    &mut trace_here,
                    cfg.escape_radius,
                ),
            };
            if advanced.is_ok() {
                t_done = t;
                x_done.copy_from_slice(&y[..n]);
            }
            let outcome = advanced.map(|steps| {
                for &g in &active {
                    for &w in &groups[g].windows {
                        if let Some(run) = running[w].as_mut() {
                            run.steps += steps;
                            run.trace += trace_here;
                        }
                    }
                }
            });
            if outcome.is_ok() {
                let x = &y[..n];
                for (slot, &g) in active.iter().enumerate() {
                    let ln = &ln_sum[slot * k..(slot + 1) * k];
                    for &w in &groups[g].windows {
                        // Not started (still aligning) or finished: nothing to accumulate.
                        let Some(mut run) = running[w].take() else {
                            continue;
                        };
                        run.acc.add(plan.interval(w, j), ln);
                        run.acc.cut_into(cut.last);
                        if bounds[w].1 == j {
                            done[w] = Some((finish_running(w, run, t, x), true));
                        } else {
                            running[w] = Some(run);
                        }
                    }
                }
            }
            if let Err(error) = outcome.and_then(|_| throttle.tick(t - t0, obs)) {
                for (w, run) in running.iter_mut().enumerate() {
                    if let Some(run) = run.take().filter(|r| r.acc.intervals_done() > 0) {
                        done[w] = Some((finish_running(w, run, t_done, &x_done), false));
                    }
                }
                return Err(WindowsFailure {
                    error,
                    reached: t_done,
                    spectra: done,
                });
            }
            stepper.invalidate();
        }
        // Frames end with their last window and begin at their groups' start.
        let before = active.len();
        let mut slot = 0;
        active.retain(|&g| {
            let keep = groups[g].end > j;
            if !keep {
                y.drain(n + slot * n * k..n + (slot + 1) * n * k);
            } else {
                slot += 1;
            }
            keep
        });
        let mut changed = active.len() != before;
        // Groups are sorted by start: those starting here are the next ones.
        while groups.get(next_group).is_some_and(|g| g.start == j) {
            active.push(next_group);
            y.extend_from_slice(&groups[next_group].frame.build(n, k));
            next_group += 1;
            changed = true;
        }
        // Windows start accumulating at their own first event.
        for &g in &active {
            for &w in &groups[g].windows {
                if bounds[w].0 == j {
                    running[w] = Some(Running {
                        acc: Accumulator::new(k, intervals(w), cfg.batches, cfg.history_points),
                        trace: 0.0,
                        steps: 0,
                    });
                }
            }
        }
        if changed {
            tangent = (!active.is_empty()).then(|| WithTangent::new(sys, k * active.len(), mode));
            stepper.invalidate();
        }
    }
    obs.progress(last - t0, last - t0);
    Ok(done
        .into_iter()
        .map(|d| d.expect("every window ends at an event").0)
        .collect())
}
