//! Stability envelopes: the library's search (`tetherlyap_sweep::envelope::search`), its
//! points computed by `tetherlyap_sweep::evaluate` on local threads (the CLI's numbers),
//! in batches with a signal check between them so that Ctrl-C stops it.

use crate::errors::plain;
use crate::sweep::sweep_error;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use pythonize::pythonize;
use rayon::prelude::*;
use std::path::Path;
use tetherlyap_sweep::envelope::{Envelope, search};
use tetherlyap_sweep::{Compute, Row, SweepError, compute_for, evaluate};

/// Why the search stopped: a bad file, or Python's (Ctrl-C).
enum Stop {
    Sweep(SweepError),
    Py(PyErr),
}

impl From<SweepError> for Stop {
    fn from(e: SweepError) -> Self {
        Stop::Sweep(e)
    }
}

/// The envelope of a file's path (or its text, relative paths from `directory`), on
/// `threads` threads.
#[pyfunction]
#[pyo3(signature = (envelope, directory, threads = None))]
pub fn run_envelope<'py>(
    py: Python<'py>,
    envelope: &str,
    directory: std::path::PathBuf,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    crate::errors::guard(py, || {
        let env = if envelope.contains('\n') {
            Envelope::from_toml(envelope, "<string>", &directory)
        } else {
            Envelope::read(Path::new(envelope))
        }
        .map_err(|e| sweep_error(py, e))?;
        let computes: Vec<Box<dyn Compute>> = (0..=env.rechecks.len())
            .map(|k| compute_for(env.grid(k)))
            .collect::<Result<_, _>>()
            .map_err(|e| sweep_error(py, e))?;
        let columns = computes[0].columns();
        let pool = crate::sweep::pool(py, threads)?;
        let batch = 4 * pool.current_num_threads();
        let found = search::<Stop>(&env, &columns, |b| {
            let (grid, c) = (env.grid(b.level), computes[b.level].as_ref());
            let mut rows: Vec<Row> = Vec::with_capacity(b.points.len());
            for chunk in b.points.chunks(batch) {
                let done: Vec<Row> = py.detach(|| {
                    pool.install(|| {
                        chunk
                            .par_iter()
                            .with_max_len(1)
                            .map(|&i| evaluate(grid, c, i))
                            .collect()
                    })
                });
                rows.extend(done);
                py.check_signals().map_err(Stop::Py)?;
            }
            Ok(rows)
        });
        let s = match found {
            Ok(s) => s,
            Err(Stop::Sweep(e)) => return Err(sweep_error(py, e)),
            Err(Stop::Py(e)) => return Err(e),
        };
        let d = PyDict::new(py);
        let axes: Vec<String> = env.sweep.axes.iter().map(|a| a.key.clone()).collect();
        let points: Vec<_> = s
            .points
            .values()
            .map(|p| {
                serde_json::json!({
                    "index": p.index,
                    "values": env.sweep.values(p.index),
                    "value": p.value,
                    "stderr": p.stderr,
                    "class": p.class,
                    "error": p.error,
                    "round": p.round,
                    "recheck": p.recheck,
                })
            })
            .collect();
        let conv = |e: pythonize::PythonizeError| plain(py, "Error", e);
        // The library's record (counts, ratio, rounds, the operator's table), key by key.
        let summary = serde_json::to_value(s.summary(&env)).map_err(|e| plain(py, "Error", e))?;
        if let serde_json::Value::Object(m) = summary {
            for (k, v) in m {
                d.set_item(k, pythonize(py, &v).map_err(conv)?)?;
            }
        }
        d.set_item("axes", axes)?;
        d.set_item("points", pythonize(py, &points).map_err(conv)?)?;
        d.set_item("boundary", pythonize(py, &s.boundary(&env)).map_err(conv)?)?;
        d.set_item("hash", &env.sweep.hash)?;
        Ok(d)
    })
}
