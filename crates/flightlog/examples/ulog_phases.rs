//! A PX4 flight log read and analysed per phase: takeoff, hover and landing found in the
//! altitude profile, and the maximal Lyapunov exponent of each channel (Rosenstein).
//!
//! `cargo run --release -p tetherlyap-flightlog --example ulog_phases -- FILE.ulg`
//! (default: the public log `../shared/data/ulog/sample_log_small.ulg` beside the clone).

use tetherlyap_flightlog::{CHANNELS, FlightLog, channel_stability, detect_phases, ulog};
use tetherlyap_numerics::Phase;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args().nth(1).unwrap_or_else(|| {
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../../shared/data/ulog/sample_log_small.ulg"
        )
        .into()
    });
    let read = ulog::read(std::path::Path::new(&path))?;
    // Damaged records (if any) were skipped, and are listed.
    for d in &read.skipped {
        eprintln!("skipped: {}", d.what);
    }
    let (log, origin) = FlightLog::from_ulog(&read, None, None)?;
    let dt = log.dt();
    println!(
        "{path}: {} samples at dt = {dt:.4} s from t = {origin:.3} s",
        log.t.len()
    );
    let mut phases = detect_phases(&log.t, &log.channels[2]).unwrap_or_else(|why| {
        println!("no takeoff–hover–landing found ({why}): the whole log is one phase");
        Vec::new()
    });
    if phases.is_empty() {
        phases.push(Phase {
            name: "all".into(),
            start: log.t[0],
            end: log.t[log.t.len() - 1],
        });
    }
    for p in &phases {
        let w = log.window(p.start, p.end);
        println!(
            "[{}] {:.2}–{:.2} s, {} samples",
            p.name,
            p.start,
            p.end,
            w.len()
        );
        for (c, name) in CHANNELS.iter().enumerate() {
            let s = channel_stability(&log.channels[c][w.clone()]);
            match s.lyapunov(dt) {
                Some(l) => println!("  {name:>5}  λ = {l:9.4} 1/s   std {:.4}", s.std),
                None => println!(
                    "  {name:>5}  λ = —   ({})",
                    s.estimate.as_ref().unwrap_err()
                ),
            }
        }
    }
    Ok(())
}
