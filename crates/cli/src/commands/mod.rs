//! One module per subcommand.

pub mod analyze;
pub mod analyze_clv;
pub mod delta_gamma;
pub mod envelope;
pub mod flight_picture;
pub mod flightlog;
pub mod identify;
pub mod lyap;
pub mod lyap_clv;
pub mod lyap_series;
pub mod preset;
pub mod reproduce;
pub mod shell;
pub mod simulate;
pub mod sweep;
pub mod trim;
