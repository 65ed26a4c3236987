//! The flight-log crate's integration tests, one binary (each file a module).

mod dataflash_pymavlink;
mod dataflash_synthetic;
mod tlog_pymavlink;
