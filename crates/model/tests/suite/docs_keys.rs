//! The scenario key table of docs/formats.md is generated from the code
//! (`scenario::commented::key_table_markdown`, from `KEYS`, the list `tetherlyap preset`
//! prints, and `DEFAULTS`): the table between the markers must be exactly that. Run with
//! `TETHERLYAP_BLESS=1` to write it after changing a key. The documented defaults are
//! checked against the defaults the code applies.

use tetherlyap_model::scenario::ScenarioFile;
use tetherlyap_model::scenario::commented::{DEFAULTS, KEYS, default_value, key_table_markdown};
use tetherlyap_model::scenario::preset;

const BEGIN: &str = "<!-- generated: scenario keys (crates/model/tests/suite/docs_keys.rs) -->\n";
const END: &str = "<!-- end of generated scenario keys -->";

#[test]
fn the_scenario_key_table_in_the_docs_is_the_generated_one() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/formats.md");
    let text = std::fs::read_to_string(path).expect("docs/formats.md");
    let (Some(b), Some(e)) = (text.find(BEGIN), text.find(END)) else {
        panic!("docs/formats.md: no `{}` … `{END}` block", BEGIN.trim());
    };
    let table = key_table_markdown();
    let found = &text[b + BEGIN.len()..e];
    if found == table {
        return;
    }
    if std::env::var_os("TETHERLYAP_BLESS").is_some() {
        let new = format!("{}{BEGIN}{table}{}", &text[..b], &text[e..]);
        std::fs::write(path, new).expect("write docs/formats.md");
        return;
    }
    let first = found
        .lines()
        .zip(table.lines())
        .find(|(a, b)| a != b)
        .map(|(a, b)| format!("docs: {a}\ncode: {b}"))
        .unwrap_or_else(|| "(one is longer)".into());
    panic!(
        "docs/formats.md's scenario key table is not the code's; the first difference:\n{first}\n\
         rerun with TETHERLYAP_BLESS=1 to regenerate it"
    );
}

#[test]
fn every_default_names_a_key_and_every_key_is_listed_once() {
    for (k, _) in DEFAULTS {
        assert!(
            KEYS.iter().any(|e| e.0 == *k),
            "default for unknown key {k}"
        );
    }
    let mut keys: Vec<&str> = KEYS.iter().map(|e| e.0).collect();
    let n = keys.len();
    keys.sort();
    keys.dedup();
    assert_eq!(keys.len(), n, "a key listed twice");
    assert!(n >= 50, "{n} keys");
}

/// `paper-flight` as a TOML table with every optional table present (a lumped-mass cable,
/// turbulence, sensors), so that any key can be left out of it.
fn full_file() -> toml::Table {
    let f = preset::by_name("paper-flight").unwrap();
    let mut t: toml::Table = toml::from_str(&f.to_toml()).unwrap();
    t.insert(
        "tether".into(),
        toml::from_str::<toml::Table>(
            "model = \"lumped-mass\"\ndensity = 1000.0\nsection_area = 1e-5\nlength = 20.0\nstiffness = 2e3\nnodes = 4",
        )
        .unwrap()
        .into(),
    );
    let wind = t.entry("wind").or_insert(toml::Table::new().into());
    wind.as_table_mut().unwrap().insert(
        "dryden".into(),
        toml::from_str::<toml::Table>("w20 = 7.7").unwrap().into(),
    );
    t.insert("sensors".into(), toml::Table::new().into());
    t
}

/// The file a key's default is checked in: `paper-flight-winch` for the winch's keys (a
/// winch needs the elastic catenary), [`full_file`] with SITL's straight line for its
/// keys, [`full_file`] for the others.
fn file_for(key: &str) -> toml::Table {
    if key.starts_with("winch.") {
        let f = preset::by_name("paper-flight-winch").unwrap();
        toml::from_str(&f.to_toml()).unwrap()
    } else if key == "tether.spring_constant" || key == "tether.damping_constant" {
        let mut t = full_file();
        t.insert(
            "tether".into(),
            toml::from_str::<toml::Table>(
                "model = \"straight-line\"\ndensity = 1000.0\nsection_area = 1e-5\nlength = 20.0\nspring_constant = 100.0\ndamping_constant = 10.0",
            )
            .unwrap()
            .into(),
        );
        t
    } else {
        full_file()
    }
}

fn remove(t: &mut toml::Table, dotted: &str) {
    let mut parts: Vec<&str> = dotted.split('.').collect();
    let last = parts.pop().unwrap();
    let mut at = t;
    for p in parts {
        at = at.get_mut(p).and_then(|v| v.as_table_mut()).unwrap();
    }
    at.remove(last);
}

fn lookup(t: &toml::Table, dotted: &str) -> Option<toml::Value> {
    let mut v = toml::Value::Table(t.clone());
    for p in dotted.split('.') {
        v = v.as_table()?.get(p)?.clone();
    }
    Some(v)
}

fn insert(t: &mut toml::Table, dotted: &str, v: toml::Value) {
    let mut parts: Vec<&str> = dotted.split('.').collect();
    let last = parts.pop().unwrap();
    let mut at = t;
    for p in parts {
        at = at.get_mut(p).and_then(|v| v.as_table_mut()).unwrap();
    }
    at.insert(last.into(), v);
}

/// The scenario the code builds from `t` (its `Debug` text: every value it holds).
fn built(t: &toml::Table, what: &str) -> String {
    let f: ScenarioFile = toml::from_str(&toml::to_string(t).unwrap())
        .unwrap_or_else(|e| panic!("{what}: refused: {e}"));
    let s = f
        .build("test")
        .unwrap_or_else(|e| panic!("{what}: not built: {e}"));
    format!("{s:?}")
}

#[test]
fn the_documented_defaults_are_the_codes() {
    let mut checked = 0;
    for (key, text) in DEFAULTS {
        let Some(documented) = default_value(text) else {
            // Words (a default that depends on other keys): nothing to compare.
            continue;
        };
        let mut t = file_for(key);
        remove(&mut t, key);
        let text_without = toml::to_string(&t).unwrap();
        let parsed: ScenarioFile = toml::from_str(&text_without)
            .unwrap_or_else(|e| panic!("{key} left out is refused: {e}"));
        let back: toml::Table = toml::from_str(&parsed.to_toml()).unwrap();
        match lookup(&back, key) {
            // A default the file reader fills in: read back.
            Some(applied) => assert_eq!(applied, documented, "{key}: documented default {text}"),
            // A default the model applies (an option left empty): the scenario built
            // without the key is the one built with the documented value written out.
            None => {
                let mut with = file_for(key);
                insert(&mut with, key, documented.clone());
                assert_eq!(
                    built(&t, key),
                    built(&with, key),
                    "{key}: documented default {text} is not what the code applies"
                );
                // And a different value builds a different scenario (the key is read).
                if let Some(other) = perturbed(&documented) {
                    insert(&mut with, key, other);
                    assert_ne!(built(&t, key), built(&with, key), "{key}: not read");
                }
            }
        }
        checked += 1;
    }
    assert!(checked >= 20, "{checked} defaults checked");
}

/// The test can fail: a wrong documented default is caught.
#[test]
fn a_wrong_default_would_be_seen() {
    let mut t = full_file();
    remove(&mut t, "tether.damping_ratio");
    let parsed: ScenarioFile = toml::from_str(&toml::to_string(&t).unwrap()).unwrap();
    let back: toml::Table = toml::from_str(&parsed.to_toml()).unwrap();
    assert_ne!(lookup(&back, "tether.damping_ratio"), default_value("0.31"));
    assert_eq!(lookup(&back, "tether.damping_ratio"), default_value("0.3"));
}

/// A nearby valid value of the same shape (numbers scaled up by 10 %; `rk4` → `sdirk2`).
fn perturbed(v: &toml::Value) -> Option<toml::Value> {
    Some(match v {
        toml::Value::Float(x) => toml::Value::Float(if *x == 0.0 { 0.1 } else { x * 1.1 }),
        toml::Value::Array(a) => {
            toml::Value::Array(a.iter().map(|x| perturbed(x).unwrap()).collect())
        }
        toml::Value::String(s) if s == "rk4" => toml::Value::String("sdirk2".into()),
        _ => return None,
    })
}
