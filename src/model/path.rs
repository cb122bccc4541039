//! A muscle's or PathActuator's GeometryPath: an ordered list of path points on bodies.

use nalgebra::{Matrix3, Vector3};

use crate::model::function::Function;
use crate::model::wrap::PathWrap;

/// How a path point's location and activity are defined.
#[derive(Debug, Clone, PartialEq)]
pub enum PathPointKind {
    /// A fixed location on its body.
    Fixed,
    /// Active only while `coordinate` lies in `range` (OpenSim adds a 1e-5 tolerance at both ends).
    Conditional { coordinate: usize, range: [f64; 2] },
    /// Location components are functions of coordinates (OpenSim requires one coordinate for
    /// all three components when computing forces); `None` means a constant component.
    Moving {
        coordinates: [Option<usize>; 3],
        functions: Box<[Function; 3]>,
    },
}

/// One point of a path.
#[derive(Debug, Clone, PartialEq)]
pub struct PathPoint {
    pub name: String,
    /// Body (model body index) the point is fixed to.
    pub body: usize,
    /// For fixed and conditional points: location in the body frame (m). For moving points:
    /// the origin of the frame the functions are expressed in, in the body frame.
    pub location: Vector3<f64>,
    /// Rotation from the point's parent frame (an offset frame, or the body) into the body frame;
    /// used for moving points, whose functions give coordinates in that frame.
    pub frame_rotation: Matrix3<f64>,
    pub kind: PathPointKind,
}

/// An ordered path of points, with the wrap objects it may wrap over (in PathWrapSet order).
#[derive(Debug, Clone, PartialEq)]
pub struct GeometryPath {
    pub points: Vec<PathPoint>,
    pub wraps: Vec<PathWrap>,
}
