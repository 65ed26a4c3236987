//! A sweep's folder: `sweep.json` (what the sweep is: its hash, axes and columns), rows
//! appended as points finish (`rows.csv` for a local run, `shards/K.csv` for shard K), and
//! the merged `results.csv`/`results.json`. One CSV line per point, flushed when written,
//! carrying the point's index and the sweep's hash; a line cut short by a kill is dropped
//! on the next run.

use anyhow::{Context, Result, bail};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use tetherlyap_model::sweep::{Row, Sweep};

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
            units: sweep.axes.iter().map(|a| unit(&a.key)).collect(),
            columns,
            compute: format!("{:?}", sweep.compute).to_lowercase(),
            sweep_file: sweep_file.display().to_string(),
            window: sweep.window.clone(),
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
fn unit(key: &str) -> String {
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
        toml::Value::Float(f) => f.to_string(),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// A quantity as a CSV cell (NaN empty), exact on reading back.
fn number(v: f64) -> String {
    if v.is_nan() {
        String::new()
    } else {
        v.to_string()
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
    w.write_record(&rec)?;
    w.into_inner().context("CSV buffer")
}

/// Writes `meta` into `dir/sweep.json`, or checks that the one there is the same sweep
/// (refused otherwise, unless `restart`, which clears the folder's rows).
pub fn prepare(dir: &Path, meta: &Meta, restart: bool) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let path = dir.join("sweep.json");
    if let Ok(text) = std::fs::read_to_string(&path) {
        let old: Meta = serde_json::from_str(&text)
            .with_context(|| format!("{}: not a sweep's metadata", path.display()))?;
        if old.hash != meta.hash {
            if !restart {
                bail!(
                    "{} holds results of another sweep (hash {}, now {}): the sweep file, its base or the tool changed; rerun with --restart to discard them, or use another --out",
                    dir.display(),
                    old.hash,
                    meta.hash
                );
            }
            for f in row_files(dir) {
                std::fs::remove_file(&f)
                    .with_context(|| format!("cannot remove {}", f.display()))?;
            }
        }
    }
    // Written whole, then renamed: shards starting together never see half a file.
    let tmp = dir.join(format!(".sweep.json.{}", std::process::id()));
    std::fs::write(&tmp, serde_json::to_string_pretty(meta)?)?;
    std::fs::rename(&tmp, &path)?;
    Ok(())
}

/// Reads the metadata of a sweep folder.
pub fn read_meta(dir: &Path) -> Result<Meta> {
    let path = dir.join("sweep.json");
    let text = std::fs::read_to_string(&path)
        .with_context(|| format!("cannot read {}: not a sweep folder", path.display()))?;
    serde_json::from_str(&text)
        .with_context(|| format!("{}: not a sweep's metadata", path.display()))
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

/// Finished rows by index (the CSV record as written), from `files`; a row of another
/// sweep (hash) or a malformed one is an error naming the file and line.
pub fn read_rows(meta: &Meta, files: &[PathBuf]) -> Result<BTreeMap<usize, csv::StringRecord>> {
    let header = meta.header();
    let mut rows = BTreeMap::new();
    for f in files {
        let bytes = std::fs::read(f).with_context(|| format!("cannot read {}", f.display()))?;
        // A last line without its newline was cut short by a kill: not a row.
        let whole = bytes
            .iter()
            .rposition(|&b| b == b'\n')
            .map_or(&bytes[..0], |i| &bytes[..=i]);
        let mut r = csv::ReaderBuilder::new()
            .has_headers(true)
            .from_reader(whole);
        let found: Vec<String> = r.headers()?.iter().map(String::from).collect();
        if whole.is_empty() {
            continue;
        }
        if found != header {
            bail!(
                "{}: its columns are not this sweep's (expected {})",
                f.display(),
                header.join(",")
            );
        }
        for (k, rec) in r.records().enumerate() {
            let line = k + 2;
            let rec = rec.with_context(|| format!("{}: line {line}: malformed", f.display()))?;
            let hash = rec.get(header.len() - 1).unwrap_or("");
            if hash != meta.hash {
                bail!(
                    "{}: line {line}: a row of another sweep (hash {hash}, this sweep {}); rerun with --restart, or merge it elsewhere",
                    f.display(),
                    meta.hash
                );
            }
            let index: usize = rec[0]
                .parse()
                .ok()
                .filter(|i| *i < meta.points)
                .with_context(|| {
                    format!(
                        "{}: line {line}: bad point index `{}`",
                        f.display(),
                        &rec[0]
                    )
                })?;
            rows.entry(index).or_insert(rec);
        }
    }
    Ok(rows)
}

/// An append-only row file: the header written once, a line cut short removed first.
pub struct Appender {
    file: File,
    meta: Meta,
}

impl Appender {
    /// Opens (creating) `path` for appending rows of `meta`.
    pub fn open(path: &Path, meta: &Meta) -> Result<Self> {
        if let Some(d) = path.parent() {
            std::fs::create_dir_all(d).with_context(|| format!("cannot create {}", d.display()))?;
        }
        let bytes = std::fs::read(path).unwrap_or_default();
        let keep = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        let mut file = OpenOptions::new()
            .create(true)
            .read(true)
            .write(true)
            .truncate(false)
            .open(path)
            .with_context(|| format!("cannot write {}", path.display()))?;
        file.set_len(keep as u64)?;
        if keep == 0 {
            let mut w = csv::Writer::from_writer(Vec::new());
            w.write_record(meta.header())?;
            file.write_all(&w.into_inner().context("CSV buffer")?)?;
        }
        use std::io::Seek;
        file.seek(std::io::SeekFrom::End(0))?;
        Ok(Self {
            file,
            meta: meta.clone(),
        })
    }

    /// Appends one row as a single write, flushed to the file.
    pub fn push(&mut self, row: &Row) -> Result<()> {
        self.file.write_all(&line(&self.meta, row)?)?;
        self.file.flush()?;
        Ok(())
    }
}
