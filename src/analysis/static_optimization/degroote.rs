//! A DeGrooteFregly2016Muscle's force capacity in static optimization (OpenSim 4.6
//! `DeGrooteFregly2016Muscle::calcInextensibleTendonActiveFiberForce(s, 1)`), from the path's
//! length and lengthening speed alone, with the muscle's closed-form curves (De Groote et al.
//! 2016, with OpenSim's corrected coefficients):
//!
//! * tendon at its slack length; fiber length along the tendon l_AT = l_MT − l_s, fiber length
//!   l_f = √(l_AT² + w²) with the constant fiber width w = l_opt·sin α_opt (no minimum length),
//!   cos α = l_AT / l_f;
//! * f_AL: the sum of three Gaussian-like curves b1·exp(−½(x − b2)² / (b3 + b4·x)²) at
//!   x = (l̃ − 1) / active_force_width_scale + 1;
//! * f_V = d1·ln(t + √(t² + 1)) + d4, t = d2·ṽ + d3, ṽ = v_MT·cos α / (vmax·l_opt);
//! * the capacity is the active FIBER force F_iso·(a·f_AL·f_V), a = 1: OpenSim returns
//!   `activeFiberForce`, not its projection on the tendon, so no cos α (unlike Thelen's and
//!   Millard's); reproduced as OpenSim computes it.
//!
//! The passive and damping forces play no part in the capacity. With the passive fiber force
//! option the elastic passive force is a known force ([`DeGrooteMuscle::passive_force`]):
//! F_iso·f_PE(l̃)·cos α along the tendon (OpenSim's `getPassiveFiberElasticForceAlongTendon`),
//! f_PE(l̃) = (exp(kPE·(l̃ − 1)/e0) − offset) / (exp(kPE) − offset), kPE = 4,
//! offset = exp(kPE·(0.2 − 1)/e0): 0 at l̃ = 0.2 and slightly negative below, as OpenSim
//! evaluates it; 0 with `ignore_passive_fiber_force`.

// The property checks are written `!(valid)` so that a NaN fails them, as in OpenSim.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::analysis::static_optimization::bezier::CurveError;
use crate::analysis::static_optimization::{MaxActiveForce, PassiveFiberForce};
use crate::model::force::{DeGrooteCurves, MuscleParameters};

/// The active force–length curve's coefficients (b1, b2, b3, b4) of its three terms.
const B: [[f64; 4]; 3] = [
    [
        0.815_067_113_424_354_2,
        1.055_033_428_970_575,
        0.162_384_573_599_574,
        0.063_303_448_465_465,
    ],
    [
        0.433_004_984_392_647,
        0.716_775_413_397_76,
        -0.029_947_116_970_696,
        0.200_356_847_296_188,
    ],
    [0.1, 1.0, 0.353_553_390_593_274, 0.0],
];
/// The force–velocity curve's coefficients.
const D1: f64 = -0.321_134_612_798_980_8;
const D2: f64 = -8.149;
const D3: f64 = -0.374;
const D4: f64 = 0.882_532_773_324_991_2;
/// The passive curve's exponent and the muscle's minimum normalized fiber length.
const K_PE: f64 = 4.0;
const MIN_NORM_FIBER_LENGTH: f64 = 0.2;
/// `SimTK::SignificantReal`.
const SIGNIFICANT_REAL: f64 = 1.887_379_141_862_766e-14;

/// A DeGrooteFregly2016Muscle ready to give its capacity.
#[derive(Debug, Clone, PartialEq)]
pub struct DeGrooteMuscle {
    max_isometric_force: f64,
    optimal_fiber_length: f64,
    tendon_slack_length: f64,
    max_contraction_velocity: f64,
    fiber_width: f64,
    width_scale: f64,
    passive_strain: f64,
    ignore_passive: bool,
}

impl DeGrooteMuscle {
    /// Checks the properties as OpenSim's `extendFinalizeFromProperties` does (those the
    /// capacity depends on).
    pub fn new(p: &MuscleParameters, c: &DeGrooteCurves) -> Result<Self, CurveError> {
        for (name, v) in [
            ("max_isometric_force", p.max_isometric_force),
            ("tendon_slack_length", p.tendon_slack_length),
            ("max_contraction_velocity", p.max_contraction_velocity),
        ] {
            if !v.is_finite() {
                return Err(CurveError(format!("{name} is missing or not finite")));
            }
        }
        if !(p.optimal_fiber_length > 0.0) {
            return Err(CurveError(format!(
                "optimal_fiber_length must be > 0 (it is {})",
                p.optimal_fiber_length
            )));
        }
        if !(c.passive_fiber_strain_at_one_norm_force > 0.0) {
            return Err(CurveError(format!(
                "passive_fiber_strain_at_one_norm_force must be greater than zero (it is {})",
                c.passive_fiber_strain_at_one_norm_force
            )));
        }
        if !(c.active_force_width_scale >= 1.0) {
            return Err(CurveError(format!(
                "active_force_width_scale must be >= 1 (it is {})",
                c.active_force_width_scale
            )));
        }
        let alpha = p.pennation_angle_at_optimal;
        if !(0.0..=std::f64::consts::FRAC_PI_2 - SIGNIFICANT_REAL).contains(&alpha) {
            return Err(CurveError(format!(
                "pennation_angle_at_optimal must be in [0, pi/2) (it is {alpha})"
            )));
        }
        Ok(DeGrooteMuscle {
            max_isometric_force: p.max_isometric_force,
            optimal_fiber_length: p.optimal_fiber_length,
            tendon_slack_length: p.tendon_slack_length,
            max_contraction_velocity: p.max_contraction_velocity,
            fiber_width: p.optimal_fiber_length * alpha.sin(),
            width_scale: c.active_force_width_scale,
            passive_strain: c.passive_fiber_strain_at_one_norm_force,
            ignore_passive: c.ignore_passive_fiber_force,
        })
    }

    /// The passive force–length multiplier at normalized fiber length `l`
    /// (`calcPassiveForceMultiplier`).
    pub fn passive_force_length(&self, l: f64) -> f64 {
        if self.ignore_passive {
            return 0.0;
        }
        let e0 = self.passive_strain;
        let offset = (K_PE * (MIN_NORM_FIBER_LENGTH - 1.0) / e0).exp();
        let denom = K_PE.exp() - offset;
        ((K_PE * (l - 1.0) / e0).exp() - offset) / denom
    }

    /// The elastic passive fiber force along the tendon with a rigid tendon at path length
    /// `mtu_length` (m).
    pub fn passive_force(&self, mtu_length: f64) -> PassiveFiberForce {
        let along = mtu_length - self.tendon_slack_length * 1.0;
        let width = self.fiber_width;
        let fiber_length = (along * along + width * width).sqrt();
        let cos_phi = along / fiber_length;
        let fpe = self.passive_force_length(fiber_length / self.optimal_fiber_length);
        PassiveFiberForce {
            fiber_length,
            cos_pennation_angle: cos_phi,
            multiplier: fpe,
            force_along_tendon: self.max_isometric_force * fpe * cos_phi,
        }
    }

    /// The active force–length multiplier at normalized fiber length `l`.
    pub fn active_force_length(&self, l: f64) -> f64 {
        let x = (l - 1.0) / self.width_scale + 1.0;
        let g = |b: &[f64; 4]| {
            let den = b[2] + b[3] * x;
            b[0] * (-0.5 * ((x - b[1]) * (x - b[1])) / (den * den)).exp()
        };
        g(&B[0]) + g(&B[1]) + g(&B[2])
    }

    /// The force–velocity multiplier at normalized fiber velocity `v`.
    pub fn force_velocity(v: f64) -> f64 {
        let t = D2 * v + D3;
        D1 * (t + (t * t + 1.0).sqrt()).ln() + D4
    }

    /// The force capacity at activation 1 with a rigid tendon, at path length `mtu_length`
    /// (m) and lengthening speed `mtu_speed` (m/s).
    pub fn max_active_force(&self, mtu_length: f64, mtu_speed: f64) -> MaxActiveForce {
        let tendon_length = self.tendon_slack_length * 1.0;
        let along = mtu_length - tendon_length;
        let width = self.fiber_width;
        let fiber_length = (along * along + width * width).sqrt();
        let norm_length = fiber_length / self.optimal_fiber_length;
        let cos_phi = along / fiber_length;
        let phi = (width / fiber_length).asin();
        let fal = self.active_force_length(norm_length);
        let tendon_velocity = self.tendon_slack_length * 0.0;
        let fiber_velocity = (mtu_speed - tendon_velocity) * cos_phi;
        let norm_velocity =
            fiber_velocity / (self.max_contraction_velocity * self.optimal_fiber_length);
        let fv = Self::force_velocity(norm_velocity);
        let activation = 1.0;
        MaxActiveForce {
            fiber_length,
            pennation_angle: Some(phi),
            fiber_velocity: Some(fiber_velocity),
            active_force_length: Some(fal),
            force_velocity: Some(fv),
            max_force: self.max_isometric_force * (activation * fal * fv),
        }
    }
}
