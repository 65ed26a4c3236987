//! The `.tlog` reader on telemetry written by pymavlink's own encoders (v1 and v2 frames
//! alternating, with a ground station's heartbeats mixed in): every ATTITUDE,
//! LOCAL_POSITION_NED, ODOMETRY and GLOBAL_POSITION_INT read back to the encoded values
//! in our frames; corrupted bytes and bad CRCs skipped and counted. Skipped, saying why,
//! without a Python with pymavlink; under `CI=true` that fails.

use crate::dataflash_pymavlink::{python, run_peer};
use tetherlyap_flightlog::LogFormat;
use tetherlyap_flightlog::tlog::{TlogFlight, read_flight_bytes};

/// The encoded values: the message's name, its record time (µs), its fields.
type Rows = Vec<(String, u64, Vec<f64>)>;

/// Writes a log in `mode`; returns its bytes and the encoded values by message. Each call
/// writes its own file: tests run in parallel, and two writing one path would read each
/// other's half-written log.
fn written(mode: &str) -> Option<(Vec<u8>, Rows)> {
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let py = python()?;
    let dir = std::env::temp_dir().join(format!("tetherlyap-tlog-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let call = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let path = dir.join(format!("{mode}-{call}.tlog"));
    let out = run_peer(
        &py,
        "tlog_write.py",
        &[path.as_os_str(), std::ffi::OsStr::new(mode)],
    );
    assert_eq!(
        LogFormat::detect(&path),
        LogFormat::Tlog,
        "told by its content"
    );
    let lines = String::from_utf8(out).unwrap();
    let rows = lines
        .lines()
        .map(|l| {
            let mut f = l.split('\t');
            let name = f.next().unwrap().to_string();
            let t = f.next().unwrap().parse().unwrap();
            (name, t, f.map(|v| v.parse().unwrap()).collect())
        })
        .collect();
    Some((std::fs::read(&path).unwrap(), rows))
}

fn of<'a>(
    rows: &'a [(String, u64, Vec<f64>)],
    name: &'a str,
) -> impl Iterator<Item = &'a (String, u64, Vec<f64>)> {
    rows.iter().filter(move |r| r.0 == name)
}

/// Our angles from ATTITUDE's in closed form: the same roll, the pitch negated, π/2 − yaw.
fn check_attitude(f: &TlogFlight, rows: &[(String, u64, Vec<f64>)]) {
    let want: Vec<_> = of(rows, "ATT").collect();
    assert_eq!(f.samples.attitude.len(), want.len());
    for ((t, a), (_, tu, v)) in f.samples.attitude.iter().zip(want) {
        assert_eq!(*t, *tu as f64 * 1e-6);
        let w = [v[0], -v[1], std::f64::consts::FRAC_PI_2 - v[2]];
        for k in 0..3 {
            let d = (a[k] - w[k]).rem_euclid(std::f64::consts::TAU);
            assert!(d.min(std::f64::consts::TAU - d) < 1e-12, "{a:?} vs {w:?}");
        }
    }
}

#[test]
fn local_positions_and_attitudes_read_back_from_v1_and_v2_frames() {
    let Some((bytes, rows)) = written("local") else {
        return;
    };
    let f = read_flight_bytes(&bytes, "local.tlog").unwrap();
    assert_eq!(
        (f.position_from, f.attitude_from),
        ("LOCAL_POSITION_NED", "ATTITUDE")
    );
    assert_eq!(
        f.vehicle,
        Some((1, 1)),
        "the ground station's heartbeats are not the vehicle"
    );
    assert_eq!(f.bad_crc, 0);
    let want: Vec<_> = of(&rows, "POS").collect();
    assert_eq!(f.samples.position.len(), 50);
    for ((t, p), (_, tu, v)) in f.samples.position.iter().zip(want) {
        assert_eq!(*t, *tu as f64 * 1e-6);
        assert_eq!(*p, [v[1], v[0], -v[2]], "east, north, up");
    }
    check_attitude(&f, &rows);
}

#[test]
fn odometry_and_global_fixes_make_the_flight_without_local_positions() {
    let Some((bytes, rows)) = written("odometry") else {
        return;
    };
    let f = read_flight_bytes(&bytes, "odometry.tlog").unwrap();
    assert_eq!((f.position_from, f.attitude_from), ("ODOMETRY", "ODOMETRY"));
    for ((_, p), (_, _, v)) in f.samples.position.iter().zip(of(&rows, "ODO")) {
        assert_eq!(*p, [v[1], v[0], -v[2]]);
    }
    for ((_, a), (_, _, v)) in f.samples.attitude.iter().zip(of(&rows, "ODO")) {
        assert!(
            (a[0] - v[3]).abs() < 1e-6 && a[1].abs() < 1e-6,
            "{a:?} roll {}",
            v[3]
        );
    }
    let Some((bytes, rows)) = written("global") else {
        return;
    };
    let f = read_flight_bytes(&bytes, "global.tlog").unwrap();
    assert_eq!(f.position_from, "GLOBAL_POSITION_INT");
    let fixes: Vec<_> = of(&rows, "FIX").collect();
    let (lat0, lon0, up0) = (fixes[0].2[0], fixes[0].2[1], fixes[0].2[2]);
    assert_eq!(
        f.samples.position[0].1,
        [0.0, 0.0, 0.0],
        "the first fix is the origin"
    );
    // Against a sphere of the mean radius: within half a percent, the up exact.
    let r = 6_371_000.0;
    for ((_, p), (_, _, v)) in f.samples.position.iter().zip(&fixes).skip(1) {
        let north = r * (v[0] - lat0).to_radians();
        let east = r * lat0.to_radians().cos() * (v[1] - lon0).to_radians();
        assert!(
            (p[1] - north).abs() <= 5e-3 * north.abs(),
            "{p:?} vs {north}"
        );
        assert!((p[0] - east).abs() <= 5e-3 * east.abs(), "{p:?} vs {east}");
        assert!((p[2] - (v[2] - up0)).abs() < 1e-9);
    }
    check_attitude(&f, &rows);
}

#[test]
fn corrupted_bytes_and_bad_crcs_are_skipped_and_counted() {
    let Some((bytes, rows)) = written("local") else {
        return;
    };
    // The frames' offsets: each record is an 8-byte time and a frame.
    let mut starts = Vec::new();
    let mut p = 0;
    while p < bytes.len() {
        starts.push(p);
        let n = match bytes[p + 8] {
            0xFE => 8 + 6 + usize::from(bytes[p + 9]) + 2,
            _ => 8 + 10 + usize::from(bytes[p + 9]) + 2,
        };
        p += n;
    }
    assert_eq!(
        starts.len(),
        150,
        "a heartbeat, a position and an attitude per step"
    );
    // A flipped payload byte in the 3rd attitude (record 8) fails its CRC.
    let mut bad = bytes.clone();
    bad[starts[8] + 8 + 12] ^= 0x40;
    // Garbage between records 20 and 21, and a cut last record.
    let mut dirty = bad[..starts[21]].to_vec();
    dirty.extend(b"\xfe\x05garbage\xfd\x01");
    dirty.extend(&bad[starts[21]..bad.len() - 5]);
    let f = read_flight_bytes(&dirty, "dirty.tlog").unwrap();
    assert_eq!(f.bad_crc, 1);
    assert_eq!(
        f.samples.attitude.len(),
        48,
        "one failed its CRC, the last was cut"
    );
    assert_eq!(f.samples.position.len(), 50);
    assert!(!f.samples.skipped.is_empty());
    let att: Vec<_> = of(&rows, "ATT").collect();
    assert_eq!(
        f.samples.attitude[2].0,
        att[3].1 as f64 * 1e-6,
        "the bad one is gone"
    );
    // Nothing but garbage: an error naming what a flight needs.
    let e = read_flight_bytes(b"\x00\x01\x02 not a log", "x.tlog")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("x.tlog") && e.contains("LOCAL_POSITION_NED"),
        "{e}"
    );
}
