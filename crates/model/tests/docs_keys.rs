//! The scenario key table of docs/formats.md against the code's own list of keys
//! (`scenario::commented::KEYS`, which `tetherlyap preset` prints): a key documented but
//! not read, or read but not documented, fails here. A table row names keys as
//! `` `a.b`, `.c` `` (`.c` shares `a.b`'s table) or `` `[[phase]]` `name` `` (a key of
//! the array of tables).

use std::collections::BTreeSet;
use tetherlyap_model::scenario::commented::KEYS;

fn documented() -> BTreeSet<String> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/formats.md");
    let text = std::fs::read_to_string(path).expect("docs/formats.md");
    let start = text
        .find("## Scenario files")
        .expect("a scenario-file section");
    let mut keys = BTreeSet::new();
    let rows = text[start..]
        .lines()
        .skip_while(|l| !l.starts_with("| key |"))
        .skip(2)
        .take_while(|l| l.starts_with('|'));
    for row in rows {
        let first = row.split('|').nth(1).unwrap_or("");
        let mut table = String::new();
        for (k, tok) in first.split('`').enumerate() {
            if k % 2 == 0 || tok.is_empty() {
                continue;
            }
            if let Some(t) = tok.strip_prefix("[[").and_then(|t| t.strip_suffix("]]")) {
                table = t.to_string();
            } else if let Some(rest) = tok.strip_prefix('.') {
                keys.insert(format!("{table}.{rest}"));
            } else if let Some((t, _)) = tok.rsplit_once('.') {
                table = t.to_string();
                keys.insert(tok.to_string());
            } else {
                keys.insert(format!("{table}.{tok}"));
            }
        }
    }
    keys
}

#[test]
fn the_documented_scenario_keys_are_the_codes() {
    let docs = documented();
    let code: BTreeSet<String> = KEYS.iter().map(|(k, _, _)| k.to_string()).collect();
    let undocumented: Vec<_> = code.difference(&docs).collect();
    let unknown: Vec<_> = docs.difference(&code).collect();
    assert!(
        undocumented.is_empty() && unknown.is_empty(),
        "keys the code reads but docs/formats.md does not document: {undocumented:?}; \
         keys documented that the code does not read: {unknown:?}"
    );
    assert!(docs.len() >= 50, "{docs:?}");
}
