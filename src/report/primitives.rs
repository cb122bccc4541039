//! The `evaluate` report: model primitives at chosen frames, in the layout of OpenSim-generated
//! reference files (`primitives.json`), so anyone can diff our numbers against OpenSim's.
//!
//! Dynamics here are gravity only (no muscles, actuators or external loads), as in the reference.

use nalgebra::DVector;
use serde_json::{json, Map, Value};

use crate::dynamics::{self, center_of_mass, Data};
use crate::geometry::{path_geometry, CouplingVectors, PathScratch};
use crate::model::Model;

/// Moment arms at or below this magnitude (m) are left out, as in the reference layout.
pub const MOMENT_ARM_REPORT_THRESHOLD: f64 = 1e-9;

/// One frame to evaluate.
pub struct FrameInput<'a> {
    pub kinematics_row: usize,
    pub time_s: f64,
    pub tags: Vec<Value>,
    /// CoordinateSet order, SI (rad, m).
    pub q: &'a [f64],
    pub u: &'a [f64],
    pub udot: Option<&'a [f64]>,
}

/// Reusable buffers for evaluating frames of one model.
pub struct Evaluator<'m> {
    model: &'m Model,
    data: Data,
    scratch: PathScratch,
    g: DVector<f64>,
    v: DVector<f64>,
    tau: DVector<f64>,
    gen_force: Vec<f64>,
    moment_arm: Vec<f64>,
}

impl<'m> Evaluator<'m> {
    pub fn new(model: &'m Model) -> Self {
        let n = model.n_coordinates();
        Evaluator {
            model,
            data: Data::new(model),
            scratch: PathScratch::new(),
            g: DVector::zeros(n),
            v: DVector::zeros(n),
            tau: DVector::zeros(n),
            gen_force: vec![0.0; n],
            moment_arm: vec![0.0; n],
        }
    }

    /// The model description part of the report (everything but `frames`).
    pub fn header(&self) -> Map<String, Value> {
        let m = self.model;
        let mut h = Map::new();
        h.insert("model_name".into(), json!(m.name));
        h.insert(
            "units".into(),
            json!({
                "time": "s", "rotational_coordinate": "rad", "translational_coordinate": "m",
                "rotational_speed": "rad/s", "translational_speed": "m/s",
                "rotational_acceleration": "rad/s^2", "translational_acceleration": "m/s^2",
                "length": "m", "mass": "kg",
                "generalized_force": "N*m for rotational coordinates, N for translational coordinates",
                "mass_matrix": "kg*m^2 (rot-rot), kg*m (rot-trans), kg (trans-trans)",
                "moment_arm": "m for rotational coordinates (dimensionless for translational ones)"
            }),
        );
        h.insert(
            "gravity_m_per_s2".into(),
            json!([m.gravity.x, m.gravity.y, m.gravity.z]),
        );
        h.insert("total_mass_kg".into(), json!(m.total_mass()));
        let coords: Vec<Value> = m
            .coordinates
            .iter()
            .map(|c| {
                json!({
                    "name": c.name,
                    "joint": m.joints[c.joint].name,
                    "type": if c.is_rotational { "rotational" } else { "translational" },
                    "opensim_motion_type": c.motion_type.as_str(),
                    "locked": c.locked,
                    "clamped": c.clamped,
                    "range": c.range,
                    "default_value": c.default_value,
                    "simbody_q_index": c.simbody_index,
                    "simbody_u_index": c.simbody_index,
                })
            })
            .collect();
        h.insert("coordinates".into(), Value::Array(coords));
        let mut mobility: Vec<(usize, &str)> = m
            .coordinates
            .iter()
            .map(|c| (c.simbody_index, c.name.as_str()))
            .collect();
        mobility.sort();
        h.insert(
            "simbody_mobility_order".into(),
            json!(mobility.iter().map(|(_, n)| *n).collect::<Vec<_>>()),
        );
        let bodies: Vec<Value> = m
            .bodies
            .iter()
            .skip(1)
            .map(|b| {
                let i = &b.inertia;
                json!({
                    "name": b.name, "mass_kg": b.mass,
                    "mass_center_in_body_m": [b.mass_center.x, b.mass_center.y, b.mass_center.z],
                    "inertia_about_com_in_body_kg_m2": {"xx": i[(0,0)], "yy": i[(1,1)], "zz": i[(2,2)], "xy": i[(0,1)], "xz": i[(0,2)], "yz": i[(1,2)]},
                })
            })
            .collect();
        h.insert("bodies".into(), Value::Array(bodies));
        let joints: Vec<Value> = joints_in_file_order(m)
            .map(|j| {
                json!({
                    "name": j.name, "type": j.kind,
                    "parent_body": m.bodies[j.parent_body].name, "child_body": m.bodies[j.child_body].name,
                    "coordinates": j.coordinates.iter().map(|&c| m.coordinates[c].name.as_str()).collect::<Vec<_>>(),
                })
            })
            .collect();
        h.insert("joints".into(), Value::Array(joints));
        let muscles: Vec<Value> =
            m.paths().map(|(_, f, _)| json!({"name": f.name, "type": f.class, "is_muscle": f.force.is_muscle()})).collect();
        h.insert("muscles".into(), Value::Array(muscles));
        h.insert(
            "inverse_dynamics_includes".into(),
            json!("gravity only (no muscles, no reserve/residual actuators, no external loads)"),
        );
        h
    }

    /// Evaluates one frame and returns its report object.
    pub fn frame(&mut self, f: &FrameInput) -> Value {
        let m = self.model;
        let d = &mut self.data;
        dynamics::update_positions(m, d, f.q);
        dynamics::update_velocities(m, d, f.u);
        dynamics::compute_mass_matrix(m, d);
        dynamics::gravity_force(m, d, &mut self.g);
        dynamics::velocity_force(m, d, &mut self.v);

        let by_coord = |x: &[f64]| -> Value {
            Value::Object(
                m.coordinates
                    .iter()
                    .zip(x)
                    .map(|(c, v)| (c.name.clone(), json!(v)))
                    .collect(),
            )
        };
        let mut out = Map::new();
        out.insert("kinematics_row".into(), json!(f.kinematics_row));
        out.insert("tags".into(), Value::Array(f.tags.clone()));
        out.insert("time_s".into(), json!(f.time_s));
        out.insert("q".into(), by_coord(f.q));
        out.insert("u".into(), by_coord(f.u));
        if let Some(ud) = f.udot {
            out.insert("udot".into(), by_coord(ud));
        }
        let mut bodies = Map::new();
        for (b, body) in m.bodies.iter().enumerate().skip(1) {
            bodies.insert(
                body.name.clone(),
                json!({
                    "origin_in_ground_m": vec3(&d.body_origin[b]),
                    "R_ground_body": mat3(&d.body_rotation[b]),
                    "com_in_ground_m": vec3(&d.body_com[b]),
                }),
            );
        }
        out.insert("bodies".into(), Value::Object(bodies));
        out.insert("total_mass_kg".into(), json!(m.total_mass()));
        let com = center_of_mass::com_position(m, d);
        let vcom = center_of_mass::com_velocity(m, d);
        out.insert(
            "com".into(),
            json!({"position_m": vec3(&com), "velocity_m_per_s": vec3(&vcom)}),
        );
        let n = m.n_coordinates();
        let mm: Vec<Vec<f64>> = (0..n)
            .map(|i| (0..n).map(|j| d.mass_matrix[(i, j)]).collect())
            .collect();
        out.insert("mass_matrix".into(), json!(mm));
        out.insert("gravity_force".into(), by_coord(self.g.as_slice()));
        out.insert("velocity_force".into(), by_coord(self.v.as_slice()));
        if let Some(ud) = f.udot {
            dynamics::inverse_dynamics(m, d, ud, &mut self.tau);
            out.insert("inverse_dynamics".into(), by_coord(self.tau.as_slice()));
        }
        let mut joints = Map::new();
        let mut knees = Map::new();
        for j in joints_in_file_order(m) {
            let (rp, pp) = (d.body_rotation[j.parent_body], d.body_origin[j.parent_body]);
            let rc = d.body_rotation[j.child_body];
            let origin_in_parent = rp.transpose() * (d.body_origin[j.child_body] - pp);
            let r_pc = rp.transpose() * rc;
            joints.insert(
                j.name.clone(),
                json!({
                    "parent_body": m.bodies[j.parent_body].name, "child_body": m.bodies[j.child_body].name,
                    "child_origin_in_parent_m": vec3(&origin_in_parent),
                    "R_parent_child": mat3(&r_pc),
                }),
            );
        }
        // Knees: the joint driven by knee_angle_<side> (its child, the tibia), and any body moved
        // by a coordinate coupled to it (the Rajagopal patella), each relative to the femur, with
        // d(origin)/d(knee angle) along the coupling vector (the patella follows the knee).
        let coupling = CouplingVectors::new(m, f.q);
        for (k, c) in m.coordinates.iter().enumerate() {
            let Some(side) = c.name.strip_prefix("knee_angle_") else {
                continue;
            };
            if side.contains('_') {
                continue;
            }
            let knee_joint = &m.joints[c.joint];
            let femur = knee_joint.parent_body;
            let (rp, pp) = (d.body_rotation[femur], d.body_origin[femur]);
            let direction: Vec<(usize, f64)> = match coupling.of(k) {
                Some(col) => col.to_vec(),
                None => vec![(k, 1.0)],
            };
            let mut e = Map::new();
            for j in joints_in_file_order(m) {
                let moved_by_knee = j
                    .coordinates
                    .iter()
                    .any(|x| direction.iter().any(|(y, _)| x == y));
                if !moved_by_knee || j.parent_body != femur {
                    continue;
                }
                let body = j.child_body;
                let origin_in_parent = rp.transpose() * (d.body_origin[body] - pp);
                let r_pc = rp.transpose() * d.body_rotation[body];
                // d(child origin in parent)/dq: its velocity relative to the parent per unit
                // speed along the coupling vector, in the parent frame.
                let mut v = nalgebra::Vector3::zeros();
                for &(x, w) in &direction {
                    if d.body_coordinates[body].contains(&x) {
                        v += w * crate::dynamics::spatial::point_velocity(
                            &d.motion[x],
                            &d.body_origin[body],
                        );
                    }
                }
                let dv = rp.transpose() * v;
                let child = strip_side(&m.bodies[body].name);
                let parent = strip_side(&m.bodies[femur].name);
                e.insert(
                    format!("{child}_origin_in_{parent}_m"),
                    json!(vec3(&origin_in_parent)),
                );
                e.insert(format!("R_{parent}_{child}"), json!(mat3(&r_pc)));
                e.insert(
                    format!("d_{child}_origin_in_{parent}_d_knee_angle_m_per_rad_fd"),
                    json!(vec3(&dv)),
                );
            }
            if !e.is_empty() {
                knees.insert(format!("knee_{side}"), Value::Object(e));
            }
        }
        out.insert("joints".into(), Value::Object(joints));
        if !knees.is_empty() {
            out.insert("knee".into(), Value::Object(knees));
        }
        let mut muscles = Map::new();
        for (_, fe, path) in m.paths() {
            let geo = path_geometry(
                m,
                d,
                path,
                f.q,
                Some(f.u),
                &mut self.scratch,
                Some(&mut self.gen_force),
            );
            // OpenSim's moment arm: a GeometryPath's comes from MomentArmSolver (along the
            // coupling vector); a FunctionBasedPath's is its own function of the coordinates,
            // couplers ignored (0 on a coupled coordinate it does not list).
            if path.function_based.is_some() {
                self.moment_arm.copy_from_slice(&self.gen_force);
            } else {
                coupling.moment_arms(&self.gen_force, &mut self.moment_arm);
            }
            let listed = |values: &[f64]| {
                let mut map = Map::new();
                for (c, g) in m.coordinates.iter().zip(values) {
                    if g.abs() > MOMENT_ARM_REPORT_THRESHOLD {
                        map.insert(c.name.clone(), json!(g));
                    }
                }
                map
            };
            let ma = listed(&self.moment_arm);
            let gf = listed(&self.gen_force);
            let mut entry = json!({
                "length_m": geo.length,
                "lengthening_speed_m_per_s": geo.lengthening_speed,
                "moment_arm_m": Value::Object(ma),
                "generalized_force_per_unit_tension": Value::Object(gf),
            });
            if !path.wraps.is_empty() {
                let wraps: Vec<Value> = path
                    .wraps
                    .iter()
                    .zip(self.scratch.wraps())
                    .map(|(pw, st)| {
                        let object = &m.wrap_objects[pw.object];
                        let mut w = json!({
                            "path_wrap": pw.name,
                            "wrap_object": object.name,
                            "wrap_body": m.bodies[object.body].name,
                            "active": st.active,
                        });
                        if st.active {
                            w["tangent_point_1_in_wrap_body_m"] = json!(vec3(&st.r1_in_body));
                            w["tangent_point_2_in_wrap_body_m"] = json!(vec3(&st.r2_in_body));
                            w["arc_length_m"] = json!(st.arc_length);
                        }
                        w
                    })
                    .collect();
                entry["path_wraps"] = Value::Array(wraps);
            }
            muscles.insert(fe.name.clone(), entry);
        }
        out.insert("muscles".into(), Value::Object(muscles));
        Value::Object(out)
    }
}

fn joints_in_file_order(m: &Model) -> impl Iterator<Item = &crate::model::Joint> {
    let mut js: Vec<&crate::model::Joint> = m.joints.iter().collect();
    js.sort_by_key(|j| j.file_index);
    js.into_iter()
}

fn strip_side(name: &str) -> &str {
    name.strip_suffix("_r")
        .or_else(|| name.strip_suffix("_l"))
        .unwrap_or(name)
}

fn vec3(v: &nalgebra::Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

fn mat3(r: &nalgebra::Matrix3<f64>) -> [f64; 9] {
    [
        r[(0, 0)],
        r[(0, 1)],
        r[(0, 2)],
        r[(1, 0)],
        r[(1, 1)],
        r[(1, 2)],
        r[(2, 0)],
        r[(2, 1)],
        r[(2, 2)],
    ]
}
