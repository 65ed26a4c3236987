//! The CSV reader behind `lyap-series`, `flightlog` and `identify` on arbitrary bytes,
//! asked for two columns: an error naming a line, or finite numbers.
#![no_main]

#[path = "../../crates/cli/src/table.rs"]
mod table;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Ok(cols) = table::read_columns_from(data, "fuzz.csv", &["t", "x"]) {
        assert!(cols.iter().flatten().all(|v| v.is_finite()));
    }
});
