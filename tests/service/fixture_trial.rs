//! The built-in model's swing fixture through the service (the rest of its checks are
//! `tests/fixture_trial.rs`): the JSON request committed beside the trial gives the decomposition
//! the OpenSim files give through the CLI path.

use gaitdecomp::commands::analyze::{run, Interval};

use crate::common::fixture::{analysis as fixture_args, dir};
use crate::support::{post_json, start};

/// The same trial through the service's JSON: the request in `request.json` gives the same
/// decomposition as the OpenSim files through the CLI path.
#[test]
fn fixture_request_through_the_service_matches_the_files() {
    let server = start(|_| {});
    let req: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir().join("request.json")).unwrap())
            .unwrap();
    let (status, _, doc) = post_json(&format!("{}/v1/induced-positions", server.url()), &req);
    assert_eq!(status, 200, "{doc}");
    let names = doc["coordinates"].as_array().unwrap();
    for (c, r) in names
        .iter()
        .zip(doc["at_t1"]["residual"].as_array().unwrap())
    {
        let r = r.as_f64().unwrap();
        let rad = if ["pelvis_tx", "pelvis_ty", "pelvis_tz"].contains(&c.as_str().unwrap()) {
            r
        } else {
            r.to_radians()
        };
        assert!(rad.abs() < 1e-6, "{c}: {r}");
    }
    let g = &doc["grouped_at_t1"]["knee_angle_r"];
    // the files through the CLI path, same interval
    let mut args = fixture_args();
    args.options.interval = Interval::Explicit {
        from: Some(0.0),
        to: Some(req["interval"]["to_s"].as_f64().unwrap()),
    };
    let files = run(&args).unwrap().document_value();
    let fg = &files["grouped_at_t1"]["knee_angle_r"];
    for (key, v) in fg.as_object().unwrap() {
        let (a, b) = (v.as_f64().unwrap(), g[key].as_f64().unwrap());
        assert!((a - b).abs() < 1e-6, "{key}: files {a} vs request {b}");
    }
    let observed = g["observed_change"].as_f64().unwrap();
    assert!(
        observed < -20.0,
        "the knee flexes from toe-off to its peak: {observed}"
    );
    println!(
        "service: knee from toe-off to peak flexion {observed:.2}°: initial velocity {:.2}, all muscles {:.2}, iliopsoas {:.2}, vasti {:.2}",
        g["velocity_term_initial_speed"].as_f64().unwrap(),
        g["all_muscles"].as_f64().unwrap(),
        g["swing_iliopsoas"].as_f64().unwrap(),
        g["swing_vasti"].as_f64().unwrap()
    );
}
