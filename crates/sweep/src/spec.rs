//! The sweep file: a base (preset, scenario file or system), what to compute, fixed
//! overrides, and the axes, each a list of values for one dotted key (explicit, linspace,
//! logspace, or replicate seeds), combined as a full grid with optional zipped axes.

use super::SweepError;
use serde::Deserialize;
use std::path::{Path, PathBuf};
use tetherlyap_model::scenario::overrides::Override;

/// Most points of one sweep: larger grids are refused before they are allocated.
pub const MAX_POINTS: usize = 10_000_000;

/// Most values of one axis.
pub const MAX_VALUES: usize = 1_000_000;

/// What each point computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ComputeKind {
    /// Simulate and analyse a scenario: the airborne window's spectrum and channels.
    Analyze,
    /// The Lyapunov spectrum of a system (built-in or TOML equations).
    Lyap,
    /// The vertical trim of a scenario (`trim.altitude` or `trim.rpm`).
    Trim,
    /// Simulate a scenario: its summary.
    Simulate,
}

/// The `[base]` table as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BaseFile {
    preset: Option<String>,
    scenario: Option<String>,
    system: Option<String>,
    compute: ComputeKind,
    #[serde(default)]
    set: toml::Table,
    delta_gamma: Option<Vec<String>>,
    window: Option<String>,
}

/// A `linspace` or `logspace` range.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
struct Range {
    start: f64,
    stop: f64,
    n: usize,
}

/// One `[[axis]]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct AxisFile {
    key: Option<String>,
    values: Option<Vec<toml::Value>>,
    linspace: Option<Range>,
    logspace: Option<Range>,
    seeds: Option<usize>,
    #[serde(default)]
    zip: bool,
}

/// The sweep file as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepFile {
    base: BaseFile,
    #[serde(default)]
    axis: Vec<AxisFile>,
}

/// What the points start from.
#[derive(Debug, Clone, PartialEq)]
pub enum BaseSource {
    /// A built-in preset by name.
    Preset(String),
    /// A scenario file: its path (resolved against the sweep file's folder) and text.
    Scenario {
        /// Path.
        path: PathBuf,
        /// Text, read once.
        text: String,
    },
    /// A system: a built-in name, or a TOML file's path (resolved) and text.
    System {
        /// Built-in name or path.
        spec: String,
        /// The file's text (`None` for a built-in).
        text: Option<String>,
    },
}

/// One axis: a dotted key and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Dotted key as written (the CSV column's name).
    pub key: String,
    /// Values, in order.
    pub values: Vec<toml::Value>,
    /// Replicate seeds (`seeds = n`): a plot averages over it.
    pub replicates: bool,
    /// Geometrically spaced (`logspace`): a plot draws it on a log axis.
    pub log: bool,
}

/// A sweep, checked: the base, the fixed overrides and the grid.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// What the points start from.
    pub base: BaseSource,
    /// What each point computes.
    pub compute: ComputeKind,
    /// Overrides applied at every point, before the axes'.
    pub fixed: Vec<Override>,
    /// Two phase names whose Δγ `analyze` reports, if given.
    pub delta_gamma: Option<(String, String)>,
    /// The phase whose spectrum `analyze` reports (`None`: the whole airborne flight).
    pub window: Option<String>,
    /// The axes in file order.
    pub axes: Vec<Axis>,
    /// Groups of zipped axes (indices into `axes`), each one dimension of the grid.
    pub dims: Vec<Vec<usize>>,
    /// Hash of the parsed sweep file, its parsed base file and the tool version (16 hex
    /// digits): a comment or a blank line does not change it.
    pub hash: String,
    /// The sweep file's path (or name), for messages.
    pub source_name: String,
}

impl Sweep {
    /// Reads and checks a sweep file; relative paths in it are taken from its folder.
    pub fn read(path: &Path) -> Result<Self, SweepError> {
        let shown = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| SweepError::new(&shown, "file", format!("cannot read: {e}")))?;
        Self::from_toml(&text, &shown, path.parent().unwrap_or(Path::new("")))
    }

    /// Parses and checks sweep text; `source_name` names it in errors, `dir` resolves
    /// relative paths.
    pub fn from_toml(text: &str, source_name: &str, dir: &Path) -> Result<Self, SweepError> {
        Self::from_toml_limited(text, source_name, dir, MAX_POINTS)
    }

    /// [`Sweep::from_toml`] with another bound on the grid's points (an envelope's dense
    /// grid is never enumerated, only indexed).
    pub(crate) fn from_toml_limited(
        text: &str,
        source_name: &str,
        dir: &Path,
        max_points: usize,
    ) -> Result<Self, SweepError> {
        let file: SweepFile = toml::from_str(text)
            .map_err(|e| SweepError::new(source_name, "toml", e.to_string().trim_end()))?;
        let err = |key: &str, m: String| SweepError::new(source_name, key, m);
        let b = file.base;
        let read = |key: &str, p: &str| -> Result<(PathBuf, String), SweepError> {
            let path = dir.join(p);
            let text = std::fs::read_to_string(&path)
                .map_err(|e| err(key, format!("cannot read {}: {e}", path.display())))?;
            Ok((path, text))
        };
        let base = match (&b.preset, &b.scenario, &b.system) {
            (Some(p), None, None) => BaseSource::Preset(p.clone()),
            (None, Some(s), None) => {
                let (path, text) = read("base.scenario", s)?;
                BaseSource::Scenario { path, text }
            }
            (None, None, Some(s)) if s.ends_with(".toml") => {
                let (path, text) = read("base.system", s)?;
                BaseSource::System {
                    spec: path.display().to_string(),
                    text: Some(text),
                }
            }
            (None, None, Some(s)) => BaseSource::System {
                spec: s.clone(),
                text: None,
            },
            _ => {
                return Err(err(
                    "base",
                    "give exactly one of preset, scenario or system".into(),
                ));
            }
        };
        let is_system = matches!(base, BaseSource::System { .. });
        if is_system != (b.compute == ComputeKind::Lyap) {
            return Err(err(
                "base.compute",
                if is_system {
                    "a system is swept with compute = \"lyap\"".into()
                } else {
                    "compute = \"lyap\" needs base.system (a built-in or a TOML file)".into()
                },
            ));
        }
        let delta_gamma = match b.delta_gamma {
            None => None,
            Some(_) if b.compute != ComputeKind::Analyze => {
                return Err(err(
                    "base.delta_gamma",
                    "applies to compute = \"analyze\"".into(),
                ));
            }
            Some(v) if v.len() == 2 => Some((v[0].clone(), v[1].clone())),
            Some(v) => {
                return Err(err(
                    "base.delta_gamma",
                    format!("expected two phase names, got {}", v.len()),
                ));
            }
        };
        if b.window.is_some() && b.compute != ComputeKind::Analyze {
            return Err(err(
                "base.window",
                "applies to compute = \"analyze\"".into(),
            ));
        }
        let mut fixed = Vec::new();
        flatten("", b.set, &mut fixed);
        let mut axes = Vec::new();
        let mut dims: Vec<Vec<usize>> = Vec::new();
        let mut total: usize = 1;
        for (i, a) in file.axis.into_iter().enumerate() {
            let at = format!("axis[{i}]");
            let axis =
                axis(a.key, a.values, a.linspace, a.logspace, a.seeds).map_err(|m| err(&at, m))?;
            if axes.iter().any(|b: &Axis| b.key == axis.key) {
                return Err(err(&at, format!("`{}` is swept twice", axis.key)));
            }
            if a.zip {
                let Some(last) = dims.last_mut() else {
                    return Err(err(&at, "zip = true needs an axis before it".into()));
                };
                let n = axes[last[0]].values.len();
                if axis.values.len() != n {
                    return Err(err(
                        &at,
                        format!(
                            "zipped with `{}`: needs its {n} values, has {}",
                            axes[last[0]].key,
                            axis.values.len()
                        ),
                    ));
                }
                last.push(axes.len());
            } else {
                // Checked as the grid grows, so that no large grid is ever built.
                total = total
                    .checked_mul(axis.values.len())
                    .filter(|t| *t <= max_points)
                    .ok_or_else(|| {
                        err(
                            &at,
                            format!("the grid has more than {max_points} points: split it into several sweeps"),
                        )
                    })?;
                dims.push(vec![axes.len()]);
            }
            axes.push(axis);
        }
        // The hash is of what the files say, not how they say it: each parsed and written
        // back in one canonical form, so that a comment or a blank line changes nothing.
        let mut h = Fnv::new();
        h.write(env!("CARGO_PKG_VERSION").as_bytes());
        h.write(canonical(text).as_bytes());
        match &base {
            BaseSource::Scenario { text, .. }
            | BaseSource::System {
                text: Some(text), ..
            } => h.write(canonical(text).as_bytes()),
            _ => {}
        }
        Ok(Sweep {
            base,
            compute: b.compute,
            fixed,
            delta_gamma,
            window: b.window,
            axes,
            dims,
            hash: format!("{:016x}", h.0),
            source_name: source_name.to_string(),
        })
    }

    /// Number of points of the grid.
    pub fn len(&self) -> usize {
        self.dims
            .iter()
            .map(|d| self.axes[d[0]].values.len())
            .product()
    }

    /// Whether the grid is empty (never: every axis has a value; kept for the idiom).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The value index on each dimension of point `index` (row-major: the last
    /// dimension fastest).
    pub fn coordinates(&self, index: usize) -> Vec<usize> {
        let mut rest = index;
        let mut out = vec![0; self.dims.len()];
        for (k, d) in self.dims.iter().enumerate().rev() {
            let n = self.axes[d[0]].values.len();
            out[k] = rest % n;
            rest /= n;
        }
        out
    }

    /// Every axis' value at point `index`, in axis order.
    pub fn values(&self, index: usize) -> Vec<toml::Value> {
        let c = self.coordinates(index);
        let mut out = vec![toml::Value::Boolean(false); self.axes.len()];
        for (k, d) in self.dims.iter().enumerate() {
            for &a in d {
                out[a] = self.axes[a].values[c[k]].clone();
            }
        }
        out
    }

    /// The overrides of point `index`: the fixed ones, then the axes'.
    pub fn overrides(&self, index: usize) -> Vec<Override> {
        let mut o = self.fixed.clone();
        o.extend(
            self.axes
                .iter()
                .zip(self.values(index))
                .map(|(a, v)| Override::new(a.key.clone(), v)),
        );
        o
    }
}

/// The values of one axis, checked.
fn axis(
    key: Option<String>,
    values: Option<Vec<toml::Value>>,
    linspace: Option<Range>,
    logspace: Option<Range>,
    seeds: Option<usize>,
) -> Result<Axis, String> {
    let given = [
        values.is_some(),
        linspace.is_some(),
        logspace.is_some(),
        seeds.is_some(),
    ];
    if given.iter().filter(|g| **g).count() != 1 {
        return Err("give exactly one of values, linspace, logspace or seeds".into());
    }
    let replicates = seeds.is_some();
    let logspace_given = logspace.is_some();
    let key = match (key, replicates) {
        (Some(k), _) => k,
        (None, true) => "wind.seed".into(),
        (None, false) => {
            return Err(
                "missing `key` (a dotted key of the scenario, as an override takes)".into(),
            );
        }
    };
    let range = |r: Range, log: bool| -> Result<Vec<toml::Value>, String> {
        let name = if log { "logspace" } else { "linspace" };
        if r.n == 0 || !r.start.is_finite() || !r.stop.is_finite() {
            return Err(format!("{name}: needs finite start and stop and n ≥ 1"));
        }
        if r.n > MAX_VALUES {
            return Err(format!(
                "{name}: n = {} is more than {MAX_VALUES} values",
                r.n
            ));
        }
        if log && (r.start <= 0.0 || r.stop <= 0.0) {
            return Err("logspace: start and stop are the values (as numpy's geomspace) and must be positive".into());
        }
        // Both ends are the values written, exactly (exp(ln 1e-7) is 9.999999999999994e-8).
        Ok((0..r.n)
            .map(|i| {
                let f = if r.n == 1 {
                    0.0
                } else {
                    i as f64 / (r.n - 1) as f64
                };
                let v = if i == 0 {
                    r.start
                } else if i + 1 == r.n {
                    r.stop
                } else if log {
                    r.start * (r.stop / r.start).powf(f)
                } else {
                    r.start + f * (r.stop - r.start)
                };
                toml::Value::Float(v)
            })
            .collect())
    };
    let values = match (values, linspace, logspace, seeds) {
        (Some(v), ..) if v.is_empty() => return Err("values: empty list".into()),
        (Some(v), ..) if v.len() > MAX_VALUES => {
            return Err(format!("values: {} is more than {MAX_VALUES}", v.len()));
        }
        (Some(v), ..) => v,
        (_, Some(r), ..) => range(r, false)?,
        (_, _, Some(r), _) => range(r, true)?,
        (.., Some(0)) => return Err("seeds: needs n ≥ 1".into()),
        (.., Some(n)) if n > MAX_VALUES => {
            return Err(format!("seeds: n = {n} is more than {MAX_VALUES}"));
        }
        (.., Some(n)) => (1..=n as i64).map(toml::Value::Integer).collect(),
        _ => unreachable!("exactly one is given"),
    };
    Ok(Axis {
        key,
        values,
        replicates,
        log: logspace_given,
    })
}

/// `set = { … }` as overrides: quoted dotted keys as they are, nested tables key by key.
fn flatten(prefix: &str, table: toml::Table, out: &mut Vec<Override>) {
    for (k, v) in table {
        let key = if prefix.is_empty() {
            k
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            toml::Value::Table(t) => flatten(&key, t, out),
            v => out.push(Override::new(key, v)),
        }
    }
}

/// TOML text in one canonical form (parsed and written back: comments, blank lines, the
/// order of a table's keys and the spelling of a float do not matter); text that does not
/// parse is taken as it is.
fn canonical(text: &str) -> String {
    match toml::from_str::<toml::Table>(text) {
        Ok(t) => toml::to_string(&t).unwrap_or_else(|_| text.to_string()),
        Err(_) => text.to_string(),
    }
}

/// FNV-1a, 64 bit: a stable fingerprint of the inputs (not a security hash).
struct Fnv(u64);

impl Fnv {
    fn new() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.0 = (self.0 ^ u64::from(*b)).wrapping_mul(0x0000_0100_0000_01b3);
        }
        // A separator, so that moving bytes between inputs changes the hash.
        self.0 = (self.0 ^ 0xff).wrapping_mul(0x0000_0100_0000_01b3);
    }
}
