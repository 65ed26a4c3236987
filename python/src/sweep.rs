//! Stability maps: every point of a sweep file through `tetherlyap_sweep::evaluate`,
//! the function the CLI, its shards and Slurm tasks call, on local threads. Points are
//! computed in batches with a signal check between them, so Ctrl-C stops the map.

use crate::errors::{plain, raise};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use pythonize::pythonize;
use rayon::prelude::*;
use std::path::Path;
use tetherlyap_sweep::{Row, Sweep, SweepError, compute_for, evaluate, step_notes};

fn sweep_error(py: Python<'_>, e: SweepError) -> PyErr {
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

/// Computes every point of a sweep (a file's path, or its text with relative paths taken
/// from `directory`) on `threads` threads (`None`: all cores).
#[pyfunction]
#[pyo3(signature = (sweep, directory, threads = None))]
pub fn run_sweep<'py>(
    py: Python<'py>,
    sweep: &str,
    directory: std::path::PathBuf,
    threads: Option<usize>,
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
        let pool = builder
            .build()
            .map_err(|e| plain(py, "Error", format!("thread pool: {e}")))?;
        // Two points per thread per batch: Ctrl-C waits for at most the batch in progress.
        let batch = 2 * pool.current_num_threads();
        let mut rows: Vec<Row> = Vec::with_capacity(s.len());
        let mut start = 0;
        while start < s.len() {
            let end = (start + batch).min(s.len());
            let (sw, c) = (&s, compute.as_ref());
            let done: Vec<Row> = py.detach(|| {
                pool.install(|| {
                    (start..end)
                        .into_par_iter()
                        .with_max_len(1)
                        .map(|i| evaluate(sw, c, i))
                        .collect()
                })
            });
            rows.extend(done);
            py.check_signals()?;
            start = end;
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
