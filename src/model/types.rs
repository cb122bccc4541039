//! The immutable, validated model: bodies, joints (as mobilizers), coordinates, forces.
//!
//! Indexing conventions (used everywhere in the engine):
//! * bodies: `0` is ground, `1..` the BodySet in file order;
//! * coordinates: OpenSim's CoordinateSet order (joint by joint, in JointSet order, each joint's
//!   coordinates in the order they first appear in its SpatialTransform);
//! * joints: sorted so that a joint's parent body is always moved by an earlier joint
//!   (Simbody's mobility order: by tree level, then JointSet order).

use nalgebra::{Matrix3, Rotation3, Vector3};

use crate::model::constraint::CoordinateCoupler;
use crate::model::force::Force;
use crate::model::function::Function;
use crate::model::path::GeometryPath;
use crate::model::wrap::WrapObject;

/// A rigid transform: `p_parent = translation + rotation · p_child`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    pub rotation: Matrix3<f64>,
    pub translation: Vector3<f64>,
}

impl Transform {
    pub fn identity() -> Self {
        Transform {
            rotation: Matrix3::identity(),
            translation: Vector3::zeros(),
        }
    }

    /// OpenSim's PhysicalOffsetFrame: translation, then a body-fixed X-Y-Z rotation sequence.
    pub fn from_translation_xyz(translation: Vector3<f64>, xyz: Vector3<f64>) -> Self {
        let r = Rotation3::from_axis_angle(&Vector3::x_axis(), xyz.x)
            * Rotation3::from_axis_angle(&Vector3::y_axis(), xyz.y)
            * Rotation3::from_axis_angle(&Vector3::z_axis(), xyz.z);
        Transform {
            rotation: *r.matrix(),
            translation,
        }
    }

    /// `self ∘ other` (other expressed in self's child frame).
    pub fn compose(&self, other: &Transform) -> Transform {
        Transform {
            rotation: self.rotation * other.rotation,
            translation: self.translation + self.rotation * other.translation,
        }
    }

    pub fn inverse(&self) -> Transform {
        let rt = self.rotation.transpose();
        Transform {
            rotation: rt,
            translation: -(rt * self.translation),
        }
    }

    pub fn apply(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.translation + self.rotation * p
    }
}

/// A rigid body (index 0 is ground: zero mass).
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    pub name: String,
    pub mass: f64,
    /// Mass centre in the body frame (m).
    pub mass_center: Vector3<f64>,
    /// Inertia about the mass centre, in the body frame (kg·m²).
    pub inertia: Matrix3<f64>,
    /// The joint that moves this body (None for ground).
    pub joint: Option<usize>,
}

/// OpenSim's Coordinate::MotionType.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MotionType {
    Rotational,
    Translational,
    Coupled,
}

impl MotionType {
    pub fn as_str(self) -> &'static str {
        match self {
            MotionType::Rotational => "Rotational",
            MotionType::Translational => "Translational",
            MotionType::Coupled => "Coupled",
        }
    }
}

/// A generalized coordinate (q) with its speed (u = q̇ for every supported joint).
#[derive(Debug, Clone, PartialEq)]
pub struct Coordinate {
    pub name: String,
    /// Index into `Model::joints`.
    pub joint: usize,
    /// Position among the joint's coordinates (its mobility index inside the joint).
    pub local_index: usize,
    /// Rotational when it drives a rotation axis (its value is an angle in rad), else translational (m).
    pub is_rotational: bool,
    pub motion_type: MotionType,
    pub default_value: f64,
    pub default_speed: f64,
    pub range: [f64; 2],
    pub clamped: bool,
    pub locked: bool,
    pub prescribed: bool,
    /// Position in Simbody's Q (= U) vector, for cross-referencing OpenSim output.
    pub simbody_index: usize,
}

/// One of the six axes of a function-based mobilizer: value = f(q[coordinate]) (or constant).
#[derive(Debug, Clone, PartialEq)]
pub struct MobilizerAxis {
    /// Unit axis, expressed in the parent (F) frame for translations; for rotations, the axis of
    /// the body-fixed rotation sequence.
    pub axis: Vector3<f64>,
    /// Local coordinate (index into the joint's coordinates) that drives this axis, if any.
    pub coordinate: Option<usize>,
    pub function: Function,
}

/// How the child frame M moves relative to the parent frame F. Every supported OpenSim joint is
/// expressed as Simbody's FunctionBased mobilizer (Pin, Slider, Universal, Gimbal, Planar and
/// CustomJoint alike), whose pose is `R_FM = R(a0,f0)·R(a1,f1)·R(a2,f2)`, `p_FM = Σ f_{3+i} t_i`.
#[derive(Debug, Clone, PartialEq)]
pub struct Mobilizer {
    /// rotation1..3 then translation1..3.
    pub axes: [MobilizerAxis; 6],
}

/// A joint: connects a parent body's frame F to a child body's frame M.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    pub name: String,
    /// OpenSim class name (CustomJoint, PinJoint, WeldJoint, ...).
    pub kind: String,
    pub parent_body: usize,
    pub child_body: usize,
    /// F in the parent body frame.
    pub parent_offset: Transform,
    /// M in the child body frame.
    pub child_offset: Transform,
    pub mobilizer: Mobilizer,
    /// Global coordinate indices, in local (mobility) order.
    pub coordinates: Vec<usize>,
    /// Index of the joint in the JointSet as written in the file.
    pub file_index: usize,
}

/// An actuator or passive force element of the ForceSet (or an added actuator file).
#[derive(Debug, Clone, PartialEq)]
pub struct ForceElement {
    pub name: String,
    /// OpenSim class name (Thelen2003Muscle, CoordinateActuator, ...).
    pub class: String,
    pub applies_force: bool,
    pub force: Force,
    /// Added from a CMC/RRA actuator file (reserves and residuals), not the model's own.
    pub from_actuator_file: bool,
    /// An actuator's `[min_control, max_control]` (OpenSim's defaults: unbounded; muscles 0 to
    /// 1, a Thelen2003Muscle from its minimum activation); unbounded for other forces.
    pub control_range: [f64; 2],
}

impl ForceElement {
    /// What the actuator is, in the words of the IAA references (`actuators[].kind`): a muscle
    /// (any path actuator), a CMC reserve (a CoordinateActuator of an actuator file) or residual
    /// (its Point/TorqueActuators), or one of the model's own CoordinateActuators, Point- or
    /// TorqueActuators. `None` for passive elements.
    pub fn actuator_kind(&self) -> Option<&'static str> {
        Some(match (&self.force, self.from_actuator_file) {
            (Force::Muscle { .. } | Force::PathActuator { .. }, _) => "muscle",
            (Force::CoordinateActuator { .. }, true) => "reserve",
            (Force::PointActuator { .. } | Force::TorqueActuator { .. }, true) => "residual",
            (Force::CoordinateActuator { .. }, false) => "coordinate_actuator",
            (Force::PointActuator { .. }, false) => "point_actuator",
            (Force::TorqueActuator { .. }, false) => "torque_actuator",
            _ => return None,
        })
    }
}

/// A loaded, validated OpenSim model.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    pub name: String,
    pub gravity: Vector3<f64>,
    pub bodies: Vec<Body>,
    /// In mobility order (parents before children).
    pub joints: Vec<Joint>,
    pub coordinates: Vec<Coordinate>,
    pub forces: Vec<ForceElement>,
    /// The ConstraintSet's CoordinateCouplerConstraints (enforced or not, file order).
    pub couplers: Vec<CoordinateCoupler>,
    /// Every body's wrap objects (paths refer to them by index).
    pub wrap_objects: Vec<WrapObject>,
    /// Non-mechanical parts that were ignored (markers, geometry, controllers, ...).
    pub warnings: Vec<String>,
}

impl Model {
    pub fn n_coordinates(&self) -> usize {
        self.coordinates.len()
    }

    pub fn coordinate_index(&self, name: &str) -> Option<usize> {
        self.coordinates.iter().position(|c| c.name == name)
    }

    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    /// The body names, comma-separated (for messages that list what would have been valid).
    pub fn body_list(&self) -> String {
        self.bodies
            .iter()
            .map(|b| b.name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    }

    pub fn force_index(&self, name: &str) -> Option<usize> {
        self.forces.iter().position(|f| f.name == name)
    }

    /// The enforced couplers.
    pub fn enforced_couplers(&self) -> impl Iterator<Item = &CoordinateCoupler> {
        self.couplers.iter().filter(|c| c.enforced)
    }

    /// The enforced coupler whose dependent coordinate is `k`, if any.
    pub fn coupler_of(&self, k: usize) -> Option<&CoordinateCoupler> {
        self.enforced_couplers().find(|c| c.dependent == k)
    }

    pub fn total_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.mass).sum()
    }

    /// The geometry paths of path actuators (muscles and PathActuators), in ForceSet order.
    pub fn paths(&self) -> impl Iterator<Item = (usize, &ForceElement, &GeometryPath)> {
        self.forces
            .iter()
            .enumerate()
            .filter_map(|(i, f)| f.force.path().map(|p| (i, f, p)))
    }
}
