//! One module per subcommand.

pub mod lyap;
pub mod preset;
pub mod simulate;
pub mod trim;
