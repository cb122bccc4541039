//! Answers that looked valid when they were not (issue #13), at the library/CLI layer: duplicate
//! labels and names, unknown model elements, absurd values, the reconstruction check, cut
//! intervals, a loaded "swing" foot, absent forces, files given in the wrong place. Real OpenSim
//! files are read in place from ../shared (skipped when it is absent).

mod common;

use std::path::{Path, PathBuf};

use common::pendulum::{cli, Scratch, KINEMATICS, MODEL};

use gaitdecomp::analysis::events::EndEvent;
use gaitdecomp::analysis::groups::Side;
use gaitdecomp::analysis::integration::Integration;
use gaitdecomp::commands::analyze::{run, AnalyzeArgs, Interval};
use gaitdecomp::commands::iaa::IaaArgs;
use gaitdecomp::io::external_loads::ExternalLoads;
use gaitdecomp::io::storage::Storage;
use gaitdecomp::model::parse_osim;
use gaitdecomp::pipeline::PositionsOptions;
use gaitdecomp::trial::actuator_forces::ActuatorForces;

/// `evaluate` on a model text and a kinematics text, in a scratch folder.
fn evaluate(tag: &str, model: &str, q: &str) -> (i32, String, String) {
    let s = Scratch::new(tag);
    let m = s.file("m.osim", model);
    let q = s.file("q.sto", q);
    cli(&[
        "evaluate",
        "--model",
        m.to_str().unwrap(),
        "--kinematics",
        q.to_str().unwrap(),
    ])
}

fn refused(r: (i32, String, String), expect: &[&str]) {
    let (code, stdout, stderr) = r;
    assert_ne!(code, 0, "should fail; stderr: {stderr}");
    assert!(stdout.is_empty(), "stdout must stay empty: {stdout}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    for e in expect {
        assert!(stderr.contains(e), "stderr lacks {e:?}: {stderr}");
    }
}

fn str_of(p: &Path) -> &str {
    p.to_str().unwrap()
}

// 1. duplicate column labels

#[test]
fn gait2392_ik_with_duplicate_unused_labels_is_read_with_a_warning() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let o = shared.join("opensim");
    let (code, stdout, stderr) = cli(&[
        "evaluate",
        "--model",
        str_of(&o.join("models/gait2392_subject01.osim")),
        "--kinematics",
        str_of(&o.join("trials/gait2392_walk1/subject01_walk1_ik.mot")),
        "--times",
        "1.0",
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stderr.contains("duplicate column label(s) ignored, as their columns are not used"),
        "{stderr}"
    );
    assert!(stderr.contains("'ground_force_vx' (columns"), "{stderr}");
    assert!(!stderr.contains("rename_duplicate_labels"), "{stderr}");
    let doc: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert!(doc["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .any(|w| w.as_str().unwrap().contains("ground_force_vx")));
}

#[test]
fn duplicate_of_a_used_column_is_refused_precisely() {
    let q =
        "q\nversion=1\ninDegrees=yes\nendheader\ntime\ttheta\tx\ttheta\n0\t1\t0\t2\n0.1\t2\t0\t3\n";
    refused(
        evaluate("dupq", MODEL, q),
        &[
            "column 'theta'",
            "model coordinate 'theta'",
            "columns 2, 4",
            "keep one column labelled 'theta'",
        ],
    );
    // Unused duplicates are accepted, with a warning naming them.
    let q =
        "q\nversion=1\ninDegrees=yes\nendheader\ntime\ttheta\tx\tx\n0\t10\t0\t2\n0.1\t20\t0\t3\n";
    let (code, _, stderr) = evaluate("dupx", MODEL, q);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("'x' (columns 3, 4)"), "{stderr}");
}

#[test]
fn duplicate_actuator_force_column_is_refused() {
    let model = parse_osim(MODEL).unwrap();
    let s = Storage::parse(
        "f\nendheader\ntime\tstrap\tstrap\n0\t1\t2\n0.1\t1\t2\n",
        "forces.sto",
    )
    .unwrap();
    let e = ActuatorForces::from_storage(&model, &s, &[0.0, 0.1]).unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("column 'strap'") && text.contains("columns 2, 3"),
        "{text}"
    );
}

// 2. duplicate names in the model

#[test]
fn duplicate_names_in_the_model_are_refused() {
    // A second joint (and body) whose coordinate has the same name as the first's.
    let two_coordinates = MODEL.to_string();
    let two_coordinates = two_coordinates
        .replace(
            "</objects></BodySet>",
            r#"<Body name="link2"><mass>1</mass><mass_center>0 -0.5 0</mass_center><inertia>0.1 0.1 0.1 0 0 0</inertia></Body></objects></BodySet>"#,
        )
        .replace(
            "</objects></JointSet>",
            r#"<PinJoint name="hinge2"><socket_parent_frame>/bodyset/link</socket_parent_frame><socket_child_frame>/bodyset/link2</socket_child_frame><coordinates><Coordinate name="theta"/></coordinates></PinJoint></objects></JointSet>"#,
        );
    refused(
        evaluate("dupc", &two_coordinates, KINEMATICS),
        &["coordinate 'theta' is defined twice"],
    );
    let two_joints =
        two_coordinates.replace(r#"<PinJoint name="hinge2">"#, r#"<PinJoint name="hinge">"#);
    let two_joints = two_joints.replacen(
        r#"<Coordinate name="theta"/>"#,
        r#"<Coordinate name="phi"/>"#,
        1,
    );
    refused(
        evaluate("dupj", &two_joints, KINEMATICS),
        &["joint name 'hinge' is used twice", "line"],
    );
    let two_bodies = MODEL.replace(
        "</objects></BodySet>",
        r#"<Body name="link"><mass>1</mass></Body></objects></BodySet>"#,
    );
    refused(
        evaluate("dupb", &two_bodies, KINEMATICS),
        &["body name 'link' is used twice"],
    );
    let two_forces = MODEL.replace(
        "</objects></ForceSet>",
        r#"<CoordinateActuator name="strap"><coordinate>theta</coordinate></CoordinateActuator></objects></ForceSet>"#,
    );
    refused(
        evaluate("dupf", &two_forces, KINEMATICS),
        &["force name 'strap' is used twice"],
    );
    let two_wraps = MODEL.replace(
        "<inertia>0.1 0.1 0.1 0 0 0</inertia></Body>",
        r#"<inertia>0.1 0.1 0.1 0 0 0</inertia><WrapObjectSet><objects><WrapSphere name="w"><radius>0.1</radius></WrapSphere><WrapSphere name="w"><radius>0.2</radius></WrapSphere></objects></WrapObjectSet></Body>"#,
    );
    refused(
        evaluate("dupw", &two_wraps, KINEMATICS),
        &["wrap object name 'w' is used twice"],
    );
}

// 3. unknown elements

#[test]
fn unknown_elements_that_may_change_the_mechanics_are_refused() {
    for (tag, model, owner) in [
        ("um", MODEL.replace("<gravity>", "<a/>\n<gravity>"), "Model"),
        (
            "ub",
            MODEL.replace("<BodySet><objects>", "<BodySet><a/><objects>"),
            "BodySet",
        ),
        (
            "ubd",
            MODEL.replace("<mass>2</mass>", "<mass>2</mass><masss>3</masss>"),
            "Body",
        ),
    ] {
        let bad = if tag == "ubd" { "masss" } else { "a" };
        refused(
            evaluate(tag, &model, KINEMATICS),
            &[
                &format!("unknown element <{bad}> in <{owner}>"),
                "m.osim:",
                "known elements",
            ],
        );
    }
    // A known non-mechanical element: ignored with a warning.
    let model = MODEL.replace(
        "<gravity>",
        "<ModelVisualPreferences><a/></ModelVisualPreferences><gravity>",
    );
    let (code, _, stderr) = evaluate("uvis", &model, KINEMATICS);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stderr.contains("ignored <ModelVisualPreferences>"),
        "{stderr}"
    );
    // Units other than SI: refused.
    let model = MODEL.replace(
        "<gravity>",
        "<length_units>millimeters</length_units><gravity>",
    );
    refused(evaluate("uunit", &model, KINEMATICS), &["only SI units"]);
}

fn osim_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd {
        let p = e.unwrap().path();
        if p.is_dir() {
            osim_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "osim") {
            out.push(p);
        }
    }
}

#[test]
fn every_real_model_still_loads() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    osim_files(&root.join("tests/data"), &mut files);
    osim_files(&root.join("fixtures/models"), &mut files);
    if let Some(shared) = common::shared_dir() {
        osim_files(&shared.join("opensim/models"), &mut files);
    }
    assert!(files.len() >= 10, "{files:?}");
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        match parse_osim(&text) {
            Ok(_) => {}
            // Models made to be refused by other tests (the wrap oracle's unsupported shapes).
            Err(e) if !e.message.contains("unknown element") => {}
            Err(e) => panic!("{}: {e}", f.display()),
        }
    }
}

// 4. absurd values

#[test]
fn absurd_kinematics_are_refused_with_the_plausible_range() {
    let q = "q\nversion=1\ninDegrees=no\nendheader\ntime\ttheta\n0\t0.1\n0.1\t1e200\n0.2\t0.3\n";
    refused(
        evaluate("absq", MODEL, q),
        &[
            "q.sto",
            "column 'theta' at time 0.1 s",
            "e200, read in degrees",
            "|value| <= 1e3 rad",
        ],
    );
    let q = "q\nversion=1\ninDegrees=no\nendheader\ntime\ttheta\n0\t0.1\n0.1\tinf\n";
    refused(evaluate("absinf", MODEL, q), &["infinite"]);
    let q = "q\nversion=1\ninDegrees=no\nendheader\ntime\ttheta\n0\t0.1\n0.1\t2000\n";
    let s = Scratch::new("absrad2");
    let m = s.file("m.osim", MODEL);
    let q = s.file("q.sto", q);
    refused(
        cli(&[
            "evaluate",
            "--model",
            str_of(&m),
            "--kinematics",
            str_of(&q),
            "--angles",
            "rad",
        ]),
        &["radian joint angles never exceed"],
    );
}

#[test]
fn absurd_forces_are_refused() {
    let model = parse_osim(MODEL).unwrap();
    let s = Storage::parse(
        "f\nendheader\ntime\tstrap\n0\t1\n0.1\t1e300\n",
        "forces.sto",
    )
    .unwrap();
    let e = ActuatorForces::from_storage(&model, &s, &[0.0, 0.1])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("forces.sto") && e.contains("'strap' at time 0.1 s") && e.contains("1e5"),
        "{e}"
    );
    let xml = r#"<OpenSimDocument Version="30000"><ExternalLoads name="x"><objects>
      <ExternalForce name="r"><applied_to_body>link</applied_to_body>
        <force_expressed_in_body>ground</force_expressed_in_body>
        <point_expressed_in_body>ground</point_expressed_in_body>
        <force_identifier>ground_force_v</force_identifier>
        <point_identifier>ground_force_p</point_identifier></ExternalForce>
      </objects><datafile>grf.mot</datafile></ExternalLoads></OpenSimDocument>"#;
    let (forces, _) = ExternalLoads::parse_xml(xml, "l.xml").unwrap();
    let grf = |fy: &str, py: &str| {
        Storage::parse(
            &format!("grf\nendheader\ntime\tground_force_vx\tground_force_vy\tground_force_vz\tground_force_px\tground_force_py\tground_force_pz\n0\t0\t700\t0\t0\t0\t0\n0.1\t0\t{fy}\t0\t0\t{py}\t0\n"),
            "grf.mot",
        )
        .unwrap()
    };
    let e = ExternalLoads::from_parts(forces.clone(), grf("1e300", "0"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("grf.mot")
            && e.contains("ground_force_vy")
            && e.contains("0.1 s")
            && e.contains("1e5 N"),
        "{e}"
    );
    let e = ExternalLoads::from_parts(forces.clone(), grf("700", "1e200"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("ground_force_py") && e.contains("1e3 m"), "{e}");
    assert!(ExternalLoads::from_parts(forces, grf("700", "0.5")).is_ok());
}

// 5–8. analyses on the real trials

fn trial_args(
    shared: &Path,
    dir: &str,
    model: &str,
    actuators: &str,
    forces: bool,
    side: Side,
    interval: Interval,
) -> AnalyzeArgs {
    let d = shared.join("opensim/trials").join(dir);
    let iaa = IaaArgs {
        model: shared.join("opensim/models").join(model),
        actuators: Some(d.join(actuators)),
        kinematics: d.join("subject01_walk1_Kinematics_q.sto"),
        speeds: Some(d.join("subject01_walk1_Kinematics_u.sto")),
        accelerations: Some(d.join("subject01_walk1_Kinematics_dudt.sto")),
        forces: forces.then(|| d.join("subject01_walk1_Actuation_force.sto")),
        external_loads: d.join("subject01_walk1_grf.xml"),
        ..IaaArgs::default()
    };
    AnalyzeArgs {
        iaa,
        groups: None,
        options: PositionsOptions {
            interval,
            side: Some(side),
            stride: 1,
            integration: Integration::Trapezoid,
            event_threshold: 10.0,
            event_hysteresis: 0.0,
            velocities: false,
            time_series: false,
            threads: 2,
            residual_threshold: 1.0,
        },
    }
}

fn warnings_of(doc: &serde_json::Value) -> Vec<String> {
    doc["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap().to_string())
        .collect()
}

#[test]
fn failed_reconstruction_check_is_first_in_the_document_and_the_summary() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let args = trial_args(
        &shared,
        "gait2392_walk1",
        "gait2392_subject01.osim",
        "gait2392_CMC_Actuators.xml",
        true,
        Side::Left,
        Interval::Events {
            end: EndEvent::PeakKneeFlexion,
        },
    );
    let out = run(&args).unwrap();
    let document = out.document_value();
    let doc = document.as_object().unwrap();
    assert_eq!(doc.keys().next().unwrap(), "reconstruction_check");
    let c = &doc["reconstruction_check"];
    assert_eq!(c["valid"], false, "{c}");
    let knee = c["residuals_exceeding_at_t1"]["knee_angle_l"]
        .as_f64()
        .unwrap();
    assert!(knee.abs() > 1.0, "{c}");
    let first = out.summary.lines().next().unwrap();
    assert!(
        first.starts_with("RECONSTRUCTION CHECK FAILED: "),
        "{first}"
    );
    assert!(first.contains("knee_angle_l"), "{first}");
}

#[test]
fn passed_reconstruction_check_and_window_cut_back_and_loaded_swing_foot() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    // Right stance analysed as right swing, over 0.83–0.907 s.
    let args = trial_args(
        &shared,
        "gait2354_walk1",
        "gait2354_subject01.osim",
        "gait2354_CMC_Actuators.xml",
        true,
        Side::Right,
        Interval::Explicit {
            from: Some(0.83),
            to: Some(0.907),
        },
    );
    let out = run(&args).unwrap();
    let document = out.document_value();
    let w = warnings_of(&document);
    assert!(
        w.iter()
            .any(|w| w.contains("side 'r' is analysed as the swing limb")
                && w.contains("this is stance")),
        "{w:?}"
    );
    assert!(out
        .warnings
        .iter()
        .any(|w| w.contains("side 'r' is analysed")));
    let rule = document["events"]["rule"].as_str().unwrap();
    assert!(rule.contains("requested 0.83 s to 0.907 s"), "{rule}");
    assert!(document["reconstruction_check"]["valid"].is_boolean());
    // A window beyond the data is cut back: said in warnings, not only in a note.
    let mut args = args;
    args.options.side = Some(Side::Left);
    args.options.interval = Interval::Explicit {
        from: Some(0.9),
        to: Some(1.5),
    };
    let out = run(&args).unwrap();
    let document = out.document_value();
    let w = warnings_of(&document);
    assert!(
        w.iter()
            .any(|w| w.contains("requested interval 0.9–1.5 s") && w.contains("cut back")),
        "{w:?}"
    );
    assert!(
        !w.iter().any(|w| w.contains("side 'l' is analysed")),
        "{w:?}"
    );
}

#[test]
fn toe_off_before_the_kinematics_is_a_warning() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let args = trial_args(
        &shared,
        "gait2354_walk1",
        "gait2354_subject01.osim",
        "gait2354_CMC_Actuators.xml",
        true,
        Side::Left,
        Interval::Events {
            end: EndEvent::PeakKneeFlexion,
        },
    );
    let out = run(&args).unwrap();
    let document = out.document_value();
    let notes = document["events"]["notes"].as_array().unwrap().clone();
    // gait2354's left toe-off (0.7983 s) precedes the kinematics (0.83 s).
    assert!(
        notes
            .iter()
            .any(|n| n.as_str().unwrap().contains("precedes the kinematics")),
        "{notes:?}"
    );
    let w = warnings_of(&document);
    for n in notes {
        assert!(
            w.contains(&n.as_str().unwrap().to_string()),
            "{n} not in {w:?}"
        );
    }
}

#[test]
fn without_forces_the_document_says_why_per_muscle_results_are_absent() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let args = trial_args(
        &shared,
        "gait2354_walk1",
        "gait2354_subject01.osim",
        "gait2354_CMC_Actuators.xml",
        false,
        Side::Left,
        Interval::Explicit {
            from: Some(0.9),
            to: Some(1.0),
        },
    );
    let out = run(&args).unwrap();
    let document = out.document_value();
    let note = document["per_muscle_results"].as_str().unwrap();
    assert!(note.contains("no actuator forces given"), "{note}");
    assert!(out
        .warnings
        .iter()
        .any(|w| w.contains("no actuator forces given")));
    assert_eq!(
        document["reconstruction_check"]["analysis"],
        "net joint moments"
    );
}

// 9. files in the wrong place

#[test]
fn grf_mot_given_as_external_loads_and_a_model_of_another_trial() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let o = shared.join("opensim");
    let t = o.join("trials/gait2354_walk1");
    let e = ExternalLoads::read(&t.join("subject01_walk1_grf.mot"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("this is a motion/storage file"), "{e}");
    assert!(
        e.contains("ExternalLoads .xml that names this file in its <datafile>"),
        "{e}"
    );
    assert!(!e.contains("malformed XML"), "{e}");
    let (code, stdout, stderr) = cli(&[
        "evaluate",
        "--model",
        str_of(&o.join("models/gait10dof18musc_subject01.osim")),
        "--actuators",
        str_of(&t.join("gait2354_CMC_Actuators.xml")),
        "--kinematics",
        str_of(&t.join("subject01_walk1_Kinematics_q.sto")),
    ]);
    refused(
        (code, stdout, stderr.clone()),
        &[
            "the actuator file refers to something model",
            "is this the model of this trial?",
        ],
    );
}
