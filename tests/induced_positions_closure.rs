//! The check that makes the analysis valid — contributions add up to the motion — on data that
//! satisfy the equations of motion: an OpenSim forward simulation of gait2354 (../shared), and
//! a forward simulation of our own small model (closed loop, no shared data needed).

mod common;

use gaitdecomp::analysis::groups::GroupOverrides;
use gaitdecomp::analysis::integration::{DoubleIntegrator, Integration};
use gaitdecomp::analysis::ContactModel;
use gaitdecomp::commands::analyze::{analyze, run, AnalyzeArgs, Interval};
use gaitdecomp::commands::iaa::{IaaArgs, TrialInputs};
use gaitdecomp::dynamics::{self, Data};
use gaitdecomp::geometry::{path_geometry, PathScratch};
use gaitdecomp::io::external_loads::ExternalLoads;
use gaitdecomp::io::storage::Storage;
use gaitdecomp::model::{parse_osim, Model};
use gaitdecomp::pipeline::{IaaOptions, PositionsOptions};
use gaitdecomp::trial::angle_units::AngleUnit;
use serde_json::Value;

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn sim_args(shared: &std::path::Path, rule: Integration) -> AnalyzeArgs {
    let s = shared.join("opensim/trials/gait2354_sim");
    AnalyzeArgs {
        iaa: IaaArgs {
            model: shared.join("opensim/models/gait2354_subject01.osim"),
            actuators: Some(s.join("gait2354_CMC_Actuators.xml")),
            kinematics: s.join("sim_Kinematics_q.sto"),
            speeds: Some(s.join("sim_Kinematics_u.sto")),
            accelerations: Some(s.join("sim_Kinematics_dudt.sto")),
            forces: Some(s.join("sim_Actuation_force.sto")),
            external_loads: s.join("subject01_walk1_grf.xml"),
            options: IaaOptions {
                contact: ContactModel::None,
                ..IaaOptions::default()
            },
        },
        groups: None,
        options: PositionsOptions {
            interval: Interval::Explicit {
                from: Some(0.83),
                to: Some(0.905),
            },
            side: Some(gaitdecomp::analysis::groups::Side::Left),
            stride: 1,
            integration: rule,
            event_threshold: 10.0,
            event_hysteresis: 0.0,
            velocities: false,
            time_series: true,
            threads: 1,
            residual_threshold: 1.0,
        },
    }
}

#[test]
fn opensim_forward_simulation_closes_to_the_integration_error() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    // The integration rule's own error, computed here from the files: observed change minus the
    // initial-velocity term minus the rule applied to the measured accelerations.
    let dir = shared.join("opensim/trials/gait2354_sim");
    let q = Storage::read(&dir.join("sim_Kinematics_q.sto")).unwrap();
    let u = Storage::read(&dir.join("sim_Kinematics_u.sto")).unwrap();
    let a = Storage::read(&dir.join("sim_Kinematics_dudt.sto")).unwrap();
    let rows: Vec<usize> = (0..q.n_rows())
        .filter(|&r| q.time[r] <= 0.905 + 1e-9)
        .collect();
    let t: Vec<f64> = rows.iter().map(|&r| q.time[r]).collect();
    let mut worst_max = Vec::new();
    let mut rms = Vec::new();
    for rule in [Integration::Trapezoid, Integration::CubicSpline] {
        let doc = run(&sim_args(&shared, rule)).unwrap().document_value();
        assert_eq!(doc["method"]["n_frames"], 16);
        let names: Vec<String> = doc["coordinates"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c.as_str().unwrap().to_string())
            .collect();
        let residual = floats(&doc["at_t1"]["residual"]);
        let integ = DoubleIntegrator::new(&t, rule);
        let (mut v, mut dq) = (vec![0.0; t.len()], vec![0.0; t.len()]);
        let (mut worst, mut sq, mut largest_diff): (f64, f64, f64) = (0.0, 0.0, 0.0);
        for (k, name) in names.iter().enumerate() {
            // the files hold degrees (rotational) and metres (pelvis translations), like our output
            let (qc, uc, ac) = (
                q.column(name).unwrap(),
                u.column(name).unwrap(),
                a.column(name).unwrap(),
            );
            integ.integrate(
                &rows.iter().map(|&r| ac[r]).collect::<Vec<_>>(),
                &mut v,
                &mut dq,
            );
            let last = t.len() - 1;
            let rule_error =
                qc[rows[last]] - qc[rows[0]] - uc[rows[0]] * (t[last] - t[0]) - dq[last];
            // Two-sided: the residual IS the rule's error, up to the rounding of the sums (the
            // analysis sums every contributor's induced position, this test integrates directly;
            // the largest difference seen is 3.2e-12° (mtp_angle_r), 1.4e-16 m): 1e-11° for
            // rotations, 1e-14 m for the pelvis translations (README, validation table).
            let translation = ["pelvis_tx", "pelvis_ty", "pelvis_tz"].contains(&name.as_str());
            let tol = if translation { 1e-14 } else { 1e-11 };
            let diff = residual[k] - rule_error;
            largest_diff = largest_diff.max(diff.abs());
            assert!(
                diff.abs() <= tol,
                "{name} ({}): residual {:e} vs rule error {:e}: differ by {diff:e} > {tol:e}",
                rule.as_str(),
                residual[k],
                rule_error
            );
            if !translation {
                worst = worst.max(residual[k].abs());
                sq += residual[k] * residual[k];
            }
        }
        worst_max.push(worst);
        rms.push((sq / 20.0).sqrt());
        println!(
            "gait2354_sim 0.83–0.905 s, {}: largest |residual| {worst:.4} deg, rms {:.4} deg; \
             largest |residual − rule error| {largest_diff:.1e} (deg or m)",
            rule.as_str(),
            (sq / 20.0).sqrt()
        );
    }
    assert!(
        worst_max[1] < worst_max[0] / 5.0,
        "the higher-order rule should close much better: {worst_max:?}"
    );
    assert!(rms[1] < rms[0] / 5.0);
}

// ---- closed loop on our own model ---------------------------------------------------------

const DOUBLE_PENDULUM: &str = r#"<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000"><Model name="leg"><Ground name="ground"/><gravity>0 -9.80665 0</gravity>
<BodySet><objects>
 <Body name="thigh"><mass>7</mass><mass_center>0.01 -0.18 0</mass_center><inertia>0.1 0.02 0.1 0 0 0</inertia></Body>
 <Body name="shank"><mass>3.5</mass><mass_center>0 -0.2 0</mass_center><inertia>0.05 0.005 0.05 0 0 0</inertia></Body>
</objects></BodySet>
<JointSet><objects>
 <PinJoint name="hip"><socket_parent_frame>/ground</socket_parent_frame><socket_child_frame>/bodyset/thigh</socket_child_frame>
  <coordinates><Coordinate name="hip_flexion"><range>-3 3</range></Coordinate></coordinates></PinJoint>
 <PinJoint name="knee"><socket_parent_frame>knee_p</socket_parent_frame><socket_child_frame>/bodyset/shank</socket_child_frame>
  <coordinates><Coordinate name="knee_angle"><range>-3 3</range></Coordinate></coordinates>
  <frames><PhysicalOffsetFrame name="knee_p"><socket_parent>/bodyset/thigh</socket_parent><translation>0 -0.42 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame></frames></PinJoint>
</objects></JointSet>
<ForceSet><objects>
 <CoordinateActuator name="hip_motor"><coordinate>hip_flexion</coordinate><optimal_force>1</optimal_force></CoordinateActuator>
 <CoordinateActuator name="knee_motor"><coordinate>knee_angle</coordinate><optimal_force>1</optimal_force></CoordinateActuator>
 <PathActuator name="quad"><GeometryPath name="path"><PathPointSet><objects>
   <PathPoint name="o"><socket_parent_frame>/bodyset/thigh</socket_parent_frame><location>0.04 -0.1 0</location></PathPoint>
   <PathPoint name="i"><socket_parent_frame>/bodyset/shank</socket_parent_frame><location>0.05 -0.06 0</location></PathPoint>
 </objects></PathPointSet></GeometryPath><optimal_force>1</optimal_force></PathActuator>
</objects></ForceSet>
</Model></OpenSimDocument>"#;

/// A simulated frame: time, q, u, u̇.
type Sample = (f64, Vec<f64>, Vec<f64>, Vec<f64>);

/// Actuator forces at time t, scaled by `on` (which actuators act).
fn forces(t: f64, on: [f64; 3]) -> [f64; 3] {
    [
        on[0] * 4.0 * (5.0 * t).sin(),
        on[1] * (1.5 + 2.0 * (3.0 * t).cos()),
        on[2] * (60.0 + 40.0 * t),
    ]
}

fn generalized(m: &Model, d: &Data, q: &[f64], f: [f64; 3], s: &mut PathScratch) -> Vec<f64> {
    let mut g = vec![0.0; 2];
    path_geometry(
        m,
        d,
        match &m.forces[2].force {
            gaitdecomp::model::Force::PathActuator { path, .. } => path,
            _ => unreachable!(),
        },
        q,
        None,
        s,
        Some(&mut g),
    );
    vec![f[0] + f[2] * g[0], f[1] + f[2] * g[1]]
}

/// RK4 from t = 0 with step h; returns samples (t, q, u, udot) every `every` steps.
fn simulate(m: &Model, on: [f64; 3], h: f64, steps: usize, every: usize) -> Vec<Sample> {
    let mut d = Data::new(m);
    let mut s = PathScratch::new();
    let mut accel = |t: f64, q: &[f64], u: &[f64]| -> Vec<f64> {
        dynamics::update_positions(m, &mut d, q);
        dynamics::update_velocities(m, &mut d, u);
        let tau = generalized(m, &d, q, forces(t, on), &mut s);
        let mut a = vec![0.0; 2];
        dynamics::forward_dynamics(m, &mut d, q, u, &tau, &mut a).unwrap();
        a
    };
    let (mut q, mut u) = (vec![0.4, -0.3], vec![-1.0, 2.0]);
    let mut out = Vec::new();
    for i in 0..=steps {
        let t = i as f64 * h;
        if i % every == 0 {
            out.push((t, q.clone(), u.clone(), accel(t, &q, &u)));
        }
        if i == steps {
            break;
        }
        let add = |x: &[f64], k: &[f64], c: f64| -> Vec<f64> {
            x.iter().zip(k).map(|(a, b)| a + c * b).collect()
        };
        let a1 = accel(t, &q, &u);
        let (q2, u2) = (add(&q, &u, h / 2.0), add(&u, &a1, h / 2.0));
        let a2 = accel(t + h / 2.0, &q2, &u2);
        let (q3, u3) = (add(&q, &u2, h / 2.0), add(&u, &a2, h / 2.0));
        let a3 = accel(t + h / 2.0, &q3, &u3);
        let (q4, u4) = (add(&q, &u3, h), add(&u, &a3, h));
        let a4 = accel(t + h, &q4, &u4);
        for k in 0..2 {
            q[k] += h / 6.0 * (u[k] + 2.0 * u2[k] + 2.0 * u3[k] + u4[k]);
            u[k] += h / 6.0 * (a1[k] + 2.0 * a2[k] + 2.0 * a3[k] + a4[k]);
        }
    }
    out
}

fn analyse(m: &Model, samples: &[Sample], on: [f64; 3], rule: Integration) -> Value {
    let t: Vec<f64> = samples.iter().map(|s| s.0).collect();
    let names = vec!["hip_flexion".to_string(), "knee_angle".to_string()];
    let col = |pick: &dyn Fn(&Sample) -> &Vec<f64>, k: usize| {
        samples.iter().map(|s| pick(s)[k]).collect::<Vec<f64>>()
    };
    let st = |pick: &dyn Fn(&Sample) -> &Vec<f64>, name: &str| {
        Storage::from_columns(
            name,
            names.clone(),
            t.clone(),
            vec![col(pick, 0), col(pick, 1)],
        )
        .unwrap()
    };
    let q = st(&|s| &s.1, "q");
    let u = st(&|s| &s.2, "u");
    let a = st(&|s| &s.3, "udot");
    let f: Vec<Vec<f64>> = (0..3)
        .map(|j| t.iter().map(|&x| forces(x, on)[j]).collect())
        .collect();
    let fs = Storage::from_columns(
        "forces",
        vec!["hip_motor".into(), "knee_motor".into(), "quad".into()],
        t.clone(),
        f,
    )
    .unwrap();
    let loads = ExternalLoads::from_parts(
        vec![],
        Storage::from_columns(
            "no loads",
            vec!["none".into()],
            t.clone(),
            vec![vec![0.0; t.len()]],
        )
        .unwrap(),
    )
    .unwrap();
    let opts = IaaArgs {
        options: IaaOptions {
            contact: ContactModel::None,
            angles: Some(AngleUnit::Radians),
            ..IaaOptions::default()
        },
        ..IaaArgs::default()
    };
    let inputs = TrialInputs::new(m.clone(), q, u, a, loads, &opts.options).unwrap();
    let args = AnalyzeArgs {
        iaa: opts,
        groups: None,
        options: PositionsOptions {
            interval: Interval::Explicit {
                from: None,
                to: None,
            },
            side: None,
            stride: 1,
            integration: rule,
            event_threshold: 10.0,
            event_hysteresis: 0.0,
            velocities: true,
            time_series: true,
            threads: 1,
            residual_threshold: 1.0,
        },
    };
    analyze(
        &inputs,
        Some(&fs),
        &GroupOverrides::default(),
        &args.iaa.options,
        &args.options,
    )
    .unwrap()
    .document_value()
}

#[test]
fn closed_loop_simulation_is_reconstructed() {
    let m = parse_osim(DOUBLE_PENDULUM).unwrap();
    let all = [1.0, 1.0, 1.0];
    // 0.2 s at h = 0.1 ms, sampled every 2 ms
    let samples = simulate(&m, all, 1e-4, 2000, 20);
    let doc = analyse(&m, &samples, all, Integration::CubicSpline);
    let residual_deg = floats(&doc["at_t1"]["residual"]);
    for r in &residual_deg {
        assert!(
            r.to_radians().abs() < 1e-6,
            "reconstruction residual {r} deg"
        );
    }
    // every frame of the series, too
    for row in doc["time_series"]["residual"].as_array().unwrap() {
        for r in floats(row) {
            assert!(r.to_radians().abs() < 1e-6);
        }
    }
    let trap = analyse(&m, &samples, all, Integration::Trapezoid);
    let rt = floats(&trap["at_t1"]["residual"]);
    println!(
        "closed loop: residual at t1, cubic spline {residual_deg:?} deg, trapezoid {rt:?} deg"
    );
    assert!(rt.iter().zip(&residual_deg).all(|(t, c)| c.abs() < t.abs()));
}

/// A contributor's induced position is the double integral of its induced acceleration along
/// the actual trajectory. The difference between simulations with and without the force is not
/// the same thing: removing the force changes the state, and the changed state changes gravity,
/// velocity and the other forces' generalized forces — a feedback of first order in the force
/// that grows with the interval (linearly through the velocity-dependent forces, quadratically
/// through the configuration). So superposition of simulations holds only for intervals short
/// against the system's time scales, whatever the force's size; that is what this test shows
/// (0.5 % after 10 ms here, 44 % after 200 ms).
#[test]
fn induced_position_matches_the_simulation_difference_on_short_intervals() {
    let m = parse_osim(DOUBLE_PENDULUM).unwrap();
    let with = [1.0, 1.0, 1.0];
    let without = [1.0, 0.0, 1.0];
    let a = simulate(&m, with, 1e-4, 2000, 10);
    let b = simulate(&m, without, 1e-4, 2000, 10);
    let mut rel = Vec::new();
    for frames in [11usize, 21, 41, 81, 201] {
        let doc = analyse(&m, &a[..frames], with, Integration::CubicSpline);
        let ip = floats(&doc["at_t1"]["contributors"]["knee_motor"]);
        let last = frames - 1;
        let diff = (a[last].1[1] - b[last].1[1]).to_degrees();
        rel.push(((diff - ip[1]) / ip[1]).abs());
    }
    println!("knee: |simulation difference − induced position| / induced position for T = 0.01, 0.02, 0.04, 0.08, 0.2 s: {rel:?}");
    assert!(rel[0] < 1e-2, "{rel:?}");
    for w in rel[..3].windows(2) {
        assert!(
            w[1] > 1.6 * w[0],
            "the mismatch should grow with T: {rel:?}"
        );
    }
    assert!(rel[4] > 10.0 * rel[0]);
}
