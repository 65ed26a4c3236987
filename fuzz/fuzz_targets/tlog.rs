//! The MAVLink telemetry reader on arbitrary bytes: the frames, then the flight and its
//! even grid; a result or an error, never a panic, hang or exhaustion of memory.
#![no_main]

use tetherlyap_flightlog::FlightLog;
use tetherlyap_flightlog::tlog::{parse, read_flight_bytes};

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let _ = parse(data);
    if let Ok(f) = read_flight_bytes(data, "fuzz.tlog") {
        tetherlyap_numerics::limits::set(1e7, 2e8);
        let _ = FlightLog::from_ulog(&f.samples, None, None);
    }
});
