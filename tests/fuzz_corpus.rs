//! Replays every committed fuzz input — the seed corpora in `fuzz/corpus/<target>/` and the
//! minimised reproducers of what fuzzing found in `fuzz/regressions/<target>/` — through the
//! same entry points the fuzz targets call (`fuzz/entry.rs`, included here as is), under plain
//! `cargo test`: no fuzzing toolchain needed. Every input must return without a panic.
//! (The fuzzing itself: `tools/fuzz/run.sh`.)

#[path = "../fuzz/entry.rs"]
mod entry;

use std::path::Path;

type Target = fn(&[u8]);

const TARGETS: [(&str, Target); 4] = [
    ("osim", entry::osim),
    ("storage", entry::storage),
    ("external_loads", entry::external_loads),
    ("json_request", entry::json_request),
];

fn files(dir: &Path) -> Vec<std::path::PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut v: Vec<_> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file())
        .collect();
    v.sort();
    v
}

#[test]
fn every_committed_fuzz_input_returns_without_a_panic() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz");
    let mut failures = Vec::new();
    for (name, target) in TARGETS {
        let seeds = files(&root.join("corpus").join(name));
        assert!(!seeds.is_empty(), "fuzz/corpus/{name}/ has no seed");
        let found = files(&root.join("regressions").join(name));
        for path in seeds.iter().chain(&found) {
            let data = std::fs::read(path).unwrap();
            if std::panic::catch_unwind(|| target(&data)).is_err() {
                failures.push(path.display().to_string());
            }
        }
        println!(
            "{name}: {} seeds, {} regression inputs replayed",
            seeds.len(),
            found.len()
        );
    }
    assert!(failures.is_empty(), "inputs that panic: {failures:#?}");
}

/// The seeds are meant to reach past the first check: each committed seed of the single-file
/// targets is a file that parses (a fuzzer starting from inputs that all fail at line 1 explores
/// little).
#[test]
fn seeds_are_valid_inputs() {
    use gaitdecomp::io::storage::Storage;
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus");
    for p in files(&root.join("storage")) {
        let text = std::fs::read_to_string(&p).unwrap();
        Storage::parse(&text, "seed").unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    }
    for p in files(&root.join("osim")) {
        let text = std::fs::read_to_string(&p).unwrap();
        let osim = text.split('\0').next().unwrap();
        gaitdecomp::model::parse_osim(osim).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    }
}
