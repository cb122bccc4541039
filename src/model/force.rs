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
    /// The Millard2012EquilibriumMuscle properties, for that class only (boxed: they are
    /// large beside the other force elements).
    pub millard: Option<Box<MillardCurves>>,
    /// The DeGrooteFregly2016Muscle properties, for that class only.
    pub degroote: Option<DeGrooteCurves>,
}

/// Millard2012EquilibriumMuscle's properties that its rigid-tendon force capacity depends on,
/// as written in the file (OpenSim 4.6 defaults in brackets for absent elements). OpenSim
/// adjusts some of them when it finalizes the muscle (the damped model zeroes the curves'
/// minimum value and end slopes; the undamped elastic-tendon model raises them); the
/// capacity applies those rules (`static_optimization::millard`), these are the raw values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MillardCurves {
    /// `fiber_damping` [0.1]; below 0.001 the muscle is the undamped (classic Hill) model.
    pub fiber_damping: f64,
    /// `ignore_tendon_compliance` [false].
    pub ignore_tendon_compliance: bool,
    /// `ignore_activation_dynamics` [false] (the activation clamp then keeps its default 0.01).
    pub ignore_activation_dynamics: bool,
    /// `minimum_activation` [0.01].
    pub minimum_activation: f64,
    /// `maximum_pennation_angle` [acos 0.1 rad].
    pub maximum_pennation_angle: f64,
    /// ActiveForceLengthCurve: `min_norm_active_fiber_length` [0.4441],
    /// `transition_norm_fiber_length` [0.73], `max_norm_active_fiber_length` [1.8123],
    /// `shallow_ascending_slope` [0.8616], `minimum_value` [0.1].
    pub min_norm_active_fiber_length: f64,
    pub transition_norm_fiber_length: f64,
    pub max_norm_active_fiber_length: f64,
    pub shallow_ascending_slope: f64,
    pub minimum_value: f64,
    /// ForceVelocityCurve: `concentric_slope_at_vmax` [0], `concentric_slope_near_vmax`
    /// [0.25], `isometric_slope` [5], `eccentric_slope_at_vmax` [0],
    /// `eccentric_slope_near_vmax` [0.15], `max_eccentric_velocity_force_multiplier` [1.4],
    /// `concentric_curviness` [0.6], `eccentric_curviness` [0.9].
    pub concentric_slope_at_vmax: f64,
    pub concentric_slope_near_vmax: f64,
    pub isometric_slope: f64,
    pub eccentric_slope_at_vmax: f64,
    pub eccentric_slope_near_vmax: f64,
    pub max_eccentric_velocity_force_multiplier: f64,
    pub concentric_curviness: f64,
    pub eccentric_curviness: f64,
    /// FiberForceLengthCurve (the passive fiber force–length curve, used only with static
    /// optimization's passive fiber force option): `strain_at_zero_force` [0],
    /// `strain_at_one_norm_force` [0.7], and the optional `stiffness_at_low_force`,
    /// `stiffness_at_one_norm_force`, `curviness` (all three or none; none: OpenSim computes
    /// 0.2, 2 / (e1 − e0) and 0.75).
    pub passive_strain_at_zero_force: f64,
    pub passive_strain_at_one_norm_force: f64,
    pub passive_stiffness_at_low_force: Option<f64>,
    pub passive_stiffness_at_one_norm_force: Option<f64>,
    pub passive_curviness: Option<f64>,
}

impl Default for MillardCurves {
    /// OpenSim 4.6's property defaults.
    fn default() -> Self {
        MillardCurves {
            fiber_damping: 0.1,
            ignore_tendon_compliance: false,
            ignore_activation_dynamics: false,
            minimum_activation: 0.01,
            maximum_pennation_angle: 0.1f64.acos(),
            min_norm_active_fiber_length: 0.47 - 0.0259,
            transition_norm_fiber_length: 0.73,
            max_norm_active_fiber_length: 1.8123,
            shallow_ascending_slope: 0.8616,
            minimum_value: 0.1,
            concentric_slope_at_vmax: 0.0,
            concentric_slope_near_vmax: 0.25,
            isometric_slope: 5.0,
            eccentric_slope_at_vmax: 0.0,
            eccentric_slope_near_vmax: 0.15,
            max_eccentric_velocity_force_multiplier: 1.4,
            concentric_curviness: 0.6,
            eccentric_curviness: 0.9,
            passive_strain_at_zero_force: 0.0,
            passive_strain_at_one_norm_force: 0.7,
            passive_stiffness_at_low_force: None,
            passive_stiffness_at_one_norm_force: None,
            passive_curviness: None,
        }
    }
}

/// DeGrooteFregly2016Muscle's properties that its rigid-tendon force capacity depends on
/// (its curves are closed forms with fixed coefficients): `active_force_width_scale` [1], and
/// for the passive fiber force option `passive_fiber_strain_at_one_norm_force` [0.6] and
/// `ignore_passive_fiber_force` [false].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeGrooteCurves {
    pub active_force_width_scale: f64,
    pub passive_fiber_strain_at_one_norm_force: f64,
    pub ignore_passive_fiber_force: bool,
}

/// Thelen2003Muscle's properties (OpenSim 4.6 defaults in brackets): the Gaussian active
/// force–length width `KshapeActive` [0.45], the force–velocity shape `Af` [0.25], the maximum
/// normalized lengthening force `Flen` [1.4], `fv_linear_extrap_threshold` [0.95],
/// `maximum_pennation_angle` [acos 0.1 rad] and `minimum_activation` [0.01]; the passive
/// force–length curve's `FmaxMuscleStrain` [0.6] and `KshapePassive` [5] (used only with
/// static optimization's passive fiber force option).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThelenCurves {
    pub kshape_active: f64,
    pub af: f64,
    pub flen: f64,
    pub fv_linear_extrap_threshold: f64,
    pub maximum_pennation_angle: f64,
    pub minimum_activation: f64,
    pub fmax_muscle_strain: f64,
    pub kshape_passive: f64,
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
