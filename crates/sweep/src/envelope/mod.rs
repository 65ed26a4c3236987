//! Stability envelopes: where a quantity (λ1 by default) crosses a level over d axes,
//! found by refining a coarse grid only where the classes of its points differ, down to
//! the dense grid's resolution, instead of computing the dense grid.
//!
//! The dense grid is a [`Sweep`] (each `range` axis a `linspace`/`logspace` of
//! `resolution` values, a `values` axis categorical), so every point is a sweep point —
//! [`crate::evaluate`] of an index, stored in the sweep folder's row file — and the same
//! file gives the same numbers whatever the order, the threads or the machine. The
//! refinement ([`lattice`]) is a pure function of the classes of the points computed, so a
//! run that is stopped and started again asks for the same points and reads those it has.
//!
//! A point's class: `stable` (the quantity is below the level by more than `k` standard
//! errors), `unstable` (above it by more), `inconclusive` (within `k` standard errors),
//! `failed` (the point has no value: a blow-up, a vehicle that does not lift off). A box is
//! split while the points it holds are not all of one class. The boundary is placed on
//! every edge of the dense grid between two computed neighbours of opposite sides.

mod boundary;
pub mod lattice;
mod summary;

pub use boundary::{BoundaryKind, BoundaryPoint, OperatorRow, Segment};
pub use summary::{AxisSummary, ClassCounts, KindCounts, Summary};

use crate::{Row, Status, Sweep, SweepError};
use lattice::Refinement;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

/// Most points of an envelope's dense grid (it is indexed, never enumerated).
pub const MAX_DENSE_POINTS: usize = 1 << 50;

/// Most recheck levels.
pub const MAX_RECHECKS: usize = 4;

/// The class of a computed point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Class {
    /// The quantity below the level by more than `k` standard errors.
    Stable,
    /// Above it by more than `k` standard errors.
    Unstable,
    /// Within `k` standard errors of the level: the side is not known.
    Inconclusive,
    /// No value (the point failed, or its quantity is not a number).
    Failed,
}

impl Class {
    /// `stable`, `unstable`, `inconclusive` or `failed`.
    pub fn as_str(self) -> &'static str {
        match self {
            Class::Stable => "stable",
            Class::Unstable => "unstable",
            Class::Inconclusive => "inconclusive",
            Class::Failed => "failed",
        }
    }
}

/// How an axis is sampled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Scale {
    /// Evenly spaced values between the range's ends.
    Linear,
    /// Geometrically spaced (`scale = "log"`): the crossing interpolated in the logarithm.
    Log,
    /// Listed values (`values = […]`), each a slice of its own, never refined between.
    Categorical,
}

/// The `[envelope]` table.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct SettingsFile {
    #[serde(default = "default_quantity")]
    quantity: String,
    #[serde(default)]
    level: f64,
    #[serde(default = "default_resolution")]
    resolution: usize,
    #[serde(default = "default_coarse")]
    coarse: usize,
    #[serde(default = "default_k")]
    noise_sigmas: f64,
    #[serde(default)]
    recheck: Vec<toml::Table>,
}

fn default_quantity() -> String {
    "lambda1".into()
}
fn default_resolution() -> usize {
    64
}
fn default_coarse() -> usize {
    8
}
fn default_k() -> f64 {
    2.0
}

/// An `[[axis]]` of an envelope file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct AxisFile {
    key: String,
    range: Option<[f64; 2]>,
    scale: Option<String>,
    values: Option<Vec<toml::Value>>,
}

/// An envelope file, checked: its dense grid and the settings of the search.
#[derive(Debug, Clone)]
pub struct Envelope {
    /// The dense grid as a sweep (its points are the envelope's points).
    pub sweep: Sweep,
    /// Each axis' sampling.
    pub scales: Vec<Scale>,
    /// The results column whose crossing of `level` is the boundary.
    pub quantity: String,
    /// The level (the boundary is `quantity = level`; below it is the stable side).
    pub level: f64,
    /// Points per continuous axis of the dense grid.
    pub resolution: usize,
    /// Coarse cells per continuous axis at the start (features narrower than a coarse
    /// cell, such as a small island, can be missed).
    pub coarse: usize,
    /// `k`: a point within `k` standard errors of the level is inconclusive.
    pub noise_sigmas: f64,
    /// The dense grid with each `recheck` table's settings added to `base.set` (longer
    /// windows, in order): an inconclusive point is computed again with the next, up to
    /// the last.
    pub rechecks: Vec<Sweep>,
}

impl Envelope {
    /// Reads and checks an envelope file.
    pub fn read(path: &Path) -> Result<Self, SweepError> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| SweepError::new(&name, "file", format!("cannot read it: {e}")))?;
        let dir = path.parent().unwrap_or(Path::new("."));
        Self::from_toml(&text, &name, dir)
    }

    /// Parses and checks envelope text; `source_name` names it in errors, `dir` resolves
    /// relative paths.
    pub fn from_toml(text: &str, source_name: &str, dir: &Path) -> Result<Self, SweepError> {
        let err = |key: &str, m: String| SweepError::new(source_name, key, m);
        let mut table: toml::Table =
            toml::from_str(text).map_err(|e| err("toml", e.to_string().trim_end().to_string()))?;
        let settings: SettingsFile = match table.remove("envelope") {
            None => toml::from_str("").expect("defaults"),
            Some(v) => v
                .try_into()
                .map_err(|e: toml::de::Error| err("envelope", e.message().to_string()))?,
        };
        if settings.resolution < 2 || settings.resolution > 1 << 20 {
            return Err(err(
                "envelope.resolution",
                format!(
                    "{}: expected 2 to 1048576 points per axis",
                    settings.resolution
                ),
            ));
        }
        if settings.coarse < 1 || settings.coarse >= settings.resolution {
            return Err(err(
                "envelope.coarse",
                format!(
                    "{}: expected 1 to {} cells per axis (fewer than the resolution)",
                    settings.coarse,
                    settings.resolution - 1
                ),
            ));
        }
        if !settings.level.is_finite() {
            return Err(err("envelope.level", "expected a finite number".into()));
        }
        if !(settings.noise_sigmas >= 0.0 && settings.noise_sigmas.is_finite()) {
            return Err(err(
                "envelope.noise_sigmas",
                format!("{}: expected a number ≥ 0", settings.noise_sigmas),
            ));
        }
        let axes = match table.remove("axis") {
            Some(toml::Value::Array(a)) if !a.is_empty() => a,
            _ => {
                return Err(err(
                    "axis",
                    "expected at least one [[axis]] with key and range (or values)".into(),
                ));
            }
        };
        let mut scales = Vec::new();
        let mut sweep_axes = Vec::new();
        for (i, a) in axes.into_iter().enumerate() {
            let at = format!("axis[{i}]");
            let a: AxisFile = a
                .try_into()
                .map_err(|e: toml::de::Error| err(&at, e.message().to_string()))?;
            let mut t = toml::Table::new();
            t.insert("key".into(), a.key.clone().into());
            let scale = match (&a.range, &a.values, a.scale.as_deref()) {
                (Some([lo, hi]), None, s) => {
                    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                        return Err(err(
                            &at,
                            format!("range = [{lo}, {hi}]: expected finite lo < hi"),
                        ));
                    }
                    let log = match s {
                        None | Some("linear") => false,
                        Some("log") if *lo > 0.0 => true,
                        Some("log") => {
                            return Err(err(&at, "scale = \"log\" needs a positive range".into()));
                        }
                        Some(other) => {
                            return Err(err(
                                &at,
                                format!("scale = {other:?}: expected \"linear\" or \"log\""),
                            ));
                        }
                    };
                    let mut r = toml::Table::new();
                    r.insert("start".into(), (*lo).into());
                    r.insert("stop".into(), (*hi).into());
                    r.insert("n".into(), (settings.resolution as i64).into());
                    t.insert(if log { "logspace" } else { "linspace" }.into(), r.into());
                    if log { Scale::Log } else { Scale::Linear }
                }
                (None, Some(v), None) => {
                    t.insert("values".into(), v.clone().into());
                    Scale::Categorical
                }
                (None, Some(_), Some(_)) => {
                    return Err(err(&at, "scale applies to a range, not to values".into()));
                }
                _ => {
                    return Err(err(
                        &at,
                        "give exactly one of range = [lo, hi] or values = […]".into(),
                    ));
                }
            };
            scales.push(scale);
            sweep_axes.push(toml::Value::Table(t));
        }
        table.insert("axis".into(), sweep_axes.into());
        cheap_points(&mut table, &settings.quantity);
        let grid = toml::to_string(&table).expect("a TOML table serialises");
        let sweep = Sweep::from_toml_limited(&grid, source_name, dir, MAX_DENSE_POINTS)?;
        if settings.recheck.len() > MAX_RECHECKS {
            return Err(err(
                "envelope.recheck",
                format!(
                    "{} levels: expected at most {MAX_RECHECKS}",
                    settings.recheck.len()
                ),
            ));
        }
        let mut rechecks = Vec::new();
        for (k, extra) in settings.recheck.iter().enumerate() {
            let at = format!("envelope.recheck[{k}]");
            if extra.is_empty() {
                return Err(err(
                    &at,
                    "expected settings, e.g. { \"lyap.time\" = 2000.0 }".into(),
                ));
            }
            let mut t = table.clone();
            let base = t
                .get_mut("base")
                .and_then(|b| b.as_table_mut())
                .ok_or_else(|| err("base", "missing [base]".into()))?;
            let set = base
                .entry("set")
                .or_insert_with(|| toml::Table::new().into())
                .as_table_mut()
                .ok_or_else(|| err("base.set", "expected a table".into()))?;
            for (key, v) in extra {
                set.insert(key.clone(), v.clone());
            }
            let text = toml::to_string(&t).expect("a TOML table serialises");
            let s = Sweep::from_toml_limited(&text, source_name, dir, MAX_DENSE_POINTS)
                .map_err(|e| err(&at, format!("{}: {}", e.key, e.message)))?;
            rechecks.push(s);
        }
        Ok(Self {
            sweep,
            scales,
            quantity: settings.quantity,
            level: settings.level,
            resolution: settings.resolution,
            coarse: settings.coarse,
            noise_sigmas: settings.noise_sigmas,
            rechecks,
        })
    }

    /// The grid of recheck level `level` (0: the base grid).
    pub fn grid(&self, level: usize) -> &Sweep {
        if level == 0 {
            &self.sweep
        } else {
            &self.rechecks[level - 1]
        }
    }

    /// The columns of the quantity and of its standard error (`<quantity>_stderr`, when
    /// the computation has one) among a computation's `columns`.
    pub fn columns_of(&self, columns: &[String]) -> Result<(usize, Option<usize>), SweepError> {
        let q = columns
            .iter()
            .position(|c| *c == self.quantity)
            .ok_or_else(|| {
                SweepError::new(
                    &self.sweep.source_name,
                    "envelope.quantity",
                    format!(
                        "{:?} is not a column of this computation (known: {})",
                        self.quantity,
                        columns.join(", ")
                    ),
                )
            })?;
        let se = format!("{}_stderr", self.quantity);
        Ok((q, columns.iter().position(|c| *c == se)))
    }

    /// Points per axis of the dense grid.
    pub fn shape(&self) -> Vec<usize> {
        self.sweep.axes.iter().map(|a| a.values.len()).collect()
    }

    /// A new refinement of the dense grid, at its coarse cells.
    pub fn refinement(&self) -> Refinement {
        Refinement::new(
            self.shape(),
            self.scales
                .iter()
                .map(|s| *s != Scale::Categorical)
                .collect(),
            self.coarse,
        )
    }
}

/// Computes only what the quantity needs: for `lambdaK` (or `lambdaK_stderr`) of
/// `analyze`, the K leading exponents (`analyze.exponents = K` in `base.set`) unless the
/// file sets how many. Other quantities (the sum, the channels) and other computations
/// (a system's `lyap`, cheap already; a trim) keep their defaults.
fn cheap_points(table: &mut toml::Table, quantity: &str) {
    let Some(k) = quantity
        .strip_prefix("lambda")
        .map(|r| r.strip_suffix("_stderr").unwrap_or(r))
        .and_then(|r| r.parse::<i64>().ok())
        .filter(|k| *k >= 1)
    else {
        return;
    };
    let Some(base) = table.get_mut("base").and_then(|b| b.as_table_mut()) else {
        return;
    };
    if base.get("compute").and_then(|c| c.as_str()) != Some("analyze") {
        return;
    }
    let key = "analyze.exponents";
    let set = base
        .entry("set")
        .or_insert_with(|| toml::Table::new().into());
    let Some(set) = set.as_table_mut() else {
        return;
    };
    // Written as a dotted string key or as a nested table: either way the file's choice.
    let (head, tail) = key.split_once('.').expect("a dotted key");
    let nested = set
        .get(head)
        .and_then(|t| t.as_table())
        .is_some_and(|t| t.contains_key(tail));
    if !set.contains_key(key) && !nested {
        set.insert(key.into(), toml::Value::Integer(k));
    }
}

/// One evaluated point: its quantity, standard error and class.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Point {
    /// Point index in the dense grid.
    pub index: usize,
    /// The quantity (NaN where the point failed).
    pub value: f64,
    /// Its standard error (0 where the computation gives none; NaN where failed).
    pub stderr: f64,
    /// Its class.
    pub class: Class,
    /// The point's error, when it failed.
    pub error: String,
    /// The round that asked for it (0: the coarse grid).
    pub round: usize,
    /// The recheck level its value comes from (0: the base window).
    pub recheck: usize,
}

/// A batch of points for the evaluator: indices of the dense grid, at one recheck level.
#[derive(Debug, Clone, Copy)]
pub struct Batch<'a> {
    /// The round (0: the coarse grid).
    pub round: usize,
    /// The recheck level (0: the base grid; k: [`Envelope::grid`]`(k)`).
    pub level: usize,
    /// The points, in increasing order.
    pub points: &'a [usize],
}

/// The class of a row's quantity against `level` with `k` standard errors.
pub fn classify(row: &Row, q: usize, se: Option<usize>, level: f64, k: f64) -> (f64, f64, Class) {
    let value = row.quantities.get(q).copied().unwrap_or(f64::NAN);
    let stderr = match se {
        Some(i) => row.quantities.get(i).copied().unwrap_or(f64::NAN),
        None => 0.0,
    };
    if row.status == Status::Failed || !value.is_finite() {
        return (value, stderr, Class::Failed);
    }
    // A standard error that is not a number (too few intervals) leaves the side unknown
    // unless the value is clear of the level by itself.
    let margin = if stderr.is_finite() {
        k * stderr
    } else {
        f64::INFINITY
    };
    let class = if value < level - margin {
        Class::Stable
    } else if value > level + margin {
        Class::Unstable
    } else {
        Class::Inconclusive
    };
    (value, stderr, class)
}

/// An envelope's search, done: the points, the boxes, the rounds.
#[derive(Debug, Clone)]
pub struct Search {
    /// Every point evaluated, by index.
    pub points: BTreeMap<usize, Point>,
    /// The refinement at its end (the boxes, the classes).
    pub refinement: Refinement,
    /// Points asked for in each round.
    pub rounds: Vec<usize>,
}

/// Runs the search: asks `evaluate` for the rows of each round's points (indices in
/// increasing order, at recheck level 0; then the inconclusive ones again at each recheck
/// level in turn; it may compute them, read them from a store, or both) and refines until
/// no box can be split. An error of `evaluate` ends the search with it (what was evaluated
/// before is the evaluator's to keep). A point the evaluator leaves out counts as failed.
pub fn search<E>(
    env: &Envelope,
    columns: &[String],
    mut evaluate: impl FnMut(Batch<'_>) -> Result<Vec<Row>, E>,
) -> Result<Search, E>
where
    E: From<SweepError>,
{
    let (q, se) = env.columns_of(columns)?;
    let mut r = env.refinement();
    let mut points = BTreeMap::new();
    let mut rounds = Vec::new();
    loop {
        let wanted = r.wanted();
        if wanted.is_empty() {
            if r.split() {
                continue;
            }
            break;
        }
        let round = rounds.len();
        rounds.push(wanted.len());
        let mut batch = wanted;
        for level in 0..=env.rechecks.len() {
            let rows = evaluate(Batch {
                round,
                level,
                points: &batch,
            })?;
            let mut by_index: BTreeMap<usize, Row> =
                rows.into_iter().map(|r| (r.index, r)).collect();
            for &i in &batch {
                let p = match by_index.remove(&i) {
                    Some(row) => {
                        let (value, stderr, class) =
                            classify(&row, q, se, env.level, env.noise_sigmas);
                        Point {
                            index: i,
                            value,
                            stderr,
                            class,
                            error: row.error,
                            round,
                            recheck: level,
                        }
                    }
                    None => Point {
                        index: i,
                        value: f64::NAN,
                        stderr: f64::NAN,
                        class: Class::Failed,
                        error: "not evaluated".into(),
                        round,
                        recheck: level,
                    },
                };
                r.known.insert(i, p.class);
                points.insert(i, p);
            }
            batch.retain(|i| points[i].class == Class::Inconclusive);
            if batch.is_empty() {
                break;
            }
        }
    }
    Ok(Search {
        points,
        refinement: r,
        rounds,
    })
}

#[cfg(test)]
mod tests;
