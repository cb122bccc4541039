//! Static optimization's passive fiber force option (`--passive-fiber-force`, beyond OpenSim,
//! issue #15):
//!
//! * the three classes' passive force-length multipliers and elastic passive fiber forces along
//!   the tendon with a rigid tendon against an OpenSim 4.6 oracle of our own,
//!   `tests/data/so_passive_oracle.json` (made by `tools/oracle/so_passive.py` on the synthetic
//!   slider model `tests/data/so_capacity_models/sliders_passive.osim`: Thelen2003Muscle,
//!   Millard2012EquilibriumMuscle and DeGrooteFregly2016Muscle with default and custom passive
//!   curves, DeGroote's ignore_passive_fiber_force);
//! * on that slider model (each muscle alone on its slider, moment arm −1, mass 1 kg), the
//!   option's solution equals the plain one at accelerations shifted by exactly the passive
//!   forces (F_PE moved to the right-hand side), and each force is a·Fmax + F_PE;
//! * on the built-in swing fixture (42 Thelen2003Muscles and reserves), through the command as a
//!   user runs it: the equations of motion hold to 1e-9 of their scale with the passive forces
//!   included, `force` = activation·max_force + passive_force, the settings say the option was on,
//!   and τ_required and the capacities are those of the run without it;
//! * `analyze --forces static-optimization --passive-fiber-force` on the fixture: the estimated
//!   forces include the passive forces, close the equations of motion, the reconstruction holds;
//!   the flag without estimated forces is refused;
//! * a muscle whose passive curve OpenSim refuses is a precise error with the option on only.
//!
//! Tolerances: multipliers 1e-12 absolute, forces 1e-10 relative to max(1 N, F_iso).

use std::path::PathBuf;
use std::process::Command;

use gaitdecomp::analysis::groups::Side;
use gaitdecomp::analysis::static_optimization::{
    thelen_passive_force, thelen_passive_multiplier, DeGrooteMuscle, MillardMuscle, StaticOptimizer,
};
use gaitdecomp::analysis::ContactModel;
use gaitdecomp::commands::analyze::{run as analyze, AnalyzeArgs, Interval};
use gaitdecomp::commands::iaa::IaaArgs;
use gaitdecomp::commands::static_optimization::{run, StaticOptimizationArgs};
use gaitdecomp::model::{Force, Model};
use gaitdecomp::pipeline::{IaaOptions, PositionsOptions};
use serde_json::Value;

fn data(file: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data")).join(file)
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

fn nums(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(f).collect()
}

/// The slider model with its text changed, read from a scratch file.
fn changed_sliders(text: &str, tag: &str) -> Model {
    let path = std::env::temp_dir().join(format!(
        "gaitdecomp_so_passive_{tag}_{}.osim",
        std::process::id()
    ));
    std::fs::write(&path, text).unwrap();
    let model = Model::from_osim_file(&path).unwrap();
    let _ = std::fs::remove_file(&path);
    model
}

fn sliders() -> Model {
    Model::from_osim_file(&data("so_capacity_models/sliders_passive.osim")).unwrap()
}

#[test]
fn passive_fiber_forces_match_opensim() {
    let o: Value =
        serde_json::from_str(&std::fs::read_to_string(data("so_passive_oracle.json")).unwrap())
            .unwrap();
    let model = sliders();
    let (mut worst_force, mut worst_curve, mut n) = (0.0f64, 0.0f64, 0usize);
    let mut at = String::new();
    let mut classes = Vec::new();
    for m in o["muscles"].as_array().unwrap() {
        let name = m["name"].as_str().unwrap();
        let e = &model.forces[model.force_index(name).unwrap()];
        let Force::Muscle { parameters: p, .. } = &e.force else {
            panic!("{name} is not a muscle")
        };
        classes.push(e.class.clone());
        let millard = p.millard.as_ref().map(|c| {
            MillardMuscle::new(p, c, e.control_range[0])
                .unwrap()
                .with_passive_curve(c)
                .unwrap()
        });
        let degroote = p
            .degroote
            .as_ref()
            .map(|c| DeGrooteMuscle::new(p, c).unwrap());
        let passive = |l: f64| {
            if let Some(t) = &p.thelen {
                thelen_passive_force(p, t, l)
            } else if let Some(mm) = &millard {
                mm.passive_force(l).unwrap().unwrap()
            } else {
                degroote.as_ref().unwrap().passive_force(l)
            }
        };
        if let Some(curve) = m.get("curve") {
            for (x, y) in nums(&curve["x"]).into_iter().zip(nums(&curve["y"])) {
                let ours = match (&millard, &degroote) {
                    (Some(mm), _) => mm.passive_force_length(x).unwrap().unwrap(),
                    (_, Some(dm)) => dm.passive_force_length(x),
                    _ => unreachable!(),
                };
                let err = (ours - y).abs();
                if err > worst_curve {
                    worst_curve = err;
                }
                assert!(err <= 1e-12, "{name}: f_PE({x}) = {ours} vs OpenSim {y}");
            }
        }
        for s in m["states"].as_array().unwrap() {
            let l = f(&s["mtu_length"]);
            let ours = passive(l);
            let scale = p.max_isometric_force.max(1.0);
            let expected = f(&s["passive_force_along_tendon"]);
            let err = (ours.force_along_tendon - expected).abs() / scale;
            if err > worst_force {
                worst_force = err;
                at = format!(
                    "{name} at l_MT {l} m: {} vs {expected}",
                    ours.force_along_tendon
                );
            }
            assert!(
                (ours.fiber_length - f(&s["fiber_length"])).abs() <= 1e-14,
                "{name} at l_MT {l}: fiber length {} vs {}",
                ours.fiber_length,
                f(&s["fiber_length"])
            );
            assert!(
                (ours.cos_pennation_angle - f(&s["cos_pennation_angle"])).abs() <= 1e-13,
                "{name} at l_MT {l}: cos α"
            );
            assert!(
                (ours.multiplier - f(&s["passive_force_multiplier"])).abs() <= 1e-12,
                "{name} at l_MT {l}: multiplier {} vs {}",
                ours.multiplier,
                f(&s["passive_force_multiplier"])
            );
            if let Some(t) = &p.thelen {
                let x = f(&s["normalized_fiber_length"]);
                assert!(
                    (thelen_passive_multiplier(t, x) - f(&s["passive_force_multiplier"])).abs()
                        <= 1e-12
                );
            }
            n += 1;
        }
    }
    for class in [
        "Thelen2003Muscle",
        "Millard2012EquilibriumMuscle",
        "DeGrooteFregly2016Muscle",
    ] {
        assert!(
            classes.iter().any(|c| c == class),
            "no {class} in the oracle"
        );
    }
    println!(
        "passive fiber force vs OpenSim 4.6: {n} muscle-states, worst force {worst_force:.1e} of F_iso ({at}), worst curve {worst_curve:.1e}"
    );
    assert!(worst_force <= 1e-10, "{at}");
}

/// Each slider's muscle alone on its coordinate (path length = q, moment arm −1, mass 1 kg,
/// gravity across the slider): with the option, the known passive force moves to the
/// right-hand side, so the solution is the plain one at u̇ + F_PE.
#[test]
fn passive_forces_move_to_the_right_hand_side() {
    let model = sliders();
    let n = model.n_coordinates();
    let mut plain = StaticOptimizer::new(&model).unwrap();
    let mut with = StaticOptimizer::new(&model)
        .unwrap()
        .with_passive_fiber_force(true)
        .unwrap();
    assert!(with.passive_fiber_force() && !plain.passive_fiber_force());
    let mut q = vec![0.0; n];
    let u = vec![0.0; n];
    let mut udot = vec![0.0; n];
    let mut fmax = vec![0.0; n];
    for (j, &a) in plain.actuators().to_vec().iter().enumerate() {
        let e = &model.forces[a];
        let Force::Muscle { parameters: p, .. } = &e.force else {
            panic!()
        };
        let k = model
            .coordinate_index(&format!("length_{}", e.name))
            .unwrap();
        assert_eq!(k, j, "one slider per muscle, in order");
        // A stretched fiber (l̃ ≈ 1.25): passive force well above zero for most muscles.
        q[k] = p.tendon_slack_length + 1.25 * p.optimal_fiber_length;
        fmax[k] = p.max_isometric_force;
    }
    // The plain capacities, to choose accelerations the muscles meet inside their bounds.
    let probe = plain.solve(&q, &u, &udot, &[], 0.0).unwrap();
    let passive_probe = with.solve(&q, &u, &udot, &[], 0.0).unwrap();
    for (k, v) in udot.iter_mut().enumerate() {
        // −(a·Fmax + F_PE) = 1 kg · u̇ at a = 0.4
        *v = -(0.4 * probe.max_force[k] + passive_probe.passive_force[k]);
    }
    let on = with.solve(&q, &u, &udot, &[], 0.0).unwrap();
    let shifted: Vec<f64> = udot
        .iter()
        .zip(&on.passive_force)
        .map(|(v, fp)| v + fp)
        .collect();
    let off = plain.solve(&q, &u, &shifted, &[], 0.0).unwrap();
    let mut nonzero = 0;
    for k in 0..n {
        let fp = on.passive_force[k];
        if fp > 1.0 {
            nonzero += 1;
        }
        assert!(
            (on.activation[k] - 0.4).abs() <= 1e-12,
            "{k}: {}",
            on.activation[k]
        );
        assert!(
            (on.activation[k] - off.activation[k]).abs() <= 1e-12,
            "{k}: {} vs {}",
            on.activation[k],
            off.activation[k]
        );
        assert_eq!(on.max_force[k], off.max_force[k]);
        assert!((on.force[k] - (on.activation[k] * on.max_force[k] + fp)).abs() <= 1e-9);
        assert_eq!(off.passive_force[k], 0.0);
        let m = &on.muscles[k];
        assert_eq!(m.passive.unwrap().force_along_tendon, fp);
        assert!(off.muscles[k].passive.is_none());
        // τ_required is the same; the residual includes the passive force.
        assert_eq!(on.tau_required[k], udot[k]);
        assert!(on.eom_residual[k].abs() <= 1e-9 * fmax[k]);
        assert!((on.muscle_generalized_force[k] + on.force[k]).abs() <= 1e-9 * fmax[k]);
    }
    assert!(
        on.eom_residual_relative() <= 1e-12,
        "{}",
        on.eom_residual_relative()
    );
    assert!(on.solution.optimal && off.solution.optimal);
    assert!(nonzero >= 6, "only {nonzero} muscles had a passive force");
}

fn fixture_args(passive: bool) -> StaticOptimizationArgs {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let d = root.join("fixtures/trials/default_swing");
    StaticOptimizationArgs {
        model: root.join("fixtures/models/gaitdecomp_default_23dof.osim"),
        actuators: Some(d.join("swing_reserve_actuators.xml")),
        kinematics: d.join("swing_Kinematics_q.sto"),
        speeds: Some(d.join("swing_Kinematics_u.sto")),
        accelerations: Some(d.join("swing_Kinematics_dudt.sto")),
        external_loads: d.join("swing_grf.xml"),
        from: Some(0.0),
        to: Some(0.05),
        passive_fiber_force: passive,
        ..StaticOptimizationArgs::default()
    }
}

#[test]
fn built_in_fixture_with_passive_fiber_forces_meets_the_equations_of_motion() {
    let on = run(&fixture_args(true)).unwrap().0.document_value();
    let off = run(&fixture_args(false)).unwrap().0.document_value();
    assert_eq!(on["settings"]["passive_fiber_force"], true);
    assert_eq!(off["settings"]["passive_fiber_force"], false);
    let frames_on = on["frames"].as_array().unwrap();
    let frames_off = off["frames"].as_array().unwrap();
    assert!(!frames_on.is_empty());
    assert_eq!(frames_on.len(), frames_off.len());
    let (mut worst, mut passive_max, mut differs) = (0.0f64, 0.0f64, 0usize);
    for (a, b) in frames_on.iter().zip(frames_off) {
        assert_eq!(a["convergence"]["optimal"], true);
        let rel = f(&a["convergence"]["eom_residual_relative"]);
        worst = worst.max(rel);
        assert!(rel <= 1e-9, "t = {}: {rel}", a["time_s"]);
        assert_eq!(a["tau_required"], b["tau_required"]);
        assert_eq!(a["max_force"], b["max_force"]);
        let (x, fmax, force, fp) = (
            nums(&a["activation"]),
            nums(&a["max_force"]),
            nums(&a["force"]),
            nums(&a["passive_force"]),
        );
        for j in 0..x.len() {
            assert!((force[j] - (x[j] * fmax[j] + fp[j])).abs() <= 1e-9 * fmax[j].max(1.0));
            passive_max = passive_max.max(fp[j].abs());
        }
        assert!(nums(&b["passive_force"]).iter().all(|&v| v == 0.0));
        if a["activation"] != b["activation"] {
            differs += 1;
        }
        let per_muscle = nums(&a["muscles"]["passive_fiber_force_along_tendon_N"]);
        assert_eq!(
            per_muscle.iter().sum::<f64>(),
            fp.iter().sum::<f64>(),
            "per-muscle passive forces"
        );
    }
    println!(
        "built-in fixture with passive fiber forces: {} frames, EoM worst {worst:.1e} of scale, largest passive force {passive_max:.1} N, {differs} frames with other activations than without",
        frames_on.len()
    );
    assert!(passive_max > 1.0, "no passive fiber force on the fixture");
    assert!(differs > 0);

    // The flag through the command line.
    let a = fixture_args(true);
    let path = |p: &PathBuf| p.to_str().unwrap().to_string();
    let out = Command::new(env!("CARGO_BIN_EXE_gaitdecomp"))
        .args(["static-optimization", "--model", &path(&a.model)])
        .args(["--actuators", &path(a.actuators.as_ref().unwrap())])
        .args(["--kinematics", &path(&a.kinematics)])
        .args(["--speeds", &path(a.speeds.as_ref().unwrap())])
        .args(["--accelerations", &path(a.accelerations.as_ref().unwrap())])
        .args(["--external-loads", &path(&a.external_loads)])
        .args(["--from", "0", "--to", "0.05", "--passive-fiber-force"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let cli: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(cli["settings"]["passive_fiber_force"], true);
    assert_eq!(cli["frames"], on["frames"]);
}

/// A Millard muscle whose FiberForceLengthCurve OpenSim refuses: fine without the option (the
/// curve plays no part), a located error with it.
#[test]
fn a_refused_passive_curve_is_an_error_with_the_option_only() {
    let text = std::fs::read_to_string(data("so_capacity_models/sliders_passive.osim")).unwrap();
    let bad = text.replacen(
        "<stiffness_at_one_norm_force>5.0</stiffness_at_one_norm_force>",
        "",
        1,
    );
    assert_ne!(bad, text);
    let model = changed_sliders(&bad, "millard");
    assert!(StaticOptimizer::new(&model).is_ok());
    let Err(e) = StaticOptimizer::new(&model)
        .unwrap()
        .with_passive_fiber_force(true)
    else {
        panic!("accepted")
    };
    let msg = format!("{e:?}");
    assert!(
        msg.contains("millard_custom") && msg.contains("all be set or all be empty"),
        "{msg}"
    );
    // Thelen's strain must be positive.
    let bad = text.replacen(
        "<FmaxMuscleStrain>0.5</FmaxMuscleStrain>",
        "<FmaxMuscleStrain>0</FmaxMuscleStrain>",
        1,
    );
    assert_ne!(bad, text);
    let model = changed_sliders(&bad, "thelen");
    let Err(e) = StaticOptimizer::new(&model)
        .unwrap()
        .with_passive_fiber_force(true)
    else {
        panic!("accepted")
    };
    let msg = format!("{e:?}");
    assert!(
        msg.contains("thelen_custom") && msg.contains("FmaxMuscleStrain"),
        "{msg}"
    );
}

fn fixture_analysis(estimate: bool, passive: bool) -> AnalyzeArgs {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let d = root.join("fixtures/trials/default_swing");
    AnalyzeArgs {
        iaa: IaaArgs {
            model: root.join("fixtures/models/gaitdecomp_default_23dof.osim"),
            actuators: Some(d.join("swing_reserve_actuators.xml")),
            kinematics: d.join("swing_Kinematics_q.sto"),
            speeds: Some(d.join("swing_Kinematics_u.sto")),
            accelerations: Some(d.join("swing_Kinematics_dudt.sto")),
            external_loads: d.join("swing_grf.xml"),
            forces: (!estimate).then(|| d.join("swing_Actuation_force.sto")),
            options: IaaOptions {
                contact: ContactModel::Weld,
                contact_bodies: vec!["calcn_l".into()],
                estimate_forces: estimate,
                passive_fiber_force: passive,
                ..IaaOptions::default()
            },
        },
        options: PositionsOptions {
            interval: Interval::Explicit {
                from: Some(0.0),
                to: Some(0.05),
            },
            side: Some(Side::Right),
            threads: 2,
            ..PositionsOptions::default()
        },
        ..AnalyzeArgs::default()
    }
}

/// `analyze --forces static-optimization --passive-fiber-force`: the estimated forces include
/// the passive fiber forces, close the equations of motion, and the reconstruction holds; the
/// flag without estimated forces is refused.
#[test]
fn analysis_with_estimated_forces_and_passive_fiber_forces() {
    let with = analyze(&fixture_analysis(true, true))
        .unwrap()
        .document_value();
    let without = analyze(&fixture_analysis(true, false))
        .unwrap()
        .document_value();
    let (a, b) = (&with["forces"], &without["forces"]);
    assert_eq!(a["estimated"], true);
    assert_eq!(a["passive_fiber_force"], true);
    assert_eq!(b["passive_fiber_force"], false);
    assert!(a["method"]
        .as_str()
        .unwrap()
        .contains("passive fiber forces"));
    assert_eq!(a["optimal_frames"], a["frames"]);
    assert!(f(&a["eom_residual_max_relative"]) < 1e-9);
    assert_ne!(a["force"], b["force"]);
    assert_eq!(with["reconstruction_check"]["valid"], true);

    let Err(e) = analyze(&fixture_analysis(false, true)) else {
        panic!("--passive-fiber-force without estimated forces was accepted")
    };
    let msg = format!("{e:?}");
    assert!(
        msg.contains("passive-fiber-force-without-static-optimization"),
        "{msg}"
    );
}
