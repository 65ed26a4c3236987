//! The version stamp of the JSON outputs: field names are an interface, so every `--json`
//! output and results file carries `schema_version`, raised when a field changes meaning
//! or goes away (added fields do not raise it).

use serde_json::Value;

/// Version of the JSON layout.
pub const SCHEMA_VERSION: u32 = 1;

/// `v` (an object) with `schema_version` added.
pub fn versioned(mut v: Value) -> Value {
    if let Value::Object(m) = &mut v {
        m.insert("schema_version".into(), SCHEMA_VERSION.into());
    }
    v
}
