//! The sweep folder as a library: rows appended and read back exactly, a line cut short
//! by a kill dropped, a row of another sweep reported and not used, a second writer of
//! the same row file refused naming the first, and another sweep's folder refused
//! unless restarting.

use std::path::PathBuf;
use tetherlyap_sweep::store::{self, Appender, Lock, Meta, StoreError};
use tetherlyap_sweep::{Sweep, compute_for, evaluate};

const SWEEP: &str = r#"
[base]
system = "logistic"
compute = "lyap"
set = { "lyap.time" = 2000, "lyap.transient" = 100 }

[[axis]]
key = "r"
values = [3.5, 3.9, 4.0]
"#;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("tetherlyap-store-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn rows_round_trip_and_damage_is_dropped_or_reported() {
    let dir = scratch("rows");
    let sweep = Sweep::from_toml(SWEEP, "store.toml", &dir).unwrap();
    let compute = compute_for(&sweep).unwrap();
    let meta = Meta::new(&sweep, compute.columns(), &dir.join("store.toml"));
    store::prepare(&dir, &meta, false, None).unwrap();
    let rows_file = dir.join("rows.csv");
    let lock = Lock::take(&rows_file).unwrap();
    // A second writer of the same file is refused, naming the lock.
    match Lock::take(&rows_file) {
        Err(StoreError::Locked { rows, .. }) => assert_eq!(rows, rows_file),
        other => panic!("expected Locked, got {:?}", other.err()),
    }
    let mut out = Appender::open(&rows_file, &meta, None).unwrap();
    let computed: Vec<_> = (0..2)
        .map(|i| evaluate(&sweep, compute.as_ref(), i))
        .collect();
    for row in &computed {
        out.push(row).unwrap();
    }
    drop(out);
    drop(lock);
    // A kill mid-write leaves a cut line; another sweep's row is appended by hand.
    let mut text = std::fs::read_to_string(&rows_file).unwrap();
    let foreign = text
        .lines()
        .nth(1)
        .unwrap()
        .replace(&meta.hash, "0123456789abcdef");
    text.push_str(&foreign);
    text.push('\n');
    text.push_str("2,4,ok,,0.69");
    std::fs::write(&rows_file, text).unwrap();
    let (rows, invalid) = store::read_rows(&meta, std::slice::from_ref(&rows_file)).unwrap();
    assert_eq!(rows.keys().copied().collect::<Vec<_>>(), vec![0, 1]);
    assert_eq!(invalid.len(), 1, "{invalid:?}");
    assert!(
        invalid[0].reason.contains("another sweep"),
        "{}",
        invalid[0]
    );
    assert_eq!(invalid[0].line, 4);
    // What was read back is what was computed, to the last bit.
    for row in &computed {
        let rec = &rows[&row.index];
        // index, r, status, error, then lambda1.
        let lambda: f64 = rec[4].parse().unwrap();
        assert_eq!(lambda.to_bits(), row.quantities[0].to_bits());
    }
    // Another sweep in the same folder: refused, unless restarting.
    let other = Sweep::from_toml(&SWEEP.replace("4.0]", "3.99]"), "store.toml", &dir).unwrap();
    let meta2 = Meta::new(&other, compute.columns(), &dir.join("store.toml"));
    assert!(matches!(
        store::prepare(&dir, &meta2, false, None),
        Err(StoreError::OtherSweep { .. })
    ));
    store::prepare(&dir, &meta2, true, None).unwrap();
    assert!(store::row_files(&dir).is_empty());
    // A folder without metadata is no sweep folder.
    let empty = scratch("empty");
    assert!(matches!(
        store::read_meta(&empty),
        Err(StoreError::NotASweepFolder { .. })
    ));
    std::fs::remove_dir_all(&dir).ok();
    std::fs::remove_dir_all(&empty).ok();
}

#[test]
fn a_row_read_back_is_the_row_written() {
    let dir = scratch("row-of");
    let sweep = Sweep::from_toml(SWEEP, "store.toml", &dir).unwrap();
    let compute = compute_for(&sweep).unwrap();
    let meta = Meta::new(&sweep, compute.columns(), &dir.join("store.toml"));
    store::prepare(&dir, &meta, false, None).unwrap();
    let path = dir.join("rows.csv");
    let mut out = Appender::open(&path, &meta, None).unwrap();
    let row = evaluate(&sweep, compute.as_ref(), 2);
    out.push(&row).unwrap();
    drop(out);
    let (rows, _) = store::read_rows(&meta, std::slice::from_ref(&path)).unwrap();
    let back = store::row_of(&meta, &rows[&2]);
    assert_eq!(back.index, row.index);
    // A number's type is not in the CSV: `4.0` is written `4` and reads back as 4.
    let number = |v: &toml::Value| v.as_float().or(v.as_integer().map(|i| i as f64));
    for (a, b) in back.values.iter().zip(&row.values) {
        assert_eq!(number(a), number(b), "{a} {b}");
    }
    assert_eq!(back.status, row.status);
    for (a, b) in back.quantities.iter().zip(&row.quantities) {
        assert!(
            a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
            "{a} {b}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}
