//! `WrapSphere::wrapLine`, step by step as OpenSim 4.6 computes it (centre at the origin).
//!
//! 1. A point inside the sphere → `InsideRadius`.
//! 2. The line p1→p2 must cut the sphere at two parameters l2 < l1, both in (0, 1); else
//!    `NoWrap` (constrained spheres too).
//! 3. If the segment's direction and the direction to p2 are within sine 1e-5 of parallel,
//!    OpenSim skips to the arc with the previous wrap's r1/r2, which are always NaN (see the
//!    module documentation of `geometry::wrap`): a `Wrapped` result with NaN tangent points
//!    (and an arc of r·π/2, since `NormalizeOrZero` turns NaN into zero), which OpenSim's path
//!    never adopts (its length change is NaN).
//! 4. Tangent candidates in the plane through p1, p2 and the centre (normal n = (p1−p2) × p2):
//!    from each point the two tangent lines at ±asin(r/|p|); the pair with the most parallel
//!    radial directions.
//! 5. Constrained (`_wrapSign` on `_wrapAxis`): if a point is on the active side, `MandatoryWrap`
//!    when the centre's projection on the line is within the radius at a parameter in (0, 1) —
//!    a parameter measured in metres along the unit direction p2→p1 (OpenSim's, kept) — else
//!    `Wrapped` when the points straddle the axis and that projection is on the inactive side,
//!    else `NoWrap`. If a point is on the inactive side: candidates facing the centre
//!    (−p1 − p2), swapped for the other pair when the segment's sum (r1 − p1 + r2 − p2) points
//!    to the inactive side; `far_side_wrap` when (r1 + r2) · (r1 − p1 + r2 − p2) < 0.
//! 6. Arc: r·θ, θ = acos(r̂1 · r̂2); a far side wrap gives −(2π − θ)·r (a negative length, as
//!    OpenSim computes it). Surface points: r1, up to n − 2 interior points (n = ⌊arc / 2 mm⌋;
//!    OpenSim rotates them by θ·(i+1)/(n−1) *degrees converted to radians again*, so they do
//!    not lie on the arc; they are display points only), r2.

// Comparisons are written as OpenSim writes them: with NaN operands (which OpenSim's code can
// produce and then test) the forms clippy suggests would branch differently.
#![allow(
    clippy::manual_range_contains,
    clippy::nonminimal_bool,
    clippy::neg_cmp_op_on_partial_ord
)]

use super::math::*;
use super::{Raw, WrapAction};

pub(crate) fn wrap_line(radius: f64, wrap_sign: i32, wrap_axis: usize, p1: &V3, p2: &V3) -> Raw {
    use WrapAction::*;
    let mut r1 = NAN3;
    let mut r2 = NAN3;
    let mut return_code = Wrapped;
    let mut far_side_wrap = false;
    let miss = |code| Raw {
        code,
        flag: false,
        r1: NAN3,
        r2: NAN3,
        length: 0.0,
        points: Vec::new(),
    };

    // The centre is the origin: p1m = p1, p2m = p2, mp = −p2.
    let p1m = *p1;
    let p2m = *p2;
    let ri = p1 - p2;
    let mp = -p2;
    let p1p2 = p1 - p2;

    if norm(&p1m) < radius || norm(&p2m) < radius {
        return miss(InsideRadius);
    }

    let a = dot(&ri, &ri);
    let b = -2.0 * dot(&mp, &ri);
    let c = dot(&mp, &mp) - radius * radius;
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return miss(NoWrap);
    }
    let l1 = (-b + disc.sqrt()) / (2.0 * a);
    let l2 = (-b - disc.sqrt()) / (2.0 * a);
    if !(0.0 < l1 && l1 < 1.0) || !(0.0 < l2 && l2 < 1.0) {
        return miss(NoWrap);
    }
    if l1 < l2 {
        return miss(NoWrap);
    }

    let p1p2 = unit_or_zero(&p1p2);
    let np2 = unit_or_zero(&p2m);
    let hp2 = cross(&p1p2, &np2);

    if norm(&hp2) >= 0.00001 {
        let n = unit_or_zero(&hp2);
        let candidates = |p: &V3, pm: &V3| -> (V3, V3) {
            let y = unit_or_zero(&(-p));
            let z = cross(&n, &y);
            let a1 = (radius / norm(pm)).asin();
            // Column 1 of ra · ~Rx(±a1), ra = [n y z] by columns:
            // ra[i][0]·0 + ra[i][1]·cos(a1) + ra[i][2]·(∓sin(a1)).
            let col1 = |angle: f64| {
                let (s, c) = (angle.sin(), angle.cos());
                V3::new(
                    n.x * 0.0 + y.x * c + z.x * -s,
                    n.y * 0.0 + y.y * c + z.y * -s,
                    n.z * 0.0 + y.z * c + z.z * -s,
                )
            };
            let k = |aa: V3| {
                V3::new(
                    p.x + aa.x * norm(pm) * a1.cos(),
                    p.y + aa.y * norm(pm) * a1.cos(),
                    p.z + aa.z * norm(pm) * a1.cos(),
                )
            };
            (k(col1(a1)), k(col1(-a1)))
        };
        let (r1a, r1b) = candidates(p1, &p1m);
        let (r2a, r2b) = candidates(p2, &p2m);

        let r1am = unit_or_zero(&r1a);
        let r1bm = unit_or_zero(&r1b);
        let r2am = unit_or_zero(&r2a);
        let r2bm = unit_or_zero(&r2b);
        let j1 = dot(&r1am, &r2am);
        let j2 = dot(&r1am, &r2bm);
        let j3 = dot(&r1bm, &r2am);
        let j4 = dot(&r1bm, &r2bm);
        // (OpenSim also keeps the other pair in r11/r22 here; they are reassigned before the
        // quadrant code reads them.)
        (r1, r2) = if j1 > j2 && j1 > j3 && j1 > j4 {
            (r1a, r2a)
        } else if j2 > j3 && j2 > j4 {
            (r1a, r2b)
        } else if j3 > j4 {
            (r1b, r2a)
        } else {
            (r1b, r2b)
        };

        if wrap_sign != 0 {
            let ax = wrap_axis;
            let on = |v: f64| dsign(v) == wrap_sign;
            if on(p1[ax]) || on(p2[ax]) {
                let r_squared = radius * radius;
                let (mm, tt) = closest_point_on_line(&V3::zeros(), p1, &p1p2);
                let tt = -tt; // p1p2 runs from p2 to p1
                if dist_sq(&V3::zeros(), &mm) < r_squared && tt > 0.0 && tt < 1.0 {
                    return_code = MandatoryWrap;
                } else if dsign(p1[ax]) != dsign(p2[ax]) && !on(mm[ax]) {
                    return_code = Wrapped;
                } else {
                    return miss(NoWrap);
                }
            }

            if !on(p1[ax]) || !on(p2[ax]) {
                let mut wrapaxis = V3::zeros();
                wrapaxis[ax] = wrap_sign as f64;
                let sum_musc = unit_or_zero(&((V3::zeros() - p1) + (V3::zeros() - p2)));
                let (r11, r22);
                (r1, r11) = if dot(&r1am, &sum_musc) > dot(&r1bm, &sum_musc) {
                    (r1a, r1b)
                } else {
                    (r1b, r1a)
                };
                (r2, r22) = if dot(&r2am, &sum_musc) > dot(&r2bm, &sum_musc) {
                    (r2a, r2b)
                } else {
                    (r2b, r2a)
                };
                let sum_musc = unit_or_zero(&((r1 - p1) + (r2 - p2)));
                if dot(&sum_musc, &wrapaxis) < 0.0 {
                    r1 = r11;
                    r2 = r22;
                }
                let sum_musc = (r1 - p1) + (r2 - p2);
                let sum_r = r1 + r2;
                if dot(&sum_r, &sum_musc) < 0.0 {
                    far_side_wrap = true;
                }
            }
        }
    }

    // calc_path:
    let r1m = r1;
    let r2m = r2;
    let r1n = unit_or_zero(&r1m);
    let r2n = unit_or_zero(&r2m);
    let mut angle = dot(&r1n, &r2n).acos();
    if far_side_wrap {
        angle = -two_pi_minus(angle);
    }
    let wrap_path_length = radius * angle;
    let axis = unit_or_zero(&cross(&r1n, &r2n));

    let n = c_int(wrap_path_length / 0.002).max(1);
    let mut points = Vec::with_capacity(n.max(2) as usize);
    points.push(r1);
    for i in 0..n - 2 {
        let wangle = angle * (i + 1) as f64 / (n - 1) as f64 * DEGREE_TO_RADIAN;
        let r = rotation_about_vector(wangle, &axis);
        points.push(mat_t_vec(&r, &r1m));
    }
    points.push(r2);

    Raw {
        code: return_code,
        flag: true,
        r1,
        r2,
        length: wrap_path_length,
        points,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn great_circle_by_hand() {
        // A segment in the xy plane at height h above the centre.
        let (r, d, h) = (0.05_f64, 0.2_f64, 0.01_f64);
        let w = wrap_line(r, 0, 0, &V3::new(-d, h, 0.0), &V3::new(d, h, 0.0));
        assert_eq!(w.code, WrapAction::Wrapped);
        let rho = (d * d + h * h).sqrt();
        let gamma = (r / rho).acos();
        let t1 = h.atan2(-d) - gamma;
        let t2 = h.atan2(d) + gamma;
        assert!((w.r1 - V3::new(r * t1.cos(), r * t1.sin(), 0.0)).norm() < 1e-15);
        assert!((w.r2 - V3::new(r * t2.cos(), r * t2.sin(), 0.0)).norm() < 1e-15);
        assert!((w.length - r * (t1 - t2)).abs() < 1e-15);
    }

    #[test]
    fn misses_and_inside() {
        let w = wrap_line(
            0.05,
            0,
            0,
            &V3::new(-0.2, 0.06, 0.0),
            &V3::new(0.2, 0.06, 0.0),
        );
        assert_eq!(w.code, WrapAction::NoWrap);
        let w = wrap_line(
            0.05,
            0,
            0,
            &V3::new(-0.02, 0.0, 0.0),
            &V3::new(0.2, 0.0, 0.0),
        );
        assert_eq!(w.code, WrapAction::InsideRadius);
        // Through the centre: the previous wrap's (NaN) tangent points; NormalizeOrZero makes
        // their directions zero, so the arc is r·acos(0).
        let w = wrap_line(
            0.05,
            0,
            0,
            &V3::new(-0.2, 0.0, 0.0),
            &V3::new(0.2, 0.0, 0.0),
        );
        assert_eq!(w.code, WrapAction::Wrapped);
        assert!(w.r1.x.is_nan() && w.r2.x.is_nan());
        assert_eq!(w.length, 0.05 * 0.0f64.acos());
    }
}
