//! `analyze` on the real trials against the OpenSim-based induced-position references
//! (../shared/reference/*/induced_positions.json), at the tolerances of IAA.md, with the swing
//! interval found from the data (toe-off to peak knee flexion).

mod common;

use std::path::Path;

use gaitdecomp::analysis::events::EndEvent;
use gaitdecomp::analysis::groups::Side;
use gaitdecomp::analysis::integration::Integration;
use gaitdecomp::commands::analyze::{run, AnalyzeArgs, Interval};
use gaitdecomp::commands::iaa::IaaArgs;
use gaitdecomp::pipeline::PositionsOptions;
use serde_json::Value;

struct Trial {
    dir: &'static str,
    model: &'static str,
    prefix: &'static str,
    grf: &'static str,
    actuators: Option<&'static str>,
    side: Side,
    stride: usize,
    /// Muscles with two active wraps at t0, whose OpenSim moment arms are stale there.
    stale_two_wrap: &'static [&'static str],
}

/// The Rajagopal2016 walk's right swing, toe-off to the maximum of knee_angle_r.
const RAJAGOPAL_RIGHT_SWING: Trial = Trial {
    dir: "rajagopal2016_walk",
    model: "Rajagopal2016.osim",
    prefix: "rajagopal2016_walk",
    grf: "grf_walk.xml",
    actuators: None,
    side: Side::Right,
    stride: 1,
    stale_two_wrap: &["gasmed_l"],
};

fn analyze(shared: &Path, t: &Trial) -> Value {
    analyze_with_summary(shared, t).0
}

fn analyze_with_summary(shared: &Path, t: &Trial) -> (Value, String) {
    let d = shared.join("opensim/trials").join(t.dir);
    let iaa = IaaArgs {
        model: shared.join("opensim/models").join(t.model),
        actuators: t.actuators.map(|a| d.join(a)),
        kinematics: d.join(format!("{}_Kinematics_q.sto", t.prefix)),
        speeds: Some(d.join(format!("{}_Kinematics_u.sto", t.prefix))),
        accelerations: Some(d.join(format!("{}_Kinematics_dudt.sto", t.prefix))),
        forces: Some(d.join(format!("{}_Actuation_force.sto", t.prefix))),
        external_loads: d.join(t.grf),
        ..IaaArgs::default()
    };
    let args = AnalyzeArgs {
        iaa,
        groups: None,
        options: PositionsOptions {
            interval: Interval::Events {
                end: EndEvent::PeakKneeFlexion,
            },
            side: Some(t.side),
            stride: t.stride,
            integration: Integration::Trapezoid,
            event_threshold: 10.0,
            event_hysteresis: 0.0,
            velocities: false,
            time_series: true,
            threads: 2,
            residual_threshold: 1.0,
        },
    };
    let out = run(&args).unwrap();
    (out.document_value(), out.summary)
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn vec(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(f).collect()
}

/// Rotational coordinates in deg (tolerance `rot`), translational in m (tolerance `trans`).
fn close_per_coordinate(
    a: &Value,
    b: &Value,
    rotational: &[bool],
    rot: f64,
    trans: f64,
    what: &str,
) -> f64 {
    let (x, y) = (vec(a), vec(b));
    assert_eq!(x.len(), y.len(), "{what}");
    let mut worst: f64 = 0.0;
    for k in 0..x.len() {
        let tol = if rotational[k] { rot } else { trans };
        assert!(
            (x[k] - y[k]).abs() <= tol,
            "{what}[{k}]: {} vs {} (tolerance {tol})",
            x[k],
            y[k]
        );
        worst = worst.max((x[k] - y[k]).abs() / tol);
    }
    worst
}

fn check_decomposition(o: &Value, r: &Value, rotational: &[bool], label: &str) {
    // grid
    let (go, gr) = (vec(&o["method"]["grid_s"]), vec(&r["method"]["grid_s"]));
    assert_eq!(go.len(), gr.len(), "{label}: frame grid");
    for (a, b) in go.iter().zip(&gr) {
        assert!((a - b).abs() < 1e-9, "{label}: grid {a} vs {b}");
    }
    close_per_coordinate(&o["q0"], &r["q0"], rotational, 1e-6, 1e-8, "q0");
    close_per_coordinate(&o["qdot0"], &r["qdot0"], rotational, 1e-6, 1e-8, "qdot0");
    let (at_o, at_r) = (&o["at_t1"], &r["at_t1"]);
    let mut worst: f64 = 0.0;
    for (c, rv) in at_r["contributors"].as_object().unwrap() {
        worst = worst.max(close_per_coordinate(
            &at_o["contributors"][c],
            rv,
            rotational,
            1e-4,
            1e-6,
            &format!("{label} at_t1 {c}"),
        ));
    }
    for key in ["initial_velocity_term", "observed"] {
        close_per_coordinate(&at_o[key], &at_r[key], rotational, 1e-4, 1e-6, key);
    }
    for key in [
        "sum",
        "residual",
        "total_double_integrated",
        "measured_udot_double_integrated",
    ] {
        close_per_coordinate(&at_o[key], &at_r[key], rotational, 1e-3, 1e-5, key);
    }
    // time series at every frame
    let ts_o = &o["time_series"];
    let ts_r = &r["time_series"];
    for (c, rv) in ts_r["contributors"].as_object().unwrap() {
        for (i, (a, b)) in ts_o["contributors"][c]
            .as_array()
            .unwrap()
            .iter()
            .zip(rv.as_array().unwrap())
            .enumerate()
        {
            close_per_coordinate(
                a,
                b,
                rotational,
                1e-4,
                1e-6,
                &format!("{label} series {c} frame {i}"),
            );
        }
    }
    for key in ["initial_velocity_term", "observed", "sum", "residual"] {
        for (a, b) in ts_o[key]
            .as_array()
            .unwrap()
            .iter()
            .zip(ts_r[key].as_array().unwrap())
        {
            close_per_coordinate(a, b, rotational, 1e-3, 1e-5, key);
        }
    }
    // groups: same members, sums within 1e-3 deg
    for (g, members) in r["groups"].as_object().unwrap() {
        assert_eq!(&o["groups"][g], members, "{label}: members of group {g}");
    }
    for (coord, groups) in r["grouped_at_t1"].as_object().unwrap() {
        for (g, v) in groups.as_object().unwrap() {
            let ours = f(&o["grouped_at_t1"][coord][g]);
            assert!(
                (ours - f(v)).abs() <= 1e-3,
                "{label}: {coord} {g}: {ours} vs {v}"
            );
        }
    }
    println!("{label}: worst contributor deviation at t1 = {worst:.1e} of 1e-4 deg");
}

fn check(t: &Trial) {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let o = analyze(&shared, t);
    let r: Value = serde_json::from_str(
        &std::fs::read_to_string(
            shared
                .join("reference")
                .join(t.dir)
                .join("induced_positions.json"),
        )
        .unwrap(),
    )
    .unwrap();
    let iaa: Value = serde_json::from_str(
        &std::fs::read_to_string(shared.join("reference").join(t.dir).join("iaa.json")).unwrap(),
    )
    .unwrap();
    // events: the swing found in the data
    let swing = &iaa["settings"]["swing"];
    assert!((f(&o["events"]["t0_s"]) - f(&swing["t0_s"])).abs() < 1e-9);
    assert!((f(&o["events"]["t1_s"]) - f(&swing["t1_s"])).abs() < 1e-9);
    assert!((f(&o["events"]["t_toe_off_grf_s"]) - f(&swing["t_toe_off_grf_s"])).abs() < 1e-9);
    assert_eq!(
        o["events"]["clamped_to_first_frame"],
        swing["clamped_to_first_frame"]
    );
    let rotational: Vec<bool> = iaa["coordinates"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["type"] == "rotational")
        .collect();
    check_decomposition(&o, &r, &rotational, &format!("{} actuators", t.dir));
    // (rajagopal2016_walk has no joint-moment reference.)
    if !r["joint_moment_decomposition"].is_null() {
        check_decomposition(
            &o["joint_moment_decomposition"],
            &r["joint_moment_decomposition"],
            &rotational,
            &format!("{} joint moments", t.dir),
        );
    }
    // Joints spanned (|moment arm| > 1e-5 m at t0). Where two wraps are active OpenSim's moment
    // arms come from stale tangent points and it reports gasmed_l about the hip, a joint the
    // muscle does not cross (../shared/reference/README.md, "Path wrapping"); ours does not.
    for (m, rv) in r["muscle_joints_spanned"].as_object().unwrap() {
        let ov = &o["muscle_joints_spanned"][m];
        if t.stale_two_wrap.contains(&m.as_str()) {
            let without_hip: Vec<&Value> = rv
                .as_array()
                .unwrap()
                .iter()
                .filter(|j| *j != "hip")
                .collect();
            assert_eq!(
                ov.as_array().unwrap().iter().collect::<Vec<_>>(),
                without_hip,
                "{m}"
            );
            assert!(rv.as_array().unwrap().iter().any(|j| j == "hip"), "{m}");
        } else {
            assert_eq!(ov, rv, "joints spanned by {m}");
        }
    }
    assert_eq!(
        o["muscle_joints_spanned"].as_object().unwrap().len(),
        r["muscle_joints_spanned"].as_object().unwrap().len()
    );
    // per unit force (Eq. 11)
    for (m, rv) in r["per_unit_force_at_t1"]["muscles"].as_object().unwrap() {
        let ov = &o["per_unit_force_at_t1"]["muscles"][m];
        assert!(
            (f(&ov["mean_force_N"]) - f(&rv["mean_force_N"])).abs()
                <= 1e-6 * f(&rv["mean_force_N"]).abs().max(1.0)
        );
        for (c, v) in rv["per_newton"].as_object().unwrap() {
            // A muscle with zero force has no value per newton (null on both sides).
            if v.is_null() {
                assert!(ov["per_newton"][c].is_null(), "{m} per newton {c}");
                continue;
            }
            let tol = 1e-4 / f(&rv["mean_force_N"]).abs().max(1e-3);
            assert!(
                (f(&ov["per_newton"][c]) - f(v)).abs() <= tol,
                "{m} per newton {c}"
            );
        }
    }
}

#[test]
fn gait2354_left_swing_matches_the_reference() {
    check(&Trial {
        dir: "gait2354_walk1",
        model: "gait2354_subject01.osim",
        prefix: "subject01_walk1",
        grf: "subject01_walk1_grf.xml",
        actuators: Some("gait2354_CMC_Actuators.xml"),
        side: Side::Left,
        stride: 1,
        stale_two_wrap: &[],
    });
}

#[test]
fn gait10dof_right_swing_matches_the_reference() {
    check(&Trial {
        dir: "gait10dof_walk",
        model: "gait10dof18musc_subject01.osim",
        prefix: "walk_subject",
        grf: "subject01_walk_grf.xml",
        actuators: Some("gait10dof_Reserve_Actuators.xml"),
        side: Side::Right,
        stride: 2,
        stale_two_wrap: &[],
    });
}

/// The Rajagopal model (path wrapping, patella couplers, locks; knee flexion positive): the
/// right swing, toe-off to the *maximum* of knee_angle_r.
#[test]
fn rajagopal2016_right_swing_matches_the_reference() {
    check(&RAJAGOPAL_RIGHT_SWING);
}

/// The knee summary of the Rajagopal swing names each term's movement by the model's own sign
/// (knee flexion positive here): the knee flexes from t0 to t1 (+9.7°) and the vasti extend it.
#[test]
fn rajagopal2016_knee_summary_says_flexion_and_extension_in_words() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let (doc, summary) = analyze_with_summary(&shared, &RAJAGOPAL_RIGHT_SWING);
    println!("{summary}");
    assert!(
        summary.contains("in this model knee flexion is positive knee_angle_r"),
        "{summary}"
    );
    // Every signed value carries the word of its sign in this model: + flexion, − extension.
    let mut checked = 0;
    for line in summary.lines() {
        let Some(deg) = line.find('°') else { continue };
        let value: f64 = line[..deg]
            .rsplit(' ')
            .next()
            .unwrap()
            .parse()
            .unwrap_or_else(|e| panic!("{e}: {line}"));
        if line.contains("knee angle at") {
            continue; // a position, described by its own sign as well
        }
        if value.abs() >= 0.005 {
            let word = if value > 0.0 {
                "(flexion)"
            } else {
                "(extension)"
            };
            assert!(line.contains(word), "{line}");
            checked += 1;
        }
    }
    assert!(checked >= 10, "{summary}");
    let vasti = doc["grouped_at_t1"]["knee_angle_r"]["swing_vasti"]
        .as_f64()
        .unwrap();
    assert!(vasti < -30.0, "swing vasti {vasti}");
    assert!(summary
        .lines()
        .any(|l| l.contains("vasti (swing)") && l.contains("(extension)")));
}

/// Why the Rajagopal swing does not reconstruct (its knee residual is +79.5°): its actuator
/// forces are synthetic (../shared/opensim/README.md: sinusoids of 5–20 % of Fmax), so the
/// accelerations they induce are not the measured ones. The residual breakdown splits that part
/// through the net-joint-moment decomposition of the same frames (inverse-dynamics moments,
/// dynamically consistent by construction): the forces' share is nearly all of it, the rolling
/// contact's (the left stance foot's point at the centre of pressure slides 17–38 mm/s and the
/// foot turns 19–32°/s about the vertical in these kinematics) a fraction of a degree at the
/// swing knee and ~2.3° at the stance ankle, and q, u, u̇ agree with each other to 0.006°.
#[test]
fn rajagopal2016_residual_is_the_synthetic_forces_not_the_contact_or_the_kinematics() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let doc = analyze(&shared, &RAJAGOPAL_RIGHT_SWING);
    assert_eq!(doc["reconstruction_check"]["valid"], false);
    let names: Vec<&str> = doc["coordinates"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_str().unwrap())
        .collect();
    let b = &doc["residual_breakdown_at_t1"];
    let split = &b["total_vs_measured_udot_split"];
    assert_eq!(split["same_contact_sets"], true, "{split}");
    let (tm, forces, contact) = (
        vec(&b["total_vs_measured_udot"]),
        vec(&split["actuators_vs_joint_moments"]),
        vec(&split["joint_moments_vs_measured_udot"]),
    );
    let jm = vec(
        &doc["joint_moment_decomposition"]["residual_breakdown_at_t1"]["total_vs_measured_udot"],
    );
    for k in 0..names.len() {
        // an identity: the two parts are the whole, the second the moments' own
        assert!(
            (forces[k] + contact[k] - tm[k]).abs() <= 1e-9 * (1.0 + tm[k].abs()),
            "{}",
            names[k]
        );
        assert!((contact[k] - jm[k]).abs() <= 1e-9, "{}", names[k]);
    }
    assert!(doc["joint_moment_decomposition"]
        .get("residual_breakdown_at_t1")
        .and_then(|b| b.get("total_vs_measured_udot_split"))
        .is_none());
    let at = |name: &str| names.iter().position(|c| *c == name).unwrap();
    let residual = vec(&doc["at_t1"]["residual"]);
    let integration = vec(&b["integration_of_measured_udot_vs_observed"]);
    let knee = at("knee_angle_r");
    assert!((residual[knee] - 79.53).abs() < 0.01, "{}", residual[knee]);
    assert!((forces[knee] + 79.36).abs() < 0.01, "{}", forces[knee]);
    assert!((contact[knee] + 0.163).abs() < 0.001, "{}", contact[knee]);
    assert!(integration[knee].abs() < 0.01, "{}", integration[knee]);
    for c in ["hip_flexion_r", "knee_angle_r", "ankle_angle_r"] {
        let k = at(c);
        assert!(
            forces[k].abs() > 100.0 * contact[k].abs(),
            "{c}: {} vs {}",
            forces[k],
            contact[k]
        );
        assert!(contact[k].abs() < 1.0, "{c}: {}", contact[k]);
    }
    // the stance foot's contact leaves more at the stance ankle, still a few degrees
    let ankle_l = at("ankle_angle_l");
    assert!(
        (contact[ankle_l] + 2.28).abs() < 0.01,
        "{}",
        contact[ankle_l]
    );
}
