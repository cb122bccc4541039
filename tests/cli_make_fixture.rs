//! `gaitdecomp make-fixture` cannot overwrite files by default: it needs an explicit `--out`,
//! refuses (naming them, writing nothing) files that already exist there, and replaces them only
//! with `--force`. The repository's tracked fixture is never touched by this test.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn make_fixture(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gaitdecomp"))
        .arg("make-fixture")
        .args(args)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn snapshot(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let p = e.unwrap().path();
            let bytes = std::fs::read(&p).unwrap();
            (p, bytes)
        })
        .collect();
    v.sort();
    v
}

#[test]
fn make_fixture_needs_out_and_refuses_existing_files_without_force() {
    // no default folder: nothing is written anywhere
    let o = make_fixture(&[]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("--out"), "{}", stderr(&o));

    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("make_fixture_cli");
    let _ = std::fs::remove_dir_all(&dir);
    let o = make_fixture(&["--out", dir.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let written = snapshot(&dir);
    assert!(written.len() >= 8, "{written:?}");

    // a second run refuses, names the files and --force, and changes nothing
    let sentinel = dir.join("swing_grf.xml");
    std::fs::write(&sentinel, "kept").unwrap();
    let before = snapshot(&dir);
    let o = make_fixture(&["--out", dir.to_str().unwrap()]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("--force") && e.contains("swing_grf.xml") && e.contains("already exist"),
        "{e}"
    );
    assert!(o.stdout.is_empty());
    assert_eq!(snapshot(&dir), before, "a refused run wrote something");

    // --force replaces them
    let o = make_fixture(&["--out", dir.to_str().unwrap(), "--force"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(snapshot(&dir), written);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_tracked_fixture_is_refused_without_force() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/trials/default_swing");
    let before = snapshot(&repo);
    let o = make_fixture(&["--out", repo.to_str().unwrap()]);
    assert!(!o.status.success(), "overwrote the tracked fixture");
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    assert_eq!(snapshot(&repo), before);
}
