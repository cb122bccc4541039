//! `WrapTorus::wrapLine` and `findClosestPoint`, as OpenSim 4.6 computes them: the ring (radius
//! `outer_radius`, in the frame's xy plane, centred on the origin) and the tube around it
//! (radius `inner_radius`).
//!
//! 1. The point of the segment's line nearest the ring: `lmdif` (OpenSim's MINPACK, tolerances
//!    1e-4, from u = 0) on the distance function's derivative along the line, once from p1
//!    towards p2 and once from p2 towards p1; the candidate nearer the ring wins, or with a
//!    quadrant the one whose coordinate `_wrapAxis` has the sign `_wrapSign` (neither →
//!    `NoWrap`). Its radial projection on the ring is `closestPt`.
//! 2. A `WrapCylinder` of the tube's radius and length 10 000 wraps the segment, in a frame
//!    at the ring point with x towards the torus's axis (OpenSim negates `closestPt`), y = −z of
//!    the torus and z = x × y (the ring's tangent), the matrix made a rotation through a
//!    quaternion as SimTK's `Rotation(Mat33)` does. The cylinder is default-constructed and
//!    never finalized, so its quadrant is WrapObject's member default (`_wrapSign` = 1,
//!    `_wrapAxis` = 0: +x, the side facing the torus's axis), and, being outside any model, it
//!    samples its helix every 2 mm (adjusting the tangent points unless the path has a single
//!    PathWrap).
//! 3. The tangent points and surface points come back to the torus frame when the cylinder
//!    wrapped; the torus returns `Wrapped` in every case past step 1, even when the cylinder did
//!    not wrap (then there are no surface points, the arc is 0 and the tangent points NaN, and
//!    OpenSim's path does not use the result).

use nalgebra::Matrix3;

use super::cylinder::{self, Helix};
use super::lmdif::{lmdif, LmdifOptions};
use super::math::*;
use super::{Raw, WrapAction};

const CYL_LENGTH: f64 = 10000.0;

#[allow(clippy::too_many_arguments)] // OpenSim's wrapLine arguments, and the two helix choices
pub(crate) fn wrap_line(
    inner_radius: f64,
    outer_radius: f64,
    wrap_sign: i32,
    wrap_axis: usize,
    p1: &V3,
    p2: &V3,
    single_wrap: bool,
    display: bool,
) -> Raw {
    let Some(mut closest_pt) = find_closest_point(outer_radius, p1, p2, wrap_sign, wrap_axis)
    else {
        return Raw {
            code: WrapAction::NoWrap,
            flag: true,
            r1: NAN3,
            r2: NAN3,
            length: 0.0,
            points: Vec::new(),
        };
    };

    closest_pt = -closest_pt;
    let cyl_x = unit_or_zero(&closest_pt);
    let cyl_y = V3::new(0.0, 0.0, -1.0);
    let cyl_z = cross(&cyl_x, &cyl_y);
    // SimTK::Mat33(9 numbers) is filled by rows.
    let rows = Matrix3::new(
        cyl_x.x, cyl_x.y, cyl_x.z, cyl_y.x, cyl_y.y, cyl_y.z, cyl_z.x, cyl_z.y, cyl_z.z,
    );
    let rot = rotation_from_approximate(&rows);
    // cylinderToTorus = (rot, rot · closestPt); shiftFrameStationToBase(s) = p + rot · s.
    let p = mat_vec(&rot, &closest_pt);
    let to_cyl = |s: &V3| p + mat_vec(&rot, s);
    let from_cyl = |s: &V3| mat_t_vec(&rot, &(s - p));

    let cp1 = to_cyl(p1);
    let cp2 = to_cyl(p2);
    let helix = Helix::Sampled {
        adjust: !single_wrap,
        display,
    };
    let mut raw = cylinder::wrap_line(inner_radius, CYL_LENGTH, 1, 0, &cp1, &cp2, helix);
    let cyl_code = raw.code;
    if raw.flag && cyl_code != WrapAction::NoWrap {
        raw.r1 = from_cyl(&raw.r1);
        raw.r2 = from_cyl(&raw.r2);
        for q in raw.points.iter_mut() {
            *q = from_cyl(q);
        }
    }
    raw.code = WrapAction::Wrapped;
    raw
}

/// `WrapTorus::findClosestPoint`: the point of the ring of radius `radius` nearest the line
/// p1→p2 (see the module documentation), or `None` when a quadrant rules both candidates out.
fn find_closest_point(
    radius: f64,
    p1: &V3,
    p2: &V3,
    wrap_sign: i32,
    wrap_axis: usize,
) -> Option<V3> {
    let constrained = wrap_sign != 0;
    let opts = LmdifOptions {
        ftol: 1e-4,
        xtol: 1e-4,
        gtol: 0.0,
        maxfev: 500,
        mode: 1,
        factor: 0.2,
    };
    let solve = |a: &V3, b: &V3| -> V3 {
        let mut q = [0.0];
        lmdif(
            |q, resid| resid[0] = circle_resid(a, b, radius, q[0]),
            1,
            &mut q,
            &opts,
        );
        let u = q[0];
        let mag = ((b[0] - a[0]) * (b[0] - a[0])
            + (b[1] - a[1]) * (b[1] - a[1])
            + (b[2] - a[2]) * (b[2] - a[2]))
            .sqrt();
        let nx = (b[0] - a[0]) / mag;
        let ny = (b[1] - a[1]) / mag;
        let nz = (b[2] - a[2]) / mag;
        V3::new(a[0] + u * nx, a[1] + u * ny, a[2] + u * nz)
    };
    let distance = |x: &V3| {
        (x.x * x.x + x.y * x.y + x.z * x.z + radius * radius
            - 2.0 * radius * (x.x * x.x + x.y * x.y).sqrt())
        .sqrt()
    };
    let a1 = solve(p1, p2);
    let distance1 = distance(&a1);
    let a2 = solve(p2, p1);
    let distance2 = distance(&a2);

    let better_is_first = if constrained {
        let on = |v: f64| dsign(v) == wrap_sign;
        match (on(a1[wrap_axis]), on(a2[wrap_axis])) {
            (true, true) => distance1 < distance2,
            (true, false) => true,
            (false, true) => false,
            (false, false) => return None,
        }
    } else {
        distance1 < distance2
    };
    let a = if better_is_first { a1 } else { a2 };
    let mag = (a[0] * a[0] + a[1] * a[1]).sqrt();
    Some(V3::new(a[0] * radius / mag, a[1] * radius / mag, 0.0))
}

/// `calcCircleResids`: the derivative (up to a factor) of the squared distance from the ring
/// to the point at distance u along the line from `a` towards `b`.
fn circle_resid(a: &V3, b: &V3, r: f64, u: f64) -> f64 {
    let mag = ((b[0] - a[0]) * (b[0] - a[0])
        + (b[1] - a[1]) * (b[1] - a[1])
        + (b[2] - a[2]) * (b[2] - a[2]))
        .sqrt();
    let nx = (b[0] - a[0]) / mag;
    let ny = (b[1] - a[1]) / mag;
    let nz = (b[2] - a[2]) / mag;
    let c2 = 2.0 * (a[0] * nx + a[1] * ny + a[2] * nz);
    let c3 = a[0] * nx + a[1] * ny;
    let c4 = nx * nx + ny * ny;
    let c5 = a[0] * a[0] + a[1] * a[1];
    c2 + 2.0 * u - 2.0 * r * (2.0 * c4 * u + 2.0 * c3) / (u * u * c4 + 2.0 * c3 * u + c5).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ring_point_nearest_a_vertical_line() {
        // The line x = 0.12, y = 0.01 parallel to z: nearest ring point along (0.12, 0.01).
        let c = find_closest_point(
            0.1,
            &V3::new(0.12, 0.01, -0.1),
            &V3::new(0.12, 0.01, 0.1),
            0,
            0,
        )
        .unwrap();
        let e = V3::new(0.12, 0.01, 0.0).normalize() * 0.1;
        assert!((c - e).norm() < 1e-6, "{c:?} {e:?}");
    }
}
