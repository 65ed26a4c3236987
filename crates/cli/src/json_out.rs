//! The version stamp of the JSON outputs: field names are an interface, so every `--json`
//! output and results file carries `schema_version`, raised when a field changes meaning
//! or goes away (added fields do not raise it).

use serde_json::Value;

/// Version of the JSON layout (one constant for the library's results files and the CLI).
pub use tetherlyap_numerics::SCHEMA_VERSION;

/// `v` (an object) with `schema_version` added.
pub fn versioned(mut v: Value) -> Value {
    if let Value::Object(m) = &mut v {
        m.insert("schema_version".into(), SCHEMA_VERSION.into());
    }
    v
}

/// One object of the fields of several records (each serialising to an object), later
/// records' fields replacing earlier ones of the same name.
pub fn merge(records: &[&dyn erased::Record]) -> Value {
    let mut out = serde_json::Map::new();
    for r in records {
        if let Value::Object(m) = r.value() {
            out.extend(m);
        }
    }
    Value::Object(out)
}

/// Object-safe serialisation for [`merge`].
pub mod erased {
    /// A record that serialises to JSON.
    pub trait Record {
        /// Its JSON value.
        fn value(&self) -> serde_json::Value;
    }

    impl<T: serde::Serialize> Record for T {
        fn value(&self) -> serde_json::Value {
            serde_json::to_value(self).expect("a record serialises")
        }
    }
}
