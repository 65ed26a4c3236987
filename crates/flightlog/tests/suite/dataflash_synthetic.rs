//! DataFlash logs written here, for what the public test log lacks: every format
//! character, `XKF1` from two EKF cores with the primary marked in `XKF4`, `FMTU` with
//! `UNIT` and `MULT`, the current `ATT` layout, a `TETH` message; and hostile input:
//! garbage between records, a cut last record, a redefined format, absurd lengths, a
//! format character not known, random damage, a log without the EKF's position.

use tetherlyap_flightlog::dataflash::{Reader, Value, read_flight_bytes, sniff};

/// A log being written.
#[derive(Default, Clone)]
struct Log(Vec<u8>);

fn text<const N: usize>(s: &str) -> [u8; N] {
    let mut b = [0u8; N];
    b[..s.len()].copy_from_slice(s.as_bytes());
    b
}

impl Log {
    fn fmt(&mut self, id: u8, len: u8, name: &str, chars: &str, columns: &str) {
        self.0.extend([0xA3, 0x95, 128, id, len]);
        self.0.extend(text::<4>(name));
        self.0.extend(text::<16>(chars));
        self.0.extend(text::<64>(columns));
    }
    fn rec(&mut self, id: u8, body: &[u8]) {
        self.0.extend([0xA3, 0x95, id]);
        self.0.extend(body);
    }
}

/// A record body built field by field (little-endian).
#[derive(Default)]
struct Body(Vec<u8>);

impl Body {
    fn q(mut self, v: u64) -> Self {
        self.0.extend(v.to_le_bytes());
        self
    }
    fn b(mut self, v: u8) -> Self {
        self.0.push(v);
        self
    }
    fn c(mut self, v: i16) -> Self {
        self.0.extend(v.to_le_bytes());
        self
    }
    fn cu(mut self, v: u16) -> Self {
        self.0.extend(v.to_le_bytes());
        self
    }
    fn f(mut self, v: f32) -> Self {
        self.0.extend(v.to_le_bytes());
        self
    }
    fn d(mut self, v: f64) -> Self {
        self.0.extend(v.to_le_bytes());
        self
    }
    fn e(mut self, v: i32) -> Self {
        self.0.extend(v.to_le_bytes());
        self
    }
    fn raw(mut self, v: &[u8]) -> Self {
        self.0.extend(v);
        self
    }
}

const XKF1: &str = "QBccCfffffffccce";
const XKF1_COLS: &str = "TimeUS,C,Roll,Pitch,Yaw,VN,VE,VD,dPD,PN,PE,PD,GX,GY,GZ,OH";

/// An XKF1 body: core `c` at `t_us`, position NED and angles in centidegrees.
fn xkf1(t_us: u64, c: u8, ned: [f32; 3], cdeg: [i16; 2], yaw_cdeg: u16) -> Vec<u8> {
    Body::default()
        .q(t_us)
        .b(c)
        .c(cdeg[0])
        .c(cdeg[1])
        .cu(yaw_cdeg)
        .f(0.0)
        .f(0.0)
        .f(0.0)
        .f(0.0)
        .f(ned[0])
        .f(ned[1])
        .f(ned[2])
        .c(0)
        .c(0)
        .c(0)
        .e(0)
        .0
}

/// A log of two cores' XKF1 for 2 s at 10 Hz, core 1 displaced by 100 m north; with an
/// XKF4 marking `primary` if given.
fn two_cores(primary: Option<u8>) -> Log {
    let mut log = Log::default();
    log.fmt(200, 3 + 8 + 1 + 6 + 28 + 10, "XKF1", XKF1, XKF1_COLS);
    log.fmt(201, 3 + 8 + 1 + 1, "XKF4", "QBB", "TimeUS,C,PI");
    if let Some(pi) = primary {
        log.rec(201, &Body::default().q(0).b(0).b(pi).0);
    }
    for k in 0..20u64 {
        for c in 0..2u8 {
            let north = 1.0 + 100.0 * f32::from(c);
            log.rec(
                200,
                &xkf1(k * 100_000, c, [north, 2.0, -3.0], [500, -1000], 3000),
            );
        }
    }
    log
}

#[test]
fn every_format_character_decodes() {
    let chars = "abBhHiIqQfdgcCeELMnNZ";
    let cols: Vec<String> = (0..chars.len()).map(|i| format!("f{i}")).collect();
    let arr: Vec<u8> = (0..32i16)
        .flat_map(|i| (i * 100 - 1000).to_le_bytes())
        .collect();
    let body = Body::default()
        .raw(&arr)
        .raw(&(-5i8).to_le_bytes())
        .b(250)
        .c(-30000)
        .cu(60000)
        .e(-2_000_000_000)
        .raw(&4_000_000_000u32.to_le_bytes())
        .raw(&(-9_000_000_000_000i64).to_le_bytes())
        .q(18_000_000_000_000_000_000)
        .f(1.5)
        .d(-2.25e300)
        .cu(0x3555) // g: 0.333251953125 in binary16
        .c(-1234) // c: −12.34
        .cu(65535) // C: 655.35
        .e(-123_456) // e: −1234.56
        .raw(&4_000_000_000u32.to_le_bytes()) // E: 40000000
        .e(-353_621_234) // L: −35.3621234°
        .raw(&(-3i8).to_le_bytes()) // M
        .raw(b"ABCD")
        .raw(&text::<16>("sixteen chars"))
        .raw(&text::<64>("a message"))
        .0;
    // A format holds at most 16 characters: two formats, split where their bodies split.
    let split = 64 + 1 + 1 + 2 + 2 + 4 + 4 + 8 + 8 + 4;
    let mut log = Log::default();
    log.fmt(
        90,
        (3 + split) as u8,
        "AL1",
        &chars[..10],
        &cols[..10].join(","),
    );
    log.fmt(
        91,
        (3 + body.len() - split) as u8,
        "AL2",
        &chars[10..],
        &cols[10..].join(","),
    );
    log.rec(90, &body[..split]);
    log.rec(91, &body[split..]);
    let recs: Vec<_> = Reader::new(&log.0).collect();
    assert_eq!(recs.len(), 4);
    let v: Vec<Value> = (0..10)
        .map(|i| recs[2].value(i).unwrap())
        .chain((0..11).map(|i| recs[3].value(i).unwrap()))
        .collect();
    assert_eq!(recs[3].value(11), None, "past the last field");
    assert_eq!(
        v[0],
        Value::Array((0..32).map(|i| i * 100 - 1000).collect())
    );
    assert_eq!(v[1], Value::Int(-5));
    assert_eq!(v[2], Value::UInt(250));
    assert_eq!(v[3], Value::Int(-30000));
    assert_eq!(v[4], Value::UInt(60000));
    assert_eq!(v[5], Value::Int(-2_000_000_000));
    assert_eq!(v[6], Value::UInt(4_000_000_000));
    assert_eq!(v[7], Value::Int(-9_000_000_000_000));
    assert_eq!(v[8], Value::UInt(18_000_000_000_000_000_000));
    assert_eq!(v[9], Value::Float(1.5));
    assert_eq!(v[10], Value::Float(-2.25e300));
    assert_eq!(v[11], Value::Float(0.333_251_953_125));
    // The scaled ones divide by the multiplier's inverse, as pymavlink does.
    assert_eq!(v[12], Value::Float(-1234.0 / 100.0));
    assert_eq!(v[13], Value::Float(655.35));
    assert_eq!(v[14], Value::Float(-1234.56));
    assert_eq!(v[15], Value::Float(40_000_000.0));
    assert_eq!(v[16], Value::Float(-353_621_234.0 / (1.0 / 1e-7)));
    assert!((v[16].as_f64().unwrap() + 35.362_123_4).abs() < 1e-12);
    assert_eq!(v[17], Value::Int(-3));
    assert_eq!(v[18], Value::Str("ABCD".into()));
    assert_eq!(v[19], Value::Str("sixteen chars".into()));
    assert_eq!(v[20], Value::Str("a message".into()));
}

#[test]
fn the_primary_core_is_the_one_xkf4_marks_else_core_0() {
    for (primary, core, why, north) in [
        (Some(1), 1, "primary by XKF4.PI", 101.0),
        (None, 0, "core 0: no primary marked", 1.0),
        (Some(7), 0, "core 0: XKF4.PI = 7 names no core of XKF1", 1.0),
    ] {
        let f = read_flight_bytes(&two_cores(primary).0, "two.bin").unwrap();
        assert_eq!(f.core, Some((core, why.to_string())));
        assert_eq!(f.ekf, "XKF1");
        assert_eq!(f.attitude_from, "XKF1", "no ATT: the EKF's angles");
        assert_eq!(f.samples.position.len(), 20, "one core's records");
        for (k, (t, p)) in f.samples.position.iter().enumerate() {
            assert!((t - k as f64 * 0.1).abs() < 1e-12);
            assert_eq!(*p, [2.0, north, 3.0], "east, north, up");
        }
        // Roll 5°, pitch −10° (nose down), yaw 30° east of north.
        let [r, p, y] = f.samples.attitude[0].1;
        let d = f64::to_radians;
        assert!((r - d(5.0)).abs() < 1e-12 && (p - d(10.0)).abs() < 1e-12);
        assert!((y - d(60.0)).abs() < 1e-12, "{y}");
    }
}

#[test]
fn att_in_its_current_layout_and_a_tether_message() {
    let mut log = two_cores(Some(0));
    log.fmt(
        202,
        3 + 8 + 8 + 8 + 1,
        "ATT",
        "QccccCCCCB",
        "TimeUS,DesRoll,Roll,DesPitch,Pitch,DesYaw,Yaw,ErrRP,ErrYaw,AEKF",
    );
    log.fmt(203, 3 + 8 + 16, "TETH", "Qffff", "TimeUS,Len,VFN,VFE,VFD");
    for k in 0..5u64 {
        let att = Body::default()
            .q(k * 400_000)
            .c(0)
            .c(-250)
            .c(0)
            .c(1500)
            .cu(0)
            .cu(35_950)
            .cu(0)
            .cu(0)
            .b(3)
            .0;
        log.rec(202, &att);
        let teth = Body::default()
            .q(k * 400_000)
            .f(10.0 + k as f32)
            .f(1.0)
            .f(-2.0)
            .f(30.0)
            .0;
        log.rec(203, &teth);
    }
    let f = read_flight_bytes(&log.0, "att.bin").unwrap();
    assert_eq!(f.attitude_from, "ATT");
    assert_eq!(f.samples.attitude.len(), 5);
    let [r, p, y] = f.samples.attitude[1].1;
    let d = f64::to_radians;
    // Roll −2.5°, pitch 15° up (ours −15°), yaw 359.5° (ours 90.5°, within a turn).
    assert!((r - d(-2.5)).abs() < 1e-12 && (p - d(-15.0)).abs() < 1e-12);
    assert!(
        ((y - d(90.5)).rem_euclid(std::f64::consts::TAU))
            .min(std::f64::consts::TAU - (y - d(90.5)).rem_euclid(std::f64::consts::TAU))
            < 1e-9,
        "{y}"
    );
    let teth = f.tether.expect("TETH");
    let (cols, rows) = (teth.columns, teth.records);
    assert_eq!(cols, ["Len", "VFN", "VFE", "VFD"]);
    assert_eq!(rows.len(), 5);
    assert_eq!(rows[3], (1.2, vec![13.0, 1.0, -2.0, 30.0]));
}

#[test]
fn units_come_from_fmtu_unit_and_mult() {
    let mut log = Log::default();
    log.fmt(10, 3 + 8 + 1 + 64, "UNIT", "QbZ", "TimeUS,Id,Label");
    log.fmt(11, 3 + 8 + 1 + 8, "MULT", "Qbd", "TimeUS,Id,Mult");
    log.fmt(
        12,
        3 + 8 + 1 + 16 + 16,
        "FMTU",
        "QBNN",
        "TimeUS,FmtType,UnitIds,MultIds",
    );
    log.fmt(13, 3 + 8 + 4 + 2, "BARO", "Qfh", "TimeUS,Alt,Temp");
    for (id, label) in [(b's', "s"), (b'm', "m"), (b'O', "degC")] {
        log.rec(10, &Body::default().q(0).b(id).raw(&text::<64>(label)).0);
    }
    for (id, m) in [(b'F', 1e-6), (b'0', 1.0), (b'B', 1e-2)] {
        log.rec(11, &Body::default().q(0).b(id).d(m).0);
    }
    log.rec(
        12,
        &Body::default()
            .q(0)
            .b(13)
            .raw(&text::<16>("smO"))
            .raw(&text::<16>("F0B"))
            .0,
    );
    log.rec(
        13,
        &Body::default().q(5).f(12.5).raw(&2512i16.to_le_bytes()).0,
    );
    let mut reader = Reader::new(&log.0);
    let recs: Vec<_> = reader.by_ref().collect();
    let baro = reader.format(13).unwrap();
    assert_eq!(baro.units, ["µs", "m", "cdegC"]);
    // A multiplier from FMTU names the unit; it does not rescale (as pymavlink).
    assert_eq!(recs.last().unwrap().get("Temp"), Some(Value::Int(2512)));
}

/// The records of `bytes` as (name, body) pairs.
fn records(bytes: &[u8]) -> Vec<(String, Vec<u8>)> {
    Reader::new(bytes)
        .map(|r| (r.name().to_string(), r.body.to_vec()))
        .collect()
}

#[test]
fn garbage_between_records_is_skipped_and_noted() {
    let clean = two_cores(Some(1));
    let want = records(&clean.0);
    // Garbage after every 7th record: stray bytes, a header of an unknown type, a lone 0xA3.
    let mut dirty = Vec::new();
    let mut n = 0;
    for r in Reader::new(&clean.0) {
        let end = r.offset + 3 + r.body.len();
        dirty.extend(&clean.0[r.offset..end]);
        n += 1;
        if n % 7 == 0 {
            dirty.extend([0x00, 0xA3, 0x95, 0xEE, 0x12, 0xA3, 0x42]);
        }
    }
    let mut reader = Reader::new(&dirty);
    let got: Vec<_> = reader
        .by_ref()
        .map(|r| (r.name().to_string(), r.body.to_vec()))
        .collect();
    assert_eq!(got, want);
    assert_eq!(reader.skipped_count, n / 7);
    assert_eq!(reader.skipped_bytes, 7 * (n / 7));
    assert!(
        reader.skipped[0].what.contains("7 bytes"),
        "{}",
        reader.skipped[0].what
    );
    assert!(reader.end.is_none());
    let f = read_flight_bytes(&dirty, "dirty.bin").unwrap();
    assert_eq!(f.samples.position.len(), 20);
    assert_eq!(f.samples.skipped.len(), n / 7);
}

#[test]
fn a_cut_last_record_ends_the_log_and_keeps_the_rest() {
    let log = two_cores(None);
    let all = records(&log.0);
    for cut in 1..55 {
        let bytes = &log.0[..log.0.len() - cut];
        let mut reader = Reader::new(bytes);
        let got: Vec<_> = reader
            .by_ref()
            .map(|r| (r.name().to_string(), r.body.to_vec()))
            .collect();
        assert_eq!(got[..], all[..all.len() - 1], "cut {cut}");
        if cut < 47 {
            let end = reader.end.expect("noted");
            assert!(
                end.what.contains("XKF1") && end.what.contains("cut"),
                "{}",
                end.what
            );
        }
    }
}

#[test]
fn a_redefined_format_reads_on_in_its_new_layout() {
    let mut log = Log::default();
    log.fmt(50, 3 + 8 + 4, "VAL", "Qf", "TimeUS,V");
    log.rec(50, &Body::default().q(1).f(2.5).0);
    log.fmt(50, 3 + 8 + 8, "VAL", "Qd", "TimeUS,V");
    log.rec(50, &Body::default().q(2).d(-7.25).0);
    let recs: Vec<_> = Reader::new(&log.0).filter(|r| r.name() == "VAL").collect();
    assert_eq!(recs.len(), 2);
    assert_eq!(recs[0].get("V"), Some(Value::Float(2.5)));
    assert_eq!(recs[1].get("V"), Some(Value::Float(-7.25)));
}

#[test]
fn absurd_lengths_and_unknown_characters_are_skipped_with_a_note() {
    let mut log = Log::default();
    log.fmt(60, 2, "TINY", "Q", "TimeUS"); // shorter than its header
    log.fmt(61, 100, "LONG", "Qf", "TimeUS,V"); // its fields take 15 of 100 bytes
    log.fmt(62, 12, "WHAT", "Qw", "TimeUS,W"); // `w` is not a format character
    log.fmt(63, 3 + 8, "OK", "Q", "TimeUS");
    log.rec(60, &[]);
    log.rec(61, &[0u8; 97]);
    log.rec(62, &[0u8; 9]);
    log.rec(63, &Body::default().q(42).0);
    // Enough of a tail that the bad records are not in the last 528 bytes.
    for k in 0..60 {
        log.rec(63, &Body::default().q(k).0);
    }
    let mut reader = Reader::new(&log.0);
    let names: Vec<String> = reader.by_ref().map(|r| r.name().to_string()).collect();
    assert_eq!(names.iter().filter(|n| *n == "OK").count(), 61);
    assert!(
        !names
            .iter()
            .any(|n| n == "TINY" || n == "LONG" || n == "WHAT")
    );
    let notes: Vec<&str> = reader.skipped.iter().map(|d| d.what.as_str()).collect();
    assert!(
        notes.iter().any(|w| w.contains("format character `w`")),
        "{notes:?}"
    );
    assert!(
        notes
            .iter()
            .any(|w| w.contains("a LONG record of 100 bytes")),
        "{notes:?}"
    );
    assert!(
        notes.iter().any(|w| w.contains("a TINY record of 2 bytes")),
        "{notes:?}"
    );
}

#[test]
fn a_log_without_the_ekf_position_is_an_error_naming_it() {
    let mut log = Log::default();
    log.fmt(13, 3 + 8 + 4, "BARO", "Qf", "TimeUS,Alt");
    log.rec(13, &Body::default().q(5).f(12.5).0);
    let e = read_flight_bytes(&log.0, "baro.bin")
        .unwrap_err()
        .to_string();
    assert!(e.contains("baro.bin") && e.contains("XKF1 or NKF1"), "{e}");
    let e = read_flight_bytes(b"", "empty.bin").unwrap_err().to_string();
    assert!(e.contains("XKF1 or NKF1"), "{e}");
    assert!(sniff(&log.0) && !sniff(b"ULog\x01\x12\x35") && !sniff(b""));
}

#[test]
fn random_damage_never_panics_and_keeps_the_undamaged_records() {
    let log = two_cores(Some(1));
    let mut state = 0x2545_F491_4F6C_DD1Du64;
    let mut rand = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    for _ in 0..3000 {
        let mut b = log.0.clone();
        for _ in 0..1 + rand() % 8 {
            let i = (rand() as usize) % b.len();
            match rand() % 3 {
                0 => b[i] = rand() as u8,
                1 => {
                    b.remove(i);
                }
                _ => b.insert(i, rand() as u8),
            }
        }
        let n = Reader::new(&b).count();
        assert!(n <= b.len() / 3);
        let _ = read_flight_bytes(&b, "damaged.bin");
    }
}
