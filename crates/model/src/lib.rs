//! # tetherlyap-model
//!
//! The tethered-quadrotor domain, built on `tetherlyap-numerics`; `docs/model.md` in the
//! repository is the specification, equation by equation.
//!
//! ## A guided tour
//!
//! - **A scenario** is a [`scenario::ScenarioFile`]: typed values with units, the same keys
//!   as a TOML scenario file. Start from a preset ([`scenario::ScenarioFile::paper`],
//!   [`scenario::ScenarioFile::preset`]), change fields, and
//!   [`build`](scenario::ScenarioFile::build) it into a runnable [`scenario::Scenario`]:
//!   every value is checked, and an error names the dotted key. Text goes both ways
//!   ([`scenario::Scenario::from_toml`], [`scenario::ScenarioFile::to_toml`]).
//! - **The model** is a [`quadrotor::Quadrotor`]: the rigid body in [`frames`] (Z-Y-X Euler
//!   angles), [`rotors`] and the X mixer, a [`tether`] model (the paper's catenary,
//!   constant tension, a fixed elastic length, lumped masses), [`air`] (steady wind, gusts,
//!   Dryden turbulence), the ground, open-loop rotor [`schedule`]s or the cascade PID
//!   [`controller`]. Its dynamics are written once, generic over the scalar, so that exact
//!   Jacobians come from forward-mode differentiation (`tetherlyap_numerics::Flow`).
//! - **Simulation**: [`simulate::simulate`] returns a [`simulate::Trajectory`] (states,
//!   outputs such as the cable tension, lift-off and touchdown events); a failure
//!   (singular Euler angles, a tether solve that does not converge) is an error with the
//!   time and state, and keeps the rows finished.
//! - **Stability**: [`analysis::analyze`] simulates and computes the Lyapunov spectrum of
//!   the airborne flight and of each phase, with the paper's per-channel exponents
//!   ([`analysis::channel_names`]) and its Δγ metric ([`analysis::delta_gamma`]).
//! - **Equilibria and identification**: [`trim`] finds the hover equilibrium,
//!   [`identify`] the paper's parameter identification (eq. 29, rotor bench fits).
//!
//! The layers above are their own crates: flight logs (`tetherlyap-flightlog`), sweeps
//! (`tetherlyap-sweep`) and the paper reproduced (`tetherlyap-paper`).
//!
//! Every layer has its own structured error; [`Error`] wraps them all, so that `?` works
//! across layers.
//!
//! `crates/model/examples/` shows each step in a few lines of Rust: `simulate_in_wind`,
//! `analyze_spectrum` (`ulog_phases` is the flight-log crate's).
#![warn(missing_docs)]
// Numerical kernels index several arrays in step; index loops read like the formulas.
#![allow(clippy::needless_range_loop)]

pub mod air;
pub mod analysis;
pub mod controller;
mod error;
pub mod frames;
pub mod identify;
pub mod quadrotor;
pub mod rotors;
pub mod scenario;
pub mod schedule;
pub mod simulate;
pub mod sparsity;
pub mod tether;
pub mod trim;
pub mod vehicle;
pub mod winch;

pub use error::{Error, Result};
