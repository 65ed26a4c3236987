//! What a search found, read off its points: the boundary points (the level's crossings
//! on the dense grid's edges), the boundary's segments in a 2-D slice (for figures), and
//! the operator's table (for each value of the first axis, the ranges of the second on the
//! stable side).

use super::lattice::breakpoints;
use super::{Class, Envelope, Point, Scale, Search};

/// What a boundary point separates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum BoundaryKind {
    /// A stable point and an unstable one: the quantity crosses the level between them.
    Level,
    /// The quantity crosses the level, but within the noise at one end or both.
    Inconclusive,
    /// A point with a value and one without (failed): where failures border the rest.
    Failure,
}

impl BoundaryKind {
    /// `level`, `inconclusive` or `failure`.
    pub fn as_str(self) -> &'static str {
        match self {
            BoundaryKind::Level => "level",
            BoundaryKind::Inconclusive => "inconclusive",
            BoundaryKind::Failure => "failure",
        }
    }
}

/// A boundary point on an edge of the dense grid.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BoundaryPoint {
    /// The point's value on each axis: the crossing on the edge's axis (linear
    /// interpolation of the quantity, in the logarithm on a log axis; the midpoint for a
    /// failure), the edge's values on the others.
    pub values: Vec<toml::Value>,
    /// The axis the edge runs along.
    pub axis: usize,
    /// The edge's length on that axis (the axis' unit): the cell size there.
    pub cell: f64,
    /// What it separates.
    pub kind: BoundaryKind,
    /// The two points of the edge (indices).
    pub between: [usize; 2],
}

/// The value of lattice coordinate `c` on axis `k`, as a number (NaN for a non-number).
fn number(env: &Envelope, k: usize, c: usize) -> f64 {
    match &env.sweep.axes[k].values[c] {
        toml::Value::Float(x) => *x,
        toml::Value::Integer(i) => *i as f64,
        _ => f64::NAN,
    }
}

/// Where on the edge from `a` to `b` (0 to 1) the boundary lies, and its kind; `None`
/// where the edge holds none.
fn crossing(a: &Point, b: &Point, level: f64) -> Option<(f64, BoundaryKind)> {
    use Class::*;
    let t = || {
        let t = (level - a.value) / (b.value - a.value);
        if t.is_finite() {
            t.clamp(0.0, 1.0)
        } else {
            0.5
        }
    };
    match (a.class, b.class) {
        (Failed, Failed) => None,
        (Failed, _) | (_, Failed) => Some((0.5, BoundaryKind::Failure)),
        (Stable, Unstable) | (Unstable, Stable) => Some((t(), BoundaryKind::Level)),
        (x, y) if x == y => None,
        // One end inconclusive: a crossing where the values are on opposite sides.
        _ if (a.value - level) * (b.value - level) <= 0.0 => {
            Some((t(), BoundaryKind::Inconclusive))
        }
        _ => None,
    }
}

/// The value a fraction `t` of the way from coordinate `c` to `c + 1` on axis `k`.
fn between(env: &Envelope, k: usize, c: usize, t: f64) -> f64 {
    let (a, b) = (number(env, k, c), number(env, k, c + 1));
    if env.scales[k] == Scale::Log {
        (a.ln() + t * (b.ln() - a.ln())).exp()
    } else {
        a + t * (b - a)
    }
}

impl Search {
    /// Every boundary point: each edge of the dense grid between two computed neighbours
    /// along a continuous axis that holds a crossing or a failure's border, in index order.
    pub fn boundary(&self, env: &Envelope) -> Vec<BoundaryPoint> {
        let r = &self.refinement;
        let mut out = Vec::new();
        for (&i, a) in &self.points {
            let c = r.coords(i);
            for k in 0..c.len() {
                if !r.continuous[k] || c[k] + 1 >= r.n[k] {
                    continue;
                }
                let mut up = c.clone();
                up[k] += 1;
                let j = r.index(&up);
                let Some(b) = self.points.get(&j) else {
                    continue;
                };
                let Some((t, kind)) = crossing(a, b, env.level) else {
                    continue;
                };
                let mut values: Vec<toml::Value> = c
                    .iter()
                    .enumerate()
                    .map(|(m, &cm)| env.sweep.axes[m].values[cm].clone())
                    .collect();
                values[k] = toml::Value::Float(between(env, k, c[k], t));
                out.push(BoundaryPoint {
                    values,
                    axis: k,
                    cell: (number(env, k, c[k] + 1) - number(env, k, c[k])).abs(),
                    kind,
                    between: [i, j],
                });
            }
        }
        out
    }

    /// The boundary in the slice of axes `(x, y)` (both continuous) through lattice
    /// coordinates `at` (the other axes'; `at[x]`, `at[y]` are ignored): one segment per
    /// crossing pair of each one-step cell whose four corners are computed.
    pub fn segments(&self, env: &Envelope, x: usize, y: usize, at: &[usize]) -> Vec<Segment> {
        let r = &self.refinement;
        let mut out = Vec::new();
        if !(r.continuous[x] && r.continuous[y]) {
            return out;
        }
        for i in 0..r.n[x].saturating_sub(1) {
            for j in 0..r.n[y].saturating_sub(1) {
                let corner = |di: usize, dj: usize| {
                    let mut c = at.to_vec();
                    c[x] = i + di;
                    c[y] = j + dj;
                    self.points.get(&r.index(&c))
                };
                // Around the cell: (0,0) → (1,0) → (1,1) → (0,1) → back.
                let ring = [(0, 0), (1, 0), (1, 1), (0, 1)];
                let Some(p): Option<Vec<&Point>> =
                    ring.iter().map(|&(a, b)| corner(a, b)).collect()
                else {
                    continue;
                };
                let mut cuts = Vec::new();
                for e in 0..4 {
                    let (a, b) = (p[e], p[(e + 1) % 4]);
                    if let Some((t, kind)) = crossing(a, b, env.level) {
                        if kind == BoundaryKind::Failure {
                            continue;
                        }
                        let (ca, cb) = (ring[e], ring[(e + 1) % 4]);
                        // The crossing in lattice units, then in axis values.
                        let along = |u: usize, v: usize, base: usize, axis: usize| {
                            if u == v {
                                number(env, axis, base + u)
                            } else {
                                let tt = if u < v { t } else { 1.0 - t };
                                between(env, axis, base, tt)
                            }
                        };
                        cuts.push((along(ca.0, cb.0, i, x), along(ca.1, cb.1, j, y), kind));
                    }
                }
                for pair in cuts.chunks(2) {
                    if let [a, b] = pair {
                        let kind = if a.2 == BoundaryKind::Level && b.2 == BoundaryKind::Level {
                            BoundaryKind::Level
                        } else {
                            BoundaryKind::Inconclusive
                        };
                        out.push(Segment {
                            a: (a.0, a.1),
                            b: (b.0, b.1),
                            kind,
                        });
                    }
                }
            }
        }
        out
    }

    /// The ranges of axis `line` on the stable side along the grid line through `at`
    /// (lattice coordinates of the other axes): each from one end of a run of stable
    /// points to the other, ends placed at the crossing with the neighbouring point (the
    /// axis' end where the run reaches it).
    pub fn stable_ranges(&self, env: &Envelope, line: usize, at: &[usize]) -> Vec<(f64, f64)> {
        let r = &self.refinement;
        let mut c = at.to_vec();
        let known: Vec<(usize, &Point)> = (0..r.n[line])
            .filter_map(|m| {
                c[line] = m;
                self.points.get(&r.index(&c)).map(|p| (m, p))
            })
            .collect();
        let edge = |(ma, a): (usize, &Point), (mb, b): (usize, &Point)| -> f64 {
            if mb == ma + 1 {
                let t = crossing(a, b, env.level).map_or(0.5, |(t, _)| t);
                between(env, line, ma, t)
            } else {
                // Not neighbours (the refinement did not reach here): the stable end.
                number(env, line, if a.class == Class::Stable { ma } else { mb })
            }
        };
        let mut out = Vec::new();
        let mut start: Option<f64> = None;
        for (n, &(m, p)) in known.iter().enumerate() {
            let stable = p.class == Class::Stable;
            match (stable, start) {
                (true, None) => {
                    start = Some(if n == 0 {
                        number(env, line, m)
                    } else {
                        edge(known[n - 1], (m, p))
                    });
                }
                (false, Some(s)) => {
                    out.push((s, edge(known[n - 1], (m, p))));
                    start = None;
                }
                _ => {}
            }
        }
        if let (Some(s), Some(&(m, _))) = (start, known.last()) {
            out.push((s, number(env, line, m)));
        }
        out
    }

    /// The operator's table: for each coarse value of the first axis (each value of a
    /// categorical one), the stable ranges of the second, with the other axes at their
    /// first values. One row of the first axis' own ranges for a one-axis envelope; none
    /// when the second axis is categorical.
    pub fn operator_table(&self, env: &Envelope) -> Vec<OperatorRow> {
        let r = &self.refinement;
        let d = r.n.len();
        if d == 1 {
            return vec![self.operator_row(env, None, 0, &[0])];
        }
        if !r.continuous[1] {
            return Vec::new();
        }
        let firsts = if r.continuous[0] {
            breakpoints(r.n[0], r.stride[0])
        } else {
            (0..r.n[0]).collect()
        };
        firsts
            .into_iter()
            .map(|c0| {
                let mut at = vec![0; d];
                at[0] = c0;
                self.operator_row(env, Some(env.sweep.axes[0].values[c0].clone()), 1, &at)
            })
            .collect()
    }
}

impl Search {
    fn operator_row(
        &self,
        env: &Envelope,
        first: Option<toml::Value>,
        line: usize,
        at: &[usize],
    ) -> OperatorRow {
        let r = &self.refinement;
        let mut c = at.to_vec();
        let mut count = |class: Class| {
            (0..r.n[line])
                .filter(|&m| {
                    c[line] = m;
                    self.points
                        .get(&r.index(&c))
                        .is_some_and(|p| p.class == class)
                })
                .count()
        };
        OperatorRow {
            first,
            stable: self.stable_ranges(env, line, at),
            inconclusive: count(Class::Inconclusive),
            failed: count(Class::Failed),
        }
    }
}

/// A piece of the boundary in a 2-D slice, in axis values.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Segment {
    /// One end `(x, y)`.
    pub a: (f64, f64),
    /// The other end.
    pub b: (f64, f64),
    /// `level` where both ends are conclusive crossings, else `inconclusive`.
    pub kind: BoundaryKind,
}

/// A row of the operator's table.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OperatorRow {
    /// The first axis' value (`None` for a one-axis envelope).
    pub first: Option<toml::Value>,
    /// The ranges of the second axis (the first, for one axis) on the stable side.
    pub stable: Vec<(f64, f64)>,
    /// Inconclusive points computed on the line (their side is not known).
    pub inconclusive: usize,
    /// Failed points computed on the line.
    pub failed: usize,
}
