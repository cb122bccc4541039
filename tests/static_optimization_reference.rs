//! Static optimization against OpenSim 4.6's (../shared/reference/gait2354_walk1/
//! static_optimization.json) on the whole gait2354 CMC trial, every frame, at the tolerances
//! the reference's README sets for a re-implementation that solves the same program exactly:
//! u̇ (SO's own spline of the speeds) 1e-8 relative; max_force 1e-7 relative; activations
//! 1e-6 of the exact optimum `qp_exact` and 1e-3 of OpenSim's (IPOPT's last iterate); the
//! objective 1e-5 of OpenSim's; the equations of motion to 1e-9 of their scale; the same active
//! set. The forces computed by the CLI's path are the ones this test reads.

mod common;

use gaitdecomp::analysis::static_optimization::Bound;
use gaitdecomp::commands::static_optimization::{read, solve, StaticOptimizationArgs};
use serde_json::Value;

fn nums(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn gait2354_matches_opensim_static_optimization() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let t = shared.join("opensim/trials/gait2354_walk1");
    let reference: Value = serde_json::from_str(
        &std::fs::read_to_string(shared.join("reference/gait2354_walk1/static_optimization.json"))
            .unwrap(),
    )
    .unwrap();
    let args = StaticOptimizationArgs {
        model: shared.join("opensim/models/gait2354_subject01.osim"),
        actuators: Some(t.join("gait2354_CMC_Actuators.xml")),
        kinematics: t.join("subject01_walk1_Kinematics_q.sto"),
        speeds: Some(t.join("subject01_walk1_Kinematics_u.sto")),
        external_loads: t.join("subject01_walk1_grf.xml"),
        ..StaticOptimizationArgs::default()
    };
    let run = solve(read(&args).unwrap(), None, None, &[]).unwrap();
    let model = &run.inputs.model;
    let names: Vec<&str> = run
        .actuators
        .iter()
        .map(|&i| model.forces[i].name.as_str())
        .collect();
    let ref_names: Vec<&str> = reference["actuators"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ref_names, "the actuators, in OpenSim's order");
    let ref_frames = reference["frames"].as_array().unwrap();
    assert_eq!(run.frames.len(), ref_frames.len());
    let coords: Vec<&str> = model.coordinates.iter().map(|c| c.name.as_str()).collect();
    let udot = run.inputs.kinematics.udot.as_ref().unwrap();
    let (mut w_udot, mut w_fmax, mut w_exact, mut w_opensim, mut w_obj, mut w_eom) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (sf, r) in run.frames.iter().zip(ref_frames) {
        let f = &sf.frame;
        let time = run.inputs.kinematics.time[sf.row];
        assert!((time - r["time_s"].as_f64().unwrap()).abs() < 1e-9);
        assert!(f.solution.optimal, "t = {time}: {:?}", f.solution.note);
        for (k, c) in coords.iter().enumerate() {
            let expected = r["udot"][c].as_f64().unwrap();
            w_udot = w_udot.max((udot[sf.row][k] - expected).abs() / expected.abs().max(1.0));
        }
        for (ours, theirs) in f.max_force.iter().zip(nums(&r["max_force"])) {
            w_fmax = w_fmax.max((ours - theirs).abs() / theirs.abs().max(1.0));
        }
        for (ours, exact) in f.activation.iter().zip(nums(&r["qp_exact"]["activation"])) {
            w_exact = w_exact.max((ours - exact).abs());
        }
        for (ours, opensim) in f.activation.iter().zip(nums(&r["activation"])) {
            w_opensim = w_opensim.max((ours - opensim).abs());
        }
        let objective = r["objective"].as_f64().unwrap();
        w_obj = w_obj.max((f.objective - objective).abs() / objective);
        let scale = f.tau_required.iter().map(|v| v.abs()).fold(1.0, f64::max);
        let eom = f.eom_residual.iter().map(|v| v.abs()).fold(0.0, f64::max);
        w_eom = w_eom.max(eom / scale);
        for (side, which) in [("lower", Bound::Lower), ("upper", Bound::Upper)] {
            let ours: Vec<&str> = names
                .iter()
                .zip(&f.solution.bound)
                .filter(|(_, b)| **b == which)
                .map(|(n, _)| *n)
                .collect();
            let mut theirs: Vec<&str> = r["at_bound"][side]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_str().unwrap())
                .collect();
            theirs.sort();
            let mut ours = ours;
            ours.sort();
            assert_eq!(ours, theirs, "t = {time}: actuators at the {side} bound");
        }
    }
    println!(
        "gait2354_walk1 static optimization, {} frames: u̇ {w_udot:.1e} rel, max_force {w_fmax:.1e} rel, \
         activations {w_exact:.1e} from the exact optimum and {w_opensim:.1e} from OpenSim's, objective \
         {w_obj:.1e} rel, equations of motion {w_eom:.1e} of their scale; active sets identical",
        run.frames.len()
    );
    assert!(w_udot < 1e-8, "u̇ {w_udot:e}");
    assert!(w_fmax < 1e-7, "max_force {w_fmax:e}");
    assert!(w_exact < 1e-6, "activations vs qp_exact {w_exact:e}");
    assert!(w_opensim < 1e-3, "activations vs OpenSim {w_opensim:e}");
    assert!(w_obj < 1e-5, "objective {w_obj:e}");
    assert!(w_eom < 1e-9, "equations of motion {w_eom:e}");
}
