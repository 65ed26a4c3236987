//! A named time window of a run or a record (a flight phase, a measurement campaign):
//! the spans the engine's windows and the log readers' phase detection share.

/// A named time window, `start < end` (time units; seconds for a flight).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Phase {
    /// Name.
    pub name: String,
    /// Start (time units).
    pub start: f64,
    /// End (time units).
    pub end: f64,
}
