//! What one fuzz input exercises, per target: the same public entry points the CLI and the
//! service use on a user's file or request body. Shared, via `#[path]`, by the libFuzzer
//! targets in `fuzz/fuzz_targets/` and by the corpus replay test `tests/fuzz_corpus.rs` (which
//! runs every committed corpus and crash file through these functions under plain `cargo test`).
//!
//! Every function must return (error or not) for any input: a panic, a hang or a huge
//! allocation from a small input is a bug in the parser it reaches.
//!
//! Inputs that carry two files (a model and its actuator file, an ExternalLoads XML and its
//! data file) separate them with the first NUL byte: NUL is not valid in XML or in a storage
//! file, so no real file is cut by it.

#![allow(dead_code)]

use std::sync::OnceLock;

use gaitdecomp::io::external_loads::ExternalLoads;
use gaitdecomp::io::storage::{ParseOptions, Storage};
use gaitdecomp::service::error::parse_json;
use gaitdecomp::service::models::{describe, Registry};
use gaitdecomp::service::request::{
    parse_inline_at, IaaRequest, InspectRequest, Limits, PositionsRequest,
};

/// The input as text (the CLI reads files with `read_to_string`, the service refuses a
/// non-UTF-8 part), split at the first NUL into (first file, optional second file).
fn two_texts(data: &[u8]) -> Option<(&str, Option<&str>)> {
    let text = std::str::from_utf8(data).ok()?;
    Some(match text.split_once('\0') {
        Some((a, b)) => (a, Some(b)),
        None => (text, None),
    })
}

/// `.osim` (+ actuator file after a NUL): parsed as `POST /v1/models/inspect` does, described
/// on success, the problem document rendered on failure.
pub fn osim(data: &[u8]) {
    let Some((osim, actuators)) = two_texts(data) else {
        return;
    };
    match parse_inline_at(osim, actuators, "/osim", "/actuators_xml") {
        Ok(m) => {
            let _ = describe(&m, None);
        }
        Err(e) => {
            let _ = (e.status(), e.problem());
        }
    }
}

/// `.sto` / `.mot`: both parse modes; on success the accessors the trial code uses.
pub fn storage(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    for rename in [false, true] {
        let options = ParseOptions {
            rename_duplicate_labels: rename,
        };
        match Storage::parse_with(text, "fuzz.sto", &options) {
            Ok(mut s) => {
                let _ = s.n_rows();
                if let Some(d) = s.duplicate_labels.first().cloned() {
                    let _ = s.refuse_duplicate(&d, "fuzz").to_string();
                }
                let _ = s.unused_duplicates_warning(|_| false);
                if let Some(&t) = s.time.first() {
                    let _ = s.nearest_row(t);
                    let _ = s.nearest_row(t + 0.5);
                }
                let labels: Vec<String> = s.labels.clone();
                let refs: Vec<&str> = labels.iter().map(|l| l.as_str()).collect();
                s.convert_to_radians(&refs);
            }
            Err(e) => {
                let _ = e.to_string();
            }
        }
    }
}

/// ExternalLoads `.xml` (+ its data file after a NUL): the XML parsed; with a data file that
/// parses, the columns matched ([`ExternalLoads::from_parts`]).
pub fn external_loads(data: &[u8]) {
    let Some((xml, datafile)) = two_texts(data) else {
        return;
    };
    match ExternalLoads::parse_xml(xml, "fuzz.xml") {
        Ok((forces, _datafile)) => {
            let Some(text) = datafile else { return };
            match Storage::parse(text, "fuzz.mot") {
                Ok(data) => match ExternalLoads::from_parts(forces, data) {
                    Ok(loads) => {
                        for i in 0..loads.forces.len() {
                            let _ = loads.columns(i);
                        }
                    }
                    Err(e) => {
                        let _ = e.to_string();
                    }
                },
                Err(e) => {
                    let _ = e.to_string();
                }
            }
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
}

fn registry() -> &'static Registry {
    static R: OnceLock<Registry> = OnceLock::new();
    R.get_or_init(|| Registry::load(None).expect("the built-in model loads"))
}

/// The service's limits (its defaults: `gaitdecomp serve` without flags).
fn limits() -> Limits {
    let c = gaitdecomp::service::config::Config::default();
    Limits {
        max_frames: c.max_frames,
        max_coordinates: c.max_coordinates,
        max_model_bytes: c.max_model_bytes,
    }
}

/// A JSON request body, as each JSON route reads it: parsed into the route's wire type and
/// turned into the job the analysis runs (model resolved, series mapped onto the model,
/// options checked); the problem document rendered on failure. The analysis itself is not run.
pub fn json_request(data: &[u8]) {
    let (registry, limits) = (registry(), limits());
    let problem = |e: gaitdecomp::service::error::ApiError| {
        let _ = (e.status(), e.problem());
    };
    match parse_json::<PositionsRequest>(data) {
        Ok(r) => {
            if let Err(e) = r.into_job(registry, &limits) {
                problem(e)
            }
        }
        Err(e) => problem(e),
    }
    match parse_json::<IaaRequest>(data) {
        Ok(r) => {
            if let Err(e) = r.into_job(registry, &limits) {
                problem(e)
            }
        }
        Err(e) => problem(e),
    }
    match parse_json::<InspectRequest>(data) {
        Ok(r) => match parse_inline_at(&r.osim, r.actuators_xml.as_deref(), "/osim", "/a") {
            Ok(m) => {
                let _ = describe(&m, None);
            }
            Err(e) => problem(e),
        },
        Err(e) => problem(e),
    }
}
