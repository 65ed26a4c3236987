//! The CSV reader behind `lyap-series`, `flightlog` and `identify` on arbitrary bytes,
//! asked for two columns: an error naming a line, or finite numbers (in both modes, the
//! dropping one with equal-length columns and increasing dropped lines).
#![no_main]

use tetherlyap_flightlog::table::{self, NonFinite};

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    for mode in [NonFinite::Refuse, NonFinite::DropRow] {
        if let Ok(c) = table::read_columns_from(data, "fuzz.csv", &["t", "x"], mode) {
            assert!(c.cols.iter().flatten().all(|v| v.is_finite()));
            assert_eq!(c.cols[0].len(), c.cols[1].len());
            assert!(c.dropped.windows(2).all(|w| w[0] < w[1]));
            assert!(mode == NonFinite::DropRow || c.dropped.is_empty());
        }
    }
});
