//! Helpers shared by the integration tests.
#![allow(dead_code)]

pub mod fixture;
pub mod pendulum;
pub mod primitives;

use std::path::PathBuf;

/// The shared test-data folder `../shared` (relative to the repository root), read in place.
///
/// When it is absent, prints a line containing `skipped`, records the test with
/// [`record_skip`] (the last test binary, `tests/zz_skipped_summary.rs`, counts them at the end
/// of the run) and returns `None`, so the calling test can return early; but if the environment
/// variable `GAITDECOMP_REQUIRE_SHARED=1` is set, it panics instead (for CI runs that must
/// exercise the real data).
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
    record_skip(test, "../shared missing");
    None
}

/// Where skipped comparisons are recorded: a file in cargo's scratch folder of the target dir.
pub fn skip_log() -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("gaitdecomp-skipped-comparisons.tsv")
}

/// What ties the records to one `cargo test` run: every test binary of a run is a child of the
/// same cargo process, so records left by an earlier, interrupted run (or by a single
/// `cargo test --test x`) are not counted in a later run's summary.
pub fn run_key() -> u32 {
    std::os::unix::process::parent_id()
}

/// Records that `test` (of this test binary) did not run its comparison, and why: one line,
/// appended with a single write (`O_APPEND`), so the threads of a test binary do not mix
/// their lines.
pub fn record_skip(test: &str, why: &str) {
    use std::io::Write;
    let line = format!(
        "{}\t{}::{}\t{}\n",
        run_key(),
        env!("CARGO_CRATE_NAME"),
        test.replace(['\t', '\n'], " "),
        why.replace(['\t', '\n'], " ")
    );
    let file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(skip_log());
    if let Ok(mut f) = file {
        let _ = f.write_all(line.as_bytes());
    }
}
