//! Scenario TOML with `--set` overrides: the text, then up to four `KEY=VALUE` lines after
//! a line `---`. Checked and built (never simulated): an error or a scenario, no panic.
#![no_main]

/// The CLI's `--set` layer, the code the binary runs.
#[path = "../../crates/cli/src/overrides.rs"]
#[allow(dead_code)]
mod overrides;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    // Keep every allocation the scenario asks for under libFuzzer's memory limit.
    tetherlyap_numerics::limits::set(1e7, 2e8);
    let Ok(text) = std::str::from_utf8(data) else { return };
    let (file, overrides) = text.split_once("\n---\n").unwrap_or((text, ""));
    let sets: Vec<(String, String)> = overrides
        .lines()
        .take(4)
        .filter_map(|l| l.split_once('='))
        .map(|(k, v)| (k.trim().to_string(), v.trim().to_string()))
        .collect();
    let _ = overrides::from_toml(file, "fuzz.toml", &sets);
});
