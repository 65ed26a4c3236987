//! # tetherlyap-model
//!
//! The tethered-quadrotor domain — vehicle, rotors and mixer, tether models, wind,
//! controller, scenarios and presets — built on `tetherlyap-numerics`. It is empty until
//! the model lands (issue 3); the crate exists so that the workspace shows the
//! architecture from the start.
#![warn(missing_docs)]
