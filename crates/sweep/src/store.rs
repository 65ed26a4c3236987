//! A sweep's folder: `sweep.json` (what the sweep is: its hash, axes and columns), rows
//! appended as points finish (`rows.csv` for a local run, `shards/K.csv` for shard K), and
//! the merged `results.csv`/`results.json`. One CSV line per point, appended whole in one
//! write and flushed, carrying the point's index and the sweep's hash; a line cut short by
//! a kill is dropped on the next run. Each row file has one writer at a time: a run holds
//! an exclusive lock on it (`.rows.csv.lock` beside it, with who holds it), and a second
//! run for the same file refuses, naming the holder. Rows are checked on reading (index,
//! hash, the axes' values at that index, status, numbers); a row that does not fit is
//! reported and its point computed again, never used.

use crate::{Row, Sweep};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Why a sweep folder cannot be read or written; every case names the file.
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    /// A file operation failed.
    #[error("cannot {action} {}: {source}", path.display())]
    Io {
        /// What was being done (`read`, `write`, `create`, …).
        action: &'static str,
        /// The file or folder.
        path: PathBuf,
        /// The system's error.
        source: std::io::Error,
    },
    /// `sweep.json` is missing: the folder holds no sweep.
    #[error("cannot read {}: not a sweep folder ({source})", path.display())]
    NotASweepFolder {
        /// The metadata file looked for.
        path: PathBuf,
        /// The system's error.
        source: std::io::Error,
    },
    /// `sweep.json` is not a sweep's metadata.
    #[error("{}: not a sweep's metadata ({message})", path.display())]
    NotMetadata {
        /// The metadata file.
        path: PathBuf,
        /// The parser's reason.
        message: String,
    },
    /// The folder holds results of another sweep (refused unless restarting).
    #[error("{} holds results of another sweep (hash {old}, now {new}): the sweep file, its base or the tool changed; rerun with {restart} to discard them, or use another output folder", dir.display())]
    OtherSweep {
        /// The folder.
        dir: PathBuf,
        /// The hash of the results there.
        old: String,
        /// This sweep's hash.
        new: String,
        /// The setting that discards them (`restart`; the CLI shows `--restart`).
        restart: String,
    },
    /// Another run holds the row file's lock.
    #[error("{} is being written by another run ({holder}): wait for it to finish or stop it; the rows it writes are kept (the lock is {})", rows.display(), lock.display())]
    Locked {
        /// The row file.
        rows: PathBuf,
        /// Who holds it, for people.
        holder: String,
        /// The lock file.
        lock: PathBuf,
    },
    /// A row file whose header is another sweep's.
    #[error("{}: its columns are not this sweep's (expected {expected})", file.display())]
    ForeignColumns {
        /// The row file.
        file: PathBuf,
        /// The header expected.
        expected: String,
    },
    /// The CSV writer or reader failed.
    #[error("{}: {message}", file.display())]
    Csv {
        /// The file.
        file: PathBuf,
        /// The CSV library's reason.
        message: String,
    },
}

/// `Result` with a [`StoreError`].
pub type Result<T> = std::result::Result<T, StoreError>;

/// A file operation's error, naming the file.
fn io(action: &'static str, path: &Path) -> impl FnOnce(std::io::Error) -> StoreError {
    let path = path.to_path_buf();
    move |source| StoreError::Io {
        action,
        path,
        source,
    }
}

/// A CSV error, naming the file.
fn csv_error(file: &Path) -> impl FnOnce(csv::Error) -> StoreError {
    let file = file.to_path_buf();
    move |e| StoreError::Csv {
        file,
        message: e.to_string(),
    }
}

/// The bytes a CSV writer over memory holds.
fn buffer(w: csv::Writer<Vec<u8>>, file: &Path) -> Result<Vec<u8>> {
    w.into_inner().map_err(|e| StoreError::Csv {
        file: file.to_path_buf(),
        message: e.to_string(),
    })
}

/// What a sweep folder holds results of (`DIR/sweep.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Meta {
    /// The sweep's hash.
    pub hash: String,
    /// Number of points.
    pub points: usize,
    /// Axis keys, in order.
    pub axes: Vec<String>,
    /// Each axis' values as written in the CSV.
    pub axis_values: Vec<Vec<String>>,
    /// Groups of zipped axes (indices), the grid's dimensions.
    pub dims: Vec<Vec<usize>>,
    /// Which axes are replicate seeds.
    pub replicates: Vec<bool>,
    /// Which axes are geometrically spaced (`logspace`): drawn on a log axis.
    #[serde(default)]
    pub log: Vec<bool>,
    /// Each axis' unit, when the key is a scenario key with one (else empty).
    #[serde(default)]
    pub units: Vec<String>,
    /// Quantity columns.
    pub columns: Vec<String>,
    /// What each point computes.
    pub compute: String,
    /// The sweep file it came from.
    pub sweep_file: String,
    /// The phase whose spectrum `analyze` reports (`None`: the airborne flight).
    #[serde(default)]
    pub window: Option<String>,
}

impl Meta {
    /// Each axis' value at point `index` as written in the CSV (row-major over the grid's
    /// dimensions, the last fastest; zipped axes move together).
    pub fn values(&self, index: usize) -> Vec<&str> {
        let mut rest = index;
        let mut at = vec![0; self.axes.len()];
        for d in self.dims.iter().rev() {
            let n = self.axis_values[d[0]].len().max(1);
            for &a in d {
                at[a] = rest % n;
            }
            rest /= n;
        }
        at.iter()
            .enumerate()
            .map(|(a, &i)| self.axis_values[a].get(i).map_or("", String::as_str))
            .collect()
    }

    /// The metadata of `sweep` computed into `columns`.
    pub fn new(sweep: &Sweep, columns: Vec<String>, sweep_file: &Path) -> Self {
        Meta {
            hash: sweep.hash.clone(),
            points: sweep.len(),
            axes: sweep.axes.iter().map(|a| a.key.clone()).collect(),
            axis_values: sweep
                .axes
                .iter()
                .map(|a| a.values.iter().map(cell).collect())
                .collect(),
            dims: sweep.dims.clone(),
            replicates: sweep.axes.iter().map(|a| a.replicates).collect(),
            log: sweep.axes.iter().map(|a| a.log).collect(),
            units: sweep.axes.iter().map(|a| unit(&a.key)).collect(),
            columns,
            compute: format!("{:?}", sweep.compute).to_lowercase(),
            sweep_file: sweep_file.display().to_string(),
            window: sweep.window.clone(),
        }
    }

    /// Axis `a`'s key with its unit, for a figure's axis (`tether.tension (N)`).
    pub fn axis_label(&self, a: usize) -> String {
        match self.units.get(a).filter(|u| !u.is_empty()) {
            Some(u) => format!("{} ({u})", self.axes[a]),
            None => self.axes[a].clone(),
        }
    }

    /// The CSV header: index, the axes, status, error, the quantities, wall_s, hash.
    pub fn header(&self) -> Vec<String> {
        let mut h = vec!["index".to_string()];
        h.extend(self.axes.iter().cloned());
        h.extend(["status".into(), "error".into()]);
        h.extend(self.columns.iter().cloned());
        h.extend(["wall_s".into(), "hash".into()]);
        h
    }
}

/// The unit of a scenario key (`wind.steady[0]` as `wind.steady`), empty if none.
pub fn unit(key: &str) -> String {
    let bare = key.split('[').next().unwrap_or(key);
    tetherlyap_model::scenario::commented::KEYS
        .iter()
        .find(|(k, ..)| *k == bare)
        .map(|(_, u, _)| *u)
        .filter(|u| !u.is_empty() && *u != "–")
        .unwrap_or("")
        .to_string()
}

/// An axis value as a CSV cell: numbers in their shortest exact form, strings bare.
pub fn cell(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(f) => shortest(*f),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// A number in the shortest form that reads back to the same `f64`, with an exponent
/// where that is shorter (`1e-300`, `1.5e20`, `0.25`, `3`).
pub fn shortest(v: f64) -> String {
    let debug = format!("{v:?}");
    // Debug writes `3.0` for 3: the integral form without the fraction.
    match debug.strip_suffix(".0") {
        Some(whole) => whole.to_string(),
        None => debug,
    }
}

/// A quantity as a CSV cell (NaN empty), exact on reading back.
fn number(v: f64) -> String {
    if v.is_nan() {
        String::new()
    } else {
        shortest(v)
    }
}

/// The CSV line of a row (one line: the error's line breaks become spaces).
pub fn line(meta: &Meta, row: &Row) -> Result<Vec<u8>> {
    let mut rec = vec![row.index.to_string()];
    rec.extend(row.values.iter().map(cell));
    rec.push(row.status.as_str().into());
    rec.push(row.error.replace(['\n', '\r'], " "));
    rec.extend(row.quantities.iter().map(|q| number(*q)));
    rec.push(format!("{:.6}", row.wall_s));
    rec.push(meta.hash.clone());
    let mut w = csv::Writer::from_writer(Vec::new());
    let here = Path::new("a row");
    w.write_record(&rec).map_err(csv_error(here))?;
    buffer(w, here)
}

/// Writes `meta` into `dir/sweep.json`, or checks that the one there is the same sweep
/// (refused otherwise, unless `restart`, which clears the folder's rows: refused while
/// another run writes any of them). `held` is the row file whose lock the caller holds.
pub fn prepare(dir: &Path, meta: &Meta, restart: bool, held: Option<&Path>) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(io("create", dir))?;
    let path = dir.join("sweep.json");
    if let Ok(text) = std::fs::read_to_string(&path) {
        let old: Meta = serde_json::from_str(&text).map_err(|e| StoreError::NotMetadata {
            path: path.clone(),
            message: e.to_string(),
        })?;
        if old.hash != meta.hash {
            if !restart {
                return Err(StoreError::OtherSweep {
                    dir: dir.to_path_buf(),
                    old: old.hash,
                    new: meta.hash.clone(),
                    restart: "restart".into(),
                });
            }
            remove_rows(dir, held)?;
        }
    }
    // Written whole, then renamed: shards starting together never see half a file.
    let tmp = dir.join(format!(".sweep.json.{}", std::process::id()));
    let text = serde_json::to_string_pretty(meta).expect("sweep metadata serialises");
    std::fs::write(&tmp, text).map_err(io("write", &tmp))?;
    std::fs::rename(&tmp, &path).map_err(io("write", &path))?;
    Ok(())
}

/// Removes every row file of `dir`, each under its lock (refused while another run
/// writes one); the caller holds the lock of `held` already.
pub fn remove_rows(dir: &Path, held: Option<&Path>) -> Result<()> {
    for f in row_files(dir) {
        let _lock = if held == Some(f.as_path()) {
            None
        } else {
            Some(Lock::take(&f)?)
        };
        std::fs::remove_file(&f).map_err(io("remove", &f))?;
    }
    Ok(())
}

/// The exclusive lock of one row file, held while a run appends to it (released when
/// dropped, or by the system when the process dies: a killed run leaves no stale lock).
pub struct Lock {
    _file: File,
}

impl Lock {
    /// The lock file of the row file `rows`: `.NAME.lock` beside it.
    fn path(rows: &Path) -> PathBuf {
        let name = rows
            .file_name()
            .map_or("rows.csv".into(), |n| n.to_string_lossy().into_owned());
        rows.with_file_name(format!(".{name}.lock"))
    }

    /// Takes the lock of `rows`, or fails naming the run that holds it.
    pub fn take(rows: &Path) -> Result<Self> {
        let path = Self::path(rows);
        if let Some(d) = path.parent() {
            std::fs::create_dir_all(d).map_err(io("create", d))?;
        }
        let mut file = OpenOptions::new()
            .create(true)
            .read(true)
            .write(true)
            .truncate(false)
            .open(&path)
            .map_err(io("open the lock file", &path))?;
        match file.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                let holder = std::fs::read_to_string(&path).unwrap_or_default();
                return Err(StoreError::Locked {
                    rows: rows.to_path_buf(),
                    holder: describe(&holder),
                    lock: path,
                });
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(io("lock", &path)(e)),
        }
        let started = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_secs());
        let me = serde_json::json!({
            "pid": std::process::id(),
            "host": hostname(),
            "started_unix_s": started,
            "slurm_job": std::env::var("SLURM_JOB_ID").ok(),
            "slurm_array_job": std::env::var("SLURM_ARRAY_JOB_ID").ok(),
            "slurm_array_task": std::env::var("SLURM_ARRAY_TASK_ID").ok(),
        });
        file.set_len(0)
            .and_then(|()| file.write_all(me.to_string().as_bytes()))
            .and_then(|()| file.flush())
            .map_err(io("write the lock file", &path))?;
        Ok(Self { _file: file })
    }
}

/// Who holds a lock, for people: `pid 1234 on host n01 for 12 s, Slurm job 77_0`.
fn describe(holder: &str) -> String {
    let Ok(v) = serde_json::from_str::<serde_json::Value>(holder) else {
        return "a run that has not said who it is yet".into();
    };
    let mut out = format!(
        "pid {} on host {}",
        v["pid"],
        v["host"].as_str().unwrap_or("?")
    );
    if let Some(t) = v["started_unix_s"].as_u64() {
        let now = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(t, |d| d.as_secs());
        out.push_str(&format!(" for {} s", now.saturating_sub(t)));
    }
    match (v["slurm_array_job"].as_str(), v["slurm_job"].as_str()) {
        (Some(a), _) => out.push_str(&format!(
            ", Slurm job {a}_{}",
            v["slurm_array_task"].as_str().unwrap_or("?")
        )),
        (None, Some(j)) => out.push_str(&format!(", Slurm job {j}")),
        _ => {}
    }
    out
}

/// This machine's name (Linux), or `unknown`.
fn hostname() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .map(|h| h.trim().to_string())
        .ok()
        .filter(|h| !h.is_empty())
        .or_else(|| std::env::var("HOSTNAME").ok())
        .unwrap_or_else(|| "unknown".into())
}

/// Reads the metadata of a sweep folder.
pub fn read_meta(dir: &Path) -> Result<Meta> {
    let path = dir.join("sweep.json");
    let text = std::fs::read_to_string(&path).map_err(|source| StoreError::NotASweepFolder {
        path: path.clone(),
        source,
    })?;
    serde_json::from_str(&text).map_err(|e| StoreError::NotMetadata {
        path,
        message: e.to_string(),
    })
}

/// The row files of a folder: `rows.csv` and every `shards/*.csv`.
pub fn row_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::iter::once(dir.join("rows.csv"))
        .filter(|p| p.exists())
        .collect();
    if let Ok(entries) = std::fs::read_dir(dir.join("shards")) {
        let mut shards: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|e| e == "csv"))
            .collect();
        shards.sort();
        files.extend(shards);
    }
    files
}

/// A row that was read but not used: where, and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Invalid {
    /// The row file.
    pub file: String,
    /// The line in it (1 is the header).
    pub line: usize,
    /// What does not fit.
    pub reason: String,
}

impl std::fmt::Display for Invalid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: line {}: {}", self.file, self.line, self.reason)
    }
}

/// Finished rows by index (the CSV record as written), from `files`, and the rows that do
/// not fit this sweep (left out: their points count as not done). A file whose header is
/// another sweep's is an error naming it.
pub fn read_rows(
    meta: &Meta,
    files: &[PathBuf],
) -> Result<(BTreeMap<usize, csv::StringRecord>, Vec<Invalid>)> {
    let header = meta.header();
    let mut rows = BTreeMap::new();
    let mut invalid = Vec::new();
    for f in files {
        let bytes = std::fs::read(f).map_err(io("read", f))?;
        // A last line without its newline was cut short by a kill: not a row.
        let whole = bytes
            .iter()
            .rposition(|&b| b == b'\n')
            .map_or(&bytes[..0], |i| &bytes[..=i]);
        let mut r = csv::ReaderBuilder::new()
            .has_headers(true)
            .flexible(true)
            .from_reader(whole);
        let found: Vec<String> = r
            .headers()
            .map_err(csv_error(f))?
            .iter()
            .map(String::from)
            .collect();
        if whole.is_empty() {
            continue;
        }
        if found != header {
            return Err(StoreError::ForeignColumns {
                file: f.clone(),
                expected: header.join(","),
            });
        }
        for (k, rec) in r.records().enumerate() {
            let line = k + 2;
            let checked = rec
                .map_err(|e| format!("malformed ({e})"))
                .and_then(|rec| check_row(meta, &rec).map(|index| (index, rec)));
            match checked {
                Ok((index, rec)) => {
                    rows.entry(index).or_insert(rec);
                }
                Err(reason) => invalid.push(Invalid {
                    file: f.display().to_string(),
                    line,
                    reason,
                }),
            }
        }
    }
    Ok((rows, invalid))
}

/// The index of a row that fits `meta`, or why it does not.
fn check_row(meta: &Meta, rec: &csv::StringRecord) -> std::result::Result<usize, String> {
    let n = meta.header().len();
    if rec.len() != n {
        return Err(format!("{} fields, expected {n}", rec.len()));
    }
    let hash = &rec[n - 1];
    if hash != meta.hash {
        return Err(format!(
            "a row of another sweep (hash {hash}, this sweep {})",
            meta.hash
        ));
    }
    let index: usize = rec[0]
        .parse()
        .ok()
        .filter(|i| *i < meta.points)
        .ok_or_else(|| {
            format!(
                "bad point index `{}` (the sweep has {} points)",
                &rec[0], meta.points
            )
        })?;
    let want = meta.values(index);
    for (k, (got, want)) in rec.iter().skip(1).zip(&want).enumerate() {
        if got != *want {
            return Err(format!(
                "point {index}: {} = `{got}`, but the sweep's point {index} has `{want}`",
                meta.axes[k]
            ));
        }
    }
    let status = 1 + meta.axes.len();
    if !matches!(&rec[status], "ok" | "failed") {
        return Err(format!("status `{}`, expected ok or failed", &rec[status]));
    }
    for (k, c) in meta.columns.iter().enumerate() {
        let v = &rec[status + 2 + k];
        if !v.is_empty() && v.parse::<f64>().is_err() {
            return Err(format!("{c} = `{v}` is not a number"));
        }
    }
    Ok(index)
}

/// An append-only row file: the header written once, a line cut short removed first.
pub struct Appender {
    file: File,
    meta: Meta,
    path: PathBuf,
}

impl Appender {
    /// Opens (creating) `path` for appending rows of `meta`, keeping only the rows in
    /// `valid` when some lines were found not to fit (the caller holds the file's lock).
    pub fn open(
        path: &Path,
        meta: &Meta,
        rewrite: Option<&BTreeMap<usize, csv::StringRecord>>,
    ) -> Result<Self> {
        if let Some(d) = path.parent() {
            std::fs::create_dir_all(d).map_err(io("create", d))?;
        }
        if let Some(valid) = rewrite {
            // Without the lines that did not fit: written whole, then renamed.
            let mut w = csv::Writer::from_writer(Vec::new());
            w.write_record(meta.header()).map_err(csv_error(path))?;
            for rec in valid.values() {
                w.write_record(rec).map_err(csv_error(path))?;
            }
            let tmp = path.with_extension("csv.rewrite");
            std::fs::write(&tmp, buffer(w, path)?).map_err(io("write", &tmp))?;
            std::fs::rename(&tmp, path).map_err(io("replace", path))?;
        }
        let bytes = std::fs::read(path).unwrap_or_default();
        let keep = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        if keep < bytes.len() {
            OpenOptions::new()
                .write(true)
                .open(path)
                .and_then(|f| f.set_len(keep as u64))
                .map_err(io("trim", path))?;
        }
        // Appending: every write goes to the end of the file, whole.
        let mut file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .map_err(io("write", path))?;
        if keep == 0 {
            let mut w = csv::Writer::from_writer(Vec::new());
            w.write_record(meta.header()).map_err(csv_error(path))?;
            file.write_all(&buffer(w, path)?)
                .map_err(io("write", path))?;
        }
        Ok(Self {
            file,
            meta: meta.clone(),
            path: path.to_path_buf(),
        })
    }

    /// Appends one row as a single write, flushed to the file.
    pub fn push(&mut self, row: &Row) -> Result<()> {
        let bytes = line(&self.meta, row)?;
        self.file
            .write_all(&bytes)
            .and_then(|()| self.file.flush())
            .map_err(io("append to", &self.path))
    }
}

/// A checked row record (as [`read_rows`] returns it) back as a [`Row`]: the axis cells
/// as numbers where they are numbers (integers as integers), text otherwise; empty
/// quantities NaN. Exact: a number written by [`line()`] reads back to the same bits.
pub fn row_of(meta: &Meta, rec: &csv::StringRecord) -> Row {
    let value = |s: &str| -> toml::Value {
        if let Ok(i) = s.parse::<i64>() {
            toml::Value::Integer(i)
        } else if let Ok(v) = s.parse::<f64>() {
            toml::Value::Float(v)
        } else {
            toml::Value::String(s.to_string())
        }
    };
    let axes = meta.axes.len();
    let status = 1 + axes;
    let first = status + 2;
    Row {
        index: rec[0].parse().unwrap_or(usize::MAX),
        values: (0..axes).map(|k| value(&rec[1 + k])).collect(),
        status: if &rec[status] == "ok" {
            crate::Status::Ok
        } else {
            crate::Status::Failed
        },
        error: rec[status + 1].to_string(),
        quantities: (0..meta.columns.len())
            .map(|k| rec[first + k].parse().unwrap_or(f64::NAN))
            .collect(),
        wall_s: rec[first + meta.columns.len()].parse().unwrap_or(f64::NAN),
    }
}

/// One row file opened for a run: held under its lock, with the rows it already holds
/// and the lines that do not fit this sweep.
pub struct RowFile {
    /// The file's lock, held while this value lives.
    pub lock: Lock,
    /// The row file.
    pub path: PathBuf,
    /// Finished rows by index.
    pub done: BTreeMap<usize, csv::StringRecord>,
    /// Rows read but not used (their points are computed again).
    pub invalid: Vec<Invalid>,
}

impl RowFile {
    /// Takes the lock of the row file `path` of the folder `dir` (a second run for the
    /// same file stops here, naming the first, before anything is touched), writes or
    /// checks the folder's metadata ([`prepare`]; `restart` also clears this file), and
    /// reads the rows the file holds.
    pub fn open(dir: &Path, meta: &Meta, path: &Path, restart: bool) -> Result<Self> {
        let lock = Lock::take(path)?;
        prepare(dir, meta, restart, Some(path))?;
        if restart && path.exists() {
            std::fs::remove_file(path).map_err(io("remove", path))?;
        }
        let (done, invalid) = if path.exists() {
            read_rows(meta, std::slice::from_ref(&path.to_path_buf()))?
        } else {
            Default::default()
        };
        Ok(Self {
            lock,
            path: path.to_path_buf(),
            done,
            invalid,
        })
    }

    /// The appender of this file, rewritten first without the lines that did not fit.
    pub fn appender(&self, meta: &Meta) -> Result<Appender> {
        let rewrite = (!self.invalid.is_empty()).then_some(&self.done);
        Appender::open(&self.path, meta, rewrite)
    }
}
