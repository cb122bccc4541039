//! OpenSim's muscle curves as it builds and evaluates them (OpenSim 4.6
//! `SmoothSegmentedFunction`, `SmoothSegmentedFunctionFactory`, `SegmentedQuinticBezierToolkit`):
//! a chain of quintic Bézier "corner" segments x(u), y(u), u ∈ [0, 1], continued linearly
//! outside its domain.
//!
//! y(x) needs u(x) on the segment that holds x. OpenSim samples each segment at 100 equally
//! spaced u, fits an interpolating cubic spline u(x) to the samples (SimTK's SplineFitter at
//! smoothing parameter 0) for a first guess, and refines it by Newton's method on x(u) − x
//! until |x(u) − x| ≤ 100 ε (at most 20 steps, u clamped to [0, 1]). The same spline (the
//! repository's GCVSPL port, [`GcvSpline::with_smoothing_parameter`]), the same Newton steps
//! and the same polynomial forms of the Bézier basis are used here, in OpenSim's order of
//! operations, so that the values are OpenSim's to rounding (bit for bit where the compiler
//! keeps the order).

// The parameter checks are written `!(valid)` so that a NaN fails them, as in OpenSim (where
// every comparison with NaN is false).
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::model::function::GcvSpline;

/// `SimTK::Eps`.
const EPS: f64 = f64::EPSILON;
/// `sqrt(SimTK::Eps)` (OpenSim's `rootEPS`, and `SimTK::SqrtEps`).
pub const SQRT_EPS: f64 = 1.490_116_119_384_765_6e-8;
/// Newton tolerance on x (`UTOL` = ε·100) and step limit (`MAXITER`).
const UTOL: f64 = EPS * 1e2;
const MAX_ITER: usize = 20;
/// Samples per segment for the u(x) splines (`NUM_SAMPLE_PTS`).
const SAMPLES: usize = 100;

/// Why a curve cannot be built or evaluated (OpenSim throws with a similar message).
#[derive(Debug, Clone, PartialEq)]
pub struct CurveError(pub String);

/// The six control points of one quintic Bézier segment, in x and in y.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Corner {
    x: [f64; 6],
    y: [f64; 6],
}

/// A built curve: its segments, their u(x) splines, and the linear continuations.
#[derive(Debug, Clone, PartialEq)]
pub struct SmoothSegmentedFunction {
    segments: Vec<Corner>,
    u_of_x: Vec<GcvSpline>,
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    dydx0: f64,
    dydx1: f64,
}

/// The quintic Bézier polynomial (order 0) and its u-derivative (order 1) at u, in the
/// expanded forms of `calcQuinticBezierCurveDerivU`.
fn bezier(u: f64, p: &[f64; 6]) -> f64 {
    let u5 = 1.0;
    let u4 = u;
    let u3 = u4 * u;
    let u2 = u3 * u;
    let u1 = u2 * u;
    let u0 = u1 * u;
    let t2 = u1 * 5.0;
    let t3 = u2 * 10.0;
    let t4 = u3 * 10.0;
    let t5 = u4 * 5.0;
    let t9 = u0 * 5.0;
    let t10 = u1 * 20.0;
    let t11 = u2 * 30.0;
    let t15 = u0 * 10.0;
    p[0] * (-u0 + t2 - t3 + t4 - t5 + u5 * 1.0)
        + p[1] * (t9 - t10 + t11 + u3 * (-20.0) + t5)
        + p[2] * (-t15 + u1 * 30.0 - t11 + t4)
        + p[3] * (t15 - t10 + t3)
        + p[4] * (-t9 + t2)
        + p[5] * u0 * 1.0
}

fn bezier_du(u: f64, p: &[f64; 6]) -> f64 {
    let t1 = u * u;
    let t2 = t1 * t1;
    let t4 = t1 * u;
    let t5 = t4 * 20.0;
    let t6 = t1 * 30.0;
    let t7 = u * 20.0;
    let t10 = t2 * 25.0;
    let t11 = t4 * 80.0;
    let t12 = t1 * 90.0;
    let t16 = t2 * 50.0;
    p[0] * (t2 * (-5.0) + t5 - t6 + t7 - 5.0)
        + p[1] * (t10 - t11 + t12 + u * (-40.0) + 5.0)
        + p[2] * (-t16 + t4 * 120.0 - t12 + t7)
        + p[3] * (t16 - t11 + t6)
        + p[4] * (-t10 + t5)
        + p[5] * t2 * 5.0
}

fn clamp_u(u: f64) -> f64 {
    u.clamp(0.0, 1.0)
}

/// `calcQuinticBezierCornerControlPoints`: the segment from (x0, y0) with slope dydx0 to
/// (x1, y1) with slope dydx1 that bends at the intersection of the two lines.
fn corner(
    x0: f64,
    y0: f64,
    dydx0: f64,
    x1: f64,
    y1: f64,
    dydx1: f64,
    curviness: f64,
) -> Result<Corner, CurveError> {
    if !(0.0..=1.0).contains(&curviness) {
        return Err(CurveError(format!(
            "a corner's curviness must be between 0 and 1 (it is {curviness})"
        )));
    }
    let xc = if (dydx0 - dydx1).abs() > SQRT_EPS {
        (y1 - y0 - x1 * dydx1 + x0 * dydx0) / (dydx0 - dydx1)
    } else {
        (x1 + x0) / 2.0
    };
    let yc = (xc - x1) * dydx1 + y1;
    let xcx0 = xc - x0;
    let ycy0 = yc - y0;
    let xcx1 = xc - x1;
    let ycy1 = yc - y1;
    let x0x1 = x1 - x0;
    let y0y1 = y1 - y0;
    let a = xcx0 * xcx0 + ycy0 * ycy0;
    let b = xcx1 * xcx1 + ycy1 * ycy1;
    let c = x0x1 * x0x1 + y0y1 * y0y1;
    // A corner must be C-shaped: the chord longer than either leg to the intersection.
    if !(c > a && c > b) {
        return Err(CurveError(format!(
            "the lines through ({x0}, {y0}) with slope {dydx0} and ({x1}, {y1}) with slope {dydx1} do not make a C-shaped corner"
        )));
    }
    let x0_mid = x0 + curviness * xcx0;
    let y0_mid = y0 + curviness * ycy0;
    let x1_mid = x1 + curviness * xcx1;
    let y1_mid = y1 + curviness * ycy1;
    Ok(Corner {
        x: [x0, x0_mid, x0_mid, x1_mid, x1_mid, x1],
        y: [y0, y0_mid, y0_mid, y1_mid, y1_mid, y1],
    })
}

/// `SmoothSegmentedFunctionFactory::scaleCurviness`.
fn scale_curviness(curviness: f64) -> f64 {
    0.1 + 0.8 * curviness
}

impl SmoothSegmentedFunction {
    #[allow(clippy::too_many_arguments)]
    fn new(
        segments: Vec<Corner>,
        x0: f64,
        x1: f64,
        y0: f64,
        y1: f64,
        dydx0: f64,
        dydx1: f64,
    ) -> Result<Self, CurveError> {
        let u: Vec<f64> = (0..SAMPLES)
            .map(|i| i as f64 / (SAMPLES - 1) as f64)
            .collect();
        let u_of_x = segments
            .iter()
            .map(|s| {
                let x: Vec<f64> = u.iter().map(|&ui| bezier(ui, &s.x)).collect();
                GcvSpline::with_smoothing_parameter(2, 0.0, x, u.clone())
                    .map_err(|e| CurveError(format!("a segment's x(u) cannot be inverted: {e}")))
            })
            .collect::<Result<_, _>>()?;
        Ok(SmoothSegmentedFunction {
            segments,
            u_of_x,
            x0,
            x1,
            y0,
            y1,
            dydx0,
            dydx1,
        })
    }

    /// `createFiberActiveForceLengthCurve(x0, x1, 1, x3, ylow, dydx, curviness)`: the active
    /// force–length multiplier of normalized fiber length (ActiveForceLengthCurve passes
    /// min, transition and max normalized lengths, the minimum value, the shallow ascending
    /// slope and curviness 1).
    pub fn active_force_length(
        x0: f64,
        x1: f64,
        x2: f64,
        x3: f64,
        ylow: f64,
        dydx: f64,
        curviness: f64,
    ) -> Result<Self, CurveError> {
        let root_eps = SQRT_EPS;
        if !(x0 >= 0.0 && x1 > x0 + root_eps && x2 > x1 + root_eps && x3 > x2 + root_eps) {
            return Err(CurveError(format!(
                "ActiveForceLengthCurve: 0 <= min_norm_active_fiber_length < transition_norm_fiber_length < 1 < max_norm_active_fiber_length must hold (they are {x0}, {x1}, {x3})"
            )));
        }
        if !(ylow >= 0.0) {
            return Err(CurveError(format!(
                "ActiveForceLengthCurve: minimum_value must be >= 0 (it is {ylow})"
            )));
        }
        let upper = (1.0 - ylow) / (x2 - x1);
        if !(dydx >= 0.0 && dydx < upper) {
            return Err(CurveError(format!(
                "ActiveForceLengthCurve: shallow_ascending_slope must be >= 0 and < {upper} (it is {dydx})"
            )));
        }
        if !(0.0..=1.0).contains(&curviness) {
            return Err(CurveError(format!(
                "ActiveForceLengthCurve: curviness must be between 0 and 1 (it is {curviness})"
            )));
        }
        let c = scale_curviness(curviness);
        // The shoulder, the steep and shallow ascending limbs, the plateau and the descending
        // limb (the factory's construction points).
        let x_delta = 0.05 * x2;
        let xs = x2 - x_delta;
        let y0 = 0.0;
        let dydx0 = 0.0;
        let y1 = 1.0 - dydx * (xs - x1);
        let dydx01 = 1.25 * (y1 - y0) / (x1 - x0);
        let x01 = x0 + 0.5 * (x1 - x0);
        let y01 = y0 + 0.5 * (y1 - y0);
        let x1s = x1 + 0.5 * (xs - x1);
        let y1s = y1 + 0.5 * (1.0 - y1);
        let dydx1s = dydx;
        let y2 = 1.0;
        let dydx2 = 0.0;
        let y3 = 0.0;
        let dydx3 = 0.0;
        let x23 = (x2 + x_delta) + 0.5 * (x3 - (x2 + x_delta));
        let y23 = y2 + 0.5 * (y3 - y2);
        let dydx23 = (y3 - y2) / ((x3 - x_delta) - (x2 + x_delta));
        let segments = vec![
            corner(x0, ylow, dydx0, x01, y01, dydx01, c)?,
            corner(x01, y01, dydx01, x1s, y1s, dydx1s, c)?,
            corner(x1s, y1s, dydx1s, x2, y2, dydx2, c)?,
            corner(x2, y2, dydx2, x23, y23, dydx23, c)?,
            corner(x23, y23, dydx23, x3, ylow, dydx3, c)?,
        ];
        Self::new(segments, x0, x3, ylow, ylow, 0.0, 0.0)
    }

    /// `createFiberForceLengthCurve(eZero, eIso, kLow, kIso, curviness)`: the passive fiber
    /// force–length multiplier of normalized fiber length (FiberForceLengthCurve), 0 up to
    /// 1 + eZero, 1 at 1 + eIso with slope kIso, linear beyond.
    pub fn fiber_force_length(
        e_zero: f64,
        e_iso: f64,
        k_low: f64,
        k_iso: f64,
        curviness: f64,
    ) -> Result<Self, CurveError> {
        if !(e_iso > e_zero) {
            return Err(CurveError(format!(
                "FiberForceLengthCurve: strain_at_one_norm_force ({e_iso}) must be greater than strain_at_zero_force ({e_zero})"
            )));
        }
        let k_lin = 1.0 / (e_iso - e_zero);
        if !(k_iso > k_lin) {
            return Err(CurveError(format!(
                "FiberForceLengthCurve: stiffness_at_one_norm_force must be greater than 1 / (strain_at_one_norm_force - strain_at_zero_force) = {k_lin} (it is {k_iso})"
            )));
        }
        if !(k_low > 0.0 && k_low < k_lin) {
            return Err(CurveError(format!(
                "FiberForceLengthCurve: stiffness_at_low_force must be greater than 0 and less than 1 / (strain_at_one_norm_force - strain_at_zero_force) = {k_lin} (it is {k_low})"
            )));
        }
        if !(0.0..=1.0).contains(&curviness) {
            return Err(CurveError(format!(
                "FiberForceLengthCurve: curviness must be between 0 and 1 (it is {curviness})"
            )));
        }
        let c = scale_curviness(curviness);
        let x_zero = 1.0 + e_zero;
        let y_zero = 0.0;
        let x_iso = 1.0 + e_iso;
        let y_iso = 1.0;
        let delta_x = (0.1 * (1.0 / k_iso)).min(0.1 * (x_iso - x_zero));
        let x_low = x_zero + delta_x;
        let x_foot = x_zero + 0.5 * (x_low - x_zero);
        let y_foot = 0.0;
        let y_low = y_foot + k_low * (x_low - x_foot);
        let segments = vec![
            corner(x_zero, y_zero, 0.0, x_low, y_low, k_low, c)?,
            corner(x_low, y_low, k_low, x_iso, y_iso, k_iso, c)?,
        ];
        Self::new(segments, x_zero, x_iso, y_zero, y_iso, 0.0, k_iso)
    }

    /// `createFiberForceVelocityCurve`: the force–velocity multiplier of normalized fiber
    /// velocity (−1 at the maximum shortening velocity, 1 at the maximum lengthening one).
    #[allow(clippy::too_many_arguments)]
    pub fn force_velocity(
        fmax_e: f64,
        dydx_c: f64,
        dydx_near_c: f64,
        dydx_iso: f64,
        dydx_e: f64,
        dydx_near_e: f64,
        conc_curviness: f64,
        ecc_curviness: f64,
    ) -> Result<Self, CurveError> {
        let checks: [(bool, String); 8] = [
            (
                fmax_e > 1.0,
                format!("max_eccentric_velocity_force_multiplier must be > 1 (it is {fmax_e})"),
            ),
            (
                (0.0..1.0).contains(&dydx_c),
                format!("concentric_slope_at_vmax must be >= 0 and < 1 (it is {dydx_c})"),
            ),
            (
                dydx_near_c > dydx_c && dydx_near_c <= 1.0,
                format!("concentric_slope_near_vmax must be > concentric_slope_at_vmax ({dydx_c}) and <= 1 (it is {dydx_near_c})"),
            ),
            (
                dydx_iso > 1.0,
                format!("isometric_slope must be > 1 (it is {dydx_iso})"),
            ),
            (
                dydx_e >= 0.0 && dydx_e < fmax_e - 1.0,
                format!("eccentric_slope_at_vmax must be >= 0 and < max_eccentric_velocity_force_multiplier - 1 ({}) (it is {dydx_e})", fmax_e - 1.0),
            ),
            (
                dydx_near_e >= dydx_e && dydx_near_e < fmax_e - 1.0,
                format!("eccentric_slope_near_vmax must be >= eccentric_slope_at_vmax ({dydx_e}) and < max_eccentric_velocity_force_multiplier - 1 ({}) (it is {dydx_near_e})", fmax_e - 1.0),
            ),
            (
                (0.0..=1.0).contains(&conc_curviness),
                format!("concentric_curviness must be between 0 and 1 (it is {conc_curviness})"),
            ),
            (
                (0.0..=1.0).contains(&ecc_curviness),
                format!("eccentric_curviness must be between 0 and 1 (it is {ecc_curviness})"),
            ),
        ];
        if let Some((_, why)) = checks.iter().find(|(ok, _)| !ok) {
            return Err(CurveError(format!("ForceVelocityCurve: {why}")));
        }
        let cc = scale_curviness(conc_curviness);
        let ce = scale_curviness(ecc_curviness);
        let (xc, yc) = (-1.0, 0.0);
        let x_near_c = -0.9;
        let y_near_c = yc + 0.5 * dydx_near_c * (x_near_c - xc) + 0.5 * dydx_c * (x_near_c - xc);
        let (x_iso, y_iso) = (0.0, 1.0);
        let (xe, ye) = (1.0, fmax_e);
        let x_near_e = 0.9;
        let y_near_e = ye + 0.5 * dydx_near_e * (x_near_e - xe) + 0.5 * dydx_e * (x_near_e - xe);
        let segments = vec![
            corner(xc, yc, dydx_c, x_near_c, y_near_c, dydx_near_c, cc)?,
            corner(x_near_c, y_near_c, dydx_near_c, x_iso, y_iso, dydx_iso, cc)?,
            corner(x_iso, y_iso, dydx_iso, x_near_e, y_near_e, dydx_near_e, ce)?,
            corner(x_near_e, y_near_e, dydx_near_e, xe, ye, dydx_e, ce)?,
        ];
        Self::new(segments, xc, xe, yc, ye, dydx_c, dydx_e)
    }

    /// The curve's value at x (`calcValue`); NaN for NaN. Fails only where OpenSim's Newton
    /// iteration for u fails (it throws).
    pub fn value(&self, x: f64) -> Result<f64, CurveError> {
        if x.is_nan() {
            return Ok(f64::NAN);
        }
        if x < self.x0 {
            return Ok(self.y0 + self.dydx0 * (x - self.x0));
        }
        if x > self.x1 {
            return Ok(self.y1 + self.dydx1 * (x - self.x1));
        }
        let n = self.segments.len();
        let idx = self
            .segments
            .iter()
            .position(|s| x >= s.x[0] && x < s.x[5])
            .or_else(|| (x == self.segments[n - 1].x[5]).then_some(n - 1))
            .ok_or_else(|| CurveError(format!("{x} is not within the curve's Bézier segments")))?;
        let s = &self.segments[idx];
        let u = self.solve_u(x, idx)?;
        Ok(bezier(u, &s.y))
    }

    /// `calcU`: the spline's guess, then Newton on x(u) − x.
    fn solve_u(&self, x: f64, idx: usize) -> Result<f64, CurveError> {
        let px = &self.segments[idx].x;
        let mut u = clamp_u(self.u_of_x[idx].value_at(x));
        let mut f = bezier(u, px) - x;
        let mut iter = 0;
        let mut pathologic = false;
        while f.abs() > UTOL && iter < MAX_ITER && !pathologic {
            let df = bezier_du(u, px);
            if df.abs() > 0.0 {
                let du = -f / df;
                u = clamp_u(u + du);
                f = bezier(u, px) - x;
            } else {
                pathologic = true;
            }
            iter += 1;
        }
        // OpenSim's test is f <= tol (not |f|), and it throws when it fails.
        if !(f <= UTOL) || pathologic {
            return Err(CurveError(format!(
                "the Newton iteration for the Bézier parameter at x = {x} did not reach {UTOL:e} (|x(u) - x| = {:e})",
                f.abs()
            )));
        }
        Ok(u)
    }

    /// The domain of the Bézier segments (outside it the curve is linear).
    pub fn domain(&self) -> [f64; 2] {
        [self.x0, self.x1]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// OpenSim's default curves: f_AL(1) = 1, f_V(0) = 1, the ends and the continuations.
    #[test]
    fn default_curves_pass_through_their_construction_points() {
        let fal = SmoothSegmentedFunction::active_force_length(
            0.4441, 0.73, 1.0, 1.8123, 0.1, 0.8616, 1.0,
        )
        .unwrap();
        assert!((fal.value(1.0).unwrap() - 1.0).abs() < 1e-13);
        assert_eq!(fal.value(0.2).unwrap(), 0.1);
        assert_eq!(fal.value(2.5).unwrap(), 0.1);
        assert!((fal.value(0.4441).unwrap() - 0.1).abs() < 1e-13);
        let fv = SmoothSegmentedFunction::force_velocity(1.4, 0.0, 0.25, 5.0, 0.0, 0.15, 0.6, 0.9)
            .unwrap();
        assert!((fv.value(0.0).unwrap() - 1.0).abs() < 1e-13);
        assert!(fv.value(-1.0).unwrap().abs() < 1e-13);
        assert!((fv.value(1.0).unwrap() - 1.4).abs() < 1e-13);
        assert_eq!(fv.value(-3.0).unwrap(), 0.0);
        assert_eq!(fv.value(3.0).unwrap(), 1.4);
        assert!(fv.value(f64::NAN).unwrap().is_nan());
        // Monotone between.
        let mut last = -1.0;
        for i in 0..=200 {
            let v = fv.value(-1.0 + i as f64 / 100.0).unwrap();
            assert!(v >= last);
            last = v;
        }
    }

    #[test]
    fn invalid_parameters_are_errors() {
        assert!(
            SmoothSegmentedFunction::active_force_length(0.8, 0.73, 1.0, 1.8, 0.1, 0.8, 1.0)
                .is_err()
        );
        assert!(
            SmoothSegmentedFunction::force_velocity(0.9, 0.0, 0.25, 5.0, 0.0, 0.15, 0.6, 0.9)
                .is_err()
        );
        assert!(SmoothSegmentedFunction::force_velocity(
            1.4,
            0.0,
            0.25,
            5.0,
            0.0,
            0.15,
            f64::NAN,
            0.9
        )
        .is_err());
    }
}
