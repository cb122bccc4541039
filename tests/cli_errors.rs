//! Bad input to the CLI: a precise message on stderr, nothing on stdout, a non-zero exit, never a
//! panic. The files are small hand-written ones, so these tests need no shared data.

mod common;

use std::path::Path;

use common::pendulum::{cli, Scratch, KINEMATICS, MODEL};

fn evaluate(model: &Path, q: &Path, extra: &[&str]) -> (i32, String, String) {
    let mut args: Vec<&std::ffi::OsStr> = vec![
        "evaluate".as_ref(),
        "--model".as_ref(),
        model.as_os_str(),
        "--kinematics".as_ref(),
        q.as_os_str(),
    ];
    args.extend(extra.iter().map(std::ffi::OsStr::new));
    cli(&args)
}

/// Runs a case that must fail: checks exit code, empty stdout, no panic, and the message.
fn refuses(model_text: &str, q_text: &str, extra: &[&str], expect: &[&str]) {
    let s = Scratch::new(&format!("{:x}", hash(model_text, q_text, extra)));
    let (code, stdout, stderr) = evaluate(
        &s.file("m.osim", model_text),
        &s.file("q.sto", q_text),
        extra,
    );
    assert_ne!(code, 0, "should fail; stderr: {stderr}");
    assert_ne!(code, 101, "panicked: {stderr}");
    assert!(
        stdout.is_empty(),
        "stdout must be empty on error, got: {stdout}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    for e in expect {
        assert!(stderr.contains(e), "stderr should mention {e:?}: {stderr}");
    }
}

fn hash(a: &str, b: &str, c: &[&str]) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    (a, b, c).hash(&mut h);
    h.finish()
}

#[test]
fn a_good_run_prints_json_and_reports_ignored_columns() {
    let s = Scratch::new("good");
    let (code, stdout, stderr) = evaluate(
        &s.file("m.osim", MODEL),
        &s.file("q.sto", KINEMATICS),
        &["--times", "0.1"],
    );
    assert_eq!(code, 0, "{stderr}");
    let doc: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let f = &doc["frames"][0];
    assert!((f["q"]["theta"].as_f64().unwrap() - 20f64.to_radians()).abs() < 1e-15);
    // M = I + m l² for a pendulum; the strap's moment arm is the analytic one.
    assert!((f["mass_matrix"][0][0].as_f64().unwrap() - (0.1 + 2.0 * 0.25)).abs() < 1e-14);
    assert!(
        stderr.contains("marker_x"),
        "extra columns are reported: {stderr}"
    );
}

#[test]
fn malformed_xml() {
    refuses(
        &MODEL.replace("</BodySet>", ""),
        KINEMATICS,
        &[],
        &["m.osim", "line", "malformed XML"],
    );
}

#[test]
fn unknown_joint_type() {
    refuses(
        &MODEL.replace("PinJoint", "HingeJoint"),
        KINEMATICS,
        &[],
        &["HingeJoint", "not supported", "line 9"],
    );
}

#[test]
fn function_with_mismatched_x_and_y() {
    let bad = MODEL.replace(
        "<location>0 -0.3 0</location></PathPoint>",
        "<location>0 -0.3 0</location></PathPoint><ConditionalPathPoint name=\"p3\"><socket_parent_frame>/bodyset/link</socket_parent_frame><location>0 -0.4 0</location><socket_coordinate>/jointset/hinge/theta</socket_coordinate><range>0 1</range></ConditionalPathPoint><MovingPathPoint name=\"p4\"><socket_parent_frame>/bodyset/link</socket_parent_frame><socket_x_coordinate>/jointset/hinge/theta</socket_x_coordinate><x_location><SimmSpline><x>0 1 2</x><y>0 1</y></SimmSpline></x_location><y_location><Constant><value>0</value></Constant></y_location><z_location><Constant><value>0</value></Constant></z_location></MovingPathPoint>",
    );
    refuses(&bad, KINEMATICS, &[], &["SimmSpline", "3", "2"]);
}

#[test]
fn body_referenced_but_missing() {
    refuses(
        &MODEL.replace(
            "<socket_child_frame>/bodyset/link",
            "<socket_child_frame>/bodyset/lnk",
        ),
        KINEMATICS,
        &[],
        &["/bodyset/lnk", "line"],
    );
}

#[test]
fn frame_referenced_but_missing() {
    refuses(
        &MODEL.replace(
            "<socket_parent_frame>/ground</socket_parent_frame><location>0.2",
            "<socket_parent_frame>/bodyset/torso</socket_parent_frame><location>0.2",
        ),
        KINEMATICS,
        &[],
        &["/bodyset/torso"],
    );
}

#[test]
fn model_coordinate_absent_from_kinematics() {
    refuses(
        MODEL,
        &KINEMATICS.replace("\ttheta\t", "\tphi\t"),
        &[],
        &["theta", "q.sto"],
    );
}

#[test]
fn non_numeric_value() {
    refuses(
        MODEL,
        &KINEMATICS.replace("0.1\t20", "0.1\tabc"),
        &[],
        &["abc", "q.sto:9"],
    );
}

#[test]
fn non_finite_value() {
    refuses(
        MODEL,
        &KINEMATICS.replace("0.1\t20", "0.1\tNaN"),
        &[],
        &["q.sto:9"],
    );
    refuses(
        MODEL,
        &KINEMATICS.replace("0.1\t20", "0.1\tinf"),
        &[],
        &["q.sto:9"],
    );
}

#[test]
fn times_that_do_not_increase() {
    refuses(
        MODEL,
        &KINEMATICS.replace("0.2\t30", "0.05\t30"),
        &[],
        &["time", "0.05"],
    );
}

#[test]
fn requested_time_outside_the_data() {
    refuses(
        MODEL,
        KINEMATICS,
        &["--times", "0.1,0.5"],
        &["0.5", "outside"],
    );
}

#[test]
fn in_degrees_flag_that_contradicts_the_data() {
    // The header says degrees but the values are a fraction of a radian: refused, not guessed.
    let radians = KINEMATICS
        .replace("\t10\t", "\t0.1\t")
        .replace("\t20\t", "\t0.2\t")
        .replace("\t30\t", "\t0.3\t");
    refuses(MODEL, &radians, &[], &["inDegrees=yes", "theta"]);
    // The user says radians but the data cannot be radians.
    refuses(
        MODEL,
        &KINEMATICS.replace("\t30\t", "\t300\t"),
        &["--angles", "rad"],
        &["theta"],
    );
}

#[test]
fn missing_files_are_reported_not_panicked() {
    let s = Scratch::new("missing");
    let (code, stdout, stderr) = evaluate(&s.0.join("nope.osim"), &s.0.join("nope.sto"), &[]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stdout.is_empty());
    assert!(stderr.contains("nope.osim"), "{stderr}");
}
