//! A muscle's or PathActuator's path: a GeometryPath (an ordered list of path points on bodies,
//! with the wrap objects it wraps over), or a FunctionBasedPath (OpenSim ≥ 4.5: length,
//! moment arms and lengthening speed are functions of a list of coordinates).

use nalgebra::{Matrix3, Vector3};

use crate::model::function::Function;
use crate::model::multivariate::PathFunction;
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

/// An ordered path of points, with the wrap objects it may wrap over (in PathWrapSet order);
/// or, when `function_based` is set, a FunctionBasedPath (no points, no wraps).
#[derive(Debug, Clone, PartialEq)]
pub struct GeometryPath {
    pub points: Vec<PathPoint>,
    pub wraps: Vec<PathWrap>,
    pub function_based: Option<FunctionBasedPath>,
}

/// OpenSim's `FunctionBasedPath` (4.6), on the coordinates `coordinates` (the order of
/// `coordinate_paths`, which is the functions' argument order):
///
/// * length l = `length(q_c)`;
/// * moment arms r_i = `moment_arms[i](q_c)`, or −∂l/∂q_i when none are given; on every other
///   coordinate r = 0 (`computeMomentArm`);
/// * generalized force per unit tension: r_i on coordinate i, nothing elsewhere
///   (`produceForces` applies only mobility forces: tension·r_i);
/// * lengthening speed = `lengthening_speed(q_c, u_c)`, or −Σ r_i·q̇_i with the moment arms
///   above (given or derived) when no function is given.
///
/// Unlike a GeometryPath's, these moment arms ignore CoordinateCouplerConstraints (no
/// MomentArmSolver): about a coupled coordinate that is not listed OpenSim reports 0, even
/// where the coupling vector of `geometry::moment_arm` would give a nonzero value.
#[derive(Debug, Clone, PartialEq)]
pub struct FunctionBasedPath {
    /// Model coordinate indices, distinct, in argument order.
    pub coordinates: Vec<usize>,
    pub length: PathFunction,
    /// One per coordinate, of the coordinate values.
    pub moment_arms: Option<Vec<PathFunction>>,
    /// Of the coordinate values followed by their speeds.
    pub lengthening_speed: Option<PathFunction>,
}

impl FunctionBasedPath {
    /// The path length at the model's coordinate values `q`.
    pub fn length(&self, q: &[f64]) -> f64 {
        let c = &self.coordinates;
        self.length.value_with(&|i| q[c[i]])
    }

    /// The moment arm on the path's i-th coordinate (`coordinates[i]`).
    pub fn moment_arm(&self, i: usize, q: &[f64]) -> f64 {
        let c = &self.coordinates;
        let x = |k: usize| q[c[k]];
        match &self.moment_arms {
            Some(f) => f[i].value_with(&x),
            None => -self.length.derivative_with(i, &x),
        }
    }

    /// The lengthening speed at coordinate values `q` and speeds `u` (= q̇ for every mobilizer
    /// the loader builds).
    pub fn lengthening_speed(&self, q: &[f64], u: &[f64]) -> f64 {
        let c = &self.coordinates;
        match &self.lengthening_speed {
            Some(f) => {
                let n = c.len();
                f.value_with(&|k| if k < n { q[c[k]] } else { u[c[k - n]] })
            }
            None => {
                let mut speed = 0.0;
                for (i, &k) in c.iter().enumerate() {
                    speed += u[k] * -self.moment_arm(i, q);
                }
                speed
            }
        }
    }

    /// Adds the generalized force of a unit tension (the moment arms) to `g` (length
    /// n_coordinates).
    pub fn add_unit_force(&self, q: &[f64], g: &mut [f64]) {
        for (i, &k) in self.coordinates.iter().enumerate() {
            g[k] += self.moment_arm(i, q);
        }
    }
}
