//! The model crate's integration tests, one binary (each file a module): one link,
//! and the model's generic code instantiated once for all of them rather than once a file.

mod support;

mod analysis;
mod clv;
mod controller;
mod docs_keys;
mod dryden;
mod edge_envelope;
mod flight;
mod jacobian;
mod moordyn;
mod partial_spectra;
mod pure_rhs;
mod rigid_body;
mod straight_line;
mod typed_scenario;
mod winch;
mod winch_lumped_mass;
