//! ForceSet elements: what each one is, with the parameters the engine needs.

use nalgebra::Vector3;

use crate::model::path::GeometryPath;

/// Parameters of a muscle's force-generating model. The analyses take the muscle's tension
/// as given per frame; static optimization computes each muscle's force capacity from them.
#[derive(Debug, Clone, PartialEq)]
pub struct MuscleParameters {
    pub max_isometric_force: f64,
    pub optimal_fiber_length: f64,
    pub tendon_slack_length: f64,
    pub pennation_angle_at_optimal: f64,
    /// In optimal fiber lengths per second (OpenSim's default 10).
    pub max_contraction_velocity: f64,
    /// The Thelen2003Muscle curves, for that class only (other classes have other curves).
    pub thelen: Option<ThelenCurves>,
}

/// Thelen2003Muscle's properties (OpenSim 4.6 defaults in brackets): the Gaussian active
/// force–length width `KshapeActive` [0.45], the force–velocity shape `Af` [0.25], the maximum
/// normalized lengthening force `Flen` [1.4], `fv_linear_extrap_threshold` [0.95],
/// `maximum_pennation_angle` [acos 0.1 rad] and `minimum_activation` [0.01].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThelenCurves {
    pub kshape_active: f64,
    pub af: f64,
    pub flen: f64,
    pub fv_linear_extrap_threshold: f64,
    pub maximum_pennation_angle: f64,
    pub minimum_activation: f64,
}

/// The mechanical description of a force element.
#[derive(Debug, Clone, PartialEq)]
pub enum Force {
    /// Any OpenSim muscle class: tension along its path.
    Muscle {
        path: GeometryPath,
        optimal_force: f64,
        parameters: MuscleParameters,
    },
    /// PathActuator: tension = control × optimal_force along its path.
    PathActuator {
        path: GeometryPath,
        optimal_force: f64,
    },
    /// CoordinateActuator: generalized force = control × optimal_force on one coordinate.
    CoordinateActuator {
        coordinate: usize,
        optimal_force: f64,
    },
    /// PointActuator: a force on a body point along a direction.
    PointActuator {
        body: usize,
        point: Vector3<f64>,
        point_is_global: bool,
        direction: Vector3<f64>,
        force_is_global: bool,
        optimal_force: f64,
    },
    /// TorqueActuator: equal and opposite torques about `axis` on body A and body B.
    TorqueActuator {
        body_a: usize,
        body_b: usize,
        axis: Vector3<f64>,
        torque_is_global: bool,
        optimal_force: f64,
    },
    /// CoordinateLimitForce: ligament-like passive moment that stiffens outside [lower, upper].
    CoordinateLimitForce {
        coordinate: usize,
        upper_stiffness: f64,
        upper_limit: f64,
        lower_stiffness: f64,
        lower_limit: f64,
        damping: f64,
        transition: f64,
        compute_dissipation_energy: bool,
    },
    /// SpringGeneralizedForce: -stiffness·(q - rest_length) - viscosity·u.
    SpringGeneralizedForce {
        coordinate: usize,
        stiffness: f64,
        rest_length: f64,
        viscosity: f64,
    },
    /// ExpressionBasedCoordinateForce: parsed and reported; the expression is kept as text.
    ExpressionBasedCoordinateForce {
        coordinate: usize,
        expression: String,
    },
}

impl Force {
    pub fn path(&self) -> Option<&GeometryPath> {
        match self {
            Force::Muscle { path, .. } | Force::PathActuator { path, .. } => Some(path),
            _ => None,
        }
    }

    pub fn is_muscle(&self) -> bool {
        matches!(self, Force::Muscle { .. })
    }

    pub fn is_actuator(&self) -> bool {
        matches!(
            self,
            Force::Muscle { .. }
                | Force::PathActuator { .. }
                | Force::CoordinateActuator { .. }
                | Force::PointActuator { .. }
                | Force::TorqueActuator { .. }
        )
    }

    pub fn optimal_force(&self) -> Option<f64> {
        match self {
            Force::Muscle { optimal_force, .. }
            | Force::PathActuator { optimal_force, .. }
            | Force::CoordinateActuator { optimal_force, .. }
            | Force::PointActuator { optimal_force, .. }
            | Force::TorqueActuator { optimal_force, .. } => Some(*optimal_force),
            _ => None,
        }
    }
}
