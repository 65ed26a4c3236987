//! # tetherlyap-paper
//!
//! The paper reproduced (docs/model.md has the model, `reproduce` the report):
//! - [`paper_cases`]: its simulation cases (Case 1, the tension, radius, yaw and wind
//!   sweeps), run as sweeps like any other;
//! - [`paper_claims`]: its Table 3 and its conclusions, judged on our numbers with
//!   verdicts that weigh each difference against its standard error;
//! - [`flight_test`]: its flight-test comparison (a PX4 log's phases against the model's),
//!   and [`flight_claims`] the claims about it;
//! - [`tether_models`]: the same flight on every tether model, the winch's included.
//!
//! [`Error`] wraps the model's, the flight logs' and the sweeps' errors, so that `?` works
//! across them.
#![warn(missing_docs)]
// Numerical kernels index several arrays in step; index loops read like the formulas.
#![allow(clippy::needless_range_loop)]

pub mod flight_claims;
pub mod flight_test;
pub mod paper_cases;
pub mod paper_claims;
pub mod tether_models;

mod error;
pub use error::{Error, Result};
