//! Static optimization says where its optimum was held by a limit rather than chosen: reserves
//! at a bound of their control range, muscles at full activation, muscles that can produce no
//! force (force capacity zero). Real CLI processes on the built-in model's fixture, with the
//! fixture's files changed only where the case needs it.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(name)
}

fn scratch(tag: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("gaitdecomp-so-limits-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `gaitdecomp static-optimization` on the fixture's first 50 ms: (document, stderr).
fn run(model: &Path, actuators: &Path) -> (Value, String) {
    let d = fixture("fixtures/trials/default_swing");
    let out = Command::new(env!("CARGO_BIN_EXE_gaitdecomp"))
        .arg("static-optimization")
        .arg("--model")
        .arg(model)
        .arg("--actuators")
        .arg(actuators)
        .arg("--kinematics")
        .arg(d.join("swing_Kinematics_q.sto"))
        .arg("--speeds")
        .arg(d.join("swing_Kinematics_u.sto"))
        .arg("--accelerations")
        .arg(d.join("swing_Kinematics_dudt.sto"))
        .arg("--external-loads")
        .arg(d.join("swing_grf.xml"))
        .args(["--from", "0", "--to", "0.05"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(out.status.success(), "{stderr}");
    (serde_json::from_slice(&out.stdout).unwrap(), stderr)
}

fn names(list: &Value) -> Vec<String> {
    list.as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap().split(' ').next().unwrap().to_string())
        .collect()
}

#[test]
fn reserves_at_their_bounds_are_reported() {
    let dir = scratch("bounds");
    let reserves = std::fs::read_to_string(fixture(
        "fixtures/trials/default_swing/swing_reserve_actuators.xml",
    ))
    .unwrap()
    .replace(
        "<optimal_force>1</optimal_force>",
        "<optimal_force>1</optimal_force><min_control>-4</min_control><max_control>4</max_control>",
    );
    std::fs::write(dir.join("reserves.xml"), reserves).unwrap();
    let model = fixture("fixtures/models/gaitdecomp_default_23dof.osim");
    let (doc, stderr) = run(&model, &dir.join("reserves.xml"));
    let limits = &doc["checks"]["limits"];
    let at_bounds = names(&limits["actuators_at_bounds"]);
    // the swing hip's reserves carry up to 5.8 N·m after toe-off unbounded (README)
    assert!(
        at_bounds.contains(&"reserve_hip_rotation_r".to_string()),
        "{limits}"
    );
    assert!(
        stderr.contains("actuators at a bound of their control range"),
        "{stderr}"
    );
    assert!(stderr.contains("reserve_hip_rotation_r ("), "{stderr}");
    // the bounds hold, and so do the equations of motion (the muscles took the rest)
    let acts = doc["actuators"].as_array().unwrap();
    for f in doc["frames"].as_array().unwrap() {
        for (a, x) in acts.iter().zip(f["activation"].as_array().unwrap()) {
            if a["kind"] == "reserve" {
                assert!(x.as_f64().unwrap().abs() <= 4.0 + 1e-9, "{a}: {x}");
            }
        }
    }
    assert!(doc["checks"]["eom_residual_max_relative"].as_f64().unwrap() < 1e-9);
    // the unbounded reserves of the fixture are never "at a bound"
    let (free, _) = run(
        &model,
        &fixture("fixtures/trials/default_swing/swing_reserve_actuators.xml"),
    );
    assert!(names(&free["checks"]["limits"]["actuators_at_bounds"]).is_empty());
    // toe-off: the swing iliacus is at full activation (README "the fixture against the paper")
    assert!(
        names(&free["checks"]["limits"]["muscles_at_full_activation"])
            .contains(&"iliacus_r".to_string())
    );
}

#[test]
fn a_muscle_without_force_capacity_is_reported_and_left_at_its_minimum() {
    let dir = scratch("capacity");
    let text =
        std::fs::read_to_string(fixture("fixtures/models/gaitdecomp_default_23dof.osim")).unwrap();
    // tib_ant_r's tendon longer than the whole path: its fiber is at its minimum length
    let at = text.find("name=\"tib_ant_r\"").unwrap();
    let slack = at + text[at..].find("<tendon_slack_length>").unwrap();
    let end = slack + text[slack..].find("</tendon_slack_length>").unwrap();
    let changed = format!("{}<tendon_slack_length>1.5{}", &text[..slack], &text[end..]);
    std::fs::write(dir.join("model.osim"), changed).unwrap();
    let (doc, stderr) = run(
        &dir.join("model.osim"),
        &fixture("fixtures/trials/default_swing/swing_reserve_actuators.xml"),
    );
    assert_eq!(
        names(&doc["checks"]["limits"]["muscles_without_capacity"]),
        vec!["tib_ant_r".to_string()]
    );
    assert!(
        stderr.contains("muscles that cannot produce force"),
        "{stderr}"
    );
    let j = doc["actuators"]
        .as_array()
        .unwrap()
        .iter()
        .position(|a| a["name"] == "tib_ant_r")
        .unwrap();
    for f in doc["frames"].as_array().unwrap() {
        assert_eq!(f["max_force"][j], 0.0);
        assert_eq!(f["force"][j], 0.0);
        assert!((f["activation"][j].as_f64().unwrap() - 0.01).abs() < 1e-9);
    }
}
