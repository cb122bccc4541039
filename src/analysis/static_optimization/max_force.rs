//! A muscle's force capacity in static optimization: the active fiber force along the tendon
//! at full activation with a rigid tendon, from the path's length and lengthening speed alone
//! (OpenSim 4.6 `Thelen2003Muscle::calcInextensibleTendonActiveFiberForce`, with
//! `MuscleFixedWidthPennationModel`), step by step in OpenSim's order of operations.
//!
//! * fiber length along the tendon l_AT = l_MT − l_s; fiber length l_f = √(h² + l_AT²) with the
//!   parallelogram height h = l_opt·sin α_opt, or the minimum fiber length l_min = h / sin α_max
//!   (1 % of l_opt for a muscle without maximum pennation) when l_AT < l_min·cos α_max;
//! * no force unless l_f > l_min; the pennation angle α = asin(h / l_f) (α_max when
//!   h / l_f ≥ sin α_max; 0 for an unpennated muscle); fiber velocity v_f = v_MT·cos α;
//! * f_AL = exp(−(l̃ − 1)² / KshapeActive), l̃ = max(l_min, l_f) / l_opt;
//! * f_V from Newton on Thelen's force–velocity equation (`calcfvInv`, tolerance 1e-6 on the
//!   normalized velocity, at most 100 steps; linear extrapolation beyond F = 0 and
//!   F = threshold·a·f_AL·Flen);
//! * Fmax = F_iso·f_AL·f_V·cos α.
//!
//! Tendon compliance and the muscle's states play no part; the passive fiber force is not part
//! of the capacity (with the passive fiber force option it is a known force,
//! [`thelen_passive_force`]).

use crate::model::force::{MuscleParameters, ThelenCurves};

/// `SimTK::SignificantReal` (ε^(7/8) for double).
const SIGNIFICANT_REAL: f64 = 1.887_379_141_862_766e-14;
const FV_TOLERANCE: f64 = 1e-6;
const FV_MAX_ITERATIONS: usize = 100;

/// The quantities of one muscle's force capacity at a frame (SI units; the multipliers are
/// dimensionless). `fiber_velocity`, `pennation_angle`, `active_force_length` and
/// `force_velocity` are `None` where the fiber is at its minimum length (no force).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaxActiveForce {
    pub fiber_length: f64,
    pub pennation_angle: Option<f64>,
    pub fiber_velocity: Option<f64>,
    pub active_force_length: Option<f64>,
    pub force_velocity: Option<f64>,
    /// The force along the tendon at activation 1 (N).
    pub max_force: f64,
}

/// A muscle's elastic passive fiber force with a rigid tendon at a path length (the
/// passive fiber force option of static optimization): the fiber length the capacity uses,
/// the cosine of the pennation angle there, the passive force–length multiplier f_PE at the
/// normalized fiber length, and F_iso·f_PE·cos α along the tendon (N).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PassiveFiberForce {
    pub fiber_length: f64,
    pub cos_pennation_angle: f64,
    pub multiplier: f64,
    pub force_along_tendon: f64,
}

/// Thelen2003Muscle's passive force–length multiplier (`calcfpe`): 0 up to the optimal
/// length, (exp(kPE·(l̃ − 1)/e0) − 1) / (exp(kPE) − 1) beyond.
pub fn thelen_passive_multiplier(t: &ThelenCurves, norm_length: f64) -> f64 {
    let e0 = t.fmax_muscle_strain;
    let kpe = t.kshape_passive;
    if norm_length > 1.0 {
        let t5 = (kpe * (norm_length - 1.0) / e0).exp();
        let t7 = kpe.exp();
        (t5 - 1.0) / (t7 - 1.0)
    } else {
        0.0
    }
}

/// Checks Thelen2003Muscle's passive curve properties as OpenSim does when it finalizes the
/// muscle.
// `!(x > 0)` so that a NaN fails, as in OpenSim.
#[allow(clippy::neg_cmp_op_on_partial_ord)]
pub fn check_thelen_passive(t: &ThelenCurves) -> Result<(), String> {
    if !(t.fmax_muscle_strain > 0.0) {
        return Err(format!(
            "FmaxMuscleStrain must be greater than zero (it is {})",
            t.fmax_muscle_strain
        ));
    }
    if !(t.kshape_passive > 0.0) {
        return Err(format!(
            "KshapePassive must be greater than zero (it is {})",
            t.kshape_passive
        ));
    }
    Ok(())
}

/// A Thelen2003Muscle's passive fiber force along the tendon with the tendon at its slack
/// length: the fiber length of the fixed-width pennation model (its minimum length where the
/// fiber would be shorter), F_iso·f_PE(l_f / l_opt)·cos α, as OpenSim's
/// `getPassiveFiberForceAlongTendon` at that fiber length (Thelen has no fiber damping).
pub fn thelen_passive_force(
    p: &MuscleParameters,
    t: &ThelenCurves,
    mtu_length: f64,
) -> PassiveFiberForce {
    let pennation = Pennation::new(p, t);
    let fiber_length = pennation.fiber_length(mtu_length, p.tendon_slack_length);
    let cos_phi = pennation.angle(fiber_length).cos();
    let multiplier = thelen_passive_multiplier(t, fiber_length / p.optimal_fiber_length);
    PassiveFiberForce {
        fiber_length,
        cos_pennation_angle: cos_phi,
        multiplier,
        force_along_tendon: multiplier * p.max_isometric_force * cos_phi,
    }
}

/// The force–velocity inversion did not converge (OpenSim throws "Solver for force-velocity
/// multiplier failed to converge").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceVelocityDiverged {
    pub normalized_fiber_velocity: f64,
}

/// The fixed-width pennation model's constants.
struct Pennation {
    height: f64,
    max_sin: f64,
    max_angle: f64,
    optimal_angle: f64,
    min_length: f64,
    min_length_along_tendon: f64,
}

impl Pennation {
    fn new(p: &MuscleParameters, t: &ThelenCurves) -> Self {
        let height = p.optimal_fiber_length * p.pennation_angle_at_optimal.sin();
        let max_sin = t.maximum_pennation_angle.sin();
        let min_length = if t.maximum_pennation_angle > SIGNIFICANT_REAL {
            height / max_sin
        } else {
            p.optimal_fiber_length * 0.01
        };
        Pennation {
            height,
            max_sin,
            max_angle: t.maximum_pennation_angle,
            optimal_angle: p.pennation_angle_at_optimal,
            min_length,
            min_length_along_tendon: min_length * t.maximum_pennation_angle.cos(),
        }
    }

    fn fiber_length(&self, mtu_length: f64, tendon_length: f64) -> f64 {
        let along_tendon = mtu_length - tendon_length;
        if along_tendon >= self.min_length_along_tendon {
            (self.height * self.height + along_tendon * along_tendon).sqrt()
        } else {
            self.min_length
        }
    }

    fn angle(&self, fiber_length: f64) -> f64 {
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

/// A Thelen2003Muscle's static-optimization force capacity at path length `mtu_length` (m)
/// and lengthening speed `mtu_speed` (m/s).
// `!(l_f > l_min)` as OpenSim tests it: a NaN length gives no force.
#[allow(clippy::neg_cmp_op_on_partial_ord)]
pub fn thelen_max_active_force(
    p: &MuscleParameters,
    t: &ThelenCurves,
    mtu_length: f64,
    mtu_speed: f64,
) -> Result<MaxActiveForce, ForceVelocityDiverged> {
    let pennation = Pennation::new(p, t);
    let fiber_length = pennation.fiber_length(mtu_length, p.tendon_slack_length);
    let mut out = MaxActiveForce {
        fiber_length,
        pennation_angle: None,
        fiber_velocity: None,
        active_force_length: None,
        force_velocity: None,
        max_force: 0.0,
    };
    if !(fiber_length > pennation.min_length) {
        return Ok(out);
    }
    let phi = pennation.angle(fiber_length);
    // Rigid tendon: the tendon's velocity is 0.
    let fiber_velocity = (mtu_speed - 0.0) * phi.cos();
    // calcActiveFiberForceAlongTendon(1, l_f, v_f); activation 1 is inside [a_min, 1].
    let activation = 1.0;
    let clamped = pennation.min_length.max(fiber_length);
    let norm_length = clamped / p.optimal_fiber_length;
    let norm_velocity = fiber_velocity / (p.optimal_fiber_length * p.max_contraction_velocity);
    let x = (norm_length - 1.0) * (norm_length - 1.0);
    let fal = (-x / t.kshape_active).exp();
    let fv = force_velocity_inverse(t, activation, fal, norm_velocity)?;
    let phi = pennation.angle(fiber_length);
    out.pennation_angle = Some(phi);
    out.fiber_velocity = Some(fiber_velocity);
    out.active_force_length = Some(fal);
    out.force_velocity = Some(fv);
    out.max_force = p.max_isometric_force * activation * fal * fv * phi.cos();
    Ok(out)
}

/// Thelen's normalized fiber velocity for the active force `fm` = a·f_AL·f_V (`calcdlceN`),
/// and its derivative with respect to `fm` (`calcDdlceDaFalFv`).
fn velocity_and_slope(t: &ThelenCurves, a: f64, fal: f64, fm: f64) -> (f64, f64) {
    let af = t.af;
    let afl = a * fal;
    let flen = t.flen;
    let asy_c = 0.0;
    let asy_e = afl * flen;
    let threshold = t.fv_linear_extrap_threshold;
    let shape = 0.25 + 0.75 * a;
    let b_and_db = |f: f64| {
        if f <= afl {
            (afl + f / af, 1.0 / af)
        } else {
            (
                ((2.0 + 2.0 / af) * (afl * flen - f)) / (flen - 1.0),
                (-(2.0 + 2.0 / af)) / (flen - 1.0),
            )
        }
    };
    if fm > asy_c && fm < asy_e * threshold {
        let (b, db) = b_and_db(fm);
        let v = shape * (fm - afl) / b;
        let slope = shape * (1.0) / b - (shape * (fm - afl) / (b * b)) * db;
        (v, slope)
    } else {
        // Linear extrapolation from the last point where Thelen's equation holds.
        let (fm0, b, db) = if fm <= asy_c {
            (asy_c, afl + asy_c / af, 1.0 / af)
        } else {
            let fm0 = threshold * asy_e;
            let b = ((2.0 + 2.0 / af) * (afl * flen - fm0)) / (flen - 1.0);
            let db = (-(2.0 + 2.0 / af)) / (flen - 1.0);
            (fm0, b, db)
        };
        let v0 = shape * (fm0 - afl) / b;
        let slope = shape * (1.0) / b - (shape * (fm0 - afl) / (b * b)) * db;
        (v0 + slope * (fm - fm0), slope)
    }
}

/// `calcfvInv(a, f_AL, ṽ, 1e-6, 100)`: Newton on the active force from F = a·f_AL; the
/// multiplier max(0, F / (a·f_AL)).
fn force_velocity_inverse(
    t: &ThelenCurves,
    a: f64,
    fal: f64,
    norm_velocity: f64,
) -> Result<f64, ForceVelocityDiverged> {
    let mut ferr: f64 = 1.0;
    let mut iterations = 0;
    let mut fm = 1.0 * a * fal;
    while ferr.abs() >= FV_TOLERANCE && iterations < FV_MAX_ITERATIONS {
        let (v, slope) = velocity_and_slope(t, a, fal, fm);
        ferr = v - norm_velocity;
        if slope.abs() > SIGNIFICANT_REAL {
            fm += -ferr / slope;
        }
        iterations += 1;
    }
    if ferr.abs() < FV_TOLERANCE {
        Ok(0.0f64.max(fm / (a * fal)))
    } else {
        Err(ForceVelocityDiverged {
            normalized_fiber_velocity: norm_velocity,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn soleus_like() -> (MuscleParameters, ThelenCurves) {
        (
            MuscleParameters {
                max_isometric_force: 2839.0,
                optimal_fiber_length: 0.05,
                tendon_slack_length: 0.25,
                pennation_angle_at_optimal: 0.4363,
                max_contraction_velocity: 10.0,
                thelen: None,
                millard: None,
                degroote: None,
            },
            ThelenCurves {
                kshape_active: 0.5,
                af: 0.3,
                flen: 1.8,
                fv_linear_extrap_threshold: 0.95,
                maximum_pennation_angle: 0.1f64.acos(),
                minimum_activation: 0.01,
                fmax_muscle_strain: 0.6,
                kshape_passive: 5.0,
            },
        )
    }

    /// At optimal fiber length and no velocity: F_iso·cos α_opt exactly (f_AL = f_V = 1).
    #[test]
    fn isometric_at_optimal_length_is_fiso_cos_alpha() {
        let (p, t) = soleus_like();
        let l_mt =
            p.tendon_slack_length + p.optimal_fiber_length * p.pennation_angle_at_optimal.cos();
        let f = thelen_max_active_force(&p, &t, l_mt, 0.0).unwrap();
        assert!((f.fiber_length - p.optimal_fiber_length).abs() < 1e-15);
        assert_eq!(f.force_velocity, Some(1.0));
        let expected = p.max_isometric_force * p.pennation_angle_at_optimal.cos();
        assert!(
            (f.max_force - expected).abs() < 1e-9 * expected,
            "{}",
            f.max_force
        );
    }

    /// Shortening lowers the capacity, lengthening raises it towards Flen (Thelen's curve),
    /// and a fiber at its minimum length has none.
    #[test]
    fn velocity_and_minimum_length() {
        let (p, t) = soleus_like();
        let l_mt =
            p.tendon_slack_length + p.optimal_fiber_length * p.pennation_angle_at_optimal.cos();
        let iso = thelen_max_active_force(&p, &t, l_mt, 0.0)
            .unwrap()
            .max_force;
        let short = thelen_max_active_force(&p, &t, l_mt, -0.1).unwrap();
        let long = thelen_max_active_force(&p, &t, l_mt, 0.1).unwrap();
        assert!(short.max_force < iso && long.max_force > iso);
        assert!(long.force_velocity.unwrap() < t.flen);
        // The inversion: Thelen's velocity at the found force is the given one.
        let fv = short.force_velocity.unwrap();
        let fal = short.active_force_length.unwrap();
        let (v, _) = velocity_and_slope(&t, 1.0, fal, fal * fv);
        let target =
            short.fiber_velocity.unwrap() / (p.optimal_fiber_length * p.max_contraction_velocity);
        assert!((v - target).abs() < FV_TOLERANCE);
        let squashed = thelen_max_active_force(&p, &t, p.tendon_slack_length, 0.0).unwrap();
        assert_eq!(squashed.max_force, 0.0);
        assert_eq!(squashed.force_velocity, None);
    }
}
