//! Forces computed by the service (`"actuator_forces": {"from": "static_optimization"}`, or in
//! a multipart request's options with no `forces` part) over real HTTP: the answers equal the
//! CLI's `--forces static-optimization` on the same files, both routes; requests that mix the
//! two ways are precise 422s. On the ../shared gait2354 left swing (IK-era CMC states).

use crate::common;
use crate::support::*;
use reqwest::blocking::multipart::{Form, Part};
use serde_json::{json, Value};

#[test]
fn estimated_forces_over_http_equal_the_cli() {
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
    let common_args = [
        "--model",
        p(&model),
        "--actuators",
        p(&act),
        "--kinematics",
        p(&q),
        "--speeds",
        p(&u),
        "--accelerations",
        p(&ud),
        "--external-loads",
        p(&grf),
        "--forces",
        "static-optimization",
    ];
    let mut a = vec!["analyze"];
    a.extend(common_args);
    a.extend([
        "--side",
        "l",
        "--events",
        "toe-off,peak-knee-flexion",
        "--no-time-series",
    ]);
    let cli_positions = cli(&a);
    assert_eq!(cli_positions["forces"]["estimated"], true);
    let mut a = vec!["iaa"];
    a.extend(common_args);
    a.extend(["--from", "0.83", "--to", "0.907"]);
    let cli_iaa = cli(&a);
    assert_eq!(cli_iaa["forces"]["estimated"], true);

    let server = start(|_| {});
    let positions = format!("{}/v1/induced-positions", server.url());
    let iaa = format!("{}/v1/induced-accelerations", server.url());
    let (mut req, _) = shared_trial_request(&model, Some(&act), &q, &u, &ud, &f, &grf);
    req["actuator_forces"] = json!({"from": "static_optimization"});
    req["side"] = json!("l");
    req["interval"] = json!({"start_event": "toe-off", "end_event": "peak-knee-flexion"});
    let (code, _, body) = post_json(&positions, &req);
    assert_eq!(code, 200, "{body}");
    assert_eq!(
        numbers(&body),
        numbers(&cli_positions),
        "induced positions with estimated forces: JSON route differs from the CLI"
    );
    assert_eq!(body["forces"]["estimated"], true);

    let mut ireq = req.clone();
    let o = ireq.as_object_mut().unwrap();
    o.remove("side");
    ireq["interval"] = json!({"from_s": 0.83, "to_s": 0.907});
    let (code, _, body) = post_json(&iaa, &ireq);
    assert_eq!(code, 200, "{body}");
    assert_eq!(
        numbers(&body),
        numbers(&cli_iaa),
        "induced accelerations with estimated forces: JSON route differs from the CLI"
    );

    // multipart: the options say where the forces come from, and there is no forces part
    let read = |p: &std::path::Path| std::fs::read_to_string(p).unwrap();
    let form = |options: Value, with_forces: bool| {
        let mut f = Form::new()
            .part("options", Part::text(options.to_string()))
            .part(
                "model",
                Part::text(read(&model)).file_name("gait2354_subject01.osim"),
            )
            .part("actuators", Part::text(read(&act)))
            .part("kinematics", Part::text(read(&q)))
            .part("speeds", Part::text(read(&u)))
            .part("accelerations", Part::text(read(&ud)))
            .part("external_loads", Part::text(read(&grf)))
            .part("grf", Part::text(read(&t.join("subject01_walk1_grf.mot"))));
        if with_forces {
            f = f.part(
                "forces",
                Part::text(read(&t.join("subject01_walk1_Actuation_force.sto"))),
            );
        }
        f
    };
    let options = json!({"actuator_forces": {"from": "static_optimization"}, "side": "l",
                         "interval": req["interval"].clone()});
    let (code, _, mp) = answer(
        client()
            .post(&positions)
            .multipart(form(options.clone(), false))
            .send()
            .unwrap(),
    );
    assert_eq!(code, 200, "{mp}");
    assert_eq!(
        numbers(&mp),
        numbers(&cli_positions),
        "induced positions with estimated forces: multipart route differs from the CLI"
    );

    // both ways at once: refused, precisely
    let (code, _, p) = answer(
        client()
            .post(&positions)
            .multipart(form(options, true))
            .send()
            .unwrap(),
    );
    assert_eq!(code, 400, "{p}");
    assert!(
        p["detail"]
            .as_str()
            .unwrap()
            .contains("send one or the other"),
        "{p}"
    );
    let mut both = req.clone();
    both["actuator_forces"]["time_s"] = json!([0.83, 0.84]);
    let (code, _, p) = post_json(&positions, &both);
    assert_eq!(code, 422, "{p}");
    assert_eq!(p["pointer"], "/actuator_forces", "{p}");
    let mut unknown = req.clone();
    unknown["actuator_forces"] = json!({"from": "cmc"});
    let (code, _, p) = post_json(&positions, &unknown);
    assert_eq!(code, 422, "{p}");
    assert_eq!(p["type"], "urn:gaitdecomp:problem:invalid-field", "{p}");
    assert_eq!(p["pointer"], "/actuator_forces/from", "{p}");
    assert!(
        p["detail"]
            .as_str()
            .unwrap()
            .contains("static_optimization"),
        "{p}"
    );
    // without the residual and reserve actuators: a 422 naming what cannot be met
    let mut bare = req.clone();
    bare["model"]
        .as_object_mut()
        .unwrap()
        .remove("actuators_xml");
    let (code, _, p) = post_json(&positions, &bare);
    assert_eq!(code, 422, "{p}");
    assert_eq!(
        p["type"], "urn:gaitdecomp:problem:static-optimization-infeasible",
        "{p}"
    );
    assert!(p["detail"].as_str().unwrap().contains("pelvis_tilt"), "{p}");
    println!("estimated forces: JSON and multipart answers equal the CLI's; mixed and infeasible requests refused");
}
