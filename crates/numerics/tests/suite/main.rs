//! The numerics crate's integration tests, one binary (each file a module): one link,
//! and the engine's generic code instantiated once for all of them rather than once a file.

mod clv;
#[cfg(feature = "jit")]
mod compiled;
mod expressions;
mod failing_system;
mod interrupted;
mod invariants;
mod jacobian_vs_finite_differences;
mod nolds_agreement;
mod partial_spectra;
mod reference_spectra;
mod refined_intervals;
#[cfg(feature = "jit")]
mod rk4_kernel;
mod sparse_tangents;
mod system_file;
mod time_series;
mod windows;
