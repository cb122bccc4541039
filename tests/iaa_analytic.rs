//! Induced accelerations on models whose answers are known: a block resting on the ground, a
//! pendulum, a two-link leg with a welded foot; and Newton's second law for the whole body on a
//! real gait model (every contributor's ground reaction equals total mass × its COM
//! acceleration minus its external force).

mod common;

use gaitdecomp::analysis::{ContactModel, ContactSettings, IaaFrameInput, IaaSolver, SwitchRule};
use gaitdecomp::model::{parse_osim, Model};
use gaitdecomp::pipeline::IaaOptions;
use gaitdecomp::trial::AppliedLoad;
use nalgebra::Vector3;

const G: f64 = 9.80665;

fn doc(bodies: &str, joints: &str, forces: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000"><Model name="t"><Ground name="ground"/><gravity>0 -{G} 0</gravity>
<BodySet><objects>{bodies}</objects></BodySet><JointSet><objects>{joints}</objects></JointSet>
<ForceSet><objects>{forces}</objects></ForceSet></Model></OpenSimDocument>"#
    )
}

/// A CustomJoint with the given (axis name, coordinate or "", rotation?) entries.
fn free_joint(name: &str, parent: &str, child: &str, coords: &[&str; 6]) -> String {
    let axes = ["0 0 1", "1 0 0", "0 1 0", "1 0 0", "0 1 0", "0 0 1"];
    let names = [
        "rotation1",
        "rotation2",
        "rotation3",
        "translation1",
        "translation2",
        "translation3",
    ];
    let mut ta = String::new();
    let mut cs = String::new();
    for i in 0..6 {
        if coords[i].is_empty() {
            ta += &format!(
                r#"<TransformAxis name="{}"><coordinates></coordinates><axis>{}</axis><Constant name="function"><value>0</value></Constant></TransformAxis>"#,
                names[i], axes[i]
            );
        } else {
            ta += &format!(
                r#"<TransformAxis name="{}"><coordinates>{}</coordinates><axis>{}</axis><LinearFunction name="function"><coefficients>1 0</coefficients></LinearFunction></TransformAxis>"#,
                names[i], coords[i], axes[i]
            );
            cs += &format!(
                r#"<Coordinate name="{}"><range>-10 10</range></Coordinate>"#,
                coords[i]
            );
        }
    }
    format!(
        r#"<CustomJoint name="{name}"><socket_parent_frame>{parent}</socket_parent_frame><socket_child_frame>{child}</socket_child_frame><coordinates>{cs}</coordinates><SpatialTransform>{ta}</SpatialTransform></CustomJoint>"#
    )
}

fn pin(name: &str, parent_body: &str, child: &str, at: [f64; 3], coord: &str) -> String {
    let pp = if parent_body == "ground" {
        "/ground".to_string()
    } else {
        format!("/bodyset/{parent_body}")
    };
    format!(
        r#"<PinJoint name="{name}"><socket_parent_frame>{name}_p</socket_parent_frame><socket_child_frame>/bodyset/{child}</socket_child_frame>
<coordinates><Coordinate name="{coord}"><range>-10 10</range></Coordinate></coordinates>
<frames><PhysicalOffsetFrame name="{name}_p"><socket_parent>{pp}</socket_parent><translation>{} {} {}</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame></frames></PinJoint>"#,
        at[0], at[1], at[2]
    )
}

fn body(name: &str, m: f64, com: [f64; 3], i: f64) -> String {
    format!(
        r#"<Body name="{name}"><mass>{m}</mass><mass_center>{} {} {}</mass_center><inertia>{i} {i} {i} 0 0 0</inertia></Body>"#,
        com[0], com[1], com[2]
    )
}

fn solve(
    m: &Model,
    contact: ContactModel,
    bodies: Vec<usize>,
    q: &[f64],
    u: &[f64],
    loads: &[AppliedLoad],
) -> gaitdecomp::analysis::IaaFrame {
    let mut settings = ContactSettings::rolling(bodies);
    settings.model = contact;
    let mut s = IaaSolver::new(m, vec![], settings).unwrap();
    let norms: Vec<f64> = loads.iter().map(|l| l.force.norm()).collect();
    s.solve(
        &IaaFrameInput {
            q,
            u,
            actuator_forces: &[],
            loads,
            load_force_norms: &norms,
        },
        0.0,
    )
    .unwrap()
}

#[test]
fn block_resting_on_the_ground_contact_cancels_gravity() {
    let (mass, h) = (20.0, 0.1);
    let text = doc(
        &body("block", mass, [0.0, h, 0.0], 0.3),
        &free_joint(
            "free",
            "/ground",
            "/bodyset/block",
            &["rz", "rx", "ry", "tx", "ty", "tz"],
        ),
        "",
    );
    let m = parse_osim(&text).unwrap();
    let q = [0.0, 0.0, 0.0, 0.4, 0.0, -0.2];
    let load = AppliedLoad {
        body: 1,
        force: Vector3::new(0.0, mass * G, 0.0),
        point: Vector3::new(0.4, 0.0, -0.2),
        torque: Vector3::zeros(),
    };
    let f = solve(&m, ContactModel::Rolling, vec![1], &q, &[0.0; 6], &[load]);
    assert!(f.feet[0].active && f.n_multipliers == 4);
    for c in 0..f.acc.ncols() {
        assert!(
            f.acc.column(c).amax() < 1e-12,
            "contributor {c} accelerates the block"
        );
    }
    // The gravity contributor's reaction is the block's weight (reported as Gᵀλ: minus the ground's push).
    // contributors: total, gravity, velocity (no actuators)
    let r = f.reaction(1, 0);
    assert!(
        (r[1] + mass * G).abs() < 1e-9 && r[0].abs() < 1e-9 && r[2].abs() < 1e-9,
        "{r:?}"
    );
    // With the contact released (below threshold) the block falls at g.
    let light = AppliedLoad {
        force: Vector3::new(0.0, 5.0, 0.0),
        ..load
    };
    let f = solve(&m, ContactModel::Rolling, vec![1], &q, &[0.0; 6], &[light]);
    assert!(!f.feet[0].active);
    assert!((f.acc[(4, 1)] + G).abs() < 1e-12);
}

#[test]
fn pendulum_gravity_and_velocity_contributions() {
    let (mass, l, i) = (2.0, 0.6, 0.05);
    let m = parse_osim(&doc(
        &body("link", mass, [0.0, -l, 0.0], i),
        &pin("hinge", "ground", "link", [0.0, 1.0, 0.0], "theta"),
        "",
    ))
    .unwrap();
    for &(th, w) in &[(0.3, 2.0), (-1.1, -0.5)] {
        let f = solve(&m, ContactModel::None, vec![], &[th], &[w], &[]);
        // contributors: total, gravity, velocity, external_loads
        let expected = -mass * G * l * f64::sin(th) / (i + mass * l * l);
        assert!((f.acc[(0, 1)] - expected).abs() < 1e-12);
        assert!(
            f.acc[(0, 2)].abs() < 1e-12,
            "a single hinge has no velocity-induced acceleration"
        );
        assert!((f.acc[(0, 0)] - expected).abs() < 1e-12);
        // COM acceleration of the gravity contributor: tangential only (u = 0)
        let a = f.com_acc[1];
        let tangent = Vector3::new(th.cos(), th.sin(), 0.0) * (l * expected);
        assert!((a - tangent).norm() < 1e-12);
        // velocity contributor: centripetal l w² towards the hinge
        let centripetal = Vector3::new(-th.sin(), th.cos(), 0.0) * (l * w * w);
        assert!((f.com_acc[2] - centripetal).norm() < 1e-12);
    }
}

#[test]
fn two_link_leg_with_a_welded_foot() {
    // A planar "pelvis" (x, y, tilt) above a thigh and a shank whose end is welded to the ground.
    let bodies = body("pelvis", 30.0, [0.0, 0.0, 0.0], 0.4)
        + &body("thigh", 8.0, [0.0, -0.2, 0.0], 0.1)
        + &body("shank", 4.0, [0.0, -0.2, 0.0], 0.05);
    let joints = free_joint(
        "ground_pelvis",
        "/ground",
        "/bodyset/pelvis",
        &["tilt", "", "", "px", "py", ""],
    ) + &pin("hip", "pelvis", "thigh", [0.0, 0.0, 0.0], "hip")
        + &pin("knee", "thigh", "shank", [0.0, -0.45, 0.0], "knee");
    let m = parse_osim(&doc(&bodies, &joints, "")).unwrap();
    let (tilt, hip, knee) = (0.05, 0.3, -0.5);
    // place the pelvis so that the shank end (0, -0.45) in the shank sits at the origin
    let mut data = gaitdecomp::dynamics::Data::new(&m);
    let q0 = [tilt, 0.0, 0.0, hip, knee];
    gaitdecomp::dynamics::update_positions(&m, &mut data, &q0);
    let end = data.body_origin[3] + data.body_rotation[3] * Vector3::new(0.0, -0.45, 0.0);
    let q = [tilt, -end.x, -end.y, hip, knee];
    let u = [0.4, 0.1, -0.2, 1.0, -2.0];
    let load = AppliedLoad {
        body: 3,
        force: Vector3::new(0.0, 400.0, 0.0),
        point: Vector3::zeros(),
        torque: Vector3::zeros(),
    };
    let f = solve(&m, ContactModel::Weld, vec![3], &q, &u, &[load]);
    assert!(f.feet[0].active);
    // superposition: total = gravity + velocity
    for k in 0..5 {
        assert!((f.acc[(k, 0)] - f.acc[(k, 1)] - f.acc[(k, 2)]).abs() < 1e-11);
    }
    // the welded shank does not move: with u = 0 (gravity contributor) the whole chain is a
    // 2-dof mechanism whose shank acceleration is zero; check the shank's angular acceleration.
    let shank_coords = [0usize, 3, 4];
    for c in 0..3 {
        let alpha: f64 = shank_coords.iter().map(|&k| f.acc[(k, c)]).sum();
        assert!(
            alpha.abs() < 1e-10,
            "shank angular acceleration {alpha} for contributor {c}"
        );
    }
    // Newton for the whole body: Σ F_ground = M a_com − F_gravity, per contributor
    let total_mass = m.total_mass();
    for (c, weight) in [(0, true), (1, true), (2, false)] {
        let r = f.reaction(c, 0);
        let ground_force = -Vector3::new(r[0], r[1], r[2]);
        let gravity = if weight {
            Vector3::new(0.0, -G * total_mass, 0.0)
        } else {
            Vector3::zeros()
        };
        let newton = f.com_acc[c] * total_mass - gravity;
        assert!(
            (ground_force - newton).norm() < 1e-9,
            "contributor {c}: {ground_force:?} vs {newton:?}"
        );
    }
}

#[test]
fn a_point_contact_on_a_hinge_is_refused_as_singular() {
    let m = parse_osim(&doc(
        &body("link", 2.0, [0.0, -0.5, 0.0], 0.05),
        &pin("hinge", "ground", "link", [0.0, 1.0, 0.0], "theta"),
        "",
    ))
    .unwrap();
    let load = AppliedLoad {
        body: 1,
        force: Vector3::new(0.0, 50.0, 0.0),
        point: Vector3::new(0.3, 0.5, 0.0),
        torque: Vector3::zeros(),
    };
    let mut settings = ContactSettings::rolling(vec![1]);
    settings.model = ContactModel::Point;
    settings.rule = SwitchRule::VerticalForce;
    let mut s = IaaSolver::new(&m, vec![], settings).unwrap();
    let e = s
        .solve(
            &IaaFrameInput {
                q: &[0.2],
                u: &[0.0],
                actuator_forces: &[],
                loads: &[load],
                load_force_norms: &[50.0],
            },
            1.25,
        )
        .unwrap_err();
    assert_eq!(e.kind, "singular-contact-constraint");
    assert!(
        e.message.contains("1.25") && e.message.contains("linearly dependent"),
        "{}",
        e.message
    );
}

#[test]
fn newtons_law_holds_for_every_contributor_on_gait2354() {
    use gaitdecomp::commands::iaa::{read_problem, run_problem, IaaArgs};
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let d = shared.join("opensim/trials/gait2354_walk1");
    let a = IaaArgs {
        model: shared.join("opensim/models/gait2354_subject01.osim"),
        actuators: Some(d.join("gait2354_CMC_Actuators.xml")),
        kinematics: d.join("subject01_walk1_Kinematics_q.sto"),
        speeds: Some(d.join("subject01_walk1_Kinematics_u.sto")),
        accelerations: Some(d.join("subject01_walk1_Kinematics_dudt.sto")),
        forces: Some(d.join("subject01_walk1_Actuation_force.sto")),
        external_loads: d.join("subject01_walk1_grf.xml"),
        options: IaaOptions {
            times: vec![0.83, 0.9, 1.05, 1.19],
            ..IaaOptions::default()
        },
    };
    let problem = read_problem(&a).unwrap();
    let out = run_problem(&problem).unwrap();
    let mass = problem.model.total_mass();
    let g = problem.model.gravity;
    let gravity_index = out
        .contributors
        .iter()
        .position(|c| c == "gravity")
        .unwrap();
    for (i, f) in out.frames.iter().enumerate() {
        for c in 0..out.contributors.len() {
            // residual PointActuators push the pelvis from outside the body, like gravity
            let mut residual = Vector3::zeros();
            if let Some(j) = problem
                .forces
                .actuators
                .iter()
                .position(|&a| problem.model.forces[a].name == out.contributors[c])
            {
                if let gaitdecomp::model::Force::PointActuator {
                    direction,
                    force_is_global: true,
                    ..
                } = problem.model.forces[problem.forces.actuators[j]].force
                {
                    residual = direction.normalize() * problem.forces.values[i][j];
                }
            }
            let mut ground = Vector3::zeros();
            for r in (0..f.feet.len()).map(|foot| f.reaction(c, foot)) {
                ground -= Vector3::new(r[0], r[1], r[2]);
            }
            let mut external = if c == 0 || c == gravity_index {
                g * mass
            } else {
                residual
            };
            if c == 0 {
                for (j, &a) in problem.forces.actuators.iter().enumerate() {
                    if let gaitdecomp::model::Force::PointActuator {
                        direction,
                        force_is_global: true,
                        ..
                    } = problem.model.forces[a].force
                    {
                        external += direction.normalize() * problem.forces.values[i][j];
                    }
                }
            }
            let newton = f.com_acc[c] * mass - external;
            assert!(
                (ground - newton).norm() < 1e-8 * (1.0 + newton.norm()),
                "{}: {ground:?} vs {newton:?}",
                out.contributors[c]
            );
        }
    }
}

/// Newton's second law for the whole body on the Rajagopal model, per contributor: the couplers'
/// and locks' reactions are internal (between femur, patella and tibia; within a joint), so the
/// feet's reactions alone balance M·a_com minus gravity (total and gravity contributors) or
/// nothing else (every muscle and CoordinateActuator: internal forces).
#[test]
fn newtons_law_holds_for_every_contributor_on_rajagopal2016() {
    use gaitdecomp::commands::iaa::{read_problem, run_problem, IaaArgs};
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let d = shared.join("opensim/trials/rajagopal2016_walk");
    let a = IaaArgs {
        model: shared.join("opensim/models/Rajagopal2016.osim"),
        kinematics: d.join("rajagopal2016_walk_Kinematics_q.sto"),
        speeds: Some(d.join("rajagopal2016_walk_Kinematics_u.sto")),
        accelerations: Some(d.join("rajagopal2016_walk_Kinematics_dudt.sto")),
        forces: Some(d.join("rajagopal2016_walk_Actuation_force.sto")),
        external_loads: d.join("grf_walk.xml"),
        options: IaaOptions {
            times: vec![0.99, 1.02, 1.08, 1.16],
            ..IaaOptions::default()
        },
        ..IaaArgs::default()
    };
    let problem = read_problem(&a).unwrap();
    let out = run_problem(&problem).unwrap();
    let mass = problem.model.total_mass();
    let g = problem.model.gravity;
    let mut worst: f64 = 0.0;
    for f in &out.frames {
        for (c, name) in out.contributors.iter().enumerate() {
            let mut ground = Vector3::zeros();
            for r in (0..f.feet.len()).map(|foot| f.reaction(c, foot)) {
                ground -= Vector3::new(r[0], r[1], r[2]);
            }
            let external = if name == "total" || name == "gravity" {
                g * mass
            } else {
                Vector3::zeros()
            };
            let newton = f.com_acc[c] * mass - external;
            let dev = (ground - newton).norm() / (1.0 + newton.norm());
            assert!(dev < 1e-8, "{name}: {ground:?} vs {newton:?}");
            worst = worst.max(dev);
        }
    }
    println!("Rajagopal2016: Newton per contributor to {worst:.1e} relative");
}
