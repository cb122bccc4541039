//! The `iaa` document (layout of the OpenSim reference `iaa.json`), written from the run's
//! results as it is serialized: per frame, ~3,000 numbers (each contributor's accelerations,
//! COM acceleration and constraint reactions) go from the solver's matrices to the writer
//! without an intermediate tree. Everything the document needs beyond the results (the checks,
//! which come after the frames, and each load's point in its body frame) is computed first, in
//! [`IaaDocument::new`]. The bytes are those of the `serde_json::Value` document it replaces
//! (see [`super::json`]).

use nalgebra::Vector3;
use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;

use super::json::{Entries, KeyPlan, Seq};
use crate::analysis::{ContactModel, IaaFrame, SwitchRule};
use crate::commands::iaa::{IaaProblem, IaaRun};
use crate::dynamics::{self, Data};
use crate::error::{Error, InputError};
use crate::model::{Force, ForceElement, Model};
use crate::report::static_optimization::ForcesReport;

/// The `iaa` document of a run: serialize it (it borrows the problem and the run).
pub struct IaaDocument<'a> {
    problem: &'a IaaProblem,
    run: &'a IaaRun,
    udot: &'a [Vec<f64>],
    /// The model's coordinate names as object keys.
    coordinates: KeyPlan,
    /// The contributor names as object keys (the same every frame).
    contributors: KeyPlan,
    /// Per frame, per measured load: its point in the frame of the body it acts on (the
    /// contact point OpenSim uses).
    points_in_body: Vec<Vec<[f64; 3]>>,
    checks: Checks,
    /// The `forces` block (static optimization's estimate), last, when the forces were estimated.
    forces: Option<&'a ForcesReport>,
}

/// The per-coordinate checks over all frames.
struct Checks {
    superposition_max_abs: Vec<f64>,
    max_total: Vec<f64>,
    total_minus_measured_max_abs: Vec<f64>,
    total_minus_measured_sq: Vec<f64>,
    measured_sq: Vec<f64>,
    consistency: Vec<f64>,
    /// None without contact (`null` in the document).
    induced_grf_minus_measured_max_n: Option<f64>,
}

impl<'a> IaaDocument<'a> {
    /// The document of `run` (the results of `problem`), with the `forces` block when given.
    pub fn new(
        problem: &'a IaaProblem,
        run: &'a IaaRun,
        forces: Option<&'a ForcesReport>,
    ) -> Result<Self, Error> {
        let m = &problem.model;
        let k = &problem.kinematics;
        let udot = k.udot.as_deref().ok_or_else(|| {
            Error::from(InputError::new(
                "internal-error",
                "the IAA document needs the accelerations the analysis used",
            ))
        })?;
        let n_frames = problem.rows.len();
        if n_frames == 0
            || [
                run.frames.len(),
                run.loads.len(),
                run.load_norms.len(),
                run.inverse_dynamics.len(),
                run.actuator_generalized_force.len(),
                problem.forces.values.len(),
            ]
            .iter()
            .any(|&l| l != n_frames)
        {
            return Err(InputError::new(
                "internal-error",
                "the IAA run does not have one result per analysed frame",
            )
            .into());
        }
        let n = m.n_coordinates();
        let nc = run.contributors.len();
        let mut c = Checks {
            superposition_max_abs: vec![0.0; n],
            max_total: vec![0.0; n],
            total_minus_measured_max_abs: vec![0.0; n],
            total_minus_measured_sq: vec![0.0; n],
            measured_sq: vec![0.0; n],
            consistency: vec![0.0; n],
            induced_grf_minus_measured_max_n: None,
        };
        let mut grf_sum = 0.0f64;
        let mut points_in_body = Vec::with_capacity(n_frames);
        let mut dd = Data::new(m);
        for (i, &r) in problem.rows.iter().enumerate() {
            let fr = &run.frames[i];
            // the frame's body poses, for the COP in the body frame
            dynamics::update_positions(m, &mut dd, &k.q[r]);
            points_in_body.push(
                run.loads[i]
                    .iter()
                    .map(|l| {
                        v3(&(dd.body_rotation[l.body].transpose()
                            * (l.point - dd.body_origin[l.body])))
                    })
                    .collect(),
            );
            for q in 0..n {
                let total = fr.acc[(q, 0)];
                let parts: f64 = (1..nc).map(|c| fr.acc[(q, c)]).sum();
                c.superposition_max_abs[q] = c.superposition_max_abs[q].max((parts - total).abs());
                c.max_total[q] = c.max_total[q].max(total.abs());
                let dm = total - udot[r][q];
                c.total_minus_measured_max_abs[q] = c.total_minus_measured_max_abs[q].max(dm.abs());
                c.total_minus_measured_sq[q] += dm * dm;
                c.measured_sq[q] += udot[r][q] * udot[r][q];
                c.consistency[q] = c.consistency[q]
                    .max((run.inverse_dynamics[i][q] - run.actuator_generalized_force[i][q]).abs());
            }
            for (fi, foot) in fr.feet.iter().enumerate() {
                if let Some(li) = foot.load {
                    if foot.active {
                        let rt = fr.reaction(0, fi);
                        let g = run.loads[i][li].force;
                        grf_sum = grf_sum.max((Vector3::new(-rt[0], -rt[1], -rt[2]) - g).norm());
                    }
                }
            }
        }
        if problem.settings.model != ContactModel::None {
            c.induced_grf_minus_measured_max_n = Some(grf_sum);
        }
        Ok(IaaDocument {
            problem,
            run,
            udot,
            coordinates: KeyPlan::new(m.coordinates.iter().map(|c| c.name.as_str())),
            contributors: KeyPlan::new(run.contributors.iter().map(String::as_str)),
            points_in_body,
            checks: c,
            forces,
        })
    }
}

#[derive(Serialize)]
struct Generator {
    software: &'static str,
    version: &'static str,
    analysis: &'static str,
}

#[derive(Serialize)]
struct Settings<'a> {
    contact_type: &'a str,
    constraint_bodies: Vec<&'a str>,
    friction_coefficient: f64,
    contact_radius_m: f64,
    #[serde(rename = "force_threshold_N")]
    force_threshold_n: f64,
    switching_rule: &'static str,
    time_range_s: [f64; 2],
    frame_grid: FrameGrid,
    angle_unit_of_files: &'a str,
}

#[derive(Serialize)]
struct FrameGrid {
    source: &'static str,
    n_frames: usize,
}

#[derive(Serialize)]
struct CoordinateEntry<'a> {
    name: &'a str,
    #[serde(rename = "type")]
    kind: &'static str,
    joint: &'a str,
    q_unit: &'static str,
    acc_unit: &'static str,
    induced_position_unit: &'static str,
}

#[derive(Serialize)]
struct ActuatorEntry<'a> {
    name: &'a str,
    class: &'a str,
    optimal_force: Option<f64>,
    kind: &'static str,
}

#[derive(Serialize)]
struct ExternalForce<'a> {
    #[serde(rename = "force_N")]
    force_n: [f64; 3],
    point_ground_m: [f64; 3],
    point_in_body_m: &'a [f64; 3],
    #[serde(rename = "torque_Nm")]
    torque_nm: [f64; 3],
    #[serde(rename = "norm_N")]
    norm_n: f64,
}

#[derive(Serialize)]
struct PerCoordinate {
    superposition_max_abs: f64,
    superposition_max_rel_to_max_total: f64,
    total_minus_measured_max_abs: f64,
    total_minus_measured_rms: f64,
    measured_rms: f64,
    unit: &'static str,
}

#[derive(Serialize)]
struct Summary {
    superposition_max_rel: f64,
    #[serde(rename = "induced_grf_minus_measured_max_N")]
    induced_grf_minus_measured_max_n: Option<f64>,
}

#[derive(Serialize)]
struct InverseDynamicsNote {
    method: &'static str,
    units: &'static str,
}

fn constraint_name(body: &str) -> String {
    if body.ends_with("_r") {
        "right_foot_contact".into()
    } else if body.ends_with("_l") {
        "left_foot_contact".into()
    } else {
        format!("{body}_contact")
    }
}

fn actuator_kind(f: &ForceElement, joint_moments: bool) -> &'static str {
    match f.force {
        Force::CoordinateActuator { .. } if joint_moments => "joint_moment",
        _ => f.actuator_kind().unwrap_or("passive"),
    }
}

fn unit_of(rotational: bool, rot: &'static str, trans: &'static str) -> &'static str {
    if rotational {
        rot
    } else {
        trans
    }
}

/// Column `c` of a (column-major) result matrix: a contiguous slice.
fn column(x: &nalgebra::DMatrix<f64>, c: usize) -> &[f64] {
    let rows = x.nrows();
    &x.as_slice()[c * rows..(c + 1) * rows]
}

fn v3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

impl Serialize for IaaDocument<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let p = self.problem;
        let m = &p.model;
        let k = &p.kinematics;
        let st = &p.settings;
        let body_name = |b: usize| m.bodies[b].name.as_str();
        let mut doc = s.serialize_map(None)?;
        doc.serialize_entry(
            "generator",
            &Generator {
                software: "gaitdecomp",
                version: env!("CARGO_PKG_VERSION"),
                analysis: "induced accelerations",
            },
        )?;
        doc.serialize_entry(
            "variant",
            if p.joint_moments {
                "joint_moments"
            } else {
                "pathactuator"
            },
        )?;
        let t = |i: usize| k.time[p.rows[i]];
        let nf = p.rows.len();
        doc.serialize_entry(
            "settings",
            &Settings {
                contact_type: st.model.as_str(),
                constraint_bodies: st.bodies.iter().map(|&b| body_name(b)).collect(),
                friction_coefficient: st.friction_coefficient,
                contact_radius_m: st.contact_radius,
                force_threshold_n: st.force_threshold,
                switching_rule: match st.rule {
                    SwitchRule::ForceNorm => "|F| > force_threshold (3-D norm of the foot's measured force, GCVSpline of the load file at the frame time)",
                    SwitchRule::VerticalForce => "F_y > force_threshold (vertical component of the foot's measured force)",
                },
                time_range_s: [t(0), t(nf.saturating_sub(1))],
                frame_grid: FrameGrid {
                    source: "kinematics rows",
                    n_frames: nf,
                },
                angle_unit_of_files: k.angle_unit.unit.as_str(),
            },
        )?;
        doc.serialize_entry(
            "coordinates",
            &Seq {
                len: m.coordinates.len(),
                item: |i: usize| {
                    let c = &m.coordinates[i];
                    let rot = c.is_rotational;
                    CoordinateEntry {
                        name: &c.name,
                        kind: unit_of(rot, "rotational", "translational"),
                        joint: &m.joints[c.joint].name,
                        q_unit: unit_of(rot, "rad", "m"),
                        acc_unit: unit_of(rot, "rad/s^2", "m/s^2"),
                        induced_position_unit: unit_of(rot, "deg", "m"),
                    }
                },
            },
        )?;
        doc.serialize_entry("contributors", &self.run.contributors)?;
        doc.serialize_entry(
            "actuators",
            &Seq {
                len: p.forces.actuators.len(),
                item: |i: usize| {
                    let f = &m.forces[p.forces.actuators[i]];
                    ActuatorEntry {
                        name: &f.name,
                        class: &f.class,
                        optimal_force: f.force.optimal_force(),
                        kind: actuator_kind(f, p.joint_moments),
                    }
                },
            },
        )?;
        let mut labels = Vec::with_capacity(6 * st.bodies.len());
        for &b in &st.bodies {
            for c in ["Fx", "Fy", "Fz", "Mx", "My", "Mz"] {
                labels.push(format!(
                    "{}_{}_{c}",
                    constraint_name(body_name(b)),
                    body_name(b)
                ));
            }
        }
        doc.serialize_entry("constraint_reaction_components", &labels)?;
        doc.serialize_entry(
            "frames",
            &Seq {
                len: nf,
                item: |i: usize| Frame { doc: self, i },
            },
        )?;
        doc.serialize_entry("checks", &CheckBlock(self))?;
        if p.joint_moments {
            doc.serialize_entry(
                "inverse_dynamics",
                &InverseDynamicsNote {
                    method: "M(q) udot - G(q) - V(q,u) - sum J^T F_measured (external loads at the frame times)",
                    units: "N m for rotational coordinates, N for translational",
                },
            )?;
        }
        doc.serialize_entry("warnings", &p.warnings)?;
        if let Some(f) = self.forces {
            doc.serialize_entry("forces", f)?;
        }
        doc.end()
    }
}

/// Frame `i` of the document.
struct Frame<'d, 'a> {
    doc: &'d IaaDocument<'a>,
    i: usize,
}

impl Serialize for Frame<'_, '_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let d = self.doc;
        let p = d.problem;
        let m = &p.model;
        let k = &p.kinematics;
        let i = self.i;
        let r = p.rows[i];
        let fr: &IaaFrame = &d.run.frames[i];
        let body_name = |b: usize| m.bodies[b].name.as_str();
        let mut f = s.serialize_map(None)?;
        f.serialize_entry("time_s", &k.time[r])?;
        f.serialize_entry("kinematics_row", &r)?;
        let feet = KeyPlan::new(fr.feet.iter().map(|foot| body_name(foot.body)));
        f.serialize_entry(
            "contact_active",
            &Entries {
                plan: &feet,
                key: |j: usize| body_name(fr.feet[j].body),
                value: |j: usize| fr.feet[j].active,
            },
        )?;
        let equations: Vec<KeyPlan> = fr
            .feet
            .iter()
            .map(|foot| KeyPlan::new(foot.equations.iter().map(|(e, _)| e.name())))
            .collect();
        f.serialize_entry(
            "constraint_equations",
            &Entries {
                plan: &feet,
                key: |j: usize| body_name(fr.feet[j].body),
                value: |j: usize| Entries {
                    plan: &equations[j],
                    key: move |e: usize| fr.feet[j].equations[e].0.name(),
                    value: move |e: usize| fr.feet[j].equations[e].1,
                },
            },
        )?;
        f.serialize_entry("n_constraint_multipliers", &fr.n_multipliers)?;
        let loads = &d.run.loads[i];
        let load_plan = KeyPlan::new(loads.iter().map(|l| body_name(l.body)));
        f.serialize_entry(
            "external_force",
            &Entries {
                plan: &load_plan,
                key: |j: usize| body_name(loads[j].body),
                value: |j: usize| {
                    let l = &loads[j];
                    ExternalForce {
                        force_n: v3(&l.force),
                        point_ground_m: v3(&l.point),
                        point_in_body_m: &d.points_in_body[i][j],
                        torque_nm: v3(&l.torque),
                        norm_n: d.run.load_norms[i][j],
                    }
                },
            },
        )?;
        f.serialize_entry("q", &k.q[r])?;
        f.serialize_entry("u", &k.u[r])?;
        f.serialize_entry("udot_measured", &d.udot[r])?;
        f.serialize_entry("actuator_force", &p.forces.values[i])?;
        let names = &d.run.contributors;
        f.serialize_entry(
            "acc",
            &Entries {
                plan: &d.contributors,
                key: |c: usize| names[c].as_str(),
                value: |c: usize| column(&fr.acc, c),
            },
        )?;
        f.serialize_entry(
            "com_acc",
            &Entries {
                plan: &d.contributors,
                key: |c: usize| names[c].as_str(),
                value: |c: usize| v3(&fr.com_acc[c]),
            },
        )?;
        f.serialize_entry(
            "constraint_reactions",
            &Entries {
                plan: &d.contributors,
                key: |c: usize| names[c].as_str(),
                value: |c: usize| column(&fr.reactions, c),
            },
        )?;
        if p.joint_moments {
            f.serialize_entry("inverse_dynamics", d.run.inverse_dynamics[i].as_slice())?;
        }
        f.end()
    }
}

/// The `checks` block.
struct CheckBlock<'d, 'a>(&'d IaaDocument<'a>);

impl Serialize for CheckBlock<'_, '_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let d = self.0;
        let m: &Model = &d.problem.model;
        let c = &d.checks;
        let nf = d.problem.rows.len() as f64;
        let name = |q: usize| m.coordinates[q].name.as_str();
        let mut b = s.serialize_map(Some(4))?;
        b.serialize_entry(
            "per_coordinate",
            &Entries {
                plan: &d.coordinates,
                key: name,
                value: |q: usize| PerCoordinate {
                    superposition_max_abs: c.superposition_max_abs[q],
                    superposition_max_rel_to_max_total: if c.max_total[q] > 0.0 {
                        c.superposition_max_abs[q] / c.max_total[q]
                    } else {
                        0.0
                    },
                    total_minus_measured_max_abs: c.total_minus_measured_max_abs[q],
                    total_minus_measured_rms: (c.total_minus_measured_sq[q] / nf).sqrt(),
                    measured_rms: (c.measured_sq[q] / nf).sqrt(),
                    unit: unit_of(m.coordinates[q].is_rotational, "rad/s^2", "m/s^2"),
                },
            },
        )?;
        b.serialize_entry(
            "summary",
            &Summary {
                superposition_max_rel: c
                    .superposition_max_abs
                    .iter()
                    .zip(&c.max_total)
                    .map(|(s, t)| s / t.max(1.0))
                    .fold(0.0, f64::max),
                induced_grf_minus_measured_max_n: c.induced_grf_minus_measured_max_n,
            },
        )?;
        b.serialize_entry("note", "superposition = sum(all contributors but total) - total; total_minus_measured = IAA total - measured udot; induced_grf_minus_measured = |-(total constraint reaction force) - measured GRF| on constrained feet")?;
        b.serialize_entry("dynamic_consistency_of_inputs", &Consistency(d))?;
        b.end()
    }
}

struct Consistency<'d, 'a>(&'d IaaDocument<'a>);

impl Serialize for Consistency<'_, '_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let d = self.0;
        let m = &d.problem.model;
        let mut b = s.serialize_map(Some(3))?;
        b.serialize_entry("definition", "tau_required - tau_actuators per coordinate, max over frames: tau_required = inverse dynamics with the measured external loads and gravity; tau_actuators = generalized force of the input actuator forces")?;
        b.serialize_entry("unit", "N m (rotational), N (translational)")?;
        b.serialize_entry(
            "max_abs",
            &Entries {
                plan: &d.coordinates,
                key: |q: usize| m.coordinates[q].name.as_str(),
                value: |q: usize| d.checks.consistency[q],
            },
        )?;
        b.end()
    }
}
