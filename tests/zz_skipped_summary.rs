//! The last test binary of a `cargo test` run (cargo runs them in alphabetical order, one after
//! the other): says how many comparisons against OpenSim did not run because `../shared` (or
//! an oracle's part made from it) was missing, and which. The tests that skip still pass — a
//! clone without the shared data can run the suite — but the run's end says what it did not
//! check. Each skipping test recorded itself through `common::shared_dir` /
//! `common::record_skip`; only this run's records are counted (`common::run_key`), and the
//! record file is emptied for the next run.

mod common;

/// This run's records: (binary::test, why).
fn this_runs_records(text: &str, key: &str) -> Vec<(String, String)> {
    let mut v: Vec<(String, String)> = text
        .lines()
        .filter_map(|l| {
            let mut f = l.splitn(3, '\t');
            let (k, test, why) = (f.next()?, f.next()?, f.next()?);
            (k == key).then(|| (test.to_string(), why.to_string()))
        })
        .collect();
    v.sort();
    v.dedup();
    v
}

#[test]
fn comparisons_against_opensim_that_did_not_run() {
    let path = common::skip_log();
    let text = std::fs::read_to_string(&path).unwrap_or_default();
    let _ = std::fs::remove_file(&path);
    let records = this_runs_records(&text, &common::run_key().to_string());
    use std::io::Write;
    let mut err = std::io::stderr().lock();
    if records.is_empty() {
        let _ = writeln!(err, "no comparison against OpenSim was skipped in this run");
        return;
    }
    let _ = writeln!(
        err,
        "{} comparisons against OpenSim did not run (../shared missing): {}",
        records.len(),
        records
            .iter()
            .map(|(t, _)| t.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    );
    for (test, why) in &records {
        if why != "../shared missing" {
            let _ = writeln!(err, "  {test}: {why}");
        }
    }
}

#[test]
fn records_of_other_runs_are_not_counted() {
    let text = "1\ta::x\t../shared missing\n2\tb::y\t../shared missing\n1\ta::x\t../shared missing\n1\tc::z\twhy\n";
    assert_eq!(
        this_runs_records(text, "1"),
        vec![
            ("a::x".to_string(), "../shared missing".to_string()),
            ("c::z".to_string(), "why".to_string())
        ]
    );
}
