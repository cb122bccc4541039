//! Joints into mobilizers: a CustomJoint's SpatialTransform or a fixed-axis joint's axes into
//! Simbody's FunctionBased mobilizer, its coordinates, and the joints put in mobility order.

use std::collections::HashMap;

use nalgebra::Vector3;
use roxmltree::Node;

use super::Loader;
use crate::model::error::ModelError;
use crate::model::function::Function;
use crate::model::types::{Coordinate, Joint, Mobilizer, MobilizerAxis, MotionType};
use crate::model::xml;

use crate::model::error::ModelErrorKind::{Invalid, MissingReference, Unsupported};

/// Joint classes refused (for now) with a reason.
const UNSUPPORTED_JOINTS: &[(&str, &str)] = &[
    (
        "BallJoint",
        "its generalized speeds are angular velocities (u ≠ q̇), not supported yet",
    ),
    (
        "FreeJoint",
        "its generalized speeds are angular velocities (u ≠ q̇), not supported yet",
    ),
    ("EllipsoidJoint", "not supported yet"),
    ("ScapulothoracicJoint", "not supported yet"),
    ("ConstantCurvatureJoint", "not supported yet"),
];

impl Loader {
    pub(super) fn coordinate_by_path(&self, node: Node, path: &str) -> Result<usize, ModelError> {
        let name = path.trim().rsplit('/').next().unwrap_or("");
        self.coordinate_index.get(name).copied().ok_or_else(|| {
            ModelError::at(
                MissingReference,
                node,
                format!("coordinate '{}' is not in the model", path.trim()),
            )
        })
    }

    /// One joint: its frames, mobilizer and coordinates (not yet given Simbody indices).
    pub(super) fn joint(
        &mut self,
        j: Node,
        file_index: usize,
        first_coord: usize,
    ) -> Result<(Joint, Vec<Coordinate>), ModelError> {
        let kind = j.tag_name().name().to_string();
        let name = xml::name(j).to_string();
        if let Some((_, why)) = UNSUPPORTED_JOINTS.iter().find(|(k, _)| *k == kind) {
            return Err(ModelError::at(Unsupported, j, format!("{kind}: {why}"))
                .with_hint("express the joint as a CustomJoint (body-fixed rotations) if the analysis allows it"));
        }
        let jpath = format!("/jointset/{name}");
        if xml::child_bool_or(j, "reverse", false)? {
            return Err(ModelError::at(
                Unsupported,
                j,
                "reversed joints are not supported",
            ));
        }
        let parent = self.frame_from_socket(j, "socket_parent_frame", &jpath)?;
        let child = self.frame_from_socket(j, "socket_child_frame", &jpath)?;
        if child.body == 0 {
            return Err(ModelError::at(
                Unsupported,
                j,
                "a joint whose child is ground (a reversed tree) is not supported",
            ));
        }
        if parent.body == child.body {
            return Err(ModelError::at(
                Invalid,
                j,
                "parent and child frames are on the same body",
            ));
        }
        if let Some(prev) = self.bodies[child.body].joint {
            let _ = prev;
            return Err(ModelError::at(
                Unsupported,
                j,
                format!(
                    "body '{}' is the child of two joints (a closed loop)",
                    self.bodies[child.body].name
                ),
            ));
        }

        // Coordinates as written in <coordinates>.
        let mut written: Vec<(Node, String)> = Vec::new();
        if let Some(cs) = xml::child(j, "coordinates") {
            for c in xml::elements(cs) {
                if c.tag_name().name() != "Coordinate" {
                    return Err(ModelError::at(Invalid, c, "expected <Coordinate>"));
                }
                written.push((c, xml::name(c).to_string()));
            }
        }

        let (mobilizer, order) = match kind.as_str() {
            "CustomJoint" => custom_mobilizer(j, &written)?,
            "PinJoint" => simple_mobilizer(j, &written, &[(0, Vector3::z(), true)])?,
            "SliderJoint" => simple_mobilizer(j, &written, &[(0, Vector3::x(), false)])?,
            "UniversalJoint" => simple_mobilizer(j, &written, &[(0, Vector3::x(), true), (1, Vector3::y(), true)])?,
            "GimbalJoint" => simple_mobilizer(j, &written, &[(0, Vector3::x(), true), (1, Vector3::y(), true), (2, Vector3::z(), true)])?,
            "PlanarJoint" => simple_mobilizer(j, &written, &[(0, Vector3::z(), true), (1, Vector3::x(), false), (2, Vector3::y(), false)])?,
            "WeldJoint" => simple_mobilizer(j, &written, &[])?,
            other => {
                return Err(ModelError::at(Unsupported, j, format!("joint type {other} is not supported"))
                    .with_hint("supported: CustomJoint, PinJoint, SliderJoint, UniversalJoint, GimbalJoint, PlanarJoint, WeldJoint"))
            }
        };

        let joint_index_placeholder = file_index; // replaced after ordering
        let mut coords = Vec::new();
        for (local, cname) in order.iter().enumerate() {
            let node = written.iter().find(|(_, n)| n == cname).map(|(n, _)| *n);
            coords.push(coordinate(
                node,
                j,
                cname,
                joint_index_placeholder,
                local,
                &mobilizer,
            )?);
        }
        let coordinates = (first_coord..first_coord + coords.len()).collect();
        self.bodies[child.body].joint = Some(file_index);
        Ok((
            Joint {
                name,
                kind,
                parent_body: parent.body,
                child_body: child.body,
                parent_offset: parent.in_body,
                child_offset: child.in_body,
                mobilizer,
                coordinates,
                file_index,
            },
            coords,
        ))
    }

    /// Sorts joints into mobility order (tree level, then JointSet order), checks the tree, and
    /// fixes up coordinate → joint links and Simbody indices.
    pub(super) fn order_joints(
        &mut self,
        m: Node,
        joints: Vec<Joint>,
        coordinates: &mut [Coordinate],
    ) -> Result<Vec<Joint>, ModelError> {
        let nb = self.bodies.len();
        for (i, b) in self.bodies.iter().enumerate().skip(1) {
            if b.joint.is_none() {
                return Err(ModelError::at(
                    MissingReference,
                    m,
                    format!("body '{}' is not connected by any joint", b.name),
                )
                .with_hint("every body needs exactly one joint that connects it towards ground"));
            }
            let _ = i;
        }
        // level of each body
        let mut level = vec![usize::MAX; nb];
        level[0] = 0;
        let by_child: HashMap<usize, &Joint> = joints.iter().map(|j| (j.child_body, j)).collect();
        for b in 1..nb {
            let mut chain = vec![b];
            let mut cur = b;
            while level[cur] == usize::MAX {
                let j = by_child[&cur];
                cur = j.parent_body;
                if chain.contains(&cur) {
                    return Err(ModelError::at(
                        Invalid,
                        m,
                        format!(
                            "joints form a loop through body '{}'",
                            self.bodies[cur].name
                        ),
                    ));
                }
                chain.push(cur);
            }
            let mut l = level[cur];
            for &c in chain.iter().rev().skip(1) {
                l += 1;
                level[c] = l;
            }
        }
        let mut order: Vec<usize> = (0..joints.len()).collect();
        order.sort_by_key(|&i| (level[joints[i].child_body], joints[i].file_index));
        let mut sorted = Vec::with_capacity(joints.len());
        let mut simbody = 0;
        for (new_idx, &old) in order.iter().enumerate() {
            let j = joints[old].clone();
            for &c in &j.coordinates {
                coordinates[c].joint = new_idx;
                coordinates[c].simbody_index = simbody;
                simbody += 1;
            }
            self.bodies[j.child_body].joint = Some(new_idx);
            sorted.push(j);
        }
        Ok(sorted)
    }
}

/// A CustomJoint's SpatialTransform → mobilizer, and its coordinates in transform order.
fn custom_mobilizer(
    j: Node,
    written: &[(Node, String)],
) -> Result<(Mobilizer, Vec<String>), ModelError> {
    let st = xml::require_child(j, "SpatialTransform")?;
    let names = [
        "rotation1",
        "rotation2",
        "rotation3",
        "translation1",
        "translation2",
        "translation3",
    ];
    let mut order: Vec<String> = Vec::new();
    let mut raw: Vec<(Vector3<f64>, Option<String>, Function, Node)> = Vec::new();
    for (i, axis_name) in names.iter().enumerate() {
        let ta = xml::elements(st)
            .find(|n| n.tag_name().name() == "TransformAxis" && xml::name(*n) == *axis_name)
            .or_else(|| {
                xml::elements(st)
                    .filter(|n| n.tag_name().name() == "TransformAxis")
                    .nth(i)
            })
            .ok_or_else(|| {
                ModelError::at(Invalid, st, format!("missing TransformAxis '{axis_name}'"))
            })?;
        let axis = xml::vec3(xml::require_child(ta, "axis")?)?;
        let norm = axis.norm();
        if norm.is_nan() || norm <= 0.0 {
            return Err(ModelError::at(Invalid, ta, "axis has zero length"));
        }
        let coords: Vec<&str> = xml::child_text(ta, "coordinates")
            .unwrap_or("")
            .split_whitespace()
            .collect();
        if coords.len() > 1 {
            return Err(ModelError::at(
                Unsupported,
                ta,
                format!(
                    "a TransformAxis driven by {} coordinates is not supported",
                    coords.len()
                ),
            ));
        }
        let coord = coords.first().map(|s| s.to_string());
        let func = match Function::from_parent_xml(ta)? {
            Some(f) => f,
            // OpenSim's defaults: a coordinate → LinearFunction(1, 0); none → Constant(0).
            None if coord.is_some() => Function::linear(1.0, 0.0),
            None => Function::constant(0.0),
        };
        if coord.is_none() && !func.is_constant() {
            return Err(ModelError::at(
                Invalid,
                ta,
                format!("{} without coordinates must be constant", func.type_name()),
            ));
        }
        if let Some(c) = &coord {
            if !order.contains(c) {
                order.push(c.clone());
            }
        }
        raw.push((axis / norm, coord, func, ta));
    }
    // OpenSim refuses collinear axes (CustomJoint::extendFinalizeFromProperties).
    for start in [0, 3] {
        for (a, b) in [(0, 1), (0, 2), (1, 2)] {
            if raw[start + a].0.cross(&raw[start + b].0).norm() < 1e-5 {
                return Err(ModelError::at(
                    Invalid,
                    raw[start + b].3,
                    "collinear TransformAxis axes",
                ));
            }
        }
    }
    for (_, n) in written {
        if !order.contains(n) {
            return Err(ModelError::at(
                Invalid,
                j,
                format!("coordinate '{n}' is listed but drives no TransformAxis"),
            ));
        }
    }
    let axes: Vec<MobilizerAxis> = raw
        .into_iter()
        .map(|(axis, coord, function, _)| MobilizerAxis {
            axis,
            coordinate: coord.map(|c| order.iter().position(|o| *o == c).expect("collected")),
            function,
        })
        .collect();
    Ok((
        Mobilizer {
            axes: axes.try_into().expect("six axes"),
        },
        order,
    ))
}

/// A joint with fixed axes: each entry (local coordinate, axis, is_rotation).
fn simple_mobilizer(
    j: Node,
    written: &[(Node, String)],
    dofs: &[(usize, Vector3<f64>, bool)],
) -> Result<(Mobilizer, Vec<String>), ModelError> {
    if written.len() != dofs.len() {
        return Err(ModelError::at(
            Invalid,
            j,
            format!(
                "{} needs {} coordinate(s), found {}",
                j.tag_name().name(),
                dofs.len(),
                written.len()
            ),
        ));
    }
    let zero = |axis: Vector3<f64>| MobilizerAxis {
        axis,
        coordinate: None,
        function: Function::constant(0.0),
    };
    let mut rot = vec![zero(Vector3::x()), zero(Vector3::y()), zero(Vector3::z())];
    let mut trans = vec![zero(Vector3::x()), zero(Vector3::y()), zero(Vector3::z())];
    let (mut nr, mut nt) = (0, 0);
    for &(local, axis, is_rot) in dofs {
        let a = MobilizerAxis {
            axis,
            coordinate: Some(local),
            function: Function::linear(1.0, 0.0),
        };
        if is_rot {
            rot[nr] = a;
            nr += 1;
        } else {
            trans[nt] = a;
            nt += 1;
        }
    }
    // Give constant rotation axes independent directions (their angle is zero anyway).
    if nr == 1 {
        let a0 = rot[0].axis;
        let other: Vec<Vector3<f64>> = [Vector3::x(), Vector3::y(), Vector3::z()]
            .into_iter()
            .filter(|v| v.dot(&a0).abs() < 0.5)
            .collect();
        rot[1].axis = other[0];
        rot[2].axis = other[1];
    }
    let axes: Vec<MobilizerAxis> = rot.into_iter().chain(trans).collect();
    Ok((
        Mobilizer {
            axes: axes.try_into().expect("six axes"),
        },
        written.iter().map(|(_, n)| n.clone()).collect(),
    ))
}

pub(super) fn coordinate(
    node: Option<Node>,
    joint: Node,
    name: &str,
    joint_index: usize,
    local: usize,
    mob: &Mobilizer,
) -> Result<Coordinate, ModelError> {
    let drives = |range: std::ops::Range<usize>| {
        range.clone().any(|i| mob.axes[i].coordinate == Some(local))
    };
    let is_rotational = drives(0..3);
    // OpenSim's MotionType: pure (unit-slope linear) rotation/translation, else Coupled.
    let mut mt: Option<MotionType> = None;
    for (i, a) in mob.axes.iter().enumerate() {
        if a.coordinate == Some(local) {
            if a.function.is_unit_linear() {
                mt = Some(if i < 3 {
                    MotionType::Rotational
                } else {
                    MotionType::Translational
                });
            } else if mt.is_none() {
                mt = Some(MotionType::Coupled);
            }
        }
    }
    let motion_type = mt.unwrap_or(if is_rotational {
        MotionType::Rotational
    } else {
        MotionType::Translational
    });
    let (default_value, default_speed, range, clamped, locked, prescribed) = match node {
        Some(c) => {
            let range = match xml::child(c, "range") {
                Some(r) if !xml::text(r).is_empty() => {
                    let v = xml::f64_array(r, 2)?;
                    if v[0] > v[1] {
                        return Err(ModelError::at(
                            Invalid,
                            r,
                            format!("range minimum {} exceeds maximum {}", v[0], v[1]),
                        ));
                    }
                    [v[0], v[1]]
                }
                _ => [-std::f64::consts::PI / 2.0, std::f64::consts::PI / 2.0],
            };
            let prescribed = xml::child_bool_or(c, "prescribed", false)?;
            let has_function = xml::child(c, "prescribed_function")
                .map(|p| xml::elements(p).next().is_some())
                .unwrap_or(false);
            if prescribed && has_function {
                return Err(ModelError::at(
                    Unsupported,
                    c,
                    "prescribed coordinates (prescribed_function) are not supported yet",
                ));
            }
            (
                xml::child_f64_or(c, "default_value", 0.0)?,
                xml::child_f64_or(c, "default_speed_value", 0.0)?,
                range,
                xml::child_bool_or(c, "clamped", false)?,
                xml::child_bool_or(c, "locked", false)?,
                prescribed && has_function,
            )
        }
        None => {
            let _ = joint;
            (
                0.0,
                0.0,
                [-std::f64::consts::PI / 2.0, std::f64::consts::PI / 2.0],
                false,
                false,
                false,
            )
        }
    };
    Ok(Coordinate {
        name: name.to_string(),
        joint: joint_index,
        local_index: local,
        is_rotational,
        motion_type,
        default_value,
        default_speed,
        range,
        clamped,
        locked,
        prescribed,
        simbody_index: 0,
    })
}
