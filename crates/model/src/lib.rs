//! # tetherlyap-model
//!
//! The tethered-quadrotor domain, built on `tetherlyap-numerics` (docs/model.md is the
//! specification): [`frames`] and Euler angles, [`rotors`] and the X mixer, [`tether`]
//! models, [`air`], the [`controller`], scenarios and presets, simulation and analysis.
#![warn(missing_docs)]
// Numerical kernels index several arrays in step; index loops read like the formulas.
#![allow(clippy::needless_range_loop)]

pub mod air;
pub mod analysis;
pub mod controller;
pub mod flight_log;
pub mod flight_test;
pub mod frames;
pub mod identify;
pub mod paper_cases;
pub mod quadrotor;
pub mod rotors;
pub mod scenario;
pub mod schedule;
pub mod simulate;
pub mod tether;
pub mod trim;
pub mod vehicle;
