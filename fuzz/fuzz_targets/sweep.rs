//! Sweep files: arbitrary text parsed and checked as a sweep (relative paths resolve in a
//! folder that does not exist, so no file is read), then every point's coordinates and
//! overrides derived for the first and last points: an error or a sweep, no panic, and no
//! grid allocated beyond the sweep's limits.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let dir = std::path::Path::new("/nonexistent-fuzz-dir");
    let Ok(sweep) = tetherlyap_sweep::Sweep::from_toml(text, "fuzz.toml", dir) else {
        return;
    };
    let n = sweep.len();
    assert!(n >= 1 && n <= tetherlyap_sweep::MAX_POINTS);
    for i in [0, n / 2, n - 1] {
        assert_eq!(sweep.coordinates(i).len(), sweep.dims.len());
        assert_eq!(sweep.values(i).len(), sweep.axes.len());
        let _ = sweep.overrides(i);
    }
});
