//! # tetherlyap-sweep
//!
//! Parameter sweeps: a grid of points over dotted keys, each point a pure function of
//! (sweep file, index). The local run, a shard, a Slurm array task and a library call all
//! go through [`evaluate`], so that their numbers agree exactly whatever the order, the
//! thread count or the machine.
//!
//! - [`Sweep`] (in `spec`): the sweep file, checked; points are numbered row-major over
//!   the axes in file order (the last axis fastest), zipped axes moving together.
//! - [`Compute`]: what a point computes, as named quantities. [`ScenarioCompute`] runs
//!   `analyze`, `trim` or `simulate` on a scenario, [`LyapCompute`] the Lyapunov spectrum
//!   of a system; [`compute_for`] picks the one a sweep names.
//! - [`Row`]: one point's result, `ok` with its quantities or `failed` with the error.
//! - [`shard_of`]: which of N shards runs a point (index mod N).
//! - [`store`]: the sweep folder — metadata, row files appended whole under a lock,
//!   rows checked on reading — shared by the CLI's local runs, shards and Slurm tasks.
//! - [`envelope`]: the boundary where a quantity crosses a level, found by refining a
//!   coarse grid where its points' classes differ (the dense grid a sweep, its points
//!   sweep points).
//! - [`merge`]: every row file of a folder joined into `results.csv` and `results.json`.
//! - [`slurm`]: a job array whose task K runs shard K/N, and its submission.

#![warn(missing_docs)]
// Numerical kernels index several arrays in step; index loops read like the formulas.
#![allow(clippy::needless_range_loop)]

pub mod envelope;
mod lyap_compute;
pub mod merge;
mod scenario_compute;
pub mod slurm;
mod spec;
pub mod store;

pub use lyap_compute::LyapCompute;
pub use scenario_compute::{PointError, ScenarioCompute};
pub use spec::{Axis, BaseSource, ComputeKind, MAX_POINTS, MAX_VALUES, Sweep};

use std::time::Instant;
use tetherlyap_model::scenario::overrides::Override;

/// A bad sweep file: where, which key, what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{source_name}: {key}: {message}")]
pub struct SweepError {
    /// The sweep file's path.
    pub source_name: String,
    /// The key (`base.compute`, `axis[1]`, `toml` for a syntax error).
    pub key: String,
    /// What is wrong.
    pub message: String,
}

impl SweepError {
    pub(crate) fn new(source_name: &str, key: &str, message: impl Into<String>) -> Self {
        Self {
            source_name: source_name.into(),
            key: key.into(),
            message: message.into(),
        }
    }
}

/// What a sweep point computes: named quantities from the point's overrides.
pub trait Compute: Sync {
    /// Names of the quantities, in order (CSV column names; none ends in `_s`).
    fn columns(&self) -> Vec<String>;
    /// The quantities at one point; an error is the point's failure, as a message.
    fn run(&self, overrides: &[Override]) -> Result<Vec<f64>, String>;
    /// Where a point's integration step will differ from the one asked for, what it will
    /// be and why (a pure function of the overrides, cheap: runs call it before
    /// computing, to warn).
    fn step_note(&self, _overrides: &[Override]) -> Option<String> {
        None
    }
}

/// The step notes of a sweep ([`Compute::step_note`]), each with the points it holds for
/// (at most the first `limit` points are looked at).
pub fn step_notes(sweep: &Sweep, compute: &dyn Compute, limit: usize) -> Vec<(String, Vec<usize>)> {
    let mut notes: Vec<(String, Vec<usize>)> = Vec::new();
    for i in 0..sweep.len().min(limit) {
        if let Some(n) = compute.step_note(&sweep.overrides(i)) {
            match notes.iter_mut().find(|(m, _)| *m == n) {
                Some((_, points)) => points.push(i),
                None => notes.push((n, vec![i])),
            }
        }
    }
    notes
}

/// Whether a point finished.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// Computed.
    Ok,
    /// Failed; the row's error says why.
    Failed,
}

impl Status {
    /// `ok` or `failed`.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Failed => "failed",
        }
    }
}

/// One point's result.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Row {
    /// Point index (row-major over the axes).
    pub index: usize,
    /// The axes' values at the point, in axis order.
    pub values: Vec<toml::Value>,
    /// `ok` or `failed`.
    pub status: Status,
    /// The error of a failed point (empty when ok).
    pub error: String,
    /// The quantities ([`Compute::columns`]); NaN where a point has no value.
    pub quantities: Vec<f64>,
    /// Wall time of the point (s): the only number that differs between runs.
    pub wall_s: f64,
}

/// Point `index` of `sweep`, computed by `compute`: the one function every way of running
/// a sweep calls.
pub fn evaluate(sweep: &Sweep, compute: &dyn Compute, index: usize) -> Row {
    let start = Instant::now();
    // NaN quantities for a failed point (the columns are only counted then).
    let none = || vec![f64::NAN; compute.columns().len()];
    let (status, error, quantities) = if index >= sweep.len() {
        (
            Status::Failed,
            format!("no point {index}: the sweep has {}", sweep.len()),
            none(),
        )
    } else {
        // A panic is a defect, but it fails this point only, not the sweep's other points.
        let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            compute.run(&sweep.overrides(index))
        }));
        match run {
            Ok(Ok(q)) => (Status::Ok, String::new(), q),
            Ok(Err(e)) => (Status::Failed, e, none()),
            Err(p) => {
                let what = p
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| p.downcast_ref::<String>().cloned())
                    .unwrap_or_default();
                (
                    Status::Failed,
                    format!("internal error (a defect: please report it): {what}"),
                    none(),
                )
            }
        }
    };
    Row {
        index,
        values: if index < sweep.len() {
            sweep.values(index)
        } else {
            Vec::new()
        },
        status,
        error,
        quantities,
        wall_s: start.elapsed().as_secs_f64(),
    }
}

/// The computation a sweep names (`base.compute`), checked on its first point.
pub fn compute_for(sweep: &Sweep) -> Result<Box<dyn Compute>, SweepError> {
    Ok(match sweep.base {
        BaseSource::System { .. } => Box::new(LyapCompute::new(sweep)?),
        _ => Box::new(ScenarioCompute::new(sweep)?),
    })
}

/// The shard (of `shards`) that runs point `index`: `index mod shards`, so that every
/// shard gets points from all over the grid (costs vary smoothly along an axis).
pub fn shard_of(index: usize, shards: usize) -> usize {
    index % shards.max(1)
}

#[cfg(test)]
mod tests;
