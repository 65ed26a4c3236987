//! The ULog reader (our record framing over px4-ulog) on arbitrary bytes: it must return
//! a log or an error, never panic, hang or exhaust memory.
#![no_main]

#[path = "../../crates/cli/src/ulog.rs"]
#[allow(dead_code)]
mod ulog;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Ok(f) = ulog::read_bytes(data, "fuzz.ulg") {
        // What the flight-log command does next: one even grid, within a memory limit.
        tetherlyap_numerics::limits::set(1e7, 2e8);
        let _ = tetherlyap_model::flight_log::FlightLog::from_samples(&f.position, &f.attitude, None, None);
    }
});
