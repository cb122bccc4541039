//! Static optimization on models with locked coordinates (and, through the same equations,
//! coordinate couplers): OpenSim's equations are the accelerations of the unconstrained
//! coordinates under the model's constraints. Checked closed-loop: forward dynamics of the model
//! with its constraints (a KKT solve of its own, `dynamics::forward_dynamics`), driven by the
//! optimized forces, the measured loads and the passive forces, gives the target u̇ on every
//! unconstrained coordinate and holds the locked ones still. (OpenSim 4.6 on the same frames:
//! `python3 tools/bench/so_vs_opensim.py --model ../shared/opensim/models/gait2354_subject01_locked.osim`,
//! activations within 1.7e-4 of IPOPT's last iterates, PASS at its 1e-3 tolerance.)

mod common;

use nalgebra::DMatrix;

use gaitdecomp::analysis::generalized_forces::{actuator_columns, external_load_force};
use gaitdecomp::analysis::passive::{passive_elements, PassiveElement};
use gaitdecomp::commands::static_optimization::{read, solve, StaticOptimizationArgs};
use gaitdecomp::dynamics::{self, forward_dynamics, Data};
use gaitdecomp::geometry::PathScratch;
use gaitdecomp::trial::LoadSplines;

/// Static optimization over `from..to` of the files, then forward dynamics of the model under
/// its constraints with the optimized forces, the measured loads and the passive forces, per
/// frame: the worst |u̇_fd − u̇_target| over the unconstrained coordinates, relative to the
/// frame's largest |u̇|; locked coordinates must stay still, and a coupler's dependent must
/// follow its coupler.
fn closed_loop(args: &StaticOptimizationArgs, from: f64, to: f64) -> (usize, f64) {
    let inputs = read(args).unwrap();
    let run = solve(inputs, Some(from), Some(to), &[]).unwrap();
    let m = &run.inputs.model;
    let kin = &run.inputs.kinematics;
    let udot = kin.udot.as_ref().unwrap();
    let n = m.n_coordinates();
    let dependent: Vec<usize> = m.enforced_couplers().map(|c| c.dependent).collect();
    let passive: Vec<PassiveElement> = passive_elements(m)
        .into_iter()
        .map(|i| PassiveElement::new(m, i).unwrap())
        .collect();
    let rows: Vec<usize> = run.frames.iter().map(|f| f.row).collect();
    let span = [kin.time[rows[0]], kin.time[*rows.last().unwrap()]];
    let loads = LoadSplines::fit(m, &run.inputs.external, span).unwrap();
    let mut d = Data::new(m);
    let mut scratch = PathScratch::new();
    let mut columns = DMatrix::zeros(n, run.actuators.len());
    let (mut applied, mut norms) = (Vec::new(), Vec::new());
    let mut external = vec![0.0; n];
    let mut worst: f64 = 0.0;
    for f in &run.frames {
        assert!(f.frame.solution.optimal, "t = {}", kin.time[f.row]);
        let (q, u) = (&kin.q[f.row], &kin.u[f.row]);
        dynamics::update_positions(m, &mut d, q);
        dynamics::update_velocities(m, &mut d, u);
        loads.evaluate(kin.time[f.row], &d, &mut applied, &mut norms);
        external_load_force(&d, &applied, &mut external);
        actuator_columns(m, &d, q, &run.actuators, &mut scratch, &mut columns);
        let mut tau = &columns * nalgebra::DVector::from_column_slice(&f.frame.force);
        for (t, e) in tau.iter_mut().zip(&external) {
            *t += e;
        }
        for p in &passive {
            tau[p.coordinate()] += p.force(q[p.coordinate()], u[p.coordinate()]);
        }
        let mut out = vec![0.0; n];
        forward_dynamics(m, &mut d, q, u, tau.as_slice(), &mut out).unwrap();
        let scale = udot[f.row].iter().fold(1.0f64, |a, v| a.max(v.abs()));
        for k in 0..n {
            if m.coordinates[k].locked {
                assert_eq!(out[k], 0.0, "{} is locked", m.coordinates[k].name);
            } else if !dependent.contains(&k) {
                worst = worst.max((out[k] - udot[f.row][k]).abs() / scale);
            }
        }
        for c in m.enforced_couplers() {
            let i = c.independent;
            let implied = c.implied(q[i], u[i], out[i])[2];
            assert!((out[c.dependent] - implied).abs() <= 1e-9 * scale.max(1.0));
        }
    }
    (run.frames.len(), worst)
}

#[test]
fn locked_coordinates_forward_dynamics_with_the_optimized_forces_meets_the_targets() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let t = shared.join("opensim/trials/gait2354_walk1");
    let args = StaticOptimizationArgs {
        model: shared.join("opensim/models/gait2354_subject01_locked.osim"),
        actuators: Some(t.join("gait2354_CMC_Actuators.xml")),
        kinematics: t.join("subject01_walk1_Kinematics_q.sto"),
        speeds: Some(t.join("subject01_walk1_Kinematics_u.sto")),
        external_loads: t.join("subject01_walk1_grf.xml"),
        ..Default::default()
    };
    let model =
        gaitdecomp::model::parse_osim(&std::fs::read_to_string(&args.model).unwrap()).unwrap();
    let locked = model.coordinates.iter().filter(|c| c.locked).count();
    assert_eq!(
        locked, 4,
        "the locked variant locks subtalar and mtp on both sides"
    );
    let (frames, worst) = closed_loop(&args, 0.83, 1.19);
    println!("locked gait2354, {frames} frames: forward dynamics vs target u̇, worst {worst:.1e} of scale");
    assert!(worst < 1e-9, "{worst}");
}

/// Rajagopal2016: Millard muscles, 8 locked coordinates and the two patella couplers, with
/// residual and reserve actuators of our own (the model has CoordinateActuators for the trunk
/// and arms only) on every coordinate that is neither locked nor a coupler's dependent.
#[test]
fn rajagopal_couplers_and_locks_forward_dynamics_with_the_optimized_forces_meets_the_targets() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let t = shared.join("opensim/trials/rajagopal2016_walk");
    let model_path = shared.join("opensim/models/Rajagopal2016.osim");
    let model =
        gaitdecomp::model::parse_osim(&std::fs::read_to_string(&model_path).unwrap()).unwrap();
    let dependent: Vec<usize> = model.enforced_couplers().map(|c| c.dependent).collect();
    assert_eq!(dependent.len(), 2);
    let mut xml = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n<OpenSimDocument Version=\"40000\">\n<ForceSet name=\"reserves\">\n<objects>\n");
    for (k, c) in model.coordinates.iter().enumerate() {
        if !c.locked && !dependent.contains(&k) {
            xml += &format!("<CoordinateActuator name=\"reserve_{0}\"><coordinate>{0}</coordinate><optimal_force>1</optimal_force></CoordinateActuator>\n", c.name);
        }
    }
    xml += "</objects>\n<groups />\n</ForceSet>\n</OpenSimDocument>\n";
    let dir = std::env::temp_dir().join(format!("gaitdecomp-so-rajagopal-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("reserves.xml"), xml).unwrap();
    let args = StaticOptimizationArgs {
        model: model_path,
        actuators: Some(dir.join("reserves.xml")),
        kinematics: t.join("rajagopal2016_walk_Kinematics_q.sto"),
        speeds: Some(t.join("rajagopal2016_walk_Kinematics_u.sto")),
        external_loads: t.join("grf_walk.xml"),
        ..Default::default()
    };
    let inputs = read(&args).unwrap();
    let time = inputs.kinematics.time.clone();
    let (from, to) = (time[10], time[30]);
    let (frames, worst) = closed_loop(&args, from, to);
    println!(
        "Rajagopal2016, {frames} frames: forward dynamics vs target u̇, worst {worst:.1e} of scale"
    );
    assert!(worst < 1e-9, "{worst}");
}
