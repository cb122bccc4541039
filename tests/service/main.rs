//! The service's tests, one test binary (`cargo test --test service`): a real server on an
//! ephemeral loopback port and a real HTTP client (`support`), one module per concern. The
//! benchmarks are ignored tests here too (`cargo test --release --test service -- --ignored
//! bench::`, run by `tools/bench/service_load.sh`).

// The helpers every test binary shares (../shared, the record of skipped comparisons).
#[path = "../common/mod.rs"]
mod common;
mod support;

mod bench;
mod errors;
mod fixture_trial;
mod load;
mod report_html;
mod routes;
mod spec;
mod static_optimization;
