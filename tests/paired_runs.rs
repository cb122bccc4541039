//! `analyze` runs the actuator and joint-moment analyses frame by frame together, the second
//! taking the first's frame state (kinematics, mass matrix, M⁻¹): each run must be what it is
//! alone, bit for bit. On the built-in model's swing fixture (weld contact) and, with
//! ../shared, the gait2354 swing (rolling contact, active set switching).
//!
//! The threads take the frames from one queue, in whatever order they get to them: a run must
//! not change by a bit with the thread count (the Rajagopal swing: wrapping, couplers, locks).

mod common;

use std::path::{Path, PathBuf};

use gaitdecomp::analysis::ContactModel;
use gaitdecomp::commands::iaa::{
    problem_for_rows, problem_sharing_loads, read_inputs, run_problem_parallel,
    run_problems_parallel, select_rows, IaaArgs, IaaRun,
};
use gaitdecomp::io::storage::Storage;
use gaitdecomp::pipeline::IaaOptions;

fn bits(run: &IaaRun) -> Vec<u64> {
    let mut out = Vec::new();
    for (i, f) in run.frames.iter().enumerate() {
        out.extend(f.acc.iter().map(|x| x.to_bits()));
        out.extend(f.reactions.iter().map(|x| x.to_bits()));
        out.extend(f.com_acc.iter().flat_map(|v| v.iter().map(|x| x.to_bits())));
        out.extend(run.inverse_dynamics[i].iter().map(|x| x.to_bits()));
        out.extend(
            run.actuator_generalized_force[i]
                .iter()
                .map(|x| x.to_bits()),
        );
    }
    out
}

fn check(args: &IaaArgs, forces: &Path, from: f64, to: f64) -> usize {
    let inputs = read_inputs(args).unwrap();
    let rows = select_rows(&inputs.kinematics, Some(from), Some(to), &[]).unwrap();
    let forces = Storage::read(forces).unwrap();
    let a = problem_for_rows(&inputs, rows.clone(), Some(&forces), false).unwrap();
    let b = problem_sharing_loads(&inputs, rows, None, true, Some(&a)).unwrap();
    for threads in [1, 2] {
        let (pa, pb) = run_problems_parallel(&a, &b, threads).unwrap();
        let (sa, sb) = (
            run_problem_parallel(&a, threads).unwrap(),
            run_problem_parallel(&b, threads).unwrap(),
        );
        assert_eq!(pa.contributors, sa.contributors);
        assert_eq!(pb.contributors, sb.contributors);
        assert!(
            bits(&pa) == bits(&sa),
            "actuator run differs when paired ({threads} threads)"
        );
        assert!(
            bits(&pb) == bits(&sb),
            "joint-moment run differs when paired ({threads} threads)"
        );
    }
    a.rows.len()
}

#[test]
fn paired_runs_equal_the_runs_alone_bit_for_bit() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let d = root.join("fixtures/trials/default_swing");
    let fixture = IaaArgs {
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
    let n = check(&fixture, &d.join("swing_Actuation_force.sto"), 0.0, 0.2);
    println!("built-in swing fixture: {n} frames, paired = alone");
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let t = shared.join("opensim/trials/gait2354_walk1");
    let gait2354 = IaaArgs {
        model: shared.join("opensim/models/gait2354_subject01.osim"),
        actuators: Some(t.join("gait2354_CMC_Actuators.xml")),
        kinematics: t.join("subject01_walk1_Kinematics_q.sto"),
        speeds: Some(t.join("subject01_walk1_Kinematics_u.sto")),
        accelerations: Some(t.join("subject01_walk1_Kinematics_dudt.sto")),
        external_loads: t.join("subject01_walk1_grf.xml"),
        ..IaaArgs::default()
    };
    let n = check(
        &gait2354,
        &t.join("subject01_walk1_Actuation_force.sto"),
        0.83,
        1.19,
    );
    println!("gait2354 swing: {n} frames, paired = alone");
}

#[test]
fn the_thread_count_changes_no_bit() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let t = shared.join("opensim/trials/rajagopal2016_walk");
    let args = IaaArgs {
        model: shared.join("opensim/models/Rajagopal2016.osim"),
        kinematics: t.join("rajagopal2016_walk_Kinematics_q.sto"),
        speeds: Some(t.join("rajagopal2016_walk_Kinematics_u.sto")),
        accelerations: Some(t.join("rajagopal2016_walk_Kinematics_dudt.sto")),
        external_loads: t.join("grf_walk.xml"),
        ..IaaArgs::default()
    };
    let inputs = read_inputs(&args).unwrap();
    let rows = select_rows(&inputs.kinematics, Some(0.99), Some(1.16), &[]).unwrap();
    let forces = Storage::read(&t.join("rajagopal2016_walk_Actuation_force.sto")).unwrap();
    let problem = problem_for_rows(&inputs, rows, Some(&forces), false).unwrap();
    let one = run_problem_parallel(&problem, 1).unwrap();
    assert_eq!(one.frames.len(), 18);
    for threads in [2, 3, 7] {
        let run = run_problem_parallel(&problem, threads).unwrap();
        assert_eq!(run.contributors, one.contributors);
        assert!(
            bits(&run) == bits(&one),
            "the Rajagopal swing differs on {threads} threads"
        );
    }
    println!("rajagopal2016 swing: 18 frames, the same bits on 1, 2, 3 and 7 threads");
}
