//! Stopping a long estimate: the neighbour searches ask the caller every few dozen
//! queries (a few milliseconds even where each query scans much of the series), so that
//! Ctrl-C lands within a fraction of a second.

use super::SeriesError;
use std::sync::atomic::{AtomicBool, Ordering};

/// The caller's "stop now?", asked from any worker thread; [`Cancel::never`] never stops.
#[derive(Clone, Copy, Default)]
pub struct Cancel<'a> {
    ask: Option<&'a (dyn Fn() -> bool + Sync)>,
}

impl<'a> Cancel<'a> {
    /// Never stops.
    pub fn never() -> Self {
        Self { ask: None }
    }

    /// Stops when `ask` returns true (it is called from worker threads, often).
    pub fn new(ask: &'a (dyn Fn() -> bool + Sync)) -> Self {
        Self { ask: Some(ask) }
    }

    /// Whether the caller asks to stop.
    pub(crate) fn requested(&self) -> bool {
        self.ask.is_some_and(|f| f())
    }

    /// `Err(Interrupted)` if the caller asks to stop.
    pub(crate) fn check(&self) -> Result<(), SeriesError> {
        if self.requested() {
            Err(SeriesError::Interrupted)
        } else {
            Ok(())
        }
    }
}

/// A stop seen by one worker, for the others to see without asking again.
#[derive(Default)]
pub(crate) struct Stopped(AtomicBool);

impl Stopped {
    /// Whether to stop: already seen, or the caller asks now (then remembered).
    pub(crate) fn poll(&self, cancel: &Cancel<'_>) -> bool {
        if self.0.load(Ordering::Relaxed) {
            return true;
        }
        let stop = cancel.requested();
        if stop {
            self.0.store(true, Ordering::Relaxed);
        }
        stop
    }

    /// Whether a stop was seen.
    pub(crate) fn seen(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}
