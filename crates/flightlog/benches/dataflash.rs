//! Reading a 100 MB DataFlash log: pymavlink's test log's whole records repeated (the log
//! itself from `../shared/data/dataflash/test.BIN`; the bench says so and stops where it is
//! absent). `every_field` decodes every field of every record, as DFReader's `recv_msg`
//! does (the peer: `python3 benches/peers/dfreader_speed.py`); `flight` builds the flight
//! (position, attitude, TETH) as `flightlog` does.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use tetherlyap_flightlog::dataflash::{Reader, read_flight_bytes};

fn big_log() -> Option<Vec<u8>> {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/dataflash/test.BIN");
    let Ok(data) = std::fs::read(&p) else {
        eprintln!("skipped: {} is absent", p.display());
        return None;
    };
    let whole = &data[..65512];
    let reps = 100_000_000 / whole.len() + 1;
    Some(whole.repeat(reps))
}

fn dataflash(c: &mut Criterion) {
    let Some(log) = big_log() else {
        return;
    };
    let mut g = c.benchmark_group("dataflash_100MB");
    g.sample_size(10);
    g.bench_function("every_field", |b| {
        b.iter(|| {
            let mut fields = 0usize;
            for r in Reader::new(black_box(&log)) {
                for i in 0..r.format.fields.len() {
                    fields += usize::from(r.value(i).is_some());
                }
            }
            fields
        })
    });
    g.bench_function("flight", |b| {
        b.iter(|| read_flight_bytes(black_box(&log), "big.bin").map(|f| f.samples.position.len()))
    });
    g.finish();
}

criterion_group!(benches, dataflash);
criterion_main!(benches);
