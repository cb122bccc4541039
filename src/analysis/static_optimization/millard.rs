//! A Millard2012EquilibriumMuscle's force capacity in static optimization (OpenSim 4.6
//! `Millard2012EquilibriumMuscle::calcInextensibleTendonActiveFiberForce(s, 1)`), from the
//! path's length and lengthening speed alone:
//!
//! * the curves as OpenSim finalizes the muscle: the damped model (fiber_damping ≥ 0.001) or
//!   a rigid tendon sets the active force–length curve's minimum value and the force–velocity
//!   curve's end slopes to 0 where they are above it; the undamped model with an elastic
//!   tendon raises the minimum value to 0.1 and the end slopes to half the slopes near vmax.
//!   The tendon model of the file decides which rules apply, although SO's capacity always
//!   takes the tendon as rigid;
//! * fiber length from the fixed-width pennation model with the tendon at its slack length
//!   (its own minimum length where the fiber would be shorter), pennation angle α from it,
//!   fiber velocity v_MT·cos α;
//! * no force unless the fiber is longer than the muscle's minimum fiber length
//!   max(min_norm_active_fiber_length·l_opt, the pennation model's minimum);
//! * F = F_iso·(a·f_AL(l̃)·f_V(ṽ))·cos α', a = 1 clamped to [minimum_activation, 1],
//!   l̃ = l_f / l_opt, ṽ = v_f / (l_opt·vmax). OpenSim evaluates α' as the pennation angle
//!   at a fiber *length* equal to the normalized length l̃ (calcActiveFiberForceAlongTendon
//!   passes lceN to calcPennationAngle), not at l_f; this is reproduced, since the capacity is
//!   meant to be OpenSim's. For l_opt well below 1 m α' is much smaller than α.
//!
//! The fiber damping force, the passive fiber force and tendon compliance play no part in the
//! capacity. With the passive fiber force option the elastic passive force is a known force
//! ([`MillardMuscle::passive_force`]): the FiberForceLengthCurve at the fiber length (clamped
//! to the minimum fiber length, as OpenSim's rigid-tendon muscle clamps it), along the tendon
//! with the pennation angle at that length (OpenSim's `getPassiveFiberElasticForceAlongTendon`).

// The property checks are written `!(valid)` so that a NaN fails them, as in OpenSim.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::analysis::static_optimization::bezier::{CurveError, SmoothSegmentedFunction, SQRT_EPS};
use crate::analysis::static_optimization::{MaxActiveForce, PassiveFiberForce};
use crate::model::force::{MillardCurves, MuscleParameters};

/// `SimTK::SignificantReal`.
const SIGNIFICANT_REAL: f64 = 1.887_379_141_862_766e-14;
/// Below this fiber damping the muscle is the undamped model (OpenSim's constant).
const MIN_NONZERO_DAMPING: f64 = 0.001;

/// MuscleFixedWidthPennationModel's constants.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct FixedWidthPennation {
    height: f64,
    max_sin: f64,
    max_angle: f64,
    optimal_angle: f64,
    min_length: f64,
    min_length_along_tendon: f64,
}

impl FixedWidthPennation {
    pub(crate) fn new(
        optimal_fiber_length: f64,
        optimal_angle: f64,
        max_angle: f64,
    ) -> Result<Self, CurveError> {
        if !(optimal_fiber_length > 0.0) {
            return Err(CurveError(format!(
                "optimal_fiber_length must be > 0 (it is {optimal_fiber_length})"
            )));
        }
        if !(0.0..=std::f64::consts::FRAC_PI_2 - SIGNIFICANT_REAL).contains(&optimal_angle) {
            return Err(CurveError(format!(
                "pennation_angle_at_optimal must be in [0, pi/2) (it is {optimal_angle})"
            )));
        }
        if !(0.0..=std::f64::consts::FRAC_PI_2).contains(&max_angle) {
            return Err(CurveError(format!(
                "maximum_pennation_angle must be in [0, pi/2] (it is {max_angle})"
            )));
        }
        let height = optimal_fiber_length * optimal_angle.sin();
        let max_sin = max_angle.sin();
        let min_length = if max_angle > SIGNIFICANT_REAL {
            height / max_sin
        } else {
            optimal_fiber_length * 0.01
        };
        Ok(FixedWidthPennation {
            height,
            max_sin,
            max_angle,
            optimal_angle,
            min_length,
            min_length_along_tendon: min_length * max_angle.cos(),
        })
    }

    /// `calcFiberLength(l_MT, l_T)`.
    pub(crate) fn fiber_length(&self, mtu_length: f64, tendon_length: f64) -> f64 {
        let along_tendon = mtu_length - tendon_length;
        if along_tendon >= self.min_length_along_tendon {
            (self.height * self.height + along_tendon * along_tendon).sqrt()
        } else {
            self.min_length
        }
    }

    /// `calcPennationAngle(l_f)`.
    pub(crate) fn angle(&self, fiber_length: f64) -> f64 {
        if self.optimal_angle > f64::EPSILON {
            if fiber_length > self.min_length {
                let sin_phi = self.height / fiber_length;
                if sin_phi < self.max_sin {
                    sin_phi.asin()
                } else {
                    self.max_angle
                }
            } else {
                self.max_angle
            }
        } else {
            0.0
        }
    }
}

/// A Millard2012EquilibriumMuscle ready to give its capacity: its finalized curves and
/// constants.
#[derive(Debug, Clone, PartialEq)]
pub struct MillardMuscle {
    max_isometric_force: f64,
    optimal_fiber_length: f64,
    tendon_slack_length: f64,
    max_contraction_velocity: f64,
    activation_floor: f64,
    pennation: FixedWidthPennation,
    min_fiber_length: f64,
    active_force_length: SmoothSegmentedFunction,
    force_velocity: SmoothSegmentedFunction,
    /// The FiberForceLengthCurve, built by [`MillardMuscle::with_passive_curve`] only.
    fiber_force_length: Option<SmoothSegmentedFunction>,
}

impl MillardMuscle {
    /// Builds the muscle as OpenSim's `extendFinalizeFromProperties` does; `min_control` is the
    /// muscle's lower control bound (OpenSim refuses one below the minimum activation). The
    /// error says what OpenSim would refuse.
    pub fn new(
        p: &MuscleParameters,
        c: &MillardCurves,
        min_control: f64,
    ) -> Result<Self, CurveError> {
        for (name, v) in [
            ("max_isometric_force", p.max_isometric_force),
            ("tendon_slack_length", p.tendon_slack_length),
            ("max_contraction_velocity", p.max_contraction_velocity),
        ] {
            if !v.is_finite() {
                return Err(CurveError(format!("{name} is missing or not finite")));
            }
        }
        if c.concentric_slope_near_vmax < SQRT_EPS {
            return Err(CurveError(format!(
                "ForceVelocityCurve: concentric_slope_near_vmax cannot be less than sqrt(eps) = 1.49e-8 (it is {})",
                c.concentric_slope_near_vmax
            )));
        }
        if c.eccentric_slope_near_vmax < SQRT_EPS {
            return Err(CurveError(format!(
                "ForceVelocityCurve: eccentric_slope_near_vmax cannot be less than sqrt(eps) = 1.49e-8 (it is {})",
                c.eccentric_slope_near_vmax
            )));
        }
        let damped = c.fiber_damping >= MIN_NONZERO_DAMPING;
        let mut minimum_activation = c.minimum_activation;
        let mut minimum_value = c.minimum_value;
        let mut con_at_vmax = c.concentric_slope_at_vmax;
        let mut ecc_at_vmax = c.eccentric_slope_at_vmax;
        if !c.ignore_tendon_compliance && !damped {
            // The classic Hill model with an elastic tendon needs a curve it can invert.
            if minimum_activation < 0.01 {
                return Err(CurveError(format!(
                    "minimum_activation cannot be less than 0.01 for the undamped model with an elastic tendon (it is {minimum_activation})"
                )));
            }
            if min_control < minimum_activation {
                return Err(CurveError(format!(
                    "min_control ({min_control}) cannot be less than minimum_activation ({minimum_activation})"
                )));
            }
            if minimum_value < 0.1 {
                minimum_value = 0.1;
            }
            let near = c.concentric_slope_near_vmax;
            if con_at_vmax < near * 0.5 {
                con_at_vmax = near * 0.5;
            }
            let near = c.eccentric_slope_near_vmax;
            if ecc_at_vmax < near * 0.5 {
                ecc_at_vmax = near * 0.5;
            }
        } else {
            let clamped = minimum_activation.clamp(0.0, 1.0);
            if minimum_activation > 0.0 && (clamped - minimum_activation).abs() > f64::EPSILON {
                minimum_activation = clamped;
            }
            if minimum_value > 0.0 {
                minimum_value = 0.0;
            }
            if con_at_vmax > 0.0 {
                con_at_vmax = 0.0;
            }
            if ecc_at_vmax > 0.0 {
                ecc_at_vmax = 0.0;
            }
            if !(minimum_activation >= 0.0) {
                return Err(CurveError(format!(
                    "minimum_activation cannot be less than zero (it is {minimum_activation})"
                )));
            }
            if min_control < minimum_activation {
                return Err(CurveError(format!(
                    "min_control ({min_control}) cannot be less than minimum_activation ({minimum_activation})"
                )));
            }
        }
        let force_velocity = SmoothSegmentedFunction::force_velocity(
            c.max_eccentric_velocity_force_multiplier,
            con_at_vmax,
            c.concentric_slope_near_vmax,
            c.isometric_slope,
            ecc_at_vmax,
            c.eccentric_slope_near_vmax,
            c.concentric_curviness,
            c.eccentric_curviness,
        )?;
        let active_force_length = SmoothSegmentedFunction::active_force_length(
            c.min_norm_active_fiber_length,
            c.transition_norm_fiber_length,
            1.0,
            c.max_norm_active_fiber_length,
            minimum_value,
            c.shallow_ascending_slope,
            1.0,
        )?;
        let pennation = FixedWidthPennation::new(
            p.optimal_fiber_length,
            p.pennation_angle_at_optimal,
            c.maximum_pennation_angle,
        )?;
        let min_active = c.min_norm_active_fiber_length * p.optimal_fiber_length;
        let min_fiber_length = SIGNIFICANT_REAL.max(min_active.max(pennation.min_length));
        // The activation model clamps to its own minimum_activation, which the muscle sets
        // only when activation dynamics are on (otherwise its default 0.01 stays).
        let activation_floor = if c.ignore_activation_dynamics {
            0.01
        } else {
            minimum_activation
        };
        Ok(MillardMuscle {
            max_isometric_force: p.max_isometric_force,
            optimal_fiber_length: p.optimal_fiber_length,
            tendon_slack_length: p.tendon_slack_length,
            max_contraction_velocity: p.max_contraction_velocity,
            activation_floor,
            pennation,
            min_fiber_length,
            active_force_length,
            force_velocity,
            fiber_force_length: None,
        })
    }

    /// Builds the muscle's FiberForceLengthCurve as OpenSim does (`ensureCurveUpToDate`): the
    /// optional stiffnesses and curviness all given, or none (then 0.2, 2 / (e1 − e0), 0.75).
    pub fn with_passive_curve(mut self, c: &MillardCurves) -> Result<Self, CurveError> {
        let e0 = c.passive_strain_at_zero_force;
        let e1 = c.passive_strain_at_one_norm_force;
        let (k_low, k_iso, curviness) = match (
            c.passive_stiffness_at_low_force,
            c.passive_stiffness_at_one_norm_force,
            c.passive_curviness,
        ) {
            (Some(low), Some(iso), Some(curviness)) => (low, iso, curviness),
            (None, None, None) => (0.2, 2.0 / (e1 - e0), 0.75),
            _ => {
                return Err(CurveError(
                    "FiberForceLengthCurve: the optional stiffness_at_low_force, stiffness_at_one_norm_force and curviness must either all be set or all be empty".into(),
                ))
            }
        };
        self.fiber_force_length = Some(SmoothSegmentedFunction::fiber_force_length(
            e0, e1, k_low, k_iso, curviness,
        )?);
        Ok(self)
    }

    /// The passive fiber force–length multiplier at normalized fiber length `x` (None unless
    /// [`MillardMuscle::with_passive_curve`] built the curve).
    pub fn passive_force_length(&self, x: f64) -> Option<Result<f64, CurveError>> {
        self.fiber_force_length.as_ref().map(|c| c.value(x))
    }

    /// The elastic passive fiber force along the tendon with a rigid tendon at path length
    /// `mtu_length` (m); None unless the passive curve was built.
    pub fn passive_force(&self, mtu_length: f64) -> Option<Result<PassiveFiberForce, CurveError>> {
        let curve = self.fiber_force_length.as_ref()?;
        let lce = self
            .pennation
            .fiber_length(mtu_length, self.tendon_slack_length)
            .max(self.min_fiber_length);
        let cos_phi = self.pennation.angle(lce).cos();
        Some(
            curve
                .value(lce / self.optimal_fiber_length)
                .map(|fpe| PassiveFiberForce {
                    fiber_length: lce,
                    cos_pennation_angle: cos_phi,
                    multiplier: fpe,
                    force_along_tendon: self.max_isometric_force * fpe * cos_phi,
                }),
        )
    }

    /// The muscle's minimum fiber length (m): no force at or below it.
    pub fn min_fiber_length(&self) -> f64 {
        self.min_fiber_length
    }

    /// The active force–length multiplier at normalized fiber length `x`.
    pub fn active_force_length(&self, x: f64) -> Result<f64, CurveError> {
        self.active_force_length.value(x)
    }

    /// The force–velocity multiplier at normalized fiber velocity `v`.
    pub fn force_velocity(&self, v: f64) -> Result<f64, CurveError> {
        self.force_velocity.value(v)
    }

    /// The force capacity at activation 1 with a rigid tendon, at path length `mtu_length`
    /// (m) and lengthening speed `mtu_speed` (m/s).
    pub fn max_active_force(
        &self,
        mtu_length: f64,
        mtu_speed: f64,
    ) -> Result<MaxActiveForce, CurveError> {
        let lce = self
            .pennation
            .fiber_length(mtu_length, self.tendon_slack_length);
        let phi = self.pennation.angle(lce);
        // Rigid tendon: the tendon's velocity is 0.
        let dlce = (mtu_speed - 0.0) * phi.cos();
        let mut out = MaxActiveForce {
            fiber_length: lce,
            pennation_angle: None,
            fiber_velocity: None,
            active_force_length: None,
            force_velocity: None,
            max_force: 0.0,
        };
        if dlce.is_nan() || lce <= self.min_fiber_length {
            return Ok(out);
        }
        let activation = clamp(self.activation_floor, 1.0, 1.0);
        let lce_n = lce / self.optimal_fiber_length;
        let dlce_n = dlce / (self.optimal_fiber_length * self.max_contraction_velocity);
        let fal = self.active_force_length.value(lce_n)?;
        let fv = self.force_velocity.value(dlce_n)?;
        // OpenSim's angle at the normalized length (see the module's note).
        let phi_force = self.pennation.angle(lce_n);
        let fa = self.max_isometric_force * (activation * fal * fv);
        out.pennation_angle = Some(phi);
        out.fiber_velocity = Some(dlce);
        out.active_force_length = Some(fal);
        out.force_velocity = Some(fv);
        out.max_force = fa * phi_force.cos();
        Ok(out)
    }
}

/// `SimTK::clamp(low, v, high)`.
fn clamp(low: f64, v: f64, high: f64) -> f64 {
    if v < low {
        low
    } else if v > high {
        high
    } else {
        v
    }
}
