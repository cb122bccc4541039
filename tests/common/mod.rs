//! Helpers shared by the integration tests.
#![allow(dead_code)]

pub mod pendulum;
pub mod primitives;

use std::path::PathBuf;

/// The shared test-data folder `../shared` (relative to the repository root), read in place.
///
/// When it is absent, prints a line containing `skipped` and returns `None`, so the calling
/// test can return early; but if the environment variable `GAITDECOMP_REQUIRE_SHARED=1` is set,
/// it panics instead (for CI runs that must exercise the real data).
pub fn shared_dir() -> Option<PathBuf> {
    let dir = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../shared"));
    if dir.is_dir() {
        return Some(dir);
    }
    if std::env::var("GAITDECOMP_REQUIRE_SHARED").is_ok_and(|v| v == "1") {
        panic!(
            "GAITDECOMP_REQUIRE_SHARED=1 but the shared test data folder {} does not exist \
             (it must sit beside the repository, as ../shared)",
            dir.display()
        );
    }
    // Written to the process's stderr directly (not through eprintln!, which the test harness
    // captures), so that a plain `cargo test` shows which tests were skipped and why.
    use std::io::Write;
    // The test harness names each test's thread after the test.
    let thread = std::thread::current();
    let test = thread.name().unwrap_or("a test");
    let _ = writeln!(
        std::io::stderr().lock(),
        "skipped: {test}: ../shared not found ({}); this test needs it and did not run",
        dir.display()
    );
    None
}
