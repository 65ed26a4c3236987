//! The ULog reader (our record framing over px4-ulog) on arbitrary bytes: it must return
//! a log or an error, never panic, hang or exhaust memory.
#![no_main]

use tetherlyap_flightlog::{FlightLog, ulog};

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Ok(f) = ulog::read_bytes(data, "fuzz.ulg") {
        // What the flight-log command does next: one even grid, within a memory limit.
        tetherlyap_numerics::limits::set(1e7, 2e8);
        let _ = FlightLog::from_ulog(&f, None, None);
    }
});
