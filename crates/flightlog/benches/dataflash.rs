//! Reading a 100 MB DataFlash log: pymavlink's test log's whole records repeated (the log
//! itself from `../shared/data/dataflash/test.BIN`; the bench says so and stops where it is
//! absent). `every_field` decodes every field of every record, as DFReader's `recv_msg`
//! does (the peer: `python3 benches/peers/dfreader_speed.py`); `flight` builds the flight
//! (position, attitude, TETH) as `flightlog` does. `tlog_100MB/flight` reads a 100 MB
//! MAVLink telemetry log written here (v2 frames with their CRCs: a ground station's
//! HEARTBEAT, LOCAL_POSITION_NED and ATTITUDE at 50 Hz; the peer, pymavlink's
//! `recv_match`, in `python3 benches/peers/tlog_speed.py` on the same records).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use tetherlyap_flightlog::dataflash::{Reader, read_flight_bytes};
use tetherlyap_flightlog::tlog;

/// A MAVLink v2 frame of message `id` (`crc_extra` `extra`) from system `sys`.
fn frame(seq: u8, sys: u8, id: u32, extra: u8, payload: &[u8]) -> Vec<u8> {
    let mut f = vec![0xFD, payload.len() as u8, 0, 0, seq, sys, 1];
    f.extend(&id.to_le_bytes()[..3]);
    f.extend(payload);
    let c = tlog::crc(&[extra], tlog::crc(&f[1..], 0xffff));
    f.extend(c.to_le_bytes());
    f
}

/// 100 MB of telemetry: per step a heartbeat (system 255), a position and an attitude.
fn big_tlog() -> Vec<u8> {
    let mut out = Vec::with_capacity(100_000_100);
    let mut k = 0u64;
    while out.len() < 100_000_000 {
        let t = 1_700_000_000_000_000 + k * 20_000;
        let f32s = |v: [f32; 6]| -> Vec<u8> {
            let mut b = ((k * 20) as u32).to_le_bytes().to_vec();
            v.iter().for_each(|x| b.extend(x.to_le_bytes()));
            b
        };
        let x = k as f32 * 0.01;
        let recs = [
            frame(k as u8, 255, 0, 50, &[0, 0, 0, 0, 6, 8, 0, 0, 3]),
            frame(k as u8, 1, 32, 185, &f32s([x, -2.0, -10.0, 0.1, 0.0, 0.0])),
            frame(
                k as u8,
                1,
                30,
                39,
                &f32s([0.01, -0.02, 1.5 + x * 1e-3, 0.0, 0.0, 0.0]),
            ),
        ];
        for r in recs {
            out.extend(t.to_be_bytes());
            out.extend(r);
        }
        k += 1;
    }
    out
}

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

fn telemetry(c: &mut Criterion) {
    let log = big_tlog();
    let mut g = c.benchmark_group("tlog_100MB");
    g.sample_size(10);
    g.bench_function("flight", |b| {
        b.iter(|| {
            tlog::read_flight_bytes(black_box(&log), "big.tlog").map(|f| f.samples.position.len())
        })
    });
    g.finish();
}

criterion_group!(benches, dataflash, telemetry);
criterion_main!(benches);
