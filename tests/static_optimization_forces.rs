//! Forces from static optimization inside an analysis (`--forces static-optimization`): the
//! decomposition with the computed forces is the decomposition with the same forces given as
//! a file, number for number; the answer says that the forces were estimated, and how; and the
//! reconstruction still closes (the forces satisfy the analysis's own equations of motion).
//! On the built-in swing fixture (always) and the gait2354 left swing (with ../shared).

mod common;

use std::path::{Path, PathBuf};

use common::pendulum::Scratch;
use gaitdecomp::analysis::events::EndEvent;
use gaitdecomp::analysis::groups::Side;
use gaitdecomp::analysis::ContactModel;
use gaitdecomp::commands::analyze::{run, AnalyzeArgs, Interval};
use gaitdecomp::commands::iaa::IaaArgs;
use gaitdecomp::pipeline::{IaaOptions, PositionsOptions};
use serde_json::Value;

fn analyze_args(iaa: IaaArgs, interval: Interval, side: Side) -> AnalyzeArgs {
    AnalyzeArgs {
        iaa,
        options: PositionsOptions {
            interval,
            side: Some(side),
            threads: 2,
            ..PositionsOptions::default()
        },
        ..AnalyzeArgs::default()
    }
}

/// The `forces` block written as an OpenSim .sto of forces by actuator (shortest round-trip
/// decimal: the file holds the same doubles).
fn write_forces(block: &Value, path: &Path) {
    let names: Vec<&str> = block["actuators"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    let time = block["time_s"].as_array().unwrap();
    let force = block["force"].as_array().unwrap();
    let mut text = format!(
        "estimated_forces\nversion=1\nnRows={}\nnColumns={}\ninDegrees=no\nendheader\ntime\t{}\n",
        time.len(),
        names.len() + 1,
        names.join("\t")
    );
    for (t, row) in time.iter().zip(force) {
        let values: Vec<String> = row
            .as_array()
            .unwrap()
            .iter()
            .map(|v| format!("{:e}", v.as_f64().unwrap()))
            .collect();
        text += &format!("{:e}\t{}\n", t.as_f64().unwrap(), values.join("\t"));
    }
    std::fs::write(path, text).unwrap();
}

/// Runs the analysis with estimated forces, then with those forces from a file; returns the
/// two documents.
fn both(iaa: IaaArgs, interval: Interval, side: Side, scratch: &Path) -> (Value, Value) {
    let estimated = run(&analyze_args(
        IaaArgs {
            forces: None,
            options: IaaOptions {
                estimate_forces: true,
                ..iaa.options.clone()
            },
            ..iaa.clone()
        },
        interval.clone(),
        side,
    ))
    .unwrap()
    .document_value();
    let block = &estimated["forces"];
    assert_eq!(block["estimated"], true);
    assert!(block["note"]
        .as_str()
        .unwrap()
        .contains("estimated by static optimization"));
    assert_eq!(
        block["optimal_frames"], block["frames"],
        "every frame solved to its optimum"
    );
    assert!(block["eom_residual_max_relative"].as_f64().unwrap() < 1e-9);
    let file = scratch.join("estimated_forces.sto");
    write_forces(block, &file);
    let given = run(&analyze_args(
        IaaArgs {
            forces: Some(file),
            options: IaaOptions {
                estimate_forces: false,
                ..iaa.options.clone()
            },
            ..iaa
        },
        interval,
        side,
    ))
    .unwrap()
    .document_value();
    assert_eq!(given["forces"]["estimated"], false);
    (estimated, given)
}

/// Every part of the two answers but the `forces` block, the warnings and the kinematics
/// note is the same JSON, number for number.
fn assert_same_decomposition(a: &Value, b: &Value, what: &str) -> usize {
    let strip = |v: &Value| {
        let mut v = v.clone();
        let o = v.as_object_mut().unwrap();
        o.remove("forces");
        o.remove("warnings");
        v
    };
    let (a, b) = (strip(a), strip(b));
    let mut numbers = 0;
    compare(&a, &b, what, &mut numbers);
    numbers
}

fn compare(a: &Value, b: &Value, at: &str, numbers: &mut usize) {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            assert_eq!(
                x.keys().collect::<Vec<_>>(),
                y.keys().collect::<Vec<_>>(),
                "{at}"
            );
            for (k, v) in x {
                compare(v, &y[k], &format!("{at}/{k}"), numbers);
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{at}");
            for (i, (u, v)) in x.iter().zip(y).enumerate() {
                compare(u, v, &format!("{at}/{i}"), numbers);
            }
        }
        (Value::Number(x), Value::Number(y)) => {
            *numbers += 1;
            assert_eq!(x.as_f64(), y.as_f64(), "{at}");
        }
        _ => assert_eq!(a, b, "{at}"),
    }
}

#[test]
fn built_in_fixture_decomposition_with_estimated_forces_equals_it_with_them_from_a_file() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let d = root.join("fixtures/trials/default_swing");
    let iaa = IaaArgs {
        model: root.join("fixtures/models/gaitdecomp_default_23dof.osim"),
        actuators: Some(d.join("swing_reserve_actuators.xml")),
        kinematics: d.join("swing_Kinematics_q.sto"),
        speeds: Some(d.join("swing_Kinematics_u.sto")),
        accelerations: Some(d.join("swing_Kinematics_dudt.sto")),
        external_loads: d.join("swing_grf.xml"),
        options: IaaOptions {
            contact: ContactModel::Weld,
            contact_bodies: vec!["calcn_l".into()],
            ..IaaOptions::default()
        },
        ..IaaArgs::default()
    };
    let scratch = Scratch::new("so_forces_fixture");
    let interval = Interval::Explicit {
        from: Some(0.0),
        to: Some(0.143),
    };
    let (estimated, given) = both(iaa, interval, Side::Right, &scratch.0);
    let n = assert_same_decomposition(&estimated, &given, "fixture");
    // The forces close the equations of motion: the reconstruction holds as with the
    // fixture's own forces.
    assert_eq!(estimated["reconstruction_check"]["valid"], true);
    println!("built-in fixture swing: {n} numbers equal with estimated and with given forces");
}

#[test]
fn gait2354_left_swing_decomposition_with_estimated_forces_equals_it_with_them_from_a_file() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let t = shared.join("opensim/trials/gait2354_walk1");
    let iaa = IaaArgs {
        model: shared.join("opensim/models/gait2354_subject01.osim"),
        actuators: Some(t.join("gait2354_CMC_Actuators.xml")),
        kinematics: t.join("subject01_walk1_Kinematics_q.sto"),
        speeds: Some(t.join("subject01_walk1_Kinematics_u.sto")),
        accelerations: Some(t.join("subject01_walk1_Kinematics_dudt.sto")),
        external_loads: t.join("subject01_walk1_grf.xml"),
        ..IaaArgs::default()
    };
    let scratch = Scratch::new("so_forces_gait2354");
    let interval = Interval::Events {
        end: EndEvent::PeakKneeFlexion,
    };
    let (estimated, given) = both(iaa, interval, Side::Left, &scratch.0);
    let n = assert_same_decomposition(&estimated, &given, "gait2354");
    assert_eq!(estimated["reconstruction_check"]["valid"], true);
    println!("gait2354 left swing: {n} numbers equal with estimated and with given forces");
}

/// Forces that cannot close the equations of motion are refused, not used: gait2354 without
/// its residual and reserve actuators (nothing acts on the pelvis or the toes).
#[test]
fn infeasible_static_optimization_is_refused_with_the_coordinates_named() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let t = shared.join("opensim/trials/gait2354_walk1");
    let iaa = IaaArgs {
        model: shared.join("opensim/models/gait2354_subject01.osim"),
        kinematics: t.join("subject01_walk1_Kinematics_q.sto"),
        speeds: Some(t.join("subject01_walk1_Kinematics_u.sto")),
        accelerations: Some(t.join("subject01_walk1_Kinematics_dudt.sto")),
        external_loads: t.join("subject01_walk1_grf.xml"),
        options: IaaOptions {
            estimate_forces: true,
            ..IaaOptions::default()
        },
        ..IaaArgs::default()
    };
    let args = analyze_args(
        iaa,
        Interval::Explicit {
            from: Some(0.9),
            to: Some(1.0),
        },
        Side::Left,
    );
    let Err(e) = run(&args) else {
        panic!("static optimization without residual actuators was accepted");
    };
    let text = e.to_string();
    assert!(
        text.contains("cannot meet the equations of motion"),
        "{text}"
    );
    assert!(
        text.contains("pelvis_tilt") && text.contains("mtp_angle_r"),
        "{text}"
    );
    assert!(text.contains("--actuators"), "{text}");
}
