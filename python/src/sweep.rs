//! Stability maps: every point of a sweep file through `tetherlyap_sweep::evaluate`,
//! the function the CLI, its shards and Slurm tasks call, on local threads. Points are
//! computed in batches with a signal check between them, so Ctrl-C stops the map.

use crate::errors::{plain, raise};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use pythonize::pythonize;
use rayon::prelude::*;
use std::path::Path;
use tetherlyap_sweep::store::{self, Appender, Meta, RowFile, StoreError};
use tetherlyap_sweep::{Row, Sweep, SweepError, compute_for, evaluate, step_notes};

pub(crate) fn sweep_error(py: Python<'_>, e: SweepError) -> PyErr {
    raise(
        py,
        "SweepError",
        e.to_string(),
        &[
            ("key", crate::errors::obj(py, e.key.clone())),
            ("source", crate::errors::obj(py, e.source_name.clone())),
        ],
    )
}

fn store_error(py: Python<'_>, e: StoreError) -> PyErr {
    let e = match e {
        // The setting as this function spells it.
        StoreError::OtherSweep { dir, old, new, .. } => StoreError::OtherSweep {
            dir,
            old,
            new,
            restart: "restart=True".into(),
        },
        other => other,
    };
    plain(py, "SweepError", e)
}

/// A pool of `threads` worker threads (`None`: all cores); 0 is refused.
pub(crate) fn pool(py: Python<'_>, threads: Option<usize>) -> PyResult<rayon::ThreadPool> {
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        if n == 0 {
            return Err(plain(
                py,
                "SettingsError",
                "threads = 0: expected at least 1",
            ));
        }
        builder = builder.num_threads(n);
    }
    builder
        .build()
        .map_err(|e| plain(py, "Error", format!("thread pool: {e}")))
}

/// A sweep folder opened for writing: the row file (under its lock), its appender.
struct Folder {
    rows: RowFile,
    out: Appender,
    meta: Meta,
}

/// Opens `dir` for `s` as the CLI's local run does (`rows.csv` under its lock; another
/// sweep's folder refused unless `restart`; rows that do not fit dropped and recomputed).
fn open_folder(
    py: Python<'_>,
    s: &Sweep,
    columns: Vec<String>,
    dir: &Path,
    restart: bool,
) -> PyResult<Folder> {
    let meta = Meta::new(s, columns, Path::new(&s.source_name));
    let rows = RowFile::open(dir, &meta, &dir.join("rows.csv"), restart)
        .map_err(|e| store_error(py, e))?;
    let out = rows.appender(&meta).map_err(|e| store_error(py, e))?;
    Ok(Folder { rows, out, meta })
}

/// The rows of a sweep folder (every row file, checked), in index order, with the
/// folder's metadata and the rows not used.
#[pyfunction]
pub fn read_sweep_folder<'py>(
    py: Python<'py>,
    dir: std::path::PathBuf,
) -> PyResult<Bound<'py, PyDict>> {
    crate::errors::guard(py, || {
        let meta = store::read_meta(&dir).map_err(|e| store_error(py, e))?;
        let (rows, invalid) =
            store::read_rows(&meta, &store::row_files(&dir)).map_err(|e| store_error(py, e))?;
        let rows: Vec<Row> = rows.values().map(|r| store::row_of(&meta, r)).collect();
        let d = PyDict::new(py);
        d.set_item("axes", &meta.axes)?;
        d.set_item("columns", &meta.columns)?;
        d.set_item(
            "rows",
            pythonize(py, &rows).map_err(|e| plain(py, "Error", e))?,
        )?;
        d.set_item("source", &meta.sweep_file)?;
        d.set_item("hash", &meta.hash)?;
        d.set_item("points", meta.points)?;
        d.set_item(
            "invalid_rows",
            invalid.iter().map(ToString::to_string).collect::<Vec<_>>(),
        )?;
        d.set_item("warnings", Vec::<String>::new())?;
        Ok(d)
    })
}

/// Computes every point of a sweep (a file's path, or its text with relative paths taken
/// from `directory`) on `threads` threads (`None`: all cores); with `out`, into that sweep
/// folder as `tetherlyap sweep --out` writes it (resumable: finished points are read, not
/// computed again), merged at the end into `results.csv` and `results.json`.
#[pyfunction]
#[pyo3(signature = (sweep, directory, threads = None, out = None, restart = false))]
pub fn run_sweep<'py>(
    py: Python<'py>,
    sweep: &str,
    directory: std::path::PathBuf,
    threads: Option<usize>,
    out: Option<std::path::PathBuf>,
    restart: bool,
) -> PyResult<Bound<'py, PyDict>> {
    crate::errors::guard(py, || {
        let s = if sweep.contains('\n') {
            Sweep::from_toml(sweep, "<string>", &directory)
        } else {
            Sweep::read(Path::new(sweep))
        }
        .map_err(|e| sweep_error(py, e))?;
        let compute = compute_for(&s).map_err(|e| sweep_error(py, e))?;
        // Where a step is not the one asked for: warned before computing, as the CLI does.
        let notes: Vec<String> = step_notes(&s, compute.as_ref(), 100_000)
            .into_iter()
            .map(|(note, points)| format!("{note} ({} point(s), from {})", points.len(), points[0]))
            .collect();
        let warn = py.import("warnings")?.getattr("warn")?;
        for n in &notes {
            warn.call1((n.as_str(),))?;
        }
        let pool = pool(py, threads)?;
        // Two points per thread per batch: Ctrl-C waits for at most the batch in progress.
        let batch = 2 * pool.current_num_threads();
        let mut folder = match &out {
            Some(dir) => Some(open_folder(py, &s, compute.columns(), dir, restart)?),
            None => None,
        };
        let pending: Vec<usize> = (0..s.len())
            .filter(|i| folder.as_ref().is_none_or(|f| !f.rows.done.contains_key(i)))
            .collect();
        let mut rows: Vec<Row> = folder
            .as_ref()
            .map(|f| {
                f.rows
                    .done
                    .values()
                    .map(|r| store::row_of(&f.meta, r))
                    .collect()
            })
            .unwrap_or_default();
        for chunk in pending.chunks(batch) {
            let (sw, c) = (&s, compute.as_ref());
            let done: Vec<Row> = py.detach(|| {
                pool.install(|| {
                    chunk
                        .par_iter()
                        .with_max_len(1)
                        .map(|&i| evaluate(sw, c, i))
                        .collect()
                })
            });
            if let Some(f) = folder.as_mut() {
                for row in &done {
                    f.out.push(row).map_err(|e| store_error(py, e))?;
                }
            }
            rows.extend(done);
            py.check_signals()?;
        }
        rows.sort_by_key(|r| r.index);
        // As the CLI's local run ends: the lock released, the folder merged into
        // results.csv and results.json (the plot is the CLI's).
        if let (Some(f), Some(dir)) = (folder.take(), &out) {
            let meta = f.meta.clone();
            drop(f);
            tetherlyap_sweep::merge::merge(dir, &meta).map_err(|e| store_error(py, e))?;
        }
        let d = PyDict::new(py);
        let axes: Vec<String> = s.axes.iter().map(|a| a.key.clone()).collect();
        d.set_item("axes", axes)?;
        d.set_item("columns", compute.columns())?;
        d.set_item(
            "rows",
            pythonize(py, &rows).map_err(|e| plain(py, "Error", e))?,
        )?;
        d.set_item("source", &s.source_name)?;
        d.set_item("hash", &s.hash)?;
        d.set_item("points", s.len())?;
        d.set_item("warnings", notes)?;
        Ok(d)
    })
}
