//! `evaluate` on the real trials against OpenSim 4.6's numbers (../shared/reference), at the
//! tolerances of ../shared/reference/README.md, reading the trials' own .sto files.

mod common;

use std::path::Path;

use common::primitives::{dict_diff, max_abs_diff, multi_wrap_muscles, nums};
use gaitdecomp::commands::evaluate::{run, EvaluateArgs};
use serde_json::Value;

fn check_trial(shared: &Path, trial: &str, model: &str, prefix: &str) {
    let reference: Value = serde_json::from_str(
        &std::fs::read_to_string(shared.join("reference").join(trial).join("primitives.json"))
            .unwrap(),
    )
    .unwrap();
    let ref_frames = reference["frames"].as_array().unwrap();
    let dir = shared.join("opensim/trials").join(trial);
    let args = EvaluateArgs {
        model: shared.join("opensim/models").join(model),
        kinematics: dir.join(format!("{prefix}_Kinematics_q.sto")),
        speeds: Some(dir.join(format!("{prefix}_Kinematics_u.sto"))),
        accelerations: Some(dir.join(format!("{prefix}_Kinematics_dudt.sto"))),
        actuators: None,
        times: ref_frames
            .iter()
            .map(|f| f["time_s"].as_f64().unwrap())
            .collect(),
        angles: None,
    };
    let (ours, _) = run(&args).unwrap();
    let ours = serde_json::to_value(&ours).unwrap();
    assert_eq!(
        ours["coordinates"].as_array().unwrap().len(),
        reference["coordinates"].as_array().unwrap().len()
    );
    for (c, r) in ours["coordinates"]
        .as_array()
        .unwrap()
        .iter()
        .zip(reference["coordinates"].as_array().unwrap())
    {
        for key in [
            "name",
            "joint",
            "type",
            "opensim_motion_type",
            "locked",
            "clamped",
            "simbody_q_index",
        ] {
            assert_eq!(c[key], r[key], "coordinate {} {key}", r["name"]);
        }
        assert!(max_abs_diff(&c["range"], &r["range"]) < 1e-9);
    }
    assert_eq!(
        ours["simbody_mobility_order"],
        reference["simbody_mobility_order"]
    );
    assert!(
        (ours["total_mass_kg"].as_f64().unwrap() - reference["total_mass_kg"].as_f64().unwrap())
            .abs()
            < 1e-9
    );
    let mut worst = std::collections::BTreeMap::<&str, f64>::new();
    let mut note = |k: &'static str, v: f64| {
        let e = worst.entry(k).or_insert(0.0);
        *e = e.max(v);
    };
    for (o, r) in ours["frames"].as_array().unwrap().iter().zip(ref_frames) {
        assert_eq!(
            o["kinematics_row"], r["kinematics_row"],
            "frame at {}",
            r["time_s"]
        );
        let t = r["time_s"].as_f64().unwrap();
        assert!(dict_diff(&o["q"], &r["q"]) < 1e-10, "q at {t}");
        for (body, rb) in r["bodies"].as_object().unwrap() {
            let ob = &o["bodies"][body];
            note(
                "body origin (m)",
                max_abs_diff(&ob["origin_in_ground_m"], &rb["origin_in_ground_m"]),
            );
            note(
                "rotation",
                max_abs_diff(&ob["R_ground_body"], &rb["R_ground_body"]),
            );
            note(
                "body com (m)",
                max_abs_diff(&ob["com_in_ground_m"], &rb["com_in_ground_m"]),
            );
        }
        note(
            "com position (m)",
            max_abs_diff(&o["com"]["position_m"], &r["com"]["position_m"]),
        );
        note(
            "com velocity (m/s)",
            max_abs_diff(&o["com"]["velocity_m_per_s"], &r["com"]["velocity_m_per_s"]),
        );
        let mmax = nums(&r["mass_matrix"])
            .iter()
            .fold(0.0f64, |a, b| a.max(b.abs()));
        note(
            "mass matrix (rel max|M|)",
            max_abs_diff(&o["mass_matrix"], &r["mass_matrix"]) / mmax,
        );
        for (key, label) in [
            ("gravity_force", "gravity force (rel)"),
            ("velocity_force", "velocity force (rel)"),
            ("inverse_dynamics", "inverse dynamics (rel)"),
        ] {
            let scale = r[key]
                .as_object()
                .unwrap()
                .values()
                .map(|v| v.as_f64().unwrap().abs())
                .fold(1.0, f64::max);
            note(label, dict_diff(&o[key], &r[key]) / scale);
        }
        for (j, rj) in r["joints"].as_object().unwrap() {
            note(
                "joint origin (m)",
                max_abs_diff(
                    &o["joints"][j]["child_origin_in_parent_m"],
                    &rj["child_origin_in_parent_m"],
                ),
            );
            note(
                "rotation",
                max_abs_diff(&o["joints"][j]["R_parent_child"], &rj["R_parent_child"]),
            );
        }
        for (k, rk) in r["knee"].as_object().unwrap() {
            for (field, rv) in rk.as_object().unwrap() {
                let label = if field.starts_with("d_") {
                    "knee derivative (m/rad)"
                } else {
                    "knee origin/rotation"
                };
                note(label, max_abs_diff(&o["knee"][k][field], rv));
            }
        }
        // Wrap activity of every PathWrap; tangent points (body frame) and arc lengths of the
        // active ones, including paths with two active wraps (OpenSim's last pass).
        if let Some(wraps) = r["wraps"].as_object() {
            for (mname, rw) in wraps {
                let ow = o["muscles"][mname]["path_wraps"].as_array().unwrap();
                for (a, b) in ow.iter().zip(rw["path_wraps"].as_array().unwrap()) {
                    assert_eq!(a["path_wrap"], b["path_wrap"], "{mname}");
                    assert_eq!(
                        a["active"], b["active"],
                        "{mname} {} at {t}",
                        a["path_wrap"]
                    );
                    if b["active"].as_bool().unwrap() {
                        for k in [
                            "tangent_point_1_in_wrap_body_m",
                            "tangent_point_2_in_wrap_body_m",
                        ] {
                            note("wrap tangent point (m)", max_abs_diff(&a[k], &b[k]));
                        }
                        note(
                            "wrap arc length (m)",
                            max_abs_diff(&a["arc_length_m"], &b["arc_length_m"]),
                        );
                    }
                }
            }
        }
        let multi = multi_wrap_muscles(r);
        for (mname, rm) in r["muscles"].as_object().unwrap() {
            if multi.contains(mname) {
                continue;
            }
            let om = &o["muscles"][mname];
            note(
                "muscle length (m)",
                max_abs_diff(&om["length_m"], &rm["length_m"]),
            );
            note(
                "lengthening speed (m/s)",
                max_abs_diff(
                    &om["lengthening_speed_m_per_s"],
                    &rm["lengthening_speed_m_per_s"],
                ),
            );
            note(
                "moment arm (m)",
                dict_diff(&om["moment_arm_m"], &rm["moment_arm_m"]),
            );
            note(
                "moment arm (m)",
                dict_diff(
                    &om["generalized_force_per_unit_tension"],
                    &rm["generalized_force_per_unit_tension"],
                ),
            );
        }
    }
    let tolerance = |k: &str| match k {
        "mass matrix (rel max|M|)" => 1e-9,
        k if k.contains("(rel)") || k.starts_with("moment arm") => 1e-8,
        "knee derivative (m/rad)" => 1e-7,
        _ => 1e-9,
    };
    println!(
        "{trial}: worst deviation from OpenSim 4.6 over {} frames:",
        ref_frames.len()
    );
    for (k, v) in &worst {
        println!("  {k:32} {v:.3e} (tolerance {:.0e})", tolerance(k));
    }
    for (k, v) in &worst {
        assert!(*v <= tolerance(k), "{trial}: {k} deviates by {v:e}");
    }
}

#[test]
fn gait2354_walk1_matches_opensim() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    check_trial(
        &shared,
        "gait2354_walk1",
        "gait2354_subject01.osim",
        "subject01_walk1",
    );
}

#[test]
fn rajagopal2016_walk_matches_opensim() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    check_trial(
        &shared,
        "rajagopal2016_walk",
        "Rajagopal2016.osim",
        "rajagopal2016_walk",
    );
}

#[test]
fn gait10dof_walk_matches_opensim() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    check_trial(
        &shared,
        "gait10dof_walk",
        "gait10dof18musc_subject01.osim",
        "walk_subject",
    );
}

/// The gastrocnemii of rajagopal2016_walk, where two wraps are active at once. OpenSim's passes
/// over the two wraps keep its tangent points' first ground positions in a stale cache, so its
/// length, and the force directions of its moment arms, are not those of its own final path
/// (../shared/reference/README.md, "Path wrapping"). This test shows, at every reference frame
/// where both wraps are active:
/// * that mechanism: our `opensim_length` (the stale sum) equals OpenSim's reported length;
/// * OpenSim's inconsistency: −dl/dq of that length is far from OpenSim's moment arm;
/// * ours is consistent: our length is the length of OpenSim's own final path (its points, the
///   tangent points where its bodies put them, its arcs) to 1e-9 m, which OpenSim's reported
///   length is not (mm off), and −dl/dq of it differs from our moment arm only as much as on
///   OpenSim's one-wrap paths (its WrapCylinder is not length-stationary: up to 7.6e-4 m there).
#[test]
fn rajagopal2016_two_wrap_paths() {
    use gaitdecomp::dynamics::{update_positions, Data};
    use gaitdecomp::geometry::{path_geometry, CouplingVectors, PathScratch};
    use gaitdecomp::model::Model;
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let reference: Value = serde_json::from_str(
        &std::fs::read_to_string(shared.join("reference/rajagopal2016_walk/primitives.json"))
            .unwrap(),
    )
    .unwrap();
    let model = Model::from_osim_file(&shared.join("opensim/models/Rajagopal2016.osim")).unwrap();
    let n = model.n_coordinates();
    let mut data = Data::new(&model);
    let mut scratch = PathScratch::new();
    let mut g = vec![0.0; n];
    let mut r = vec![0.0; n];
    let length_at = |q: &[f64], path, data: &mut Data, scratch: &mut PathScratch| {
        update_positions(&model, data, q);
        path_geometry(&model, data, path, q, None, scratch, None)
    };
    let (mut worst_stale, mut worst_opensim_fd, mut worst_ours_fd) = (0.0f64, 0.0f64, 0.0f64);
    let (mut worst_ours_vs_own, mut least_opensim_vs_own, mut most_opensim_vs_own) =
        (0.0f64, f64::INFINITY, 0.0f64);
    let mut cases = 0;
    for frame in reference["frames"].as_array().unwrap() {
        let q: Vec<f64> = model
            .coordinates
            .iter()
            .map(|c| frame["q"][&c.name].as_f64().unwrap())
            .collect();
        for m in multi_wrap_muscles(frame) {
            let fi = model.force_index(&m).unwrap();
            let path = model.forces[fi].force.path().unwrap();
            update_positions(&model, &mut data, &q);
            let geo = path_geometry(&model, &data, path, &q, None, &mut scratch, Some(&mut g));
            let rm = &frame["muscles"][&m];
            worst_stale =
                worst_stale.max((geo.opensim_length - rm["length_m"].as_f64().unwrap()).abs());
            // The length of OpenSim's own final path: its current path's points, the tangent
            // points where its bodies put them (getLocation, last pass) and its arcs. Ours is
            // that length; OpenSim reports another.
            let rw = &frame["wraps"][&m];
            let mut final_path: Vec<(String, nalgebra::Vector3<f64>)> = Vec::new();
            for name in rw["current_path"].as_array().unwrap() {
                let name = name.as_str().unwrap();
                let position = if let Some((object, k)) = name.split_once('#') {
                    let w = rw["path_wraps"]
                        .as_array()
                        .unwrap()
                        .iter()
                        .find(|w| w["wrap_object"] == object)
                        .unwrap();
                    let p = &w[format!("tangent_point_{k}_in_ground_from_body_location_m")];
                    nalgebra::Vector3::from_iterator(
                        p.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()),
                    )
                } else {
                    let point = path.points.iter().find(|p| p.name == name).unwrap();
                    data.body_origin[point.body] + data.body_rotation[point.body] * point.location
                };
                final_path.push((name.to_string(), position));
            }
            let mut own = 0.0;
            for pair in final_path.windows(2) {
                let (a, b) = (&pair[0], &pair[1]);
                own += match (a.0.split_once('#'), b.0.split_once('#')) {
                    (Some((wa, "1")), Some((wb, "2"))) if wa == wb => rw["path_wraps"]
                        .as_array()
                        .unwrap()
                        .iter()
                        .find(|w| w["wrap_object"] == wa)
                        .unwrap()["arc_length_m"]
                        .as_f64()
                        .unwrap(),
                    _ => (b.1 - a.1).norm(),
                };
            }
            worst_ours_vs_own = worst_ours_vs_own.max((geo.length - own).abs());
            least_opensim_vs_own =
                least_opensim_vs_own.min((rm["length_m"].as_f64().unwrap() - own).abs());
            most_opensim_vs_own =
                most_opensim_vs_own.max((rm["length_m"].as_f64().unwrap() - own).abs());
            assert!(
                (geo.length - geo.opensim_length).abs() > 1e-5,
                "{m}: expected OpenSim's stale length to differ from the path's"
            );
            CouplingVectors::new(&model, &q).moment_arms(&g, &mut r);
            // −dl/dq along each crossed coordinate's coupling vector (the knee moves its
            // patella), central differences of 1e-5 as the reference's own check.
            let coupling = CouplingVectors::new(&model, &q);
            for (c, coord) in model.coordinates.iter().enumerate() {
                let Some(opensim_r) = rm["moment_arm_m"][&coord.name].as_f64() else {
                    continue;
                };
                if !["knee_angle", "ankle_angle"]
                    .iter()
                    .any(|p| coord.name.starts_with(p))
                {
                    continue;
                }
                let dir: Vec<(usize, f64)> = coupling.of(c).map_or(vec![(c, 1.0)], <[_]>::to_vec);
                let h = 1e-5;
                let shifted = |s: f64| {
                    let mut x = q.clone();
                    for &(k, w) in &dir {
                        x[k] += s * w;
                    }
                    x
                };
                let (plus, minus) = (shifted(h), shifted(-h));
                let gp = length_at(&plus, path, &mut data, &mut scratch);
                let active_plus: Vec<bool> = scratch.wraps().iter().map(|w| w.active).collect();
                let gm = length_at(&minus, path, &mut data, &mut scratch);
                let active_minus: Vec<bool> = scratch.wraps().iter().map(|w| w.active).collect();
                assert_eq!(
                    active_plus, active_minus,
                    "{m}: a wrap switches within the step"
                );
                let ours_fd = -(gp.length - gm.length) / (2.0 * h);
                let opensim_fd = -(gp.opensim_length - gm.opensim_length) / (2.0 * h);
                worst_ours_fd = worst_ours_fd.max((ours_fd - r[c]).abs());
                worst_opensim_fd = worst_opensim_fd.max((opensim_fd - opensim_r).abs());
                cases += 1;
            }
        }
    }
    println!(
        "two-wrap paths, {cases} muscle-coordinate-frames: OpenSim's length vs our stale sum {worst_stale:.2e} m; \
         |−dl/dq − moment arm|: OpenSim {worst_opensim_fd:.2e} m, ours {worst_ours_fd:.2e} m"
    );
    println!(
        "length of OpenSim's own final path: ours within {worst_ours_vs_own:.1e} m of it, OpenSim's reported length {least_opensim_vs_own:.1e}–{most_opensim_vs_own:.1e} m off it"
    );
    assert!(cases > 0);
    assert!(
        worst_ours_vs_own < 1e-9,
        "ours vs the final path: {worst_ours_vs_own:e}"
    );
    assert!(
        least_opensim_vs_own > 1e-5,
        "OpenSim's reported length is its own path's?"
    );
    assert!(worst_stale < 1e-9, "stale length {worst_stale:e}");
    assert!(worst_opensim_fd > 1e-3, "OpenSim's inconsistency not seen");
    assert!(worst_ours_fd < 1e-3, "ours: {worst_ours_fd:e}");
}
