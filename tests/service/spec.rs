//! The OpenAPI document and the router agree both ways: every documented route exists and every
//! route is documented; every documented request field is read by the server (a wrong type there
//! is refused with a pointer to that field) and no undocumented field is accepted; the spec's
//! examples are real requests that succeed.

use std::collections::BTreeSet;

use crate::support::*;
use gaitdecomp::service::ROUTES;
use reqwest::blocking::multipart::{Form, Part};
use serde_json::{json, Value};

fn resolve<'a>(spec: &'a Value, v: &'a Value) -> &'a Value {
    match v.get("$ref").and_then(Value::as_str) {
        Some(r) => {
            let mut cur = spec;
            for seg in r.trim_start_matches("#/").split('/') {
                cur = &cur[seg];
            }
            resolve(spec, cur)
        }
        None => v,
    }
}

#[test]
fn spec_routes_equal_router_routes() {
    let spec = spec();
    let mut documented = BTreeSet::new();
    for (path, item) in spec["paths"].as_object().unwrap() {
        for method in item.as_object().unwrap().keys() {
            documented.insert((method.to_uppercase(), path.clone()));
        }
    }
    let routed: BTreeSet<(String, String)> = ROUTES
        .iter()
        .map(|(m, p, _)| (m.to_string(), p.to_string()))
        .collect();
    assert_eq!(documented, routed, "spec and router differ");
    // every route answers (not the router's 404)
    let server = start(|_| {});
    for (m, p, _) in ROUTES {
        let url = format!(
            "{}{}",
            server.url(),
            p.replace("{id}", "gaitdecomp-default-23dof")
        );
        let r = if *m == "GET" {
            client().get(&url).send()
        } else {
            client()
                .post(&url)
                .header("content-type", "application/json")
                .body("{}")
                .send()
        };
        let (s, _, b) = answer(r.unwrap());
        assert!(
            b["type"] != "urn:gaitdecomp:problem:not-found",
            "{m} {p}: {s} {b}"
        );
        if *m == "GET" {
            assert!(s == 200, "{m} {p}: {s}");
        }
    }
    // the served document is the spec
    assert_eq!(get(&format!("{}/openapi.json", server.url())).2, spec);
}

/// A value of the wrong type for `schema`.
fn wrong(spec: &Value, schema: &Value) -> Value {
    let s = resolve(spec, schema);
    match s["type"].as_str() {
        Some("string") => json!(12345),
        _ if s.get("enum").is_some() => json!(12345),
        _ => json!("not-this-type"),
    }
}

/// Every (pointer, schema of the field, schema of the object holding it) under `schema`, with the
/// pointer into the example (arrays of objects through their first element).
fn walk(
    spec: &Value,
    schema: &Value,
    at: &str,
    out: &mut Vec<(String, Value)>,
    objects: &mut Vec<String>,
) {
    let s = resolve(spec, schema);
    if let Some(props) = s["properties"].as_object() {
        if s["additionalProperties"] == false {
            objects.push(at.to_string());
        }
        for (name, sub) in props {
            let p = format!("{at}/{name}");
            out.push((p.clone(), sub.clone()));
            let r = resolve(spec, sub);
            if r["type"] == "array" && resolve(spec, &r["items"]).get("properties").is_some() {
                walk(spec, &r["items"], &format!("{p}/0"), out, objects);
            } else {
                walk(spec, sub, &p, out, objects);
            }
        }
    }
}

/// Sets `v` at `pointer`, creating missing parents as objects.
fn set(root: &mut Value, pointer: &str, v: Value) {
    let segs: Vec<&str> = pointer.trim_start_matches('/').split('/').collect();
    let mut cur = root;
    for (i, seg) in segs.iter().enumerate() {
        let last = i == segs.len() - 1;
        if let Ok(idx) = seg.parse::<usize>() {
            if cur.is_array() {
                cur = &mut cur[idx];
                continue;
            }
        }
        if !cur.is_object() {
            *cur = json!({});
        }
        let m = cur.as_object_mut().unwrap();
        if last {
            m.insert(seg.to_string(), v);
            return;
        }
        cur = m.entry(seg.to_string()).or_insert_with(|| json!({}));
    }
}

#[test]
fn every_documented_field_is_read_and_no_other_is_accepted() {
    let spec = spec();
    let server = start(|_| {});
    let routes = [
        (
            "/v1/induced-positions",
            "InducedPositionsRequest",
            "standing_positions",
        ),
        (
            "/v1/induced-accelerations",
            "InducedAccelerationsRequest",
            "standing_accelerations",
        ),
        ("/v1/models/inspect", "InspectRequest", "inspect_pendulum"),
    ];
    let mut checked = 0;
    for (path, schema, ex) in routes {
        let url = format!("{}{path}", server.url());
        let example = example(ex);
        let (s, _, b) = post_json(&url, &example);
        assert_eq!(s, 200, "the example of {path} is a real request: {b}");
        let mut fields = Vec::new();
        let mut objects = Vec::new();
        walk(
            &spec,
            &spec["components"]["schemas"][schema],
            "",
            &mut fields,
            &mut objects,
        );
        for (pointer, sub) in &fields {
            let mut req = example.clone();
            set(&mut req, pointer, wrong(&spec, sub));
            let (s, _, p) = post_json(&url, &req);
            assert_eq!(s, 422, "{path} {pointer}: {p}");
            let got = p["pointer"].as_str().unwrap_or("");
            let detail = p["detail"].as_str().unwrap_or("");
            assert!(
                got.starts_with(pointer.as_str()),
                "{path} {pointer}: the server does not read this documented field: {p}"
            );
            assert!(
                !detail.contains("unknown field"),
                "{path} {pointer}: documented but unknown to the server: {p}"
            );
            checked += 1;
        }
        for obj in &objects {
            let mut req = example.clone();
            set(&mut req, &format!("{obj}/zz_undocumented"), json!(1));
            let (s, _, p) = post_json(&url, &req);
            assert_eq!(
                s, 422,
                "{path} {obj}: an undocumented field is accepted: {p}"
            );
            assert!(
                p["detail"].as_str().unwrap().contains("unknown field"),
                "{p}"
            );
            checked += 1;
        }
    }
    // the multipart options part of each analysis, and its parts
    let req = standing_request(4, None);
    let dir = scratch("spec-mp");
    let f = write_trial_files(&req, &dir);
    let read = |p: &std::path::Path| std::fs::read_to_string(p).unwrap();
    for (path, options_schema, parts_schema) in [
        (
            "/v1/induced-positions",
            "MultipartOptions",
            "InducedPositionsMultipart",
        ),
        (
            "/v1/induced-accelerations",
            "InducedAccelerationsMultipartOptions",
            "InducedAccelerationsMultipart",
        ),
    ] {
        let parts = &spec["components"]["schemas"][parts_schema];
        assert_eq!(
            resolve(&spec, &parts["properties"]["options"]),
            &spec["components"]["schemas"][options_schema],
            "{path}: the options part's schema"
        );
        let documented =
            &spec["paths"][path]["post"]["requestBody"]["content"]["multipart/form-data"]["schema"];
        assert_eq!(
            resolve(&spec, documented),
            parts,
            "{path}: the multipart schema"
        );
        let opts = &spec["components"]["schemas"][options_schema];
        for (name, sub) in opts["properties"].as_object().unwrap() {
            let mut o = json!({"model_id": "gaitdecomp-default-23dof"});
            o[name] = wrong(&spec, sub);
            let form = Form::new()
                .part("options", Part::text(o.to_string()))
                .part("kinematics", Part::text(read(&f.q)))
                .part("speeds", Part::text(read(&f.u)))
                .part("accelerations", Part::text(read(&f.udot)))
                .part("external_loads", Part::text(read(&f.grf_xml)))
                .part("grf", Part::text(read(&f.grf_mot)));
            let (s, _, p) = answer(
                client()
                    .post(format!("{}{path}", server.url()))
                    .multipart(form)
                    .send()
                    .unwrap(),
            );
            assert_eq!(
                (s, p["part"].as_str()),
                (422, Some("options")),
                "{path} options.{name}: {p}"
            );
            assert!(
                p["pointer"]
                    .as_str()
                    .unwrap_or("")
                    .starts_with(&format!("/{name}")),
                "{path} options.{name}: {p}"
            );
            checked += 1;
        }
        // an undocumented option is refused
        let form = Form::new()
            .part(
                "options",
                Part::text(
                    json!({"model_id": "gaitdecomp-default-23dof", "zz_undocumented": 1})
                        .to_string(),
                ),
            )
            .part("kinematics", Part::text(read(&f.q)))
            .part("external_loads", Part::text(read(&f.grf_xml)))
            .part("grf", Part::text(read(&f.grf_mot)));
        let (s, _, p) = answer(
            client()
                .post(format!("{}{path}", server.url()))
                .multipart(form)
                .send()
                .unwrap(),
        );
        assert_eq!(
            (s, p["part"].as_str()),
            (422, Some("options")),
            "{path}: {p}"
        );
        assert!(
            p["detail"].as_str().unwrap().contains("unknown field"),
            "{p}"
        );
        checked += 1;
        let documented_parts: BTreeSet<String> = parts["properties"]
            .as_object()
            .unwrap()
            .keys()
            .cloned()
            .collect();
        let served: BTreeSet<String> = gaitdecomp::service::multipart::PARTS
            .iter()
            .map(|s| s.to_string())
            .collect();
        assert_eq!(documented_parts, served, "{path}: multipart parts");
    }
    let _ = std::fs::remove_dir_all(dir);
    println!("{checked} field checks");
    assert!(checked > 60);
}

/// Whether `v` satisfies `schema`'s `required` and `not: {required}` (what the oneOf branches of
/// ModelRef are made of).
fn branch_holds(branch: &Value, v: &Value) -> bool {
    let has = |k: &Value| v.get(k.as_str().unwrap()).is_some();
    let required = branch["required"]
        .as_array()
        .is_none_or(|r| r.iter().all(has));
    let excluded = branch["not"]["required"]
        .as_array()
        .is_some_and(|r| r.iter().all(has));
    required && !excluded
}

#[test]
fn model_ref_needs_exactly_one_of_id_and_osim_in_spec_and_server() {
    let spec = spec();
    let schema = &spec["components"]["schemas"]["ModelRef"];
    let branches = schema["oneOf"].as_array().expect("ModelRef oneOf");
    let server = start(|_| {});
    let url = format!("{}/v1/induced-positions", server.url());
    let osim = gaitdecomp::service::models::DEFAULT_MODEL_OSIM;
    let id = "gaitdecomp-default-23dof";
    let candidates = [
        json!({}),
        json!({"id": id}),
        json!({"osim": osim}),
        json!({"id": id, "osim": osim}),
        json!({"actuators_xml": "<OpenSimDocument/>"}),
    ];
    for model in candidates {
        let spec_valid = branches.iter().filter(|b| branch_holds(b, &model)).count() == 1;
        let mut req = standing_request(4, Some(20.0));
        req["model"] = model.clone();
        let (s, _, p) = post_json(&url, &req);
        let server_refuses = p["type"] == "urn:gaitdecomp:problem:invalid-model-reference";
        assert_eq!(
            spec_valid,
            !server_refuses,
            "model keys {:?}: the spec says {}, the server answers {s} {}",
            model.as_object().unwrap().keys().collect::<Vec<_>>(),
            if spec_valid { "valid" } else { "invalid" },
            p["type"]
        );
        if server_refuses {
            assert_eq!((s, p["pointer"].as_str()), (422, Some("/model")), "{p}");
        }
    }
}

#[test]
fn multipart_parts_are_documented_as_the_server_reads_them() {
    let spec = spec();
    for (path, schema) in [
        ("/v1/induced-positions", "InducedPositionsMultipart"),
        ("/v1/induced-accelerations", "InducedAccelerationsMultipart"),
    ] {
        let content = &spec["paths"][path]["post"]["requestBody"]["content"]["multipart/form-data"];
        let props = spec["components"]["schemas"][schema]["properties"]
            .as_object()
            .unwrap();
        for (name, sub) in props {
            let encoding = content["encoding"][name]["contentType"]
                .as_str()
                .unwrap_or_else(|| panic!("{path}: no encoding for part {name}"));
            let documented: Vec<&str> = encoding.split(',').map(str::trim).collect();
            if name == "options" {
                assert_eq!(
                    documented,
                    gaitdecomp::service::multipart::OPTIONS_MEDIA_TYPES,
                    "{path} {name}"
                );
            } else {
                // text the server reads as UTF-8, not binary
                assert_eq!(sub["contentMediaType"], "text/plain", "{path} {name}");
                assert!(sub.get("format").is_none(), "{path} {name}: {sub}");
                assert!(
                    sub["description"]
                        .as_str()
                        .is_some_and(|d| d.contains("UTF-8")),
                    "{path} {name}"
                );
                assert_eq!(
                    documented,
                    gaitdecomp::service::multipart::FILE_MEDIA_TYPES,
                    "{path} {name}"
                );
            }
        }
    }
}
