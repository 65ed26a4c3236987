//! Covariant Lyapunov vectors of a flight and each channel's share of them: a basis-free
//! companion of the paper's per-channel exponents.
//!
//! The vectors are computed once along the airborne flight ([`tetherlyap_numerics::flow_clv`]):
//! the first `span` seconds after lift-off are the forward span, the last `2 span` before
//! the end the backward span (and the check's doubled one), and the window between them is
//! where the vectors are reported. For each window (the flight, each phase, clipped to
//! that) and each vector `v_i`, the finite-time covariant exponent is its growth rate over
//! the window, and a channel's share is the mean over the window of the squared
//! components of the unit `v_i` on the channel's coordinate and its rate (x with u, y with
//! v, z with w, φ with p, θ with q, ψ with r), the motors, cable nodes and controller
//! states grouped as `motors`, `cable`, `winch` and `controller`: the shares of a vector sum to 1.
//! They do not depend on the states' order, but they do depend on the units (SI: m, rad,
//! m/s, rad/s); `scaled` gives them with each state divided by its standard deviation over
//! the window, and a conclusion that holds in both is one that the units do not make.

use super::{Analysis, AnalysisError};
use crate::quadrotor::CHANNEL_NAMES;
use crate::scenario::Scenario;
use tetherlyap_numerics::clv::{Clv, ClvConfig, ClvFailure};
use tetherlyap_numerics::{NumericalError, Observer, SpectrumConfig, flow_clv};

/// Settings of a flight's CLVs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClvSettings {
    /// Forward span after lift-off, and backward span before the end (s); the window is
    /// what lies between `span` and `2 span` from the ends (default 3 s).
    pub span: f64,
}

impl Default for ClvSettings {
    fn default() -> Self {
        Self { span: 3.0 }
    }
}

/// The CLVs' shares over one window.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ClvWindow {
    /// The window's name (`flight` or a phase's).
    pub name: String,
    /// Start and end used (s), inside the CLV window.
    pub start: f64,
    /// See `start`.
    pub end: f64,
    /// What was clipped, if anything.
    pub note: String,
    /// Finite-time covariant exponents over the window, `v_1 … v_K` (1/s).
    pub exponents: Vec<f64>,
    /// `shares[i][g]`: group `g`'s share of `v_i`, SI units (each row sums to 1).
    pub shares: Vec<Vec<f64>>,
    /// The same with each state scaled by its standard deviation over the window.
    pub scaled: Vec<Vec<f64>>,
    /// The leading Oseledets subspace over the window: the vectors (1-based) whose
    /// covariant exponents are within [`DEGENERATE`] of the largest. With more than one,
    /// the vectors inside it are not unique, but the subspace is.
    pub leading: Vec<usize>,
    /// Each group's share of the leading subspace: the mean over the window of the squared
    /// components of an orthonormal basis of it, over its dimension (SI; sums to 1).
    pub leading_shares: Vec<f64>,
    /// The same with scaled states.
    pub leading_shares_scaled: Vec<f64>,
    /// The group with the largest share of the leading subspace (SI).
    pub leading_channel: String,
    /// The same with scaled states.
    pub leading_channel_scaled: String,
}

/// Covariant exponents closer than this to the largest (1/s), or than 2 % of it, count as
/// the same: degenerate exponents (a symmetric vehicle's x and y) share one subspace.
pub const DEGENERATE: f64 = 1e-3;

/// A flight's CLVs: the run's record and the shares per window.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FlightClv {
    /// The groups, in the shares' column order.
    pub groups: Vec<String>,
    /// The CLV run (exponents over the CLV window, angles, convergence, spans).
    pub clv: Clv,
    /// The whole CLV window.
    pub flight: ClvWindow,
    /// The scenario's phases, clipped to the CLV window (`None`: outside it).
    pub phases: Vec<Option<ClvWindow>>,
}

/// The group of each state, and the group names.
pub fn groups(scenario: &Scenario) -> (Vec<usize>, Vec<String>) {
    let model = &scenario.model;
    let n = tetherlyap_numerics::Flow::dim(model);
    let mut names: Vec<String> = CHANNEL_NAMES.iter().map(|s| s.to_string()).collect();
    let mut of = vec![0; n];
    for (i, g) in of.iter_mut().enumerate().take(12) {
        *g = i % 6;
    }
    let mut add = |name: &str, range: std::ops::Range<usize>, of: &mut Vec<usize>| {
        if !range.is_empty() {
            names.push(name.into());
            for i in range {
                of[i] = names.len() - 1;
            }
        }
    };
    let off = model.tether_offset();
    add("motors", 12..off, &mut of);
    add("cable", off..model.winch_offset(), &mut of);
    add(
        "winch",
        model.winch_offset()..model.controller_offset(),
        &mut of,
    );
    add("controller", model.controller_offset()..n, &mut of);
    (of, names)
}

/// The flight's CLVs from an analysis of `scenario` (its trajectory and windows).
pub fn flight_clv(
    scenario: &Scenario,
    analysis: &Analysis,
    tau: f64,
    settings: &ClvSettings,
    obs: &mut dyn Observer,
) -> Result<FlightClv, AnalysisError> {
    let span = settings.span;
    if !(span >= 0.0 && span.is_finite()) {
        return Err(AnalysisError::Settings(NumericalError::Setting {
            name: "clv span",
            expected: "non-negative and finite (s)",
            value: span,
        }));
    }
    let traj = &analysis.trajectory;
    let start = analysis.flight.start;
    let row = traj
        .t
        .iter()
        .position(|&t| t >= start - 1e-9)
        .filter(|_| analysis.flight.spectrum.is_some())
        .ok_or(AnalysisError::NeverAirborne {
            margin: traj.ground_margin.unwrap_or(f64::NAN),
        })?;
    let t0 = traj.t[row];
    let window = analysis.flight.end - t0 - 3.0 * span;
    if window < tau {
        return Err(AnalysisError::Settings(NumericalError::Setting {
            name: "clv span",
            expected: "short enough that the airborne flight holds 3 spans and one tau (s)",
            value: span,
        }));
    }
    let cfg = ClvConfig {
        spectrum: SpectrumConfig {
            transient: span,
            time: window,
            tau,
            escape_radius: crate::simulate::ESCAPE_RADIUS,
            ..SpectrumConfig::default()
        },
        forward: Some(span),
        backward: Some(span),
        vectors: true,
        ..ClvConfig::default()
    };
    let integ = scenario.sim.integrator.with_dt(scenario.sim.dt);
    let clv = match flow_clv(&scenario.model, t0, &traj.states[row], &cfg, &integ, obs) {
        Ok(c) => c,
        Err(ClvFailure { error, .. }) => {
            return Err(AnalysisError::Lyapunov {
                window: "covariant vectors".into(),
                failure: error.into(),
            });
        }
    };
    let (of, names) = groups(scenario);
    let whole = shares(
        "flight",
        clv.window[0],
        clv.window[1],
        String::new(),
        &clv,
        &of,
        &names,
    )
    .expect("the CLV window has rows");
    let phases = analysis
        .phases
        .iter()
        .map(|p| {
            let (s, e) = (p.start.max(clv.window[0]), p.end.min(clv.window[1]));
            let mut notes = Vec::new();
            if s > p.start + 1e-9 {
                notes.push(format!(
                    "starts at {s:.3} s (the forward span after lift-off)"
                ));
            }
            if e < p.end - 1e-9 {
                notes.push(format!(
                    "ends at {e:.3} s (the backward span before the end)"
                ));
            }
            shares(&p.name, s, e, notes.join("; "), &clv, &of, &names)
        })
        .collect();
    Ok(FlightClv {
        groups: names,
        clv,
        flight: whole,
        phases,
    })
}

/// The shares over `[start, end]` (`None` if it holds fewer than two rows).
fn shares(
    name: &str,
    start: f64,
    end: f64,
    note: String,
    c: &Clv,
    of: &[usize],
    names: &[String],
) -> Option<ClvWindow> {
    let (n, k, g) = (c.n, c.k, names.len());
    let rows: Vec<usize> = (0..c.rows.len())
        .filter(|&r| c.rows.t[r] >= start - 1e-9 && c.rows.t[r] <= end + 1e-9)
        .collect();
    let (&a, &b) = (rows.first()?, rows.last()?);
    if b == a {
        return None;
    }
    let dt = c.rows.t[b] - c.rows.t[a];
    let exponents: Vec<f64> = (0..k)
        .map(|i| (c.rows.log_growth[b * k + i] - c.rows.log_growth[a * k + i]) / dt)
        .collect();
    // Each state's standard deviation over the window (for the scaled shares).
    let mut mean = vec![0.0; n];
    let mut sq = vec![0.0; n];
    for &r in &rows {
        for (j, &x) in c.rows.states[r * n..(r + 1) * n].iter().enumerate() {
            mean[j] += x;
            sq[j] += x * x;
        }
    }
    let m = rows.len() as f64;
    let sd: Vec<f64> = (0..n)
        .map(|j| {
            let s = ((sq[j] / m - (mean[j] / m).powi(2)).max(0.0)).sqrt();
            // A state that does not move keeps its SI unit.
            if s > 1e-12 { s } else { 1.0 }
        })
        .collect();
    let mut si = vec![vec![0.0; g]; k];
    let mut scaled = vec![vec![0.0; g]; k];
    let mut w = vec![0.0; n];
    for &r in &rows {
        for i in 0..k {
            let v = &c.rows.vectors[r * n * k + i * n..r * n * k + (i + 1) * n];
            for (j, &x) in v.iter().enumerate() {
                si[i][of[j]] += x * x / m;
                w[j] = x / sd[j];
            }
            let norm2: f64 = w.iter().map(|x| x * x).sum();
            for (j, &x) in w.iter().enumerate() {
                scaled[i][of[j]] += x * x / norm2 / m;
            }
        }
    }
    let top = exponents.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let tol = DEGENERATE + 0.02 * top.abs();
    let leading: Vec<usize> = (0..k).filter(|&i| exponents[i] >= top - tol).collect();
    let (mut lead, mut lead_scaled) = (vec![0.0; g], vec![0.0; g]);
    let mut basis = vec![0.0; n * leading.len()];
    for &r in &rows {
        for (scale, out) in [(false, &mut lead), (true, &mut lead_scaled)] {
            for (b, &i) in leading.iter().enumerate() {
                let v = &c.rows.vectors[r * n * k + i * n..r * n * k + (i + 1) * n];
                for j in 0..n {
                    basis[b * n + j] = if scale { v[j] / sd[j] } else { v[j] };
                }
            }
            orthonormalise(n, leading.len(), &mut basis);
            for u in basis.chunks(n) {
                for (j, &x) in u.iter().enumerate() {
                    out[of[j]] += x * x / (m * leading.len() as f64);
                }
            }
        }
    }
    let largest = |row: &[f64]| {
        let best = (0..g)
            .max_by(|&x, &y| row[x].total_cmp(&row[y]))
            .unwrap_or(0);
        names[best].clone()
    };
    Some(ClvWindow {
        name: name.into(),
        start: c.rows.t[a],
        end: c.rows.t[b],
        note,
        leading: leading.iter().map(|i| i + 1).collect(),
        leading_channel: largest(&lead),
        leading_channel_scaled: largest(&lead_scaled),
        leading_shares: lead,
        leading_shares_scaled: lead_scaled,
        exponents,
        shares: si,
        scaled,
    })
}

/// Modified Gram–Schmidt on `d` column-major vectors of length `n` (a nearly dependent
/// one is left at zero: it adds nothing to the subspace's shares).
fn orthonormalise(n: usize, d: usize, a: &mut [f64]) {
    for i in 0..d {
        let (done, rest) = a.split_at_mut(i * n);
        let v = &mut rest[..n];
        for u in done.chunks(n) {
            let p: f64 = u.iter().zip(v.iter()).map(|(x, y)| x * y).sum();
            v.iter_mut().zip(u).for_each(|(y, x)| *y -= p * x);
        }
        let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm > 1e-10 {
            v.iter_mut().for_each(|x| *x /= norm);
        } else {
            v.fill(0.0);
        }
    }
}
