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
    let inputs = read(&args).unwrap();
    let run = solve(inputs, Some(0.83), Some(1.19), &[]).unwrap();
    let m = &run.inputs.model;
    let kin = &run.inputs.kinematics;
    let udot = kin.udot.as_ref().unwrap();
    let n = m.n_coordinates();
    let locked: Vec<usize> = (0..n).filter(|&k| m.coordinates[k].locked).collect();
    assert_eq!(
        locked.len(),
        4,
        "the locked variant locks subtalar and mtp on both sides"
    );
    let passive: Vec<PassiveElement> = passive_elements(m)
        .into_iter()
        .map(|i| PassiveElement::new(m, i).unwrap())
        .collect();
    let rows: Vec<usize> = run.frames.iter().map(|f| f.row).collect();
    let loads = LoadSplines::fit(
        m,
        &run.inputs.external,
        [kin.time[rows[0]], kin.time[*rows.last().unwrap()]],
    )
    .unwrap();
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
            if locked.contains(&k) {
                assert_eq!(out[k], 0.0, "{} is locked", m.coordinates[k].name);
            } else {
                worst = worst.max((out[k] - udot[f.row][k]).abs() / scale);
            }
        }
    }
    println!(
        "locked gait2354, {} frames: forward dynamics vs target u̇, worst {worst:.1e} of scale",
        run.frames.len()
    );
    assert!(worst < 1e-9, "{worst}");
}
