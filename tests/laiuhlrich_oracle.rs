//! LaiUhlrich2022 (the model OpenCap hands to gait labs: 80 muscles, 46 PathWraps over 44
//! WrapCylinders, two patella CoordinateCouplerConstraints, the walker knee) against an OpenSim
//! 4.6 oracle of our own: `gaitdecomp evaluate` at the six frames of
//! `tests/data/laiuhlrich2022/oracle.json` (made by `tools/oracle/compare_primitives.py` from the
//! synthetic gait-like kinematics of `tools/oracle/laiuhlrich_frames.py`; see the README there),
//! every quantity at every frame, at the tolerances of the shared references' README: body
//! poses 1e-9 m, mass matrix 1e-9·max|M|, generalized forces 1e-8 relative, muscle length 1e-9 m,
//! lengthening speed 1e-9 m/s, moment arms and generalized forces per unit tension 1e-8 m; wrap
//! activity identical per PathWrap, tangent points and arc lengths of active wraps 1e-9 m.
//! Reads only files under tests/data (no OpenSim, no network). Worst deviations per quantity:
//! `cargo test --release --test laiuhlrich_oracle -- --nocapture`.

mod common;

use std::collections::BTreeMap;
use std::path::PathBuf;

use common::primitives::{dict_diff, max_abs_diff, multi_wrap_muscles, nums};
use gaitdecomp::commands::evaluate::{run, EvaluateArgs};
use serde_json::Value;

fn data(file: &str) -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/laiuhlrich2022"
    ))
    .join(file)
}

/// `dict_diff` divided by max(1, max |oracle value|): the generalized forces' relative scale.
fn rel_dict_diff(ours: &Value, oracle: &Value) -> f64 {
    let scale = oracle
        .as_object()
        .unwrap()
        .values()
        .map(|v| v.as_f64().unwrap().abs())
        .fold(1.0, f64::max);
    dict_diff(ours, oracle) / scale
}

fn tolerance(quantity: &str) -> f64 {
    match quantity {
        // the state as read from the files (the same text on both sides)
        "q (rel)" | "u (rel)" | "udot (rel)" => 1e-11,
        "mass matrix (rel max|M|)" => 1e-9,
        "knee derivative (m/rad, oracle fd)" => 1e-7,
        q if q.contains("(rel)") => 1e-8,
        q if q.starts_with("moment arm") || q.starts_with("generalized force per unit") => 1e-8,
        _ => 1e-9,
    }
}

#[test]
fn laiuhlrich2022_matches_opensim_oracle() {
    let oracle: Value =
        serde_json::from_str(&std::fs::read_to_string(data("oracle.json")).unwrap()).unwrap();
    let oracle_frames = oracle["frames"].as_array().unwrap();
    let args = EvaluateArgs {
        model: data("LaiUhlrich2022.osim"),
        kinematics: data("synthetic_Kinematics_q.sto"),
        speeds: Some(data("synthetic_Kinematics_u.sto")),
        accelerations: Some(data("synthetic_Kinematics_dudt.sto")),
        actuators: None,
        times: oracle_frames
            .iter()
            .map(|f| f["time_s"].as_f64().unwrap())
            .collect(),
        angles: None,
    };
    let (ours, _) = run(&args).unwrap();
    let ours = serde_json::to_value(&ours).unwrap();
    assert_eq!(ours["angle_unit_of_files"]["unit"], "degrees");

    // Model header.
    let (oc, rc) = (
        ours["coordinates"].as_array().unwrap(),
        oracle["coordinates"].as_array().unwrap(),
    );
    assert_eq!(oc.len(), rc.len());
    for (c, r) in oc.iter().zip(rc) {
        for key in [
            "name",
            "joint",
            "type",
            "opensim_motion_type",
            "locked",
            "clamped",
            "simbody_q_index",
            "simbody_u_index",
        ] {
            assert_eq!(c[key], r[key], "coordinate {} {key}", r["name"]);
        }
        assert!(max_abs_diff(&c["range"], &r["range"]) < 1e-9);
        assert!(max_abs_diff(&c["default_value"], &r["default_value"]) < 1e-12);
    }
    assert_eq!(
        ours["simbody_mobility_order"],
        oracle["simbody_mobility_order"]
    );
    let ob: BTreeMap<&str, &Value> = ours["bodies"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| (b["name"].as_str().unwrap(), b))
        .collect();
    for rb in oracle["bodies"].as_array().unwrap() {
        let b = ob[rb["name"].as_str().unwrap()];
        assert!((b["mass_kg"].as_f64().unwrap() - rb["mass_kg"].as_f64().unwrap()).abs() < 1e-12);
        assert!(max_abs_diff(&b["mass_center_in_body_m"], &rb["mass_center_in_body_m"]) < 1e-12);
        for k in ["xx", "yy", "zz", "xy", "xz", "yz"] {
            let (x, y) = (
                &b["inertia_about_com_in_body_kg_m2"][k],
                &rb["inertia_about_com_in_body_kg_m2"][k],
            );
            assert!(max_abs_diff(x, y) < 1e-12, "{} inertia {k}", rb["name"]);
        }
    }
    let oj: BTreeMap<&str, &Value> = ours["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|j| (j["name"].as_str().unwrap(), j))
        .collect();
    for rj in oracle["joints"].as_array().unwrap() {
        let j = oj[rj["name"].as_str().unwrap()];
        for k in ["type", "parent_body", "child_body", "coordinates"] {
            assert_eq!(j[k], rj[k], "joint {} {k}", rj["name"]);
        }
    }
    let names = |v: &Value| -> Vec<Value> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|m| m["name"].clone())
            .collect()
    };
    assert_eq!(names(&ours["muscles"]), names(&oracle["muscles"]));
    assert!(max_abs_diff(&ours["total_mass_kg"], &oracle["total_mass_kg"]) < 1e-9);
    assert!(max_abs_diff(&ours["gravity_m_per_s2"], &oracle["gravity_m_per_s2"]) < 1e-12);

    // Frames.
    let our_frames = ours["frames"].as_array().unwrap();
    assert_eq!(our_frames.len(), oracle_frames.len());
    let mut worst = BTreeMap::<&str, (f64, String)>::new();
    let mut note = |k: &'static str, v: f64, at: String| {
        let e = worst.entry(k).or_insert((0.0, String::new()));
        if v > e.0 || e.1.is_empty() {
            *e = (v, at);
        }
    };
    let (mut n_multi, mut n_muscle_frames, mut n_active_wraps, mut n_inactive_wraps) = (0, 0, 0, 0);
    let mut stale_length_sites = Vec::new();
    for (o, r) in our_frames.iter().zip(oracle_frames) {
        assert_eq!(o["kinematics_row"], r["kinematics_row"]);
        let t = r["time_s"].as_f64().unwrap();
        assert_eq!(o["time_s"].as_f64().unwrap(), t);
        for (key, label) in [("q", "q (rel)"), ("u", "u (rel)"), ("udot", "udot (rel)")] {
            note(label, rel_dict_diff(&o[key], &r[key]), format!("t={t}"));
        }
        for (body, rb) in r["bodies"].as_object().unwrap() {
            let ob = &o["bodies"][body];
            for (k, label) in [
                ("origin_in_ground_m", "body origin (m)"),
                ("R_ground_body", "body rotation"),
                ("com_in_ground_m", "body com (m)"),
            ] {
                note(label, max_abs_diff(&ob[k], &rb[k]), format!("t={t} {body}"));
            }
        }
        note(
            "com position (m)",
            max_abs_diff(&o["com"]["position_m"], &r["com"]["position_m"]),
            format!("t={t}"),
        );
        note(
            "com velocity (m/s)",
            max_abs_diff(&o["com"]["velocity_m_per_s"], &r["com"]["velocity_m_per_s"]),
            format!("t={t}"),
        );
        let mmax = nums(&r["mass_matrix"])
            .iter()
            .fold(0.0f64, |a, b| a.max(b.abs()));
        note(
            "mass matrix (rel max|M|)",
            max_abs_diff(&o["mass_matrix"], &r["mass_matrix"]) / mmax,
            format!("t={t}"),
        );
        for (key, label) in [
            ("gravity_force", "gravity force (rel)"),
            ("velocity_force", "velocity force (rel)"),
            ("inverse_dynamics", "inverse dynamics (rel)"),
        ] {
            note(label, rel_dict_diff(&o[key], &r[key]), format!("t={t}"));
        }
        let rjoints = r["joints"].as_object().unwrap();
        assert_eq!(o["joints"].as_object().unwrap().len(), rjoints.len());
        for (j, rj) in rjoints {
            note(
                "joint child origin in parent (m)",
                max_abs_diff(
                    &o["joints"][j]["child_origin_in_parent_m"],
                    &rj["child_origin_in_parent_m"],
                ),
                format!("t={t} {j}"),
            );
            note(
                "joint rotation",
                max_abs_diff(&o["joints"][j]["R_parent_child"], &rj["R_parent_child"]),
                format!("t={t} {j}"),
            );
        }
        // Knees: tibia and patella relative to the femur; the oracle's derivative is a central
        // difference (step 1e-6 rad along the coupler), ours analytic.
        let rknee = r["knee"].as_object().unwrap();
        assert_eq!(rknee.len(), 2);
        for (k, rk) in rknee {
            assert_eq!(rk.as_object().unwrap().len(), 6, "{k}: tibia and patella");
            for (field, rv) in rk.as_object().unwrap() {
                let label = if field.starts_with("d_") {
                    "knee derivative (m/rad, oracle fd)"
                } else {
                    "knee origin/rotation"
                };
                note(
                    label,
                    max_abs_diff(&o["knee"][k][field], rv),
                    format!("t={t} {k} {field}"),
                );
            }
        }
        // Wraps: activity of every PathWrap identical, tangent points (wrap body frame) and arc
        // lengths of the active ones, also on paths with two active wraps (OpenSim's last pass).
        for (m, rw) in r["wraps"].as_object().unwrap() {
            let ow = o["muscles"][m]["path_wraps"].as_array().unwrap();
            let rw = rw["path_wraps"].as_array().unwrap();
            assert_eq!(ow.len(), rw.len(), "{m}");
            for (a, b) in ow.iter().zip(rw) {
                for k in ["path_wrap", "wrap_object", "wrap_body"] {
                    assert_eq!(a[k], b[k], "{m} {k}");
                }
                assert_eq!(
                    a["active"], b["active"],
                    "{m} {} at t={t}: wrap activity",
                    b["wrap_object"]
                );
                if !b["active"].as_bool().unwrap() {
                    n_inactive_wraps += 1;
                    continue;
                }
                n_active_wraps += 1;
                for k in [
                    "tangent_point_1_in_wrap_body_m",
                    "tangent_point_2_in_wrap_body_m",
                ] {
                    note(
                        "wrap tangent point (m)",
                        max_abs_diff(&a[k], &b[k]),
                        format!("t={t} {m} {}", b["wrap_object"].as_str().unwrap()),
                    );
                }
                note(
                    "wrap arc length (m)",
                    max_abs_diff(&a["arc_length_m"], &b["arc_length_m"]),
                    format!("t={t} {m} {}", b["wrap_object"].as_str().unwrap()),
                );
            }
        }
        // Muscles. Those with two active wraps: not compared by length, speed or moment arms
        // (see `multi_wrap_muscles`); counted, and their OpenSim length checked apart below.
        let multi = multi_wrap_muscles(r);
        let rm_all = r["muscles"].as_object().unwrap();
        assert_eq!(o["muscles"].as_object().unwrap().len(), rm_all.len());
        for (m, rm) in rm_all {
            if multi.contains(m) {
                n_multi += 1;
                stale_length_sites.push((t, m.clone(), rm["length_m"].as_f64().unwrap()));
                continue;
            }
            n_muscle_frames += 1;
            let om = &o["muscles"][m];
            note(
                "muscle length (m)",
                max_abs_diff(&om["length_m"], &rm["length_m"]),
                format!("t={t} {m}"),
            );
            note(
                "lengthening speed (m/s)",
                max_abs_diff(
                    &om["lengthening_speed_m_per_s"],
                    &rm["lengthening_speed_m_per_s"],
                ),
                format!("t={t} {m}"),
            );
            note(
                "moment arm (m)",
                dict_diff(&om["moment_arm_m"], &rm["moment_arm_m"]),
                format!("t={t} {m}"),
            );
            note(
                "generalized force per unit tension (m)",
                dict_diff(
                    &om["generalized_force_per_unit_tension"],
                    &rm["generalized_force_per_unit_tension"],
                ),
                format!("t={t} {m}"),
            );
        }
    }

    // The muscle-frames left out: OpenSim's length there is the stale sum gaitdecomp keeps as
    // `opensim_length` (nothing computes with it); our own path length differs from it.
    let stale = stale_lengths(&stale_length_sites, oracle_frames);
    println!(
        "LaiUhlrich2022 vs the OpenSim 4.6 oracle, {} frames: {n_muscle_frames} muscle-frames \
         compared, {n_multi} with two active wraps left out of length/speed/moment arms; \
         {n_active_wraps} active and {n_inactive_wraps} inactive PathWraps compared",
        oracle_frames.len()
    );
    println!(
        "  {:38} {:>10} {:>10}  where",
        "quantity", "worst", "tolerance"
    );
    for (k, (v, at)) in &worst {
        println!("  {k:38} {v:10.3e} {:10.0e}  {at}", tolerance(k));
    }
    println!(
        "  two-wrap muscle-frames: OpenSim length vs our opensim_length (stale sum) {:.3e} m; \
         vs our path length up to {:.3e} m",
        stale.0, stale.1
    );
    assert!(n_multi > 0 && n_active_wraps > 0 && n_inactive_wraps > 0);
    for (k, (v, at)) in &worst {
        assert!(*v <= tolerance(k), "{k} deviates by {v:e} at {at}");
    }
    assert!(stale.0 < 1e-9, "stale length {:e}", stale.0);
}

/// (max |OpenSim length − our `opensim_length`|, max |OpenSim length − our path length|) over
/// the two-wrap muscle-frames.
fn stale_lengths(sites: &[(f64, String, f64)], frames: &[Value]) -> (f64, f64) {
    use gaitdecomp::dynamics::{update_positions, Data};
    use gaitdecomp::geometry::{path_geometry, PathScratch};
    use gaitdecomp::model::Model;
    let model = Model::from_osim_file(&data("LaiUhlrich2022.osim")).unwrap();
    let mut d = Data::new(&model);
    let mut scratch = PathScratch::new();
    let (mut stale, mut path) = (0.0f64, 0.0f64);
    for (t, m, opensim) in sites {
        let frame = frames
            .iter()
            .find(|f| f["time_s"].as_f64() == Some(*t))
            .unwrap();
        let q: Vec<f64> = model
            .coordinates
            .iter()
            .map(|c| frame["q"][&c.name].as_f64().unwrap())
            .collect();
        let p = model.forces[model.force_index(m).unwrap()]
            .force
            .path()
            .unwrap();
        update_positions(&model, &mut d, &q);
        let geo = path_geometry(&model, &d, p, &q, None, &mut scratch, None);
        stale = stale.max((geo.opensim_length - opensim).abs());
        path = path.max((geo.length - opensim).abs());
    }
    (stale, path)
}
