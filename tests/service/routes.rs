//! Every route of the service over real HTTP, JSON and multipart; the service's numbers equal
//! the CLI's (the library's file-reading path) bit for bit, on the built-in model (no shared
//! data needed) and on the ../shared gait2354 trial.

use crate::common;
use crate::support::*;
use reqwest::blocking::multipart::{Form, Part};
use serde_json::{json, Value};

/// `gaitdecomp analyze` on the files, with extra flags, values at t1 only (the service's
/// default, `time_series` not asked).
fn cli_analyze(files: &TrialFiles, extra: &[&str]) -> Value {
    let mut a = vec!["--no-time-series"];
    a.extend(extra);
    cli_on_files("analyze", files, &a)
}

/// `gaitdecomp <command>` (`iaa` or `analyze`) on the files, with extra flags.
fn cli_on_files(command: &str, files: &TrialFiles, extra: &[&str]) -> Value {
    let mut a = vec![
        command,
        "--model",
        p(&files.model),
        "--kinematics",
        p(&files.q),
        "--external-loads",
        p(&files.grf_xml),
    ];
    // an empty path: speeds and accelerations derived from q (the CLI's path for IK output)
    if !files.u.as_os_str().is_empty() {
        a.extend(["--speeds", p(&files.u), "--accelerations", p(&files.udot)]);
    }
    if let Some(f) = &files.forces {
        a.extend(["--forces", p(f)]);
    }
    a.extend(extra);
    cli(&a)
}

#[test]
fn built_in_model_json_and_multipart_equal_the_cli_bit_for_bit() {
    let server = start(|_| {});
    let url = format!("{}/v1/induced-positions", server.url());
    let req = standing_request(12, Some(50.0));
    let (status, ct, body) = post_json(&url, &req);
    assert_eq!(status, 200, "{body}");
    assert!(ct.starts_with("application/json"));
    assert_eq!(body["computed_by"]["model_id"], "gaitdecomp-default-23dof");
    let dir = scratch("builtin");
    let files = write_trial_files(&req, &dir);
    let cli = cli_analyze(&files, &["--side", "r"]);
    assert_eq!(
        numbers(&body),
        numbers(&cli),
        "JSON route differs from the CLI"
    );
    assert!(
        body["at_t1"]["contributors"].get("vasti_r").is_some(),
        "per-muscle contributions"
    );
    assert!(body["joint_moment_decomposition"].is_object());

    // the same files as multipart
    let form = Form::new()
        .part(
            "options",
            Part::text(json!({"model_id": "gaitdecomp-default-23dof", "side": "r"}).to_string())
                .mime_str("application/json")
                .unwrap(),
        )
        .part(
            "kinematics",
            Part::text(std::fs::read_to_string(&files.q).unwrap()).file_name("q.sto"),
        )
        .part(
            "speeds",
            Part::text(std::fs::read_to_string(&files.u).unwrap()).file_name("u.sto"),
        )
        .part(
            "accelerations",
            Part::text(std::fs::read_to_string(&files.udot).unwrap()).file_name("dudt.sto"),
        )
        .part(
            "forces",
            Part::text(std::fs::read_to_string(files.forces.as_ref().unwrap()).unwrap())
                .file_name("forces.sto"),
        )
        .part(
            "external_loads",
            Part::text(std::fs::read_to_string(&files.grf_xml).unwrap()).file_name("grf.xml"),
        )
        .part(
            "grf",
            Part::text(std::fs::read_to_string(&files.grf_mot).unwrap()).file_name("grf.mot"),
        );
    let (status, _, mp) = answer(client().post(&url).multipart(form).send().unwrap());
    assert_eq!(status, 200, "{mp}");
    assert_eq!(
        numbers(&mp),
        numbers(&cli),
        "multipart route differs from the CLI"
    );

    assert!(body.get("time_series").is_none(), "series only when asked");

    // with the per-frame series asked: the CLI's full document
    let mut with_series = req.clone();
    with_series["time_series"] = json!(true);
    let (status, _, b) = post_json(&url, &with_series);
    assert_eq!(status, 200, "{b}");
    let cli_full = cli_on_files("analyze", &files, &["--side", "r"]);
    assert!(cli_full["time_series"]["contributors"]["vasti_r"].is_array());
    assert_eq!(
        numbers(&b),
        numbers(&cli_full),
        "time_series differ from the CLI"
    );

    // inline model (osim text) gives the same numbers
    let mut inline = req.clone();
    inline["model"] = json!({"osim": gaitdecomp::service::models::DEFAULT_MODEL_OSIM});
    let (status, _, b) = post_json(&url, &inline);
    assert_eq!(status, 200);
    assert_eq!(b["computed_by"]["model_id"], "inline");
    assert_eq!(numbers(&b), numbers(&cli));
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn induced_accelerations_equal_the_cli_bit_for_bit() {
    let server = start(|_| {});
    let url = format!("{}/v1/induced-accelerations", server.url());
    let mut req = standing_request(6, Some(30.0));
    req.as_object_mut().unwrap().remove("side");
    req["interval"] = json!({"from_s": 0.01, "to_s": 0.04});
    let (status, _, body) = post_json(&url, &req);
    assert_eq!(status, 200, "{body}");
    let dir = scratch("iaa");
    let files = write_trial_files(&req, &dir);
    assert!(
        files.forces.is_some(),
        "the fixture request carries muscle forces"
    );
    let cli = cli_on_files("iaa", &files, &["--from", "0.01", "--to", "0.04"]);
    assert_eq!(numbers(&body), numbers(&cli));
    assert_eq!(body["frames"].as_array().unwrap().len(), 4);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn spec_examples_are_real_requests() {
    let server = start(|_| {});
    let (s, _, b) = post_json(
        &format!("{}/v1/induced-positions", server.url()),
        &example("standing_positions"),
    );
    assert_eq!(s, 200, "{b}");
    assert!(b["joint_moment_decomposition"]["induced_velocities"].is_object());
    assert_eq!(b["events"]["side"], "r");
    let (s, _, b) = post_json(
        &format!("{}/v1/induced-positions", server.url()),
        &example("standing_positions_from_q"),
    );
    assert_eq!(s, 200, "{b}");
    let processing = b["processing"]["kinematics"].as_str().unwrap();
    assert!(processing.contains("cutoff 8 Hz"), "{processing}");
    assert_eq!(b["method"]["n_frames"], 6);
    let (s, _, b) = post_json(
        &format!("{}/v1/induced-accelerations", server.url()),
        &example("standing_accelerations"),
    );
    assert_eq!(s, 200, "{b}");
    assert_eq!(b["variant"], "joint_moments");
    // standing still with body weight under both feet: both feet constrained
    assert_eq!(b["frames"][0]["contact_active"]["calcn_r"], true);
    assert_eq!(b["frames"][0]["contact_active"]["calcn_l"], true);
    let (s, _, b) = post_json(
        &format!("{}/v1/models/inspect", server.url()),
        &example("inspect_pendulum"),
    );
    assert_eq!(s, 200, "{b}");
    assert_eq!(b["coordinates"][0]["name"], "theta");
    assert_eq!(b["muscles"][0]["name"], "strap");
}

#[test]
fn models_health_metrics_openapi_request_id() {
    let server = start(|_| {});
    let u = server.url();
    let (s, _, b) = get(&format!("{u}/v1/models"));
    assert_eq!(s, 200);
    assert_eq!(b["models"][0]["id"], "gaitdecomp-default-23dof");
    assert_eq!(b["models"][0]["n_coordinates"], 23);
    assert_eq!(b["models"][0]["n_muscles"], 42);
    let (s, _, b) = get(&format!("{u}/v1/models/gaitdecomp-default-23dof"));
    assert_eq!(s, 200);
    assert_eq!(b["coordinates"].as_array().unwrap().len(), 23);
    let groups: Vec<&str> = b["muscles"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|m| m["anatomical_group"].as_str())
        .collect();
    assert!(!groups.is_empty(), "muscles have their groups");
    let (s, ct, b) = get(&format!("{u}/v1/models/nope"));
    assert_eq!((s, ct.as_str()), (404, "application/problem+json"));
    assert_eq!(b["type"], "urn:gaitdecomp:problem:unknown-model");
    let osim = gaitdecomp::service::models::DEFAULT_MODEL_OSIM;
    let (s, _, b) = post_raw(
        &format!("{u}/v1/models/inspect"),
        "application/xml",
        osim.as_bytes().to_vec(),
    );
    assert_eq!(s, 200);
    assert_eq!(b["bodies"].as_array().unwrap().len(), 10);
    assert_eq!(get(&format!("{u}/healthz")).2["status"], "ok");
    let (s, _, b) = get(&format!("{u}/readyz"));
    assert_eq!((s, b["status"].as_str()), (200, Some("ready")));
    let (s, _, b) = get(&format!("{u}/openapi.json"));
    assert_eq!(s, 200);
    assert_eq!(b["openapi"], "3.1.0");
    // request id: propagated, or generated
    let r = client()
        .get(format!("{u}/healthz"))
        .header("x-request-id", "lab-42")
        .send()
        .unwrap();
    assert_eq!(r.headers()["x-request-id"], "lab-42");
    let r = client().get(format!("{u}/healthz")).send().unwrap();
    assert!(!r.headers()["x-request-id"].is_empty());
    let (_, _, p) = answer(
        client()
            .get(format!("{u}/v1/models/x"))
            .header("x-request-id", "abc-1")
            .send()
            .unwrap(),
    );
    assert_eq!(p["request_id"], "abc-1");
    assert_eq!(p["instance"], "/v1/models/x");
    // a malformed id (a space, a newline: unsafe in a log line) is replaced by ours
    let r = client()
        .get(format!("{u}/v1/models/x"))
        .header("x-request-id", "two words")
        .send()
        .unwrap();
    let ours = r.headers()["x-request-id"].to_str().unwrap().to_string();
    assert_ne!(ours, "two words");
    assert_eq!(answer(r).2["request_id"], ours.as_str());
    let m = client()
        .get(format!("{u}/metrics"))
        .send()
        .unwrap()
        .text()
        .unwrap();
    assert!(
        m.contains("gaitdecomp_requests_total{route=\"/v1/models\",method=\"GET\",status=\"200\"}"),
        "{m}"
    );
    assert!(m.contains("gaitdecomp_request_duration_seconds_bucket"));
    assert!(m.contains("gaitdecomp_queue_depth 0"));
    assert!(m.contains("gaitdecomp_rejected_total 0"));
}

#[test]
fn a_panic_is_a_500_problem_and_the_service_goes_on() {
    let server = start(|_| {});
    let url = format!("{}/v1/induced-positions", server.url());
    let req = example("standing_positions");
    let r = client()
        .post(&url)
        .header("content-type", "application/json")
        .header("x-gaitdecomp-test-panic", "1")
        .body(req.to_string())
        .send()
        .unwrap();
    let (s, ct, b) = answer(r);
    assert_eq!((s, ct.as_str()), (500, "application/problem+json"));
    assert_eq!(b["type"], "urn:gaitdecomp:problem:internal-error");
    let (s, _, _) = post_json(&url, &req);
    assert_eq!(s, 200, "the next request is served");
    let m = client()
        .get(format!("{}/metrics", server.url()))
        .send()
        .unwrap()
        .text()
        .unwrap();
    assert!(m.contains("gaitdecomp_panics_total 1"));
}

#[test]
fn api_keys_401_403_and_open_probes() {
    let dir = scratch("keys");
    let keys = dir.join("keys.txt");
    std::fs::write(&keys, "# lab keys\nsecret-key-1\nsecret-key-2\n").unwrap();
    let server = start(|c| c.api_keys_file = Some(keys.clone()));
    let u = server.url();
    // RFC 6750 §3: no credential, 401 with the bare challenge; a credential that is not valid,
    // 401 with error="invalid_token"; never 403 (no key is valid but lacks a permission).
    let challenge = |r: &reqwest::blocking::Response| {
        r.headers()
            .get("www-authenticate")
            .map(|v| v.to_str().unwrap().to_string())
    };
    let bare = Some("Bearer realm=\"gaitdecomp\"".to_string());
    let invalid = Some("Bearer realm=\"gaitdecomp\", error=\"invalid_token\"".to_string());
    let cases = [
        ("no Authorization", None, 401, "unauthorized", &bare),
        (
            "another scheme",
            Some("Basic c2VjcmV0LWtleS0xOg=="),
            401,
            "unauthorized",
            &bare,
        ),
        (
            "a wrong key",
            Some("Bearer wrong"),
            401,
            "invalid-token",
            &invalid,
        ),
        (
            "an empty key",
            Some("Bearer "),
            401,
            "invalid-token",
            &invalid,
        ),
        (
            "a key's prefix",
            Some("Bearer secret-key"),
            401,
            "invalid-token",
            &invalid,
        ),
        (
            "the right key, scheme in capitals",
            Some("BEARER secret-key-1"),
            200,
            "",
            &None,
        ),
        ("the right key", Some("Bearer secret-key-2"), 200, "", &None),
    ];
    for (name, auth, status, kind, want) in cases {
        let mut r = client().get(format!("{u}/v1/models"));
        if let Some(a) = auth {
            r = r.header("authorization", a);
        }
        let r = r.send().unwrap();
        let got = challenge(&r);
        let (s, ct, b) = answer(r);
        assert_eq!((s, &got), (status, want), "{name}: {b}");
        if status != 200 {
            assert_eq!(ct, "application/problem+json", "{name}");
            assert_eq!(
                b["type"].as_str(),
                Some(format!("urn:gaitdecomp:problem:{kind}").as_str()),
                "{name}: {b}"
            );
            assert!(
                b["hint"].as_str().is_some_and(|h| h.contains("Bearer")),
                "{name}: {b}"
            );
        }
    }
    // two Authorization headers: a malformed request (400), whichever key is first
    let r = client()
        .get(format!("{u}/v1/models"))
        .header("authorization", "Bearer secret-key-1")
        .header("authorization", "Bearer wrong")
        .send()
        .unwrap();
    let (s, _, b) = answer(r);
    assert_eq!(
        (s, b["type"].as_str()),
        (400, Some("urn:gaitdecomp:problem:invalid-header")),
        "{b}"
    );
    assert_eq!(get(&format!("{u}/healthz")).0, 200);
    assert_eq!(get(&format!("{u}/readyz")).0, 200);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn deadline_gives_504() {
    let server = start(|c| c.deadline = std::time::Duration::from_millis(1));
    let (s, _, b) = post_json(
        &format!("{}/v1/induced-positions", server.url()),
        &standing_request(200, Some(10.0)),
    );
    assert_eq!(s, 504, "{b}");
    assert_eq!(b["type"], "urn:gaitdecomp:problem:deadline-exceeded");
}

#[test]
fn models_dir_is_loaded_read_only() {
    let dir = scratch("models");
    std::fs::write(
        dir.join("lab-model.osim"),
        gaitdecomp::service::models::DEFAULT_MODEL_OSIM,
    )
    .unwrap();
    let server = start(|c| c.models_dir = Some(dir.clone()));
    let (_, _, b) = get(&format!("{}/v1/models", server.url()));
    let ids: Vec<&str> = b["models"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["id"].as_str().unwrap())
        .collect();
    assert_eq!(ids, ["gaitdecomp-default-23dof", "lab-model"]);
    let mut req = standing_request(4, None);
    req["model"] = json!({"id": "lab-model"});
    let (s, _, b) = post_json(&format!("{}/v1/induced-positions", server.url()), &req);
    assert_eq!(s, 200, "{b}");
    assert_eq!(b["computed_by"]["model_id"], "lab-model");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn shared_gait2354_trial_json_and_multipart_equal_the_cli() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let t = shared.join("opensim/trials/gait2354_walk1");
    let model = shared.join("opensim/models/gait2354_subject01.osim");
    let act = t.join("gait2354_CMC_Actuators.xml");
    let q = t.join("subject01_walk1_Kinematics_q.sto");
    let u = t.join("subject01_walk1_Kinematics_u.sto");
    let ud = t.join("subject01_walk1_Kinematics_dudt.sto");
    let f = t.join("subject01_walk1_Actuation_force.sto");
    let grf = t.join("subject01_walk1_grf.xml");
    let files = TrialFiles {
        dir: t.clone(),
        model: model.clone(),
        q: q.clone(),
        u: u.clone(),
        udot: ud.clone(),
        forces: Some(f.clone()),
        grf_xml: grf.clone(),
        grf_mot: t.join("subject01_walk1_grf.mot"),
    };
    let (from, to) = (0.83, 0.95);
    let cli = cli_analyze(
        &files,
        &[
            "--actuators",
            p(&act),
            "--from",
            "0.83",
            "--to",
            "0.95",
            "--side",
            "r",
        ],
    );
    let server = start(|_| {});
    let url = format!("{}/v1/induced-positions", server.url());
    let (mut req, _) = shared_trial_request(&model, Some(&act), &q, &u, &ud, &f, &grf);
    req["interval"] = json!({"from_s": from, "to_s": to});
    req["side"] = json!("r");
    let (s, _, body) = post_json(&url, &req);
    assert_eq!(s, 200, "{body}");
    assert_eq!(
        numbers(&body),
        numbers(&cli),
        "JSON route differs from the CLI on gait2354"
    );
    let read = |p: &std::path::Path| std::fs::read_to_string(p).unwrap();
    let form = Form::new()
        .part(
            "options",
            Part::text(json!({"interval": {"from_s": from, "to_s": to}, "side": "r"}).to_string()),
        )
        .part(
            "model",
            Part::text(read(&model)).file_name("gait2354_subject01.osim"),
        )
        .part("actuators", Part::text(read(&act)))
        .part("kinematics", Part::text(read(&q)))
        .part("speeds", Part::text(read(&u)))
        .part("accelerations", Part::text(read(&ud)))
        .part("forces", Part::text(read(&f)))
        .part("external_loads", Part::text(read(&grf)))
        .part("grf", Part::text(read(&files.grf_mot)));
    let (s, _, mp) = answer(client().post(&url).multipart(form).send().unwrap());
    assert_eq!(s, 200, "{mp}");
    assert_eq!(
        numbers(&mp),
        numbers(&cli),
        "multipart route differs from the CLI on gait2354"
    );
    // degrees declared as radians: refused, not guessed
    req["kinematics"]["angle_unit"] = json!("rad");
    let (s, _, p) = post_json(&url, &req);
    assert_eq!(s, 422, "{p}");
    assert_eq!(p["type"], "urn:gaitdecomp:problem:storage-file");
    assert!(
        p["pointer"]
            .as_str()
            .unwrap()
            .starts_with("/kinematics/coordinates"),
        "{p}"
    );
}

/// The built-in model's fixture trial (`fixtures/trials/default_swing`) as files.
fn default_swing_files() -> (TrialFiles, std::path::PathBuf) {
    let d = std::path::PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/fixtures/trials/default_swing"
    ));
    let files = TrialFiles {
        dir: d.clone(),
        model: std::path::PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/fixtures/models/gaitdecomp_default_23dof.osim"
        )),
        q: d.join("swing_Kinematics_q.sto"),
        u: d.join("swing_Kinematics_u.sto"),
        udot: d.join("swing_Kinematics_dudt.sto"),
        forces: Some(d.join("swing_Actuation_force.sto")),
        grf_xml: d.join("swing_grf.xml"),
        grf_mot: d.join("swing_grf.mot"),
    };
    let act = d.join("swing_reserve_actuators.xml");
    (files, act)
}

/// The JSON request of the fixture trial, converted from its files (degrees, as they are
/// written), on the registered built-in model plus the fixture's reserve actuators.
fn default_swing_request(files: &TrialFiles, act: &std::path::Path) -> Value {
    let (mut req, _) = shared_trial_request(
        &files.model,
        Some(act),
        &files.q,
        &files.u,
        &files.udot,
        files.forces.as_ref().unwrap(),
        &files.grf_xml,
    );
    req["model"] = json!({
        "id": "gaitdecomp-default-23dof",
        "actuators_xml": std::fs::read_to_string(act).unwrap(),
    });
    req
}

/// The multipart form of trial files: `options` (JSON), the model as a registered id (in the
/// options) or as part `model`, and every file part; `rates`: with the speeds and accelerations
/// parts; `forces`: with the actuator forces part.
fn trial_form(
    options: &Value,
    files: &TrialFiles,
    act: Option<&std::path::Path>,
    inline_model: bool,
    rates: bool,
    forces: bool,
) -> Form {
    let read = |p: &std::path::Path| std::fs::read_to_string(p).unwrap();
    let mut form = Form::new().part(
        "options",
        Part::text(options.to_string())
            .mime_str("application/json")
            .unwrap(),
    );
    if inline_model {
        form = form.part(
            "model",
            Part::text(read(&files.model)).file_name("model.osim"),
        );
    }
    if let Some(a) = act {
        form = form.part("actuators", Part::text(read(a)).file_name("actuators.xml"));
    }
    form = form.part("kinematics", Part::text(read(&files.q)).file_name("q.sto"));
    if rates {
        form = form
            .part("speeds", Part::text(read(&files.u)).file_name("u.sto"))
            .part(
                "accelerations",
                Part::text(read(&files.udot)).file_name("dudt.sto"),
            );
    }
    if forces {
        form = form.part(
            "forces",
            Part::text(read(files.forces.as_ref().unwrap())).file_name("forces.sto"),
        );
    }
    form.part(
        "external_loads",
        Part::text(read(&files.grf_xml)).file_name("grf.xml"),
    )
    .part("grf", Part::text(read(&files.grf_mot)).file_name("grf.mot"))
}

/// POSTs and returns (status, the body's bytes).
/// Sends the request; asserts a 200 (showing the body otherwise) and returns the answer's bytes
/// and JSON.
fn post_ok(r: reqwest::blocking::RequestBuilder) -> (Vec<u8>, Value) {
    let r = r.send().expect("request");
    let status = r.status().as_u16();
    let bytes = r.bytes().unwrap().to_vec();
    assert_eq!(status, 200, "{}", String::from_utf8_lossy(&bytes));
    let doc = serde_json::from_slice(&bytes)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&bytes)));
    (bytes, doc)
}

#[test]
fn default_swing_induced_accelerations_multipart_equals_json_and_the_cli_bit_for_bit() {
    let (files, act) = default_swing_files();
    let server = start(|_| {});
    let url = format!("{}/v1/induced-accelerations", server.url());
    let window = ["--from", "0.02", "--to", "0.08"];
    let contact = ["--contact", "weld", "--contact-bodies", "calcn_l"];
    let mut flags = vec!["--actuators", p(&act)];
    flags.extend(contact);
    flags.extend(window);
    let cli = cli_on_files("iaa", &files, &flags);

    let mut req = default_swing_request(&files, &act);
    req["contact"] = json!({"model": "weld", "bodies": ["calcn_l"]});
    req["interval"] = json!({"from_s": 0.02, "to_s": 0.08});
    let (json_body, json_doc) = post_ok(
        client()
            .post(&url)
            .header("content-type", "application/json")
            .body(req.to_string()),
    );
    assert_eq!(json_doc["frames"].as_array().unwrap().len(), 61);
    assert_eq!(
        numbers(&json_doc),
        numbers(&cli),
        "JSON route differs from the CLI"
    );

    let options = json!({
        "model_id": "gaitdecomp-default-23dof",
        "contact": {"model": "weld", "bodies": ["calcn_l"]},
        "interval": {"from_s": 0.02, "to_s": 0.08},
    });
    let (mp_body, mp_doc) = post_ok(client().post(&url).multipart(trial_form(
        &options,
        &files,
        Some(&act),
        false,
        true,
        true,
    )));
    assert_eq!(
        numbers(&mp_doc),
        numbers(&cli),
        "multipart route differs from the CLI"
    );
    assert_eq!(
        numbers(&mp_doc),
        numbers(&json_doc),
        "multipart route differs from the JSON route"
    );
    assert!(
        mp_body == json_body,
        "the multipart and JSON answers are not the same bytes"
    );

    // inline model, joint-moment mode without the forces part: the CLI's --joint-moments
    let mut flags = vec!["--actuators", p(&act), "--joint-moments"];
    flags.extend(contact);
    flags.extend(window);
    let cli_jm = cli_on_files("iaa", &files.without_forces(), &flags);
    let mut options = options.clone();
    options.as_object_mut().unwrap().remove("model_id");
    options["joint_moments"] = json!(true);
    let (_, doc) = post_ok(client().post(&url).multipart(trial_form(
        &options,
        &files,
        Some(&act),
        true,
        true,
        false,
    )));
    assert_eq!(doc["variant"], "joint_moments");
    assert_eq!(doc["computed_by"]["model_id"], "inline");
    assert_eq!(numbers(&doc), numbers(&cli_jm));
}

#[test]
fn shared_gait2354_induced_accelerations_json_and_multipart_equal_the_cli() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let t = shared.join("opensim/trials/gait2354_walk1");
    let act = t.join("gait2354_CMC_Actuators.xml");
    let files = TrialFiles::shared(
        &shared,
        "gait2354_walk1",
        "gait2354_subject01.osim",
        "subject01_walk1",
        "subject01_walk1_grf",
    );
    let cli = cli_on_files(
        "iaa",
        &files,
        &["--actuators", p(&act), "--from", "0.83", "--to", "0.95"],
    );
    let server = start(|_| {});
    let url = format!("{}/v1/induced-accelerations", server.url());
    let (mut req, _) = shared_trial_request(
        &files.model,
        Some(&act),
        &files.q,
        &files.u,
        &files.udot,
        files.forces.as_ref().unwrap(),
        &files.grf_xml,
    );
    req["interval"] = json!({"from_s": 0.83, "to_s": 0.95});
    let (s, _, body) = post_json(&url, &req);
    assert_eq!(s, 200, "{body}");
    assert_eq!(
        numbers(&body),
        numbers(&cli),
        "JSON route differs from the CLI on gait2354"
    );
    let options = json!({"interval": {"from_s": 0.83, "to_s": 0.95}});
    let (_, mp) = post_ok(client().post(&url).multipart(trial_form(
        &options,
        &files,
        Some(&act),
        true,
        true,
        true,
    )));
    assert_eq!(
        numbers(&mp),
        numbers(&cli),
        "multipart route differs from the CLI on gait2354"
    );
    assert_eq!(mp["computed_by"], body["computed_by"]);
}

/// A JSON request with the coordinates only (speeds and accelerations dropped).
fn q_only(mut req: Value) -> Value {
    let k = req["kinematics"].as_object_mut().unwrap();
    k.remove("speeds");
    k.remove("accelerations");
    req
}

#[test]
fn coordinates_only_requests_are_filtered_as_the_cli_filters() {
    let (files, act) = default_swing_files();
    let q_files = files.without_rates();
    let server = start(|_| {});
    let iaa_url = format!("{}/v1/induced-accelerations", server.url());
    let ip_url = format!("{}/v1/induced-positions", server.url());
    let base = {
        let mut r = q_only(default_swing_request(&files, &act));
        r["contact"] = json!({"model": "weld", "bodies": ["calcn_l"]});
        r
    };
    let common = [
        "--actuators",
        p(&act),
        "--contact",
        "weld",
        "--contact-bodies",
        "calcn_l",
    ];
    // (the request's filter, the CLI's flags, what processing.kinematics says)
    let variants: [(Option<Value>, &[&str], &str); 3] = [
        (
            Some(json!({"cutoff_Hz": 8.5})),
            &["--filter-hz", "8.5"],
            "cutoff 8.5 Hz",
        ),
        (
            Some(json!({"enabled": false})),
            &["--no-filter"],
            "q not filtered",
        ),
        (None, &[], "cutoff 6 Hz"),
    ];
    let mut seen: Vec<Value> = Vec::new();
    for (filter, flags, says) in variants {
        let mut req = base.clone();
        if let Some(f) = &filter {
            req["filter"] = f.clone();
        }
        // induced accelerations, JSON
        let mut a: Vec<&str> = common.to_vec();
        a.extend(["--from", "0.05", "--to", "0.07"]);
        a.extend(flags);
        let cli_iaa = cli_on_files("iaa", &q_files, &a);
        let mut r = req.clone();
        r["interval"] = json!({"from_s": 0.05, "to_s": 0.07});
        let (s, _, body) = post_json(&iaa_url, &r);
        assert_eq!(s, 200, "{filter:?}: {body}");
        assert_eq!(
            numbers(&body),
            numbers(&cli_iaa),
            "{filter:?}: induced accelerations (JSON) differ from the CLI"
        );
        // induced accelerations, multipart (q part only)
        let mut options = json!({
            "model_id": "gaitdecomp-default-23dof",
            "contact": {"model": "weld", "bodies": ["calcn_l"]},
            "interval": {"from_s": 0.05, "to_s": 0.07},
        });
        if let Some(f) = &filter {
            options["filter"] = f.clone();
        }
        let (_, doc) = post_ok(client().post(&iaa_url).multipart(trial_form(
            &options,
            &files,
            Some(&act),
            false,
            false,
            true,
        )));
        assert_eq!(
            numbers(&doc),
            numbers(&cli_iaa),
            "{filter:?}: induced accelerations (multipart) differ from the CLI"
        );
        // induced positions, JSON: the processing says what was done
        let mut a: Vec<&str> = common.to_vec();
        a.extend(["--from", "0.0", "--to", "0.143", "--side", "r"]);
        a.extend(flags);
        let cli_ip = cli_analyze(&q_files, &a);
        let mut r = req.clone();
        r["interval"] = json!({"from_s": 0.0, "to_s": 0.143});
        r["side"] = json!("r");
        let (s, _, body) = post_json(&ip_url, &r);
        assert_eq!(s, 200, "{filter:?}: {body}");
        assert_eq!(
            numbers(&body),
            numbers(&cli_ip),
            "{filter:?}: induced positions (JSON) differ from the CLI"
        );
        let processing = body["processing"]["kinematics"].as_str().unwrap();
        assert!(processing.contains(says), "{filter:?}: {processing}");
        // each filter gives other numbers (the request's filter is not ignored)
        let acc = cli_iaa["frames"][10]["udot_measured"].clone();
        assert!(
            !seen.contains(&acc),
            "{filter:?}: the same u̇ as another filter"
        );
        seen.push(acc);
    }
}

#[test]
fn shared_gait2354_ik_motion_is_filtered_as_the_cli_filters() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let t = shared.join("opensim/trials/gait2354_walk1");
    let act = t.join("gait2354_CMC_Actuators.xml");
    // inverse-kinematics output: q only, degrees, 60 Hz
    let ik = t.join("subject01_walk1_ik.mot");
    let files = TrialFiles {
        dir: t.clone(),
        model: shared.join("opensim/models/gait2354_subject01.osim"),
        q: ik.clone(),
        u: std::path::PathBuf::new(),
        udot: std::path::PathBuf::new(),
        forces: Some(t.join("subject01_walk1_Actuation_force.sto")),
        grf_xml: t.join("subject01_walk1_grf.xml"),
        grf_mot: t.join("subject01_walk1_grf.mot"),
    };
    let (req, _) = shared_trial_request(
        &files.model,
        Some(&act),
        &ik,
        &ik,
        &ik,
        files.forces.as_ref().unwrap(),
        &files.grf_xml,
    );
    let mut req = q_only(req);
    req["interval"] = json!({"from_s": 0.85, "to_s": 0.95});
    let server = start(|_| {});
    let url = format!("{}/v1/induced-accelerations", server.url());
    let window = ["--actuators", p(&act), "--from", "0.85", "--to", "0.95"];
    for (filter, flag) in [
        (json!({"cutoff_Hz": 10}), vec!["--filter-hz", "10"]),
        (json!({"enabled": false}), vec!["--no-filter"]),
    ] {
        let mut a = window.to_vec();
        a.extend(flag);
        let cli = cli_on_files("iaa", &files, &a);
        let mut r = req.clone();
        r["filter"] = filter.clone();
        let (s, _, body) = post_json(&url, &r);
        assert_eq!(s, 200, "{filter}: {body}");
        assert_eq!(
            numbers(&body),
            numbers(&cli),
            "{filter}: JSON route differs from the CLI on the IK motion"
        );
        let options = json!({"interval": {"from_s": 0.85, "to_s": 0.95}, "filter": filter});
        let (_, doc) = post_ok(client().post(&url).multipart(trial_form(
            &options,
            &files,
            Some(&act),
            true,
            false,
            true,
        )));
        assert_eq!(
            numbers(&doc),
            numbers(&cli),
            "{filter}: multipart route differs from the CLI on the IK motion"
        );
    }
    // 25 Hz is below the Nyquist frequency of 60 Hz sampling but above what the double pass allows
    let mut r = req.clone();
    r["filter"] = json!({"cutoff_Hz": 25});
    let (s, _, p) = post_json(&url, &r);
    assert_eq!(
        (s, p["pointer"].as_str()),
        (422, Some("/filter/cutoff_Hz")),
        "{p}"
    );
    assert_eq!(p["type"], "urn:gaitdecomp:problem:bad-filter");
    assert!(p["detail"].as_str().unwrap().contains("24.06 Hz"), "{p}");
}

/// The Rajagopal model (path wrapping, patella couplers, locks) through the service: its files as
/// multipart with the model inline, and the same model registered by `--models-dir`, both equal
/// to the CLI; the right swing found from the data (toe-off to the *maximum* of knee_angle_r).
#[test]
fn shared_rajagopal_trial_inline_and_registered_equal_the_cli() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let files = TrialFiles::shared(
        &shared,
        "rajagopal2016_walk",
        "Rajagopal2016.osim",
        "rajagopal2016_walk",
        "grf_walk",
    );
    let cli = cli_analyze(
        &files,
        &["--side", "r", "--events", "toe-off,peak-knee-flexion"],
    );
    assert!((cli["events"]["t1_s"].as_f64().unwrap() - 1.11).abs() < 1e-9);
    let options = json!({"side": "r", "interval": {"start_event": "toe-off", "end_event": "peak-knee-flexion"}});
    let dir = scratch("rajagopal-models");
    std::fs::copy(&files.model, dir.join("rajagopal2016.osim")).unwrap();
    let server = start(|c| c.models_dir = Some(dir.clone()));
    let url = format!("{}/v1/induced-positions", server.url());
    let (_, inline) = post_ok(
        client()
            .post(&url)
            .multipart(trial_form(&options, &files, None, true, true, true)),
    );
    assert_eq!(
        numbers(&inline),
        numbers(&cli),
        "inline Rajagopal differs from the CLI"
    );
    let mut registered = options.clone();
    registered["model_id"] = json!("rajagopal2016");
    let (_, by_id) = post_ok(client().post(&url).multipart(trial_form(
        &registered,
        &files,
        None,
        false,
        true,
        true,
    )));
    assert_eq!(
        numbers(&by_id),
        numbers(&cli),
        "registered Rajagopal differs from the CLI"
    );
    assert_eq!(by_id["computed_by"]["model_id"], "rajagopal2016");
    let _ = std::fs::remove_dir_all(dir);
}

/// A lab's multipart upload of several MB (gait2392's files, 5.5 MB) is read, not refused: the
/// service's body limit (64 MiB) is the only one.
#[test]
fn multipart_uploads_of_several_megabytes_are_read() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let t = shared.join("opensim/trials/gait2392_walk1");
    let files = TrialFiles::shared(
        &shared,
        "gait2392_walk1",
        "gait2392_subject01.osim",
        "subject01_walk1",
        "subject01_walk1_grf",
    );
    let act = t.join("gait2392_CMC_Actuators.xml");
    let size: u64 = [
        &files.model,
        &files.q,
        &files.u,
        &files.udot,
        &files.grf_mot,
        &act,
    ]
    .iter()
    .map(|p| std::fs::metadata(p).unwrap().len())
    .sum::<u64>()
        + std::fs::metadata(files.forces.as_ref().unwrap())
            .unwrap()
            .len();
    assert!(size > 4 * 1024 * 1024, "{size} bytes");
    let server = start(|_| {});
    let url = format!("{}/v1/induced-positions", server.url());
    let options = json!({"side": "l", "interval": {"from_s": 0.83, "to_s": 0.95}});
    let (_, doc) = post_ok(client().post(&url).multipart(trial_form(
        &options,
        &files,
        Some(&act),
        true,
        true,
        true,
    )));
    let cli = cli_analyze(
        &files,
        &[
            "--actuators",
            p(&act),
            "--side",
            "l",
            "--from",
            "0.83",
            "--to",
            "0.95",
        ],
    );
    assert_eq!(numbers(&doc), numbers(&cli));
}

/// Answers are gzip-compressed when the client accepts gzip (and only then), problems too; the
/// compressed answer is the same document.
#[test]
fn answers_are_compressed_when_the_client_accepts_gzip() {
    use std::io::Read;
    let server = start(|_| {});
    let u = server.url();
    let body = standing_request(30, Some(10.0));
    let post = |encoding: Option<&str>| {
        let mut r = client()
            .post(format!("{u}/v1/induced-positions"))
            .header("content-type", "application/json")
            .body(serde_json::to_vec(&body).unwrap());
        if let Some(e) = encoding {
            r = r.header("accept-encoding", e);
        }
        r.send().unwrap()
    };
    let plain = post(None);
    assert_eq!(plain.status(), 200);
    assert!(plain.headers().get("content-encoding").is_none());
    let plain: Value = plain.json().unwrap();
    let zipped = post(Some("gzip"));
    assert_eq!(zipped.status(), 200);
    assert_eq!(zipped.headers()["content-encoding"], "gzip");
    assert!(zipped.headers().get_all("vary").iter().any(|v| v
        .to_str()
        .unwrap()
        .to_ascii_lowercase()
        .contains("accept-encoding")));
    let bytes = zipped.bytes().unwrap();
    let mut text = Vec::new();
    flate2::read::GzDecoder::new(&bytes[..])
        .read_to_end(&mut text)
        .unwrap();
    assert!(
        bytes.len() * 2 < text.len(),
        "{} -> {}",
        text.len(),
        bytes.len()
    );
    let unzipped: Value = serde_json::from_slice(&text).unwrap();
    assert_eq!(unzipped, plain);
    // an encoding the service does not offer: the identity
    let br = post(Some("br"));
    assert!(br.headers().get("content-encoding").is_none());
    assert_eq!(br.json::<Value>().unwrap(), plain);
    // a problem, compressed: still the problem
    let r = client()
        .get(format!("{u}/v1/models/no-such-model"))
        .header("accept-encoding", "gzip")
        .send()
        .unwrap();
    assert_eq!(r.status(), 404);
    let enc = r
        .headers()
        .get("content-encoding")
        .map(|v| v.to_str().unwrap().to_string());
    let bytes = r.bytes().unwrap();
    let text = if enc.as_deref() == Some("gzip") {
        let mut t = Vec::new();
        flate2::read::GzDecoder::new(&bytes[..])
            .read_to_end(&mut t)
            .unwrap();
        t
    } else {
        bytes.to_vec()
    };
    let p: Value = serde_json::from_slice(&text).unwrap();
    assert_eq!(p["status"], 404);
}

/// The CLI and the service, given the same files (the service's as multipart parts), write the
/// same document: every key, value and warning, in the same order (the service's only addition
/// is `computed_by`), with and without the time series.
#[test]
fn cli_and_service_write_the_same_document_for_the_same_files() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let files = TrialFiles::shared(
        &shared,
        "gait2354_walk1",
        "gait2354_subject01.osim",
        "subject01_walk1",
        "subject01_walk1_grf",
    );
    let act = files.dir.join("gait2354_CMC_Actuators.xml");
    let server = start(|_| {});
    let url = format!("{}/v1/induced-positions", server.url());
    for series in [false, true] {
        let mut flags = vec![
            "--actuators",
            p(&act),
            "--side",
            "l",
            "--events",
            "toe-off,peak-knee-flexion",
        ];
        if !series {
            flags.push("--no-time-series");
        }
        let cli = cli_on_files("analyze", &files, &flags);
        let options = json!({"side": "l", "time_series": series,
                             "interval": {"start_event": "toe-off", "end_event": "peak-knee-flexion"}});
        let form = trial_form(&options, &files, Some(&act), true, true, true);
        let (s, _, mut mp) = answer(client().post(&url).multipart(form).send().unwrap());
        assert_eq!(s, 200, "{mp}");
        assert!(mp.as_object_mut().unwrap().remove("computed_by").is_some());
        // the same key order too: compare the serialized texts
        assert_eq!(
            serde_json::to_string(&mp).unwrap(),
            serde_json::to_string(&cli).unwrap(),
            "multipart answer differs from the CLI's document (time_series {series})"
        );
    }
}
