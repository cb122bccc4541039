//! The small vector helpers the wrap algorithms are written in: OpenSim's `WrapMath` and the
//! SimTK operations (`Vec3` norm and normalization, `UnitVec3`, the angle-axis `Rotation`, the
//! 3×3 determinant) with SimTK's order of operations, so that results agree with OpenSim to
//! round-off.
//!
//! Sums are written left to right (SimTK's `~a*b` is `a0*b0 + a1*b1 + a2*b2`); nalgebra's own
//! `dot`/`norm` are not used because their summation order is not SimTK's.

// Comparisons are written as OpenSim writes them: with NaN operands (which OpenSim's code can
// produce and then test) the forms clippy suggests would branch differently.
#![allow(
    clippy::manual_range_contains,
    clippy::nonminimal_bool,
    clippy::neg_cmp_op_on_partial_ord
)]

use nalgebra::{Matrix3, Vector3};

pub(crate) type V3 = Vector3<f64>;

/// A vector of NaNs: what SimTK's `WrapResult` holds before a value is computed (and, because a
/// copied `WrapResult`'s `factor` is NaN, what `r1 * previousWrap.factor` always gives).
pub(crate) const NAN3: V3 = V3::new(f64::NAN, f64::NAN, f64::NAN);

/// `~a * b`.
#[inline]
pub(crate) fn dot(a: &V3, b: &V3) -> f64 {
    a.x * b.x + a.y * b.y + a.z * b.z
}

/// `a % b`.
#[inline]
pub(crate) fn cross(a: &V3, b: &V3) -> V3 {
    V3::new(
        a.y * b.z - a.z * b.y,
        a.z * b.x - a.x * b.z,
        a.x * b.y - a.y * b.x,
    )
}

/// `Vec3::norm()`.
#[inline]
pub(crate) fn norm(a: &V3) -> f64 {
    dot(a, a).sqrt()
}

/// `WrapMath::CalcDistanceSquaredBetweenPoints`.
#[inline]
pub(crate) fn dist_sq(a: &V3, b: &V3) -> f64 {
    let d = a - b;
    dot(&d, &d)
}

/// `WrapMath::NormalizeOrZero`: `(v · (1/|v|), |v|)`, or zero when `|v| < ε`.
#[inline]
pub(crate) fn normalize_or_zero(v: &V3) -> (V3, f64) {
    let mag = norm(v);
    if mag >= f64::EPSILON {
        let s = 1.0 / mag;
        (V3::new(v.x * s, v.y * s, v.z * s), mag)
    } else {
        (V3::zeros(), mag)
    }
}

/// The normalized vector alone.
#[inline]
pub(crate) fn unit_or_zero(v: &V3) -> V3 {
    normalize_or_zero(v).0
}

/// SimTK's `UnitVec3(v)` and `Vec3::normalize()`: `v / |v|` (a division per element; NaN for
/// a zero vector).
#[inline]
pub(crate) fn unit_vec(v: &V3) -> V3 {
    let n = norm(v);
    V3::new(v.x / n, v.y / n, v.z / n)
}

/// `s * v`.
#[inline]
pub(crate) fn scale(s: f64, v: &V3) -> V3 {
    V3::new(s * v.x, s * v.y, s * v.z)
}

/// SimTK's 3×3 `det` (expansion along the first row).
pub(crate) fn det3(m: &[[f64; 3]; 3]) -> f64 {
    m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
}

/// `M * v` with SimTK's row-by-row sums.
#[inline]
pub(crate) fn mat_vec(m: &Matrix3<f64>, v: &V3) -> V3 {
    V3::new(
        m[(0, 0)] * v.x + m[(0, 1)] * v.y + m[(0, 2)] * v.z,
        m[(1, 0)] * v.x + m[(1, 1)] * v.y + m[(1, 2)] * v.z,
        m[(2, 0)] * v.x + m[(2, 1)] * v.y + m[(2, 2)] * v.z,
    )
}

/// `~M * v`.
#[inline]
pub(crate) fn mat_t_vec(m: &Matrix3<f64>, v: &V3) -> V3 {
    V3::new(
        m[(0, 0)] * v.x + m[(1, 0)] * v.y + m[(2, 0)] * v.z,
        m[(0, 1)] * v.x + m[(1, 1)] * v.y + m[(2, 1)] * v.z,
        m[(0, 2)] * v.x + m[(1, 2)] * v.y + m[(2, 2)] * v.z,
    )
}

/// SimTK's `Rotation::setRotationFromQuaternion`.
pub(crate) fn rotation_from_quaternion(q: [f64; 4]) -> Matrix3<f64> {
    let (q00, q11, q22, q33) = (q[0] * q[0], q[1] * q[1], q[2] * q[2], q[3] * q[3]);
    let (q01, q02, q03) = (q[0] * q[1], q[0] * q[2], q[0] * q[3]);
    let (q12, q13, q23) = (q[1] * q[2], q[1] * q[3], q[2] * q[3]);
    let q00mq11 = q00 - q11;
    let q22mq33 = q22 - q33;
    Matrix3::new(
        q00 + q11 - q22 - q33,
        2.0 * (q12 - q03),
        2.0 * (q13 + q02),
        2.0 * (q12 + q03),
        q00mq11 + q22mq33,
        2.0 * (q23 - q01),
        2.0 * (q13 - q02),
        2.0 * (q23 + q01),
        q00mq11 - q22mq33,
    )
}

/// SimTK's `Rotation(angle, unitVector)` (`setRotationFromAngleAboutUnitVector`: through the
/// quaternion `[cos(a/2), sin(a/2)·v]`, canonicalized to a non-negative first element).
pub(crate) fn rotation_about_unit(angle: f64, v: &V3) -> Matrix3<f64> {
    let mut ca2 = (angle / 2.0).cos();
    let mut sa2 = (angle / 2.0).sin();
    if ca2 < 0.0 {
        ca2 = -ca2;
        sa2 = -sa2;
    }
    rotation_from_quaternion([ca2, sa2 * v.x, sa2 * v.y, sa2 * v.z])
}

/// SimTK's `Rotation(angle, nonUnitVector)`: the axis made a `UnitVec3` first.
pub(crate) fn rotation_about_vector(angle: f64, v: &V3) -> Matrix3<f64> {
    rotation_about_unit(angle, &unit_vec(v))
}

/// SimTK's `Rotation(Mat33)` (`setRotationFromApproximateMat33`: to a quaternion by Spurrier's
/// method and back).
pub(crate) fn rotation_from_approximate(r: &Matrix3<f64>) -> Matrix3<f64> {
    let tr = r[(0, 0)] + r[(1, 1)] + r[(2, 2)];
    let q = if tr >= r[(0, 0)] && tr >= r[(1, 1)] && tr >= r[(2, 2)] {
        [
            1.0 + tr,
            r[(2, 1)] - r[(1, 2)],
            r[(0, 2)] - r[(2, 0)],
            r[(1, 0)] - r[(0, 1)],
        ]
    } else if r[(0, 0)] >= r[(1, 1)] && r[(0, 0)] >= r[(2, 2)] {
        [
            r[(2, 1)] - r[(1, 2)],
            1.0 - (tr - 2.0 * r[(0, 0)]),
            r[(0, 1)] + r[(1, 0)],
            r[(0, 2)] + r[(2, 0)],
        ]
    } else if r[(1, 1)] >= r[(2, 2)] {
        [
            r[(0, 2)] - r[(2, 0)],
            r[(0, 1)] + r[(1, 0)],
            1.0 - (tr - 2.0 * r[(1, 1)]),
            r[(1, 2)] + r[(2, 1)],
        ]
    } else {
        [
            r[(1, 0)] - r[(0, 1)],
            r[(0, 2)] + r[(2, 0)],
            r[(1, 2)] + r[(2, 1)],
            1.0 - (tr - 2.0 * r[(2, 2)]),
        ]
    };
    let mut s = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    if q[0] < 0.0 {
        s = -s;
    }
    rotation_from_quaternion([q[0] / s, q[1] / s, q[2] / s, q[3] / s])
}

/// `2 * SimTK_PI - x`: SimTK's π is a `long double`, so OpenSim evaluates this in x87 extended
/// precision before rounding to double. Computed here as the correctly rounded `2π − x` (2π
/// as a double-double, an error-free difference), which differs from OpenSim's double rounding
/// only in (practically never met) ties.
pub(crate) fn two_pi_minus(x: f64) -> f64 {
    const TWO_PI_HI: f64 = std::f64::consts::TAU;
    const TWO_PI_LO: f64 = 2.4492935982947064e-16;
    let s = TWO_PI_HI - x;
    // Knuth's TwoSum of TWO_PI_HI and -x.
    let bb = s - TWO_PI_HI;
    let err = (TWO_PI_HI - (s - bb)) + (-x - bb);
    s + (err + TWO_PI_LO)
}

/// `SimTK_DEGREE_TO_RADIAN` rounded to double.
pub(crate) const DEGREE_TO_RADIAN: f64 = std::f64::consts::PI / 180.0;

/// OpenSim's `DSIGN`: 1 for `a >= 0` (including −0), −1 otherwise (including NaN).
#[inline]
pub(crate) fn dsign(a: f64) -> i32 {
    if a >= 0.0 {
        1
    } else {
        -1
    }
}

/// `EQUAL_WITHIN_ERROR(a, b)` (SimmMacros.h: |a − b| ≤ 2e-13).
#[inline]
pub(crate) fn equal_within_error(a: f64, b: f64) -> bool {
    (a - b).abs() <= 0.000_000_000_000_2
}

/// C's `(int) x` for a double on x86-64: truncation toward zero, and `INT_MIN` for NaN and
/// values out of range (what `cvttsd2si` gives; Rust's `as` would saturate instead).
#[inline]
pub(crate) fn c_int(x: f64) -> i32 {
    if x > -2_147_483_649.0 && x < 2_147_483_648.0 {
        x as i32
    } else {
        i32::MIN
    }
}

/// `WrapMath::IntersectLines`: the closest points of the lines p1→p2 and p3→p4,
/// `(pInt1, s, pInt2, t)` with `s`, `t` the parameters along each segment (0 at the first point,
/// 1 at the second). `None` when the lines are parallel (|e1 × e2|² ≤ 2e-13): OpenSim then
/// sets `s = t = NaN` and leaves the points unwritten.
pub(crate) fn intersect_lines(p1: &V3, p2: &V3, p3: &V3, p4: &V3) -> Option<(V3, f64, V3, f64)> {
    let (vec1, mag1) = normalize_or_zero(&(p2 - p1));
    let (vec2, mag2) = normalize_or_zero(&(p4 - p3));
    let cross_prod = cross(&vec1, &vec2);
    let denom = dot(&cross_prod, &cross_prod);
    if equal_within_error(denom, 0.0) {
        return None;
    }
    let d = p3 - p1;
    let mut mat = [
        [d.x, d.y, d.z],
        [vec1.x, vec1.y, vec1.z],
        [cross_prod.x, cross_prod.y, cross_prod.z],
    ];
    let mut t = det3(&mat) / denom;
    let p_int2 = p3 + scale(t, &vec2);
    mat[1] = [vec2.x, vec2.y, vec2.z];
    let mut s = det3(&mat) / denom;
    let p_int1 = p1 + scale(s, &vec1);
    s /= mag1;
    t /= mag2;
    Some((p_int1, s, p_int2, t))
}

/// `WrapMath::IntersectLineSegPlane`: where the segment pt1→pt2 crosses the plane
/// `plane · x + d = 0` (within 1e-5 of the segment's parameter range), if it does.
pub(crate) fn intersect_line_seg_plane(pt1: &V3, pt2: &V3, plane: &V3, d: f64) -> Option<V3> {
    const LINE_EPSILON: f64 = 0.00001;
    let vec = pt2 - pt1;
    let dotprod = dot(&vec, plane);
    if dotprod.abs() < LINE_EPSILON {
        return None;
    }
    let t = (-d - plane.x * pt1.x - plane.y * pt1.y - plane.z * pt1.z) / dotprod;
    if t < -LINE_EPSILON || t > 1.0 + LINE_EPSILON {
        return None;
    }
    Some(pt1 + scale(t, &vec))
}

/// `WrapMath::GetClosestPointOnLineToPoint`: the point of the line through `line_pt` along
/// `line` (any length) closest to `pt`, and its parameter in units of `line`.
pub(crate) fn closest_point_on_line(pt: &V3, line_pt: &V3, line: &V3) -> (V3, f64) {
    let (v1, mag) = normalize_or_zero(&(pt - line_pt));
    let (v2, mag2) = normalize_or_zero(line);
    let t = dot(&v1, &v2) * mag;
    let closest = line_pt + scale(t, &v2);
    (closest, t / mag2)
}

/// `WrapMath::CalcDistanceSquaredPointToLine`.
pub(crate) fn dist_sq_point_to_line(point: &V3, line_pt: &V3, line: &V3) -> f64 {
    let p = line_pt - point;
    let n = unit_vec(line);
    let q = p - scale(dot(&p, &n), &n);
    dot(&q, &q)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_pi_minus_is_rounded_difference() {
        assert_eq!(two_pi_minus(0.0), std::f64::consts::TAU);
        let x = 1.234_567_890_123_4;
        assert!((two_pi_minus(x) - (std::f64::consts::TAU - x)).abs() <= 8.9e-16);
    }

    #[test]
    fn rotation_about_z_turns_x_into_y() {
        let r = rotation_about_vector(std::f64::consts::FRAC_PI_2, &V3::new(0.0, 0.0, 2.0));
        let v = mat_vec(&r, &V3::new(1.0, 0.0, 0.0));
        assert!((v - V3::new(0.0, 1.0, 0.0)).norm() < 1e-15);
    }

    #[test]
    fn lines_intersect_where_expected() {
        let (a, s, b, t) = intersect_lines(
            &V3::new(-1.0, 0.0, 0.0),
            &V3::new(1.0, 0.0, 0.0),
            &V3::new(0.0, -1.0, 1.0),
            &V3::new(0.0, 3.0, 1.0),
        )
        .unwrap();
        assert!((a - V3::zeros()).norm() < 1e-15 && (s - 0.5).abs() < 1e-15);
        assert!((b - V3::new(0.0, 0.0, 1.0)).norm() < 1e-15 && (t - 0.25).abs() < 1e-15);
        assert!(
            intersect_lines(&V3::zeros(), &V3::x(), &V3::y(), &V3::new(2.0, 1.0, 0.0)).is_none()
        );
    }

    #[test]
    fn c_int_truncates_like_x86() {
        assert_eq!(c_int(2.9), 2);
        assert_eq!(c_int(-2.9), -2);
        assert_eq!(c_int(f64::NAN), i32::MIN);
        assert_eq!(c_int(1e300), i32::MIN);
    }
}
