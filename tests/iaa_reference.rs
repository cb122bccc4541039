//! `iaa` on the real trials against OpenSim 4.6's InducedAccelerations (../shared/reference),
//! at the tolerances of ../shared/reference/IAA.md, reading the trials' own files.

mod common;

use std::path::Path;

use gaitdecomp::analysis::ContactModel;
use gaitdecomp::commands::iaa::{run, IaaArgs};
use gaitdecomp::pipeline::IaaOptions;
use serde_json::Value;

/// The document as a `Value`, to index by name.
fn document_value(o: &gaitdecomp::commands::iaa::IaaOutput) -> Value {
    serde_json::to_value(o.document().unwrap()).unwrap()
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

struct Trial {
    dir: &'static str,
    model: &'static str,
    prefix: &'static str,
    grf: &'static str,
    actuators: Option<&'static str>,
    planar: bool,
}

const GAIT2354: Trial = Trial {
    dir: "gait2354_walk1",
    model: "gait2354_subject01.osim",
    prefix: "subject01_walk1",
    grf: "subject01_walk1_grf.xml",
    actuators: Some("gait2354_CMC_Actuators.xml"),
    planar: false,
};
/// Path wrapping, two patella couplers and eight locks; the model's own 17 CoordinateActuators.
const RAJAGOPAL: Trial = Trial {
    dir: "rajagopal2016_walk",
    model: "Rajagopal2016.osim",
    prefix: "rajagopal2016_walk",
    grf: "grf_walk.xml",
    actuators: None,
    planar: false,
};
const GAIT10DOF: Trial = Trial {
    dir: "gait10dof_walk",
    model: "gait10dof18musc_subject01.osim",
    prefix: "walk_subject",
    grf: "subject01_walk_grf.xml",
    actuators: Some("gait10dof_Reserve_Actuators.xml"),
    planar: true,
};

fn args(shared: &Path, t: &Trial, joint_moments: bool, times: Vec<f64>) -> IaaArgs {
    let d = shared.join("opensim/trials").join(t.dir);
    IaaArgs {
        model: shared.join("opensim/models").join(t.model),
        actuators: t.actuators.filter(|_| !joint_moments).map(|a| d.join(a)),
        kinematics: d.join(format!("{}_Kinematics_q.sto", t.prefix)),
        speeds: Some(d.join(format!("{}_Kinematics_u.sto", t.prefix))),
        accelerations: Some(d.join(format!("{}_Kinematics_dudt.sto", t.prefix))),
        forces: (!joint_moments).then(|| d.join(format!("{}_Actuation_force.sto", t.prefix))),
        external_loads: d.join(t.grf),
        options: IaaOptions {
            times,
            joint_moments,
            ..IaaOptions::default()
        },
    }
}

fn check(shared: &Path, t: &Trial, joint_moments: bool) {
    let file = if joint_moments {
        "iaa_joint_moments.json"
    } else {
        "iaa.json"
    };
    let r: Value = serde_json::from_str(
        &std::fs::read_to_string(shared.join("reference").join(t.dir).join(file)).unwrap(),
    )
    .unwrap();
    let rf = r["frames"].as_array().unwrap();
    let times = rf.iter().map(|f| f["time_s"].as_f64().unwrap()).collect();
    let (o, _) = run(&args(shared, t, joint_moments, times), 2).unwrap();
    let o = document_value(&o);
    assert_eq!(o["contributors"], r["contributors"]);
    let of = o["frames"].as_array().unwrap();
    assert_eq!(of.len(), rf.len());
    let contributors: Vec<String> = r["contributors"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_str().unwrap().to_string())
        .collect();
    let n = r["coordinates"].as_array().unwrap().len();
    // S_c: max over frames of |total| per coordinate
    let mut s = vec![0.0f64; n];
    let mut com_scale = 0.0f64;
    for f in rf {
        for (k, v) in floats(&f["acc"]["total"]).iter().enumerate() {
            s[k] = s[k].max(v.abs());
        }
        com_scale = com_scale.max(
            floats(&f["com_acc"]["total"])
                .iter()
                .fold(0.0, |a, b| a.max(b.abs())),
        );
    }
    let (mut worst_acc, mut worst_com, mut worst_reac, mut worst_sup) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (fo, fr) in of.iter().zip(rf) {
        let time = fr["time_s"].as_f64().unwrap();
        assert_eq!(fo["kinematics_row"], fr["kinematics_row"], "t = {time}");
        assert_eq!(
            fo["contact_active"], fr["contact_active"],
            "contact at t = {time}"
        );
        assert_eq!(
            fo["constraint_equations"], fr["constraint_equations"],
            "equations at t = {time}"
        );
        assert_eq!(
            fo["n_constraint_multipliers"], fr["n_constraint_multipliers"],
            "t = {time}"
        );
        for (x, y) in floats(&fo["actuator_force"])
            .iter()
            .zip(floats(&fr["actuator_force"]))
        {
            assert!(
                (x - y).abs() <= 1e-6 * y.abs().max(1.0),
                "actuator force {x} vs {y} at t = {time}"
            );
        }
        let mut sum = vec![0.0; n];
        for c in &contributors {
            let a = floats(&fo["acc"][c]);
            let b = floats(&fr["acc"][c]);
            for k in 0..n {
                let tol = 1e-6 * s[k] + 1e-6;
                assert!(
                    (a[k] - b[k]).abs() <= tol,
                    "{c} coordinate {k} at t = {time}: {} vs {}",
                    a[k],
                    b[k]
                );
                worst_acc = worst_acc.max((a[k] - b[k]).abs() / tol);
                if c != "total" {
                    sum[k] += a[k];
                }
            }
            let ca = floats(&fo["com_acc"][c]);
            let cb = floats(&fr["com_acc"][c]);
            for k in 0..3 {
                let tol = 1e-6 * com_scale + 1e-6;
                assert!((ca[k] - cb[k]).abs() <= tol, "{c} COM at t = {time}");
                worst_com = worst_com.max((ca[k] - cb[k]).abs());
            }
            let ra = floats(&fo["constraint_reactions"][c]);
            let rb = floats(&fr["constraint_reactions"][c]);
            for k in 0..ra.len() {
                let comp = k % 6;
                // planar model: compare the in-plane components Fx, Fy, Mz only (IAA.md)
                if t.planar && (comp == 2 || comp == 3 || comp == 4) {
                    continue;
                }
                let abs_tol = if comp < 3 { 1e-3 } else { 1e-4 };
                let ok =
                    (ra[k] - rb[k]).abs() <= abs_tol || (ra[k] - rb[k]).abs() <= 1e-6 * rb[k].abs();
                assert!(
                    ok,
                    "{c} reaction component {k} at t = {time}: {} vs {}",
                    ra[k], rb[k]
                );
                worst_reac = worst_reac.max((ra[k] - rb[k]).abs());
            }
        }
        let total = floats(&fo["acc"]["total"]);
        for k in 0..n {
            assert!(
                (sum[k] - total[k]).abs() <= 1e-9 * s[k].max(1.0),
                "superposition coordinate {k} at t = {time}"
            );
            worst_sup = worst_sup.max((sum[k] - total[k]).abs() / s[k].max(1.0));
        }
        if joint_moments {
            for (x, y) in floats(&fo["inverse_dynamics"])
                .iter()
                .zip(floats(&fr["actuator_force"]))
            {
                assert!(
                    (x - y).abs() <= 1e-6 * y.abs().max(1.0),
                    "inverse dynamics {x} vs {y} at t = {time}"
                );
            }
        }
    }
    println!(
        "{} {}: {} frames; worst acc deviation {:.2e} of the tolerance, COM {:.1e} m/s², reactions {:.1e}, superposition {:.1e} rel",
        t.dir,
        file,
        rf.len(),
        worst_acc,
        worst_com,
        worst_reac,
        worst_sup
    );
}

#[test]
fn gait2354_iaa_matches_opensim() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    check(&shared, &GAIT2354, false);
}

#[test]
fn gait2354_joint_moment_iaa_matches_opensim() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    check(&shared, &GAIT2354, true);
}

#[test]
fn rajagopal2016_iaa_matches_opensim() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    check(&shared, &RAJAGOPAL, false);
}

/// Every contributor's accelerations satisfy the model's constraints, as in OpenSim: the
/// couplers (u̇_beta = f′·u̇_knee + f″·u_knee², f = identity here) and the locks (u̇ = 0).
#[test]
fn rajagopal2016_contributors_satisfy_couplers_and_locks() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let (o, _) = run(
        &args(&shared, &RAJAGOPAL, false, vec![0.99, 1.04, 1.1, 1.16]),
        2,
    )
    .unwrap();
    let o = document_value(&o);
    let names: Vec<String> = o["coordinates"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap().to_string())
        .collect();
    let idx = |n: &str| names.iter().position(|x| x == n).unwrap();
    let locked = [
        "subtalar_angle_r",
        "mtp_angle_r",
        "subtalar_angle_l",
        "mtp_angle_l",
        "wrist_flex_r",
        "wrist_dev_r",
        "wrist_flex_l",
        "wrist_dev_l",
    ];
    let mut worst = 0.0f64;
    for f in o["frames"].as_array().unwrap() {
        for (c, acc) in f["acc"].as_object().unwrap() {
            let a = floats(acc);
            let scale = a.iter().fold(1.0f64, |s, x| s.max(x.abs())); // at least 1
            for side in ["r", "l"] {
                let d = a[idx(&format!("knee_angle_{side}_beta"))]
                    - a[idx(&format!("knee_angle_{side}"))];
                assert!(
                    d.abs() <= 1e-10 * scale,
                    "{c}: coupler {side} violated by {d}"
                );
                worst = worst.max(d.abs() / scale);
            }
            for l in locked {
                assert!(
                    a[idx(l)].abs() <= 1e-10 * scale,
                    "{c}: lock {l}: {}",
                    a[idx(l)]
                );
                worst = worst.max(a[idx(l)].abs() / scale);
            }
        }
    }
    println!("coupler and lock accelerations: worst {worst:.1e} relative");
}

#[test]
fn gait10dof_iaa_matches_opensim() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    check(&shared, &GAIT10DOF, false);
}

#[test]
fn gait10dof_joint_moment_iaa_matches_opensim() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    check(&shared, &GAIT10DOF, true);
}

#[test]
fn without_contact_the_total_is_forward_dynamics_with_the_measured_loads() {
    use gaitdecomp::commands::iaa::{read_problem, run_problem};
    use gaitdecomp::dynamics::{self, Data};
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let mut a = args(&shared, &GAIT2354, false, vec![0.83, 0.9, 1.0, 1.19]);
    a.options.contact = ContactModel::None;
    let problem = read_problem(&a).unwrap();
    let out = run_problem(&problem).unwrap();
    assert_eq!(out.contributors.last().unwrap(), "external_loads");
    let m = &problem.model;
    let mut d = Data::new(m);
    for (i, &r) in problem.rows.iter().enumerate() {
        let k = &problem.kinematics;
        dynamics::update_positions(m, &mut d, &k.q[r]);
        dynamics::update_velocities(m, &mut d, &k.u[r]);
        // generalized force: actuators plus measured loads
        let mut ext = vec![0.0; m.n_coordinates()];
        gaitdecomp::analysis::generalized_forces::external_load_force(&d, &out.loads[i], &mut ext);
        let tau: Vec<f64> = out.actuator_generalized_force[i]
            .iter()
            .zip(&ext)
            .map(|(a, b)| a + b)
            .collect();
        let mut udot = vec![0.0; m.n_coordinates()];
        dynamics::forward_dynamics(m, &mut d, &k.q[r], &k.u[r], &tau, &mut udot).unwrap();
        let total = out.frames[i].acc.column(0);
        let scale = udot.iter().fold(1.0f64, |s, x| s.max(x.abs()));
        for k in 0..udot.len() {
            assert!(
                (total[k] - udot[k]).abs() <= 1e-9 * scale,
                "coordinate {k}: {} vs {}",
                total[k],
                udot[k]
            );
        }
        let parts: f64 = (1..out.contributors.len())
            .map(|c| out.frames[i].acc[(9, c)])
            .sum();
        assert!((parts - total[9]).abs() <= 1e-9 * scale);
    }
}
