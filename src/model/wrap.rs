//! Wrap objects (a body's WrapObjectSet) and a path's PathWraps, as read from an `.osim`.
//!
//! The geometry of wrapping (tangent points, arc lengths) is in `geometry/wrap/`; this file only
//! holds what the model says.

use nalgebra::Vector3;

use crate::model::types::Transform;

/// The surface of a wrap object, in the wrap object's own frame (OpenSim's conventions: a
/// cylinder's axis is its frame's z axis, centred on the origin; a torus lies in the xy plane).
#[derive(Debug, Clone, PartialEq)]
pub enum WrapShape {
    Cylinder { radius: f64, length: f64 },
    Sphere { radius: f64 },
    /// Semi-axes along the frame's x, y, z (OpenSim's `dimensions`).
    Ellipsoid { dimensions: Vector3<f64> },
    Torus { inner_radius: f64, outer_radius: f64 },
}

/// OpenSim's `quadrant` property: the side of the object a path may wrap over.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quadrant {
    All,
    /// Only the half-space where coordinate `axis` (0 = x, 1 = y, 2 = z) of the wrap frame has
    /// this sign.
    Half { axis: usize, positive: bool },
}

/// A wrap object fixed to a body.
#[derive(Debug, Clone, PartialEq)]
pub struct WrapObject {
    pub name: String,
    /// Model body index the object is attached to.
    pub body: usize,
    /// OpenSim's `active`: an inactive object never wraps.
    pub active: bool,
    /// The wrap frame in the body frame (`translation`, then the body-fixed X-Y-Z
    /// `xyz_body_rotation`): `p_body = translation + rotation · p_wrap`.
    pub transform: Transform,
    pub quadrant: Quadrant,
    pub shape: WrapShape,
}

/// OpenSim's PathWrap `method` (used by ellipsoids; other shapes ignore it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WrapMethod {
    Hybrid,
    Midpoint,
    Axial,
}

/// One PathWrap of a GeometryPath: wrap over `object` between path points `range` (OpenSim's
/// 1-based `range`, where a value below 1 means the first / last point).
#[derive(Debug, Clone, PartialEq)]
pub struct PathWrap {
    pub name: String,
    /// Index into `Model::wrap_objects`.
    pub object: usize,
    pub method: WrapMethod,
    pub range: [i32; 2],
}
