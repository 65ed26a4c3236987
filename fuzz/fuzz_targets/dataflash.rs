//! The DataFlash reader on arbitrary bytes: every record decoded field by field, then the
//! flight built and put on one grid; a result or an error, never a panic, hang or
//! exhaustion of memory.
#![no_main]

use tetherlyap_flightlog::FlightLog;
use tetherlyap_flightlog::dataflash::{Reader, read_flight_bytes};

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let mut reader = Reader::new(data);
    for r in reader.by_ref() {
        for i in 0..r.format.columns.len() + 1 {
            let _ = r.value(i);
        }
    }
    if let Ok(f) = read_flight_bytes(data, "fuzz.bin") {
        tetherlyap_numerics::limits::set(1e7, 2e8);
        let _ = FlightLog::from_ulog(&f.samples, None, None);
    }
});
