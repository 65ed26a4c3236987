//! # tetherlyap-numerics
//!
//! Lyapunov exponents of flows and maps, exact and fast, knowing nothing about drones.
//!
//! A guided tour:
//! - A system implements [`Flow`] (`dx/dt = f(x, t)`) or [`Map`] (`x_{n+1} = g(x_n, n)`),
//!   its right-hand side written once, generic over [`Scalar`]. The engine evaluates it in
//!   `f64` and in dual numbers, so Jacobians are exact ([`jacobian`]).
//! - [`integrate`] has the steppers for a state with its tangent vectors: fixed-step RK4 and
//!   adaptive Dormand–Prince 5(4), whose error control covers the tangent vectors. The
//!   tangents move by the Jacobian or matrix-free by directional derivatives
//!   ([`Tangents`]: `⌈k/8⌉` dual passes, no `n × n` matrix); a small system (`n` of 3,
//!   4 or 12) with a full frame steps in stack arrays of constant length.
//! - [`sparse`]: a system that declares which Jacobian entries can be non-zero
//!   ([`Flow::sparsity`], with a banding order) gets coloured Jacobians and band LUs in
//!   the implicit SDIRK2, whose cost is then linear in the state size.
//! - [`engine`] owns the loop: [`flow_spectrum`] and [`map_spectrum`] (discrete QR method),
//!   [`flow_max_exponent`] and [`map_max_exponent`] (two trajectories), with convergence
//!   history, batch-means standard errors, the `trace J` check and the Kaplan–Yorke
//!   dimension on every run.
//!   An [`Observer`] sees the progress and can stop a run ([`Observer::interrupted`]: the
//!   Python bindings' Ctrl-C), which ends with [`NumericalError::Interrupted`] and keeps the
//!   intervals finished.
//! - [`series`] estimates exponents from a measured scalar series (Rosenstein, Kantz,
//!   Eckmann; [`series::estimate`] chooses the settings and runs one), with nolds 0.6's
//!   own rules in [`series::nolds`].
//! - [`expr`] compiles user-written equations (`"sigma * (y - x)"`) into a compact program
//!   that is itself a system.
//! - [`reference_systems`] holds problems with published spectra; every method is tested
//!   on them.
//!
//! ```
//! use tetherlyap_numerics::{
//!     Flow, IntegratorConfig, Scalar, SpectrumConfig, RhsError, flow_spectrum,
//! };
//!
//! /// A damped oscillator: both exponents are -0.1 (the real part of its eigenvalues).
//! struct Damped;
//! impl Flow for Damped {
//!     fn dim(&self) -> usize { 2 }
//!     fn rhs<T: Scalar>(&self, _t: f64, x: &[T], dx: &mut [T]) -> Result<(), RhsError> {
//!         dx[0] = x[1];
//!         dx[1] = -x[0] - x[1] * 0.2;
//!         Ok(())
//!     }
//! }
//!
//! let cfg = SpectrumConfig { transient: 10.0, time: 2000.0, tau: 1.0, ..Default::default() };
//! let s = flow_spectrum(&Damped, 0.0, &[1.0, 0.0], &cfg, &IntegratorConfig::Rk4 { dt: 0.01 }, &mut ())
//!     .unwrap();
//! assert!((s.exponents[0] + 0.1).abs() < 2e-3 && (s.exponents[1] + 0.1).abs() < 2e-3);
//! assert!((s.sum - s.mean_trace.unwrap()).abs() < 1e-6); // sum of exponents = mean trace J = -0.2
//! ```
#![warn(missing_docs)]
// Numerical kernels index several arrays in step; index loops read like the formulas.
#![allow(clippy::needless_range_loop)]

pub mod clv;
pub mod engine;
pub mod error;
pub mod expr;
pub mod integrate;
pub mod jacobian;
pub mod limits;
pub mod linalg;
pub mod phase;
pub mod reference_systems;
pub mod scalar;
pub mod series;
pub mod sparse;
pub mod system;
pub mod system_file;
mod wide;

/// Version of the JSON layout of every `--json` output and results file
/// (`schema_version`): raised when a field changes meaning or goes away (added fields do
/// not raise it).
pub const SCHEMA_VERSION: u32 = 1;

pub use clv::{Clv, ClvConfig, ClvFailure, flow_clv, map_clv};
pub use engine::{
    Failure, FrameUsed, InitialFrame, MaxExponent, Observer, Spectrum, SpectrumConfig, Tangents,
    Window, WindowsFailure, flow_max_exponent, flow_spectrum, flow_windows, map_max_exponent,
    map_spectrum,
};
pub use error::{NumericalError, RhsError};
pub use integrate::{FixedStep, IntegratorConfig};
pub use phase::Phase;
pub use scalar::{Jet, Scalar};
pub use system::{Flow, Map};
