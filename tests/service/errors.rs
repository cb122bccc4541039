//! Bad input over HTTP: each malformed request gets its own 4xx problem (RFC 9457, a stable
//! `type`, where it is and how to fix it), never a 500 and never a 200 with partial numbers.

use crate::support::*;
use gaitdecomp::service::models::DEFAULT_MODEL_OSIM;
use gaitdecomp::service::Server;
use reqwest::blocking::multipart::{Form, Part};
use serde_json::{json, Value};

const IP: &str = "/v1/induced-positions";
const IAA: &str = "/v1/induced-accelerations";
const INSPECT: &str = "/v1/models/inspect";

enum Body {
    Json(Value),
    Raw(&'static str, Vec<u8>),
    Multipart(Vec<(&'static str, String)>),
    /// Sent over a raw socket (the server may answer 413 before the body is written).
    Oversize(usize),
    /// A body with these headers (each appended: a header may be given twice).
    Headers(Vec<(&'static str, &'static str)>, Vec<u8>),
    /// Multipart parts with their bytes and content type (None: no Content-Type in the part).
    Typed(Vec<(&'static str, Vec<u8>, Option<&'static str>)>),
}

struct Case {
    name: &'static str,
    method: &'static str,
    path: &'static str,
    body: Body,
    status: u16,
    kind: &'static str,
    /// Expected JSON pointer (prefix) or part, if any.
    at: Option<&'static str>,
    /// Words the detail must contain (what is wrong, named).
    detail: &'static [&'static str],
    /// A hint is expected.
    hint: bool,
    /// The whole problem is short (input echoed in it is cut to an excerpt).
    short: bool,
    /// Expected `WWW-Authenticate` header, if any.
    challenge: Option<&'static str>,
}

impl Case {
    /// The detail must name these, and a hint must say how to fix it.
    fn says(mut self, words: &'static [&'static str]) -> Case {
        self.detail = words;
        self.hint = true;
        self
    }

    /// The problem must be short (at most 2 kB), however long the input it is about.
    fn short(mut self) -> Case {
        self.short = true;
        self
    }
}

fn base() -> Value {
    standing_request(4, Some(20.0))
}

fn with(f: impl FnOnce(&mut Value)) -> Body {
    let mut v = base();
    f(&mut v);
    Body::Json(v)
}

fn files() -> Vec<(&'static str, String)> {
    let req = base();
    let dir = scratch(&unique("errors-files"));
    let f = write_trial_files(&req, &dir);
    let read = |p: &std::path::Path| std::fs::read_to_string(p).unwrap();
    let parts = vec![
        (
            "options",
            json!({"model_id": "gaitdecomp-default-23dof", "side": "r"}).to_string(),
        ),
        ("kinematics", read(&f.q)),
        ("speeds", read(&f.u)),
        ("accelerations", read(&f.udot)),
        ("forces", read(f.forces.as_ref().unwrap())),
        ("external_loads", read(&f.grf_xml)),
        ("grf", read(&f.grf_mot)),
    ];
    let _ = std::fs::remove_dir_all(dir);
    parts
}

/// A scratch folder name of its own: the tests of this file run at once, each writing files.
fn unique(name: &str) -> String {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static NEXT: AtomicUsize = AtomicUsize::new(0);
    format!("{name}-{}", NEXT.fetch_add(1, Ordering::Relaxed))
}

fn mp(f: impl FnOnce(&mut Vec<(&'static str, String)>)) -> Body {
    let mut p = files();
    f(&mut p);
    Body::Multipart(p)
}

/// The multipart files of an induced acceleration analysis (options without the
/// positions-only `side`).
fn iaa_mp(f: impl FnOnce(&mut Vec<(&'static str, String)>)) -> Body {
    let mut p = files();
    set_part(
        &mut p,
        "options",
        json!({"model_id": "gaitdecomp-default-23dof"}).to_string(),
    );
    f(&mut p);
    Body::Multipart(p)
}

/// Coordinates only (speeds and accelerations derived from them): 8 frames at 100 Hz.
fn q_only_base() -> Value {
    let mut v = standing_request(8, Some(20.0));
    let k = v["kinematics"].as_object_mut().unwrap();
    k.remove("speeds");
    k.remove("accelerations");
    v
}

fn q_only(f: impl FnOnce(&mut Value)) -> Body {
    let mut v = q_only_base();
    f(&mut v);
    Body::Json(v)
}

/// The same as IAA JSON (no positions-only field).
fn q_only_iaa(f: impl FnOnce(&mut Value)) -> Body {
    q_only(|v| {
        v.as_object_mut().unwrap().remove("side");
        f(v)
    })
}

/// The coordinates-only trial as multipart files (kinematics part only).
fn q_only_mp(f: impl FnOnce(&mut Vec<(&'static str, String)>)) -> Body {
    let dir = scratch(&unique("errors-q-only"));
    let t = write_trial_files(&standing_request(8, Some(20.0)), &dir);
    let read = |p: &std::path::Path| std::fs::read_to_string(p).unwrap();
    let mut parts = vec![
        (
            "options",
            json!({"model_id": "gaitdecomp-default-23dof"}).to_string(),
        ),
        ("kinematics", read(&t.q)),
        ("forces", read(t.forces.as_ref().unwrap())),
        ("external_loads", read(&t.grf_xml)),
        ("grf", read(&t.grf_mot)),
    ];
    let _ = std::fs::remove_dir_all(dir);
    f(&mut parts);
    Body::Multipart(parts)
}

/// The base request as JSON text with `from` (its first occurrence) replaced by `to`: a way to
/// send what `serde_json::Value` cannot hold (a key twice).
fn dup(from: &str, to: &str) -> Body {
    dup_of(base(), from, to)
}

/// The same on the induced accelerations request.
fn dup_iaa(from: &str, to: &str) -> Body {
    let mut v = base();
    v.as_object_mut().unwrap().remove("side");
    dup_of(v, from, to)
}

fn dup_of(v: Value, from: &str, to: &str) -> Body {
    let text = v.to_string();
    assert!(text.contains(from), "{from}");
    Body::Raw("application/json", text.replacen(from, to, 1).into_bytes())
}

/// The multipart files of `files()` as bytes, with these parts' content types.
fn typed_parts(
    types: &[(&str, Option<&'static str>)],
) -> Vec<(&'static str, Vec<u8>, Option<&'static str>)> {
    files()
        .into_iter()
        .map(|(n, t)| {
            let ct = types.iter().find(|x| x.0 == n).and_then(|x| x.1);
            (n, t.into_bytes(), ct)
        })
        .collect()
}

fn typed(types: &[(&str, Option<&'static str>)]) -> Body {
    Body::Typed(typed_parts(types))
}

/// The same for an induced acceleration analysis (options without `side`).
fn typed_iaa(types: &[(&str, Option<&'static str>)]) -> Body {
    let mut p = typed_parts(types);
    p[0].1 = json!({"model_id": "gaitdecomp-default-23dof"})
        .to_string()
        .into_bytes();
    Body::Typed(p)
}

/// A hand-written multipart body with one part (to send part headers reqwest does not).
fn raw_part(head: &str, text: &str) -> Body {
    Body::Raw(
        "multipart/form-data; boundary=XyZ",
        format!("--XyZ\r\n{head}\r\n\r\n{text}\r\n--XyZ--\r\n").into_bytes(),
    )
}

fn set_part(p: &mut [(&'static str, String)], name: &str, text: String) {
    for x in p.iter_mut() {
        if x.0 == name {
            x.1 = text.clone();
        }
    }
}

fn cases() -> Vec<Case> {
    let c = |name, path, body, status, kind, at| Case {
        name,
        method: "POST",
        path,
        body,
        status,
        kind,
        at,
        detail: &[],
        hint: false,
        short: false,
        challenge: None,
    };
    let first_coord = "pelvis_tilt";
    vec![
        c("broken JSON", IP, Body::Raw("application/json", b"{\"model\": {".to_vec()), 400, "invalid-json", None),
        c("trailing garbage", IP, Body::Raw("application/json", b"{} x".to_vec()), 400, "invalid-json", None),
        c("empty body", IP, Body::Raw("application/json", vec![]), 400, "invalid-json", None),
        c("NaN literal", IP, Body::Raw("application/json", br#"{"model": {"id": "x"}, "kinematics": {"time_s": [NaN]}}"#.to_vec()), 400, "invalid-json", None),
        c("number overflowing to infinity", IP, Body::Raw("application/json", br#"{"model": {"id": "gaitdecomp-default-23dof"}, "kinematics": {"time_s": [1e999]}}"#.to_vec()), 400, "invalid-json", None),
        c("not UTF-8", IP, Body::Raw("application/json", vec![b'{', 0xff, 0xfe, b'}']), 400, "invalid-json", None),
        c("body is an array", IP, Body::Json(json!([1, 2])), 422, "invalid-field", None),
        c("missing kinematics", IP, with(|v| { v.as_object_mut().unwrap().remove("kinematics"); }), 422, "invalid-field", Some("/")),
        c("missing external_loads", IP, with(|v| { v.as_object_mut().unwrap().remove("external_loads"); }), 422, "invalid-field", Some("/")),
        c("unknown top-level field", IP, with(|v| v["colour"] = json!("red")), 422, "invalid-field", None),
        c("time_s is a string", IP, with(|v| v["kinematics"]["time_s"] = json!("0,0.01")), 422, "invalid-field", Some("/kinematics/time_s")),
        c("a value is a string \"NaN\"", IP, with(|v| v["kinematics"]["coordinates"][first_coord][1] = json!("NaN")), 422, "invalid-field", Some("/kinematics/coordinates/pelvis_tilt/1")),
        c("a value is null", IP, with(|v| v["kinematics"]["speeds"][first_coord][0] = Value::Null), 422, "invalid-field", Some("/kinematics/speeds/pelvis_tilt/0")),
        c("bad angle unit", IP, with(|v| v["kinematics"]["angle_unit"] = json!("gradians")), 422, "invalid-field", Some("/kinematics/angle_unit")),
        c("angle unit missing", IP, with(|v| { v["kinematics"].as_object_mut().unwrap().remove("angle_unit"); }), 422, "invalid-field", Some("/kinematics")),
        c("degrees declared on radian data", IP, with(|v| v["kinematics"]["angle_unit"] = json!("deg")), 422, "storage-file", Some("/kinematics/coordinates")),
        c("radians declared on degree data", IP, with(|v| {
            v["kinematics"]["coordinates"]["knee_angle_r"] = json!([-60.0, -61.0, -62.0, -63.0]);
        }), 422, "storage-file", Some("/kinematics/coordinates")),
        c("mismatched series length", IP, with(|v| v["kinematics"]["coordinates"][first_coord] = json!([0.0, 0.0])), 422, "storage-file", Some("/kinematics/coordinates/pelvis_tilt")),
        c("time not increasing", IP, with(|v| v["kinematics"]["time_s"] = json!([0.0, 0.02, 0.01, 0.03])), 422, "storage-file", Some("/kinematics/time_s")),
        c("empty time", IP, with(|v| { v["kinematics"]["time_s"] = json!([]); }), 422, "storage-file", Some("/kinematics/time_s")),
        c("missing coordinate series", IP, with(|v| { v["kinematics"]["coordinates"].as_object_mut().unwrap().remove("knee_angle_r"); }), 422, "missing-coordinate", Some("/kinematics/coordinates")),
        c("missing speed series", IP, with(|v| { v["kinematics"]["speeds"].as_object_mut().unwrap().remove("hip_flexion_l"); }), 422, "missing-coordinate", Some("/kinematics/speeds")),
        c("unknown coordinate", IP, with(|v| v["kinematics"]["coordinates"]["elbow_flex_r"] = json!([0.0, 0.0, 0.0, 0.0])), 422, "unknown-coordinate", Some("/kinematics/coordinates/elbow_flex_r")),
        c("unknown model id", IP, with(|v| v["model"] = json!({"id": "gait9999"})), 404, "unknown-model", Some("/model/id")),
        c("model with id and osim", IP, with(|v| v["model"]["osim"] = json!("<x/>")), 422, "invalid-model-reference", Some("/model")),
        c("model empty", IP, with(|v| v["model"] = json!({})), 422, "invalid-model-reference", Some("/model")),
        c("inline model not XML", IP, with(|v| v["model"] = json!({"osim": "this is not xml"})), 422, "model-xml", Some("/model/osim")),
        c("inline model with unsupported joint", IP, with(|v| v["model"] = json!({"osim": UNSUPPORTED})), 422, "model-unsupported", Some("/model/osim")),
        c("bad actuator file", IP, with(|v| v["model"]["actuators_xml"] = json!("<OpenSimDocument><ForceSet><objects><CoordinateActuator name=\"r\"><coordinate>nope</coordinate></CoordinateActuator></objects></ForceSet></OpenSimDocument>")), 422, "model-missing-reference", Some("/model/actuators_xml")),
        c("unknown muscle", IP, with(|v| v["actuator_forces"]["forces_N"]["bicep_r"] = json!([1.0, 1.0, 1.0, 1.0])), 422, "unknown-actuator", Some("/actuator_forces")),
        c("missing muscle", IP, with(|v| { v["actuator_forces"]["forces_N"].as_object_mut().unwrap().remove("vasti_r"); }), 422, "missing-actuator", Some("/actuator_forces")),
        c("forces not covering the frames", IP, with(|v| v["actuator_forces"]["time_s"] = json!([0.5, 0.51, 0.52, 0.53])), 422, "time-grids-do-not-overlap", Some("/actuator_forces")),
        c("unknown body of a load", IP, with(|v| v["external_loads"]["forces"][0]["applied_to_body"] = json!("hand_r")), 422, "unknown-body", Some("/external_loads/forces/0/applied_to_body")),
        c("load with neither force nor torque", IP, with(|v| { let f = v["external_loads"]["forces"][0].as_object_mut().unwrap(); f.remove("force_N"); f.remove("torque_Nm"); }), 422, "missing-input", Some("/external_loads/forces/0")),
        c("no loads", IP, with(|v| v["external_loads"]["forces"] = json!([])), 422, "missing-input", Some("/external_loads/forces")),
        c("load component too short", IP, with(|v| v["external_loads"]["forces"][1]["force_N"]["y"] = json!([1.0])), 422, "storage-file", Some("/external_loads/forces/1/force_N/y")),
        c("load missing a component", IP, with(|v| { v["external_loads"]["forces"][0]["point_m"].as_object_mut().unwrap().remove("z"); }), 422, "invalid-field", Some("/external_loads/forces/0/point_m")),
        c("loads not covering the frames", IP, with(|v| { v["external_loads"]["time_s"] = json!([5.0, 5.01, 5.02, 5.03, 5.04, 5.05, 5.06, 5.07]); }), 422, "time-grids-do-not-overlap", None),
        c("bad contact model", IP, with(|v| v["contact"]["model"] = json!("glue")), 422, "invalid-field", Some("/contact/model")),
        c("unknown contact body", IP, with(|v| v["contact"]["bodies"] = json!(["toes_r"])), 422, "unknown-contact-body", Some("/contact/bodies")),
        c("negative force threshold", IP, with(|v| v["contact"]["force_threshold_N"] = json!(-5.0)), 422, "bad-option", Some("/contact/force_threshold_N")),
        c("interval outside the data", IP, with(|v| v["interval"] = json!({"from_s": 3.0, "to_s": 4.0})), 422, "time-out-of-range", Some("/interval")),
        c("interval reversed", IP, with(|v| v["interval"] = json!({"from_s": 0.03, "to_s": 0.0})), 422, "bad-interval", Some("/interval")),
        c("interval of one frame", IP, with(|v| v["interval"] = json!({"from_s": 0.01, "to_s": 0.01})), 422, "bad-interval", Some("/interval")),
        c("interval and events both", IP, with(|v| v["interval"] = json!({"from_s": 0.0, "start_event": "toe-off", "end_event": "heel-strike"})), 422, "bad-interval", Some("/interval")),
        c("end event alone", IP, with(|v| v["interval"] = json!({"end_event": "heel-strike"})), 422, "bad-interval", Some("/interval")),
        c("no toe-off while standing", IP, with(|v| v["interval"] = json!({"start_event": "toe-off", "end_event": "heel-strike"})), 422, "event-not-found", None),
        c("stride zero", IP, with(|v| v["stride"] = json!(0)), 422, "bad-option", Some("/stride")),
        c("stride negative", IP, with(|v| v["stride"] = json!(-2)), 422, "invalid-field", Some("/stride")),
        c("stride leaving only the two ends", IP, with(|v| v["stride"] = json!(100_000)), 422, "bad-stride", Some("/stride")).says(&["a stride of 100000 rows"]),
        c("bad side", IP, with(|v| v["side"] = json!("left")), 422, "invalid-field", Some("/side")),
        c("bad integration", IP, with(|v| v["integration"] = json!("simpson")), 422, "invalid-field", Some("/integration")),
        c("custom group names a non-contributor", IP, with(|v| v["groups"] = json!({"custom": {"mine": ["nobody"]}})), 422, "invalid-groups", None),
        c("negative residual threshold", IP, with(|v| v["residual_threshold_deg"] = json!(-1)), 422, "bad-option", Some("/residual_threshold_deg")),
        c("wrong content type", IP, Body::Raw("text/plain", b"hello".to_vec()), 415, "unsupported-media-type", None),
        c("too many frames", IP, with(|v| v["kinematics"]["time_s"] = json!((0..30_000).map(|i| i as f64).collect::<Vec<_>>())), 413, "limit-exceeded", Some("/kinematics/time_s")),
        c("oversize body", IP, Body::Oversize(3 * 1024 * 1024), 413, "body-too-large", None),
        c("IAA without forces", IAA, with(|v| { v.as_object_mut().unwrap().remove("actuator_forces"); v.as_object_mut().unwrap().remove("side"); }), 422, "missing-input", Some("/actuator_forces")),
        c("IAA with events", IAA, with(|v| { v.as_object_mut().unwrap().remove("side"); v["interval"] = json!({"start_event": "toe-off", "end_event": "heel-strike"}); }), 422, "bad-interval", Some("/interval")),
        c("IAA with a positions-only field", IAA, with(|_| {}), 422, "invalid-field", None),
        c("IAA times outside", IAA, with(|v| { v.as_object_mut().unwrap().remove("side"); v["interval"] = json!({"times_s": [9.0]}); }), 422, "time-out-of-range", None),
        c("IAA as text", IAA, Body::Raw("text/plain", b"q.sto".to_vec()), 415, "unsupported-media-type", None),
        c("IAA multipart: not multipart at all", IAA, Body::Raw("multipart/form-data; boundary=XYZ", b"garbage without boundary".to_vec()), 400, "invalid-multipart", None),
        c("IAA multipart: unknown part", IAA, iaa_mp(|p| p.push(("photo", "jpg".into()))), 400, "invalid-multipart", Some("photo")),
        c("IAA multipart: part given twice", IAA, iaa_mp(|p| { let g = p.iter().find(|x| x.0 == "grf").unwrap().1.clone(); p.push(("grf", g)); }), 400, "invalid-multipart", Some("grf")),
        c("IAA multipart: missing kinematics", IAA, iaa_mp(|p| p.retain(|x| x.0 != "kinematics")), 400, "invalid-multipart", Some("kinematics")),
        c("IAA multipart: missing speeds", IAA, iaa_mp(|p| p.retain(|x| x.0 != "speeds")), 400, "invalid-multipart", Some("speeds")),
        c("IAA multipart: missing accelerations", IAA, iaa_mp(|p| p.retain(|x| x.0 != "accelerations")), 400, "invalid-multipart", Some("accelerations")),
        c("IAA multipart: missing forces", IAA, iaa_mp(|p| p.retain(|x| x.0 != "forces")), 400, "invalid-multipart", Some("forces")),
        c("IAA multipart: missing grf", IAA, iaa_mp(|p| p.retain(|x| x.0 != "grf")), 400, "invalid-multipart", Some("grf")),
        c("IAA multipart: missing model", IAA, iaa_mp(|p| set_part(p, "options", "{}".into())), 400, "invalid-multipart", Some("model")),
        c("IAA multipart: model part and model_id", IAA, iaa_mp(|p| p.push(("model", gaitdecomp::service::models::DEFAULT_MODEL_OSIM.into()))), 400, "invalid-multipart", Some("model")),
        c("IAA multipart: options not JSON", IAA, iaa_mp(|p| set_part(p, "options", "{joint_moments: true".into())), 400, "invalid-multipart", Some("options")),
        c("IAA multipart: unknown option", IAA, iaa_mp(|p| set_part(p, "options", json!({"model_id": "gaitdecomp-default-23dof", "speed": 3}).to_string())), 422, "invalid-field", Some("options")),
        c("IAA multipart: positions-only option", IAA, mp(|_| {}), 422, "invalid-field", Some("options")),
        c("IAA multipart: option of the wrong type", IAA, iaa_mp(|p| set_part(p, "options", json!({"model_id": "gaitdecomp-default-23dof", "joint_moments": "yes"}).to_string())), 422, "invalid-field", Some("/joint_moments")),
        c("IAA multipart: events", IAA, iaa_mp(|p| set_part(p, "options", json!({"model_id": "gaitdecomp-default-23dof", "interval": {"start_event": "toe-off", "end_event": "heel-strike"}}).to_string())), 422, "bad-interval", Some("/interval")),
        c("IAA multipart: interval outside the data", IAA, iaa_mp(|p| set_part(p, "options", json!({"model_id": "gaitdecomp-default-23dof", "interval": {"from_s": 3.0, "to_s": 4.0}}).to_string())), 422, "time-out-of-range", Some("options")),
        c("IAA multipart: unknown contact body", IAA, iaa_mp(|p| set_part(p, "options", json!({"model_id": "gaitdecomp-default-23dof", "contact": {"bodies": ["toes_r"]}}).to_string())), 422, "unknown-contact-body", Some("/contact/bodies")),
        c("IAA multipart: bad ExternalLoads XML", IAA, iaa_mp(|p| set_part(p, "external_loads", "<OpenSimDocument><ExternalLoads>".into())), 422, "external-loads-file", Some("external_loads")),
        c("IAA multipart: GRF columns do not match", IAA, iaa_mp(|p| { let g = p.iter().find(|x| x.0 == "grf").unwrap().1.replace("f0_vx", "fx_vx"); set_part(p, "grf", g); }), 422, "external-loads-file", None),
        c("IAA multipart: broken .sto", IAA, iaa_mp(|p| set_part(p, "kinematics", "q\nversion=1\nendheader\ntime\tpelvis_tilt\n0\tabc\n".into())), 422, "storage-file", Some("kinematics")),
        c("IAA multipart: forces part is XML", IAA, iaa_mp(|p| set_part(p, "forces", "<OpenSimDocument/>".into())), 422, "storage-file", Some("forces")),
        c("IAA multipart: an actuator renamed in forces", IAA, iaa_mp(|p| { let f = p.iter().find(|x| x.0 == "forces").unwrap().1.replace("vasti_r", "bicep_r"); set_part(p, "forces", f); }), 422, "missing-actuator", Some("forces")),
        c("IAA multipart: bad actuator file", IAA, iaa_mp(|p| p.push(("actuators", "<OpenSimDocument><ForceSet><objects><CoordinateActuator name=\"r\"><coordinate>nope</coordinate></CoordinateActuator></objects></ForceSet></OpenSimDocument>".into()))), 422, "model-missing-reference", Some("actuators")),
        c("IAA multipart: inline model not XML", IAA, iaa_mp(|p| { set_part(p, "options", "{}".into()); p.push(("model", "this is not xml".into())); }), 422, "model-xml", Some("model")),
        c("IAA multipart: unknown model id", IAA, iaa_mp(|p| set_part(p, "options", json!({"model_id": "nope"}).to_string())), 404, "unknown-model", None),
        c("IAA multipart: filter with speeds given", IAA, iaa_mp(|p| set_part(p, "options", json!({"model_id": "gaitdecomp-default-23dof", "filter": {"cutoff_Hz": 8}}).to_string())), 422, "bad-option", Some("/filter")),
        c("IAA multipart: filter cutoff above Nyquist", IAA, q_only_mp(|p| set_part(p, "options", json!({"model_id": "gaitdecomp-default-23dof", "filter": {"cutoff_Hz": 60}}).to_string())), 422, "bad-filter", Some("/filter/cutoff_Hz")),
        c("IAA multipart: filter cutoff zero", IAA, q_only_mp(|p| set_part(p, "options", json!({"model_id": "gaitdecomp-default-23dof", "filter": {"cutoff_Hz": 0}}).to_string())), 422, "bad-filter", Some("/filter/cutoff_Hz")),
        c("IAA multipart: speeds without accelerations", IAA, q_only_mp(|p| { let q = p[1].1.clone(); p.push(("speeds", q)); }), 400, "invalid-multipart", Some("accelerations")),
        c("IAA filter cutoff above Nyquist", IAA, q_only_iaa(|v| v["filter"] = json!({"cutoff_Hz": 80})), 422, "bad-filter", Some("/filter/cutoff_Hz")),
        c("IAA filter cutoff negative", IAA, q_only_iaa(|v| v["filter"] = json!({"cutoff_Hz": -6})), 422, "bad-filter", Some("/filter/cutoff_Hz")),
        c("IAA filter with speeds given", IAA, with(|v| { v.as_object_mut().unwrap().remove("side"); v["filter"] = json!({"enabled": false}); }), 422, "bad-option", Some("/filter")),
        c("filter cutoff zero", IP, q_only(|v| v["filter"] = json!({"cutoff_Hz": 0})), 422, "bad-filter", Some("/filter/cutoff_Hz")),
        c("filter cutoff negative", IP, q_only(|v| v["filter"] = json!({"cutoff_Hz": -1.5})), 422, "bad-filter", Some("/filter/cutoff_Hz")),
        c("filter cutoff at Nyquist", IP, q_only(|v| v["filter"] = json!({"cutoff_Hz": 50})), 422, "bad-filter", Some("/filter/cutoff_Hz")),
        c("filter cutoff below Nyquist but above the double-pass bound", IP, q_only(|v| v["filter"] = json!({"cutoff_Hz": 45})), 422, "bad-filter", Some("/filter/cutoff_Hz")),
        c("filter cutoff huge", IP, q_only(|v| v["filter"] = json!({"cutoff_Hz": 1e300})), 422, "bad-filter", Some("/filter/cutoff_Hz")),
        c("filter cutoff infinite", IP, Body::Raw("application/json", br#"{"model": {"id": "gaitdecomp-default-23dof"}, "filter": {"cutoff_Hz": 1e999}}"#.to_vec()), 400, "invalid-json", None),
        c("filter cutoff a string", IP, q_only(|v| v["filter"] = json!({"cutoff_Hz": "6 Hz"})), 422, "invalid-field", Some("/filter/cutoff_Hz")),
        c("filter unknown field", IP, q_only(|v| v["filter"] = json!({"order": 4})), 422, "invalid-field", Some("/filter")),
        c("filter disabled with a cutoff", IP, q_only(|v| v["filter"] = json!({"enabled": false, "cutoff_Hz": 6})), 422, "bad-option", Some("/filter")),
        c("filter with speeds given", IP, with(|v| v["filter"] = json!({"cutoff_Hz": 6})), 422, "bad-option", Some("/filter")),
        c("speeds without accelerations", IP, with(|v| { v["kinematics"].as_object_mut().unwrap().remove("accelerations"); }), 422, "missing-input", Some("/kinematics/accelerations")),
        c("accelerations without speeds", IP, with(|v| { v["kinematics"].as_object_mut().unwrap().remove("speeds"); }), 422, "missing-input", Some("/kinematics/speeds")),
        c("coordinates only, too few frames", IP, with(|v| { let k = v["kinematics"].as_object_mut().unwrap(); k.remove("speeds"); k.remove("accelerations"); }), 422, "too-few-frames", Some("/kinematics/coordinates")),
        c("coordinates only, irregular sampling", IP, q_only(|v| v["kinematics"]["time_s"] = json!([0.0, 0.01, 0.02, 0.03, 0.05, 0.06, 0.07, 0.08])), 422, "irregular-sampling", Some("/kinematics/coordinates")),
        c("multipart: filter cutoff above Nyquist", IP, q_only_mp(|p| set_part(p, "options", json!({"model_id": "gaitdecomp-default-23dof", "filter": {"cutoff_Hz": 55.5}}).to_string())), 422, "bad-filter", Some("/filter/cutoff_Hz")),
        c("multipart: filter disabled with a cutoff", IP, q_only_mp(|p| set_part(p, "options", json!({"model_id": "gaitdecomp-default-23dof", "filter": {"enabled": false, "cutoff_Hz": 3}}).to_string())), 422, "bad-option", Some("/filter")),
        c("multipart: accelerations without speeds", IP, q_only_mp(|p| { let q = p[1].1.clone(); p.push(("accelerations", q)); }), 400, "invalid-multipart", Some("speeds")),
        c("inspect: not XML", INSPECT, Body::Json(json!({"osim": "<<<"})), 422, "model-xml", Some("/osim")),
        c("inspect: unsupported", INSPECT, Body::Json(json!({"osim": UNSUPPORTED})), 422, "model-unsupported", Some("/osim")),
        c("inspect: osim missing", INSPECT, Body::Json(json!({})), 422, "invalid-field", None),
        c("inspect: wrong media type", INSPECT, Body::Raw("text/csv", b"a,b".to_vec()), 415, "unsupported-media-type", None),
        c("multipart: not multipart at all", IP, Body::Raw("multipart/form-data; boundary=XYZ", b"garbage without boundary".to_vec()), 400, "invalid-multipart", None),
        c("multipart: no boundary", IP, Body::Raw("multipart/form-data", b"--x\r\n".to_vec()), 400, "invalid-multipart", None),
        c("multipart: unknown part", IP, mp(|p| p.push(("photo", "jpg".into()))), 400, "invalid-multipart", Some("photo")),
        c("multipart: missing speeds", IP, mp(|p| p.retain(|x| x.0 != "speeds")), 400, "invalid-multipart", Some("speeds")),
        c("multipart: missing model", IP, mp(|p| set_part(p, "options", "{}".into())), 400, "invalid-multipart", Some("model")),
        c("multipart: options not JSON", IP, mp(|p| set_part(p, "options", "{side: r".into())), 400, "invalid-multipart", Some("options")),
        c("multipart: unknown option", IP, mp(|p| set_part(p, "options", json!({"model_id": "gaitdecomp-default-23dof", "speed": 3}).to_string())), 422, "invalid-field", Some("options")),
        c("multipart: bad ExternalLoads XML", IP, mp(|p| set_part(p, "external_loads", "<OpenSimDocument><ExternalLoads>".into())), 422, "external-loads-file", Some("external_loads")),
        c("multipart: GRF columns do not match", IP, mp(|p| { let g = p.iter().find(|x| x.0 == "grf").unwrap().1.replace("f0_vx", "fx_vx"); set_part(p, "grf", g); }), 422, "external-loads-file", None),
        c("multipart: broken .sto", IP, mp(|p| set_part(p, "kinematics", "q\nversion=1\nendheader\ntime\tpelvis_tilt\n0\tabc\n".into())), 422, "storage-file", Some("kinematics")),
        c("multipart: interval outside the data", IP, mp(|p| set_part(p, "options", json!({"model_id": "gaitdecomp-default-23dof", "side": "r", "interval": {"from_s": 3.0, "to_s": 4.0}}).to_string())), 422, "time-out-of-range", Some("options")),
        c("multipart: unknown model id", IP, mp(|p| set_part(p, "options", json!({"model_id": "nope"}).to_string())), 404, "unknown-model", None),
        Case { method: "GET", ..c("unknown route", "/v1/nothing", Body::Raw("", vec![]), 404, "not-found", None) },
        Case { method: "GET", ..c("wrong method", IP, Body::Raw("", vec![]), 405, "method-not-allowed", None) },
        Case { method: "GET", ..c("unknown model in path", "/v1/models/gait0", Body::Raw("", vec![]), 404, "unknown-model", None) },
        // duplicate keys: refused, the object and the key named, whichever object they are in
        c("duplicate coordinate", IP, dup(r#""knee_angle_r":["#, r#""knee_angle_r":[0,0,0,0],"knee_angle_r":["#), 422, "duplicate-key", Some("/kinematics/coordinates")).says(&["knee_angle_r", "twice"]),
        c("duplicate speed", IAA, dup_iaa(r#""speeds":{"#, r#""speeds":{"hip_flexion_l":[0,0,0,0],"#), 422, "duplicate-key", Some("/kinematics/speeds")).says(&["hip_flexion_l", "twice"]),
        c("duplicate top-level key", IP, dup(r#""side":"r""#, r#""side":"l","side":"r""#), 422, "duplicate-key", Some("/")).says(&["side", "twice"]),
        c("duplicate key in a load", IP, dup(r#""name":"right""#, r#""name":"right","name":"left""#), 422, "duplicate-key", Some("/external_loads/forces/0")).says(&["name", "twice"]),
        c("duplicate key in the second load's force", IP, dup(r#""name":"left","applied_to_body":"calcn_l","force_expressed_in_body":"ground","point_expressed_in_body":"ground","force_N":{"x""#, r#""name":"left","applied_to_body":"calcn_l","force_expressed_in_body":"ground","point_expressed_in_body":"ground","force_N":{"y":[0],"x""#), 422, "duplicate-key", Some("/external_loads/forces/1/force_N")).says(&["'y'", "twice"]),
        c("duplicate muscle force", IP, dup(r#""forces_N":{"#, r#""forces_N":{"vasti_r":[1,1,1,1],"#), 422, "duplicate-key", Some("/actuator_forces/forces_N")).says(&["vasti_r", "twice"]),
        c("duplicate key written with an escape", IP, dup(r#""knee_angle_r":["#, r#""knee_angle_r":[0,0,0,0],"knee_angle_\u0072":["#), 422, "duplicate-key", Some("/kinematics/coordinates")).says(&["knee_angle_r", "twice"]),
        c("multipart: duplicate option", IP, mp(|p| set_part(p, "options", r#"{"model_id": "gaitdecomp-default-23dof", "side": "r", "side": "l"}"#.into())), 422, "duplicate-key", Some("options")).says(&["side", "twice"]),
        c("inspect: duplicate key", INSPECT, Body::Raw("application/json", br#"{"osim": "<a/>", "osim": "<b/>"}"#.to_vec()), 422, "duplicate-key", Some("/")).says(&["osim", "twice"]),
        // the options part is JSON, the files text
        c("multipart: options as XML", IP, typed(&[("options", Some("application/xml"))]), 415, "unsupported-media-type", Some("options")).says(&["options", "application/xml"]),
        c("multipart: options as PNG", IAA, typed_iaa(&[("options", Some("image/png"))]), 415, "unsupported-media-type", Some("options")).says(&["options", "image/png"]),
        c("multipart: kinematics as PNG", IP, typed(&[("kinematics", Some("image/png"))]), 415, "unsupported-media-type", Some("kinematics")).says(&["kinematics", "image/png"]),
        c("multipart: grf as a zip", IAA, typed_iaa(&[("grf", Some("application/zip"))]), 415, "unsupported-media-type", Some("grf")).says(&["grf", "application/zip"]),
        c("multipart: part in Latin-1", IP, typed(&[("kinematics", Some("text/plain; charset=iso-8859-1"))]), 415, "unsupported-media-type", Some("kinematics")).says(&["kinematics", "iso-8859-1"]),
        c("multipart: part not UTF-8", IP, Body::Typed({ let mut p = typed_parts(&[]); p[1].1.extend_from_slice(&[0xff, 0xfe]); p }), 400, "invalid-multipart", Some("kinematics")).says(&["kinematics", "UTF-8"]),
        c("two Content-Type headers", IP, Body::Headers(vec![("content-type", "application/json"), ("content-type", "multipart/form-data; boundary=x")], base().to_string().into_bytes()), 400, "invalid-header", None).says(&["Content-Type", "twice"]),
        c("two Content-Type headers on inspect", INSPECT, Body::Headers(vec![("content-type", "application/json"), ("content-type", "application/json")], br#"{"osim": "<a/>"}"#.to_vec()), 400, "invalid-header", None).says(&["Content-Type", "twice"]),
        // siblings: what else would be read as something it is not
        c("multipart: part in base64", IP, raw_part("Content-Disposition: form-data; name=\"kinematics\"\r\nContent-Transfer-Encoding: base64", "dGltZQ=="), 415, "unsupported-media-type", Some("kinematics")).says(&["kinematics", "base64"]),
        c("gzip body", IP, Body::Headers(vec![("content-type", "application/json"), ("content-encoding", "gzip")], vec![0x1f, 0x8b, 8, 0]), 415, "unsupported-media-type", None).says(&["Content-Encoding", "gzip"]),
        c("JSON in Latin-1", IP, Body::Raw("application/json; charset=iso-8859-1", base().to_string().into_bytes()), 415, "unsupported-media-type", None).says(&["iso-8859-1"]),
        c("inspect: XML in UTF-16", INSPECT, Body::Raw("application/xml; charset=utf-16", b"<a/>".to_vec()), 415, "unsupported-media-type", None).says(&["utf-16"]),
        c("options in the query string", "/v1/induced-positions?stride=2", Body::Json(base()), 400, "invalid-query", None).says(&["stride=2", "ignored"]),
        Case { method: "GET", ..c("query on a GET route", "/v1/models?id=x", Body::Raw("", vec![]), 400, "invalid-query", None).says(&["id=x"]) },
        c("contact body twice", IP, with(|v| v["contact"]["bodies"] = json!(["calcn_r", "calcn_l", "calcn_r"])), 422, "bad-option", Some("/contact/bodies/2")).says(&["calcn_r", "twice"]),
        c("no contact, with bodies", IP, with(|v| v["contact"] = json!({"model": "none", "bodies": ["calcn_r"]})), 422, "bad-option", Some("/contact")).says(&["none", "bodies"]),
        c("multipart: no contact, with a threshold", IAA, iaa_mp(|p| set_part(p, "options", json!({"model_id": "gaitdecomp-default-23dof", "contact": {"model": "none", "force_threshold_N": 50}}).to_string())), 422, "bad-option", Some("options")).says(&["none", "force_threshold_N"]),
        c("IAA times twice", IAA, with(|v| { v.as_object_mut().unwrap().remove("side"); v["interval"] = json!({"times_s": [0.01, 0.02, 0.01]}); }), 422, "bad-interval", Some("/interval/times_s/2")).says(&["0.01", "twice"]),
        c("IAA times empty", IAA, with(|v| { v.as_object_mut().unwrap().remove("side"); v["interval"] = json!({"times_s": []}); }), 422, "bad-interval", Some("/interval/times_s")).says(&["empty"]),
        c("times twice", IP, with(|v| v["interval"] = json!({"times_s": [0.0, 0.01, 0.01]})), 422, "bad-interval", Some("/interval/times_s/2")).says(&["0.01", "twice"]),
        c("two loads of one name", IP, with(|v| v["external_loads"]["forces"][1]["name"] = json!("right")), 422, "external-loads-data", Some("/external_loads/forces/1/name")).says(&["right", "earlier"]),
        c("a load without a name", IP, with(|v| v["external_loads"]["forces"][0]["name"] = json!(" ")), 422, "external-loads-data", Some("/external_loads/forces/0/name")).says(&["no name"]),
        c("group member twice", IP, with(|v| v["groups"] = json!({"custom": {"knee": ["vasti_r", "vasti_r"]}})), 422, "invalid-groups", Some("/groups/custom/knee/1")).says(&["vasti_r", "twice"]),
        c("group without a name", IP, with(|v| v["groups"] = json!({"custom": {"": ["vasti_r"]}})), 422, "invalid-groups", Some("/groups/custom")).says(&["no name"]),
        // input echoed in a problem is cut to an excerpt that says how long it was
        c("model id of 1.9 MB", IP, with(|v| v["model"] = json!({"id": "m".repeat(1_900_000)})), 404, "unknown-model", Some("/model/id")).says(&["mmm…", "1900000 characters"]).short(),
        c("coordinate name of 1 MB", IP, with(|v| v["kinematics"]["coordinates"]["k".repeat(1 << 20)] = json!([0.0, 0.0, 0.0, 0.0])), 422, "unknown-coordinate", Some("/kinematics/coordinates/kkk")).says(&["kkk…", "1048576 characters"]).short(),
        c("unknown field of 1 MB", IP, with(|v| v["z".repeat(1 << 20)] = json!(1)), 422, "invalid-field", None).says(&["zzz…", "1048576 characters"]).short(),
        c("multipart: unknown part of 1 MB name", IP, mp(|p| p.push((Box::leak("p".repeat(1 << 19).into_boxed_str()), "x".into()))), 400, "invalid-multipart", None).says(&["ppp…", "524288 characters"]).short(),
    ]
}

const UNSUPPORTED: &str = r#"<OpenSimDocument Version="40000"><Model name="m"><Ground name="ground"/>
<BodySet><objects><Body name="b"><mass>1</mass><mass_center>0 0 0</mass_center><inertia>1 1 1 0 0 0</inertia></Body></objects></BodySet>
<JointSet><objects><BallJoint name="ball"><socket_parent_frame>/ground</socket_parent_frame><socket_child_frame>/bodyset/b</socket_child_frame></BallJoint></objects></JointSet>
</Model></OpenSimDocument>"#;

#[test]
fn malformed_requests_get_their_own_4xx_problem() {
    let server = start(|c| {
        c.body_limit = 2 * 1024 * 1024;
        c.max_frames = 10_000;
    });
    let cases = cases();
    assert!(cases.len() >= 40, "{} cases", cases.len());
    let mut names = std::collections::BTreeSet::new();
    let mut failures = Vec::new();
    let mut titles: std::collections::BTreeMap<String, std::collections::BTreeSet<String>> =
        Default::default();
    for case in &cases {
        assert!(names.insert(case.name), "duplicate case {}", case.name);
        let (status, ct, challenge, p) = send(&server, case);
        let kind = p["type"]
            .as_str()
            .unwrap_or("")
            .trim_start_matches("urn:gaitdecomp:problem:")
            .to_string();
        titles
            .entry(kind.clone())
            .or_default()
            .insert(p["title"].as_str().unwrap_or("").to_string());
        let at_ok = case.at.is_none_or(|at| {
            p["pointer"].as_str().is_some_and(|x| x.starts_with(at))
                || p["part"].as_str() == Some(at)
        });
        let ok = status == case.status
            && ct == "application/problem+json"
            && kind == case.kind
            && at_ok
            && p["status"] == status
            && p["detail"].as_str().is_some_and(|d| !d.is_empty())
            && p["title"].is_string()
            && p["request_id"].is_string()
            && p.get("frames").is_none()
            && p.get("at_t1").is_none()
            && case
                .detail
                .iter()
                .all(|w| p["detail"].as_str().is_some_and(|d| d.contains(w)))
            && (!case.hint || p["hint"].as_str().is_some_and(|h| !h.is_empty()))
            && (!case.short || p.to_string().len() <= 2048)
            && challenge.as_deref() == case.challenge;
        if !ok {
            failures.push(format!(
                "{}: expected {} {} at {:?}, got {status} {ct} {p}",
                case.name, case.status, case.kind, case.at
            ));
        }
        assert!(status != 500 && status != 200, "{}: {status}", case.name);
    }
    // One title per problem type (RFC 9457), whichever layer found the problem.
    for (kind, t) in &titles {
        if t.len() != 1 {
            failures.push(format!("type {kind} has {} titles: {t:?}", t.len()));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} cases wrong:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
    // and the service still answers
    let (s, _, _) = post_json(&format!("{}{IP}", server.url()), &base());
    assert_eq!(s, 200);
}

/// Sends a case's request to `server`: (status, content type, `WWW-Authenticate`, body).
fn send(server: &Server, case: &Case) -> (u16, String, Option<String>, Value) {
    let url = format!("{}{}", server.url(), case.path);
    let cl = client();
    let mut oversize = 0;
    let r = match &case.body {
        Body::Oversize(n) => {
            oversize = *n;
            None
        }
        Body::Json(v) => Some(
            cl.post(&url)
                .header("content-type", "application/json")
                .body(v.to_string())
                .send(),
        ),
        Body::Raw(ct, b) if case.method == "GET" => {
            let _ = (ct, b);
            Some(cl.get(&url).send())
        }
        Body::Raw(ct, b) => Some(
            cl.post(&url)
                .header("content-type", *ct)
                .body(b.clone())
                .send(),
        ),
        Body::Multipart(parts) => {
            let mut form = Form::new();
            for (n, t) in parts {
                form = form.part(*n, Part::text(t.clone()));
            }
            Some(cl.post(&url).multipart(form).send())
        }
        Body::Typed(parts) => {
            let mut form = Form::new();
            for (n, t, ct) in parts {
                let mut part = Part::bytes(t.clone());
                if let Some(ct) = ct {
                    part = part.mime_str(ct).unwrap();
                }
                form = form.part(*n, part);
            }
            Some(cl.post(&url).multipart(form).send())
        }
        Body::Headers(headers, b) => {
            let mut r = cl.post(&url).body(b.clone());
            for (k, v) in headers {
                r = r.header(*k, *v);
            }
            Some(r.send())
        }
    };
    let (status, ct, challenge, p) = match r {
        Some(r) => {
            let r = r.expect("request");
            let challenge = r
                .headers()
                .get("www-authenticate")
                .map(|v| v.to_str().unwrap().to_string());
            let (s, ct, p) = answer(r);
            (s, ct, challenge, p)
        }
        None => {
            let (s, ct, p) = raw_oversize(&server.addr, case.path, oversize);
            (s, ct, None, p)
        }
    };
    (status, ct, challenge, p)
}

/// POSTs `n` bytes with a Content-Length over a raw socket, ignoring write errors (the server
/// may refuse before reading), and reads the answer.
fn raw_oversize(addr: &std::net::SocketAddr, path: &str, n: usize) -> (u16, String, Value) {
    use std::io::{Read, Write};
    let mut s = std::net::TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(std::time::Duration::from_secs(10)))
        .unwrap();
    let head = format!("POST {path} HTTP/1.1\r\nhost: 127.0.0.1\r\ncontent-type: application/json\r\ncontent-length: {n}\r\n\r\n");
    let _ = s.write_all(head.as_bytes());
    let _ = s.write_all(&vec![b' '; n]);
    let mut buf = Vec::new();
    let _ = s.read_to_end(&mut buf);
    let text = String::from_utf8_lossy(&buf).to_string();
    let status: u16 = text
        .split_whitespace()
        .nth(1)
        .and_then(|x| x.parse().ok())
        .unwrap_or(0);
    let ct = text
        .lines()
        .find(|l| l.to_ascii_lowercase().starts_with("content-type:"))
        .map(|l| l[13..].trim().to_string())
        .unwrap_or_default();
    let body = text.split("\r\n\r\n").nth(1).unwrap_or("");
    (
        status,
        ct,
        serde_json::from_str(body).unwrap_or(Value::Null),
    )
}

/// The kinds no request can provoke, and why (each is a kind of the enumeration: checked).
const NOT_OVER_HTTP: &[(&str, &str)] = &[
    ("bad-speeds", "u̇ from the speeds' spline is the CLI static optimization's input; a request sends speeds and accelerations both, or neither"),
    ("cannot-write", "the CLI's --sto files"),
    ("file-unwritable", "the CLI's --report file"),
    ("file-unreadable", "the CLI's groups file"),
    ("fixture", "the CLI's make-fixture"),
    ("report-failed", "the CLI's report; the service's is an internal-error"),
    ("conflicting-forces", "a request giving forces and asking for them is refused first, as bad-forces or invalid-multipart"),
    ("invalid-activation-exponent", "the service has no activation exponent"),
    ("passive-fiber-force-without-static-optimization", "the service has no passive fiber force option"),
    ("muscle-passive-force-undefined", "the service has no passive fiber force option"),
    ("shutting-down", "answered only while the server drains, between its stop and its last connection"),
];

/// The kinds a request can provoke only with a model or trial built to break a solver: not
/// provoked here (their wording is typed like every other's: hints name options as `Setting`s).
const NOT_PROVOKED: &[(&str, &str)] = &[
    (
        "bad-kinematics",
        "a coordinate series no spline fits (finite, increasing times: none found)",
    ),
    (
        "force-velocity-diverged",
        "a muscle whose force-velocity inversion diverges",
    ),
    (
        "muscle-capacity-undefined",
        "a muscle without force capacity at a frame",
    ),
    (
        "muscle-curve-failed",
        "a Millard muscle whose curves cannot be built",
    ),
    (
        "invalid-muscle",
        "a Millard muscle with an invalid curve property",
    ),
    (
        "singular-mass-matrix",
        "a model whose mass matrix is singular at a frame",
    ),
    (
        "singular-contact-constraint",
        "contact constraints that are linearly dependent at a frame",
    ),
    (
        "unsupported-constraints",
        "chained couplers or prescribed coordinates in static optimization",
    ),
    (
        "unsupported-force-element",
        "a force element class the loader keeps but the analysis cannot evaluate",
    ),
    (
        "static-optimization-infeasible",
        "a trial the model's actuators cannot move",
    ),
];

/// Where a problem string names a CLI flag or a Rust type: the words a caller of the HTTP API
/// neither sent nor can use.
fn foreign_words(s: &str) -> Vec<String> {
    let mut out = Vec::new();
    let b = s.as_bytes();
    for (i, _) in s.match_indices("--") {
        let before_ok = i == 0 || b" \t\n(\"'`".contains(&b[i - 1]);
        if before_ok && b.get(i + 2).is_some_and(|c| c.is_ascii_lowercase()) {
            out.push(format!("CLI flag at {i}"));
        }
    }
    for w in [
        "struct ", "enum ", "Json", "Vec<", "Option<", "f64", "usize", "::",
    ] {
        if s.contains(w) {
            out.push(format!("Rust word {w:?}"));
        }
    }
    out
}

#[test]
fn foreign_words_are_found() {
    assert!(foreign_words(r#"pass "side": "r" or "side": "l""#).is_empty());
    for s in [
        "pass --side r",
        "(--forces)",
        "--from/--to: the interval",
        "expected struct EventsJson",
        "expected f64",
        "Vec<String>",
        "crate::Error",
    ] {
        assert!(!foreign_words(s).is_empty(), "{s}");
    }
    for s in [
        "a range -- of values",
        "see GET /openapi.json",
        "urn:gaitdecomp:problem:x",
    ] {
        assert!(foreign_words(s).is_empty(), "{s}");
    }
}

/// Every string of a problem (title, detail, hint, pointer, ...), with its field.
fn strings(v: &Value, at: &str, out: &mut Vec<(String, String)>) {
    match v {
        Value::String(s) => out.push((at.to_string(), s.clone())),
        Value::Array(a) => a
            .iter()
            .enumerate()
            .for_each(|(i, x)| strings(x, &format!("{at}/{i}"), out)),
        Value::Object(o) => o
            .iter()
            .for_each(|(k, x)| strings(x, &format!("{at}/{k}"), out)),
        _ => {}
    }
}

/// Requests of the kinds the table of malformed requests does not reach.
fn more_cases() -> Vec<Case> {
    let c = |name, path, body, status, kind| Case {
        name,
        method: "POST",
        path,
        body,
        status,
        kind,
        at: None,
        detail: &[],
        hint: false,
        short: false,
        challenge: None,
    };
    let zero_stiffness = DEFAULT_MODEL_OSIM.replacen(
        "<upper_stiffness>0.7582</upper_stiffness>",
        "<upper_stiffness>0</upper_stiffness>",
        1,
    );
    assert_ne!(zero_stiffness, DEFAULT_MODEL_OSIM);
    let negative_mass = {
        let i = DEFAULT_MODEL_OSIM.find("<mass>").unwrap() + "<mass>".len();
        let j = i + DEFAULT_MODEL_OSIM[i..].find('<').unwrap();
        format!("{}-1{}", &DEFAULT_MODEL_OSIM[..i], &DEFAULT_MODEL_OSIM[j..])
    };
    let no_forces = {
        let i = DEFAULT_MODEL_OSIM.find("<ForceSet").unwrap();
        let end = "</ForceSet>";
        let j = DEFAULT_MODEL_OSIM.find(end).unwrap() + end.len();
        format!("{}{}", &DEFAULT_MODEL_OSIM[..i], &DEFAULT_MODEL_OSIM[j..])
    };
    let rigid = DEFAULT_MODEL_OSIM.replacen("Thelen2003Muscle", "RigidTendonMuscle", 2);
    let inline = |osim: String, estimate: bool| {
        with(move |v| {
            v["model"] = json!({"osim": osim});
            if estimate {
                v["actuator_forces"] = json!({"from": "static_optimization"});
            }
        })
    };
    let four_frames_q_only = files()
        .into_iter()
        .filter(|(n, _)| *n != "speeds" && *n != "accelerations")
        .collect::<Vec<_>>();
    let other_grid_speeds = {
        let dir = scratch(&unique("errors-grid"));
        let t = write_trial_files(&standing_request(5, Some(20.0)), &dir);
        let u = std::fs::read_to_string(&t.u).unwrap();
        let _ = std::fs::remove_dir_all(dir);
        u
    };
    vec![
        c(
            "inline model with a zero-stiffness limit force",
            IP,
            inline(zero_stiffness.clone(), false),
            422,
            "invalid-force-element",
        ),
        c(
            "multipart: model with a zero-stiffness limit force",
            IP,
            mp(|p| {
                set_part(p, "options", json!({"side": "r"}).to_string());
                p.push(("model", zero_stiffness));
            }),
            422,
            "invalid-force-element",
        ),
        c(
            "inline model with a negative mass",
            IP,
            inline(negative_mass.clone(), false),
            422,
            "model-invalid",
        ),
        c(
            "multipart: model with a negative mass",
            IAA,
            iaa_mp(|p| {
                set_part(p, "options", "{}".into());
                p.push(("model", negative_mass));
            }),
            422,
            "model-invalid",
        ),
        c(
            "static optimization of a model without actuators",
            IP,
            inline(no_forces, true),
            422,
            "no-actuators",
        ),
        c(
            "static optimization of rigid-tendon muscles",
            IP,
            inline(rigid, true),
            422,
            "unsupported-muscle-class",
        ),
        c(
            "implausible muscle force",
            IP,
            with(|v| v["actuator_forces"]["forces_N"]["vasti_r"] = json!([1e9, 1e9, 1e9, 1e9])),
            422,
            "implausible-value",
        ),
        c(
            "forces both sent and asked for",
            IP,
            with(|v| v["actuator_forces"]["from"] = json!("static_optimization")),
            422,
            "bad-forces",
        ),
        c(
            "inspect: model not UTF-8",
            INSPECT,
            Body::Raw("application/xml", vec![b'<', 0xff, 0xfe, b'>']),
            422,
            "invalid-encoding",
        ),
        c(
            "HTML report of an analysis that cannot be one",
            IAA,
            Body::Headers(
                vec![
                    ("content-type", "application/json"),
                    ("accept", "image/png"),
                ],
                base().to_string().into_bytes(),
            ),
            406,
            "not-acceptable",
        ),
        c(
            "multipart: coordinates only, too few frames",
            IP,
            Body::Multipart(four_frames_q_only),
            422,
            "too-few-frames",
        ),
        c(
            "multipart: speeds on another time grid",
            IP,
            mp(|p| set_part(p, "speeds", other_grid_speeds)),
            422,
            "time-grid-mismatch",
        ),
        c(
            "a panic in the analysis",
            IP,
            Body::Headers(
                vec![
                    ("content-type", "application/json"),
                    ("x-gaitdecomp-test-panic", "1"),
                ],
                base().to_string().into_bytes(),
            ),
            500,
            "internal-error",
        ),
    ]
}

/// Problem kinds seen, by the kind of body that provoked them.
type Seen = std::collections::BTreeMap<String, std::collections::BTreeSet<&'static str>>;

/// Records a problem's kind (`body`: how it was provoked) and any foreign word in its strings.
fn check(
    seen: &mut Seen,
    failures: &mut Vec<String>,
    name: &str,
    body: &'static str,
    status: u16,
    p: &Value,
) {
    let kind = p["type"]
        .as_str()
        .unwrap_or("")
        .trim_start_matches("urn:gaitdecomp:problem:")
        .to_string();
    if status < 400 || kind.is_empty() {
        failures.push(format!("{name}: no problem ({status}): {p}"));
        return;
    }
    let mut all = Vec::new();
    strings(p, "", &mut all);
    for (field, text) in all {
        for w in foreign_words(&text) {
            failures.push(format!("{name} ({kind}): {field} has a {w}: {text:?}"));
        }
    }
    seen.entry(kind).or_default().insert(body);
}

/// Every problem type the service can answer ([`problem_kinds`]: its own and the library's),
/// provoked over a real server with JSON and, where the kind can arise there, multipart
/// requests: none names a CLI flag or a Rust type in any of its strings. The kinds no request
/// can provoke are listed with why; the lists and the enumeration are checked against each other.
#[test]
fn every_problem_type_is_worded_for_the_wire() {
    use gaitdecomp::service::error::problem_kinds;
    let mut seen = Seen::new();
    let mut failures = Vec::new();
    let body_kind = |b: &Body| match b {
        Body::Multipart(_) | Body::Typed(_) => "multipart",
        Body::Raw(ct, _) if ct.starts_with("multipart/") => "multipart",
        _ => "json",
    };

    let server = start(|c| {
        c.body_limit = 2 * 1024 * 1024;
        c.max_frames = 10_000;
    });
    let (table, more) = (cases(), more_cases());
    for case in table.iter().chain(&more) {
        let (status, _, _, p) = send(&server, case);
        if more.iter().any(|m| m.name == case.name) {
            let kind = p["type"].as_str().unwrap_or("");
            if status != case.status || !kind.ends_with(&format!(":{}", case.kind)) {
                failures.push(format!(
                    "{}: expected {} {}, got {status} {p}",
                    case.name, case.status, case.kind
                ));
            }
        }
        check(
            &mut seen,
            &mut failures,
            case.name,
            body_kind(&case.body),
            status,
            &p,
        );
    }

    // Kinds of a server configured for them.
    let dir = scratch(&unique("errors-keys"));
    let keys = dir.join("keys.txt");
    std::fs::write(&keys, "key-one\n").unwrap();
    let keyed = start(|c| c.api_keys_file = Some(keys.clone()));
    for (name, auth) in [
        ("no API key", None),
        ("a wrong API key", Some("Bearer nope")),
    ] {
        let mut r = client().get(format!("{}/v1/models", keyed.url()));
        if let Some(a) = auth {
            r = r.header("authorization", a);
        }
        let (status, _, p) = answer(r.send().unwrap());
        check(&mut seen, &mut failures, name, "json", status, &p);
    }
    let _ = std::fs::remove_dir_all(dir);
    let hurried = start(|c| c.deadline = std::time::Duration::from_millis(1));
    let (status, _, p) = post_json(
        &format!("{}{IP}", hurried.url()),
        &standing_request(200, Some(10.0)),
    );
    check(
        &mut seen,
        &mut failures,
        "a deadline of 1 ms",
        "json",
        status,
        &p,
    );
    // One worker, no queue: a request while a long one runs finds the pool full.
    let busy = start(|c| {
        c.workers = 1;
        c.queue = 0;
        c.max_frames = 100_000;
        c.body_limit = 64 * 1024 * 1024;
    });
    let url = format!("{}{IP}", busy.url());
    let long = standing_request(3000, Some(10.0));
    // Whichever of the two finds the worker busy is answered 503: the long one, sent while a
    // short one runs, or a short one while the long one runs. Tried a few times (it is a race).
    let mut overloaded = None;
    for _ in 0..5 {
        let slow = {
            let (url, long) = (url.clone(), long.clone());
            std::thread::spawn(move || post_json(&url, &long))
        };
        for _ in 0..400 {
            let (status, _, p) = post_json(&url, &base());
            if status == 503 {
                overloaded = Some((status, p));
                break;
            }
            if slow.is_finished() {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(2));
        }
        if let Ok((503, _, p)) = slow.join() {
            overloaded = overloaded.or(Some((503, p)));
        }
        if overloaded.is_some() {
            break;
        }
    }
    match overloaded {
        Some((status, p)) => check(
            &mut seen,
            &mut failures,
            "the pool full",
            "json",
            status,
            &p,
        ),
        None => failures.push("the pool was never full: no overloaded problem".into()),
    }

    // Every kind provoked, or listed with why it cannot be.
    let kinds = problem_kinds();
    for (k, why) in NOT_OVER_HTTP.iter().chain(NOT_PROVOKED) {
        assert!(kinds.contains(k), "{k} ({why}) is not a problem kind");
        if seen.contains_key(*k) {
            failures.push(format!(
                "{k} is listed as not provoked, but was: drop it from the list"
            ));
        }
    }
    for k in &kinds {
        let listed = NOT_OVER_HTTP
            .iter()
            .chain(NOT_PROVOKED)
            .any(|(n, _)| n == k);
        if !listed && !seen.contains_key(*k) {
            failures.push(format!("kind {k} was not provoked"));
        }
    }
    for k in seen.keys() {
        if !kinds.contains(&k.as_str()) {
            failures.push(format!(
                "kind {k} was answered but is not in the enumeration"
            ));
        }
    }
    // The kinds found in request data are found in multipart requests too.
    for k in [
        "storage-file",
        "external-loads-file",
        "model-xml",
        "model-invalid",
        "missing-actuator",
        "unknown-contact-body",
        "bad-filter",
        "bad-option",
        "bad-interval",
        "time-out-of-range",
        "too-few-frames",
        "invalid-force-element",
        "invalid-field",
        "duplicate-key",
        "invalid-multipart",
        "unsupported-media-type",
    ] {
        if !seen.get(k).is_some_and(|b| b.contains("multipart")) {
            failures.push(format!("{k} was not provoked by a multipart request"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// A hint that names an option names the request's field, with the value to send, in a JSON
/// body and in the multipart options alike (the CLI names its flags: tests/iaa_errors.rs).
#[test]
fn hints_name_the_request_fields() {
    let server = start(|_| {});
    let url = format!("{}{IP}", server.url());
    let mut no_side = base();
    no_side.as_object_mut().unwrap().remove("side");
    no_side["interval"] = json!({"start_event": "toe-off", "end_event": "heel-strike"});
    let (s, _, p) = post_json(&url, &no_side);
    assert_eq!((s, p["pointer"].as_str()), (422, Some("/side")), "{p}");
    assert_eq!(
        p["hint"].as_str(),
        Some(r#"pass "side": "r" or "side": "l""#),
        "{p}"
    );
    let mut degrees = base();
    degrees["kinematics"]["angle_unit"] = json!("deg");
    let (s, _, p) = post_json(&url, &degrees);
    assert_eq!(s, 422, "{p}");
    assert!(
        p["hint"]
            .as_str()
            .is_some_and(|h| h.contains(r#""angle_unit": "rad""#)),
        "{p}"
    );
    // multipart: the pointer into the options part
    let mut parts = files();
    set_part(
        &mut parts,
        "options",
        json!({"model_id": "gaitdecomp-default-23dof", "interval": {"start_event": "toe-off", "end_event": "heel-strike"}}).to_string(),
    );
    let (s, _, _, p) = send(
        &server,
        &Case {
            name: "multipart events without a side",
            method: "POST",
            path: IP,
            body: Body::Multipart(parts),
            status: 422,
            kind: "missing-input",
            at: None,
            detail: &[],
            hint: true,
            short: false,
            challenge: None,
        },
    );
    assert_eq!(
        (s, p["part"].as_str(), p["pointer"].as_str()),
        (422, Some("options"), Some("/side")),
        "{p}"
    );
    assert_eq!(
        p["hint"].as_str(),
        Some(r#"pass "side": "r" or "side": "l""#)
    );
}
