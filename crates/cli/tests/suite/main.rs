//! The command line's integration tests, one binary (each file a module, the shared
//! helpers in `common` once): one link instead of seventeen.

mod common;

mod analyze_cli;
mod clv_cli;
mod doc_links;
mod edge_cli;
mod envelope_cli;
mod flightlog_cli;
mod fuzz_corpus;
mod hostile_input;
mod identify_cli;
mod json_schema;
mod lyap_cli;
mod lyap_series_cli;
mod model_cli;
mod python_package;
mod report_browser;
mod reproduce_cli;
mod sweep_cli;
