//! The DataFlash reader against pymavlink's `DFReader` (2.4.x, PyPI) on a public ArduPlane
//! log (`../shared/data/dataflash/test.BIN`): every message and field equal, where each
//! reader stops, and the flight built from NKF1 and ATT against DFReader's values through
//! the closed-form change of frames. Skipped, saying why, where the log or pymavlink is
//! absent; under `CI=true` either missing fails.

use std::path::{Path, PathBuf};
use std::process::Command;
use tetherlyap_flightlog::dataflash::{Reader, Value, read_flight_bytes};

pub(crate) fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn ci() -> bool {
    std::env::var("CI").as_deref() == Ok("true")
}

/// The test log's bytes, or `None` (skipped) where it is absent.
fn test_bin() -> Option<Vec<u8>> {
    let p = root().join("../shared/data/dataflash/test.BIN");
    match std::fs::read(&p) {
        Ok(b) => Some(b),
        Err(e) => {
            assert!(!ci(), "{} is missing under CI: {e}", p.display());
            eprintln!("skipped: {} is absent ({e})", p.display());
            None
        }
    }
}

/// A Python with pymavlink: the CI's virtual environment, else `python3`.
pub(crate) fn python() -> Option<PathBuf> {
    let venv = root().join("target/py-venv/bin/python");
    for p in [venv, PathBuf::from("python3")] {
        let ok = Command::new(&p)
            .args(["-c", "import pymavlink.DFReader"])
            .output()
            .is_ok_and(|o| o.status.success());
        if ok {
            return Some(p);
        }
    }
    assert!(
        !ci(),
        "CI=true: pymavlink must be installed (.ci/run installs it in target/py-venv)"
    );
    eprintln!("skipped: no Python with pymavlink (pip install pymavlink==2.4.49)");
    None
}

/// Runs the peer script `tests/peers/{script}` with `args` under `py`; its stdout, or a
/// failure with its stderr.
pub(crate) fn run_peer(py: &Path, script: &str, args: &[&std::ffi::OsStr]) -> Vec<u8> {
    let out = Command::new(py)
        .arg(root().join("crates/flightlog/tests/peers").join(script))
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{script}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}

/// The test log's bytes and DFReader's dump of it (`tests/peers/dfreader_dump.py`), or
/// `None` (skipped, saying why).
fn test_bin_and_dump() -> Option<(Vec<u8>, String)> {
    let (bytes, py) = (test_bin()?, python()?);
    let bin = root().join("../shared/data/dataflash/test.BIN");
    let out = run_peer(&py, "dfreader_dump.py", &[bin.as_os_str()]);
    Some((bytes, String::from_utf8(out).unwrap()))
}

/// Undoes Python's `unicode_escape`.
fn unescape(s: &str) -> String {
    let mut out = String::new();
    let mut it = s.chars();
    while let Some(c) = it.next() {
        if c != '\\' {
            out.push(c);
            continue;
        }
        let hex = |it: &mut std::str::Chars<'_>, n: usize| {
            let h: String = it.take(n).collect();
            char::from_u32(u32::from_str_radix(&h, 16).unwrap()).unwrap()
        };
        match it.next() {
            Some('n') => out.push('\n'),
            Some('t') => out.push('\t'),
            Some('r') => out.push('\r'),
            Some('x') => out.push(hex(&mut it, 2)),
            Some('u') => out.push(hex(&mut it, 4)),
            Some('U') => out.push(hex(&mut it, 8)),
            Some(o) => out.push(o),
            None => out.push('\\'),
        }
    }
    out
}

/// Whether our value is DFReader's (`i:`, `f:`, `s:` or `a:` text).
fn same(ours: &Value, theirs: &str) -> bool {
    let (kind, text) = theirs.split_at(2);
    match (kind, ours) {
        ("i:", Value::Int(v)) => text.parse::<i128>() == Ok(i128::from(*v)),
        ("i:", Value::UInt(v)) => text.parse::<i128>() == Ok(i128::from(*v)),
        ("f:", Value::Float(v)) => {
            let t: f64 = match text {
                "nan" => f64::NAN,
                "inf" => f64::INFINITY,
                "-inf" => f64::NEG_INFINITY,
                x => x.parse().unwrap(),
            };
            t.to_bits() == v.to_bits() || (t.is_nan() && v.is_nan())
        }
        ("s:", Value::Str(v)) => unescape(text) == *v,
        ("a:", Value::Array(v)) => {
            let t: Vec<i16> = text.split(',').map(|x| x.parse().unwrap()).collect();
            t == *v
        }
        _ => false,
    }
}

#[test]
fn every_message_and_field_is_dfreaders() {
    let Some((bytes, dump)) = test_bin_and_dump() else {
        return;
    };
    let mut lines: Vec<&str> = dump.lines().collect();
    let end: usize = lines
        .pop()
        .unwrap()
        .strip_prefix("end ")
        .unwrap()
        .parse()
        .unwrap();
    let mut reader = Reader::new(&bytes);
    let ours: Vec<_> = reader.by_ref().collect();
    assert_eq!(ours.len(), lines.len(), "message counts");
    let mut fields = 0;
    for (i, (r, line)) in ours.iter().zip(&lines).enumerate() {
        let mut theirs = line.split('\t');
        assert_eq!(Some(r.name()), theirs.next(), "message {i}: type");
        let theirs: Vec<&str> = theirs.collect();
        assert_eq!(
            r.format.columns.len(),
            theirs.len(),
            "message {i} ({})",
            r.name()
        );
        for (j, t) in theirs.iter().enumerate() {
            let v = r.value(j).unwrap();
            assert!(
                same(&v, t),
                "message {i} ({}), field {}: ours {v:?}, DFReader {t}",
                r.name(),
                r.format.columns[j]
            );
            fields += 1;
        }
    }
    assert!(fields > 10_000, "{fields} fields compared");
    // Where each stops: at the cut last record, whose header we report and after whose
    // header DFReader's offset stands.
    let cut = reader.end.as_ref().expect("the log's last record is cut");
    assert_eq!(cut.offset as usize + 3, end, "{}", cut.what);
    assert_eq!(
        bytes.len() - end,
        21,
        "the 21 bytes of the cut record's body"
    );
    assert!(reader.skipped.is_empty(), "{:?}", reader.skipped);
    // Counts per type, as the data's notes give them.
    let count = |n: &str| ours.iter().filter(|r| r.name() == n).count();
    assert_eq!(
        [
            count("FMT"),
            count("PARM"),
            count("ATT"),
            count("NKF1"),
            count("POS")
        ],
        [132, 809, 24, 24, 23]
    );
}

#[test]
fn the_flight_is_nkf1_and_att_in_our_frames() {
    let Some((bytes, dump)) = test_bin_and_dump() else {
        return;
    };
    let num = |s: &str| s[2..].parse::<f64>().unwrap();
    let rows = |name: &str| -> Vec<Vec<f64>> {
        dump.lines()
            .filter(|l| l.split('\t').next() == Some(name))
            .map(|l| l.split('\t').skip(1).map(num).collect())
            .collect()
    };
    let f = read_flight_bytes(&bytes, "test.BIN").unwrap();
    assert_eq!((f.ekf.as_str(), f.attitude_from.as_str()), ("NKF1", "ATT"));
    assert!(f.core.is_none(), "this log's NKF1 has no core field");
    // NKF1: TimeUS,Roll,Pitch,Yaw,VN,VE,VD,dPD,PN,PE,PD,…; ours is (east, north, up).
    let nkf = rows("NKF1");
    assert_eq!(f.samples.position.len(), nkf.len());
    for ((t, p), r) in f.samples.position.iter().zip(&nkf) {
        assert_eq!(*t, r[0] * 1e-6);
        assert_eq!(*p, [r[9], r[8], -r[10]]);
    }
    // ATT: TimeUS,DesRoll,Roll,DesPitch,Pitch,DesYaw,Yaw,… in degrees, yaw clockwise from
    // north; ours: the same roll, the pitch negated, yaw 90° − yaw counter-clockwise from
    // east (to within a turn).
    let att = rows("ATT");
    assert_eq!(f.samples.attitude.len(), att.len());
    for ((t, a), r) in f.samples.attitude.iter().zip(&att) {
        assert_eq!(*t, r[0] * 1e-6);
        let want = [r[2], -r[4], 90.0 - r[6]].map(f64::to_radians);
        for k in 0..3 {
            let d = (a[k] - want[k]).rem_euclid(std::f64::consts::TAU);
            let d = d.min(std::f64::consts::TAU - d);
            assert!(d < 1e-9, "ATT at {t}: ours {a:?}, from DFReader {want:?}");
        }
    }
    assert!(
        f.samples.damage.is_none(),
        "a cut last record is not damage"
    );
    assert_eq!(f.end.map(|d| d.offset), Some(65512), "but it is noted");
}
