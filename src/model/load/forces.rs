//! Force elements: muscles (their parameters and, per class, the curve properties static
//! optimization needs), path, coordinate, point and torque actuators, and passive elements.

use std::collections::HashMap;

use nalgebra::Vector3;
use roxmltree::Node;

use super::Loader;
use crate::model::error::ModelError;
use crate::model::force::{DeGrooteCurves, Force, MillardCurves, MuscleParameters, ThelenCurves};
use crate::model::types::ForceElement;
use crate::model::xml;

use crate::model::error::ModelErrorKind::{Invalid, Unsupported};

/// Muscle classes of OpenSim 4.x (all are PathActuators with a GeometryPath).
const MUSCLE_CLASSES: &[&str] = &[
    "Thelen2003Muscle",
    "Millard2012EquilibriumMuscle",
    "Millard2012AccelerationMuscle",
    "DeGrooteFregly2016Muscle",
    "RigidTendonMuscle",
    "Schutte1993Muscle_Deprecated",
    "Delp1990Muscle_Deprecated",
    "McKibbenActuator",
    "Thelen2003Muscle_Deprecated",
];

impl Loader {
    /// One ForceSet element; Ok(None) for elements that are ignored (disabled).
    pub(super) fn force(
        &self,
        f: Node,
        defaults: &HashMap<String, Node>,
    ) -> Result<Option<ForceElement>, ModelError> {
        let class = f.tag_name().name().to_string();
        let name = xml::name(f).to_string();
        let default = defaults.get(&class).copied();
        // A property of the object, or of its class's <defaults> entry (OpenSim 3 actuator files).
        let prop = |tag: &str| -> Option<Node> {
            xml::child(f, tag).or_else(|| default.and_then(|d| xml::child(d, tag)))
        };
        let num = |tag: &str, dflt: f64| -> Result<f64, ModelError> {
            match prop(tag) {
                Some(n) if !xml::text(n).is_empty() => xml::f64_value(n),
                _ => Ok(dflt),
            }
        };
        let boolean = |tag: &str, dflt: bool| -> Result<bool, ModelError> {
            match prop(tag) {
                Some(n) if !xml::text(n).is_empty() => xml::bool_value(n),
                _ => Ok(dflt),
            }
        };
        let applies_force = boolean("appliesForce", true)? && !boolean("isDisabled", false)?;
        let owner = format!("/forceset/{name}");

        let force = if MUSCLE_CLASSES.contains(&class.as_str()) || class.ends_with("Muscle") {
            let path = self.geometry_path(f, &owner)?;
            let thelen = if class == "Thelen2003Muscle" {
                Some(ThelenCurves {
                    kshape_active: num("KshapeActive", 0.45)?,
                    af: num("Af", 0.25)?,
                    flen: num("Flen", 1.4)?,
                    fv_linear_extrap_threshold: num("fv_linear_extrap_threshold", 0.95)?,
                    maximum_pennation_angle: num("maximum_pennation_angle", 0.1f64.acos())?,
                    minimum_activation: num("minimum_activation", 0.01)?,
                    fmax_muscle_strain: num("FmaxMuscleStrain", 0.6)?,
                    kshape_passive: num("KshapePassive", 5.0)?,
                })
            } else {
                None
            };
            let millard = if class == "Millard2012EquilibriumMuscle" {
                Some(Box::new(millard_curves(&prop, &num, &boolean)?))
            } else {
                None
            };
            let degroote = if class == "DeGrooteFregly2016Muscle" {
                Some(DeGrooteCurves {
                    active_force_width_scale: num("active_force_width_scale", 1.0)?,
                    passive_fiber_strain_at_one_norm_force: num(
                        "passive_fiber_strain_at_one_norm_force",
                        0.6,
                    )?,
                    ignore_passive_fiber_force: boolean("ignore_passive_fiber_force", false)?,
                })
            } else {
                None
            };
            Force::Muscle {
                path,
                optimal_force: num("optimal_force", 1.0)?,
                parameters: MuscleParameters {
                    max_isometric_force: num("max_isometric_force", f64::NAN)?,
                    optimal_fiber_length: num("optimal_fiber_length", f64::NAN)?,
                    tendon_slack_length: num("tendon_slack_length", f64::NAN)?,
                    pennation_angle_at_optimal: num("pennation_angle_at_optimal", 0.0)?,
                    max_contraction_velocity: num("max_contraction_velocity", 10.0)?,
                    thelen,
                    millard,
                    degroote,
                },
            }
        } else {
            match class.as_str() {
                "PathActuator" => Force::PathActuator { path: self.geometry_path(f, &owner)?, optimal_force: num("optimal_force", 1.0)? },
                "CoordinateActuator" => {
                    let c = prop("coordinate").map(xml::text).unwrap_or("");
                    Force::CoordinateActuator { coordinate: self.coordinate_by_path(f, c)?, optimal_force: num("optimal_force", 1.0)? }
                }
                "PointActuator" => {
                    let body = match prop("body") {
                        Some(n) => self.body_named(n)?,
                        None => return Err(ModelError::at(Invalid, f, "PointActuator needs <body>")),
                    };
                    Force::PointActuator {
                        body,
                        point: vec3_prop(prop("point"), Vector3::zeros())?,
                        point_is_global: boolean("point_is_global", false)?,
                        direction: vec3_prop(prop("direction"), Vector3::x())?,
                        force_is_global: boolean("force_is_global", false)?,
                        optimal_force: num("optimal_force", 1.0)?,
                    }
                }
                "TorqueActuator" => {
                    let body_a = match prop("bodyA").or_else(|| prop("socket_bodyA")) {
                        Some(n) => self.body_named(n)?,
                        None => return Err(ModelError::at(Invalid, f, "TorqueActuator needs <bodyA>")),
                    };
                    let body_b = match prop("bodyB").or_else(|| prop("socket_bodyB")) {
                        Some(n) => self.body_named(n)?,
                        None => 0,
                    };
                    Force::TorqueActuator {
                        body_a,
                        body_b,
                        axis: vec3_prop(prop("axis"), Vector3::z())?,
                        torque_is_global: boolean("torque_is_global", true)?,
                        optimal_force: num("optimal_force", 1.0)?,
                    }
                }
                "CoordinateLimitForce" => {
                    let c = prop("coordinate").map(xml::text).unwrap_or("");
                    Force::CoordinateLimitForce {
                        coordinate: self.coordinate_by_path(f, c)?,
                        upper_stiffness: num("upper_stiffness", 1.0)?,
                        upper_limit: num("upper_limit", 0.0)?,
                        lower_stiffness: num("lower_stiffness", 1.0)?,
                        lower_limit: num("lower_limit", 0.0)?,
                        damping: num("damping", 0.001)?,
                        transition: num("transition", 0.1)?,
                        compute_dissipation_energy: boolean("compute_dissipation_energy", false)?,
                    }
                }
                "SpringGeneralizedForce" => {
                    let c = prop("coordinate").map(xml::text).unwrap_or("");
                    Force::SpringGeneralizedForce {
                        coordinate: self.coordinate_by_path(f, c)?,
                        stiffness: num("stiffness", 0.0)?,
                        rest_length: num("rest_length", 0.0)?,
                        viscosity: num("viscosity", 0.0)?,
                    }
                }
                "ExpressionBasedCoordinateForce" => {
                    let c = prop("coordinate").map(xml::text).unwrap_or("");
                    Force::ExpressionBasedCoordinateForce {
                        coordinate: self.coordinate_by_path(f, c)?,
                        expression: prop("expression").map(xml::text).unwrap_or("0").to_string(),
                    }
                }
                other => {
                    return Err(ModelError::at(Unsupported, f, format!("force element {other} is not supported"))
                        .with_hint("supported: muscles, PathActuator, CoordinateActuator, PointActuator, TorqueActuator, CoordinateLimitForce, SpringGeneralizedForce, ExpressionBasedCoordinateForce"))
                }
            }
        };
        if let Some(of) = force.optimal_force() {
            if !of.is_finite() || of == 0.0 {
                return Err(ModelError::at(
                    Invalid,
                    f,
                    format!("optimal_force {of} must be finite and non-zero"),
                ));
            }
        }
        // OpenSim's control bounds: Actuator −∞..∞, Muscle 0..1, a Thelen2003Muscle from its
        // minimum activation, a Millard2012EquilibriumMuscle from 0.01 (its constructor sets
        // min_control to the default minimum_activation before the file is read, so a file's
        // own minimum_activation does not move it).
        let default_range = match &force {
            Force::Muscle { parameters, .. } => {
                let lower = match (&parameters.thelen, &parameters.millard) {
                    (Some(t), _) => t.minimum_activation,
                    (None, Some(_)) => 0.01,
                    (None, None) => 0.0,
                };
                [lower, 1.0]
            }
            _ => [f64::NEG_INFINITY, f64::INFINITY],
        };
        let bound = |tag: &str, dflt: f64| -> Result<f64, ModelError> {
            match prop(tag) {
                Some(n) if !xml::text(n).is_empty() => xml::bound_value(n),
                _ => Ok(dflt),
            }
        };
        let control_range = if force.is_actuator() {
            [
                bound("min_control", default_range[0])?,
                bound("max_control", default_range[1])?,
            ]
        } else {
            [f64::NEG_INFINITY, f64::INFINITY]
        };
        if control_range[0].is_nan()
            || control_range[1].is_nan()
            || control_range[0] > control_range[1]
        {
            return Err(ModelError::at(
                Invalid,
                f,
                format!(
                    "min_control {} and max_control {} are not a range",
                    control_range[0], control_range[1]
                ),
            )
            .with_hint("min_control must not exceed max_control"));
        }
        Ok(Some(ForceElement {
            name,
            class,
            applies_force,
            force,
            from_actuator_file: false,
            control_range,
        }))
    }
}

fn vec3_prop(n: Option<Node>, dflt: Vector3<f64>) -> Result<Vector3<f64>, ModelError> {
    match n {
        Some(n) if !xml::text(n).is_empty() => xml::vec3(n),
        _ => Ok(dflt),
    }
}

/// A Millard2012EquilibriumMuscle's curve properties: the muscle's own (`prop`, `num` and
/// `boolean` read the element or its class's `<defaults>` entry) and those of its
/// `<ActiveForceLengthCurve>` and `<ForceVelocityCurve>` children; absent elements take
/// OpenSim's defaults, unreadable ones are located errors.
fn millard_curves<'a, 'i>(
    prop: &dyn Fn(&str) -> Option<Node<'a, 'i>>,
    num: &dyn Fn(&str, f64) -> Result<f64, ModelError>,
    boolean: &dyn Fn(&str, bool) -> Result<bool, ModelError>,
) -> Result<MillardCurves, ModelError> {
    let d = MillardCurves::default();
    let curve_num = |curve: &str, tag: &str, dflt: f64| -> Result<f64, ModelError> {
        match prop(curve).and_then(|c| xml::child(c, tag)) {
            Some(n) if !xml::text(n).is_empty() => xml::f64_value(n),
            _ => Ok(dflt),
        }
    };
    let curve_opt = |curve: &str, tag: &str| -> Result<Option<f64>, ModelError> {
        match prop(curve).and_then(|c| xml::child(c, tag)) {
            Some(n) if !xml::text(n).is_empty() => xml::f64_value(n).map(Some),
            _ => Ok(None),
        }
    };
    let fal = "ActiveForceLengthCurve";
    let fv = "ForceVelocityCurve";
    let fpe = "FiberForceLengthCurve";
    Ok(MillardCurves {
        fiber_damping: num("fiber_damping", d.fiber_damping)?,
        ignore_tendon_compliance: boolean("ignore_tendon_compliance", d.ignore_tendon_compliance)?,
        ignore_activation_dynamics: boolean(
            "ignore_activation_dynamics",
            d.ignore_activation_dynamics,
        )?,
        minimum_activation: num("minimum_activation", d.minimum_activation)?,
        maximum_pennation_angle: num("maximum_pennation_angle", d.maximum_pennation_angle)?,
        min_norm_active_fiber_length: curve_num(
            fal,
            "min_norm_active_fiber_length",
            d.min_norm_active_fiber_length,
        )?,
        transition_norm_fiber_length: curve_num(
            fal,
            "transition_norm_fiber_length",
            d.transition_norm_fiber_length,
        )?,
        max_norm_active_fiber_length: curve_num(
            fal,
            "max_norm_active_fiber_length",
            d.max_norm_active_fiber_length,
        )?,
        shallow_ascending_slope: curve_num(
            fal,
            "shallow_ascending_slope",
            d.shallow_ascending_slope,
        )?,
        minimum_value: curve_num(fal, "minimum_value", d.minimum_value)?,
        concentric_slope_at_vmax: curve_num(
            fv,
            "concentric_slope_at_vmax",
            d.concentric_slope_at_vmax,
        )?,
        concentric_slope_near_vmax: curve_num(
            fv,
            "concentric_slope_near_vmax",
            d.concentric_slope_near_vmax,
        )?,
        isometric_slope: curve_num(fv, "isometric_slope", d.isometric_slope)?,
        eccentric_slope_at_vmax: curve_num(
            fv,
            "eccentric_slope_at_vmax",
            d.eccentric_slope_at_vmax,
        )?,
        eccentric_slope_near_vmax: curve_num(
            fv,
            "eccentric_slope_near_vmax",
            d.eccentric_slope_near_vmax,
        )?,
        max_eccentric_velocity_force_multiplier: curve_num(
            fv,
            "max_eccentric_velocity_force_multiplier",
            d.max_eccentric_velocity_force_multiplier,
        )?,
        concentric_curviness: curve_num(fv, "concentric_curviness", d.concentric_curviness)?,
        eccentric_curviness: curve_num(fv, "eccentric_curviness", d.eccentric_curviness)?,
        passive_strain_at_zero_force: curve_num(
            fpe,
            "strain_at_zero_force",
            d.passive_strain_at_zero_force,
        )?,
        passive_strain_at_one_norm_force: curve_num(
            fpe,
            "strain_at_one_norm_force",
            d.passive_strain_at_one_norm_force,
        )?,
        passive_stiffness_at_low_force: curve_opt(fpe, "stiffness_at_low_force")?,
        passive_stiffness_at_one_norm_force: curve_opt(fpe, "stiffness_at_one_norm_force")?,
        passive_curviness: curve_opt(fpe, "curviness")?,
    })
}
