//! One module per subcommand.

pub mod lyap;
