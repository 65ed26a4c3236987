//! What a search found, as one record: the counts, the ratio to the dense grid, the rounds,
//! the boundary by kind and the operator's table. `results.json` of `tetherlyap envelope`
//! and Python's `envelope` serialise it (the CLI adds the run's file, folder and timing).

use super::{BoundaryKind, Class, Envelope, OperatorRow, Scale, Search};
use crate::store::cell;

/// One axis of the envelope.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct AxisSummary {
    /// The dotted key.
    pub key: String,
    /// Its unit (a scenario key's; empty for a system's parameter).
    pub unit: String,
    /// `linear`, `log` or `categorical`.
    pub scale: Scale,
    /// Points of the dense grid on it.
    pub points: usize,
    /// `[lo, hi]` of a continuous axis.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub range: Option<[f64; 2]>,
    /// The values of a categorical axis, as written.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub values: Option<Vec<String>>,
}

/// Points per class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct ClassCounts {
    /// Stable.
    pub stable: usize,
    /// Unstable.
    pub unstable: usize,
    /// Inconclusive.
    pub inconclusive: usize,
    /// Failed.
    pub failed: usize,
}

/// Boundary points per kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct KindCounts {
    /// Conclusive crossings of the level.
    pub level: usize,
    /// Crossings within the noise.
    pub inconclusive: usize,
    /// Where failures border computed points.
    pub failure: usize,
}

/// The record of a finished search.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Summary {
    /// The results column whose crossing is the boundary.
    pub quantity: String,
    /// The level.
    pub level: f64,
    /// `k` of the inconclusive band.
    pub noise_sigmas: f64,
    /// Points per continuous axis of the dense grid.
    pub resolution: usize,
    /// Coarse cells per continuous axis.
    pub coarse: usize,
    /// The axes.
    pub axes: Vec<AxisSummary>,
    /// Points evaluated.
    pub evaluations: usize,
    /// Points of the dense grid.
    pub dense_points: usize,
    /// `evaluations / dense_points`.
    pub ratio: f64,
    /// Rounds of the search.
    pub rounds: usize,
    /// Points asked for in each round.
    pub points_per_round: Vec<usize>,
    /// Recheck levels of the file.
    pub recheck_levels: usize,
    /// Points whose value comes from recheck level k or a later one, for k = 1, 2, ….
    pub rechecked: Vec<usize>,
    /// Points per class.
    pub classes: ClassCounts,
    /// Boundary points per kind.
    pub boundary_points: KindCounts,
    /// The operator's table.
    pub operator_table: Vec<OperatorRow>,
}

impl Search {
    /// The record of this search of `env`.
    pub fn summary(&self, env: &Envelope) -> Summary {
        let count = |c: Class| self.points.values().filter(|p| p.class == c).count();
        let boundary = self.boundary(env);
        let kinds = |k: BoundaryKind| boundary.iter().filter(|b| b.kind == k).count();
        let axes = env
            .sweep
            .axes
            .iter()
            .zip(&env.scales)
            .map(|(a, &scale)| {
                let ends = (a.values.first().and_then(|v| v.as_float()))
                    .zip(a.values.last().and_then(|v| v.as_float()));
                AxisSummary {
                    key: a.key.clone(),
                    unit: crate::store::unit(&a.key),
                    scale,
                    points: a.values.len(),
                    range: (scale != Scale::Categorical)
                        .then_some(ends)
                        .flatten()
                        .map(|(lo, hi)| [lo, hi]),
                    values: (scale == Scale::Categorical)
                        .then(|| a.values.iter().map(cell).collect()),
                }
            })
            .collect();
        let dense = env.sweep.len();
        Summary {
            quantity: env.quantity.clone(),
            level: env.level,
            noise_sigmas: env.noise_sigmas,
            resolution: env.resolution,
            coarse: env.coarse,
            axes,
            evaluations: self.points.len(),
            dense_points: dense,
            ratio: self.points.len() as f64 / dense as f64,
            rounds: self.rounds.len(),
            points_per_round: self.rounds.clone(),
            recheck_levels: env.rechecks.len(),
            rechecked: (1..=env.rechecks.len())
                .map(|k| self.points.values().filter(|p| p.recheck >= k).count())
                .collect(),
            classes: ClassCounts {
                stable: count(Class::Stable),
                unstable: count(Class::Unstable),
                inconclusive: count(Class::Inconclusive),
                failed: count(Class::Failed),
            },
            boundary_points: KindCounts {
                level: kinds(BoundaryKind::Level),
                inconclusive: kinds(BoundaryKind::Inconclusive),
                failure: kinds(BoundaryKind::Failure),
            },
            operator_table: self.operator_table(env),
        }
    }
}
