//! The `evaluate` report: model primitives at chosen frames, in the layout of OpenSim-generated
//! reference files (`primitives.json`), so anyone can diff our numbers against OpenSim's.
//!
//! Dynamics here are gravity only (no muscles, actuators or external loads), as in the reference.

use nalgebra::DVector;
use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;

use super::json::{Entries, KeyPlan, Pairs, Seq};
use crate::dynamics::{self, center_of_mass, Data};
use crate::geometry::{path_geometry, CouplingVectors, PathScratch};
use crate::model::Model;

/// Moment arms at or below this magnitude (m) are left out, as in the reference layout.
pub const MOMENT_ARM_REPORT_THRESHOLD: f64 = 1e-9;

/// One frame to evaluate.
pub struct FrameInput<'a> {
    pub kinematics_row: usize,
    pub time_s: f64,
    pub tags: Vec<Tag>,
    /// CoordinateSet order, SI (rad, m).
    pub q: &'a [f64],
    pub u: &'a [f64],
    pub udot: Option<&'a [f64]>,
}

/// Why a frame was chosen (`tags` of a frame).
#[derive(Debug, Clone, Serialize)]
pub struct Tag {
    pub tag: &'static str,
    pub requested_time_s: f64,
    pub frame_minus_requested_s: f64,
}

/// One frame's primitives, in model order; [`FrameView`] writes them with the model's names.
#[derive(Debug, Clone)]
pub struct FramePrimitives {
    kinematics_row: usize,
    tags: Vec<Tag>,
    time_s: f64,
    q: Vec<f64>,
    u: Vec<f64>,
    udot: Option<Vec<f64>>,
    /// Every body but ground, in body order.
    bodies: Vec<BodyPose>,
    com_position: [f64; 3],
    com_velocity: [f64; 3],
    /// n × n, row after row.
    mass_matrix: Vec<f64>,
    gravity_force: Vec<f64>,
    velocity_force: Vec<f64>,
    inverse_dynamics: Option<Vec<f64>>,
    /// In file order.
    joints: Vec<JointPose>,
    /// `knee_<side>` and its entries.
    knees: Vec<(String, KneeEntries)>,
    /// In the order of `Model::paths`.
    muscles: Vec<MusclePrimitives>,
}

/// A knee's entries by name: each a 3-vector or a row-major 3 × 3 matrix.
type KneeEntries = Vec<(String, Vec<f64>)>;

#[derive(Debug, Clone, Serialize)]
struct BodyPose {
    origin_in_ground_m: [f64; 3],
    #[serde(rename = "R_ground_body")]
    r_ground_body: [f64; 9],
    com_in_ground_m: [f64; 3],
}

#[derive(Debug, Clone)]
struct JointPose {
    parent_body: usize,
    child_body: usize,
    child_origin_in_parent_m: [f64; 3],
    r_parent_child: [f64; 9],
}

#[derive(Debug, Clone)]
struct MusclePrimitives {
    length_m: f64,
    lengthening_speed_m_per_s: f64,
    /// (coordinate, value) above [`MOMENT_ARM_REPORT_THRESHOLD`].
    moment_arm_m: Vec<(usize, f64)>,
    generalized_force_per_unit_tension: Vec<(usize, f64)>,
    /// None without PathWraps.
    path_wraps: Option<Vec<WrapState>>,
}

#[derive(Debug, Clone)]
struct WrapState {
    path_wrap: String,
    wrap_object: String,
    wrap_body: String,
    /// The tangent points and the arc length, when the path wraps.
    active: Option<([f64; 3], [f64; 3], f64)>,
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
    pub fn header(&self) -> Header<'m> {
        Header(self.model)
    }

    /// Evaluates one frame.
    pub fn frame(&mut self, f: &FrameInput) -> FramePrimitives {
        let m = self.model;
        let d = &mut self.data;
        dynamics::update_positions(m, d, f.q);
        dynamics::update_velocities(m, d, f.u);
        dynamics::compute_mass_matrix(m, d);
        dynamics::gravity_force(m, d, &mut self.g);
        dynamics::velocity_force(m, d, &mut self.v);

        let bodies = (1..m.bodies.len())
            .map(|b| BodyPose {
                origin_in_ground_m: vec3(&d.body_origin[b]),
                r_ground_body: mat3(&d.body_rotation[b]),
                com_in_ground_m: vec3(&d.body_com[b]),
            })
            .collect();
        let com = center_of_mass::com_position(m, d);
        let vcom = center_of_mass::com_velocity(m, d);
        let n = m.n_coordinates();
        let mut mass_matrix = Vec::with_capacity(n * n);
        for i in 0..n {
            for j in 0..n {
                mass_matrix.push(d.mass_matrix[(i, j)]);
            }
        }
        let inverse_dynamics = f.udot.map(|ud| {
            dynamics::inverse_dynamics(m, d, ud, &mut self.tau);
            self.tau.as_slice().to_vec()
        });
        let joints = joints_in_file_order(m)
            .map(|j| {
                let (rp, pp) = (d.body_rotation[j.parent_body], d.body_origin[j.parent_body]);
                let rc = d.body_rotation[j.child_body];
                let origin_in_parent = rp.transpose() * (d.body_origin[j.child_body] - pp);
                let r_pc = rp.transpose() * rc;
                JointPose {
                    parent_body: j.parent_body,
                    child_body: j.child_body,
                    child_origin_in_parent_m: vec3(&origin_in_parent),
                    r_parent_child: mat3(&r_pc),
                }
            })
            .collect();
        // Knees: the joint driven by knee_angle_<side> (its child, the tibia), and any body moved
        // by a coordinate coupled to it (the Rajagopal patella), each relative to the femur, with
        // d(origin)/d(knee angle) along the coupling vector (the patella follows the knee).
        let coupling = CouplingVectors::new(m, f.q);
        let mut knees = Vec::new();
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
            let mut e: Vec<(String, Vec<f64>)> = Vec::new();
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
                e.push((
                    format!("{child}_origin_in_{parent}_m"),
                    vec3(&origin_in_parent).to_vec(),
                ));
                e.push((format!("R_{parent}_{child}"), mat3(&r_pc).to_vec()));
                e.push((
                    format!("d_{child}_origin_in_{parent}_d_knee_angle_m_per_rad_fd"),
                    vec3(&dv).to_vec(),
                ));
            }
            if !e.is_empty() {
                knees.push((format!("knee_{side}"), e));
            }
        }
        let mut muscles = Vec::new();
        for (_, _, path) in m.paths() {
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
            let listed = |values: &[f64]| -> Vec<(usize, f64)> {
                values
                    .iter()
                    .enumerate()
                    .filter(|(_, g)| g.abs() > MOMENT_ARM_REPORT_THRESHOLD)
                    .map(|(c, &g)| (c, g))
                    .collect()
            };
            let path_wraps = (!path.wraps.is_empty()).then(|| {
                path.wraps
                    .iter()
                    .zip(self.scratch.wraps())
                    .map(|(pw, st)| {
                        let object = &m.wrap_objects[pw.object];
                        WrapState {
                            path_wrap: pw.name.clone(),
                            wrap_object: object.name.clone(),
                            wrap_body: m.bodies[object.body].name.clone(),
                            active: st.active.then(|| {
                                (vec3(&st.r1_in_body), vec3(&st.r2_in_body), st.arc_length)
                            }),
                        }
                    })
                    .collect()
            });
            muscles.push(MusclePrimitives {
                length_m: geo.length,
                lengthening_speed_m_per_s: geo.lengthening_speed,
                moment_arm_m: listed(&self.moment_arm),
                generalized_force_per_unit_tension: listed(&self.gen_force),
                path_wraps,
            });
        }
        FramePrimitives {
            kinematics_row: f.kinematics_row,
            tags: f.tags.clone(),
            time_s: f.time_s,
            q: f.q.to_vec(),
            u: f.u.to_vec(),
            udot: f.udot.map(<[f64]>::to_vec),
            bodies,
            com_position: vec3(&com),
            com_velocity: vec3(&vcom),
            mass_matrix,
            gravity_force: self.g.as_slice().to_vec(),
            velocity_force: self.v.as_slice().to_vec(),
            inverse_dynamics,
            joints,
            knees,
            muscles,
        }
    }
}

/// The model's names as object keys, computed once for every frame of a document.
pub struct Names {
    coordinates: KeyPlan,
    bodies: KeyPlan,
    joints: KeyPlan,
    muscles: KeyPlan,
    /// The joints in file order (indices into `Model::joints`) and the paths' force names.
    joint_order: Vec<usize>,
    muscle_names: Vec<String>,
}

impl Names {
    pub fn new(m: &Model) -> Self {
        let joint_order: Vec<usize> = {
            let mut js: Vec<usize> = (0..m.joints.len()).collect();
            js.sort_by_key(|&j| m.joints[j].file_index);
            js
        };
        let muscle_names: Vec<String> = m.paths().map(|(_, f, _)| f.name.clone()).collect();
        Names {
            coordinates: KeyPlan::new(m.coordinates.iter().map(|c| c.name.as_str())),
            bodies: KeyPlan::new(m.bodies.iter().skip(1).map(|b| b.name.as_str())),
            joints: KeyPlan::new(joint_order.iter().map(|&j| m.joints[j].name.as_str())),
            muscles: KeyPlan::new(muscle_names.iter().map(String::as_str)),
            joint_order,
            muscle_names,
        }
    }
}

/// The model description of the report: [`Header::write_entries`] writes its entries into the
/// document's object.
pub struct Header<'m>(pub &'m Model);

#[derive(Serialize)]
struct Units {
    time: &'static str,
    rotational_coordinate: &'static str,
    translational_coordinate: &'static str,
    rotational_speed: &'static str,
    translational_speed: &'static str,
    rotational_acceleration: &'static str,
    translational_acceleration: &'static str,
    length: &'static str,
    mass: &'static str,
    generalized_force: &'static str,
    mass_matrix: &'static str,
    moment_arm: &'static str,
}

#[derive(Serialize)]
struct CoordinateDescription<'a> {
    name: &'a str,
    joint: &'a str,
    #[serde(rename = "type")]
    kind: &'static str,
    opensim_motion_type: &'a str,
    locked: bool,
    clamped: bool,
    range: [f64; 2],
    default_value: f64,
    simbody_q_index: usize,
    simbody_u_index: usize,
}

#[derive(Serialize)]
struct Inertia {
    xx: f64,
    yy: f64,
    zz: f64,
    xy: f64,
    xz: f64,
    yz: f64,
}

#[derive(Serialize)]
struct BodyDescription<'a> {
    name: &'a str,
    mass_kg: f64,
    mass_center_in_body_m: [f64; 3],
    inertia_about_com_in_body_kg_m2: Inertia,
}

#[derive(Serialize)]
struct JointDescription<'a> {
    name: &'a str,
    #[serde(rename = "type")]
    kind: &'a str,
    parent_body: &'a str,
    child_body: &'a str,
    coordinates: Vec<&'a str>,
}

#[derive(Serialize)]
struct MuscleDescription<'a> {
    name: &'a str,
    #[serde(rename = "type")]
    kind: &'a str,
    is_muscle: bool,
}

impl Header<'_> {
    pub fn model_name(&self) -> &str {
        &self.0.name
    }

    /// Every entry but `model_name` (which documents place themselves), in the reference's order.
    pub fn write_entries<M: SerializeMap>(&self, h: &mut M) -> Result<(), M::Error> {
        let m = self.0;
        h.serialize_entry(
            "units",
            &Units {
                time: "s",
                rotational_coordinate: "rad",
                translational_coordinate: "m",
                rotational_speed: "rad/s",
                translational_speed: "m/s",
                rotational_acceleration: "rad/s^2",
                translational_acceleration: "m/s^2",
                length: "m",
                mass: "kg",
                generalized_force:
                    "N*m for rotational coordinates, N for translational coordinates",
                mass_matrix: "kg*m^2 (rot-rot), kg*m (rot-trans), kg (trans-trans)",
                moment_arm: "m for rotational coordinates (dimensionless for translational ones)",
            },
        )?;
        h.serialize_entry("gravity_m_per_s2", &[m.gravity.x, m.gravity.y, m.gravity.z])?;
        h.serialize_entry("total_mass_kg", &m.total_mass())?;
        h.serialize_entry(
            "coordinates",
            &Seq {
                len: m.coordinates.len(),
                item: |i: usize| {
                    let c = &m.coordinates[i];
                    CoordinateDescription {
                        name: &c.name,
                        joint: &m.joints[c.joint].name,
                        kind: if c.is_rotational {
                            "rotational"
                        } else {
                            "translational"
                        },
                        opensim_motion_type: c.motion_type.as_str(),
                        locked: c.locked,
                        clamped: c.clamped,
                        range: c.range,
                        default_value: c.default_value,
                        simbody_q_index: c.simbody_index,
                        simbody_u_index: c.simbody_index,
                    }
                },
            },
        )?;
        let mut mobility: Vec<(usize, &str)> = m
            .coordinates
            .iter()
            .map(|c| (c.simbody_index, c.name.as_str()))
            .collect();
        mobility.sort();
        h.serialize_entry(
            "simbody_mobility_order",
            &mobility.iter().map(|(_, n)| *n).collect::<Vec<_>>(),
        )?;
        h.serialize_entry(
            "bodies",
            &Seq {
                len: m.bodies.len().saturating_sub(1),
                item: |i: usize| {
                    let b = &m.bodies[i + 1];
                    let j = &b.inertia;
                    BodyDescription {
                        name: &b.name,
                        mass_kg: b.mass,
                        mass_center_in_body_m: [b.mass_center.x, b.mass_center.y, b.mass_center.z],
                        inertia_about_com_in_body_kg_m2: Inertia {
                            xx: j[(0, 0)],
                            yy: j[(1, 1)],
                            zz: j[(2, 2)],
                            xy: j[(0, 1)],
                            xz: j[(0, 2)],
                            yz: j[(1, 2)],
                        },
                    }
                },
            },
        )?;
        let joints: Vec<JointDescription> = joints_in_file_order(m)
            .map(|j| JointDescription {
                name: &j.name,
                kind: &j.kind,
                parent_body: &m.bodies[j.parent_body].name,
                child_body: &m.bodies[j.child_body].name,
                coordinates: j
                    .coordinates
                    .iter()
                    .map(|&c| m.coordinates[c].name.as_str())
                    .collect(),
            })
            .collect();
        h.serialize_entry("joints", &joints)?;
        let muscles: Vec<MuscleDescription> = m
            .paths()
            .map(|(_, f, _)| MuscleDescription {
                name: &f.name,
                kind: &f.class,
                is_muscle: f.force.is_muscle(),
            })
            .collect();
        h.serialize_entry("muscles", &muscles)?;
        h.serialize_entry(
            "inverse_dynamics_includes",
            "gravity only (no muscles, no reserve/residual actuators, no external loads)",
        )
    }
}

/// A frame written with the model's names.
pub struct FrameView<'a> {
    pub model: &'a Model,
    pub names: &'a Names,
    pub frame: &'a FramePrimitives,
}

#[derive(Serialize)]
struct Com {
    position_m: [f64; 3],
    velocity_m_per_s: [f64; 3],
}

#[derive(Serialize)]
struct JointEntry<'a> {
    parent_body: &'a str,
    child_body: &'a str,
    child_origin_in_parent_m: [f64; 3],
    #[serde(rename = "R_parent_child")]
    r_parent_child: [f64; 9],
}

#[derive(Serialize)]
struct WrapEntry<'a> {
    path_wrap: &'a str,
    wrap_object: &'a str,
    wrap_body: &'a str,
    active: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    tangent_point_1_in_wrap_body_m: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    tangent_point_2_in_wrap_body_m: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    arc_length_m: Option<f64>,
}

struct MuscleEntry<'a> {
    model: &'a Model,
    muscle: &'a MusclePrimitives,
}

impl Serialize for MuscleEntry<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mp = self.muscle;
        let named = |values: &[(usize, f64)]| -> Vec<(&str, f64)> {
            values
                .iter()
                .map(|&(c, g)| (self.model.coordinates[c].name.as_str(), g))
                .collect()
        };
        let mut e = s.serialize_map(None)?;
        e.serialize_entry("length_m", &mp.length_m)?;
        e.serialize_entry("lengthening_speed_m_per_s", &mp.lengthening_speed_m_per_s)?;
        e.serialize_entry("moment_arm_m", &Pairs(&named(&mp.moment_arm_m)))?;
        e.serialize_entry(
            "generalized_force_per_unit_tension",
            &Pairs(&named(&mp.generalized_force_per_unit_tension)),
        )?;
        if let Some(wraps) = &mp.path_wraps {
            let entries: Vec<WrapEntry> = wraps
                .iter()
                .map(|w| WrapEntry {
                    path_wrap: &w.path_wrap,
                    wrap_object: &w.wrap_object,
                    wrap_body: &w.wrap_body,
                    active: w.active.is_some(),
                    tangent_point_1_in_wrap_body_m: w.active.map(|a| a.0),
                    tangent_point_2_in_wrap_body_m: w.active.map(|a| a.1),
                    arc_length_m: w.active.map(|a| a.2),
                })
                .collect();
            e.serialize_entry("path_wraps", &entries)?;
        }
        e.end()
    }
}

/// `{coordinate name: value}` in CoordinateSet order.
fn by_coordinate<'a>(m: &'a Model, plan: &'a KeyPlan, x: &'a [f64]) -> impl Serialize + 'a {
    Entries {
        plan,
        key: move |i: usize| m.coordinates[i].name.as_str(),
        value: move |i: usize| x[i],
    }
}

impl<'a> Serialize for FrameView<'a> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let (m, names, f) = (self.model, self.names, self.frame);
        let by_coord = |x: &'a [f64]| by_coordinate(m, &names.coordinates, x);
        let mut out = s.serialize_map(None)?;
        out.serialize_entry("kinematics_row", &f.kinematics_row)?;
        out.serialize_entry("tags", &f.tags)?;
        out.serialize_entry("time_s", &f.time_s)?;
        out.serialize_entry("q", &by_coord(&f.q))?;
        out.serialize_entry("u", &by_coord(&f.u))?;
        if let Some(ud) = &f.udot {
            out.serialize_entry("udot", &by_coord(ud))?;
        }
        out.serialize_entry(
            "bodies",
            &Entries {
                plan: &names.bodies,
                key: |i: usize| m.bodies[i + 1].name.as_str(),
                value: |i: usize| &f.bodies[i],
            },
        )?;
        out.serialize_entry("total_mass_kg", &m.total_mass())?;
        out.serialize_entry(
            "com",
            &Com {
                position_m: f.com_position,
                velocity_m_per_s: f.com_velocity,
            },
        )?;
        let n = m.n_coordinates();
        out.serialize_entry(
            "mass_matrix",
            &Seq {
                len: n,
                item: |i: usize| &f.mass_matrix[i * n..(i + 1) * n],
            },
        )?;
        out.serialize_entry("gravity_force", &by_coord(&f.gravity_force))?;
        out.serialize_entry("velocity_force", &by_coord(&f.velocity_force))?;
        if let Some(tau) = &f.inverse_dynamics {
            out.serialize_entry("inverse_dynamics", &by_coord(tau))?;
        }
        out.serialize_entry(
            "joints",
            &Entries {
                plan: &names.joints,
                key: |i: usize| m.joints[names.joint_order[i]].name.as_str(),
                value: |i: usize| {
                    let j = &f.joints[i];
                    JointEntry {
                        parent_body: &m.bodies[j.parent_body].name,
                        child_body: &m.bodies[j.child_body].name,
                        child_origin_in_parent_m: j.child_origin_in_parent_m,
                        r_parent_child: j.r_parent_child,
                    }
                },
            },
        )?;
        if !f.knees.is_empty() {
            let knees: Vec<(&str, Pairs<String, Vec<f64>>)> = f
                .knees
                .iter()
                .map(|(k, e)| (k.as_str(), Pairs(e.as_slice())))
                .collect();
            out.serialize_entry("knee", &Pairs(&knees))?;
        }
        out.serialize_entry(
            "muscles",
            &Entries {
                plan: &names.muscles,
                key: |i: usize| names.muscle_names[i].as_str(),
                value: |i: usize| MuscleEntry {
                    model: m,
                    muscle: &f.muscles[i],
                },
            },
        )?;
        out.end()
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
