//! Ctrl-C during a long run: the engines ask their observer between batches of work; this
//! one checks Python's signal handlers (taking the GIL for the moment it needs) and keeps
//! the `KeyboardInterrupt` to raise once the run has stopped.

use pyo3::prelude::*;
use tetherlyap_numerics::Observer;

/// An observer that stops the run when a Python signal handler raises.
#[derive(Default)]
pub struct Signals {
    /// The exception a signal handler raised, if any.
    pub raised: Option<PyErr>,
}

impl Observer for Signals {
    fn interrupted(&mut self) -> bool {
        if self.raised.is_none()
            && let Err(e) = Python::attach(|py| py.check_signals())
        {
            self.raised = Some(e);
        }
        self.raised.is_some()
    }
}

impl Signals {
    /// The raised exception, if the run was interrupted.
    pub fn take(&mut self) -> Option<PyErr> {
        self.raised.take()
    }
}
