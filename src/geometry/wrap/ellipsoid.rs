//! `WrapEllipsoid::wrapLine` with `calcTangentPoint`, `CalcDistanceOnEllipsoid`,
//! `findClosestPoint` and `closestPointToEllipse`, step by step as OpenSim 4.6 computes them
//! (centre at the origin, semi-axes along the frame's axes).
//!
//! 1. Everything is scaled by `factor` = 3 / (a + b + c).
//! 2. A point with |p/a|² − 1 < −1e-4 → `InsideRadius`; directions to p1 and p2 within
//!    1 − cos = 1e-4 of each other → `NoWrap`; the line must cut the ellipsoid at two
//!    parameters in (0, 1) (r1, r2 := those intersections), else `NoWrap`.
//! 3. The wrapping plane's surface point `c1` by the PathWrap's method:
//!    * *Frans*: for each axis, the point `sv` of r1→r2 where that coordinate is zero and its
//!      closest surface point in that coordinate plane; the axis most parallel to the segment.
//!    * *fan*: the mean direction from 298 points of r1→r2 to their closest surface points,
//!      from the segment's midpoint.
//!    * hybrid: Frans above |cos| 0.9, the fan below 0.7073, blended between (and Frans faded
//!      out when its `sv` is within 30 % of the segment's ends or outside it); axial: Frans;
//!      midpoint: the closest surface point of the midpoint.
//! 4. Quadrant: a `c1` on the inactive side is mirrored to the active side, and (when the fan
//!    contributed) moved towards the mirror plane by the fan's weight and projected back on
//!    the surface. (OpenSim's test for "fan weight unset", `EQUAL_WITHIN_ERROR(w, −∞)`, is never
//!    true, because −∞ − −∞ is NaN; the unset weight stays −∞ and nothing is blended.)
//! 5. The plane through p1, p2 and c1; r1, r2 from c1 by OpenSim's damped Gauss–Newton
//!    iteration on the tangency conditions (stopping when the squared residual < 1e-8, so the
//!    tangent points are those iterates, not exact tangents).
//! 6. The surface path: the plane's section, sampled by rays from the plane's point on its
//!    dominant axis at ⌊|r1 − r2| / 1 mm⌋ (≤ 499) equal angles; the wrap length is the sum of
//!    the chords. With a quadrant, a path whose first or last chord turns back (towards p) is
//!    recomputed the far way round; there OpenSim's rays can miss the section (a negative
//!    discriminant), and the surface points and the wrap length come out NaN, in OpenSim as
//!    here (the oracle has such cases).
//! 7. Always `MandatoryWrap` when it gets there.

// Comparisons are written as OpenSim writes them: with NaN operands (which OpenSim's code can
// produce and then test) the forms clippy suggests would branch differently.
#![allow(
    clippy::manual_range_contains,
    clippy::nonminimal_bool,
    clippy::neg_cmp_op_on_partial_ord
)]

use super::math::*;
use super::{Raw, WrapAction};
use crate::model::wrap::WrapMethod;

const ELLIPSOID_TINY: f64 = 0.00000001;
const MU_BLEND_MIN: f64 = 0.7073;
const MU_BLEND_MAX: f64 = 0.9;
const NUM_FAN_SAMPLES: i32 = 300;
const SV_BOUNDARY_BLEND: f64 = 0.3;

#[inline]
fn sqr(x: f64) -> f64 {
    x * x
}

pub(crate) fn wrap_line(
    dims: &V3,
    wrap_sign: i32,
    wrap_axis: usize,
    method: WrapMethod,
    point1: &V3,
    point2: &V3,
) -> Raw {
    use WrapAction::*;
    let miss = |code| Raw {
        code,
        flag: false,
        r1: NAN3,
        r2: NAN3,
        length: 0.0,
        points: Vec::new(),
    };
    // c1 from the previous wrap: NaN on a fresh PathWrap (see the module documentation).
    let mut c1 = NAN3;
    let mut sv;
    let mut fan_weight = f64::NEG_INFINITY;

    let factor = 3.0 / (dims.x + dims.y + dims.z);
    let p1 = V3::new(point1.x * factor, point1.y * factor, point1.z * factor);
    let p2 = V3::new(point2.x * factor, point2.y * factor, point2.z * factor);
    let m = V3::new(0.0 * factor, 0.0 * factor, 0.0 * factor);
    let a = V3::new(dims.x * factor, dims.y * factor, dims.z * factor);

    let mut p1e = -1.0;
    let mut p2e = -1.0;
    for i in 0..3 {
        p1e += sqr((p1[i] - m[i]) / a[i]);
        p2e += sqr((p2[i] - m[i]) / a[i]);
    }
    if p1e < -0.0001 || p2e < -0.0001 {
        return miss(InsideRadius);
    }

    let p1p2 = p1 - p2;
    let p1m = unit_or_zero(&(p1 - m));
    let p2m = unit_or_zero(&(p2 - m));
    let ppm = dot(&p1m, &p2m) - 1.0;
    if ppm.abs() < 0.0001 {
        return miss(NoWrap);
    }

    let mut f1 = V3::zeros();
    let mut f2 = V3::zeros();
    for i in 0..3 {
        f1[i] = p1p2[i] / a[i];
        f2[i] = (p2[i] - m[i]) / a[i];
    }
    let aa = dot(&f1, &f1);
    let bb = 2.0 * dot(&f1, &f2);
    let cc = dot(&f2, &f2) - 1.0;
    let disc = sqr(bb) - 4.0 * aa * cc;
    if disc < 0.0 {
        return miss(NoWrap);
    }
    let l1 = (-bb + disc.sqrt()) / (2.0 * aa);
    let l2 = (-bb - disc.sqrt()) / (2.0 * aa);
    if !(0.0 < l1 && l1 < 1.0) || !(0.0 < l2 && l2 < 1.0) {
        return miss(NoWrap);
    }

    let mut r1 = V3::zeros();
    let mut r2 = V3::zeros();
    for i in 0..3 {
        r1[i] = p2[i] + l1 * p1p2[i];
        r2[i] = p2[i] + l2 * p1p2[i];
    }

    // ==== wrapping plane ====
    let r1r2 = r2 - r1;
    let mut mu = unit_or_zero(&p1p2);
    let mut t = V3::zeros();
    let mut t_sv = [V3::zeros(); 3];
    let mut t_c1 = [V3::zeros(); 3];
    for i in 0..3 {
        mu[i] = mu[i].abs();
        t[i] = (m[i] - r1[i]) / r1r2[i];
        for j in 0..3 {
            t_sv[i][j] = r1[j] + t[i] * r1r2[j];
        }
        // The special-case (2-D) branch always writes its result.
        if let Some(c) = find_closest_point(dims, &a, &t_sv[i], Some(i)) {
            t_c1[i] = c;
        }
    }
    let mut best_mu = 0;
    for i in 1..3 {
        if mu[i] > mu[best_mu] {
            best_mu = i;
        }
    }

    if method == WrapMethod::Hybrid || method == WrapMethod::Axial {
        if method == WrapMethod::Hybrid && mu[best_mu] > MU_BLEND_MIN {
            let tb = t[best_mu];
            let mut s = 1.0;
            if tb < 0.0 || tb > 1.0 {
                s = 0.0;
            } else if tb < SV_BOUNDARY_BLEND {
                s = tb / SV_BOUNDARY_BLEND;
            } else if tb > 1.0 - SV_BOUNDARY_BLEND {
                s = (1.0 - tb) / SV_BOUNDARY_BLEND;
            }
            if s < 1.0 {
                mu[best_mu] = MU_BLEND_MIN + s * (mu[best_mu] - MU_BLEND_MIN);
            }
        }
        // sv is set on every path that reads it (Frans here, or the fan below).
        sv = NAN3;
        if method == WrapMethod::Axial || mu[best_mu] > MU_BLEND_MIN {
            c1 = t_c1[best_mu];
            sv = t_sv[best_mu];
        }
        if method == WrapMethod::Hybrid && mu[best_mu] < MU_BLEND_MAX {
            let mut v_sum = V3::zeros();
            for i in 0..3 {
                t_sv[2][i] = r1[i] + 0.5 * r1r2[i];
            }
            for i in 1..NUM_FAN_SAMPLES - 1 {
                let tt = i as f64 / NUM_FAN_SAMPLES as f64;
                for j in 0..3 {
                    t_sv[0][j] = r1[j] + tt * r1r2[j];
                }
                if let Some(c) = find_closest_point(dims, &a, &t_sv[0], None) {
                    t_c1[0] = c;
                }
                let v = unit_or_zero(&(t_c1[0] - t_sv[0]));
                for j in 0..3 {
                    v_sum[j] += v[j];
                }
            }
            let v_sum = unit_or_zero(&v_sum);
            for i in 0..3 {
                t_c1[0][i] = t_sv[2][i] + v_sum[i];
            }
            if mu[best_mu] <= MU_BLEND_MIN {
                if let Some(c) = find_closest_point(dims, &a, &t_c1[0], None) {
                    c1 = c;
                }
                sv = t_sv[2];
                fan_weight = 1.0;
            } else {
                let tt = (mu[best_mu] - MU_BLEND_MIN) / (MU_BLEND_MAX - MU_BLEND_MIN);
                let one_minus_t = 1.0 - tt;
                if let Some(c) = find_closest_point(dims, &a, &t_c1[0], None) {
                    t_c1[1] = c;
                }
                for i in 0..3 {
                    t_c1[2][i] = tt * c1[i] + one_minus_t * t_c1[1][i];
                    sv[i] = tt * sv[i] + one_minus_t * t_sv[2][i];
                }
                if let Some(c) = find_closest_point(dims, &a, &t_c1[2], None) {
                    c1 = c;
                }
                fan_weight = one_minus_t;
            }
        }
    } else {
        sv = V3::zeros();
        for i in 0..3 {
            sv[i] = r1[i] + 0.5 * (r2[i] - r1[i]);
        }
        if let Some(c) = find_closest_point(dims, &a, &sv, None) {
            c1 = c;
        }
    }
    let _ = sv; // OpenSim keeps sv for the next wrap; nothing here reads it again.

    let use_c1_to_find_tangent_pts = if method == WrapMethod::Axial {
        t[best_mu] > 0.0 && t[best_mu] < 1.0
    } else {
        true
    };
    if use_c1_to_find_tangent_pts {
        r1 = c1;
        r2 = c1;
    }

    if wrap_sign != 0 {
        let ax = wrap_axis;
        let dist = c1[ax] - m[ax];
        if dsign(dist) != wrap_sign {
            let orig_c1 = c1;
            c1[ax] = -c1[ax];
            r1 = c1;
            r2 = c1;
            if equal_within_error(fan_weight, f64::NEG_INFINITY) {
                // Never taken: −∞ − (−∞) is NaN.
                fan_weight = 1.0 - (mu[best_mu] - MU_BLEND_MIN) / (MU_BLEND_MAX - MU_BLEND_MIN);
            }
            if fan_weight > 1.0 {
                fan_weight = 1.0;
            }
            if fan_weight > 0.0 {
                let bisection = (orig_c1[ax] + c1[ax]) / 2.0;
                c1[ax] = c1[ax] + fan_weight * (bisection - c1[ax]);
                let tc1 = c1;
                if let Some(c) = find_closest_point(dims, &a, &tc1, None) {
                    c1 = c;
                }
            }
        }
    }

    let p1c1 = p1 - c1;
    let vs = unit_or_zero(&cross(&p1p2, &p1c1));
    let vs4 = -dot(&vs, &c1);

    calc_tangent_point(p1e, &mut r1, &p1, &m, &a, &vs, vs4);
    calc_tangent_point(p2e, &mut r2, &p2, &m, &a, &vs, vs4);

    let mut far_side_wrap = false;
    let mut points = Vec::new();
    let mut length = 0.0;
    loop {
        calc_distance_on_ellipsoid(
            &r1,
            &r2,
            &m,
            &a,
            &vs,
            vs4,
            far_side_wrap,
            factor,
            &mut points,
            &mut length,
        );
        if wrap_sign != 0 && points.len() > 2 && !far_side_wrap {
            let w1 = points[1];
            let w2 = points[points.len() - 2];
            let r1p1 = unit_or_zero(&(p1 - r1));
            let r1w1 = unit_or_zero(&(w1 - r1));
            let r2p2 = unit_or_zero(&(p2 - r2));
            let r2w2 = unit_or_zero(&(w2 - r2));
            if dot(&r1p1, &r1w1) > 0.0 || dot(&r2p2, &r2w2) > 0.0 {
                far_side_wrap = true;
                continue;
            }
        }
        break;
    }

    length /= factor;
    let inv = 1.0 / factor;
    for p in points.iter_mut() {
        *p = V3::new(p.x * inv, p.y * inv, p.z * inv);
    }
    for i in 0..3 {
        r1[i] /= factor;
        r2[i] /= factor;
    }
    Raw {
        code: MandatoryWrap,
        flag: true,
        r1,
        r2,
        length,
        points,
    }
}

/// The four residuals of `calcTangentPoint` and their sum of squares.
fn residuals(r1: &V3, p1: &V3, m: &V3, a: &V3, vs: &V3, vs4: f64, d1: f64) -> ([f64; 4], f64) {
    let mut nr1 = V3::zeros();
    for i in 0..3 {
        nr1[i] = 2.0 * (r1[i] - m[i]) / sqr(a[i]);
    }
    let mut ee = [0.0; 4];
    ee[0] = dot(vs, r1) + vs4;
    ee[1] = -1.0;
    for i in 0..3 {
        ee[1] += sqr((r1[i] - m[i]) / a[i]);
    }
    ee[2] = dot(&nr1, r1) + d1;
    ee[3] = dot(&nr1, p1) + d1;
    let ssq = sqr(ee[0]) + sqr(ee[1]) + sqr(ee[2]) + sqr(ee[3]);
    (ee, ssq)
}

/// `calcTangentPoint`: moves `r1` (starting at c1) to the tangent point of the plane's section
/// seen from p1.
fn calc_tangent_point(p1e: f64, r1: &mut V3, p1: &V3, m: &V3, a: &V3, vs: &V3, vs4: f64) {
    const MAXIT: i32 = 50;
    const MAXIT2: i32 = 1000;
    if p1e.abs() < 0.0001 {
        *r1 = *p1;
        return;
    }
    let mut nr1 = V3::zeros();
    for i in 0..3 {
        nr1[i] = 2.0 * (r1[i] - m[i]) / sqr(a[i]);
    }
    let mut d1 = -dot(&nr1, r1);
    let (mut ee, mut ssq) = residuals(r1, p1, m, a, vs, vs4, d1);
    let mut ssqo;
    let mut alpha = 0.01;
    let mut nit = 0;
    while ssq > ELLIPSOID_TINY && nit < MAXIT {
        nit += 1;
        let mut dedth = [[0.0; 4]; 4];
        for i in 0..3 {
            dedth[i][0] = vs[i];
            dedth[i][1] = 2.0 * (r1[i] - m[i]) / sqr(a[i]);
            dedth[i][2] = 2.0 * (2.0 * r1[i] - m[i]) / sqr(a[i]);
            dedth[i][3] = 2.0 * p1[i] / sqr(a[i]);
        }
        dedth[3] = [0.0, 0.0, 1.0, 1.0];

        let p1r1 = unit_or_zero(&(p1 - *r1));
        let p1m = unit_or_zero(&(p1 - m));
        let pcos = dot(&p1r1, &p1m);
        let dd = if pcos > 0.1 {
            1.0 - pcos.powf(100.0)
        } else {
            1.0
        };

        let mut v = [0.0; 4];
        for i in 0..4 {
            for j in 0..4 {
                v[i] -= dedth[i][j] * ee[j];
            }
        }
        let mut dedth2 = [[0.0; 4]; 4];
        for i in 0..4 {
            for j in 0..4 {
                for k in 0..4 {
                    dedth2[i][j] += dedth[i][k] * dedth[j][k];
                }
            }
        }
        let diag = [dedth2[0][0], dedth2[1][1], dedth2[2][2], dedth2[3][3]];

        let mut vt = [0.0; 4];
        let mut nit2 = 0;
        ssqo = ssq;
        while ssq >= ssqo && nit2 < MAXIT2 {
            for i in 0..4 {
                dedth2[i][i] = diag[i] * (1.0 + alpha);
            }
            let ddinv2 = invert4(&dedth2);
            for i in 0..4 {
                vt[i] = 0.0;
                for j in 0..4 {
                    vt[i] += dd * ddinv2[i][j] * v[j] / 16.0;
                }
            }
            for i in 0..3 {
                r1[i] += vt[i];
            }
            d1 += vt[3];
            // (OpenSim also updates the residuals ee here; only the last update is read.)
            let (_, s) = residuals(r1, p1, m, a, vs, vs4, d1);
            ssqo = ssq;
            ssq = s;
            alpha *= 4.0;
            nit2 += 1;
        }
        alpha /= 8.0;

        let mut fakt = 0.5;
        nit2 = 0;
        while ssq <= ssqo && nit2 < MAXIT2 {
            fakt *= 2.0;
            for i in 0..3 {
                r1[i] += vt[i] * fakt;
            }
            d1 += vt[3] * fakt;
            let (_, s) = residuals(r1, p1, m, a, vs, vs4, d1);
            ssqo = ssq;
            ssq = s;
            nit2 += 1;
        }
        for i in 0..3 {
            r1[i] -= vt[i] * fakt;
        }
        d1 -= vt[3] * fakt;
        let (e, s) = residuals(r1, p1, m, a, vs, vs4, d1);
        ee = e;
        ssq = s;
    }
}

/// SimTK's `Mat44::invert()` (LAPACK `getrf` + `getri`: LU with partial pivoting, then the
/// inverse from inv(U) and L). OpenSim's LAPACK is OpenBLAS, whose kernels may round
/// differently; the difference is at round-off.
fn invert4(m: &[[f64; 4]; 4]) -> [[f64; 4]; 4] {
    const N: usize = 4;
    let mut a = *m;
    let mut ipiv = [0usize; N];
    // getf2: right-looking LU with partial pivoting.
    for j in 0..N {
        let mut p = j;
        for i in j + 1..N {
            if a[i][j].abs() > a[p][j].abs() {
                p = i;
            }
        }
        ipiv[j] = p;
        if p != j {
            a.swap(p, j);
        }
        let pivot = a[j][j];
        if pivot != 0.0 {
            let r = 1.0 / pivot;
            for i in j + 1..N {
                a[i][j] *= r;
            }
        }
        for i in j + 1..N {
            let l = a[i][j];
            for k in j + 1..N {
                a[i][k] -= l * a[j][k];
            }
        }
    }
    // trti2: inv(U) in place (upper triangle).
    for j in 0..N {
        a[j][j] = 1.0 / a[j][j];
        let ajj = -a[j][j];
        // x = U(0..j, 0..j)^-1 (already inverted) times column j above the diagonal.
        let mut col = [0.0; N];
        for (i, c) in col.iter_mut().enumerate().take(j) {
            *c = a[i][j];
        }
        for i in 0..j {
            let mut s = 0.0;
            for (k, c) in col.iter().enumerate().take(j).skip(i) {
                s += a[i][k] * c;
            }
            a[i][j] = s * ajj;
        }
    }
    // getri: solve inv(A)·L = inv(U) column by column from the right.
    for j in (0..N).rev() {
        let mut work = [0.0; N];
        for i in j + 1..N {
            work[i] = a[i][j];
            a[i][j] = 0.0;
        }
        for i in 0..N {
            let mut s = 0.0;
            for (k, w) in work.iter().enumerate().skip(j + 1) {
                s += a[i][k] * w;
            }
            a[i][j] -= s;
        }
    }
    // Undo the row interchanges as column interchanges, last first.
    for j in (0..N).rev() {
        let p = ipiv[j];
        if p != j {
            for row in a.iter_mut() {
                row.swap(j, p);
            }
        }
    }
    a
}

/// `CalcDistanceOnEllipsoid`: the surface points from r1 to r2 in the wrapping plane and the
/// wrap length (scaled coordinates).
#[allow(clippy::too_many_arguments)]
fn calc_distance_on_ellipsoid(
    r1: &V3,
    r2: &V3,
    m: &V3,
    a: &V3,
    vs: &V3,
    vs4: f64,
    far_side_wrap: bool,
    factor: f64,
    points: &mut Vec<V3>,
    length: &mut f64,
) {
    const DESIRED_SEG_LENGTH: f64 = 0.001;
    let dr = r1 - r2;
    let len = norm(&dr) / factor;
    let num_path_segments;
    if len < DESIRED_SEG_LENGTH {
        points.clear();
        points.push(*r1);
        points.push(*r2);
        *length = len * factor;
        return;
    } else {
        let n = c_int(len / DESIRED_SEG_LENGTH);
        if n <= 0 {
            // OpenSim stores the unscaled length here (it is divided by the factor again).
            *length = len;
            return;
        }
        num_path_segments = n.min(499);
    }
    let num_interior_pts = num_path_segments - 1;

    let ux = [1.0, 0.0, 0.0];
    let mut imax = 0;
    for i in 1..3 {
        if vs[i].abs() > vs[imax].abs() {
            imax = i;
        }
    }
    let mut u = V3::zeros();
    u[imax] = 1.0;
    let mu = (-dot(vs, m) - vs4) / dot(vs, &u);
    let mut a0 = V3::zeros();
    for i in 0..3 {
        a0[i] = m[i] + mu * u[i];
    }
    let ar1 = unit_or_zero(&(r1 - a0));
    let ar2 = unit_or_zero(&(r2 - a0));
    let phi0 = dot(&ar1, &ar2).acos();
    let dphi = if far_side_wrap {
        -two_pi_minus(phi0) / num_path_segments as f64
    } else {
        phi0 / num_path_segments as f64
    };
    let vsz = unit_or_zero(&cross(&ar1, &ar2));
    let vsy = cross(&vsz, &ar1);
    let r0 = [
        [ar1.x, vsy.x, vsz.x],
        [ar1.y, vsy.y, vsz.y],
        [ar1.z, vsy.z, vsz.z],
    ];
    let mut rphi = [[0.0; 3]; 3];
    rphi[2][2] = 1.0;

    points.clear();
    points.push(*r1);
    let mut f2 = V3::zeros();
    for j in 0..3 {
        f2[j] = (a0[j] - m[j]) / a[j];
    }
    for i in 0..num_interior_pts {
        let phi = (i + 1) as f64 * dphi;
        rphi[0][0] = phi.cos();
        rphi[0][1] = -phi.sin();
        rphi[1][0] = phi.sin();
        rphi[1][1] = phi.cos();
        let mut r = V3::zeros();
        for j in 0..3 {
            r[j] = 0.0;
            for k in 0..3 {
                let mut tk = 0.0;
                for l in 0..3 {
                    tk += rphi[k][l] * ux[l];
                }
                r[j] += r0[j][k] * tk;
            }
        }
        let mut f1 = V3::zeros();
        for j in 0..3 {
            f1[j] = r[j] / a[j];
        }
        let aa = dot(&f1, &f1);
        let bb = 2.0 * dot(&f1, &f2);
        let cc = dot(&f2, &f2) - 1.0;
        let mu3 = (-bb + (sqr(bb) - 4.0 * aa * cc).sqrt()) / (2.0 * aa);
        let mut s = V3::zeros();
        for j in 0..3 {
            s[j] = a0[j] + mu3 * r[j];
        }
        points.push(s);
    }
    points.push(*r2);

    *length = 0.0;
    for i in 0..num_path_segments as usize {
        *length += norm(&(points[i + 1] - points[i]));
    }
}

/// `findClosestPoint`: the point of the ellipsoid (semi-axes `a`, scaled) closest to `uvw`.
/// Points within 2e-13 of a coordinate plane (or `special_axis`) reduce to the ellipse in that
/// plane (choosing, near several planes, the one whose other two unscaled `dims` sum least);
/// otherwise Newton's method on the Lagrange parameter, `None` when 64 steps do not bring the
/// sextic below 1e-9 (OpenSim then leaves its output untouched).
fn find_closest_point(dims: &V3, a: &V3, uvw: &V3, special_axis: Option<usize>) -> Option<V3> {
    let (a, b, c) = (a.x, a.y, a.z);
    let (u, v, w) = (uvw.x, uvw.y, uvw.z);
    let mut special = special_axis;
    if special.is_none() {
        let mut min_sum = f64::INFINITY;
        for i in 0..3 {
            if equal_within_error(0.0, uvw[i]) {
                let mut sum = 0.0;
                for j in 0..3 {
                    if j != i {
                        sum += dims[j];
                    }
                }
                if min_sum > sum {
                    special = Some(i);
                    min_sum = sum;
                }
            }
        }
    }
    match special {
        Some(0) => {
            let (y, z) = closest_point_to_ellipse(b, c, v, w);
            return Some(V3::new(u, y, z));
        }
        Some(1) => {
            let (z, x) = closest_point_to_ellipse(c, a, w, u);
            return Some(V3::new(x, v, z));
        }
        Some(2) => {
            let (x, y) = closest_point_to_ellipse(a, b, u, v);
            return Some(V3::new(x, y, w));
        }
        _ => {}
    }

    let (a2, b2, c2) = (a * a, b * b, c * c);
    let (u2, v2, w2) = (u * u, v * v, w * w);
    let (a2u2, b2v2, c2w2) = (a2 * u2, b2 * v2, c2 * w2);
    let mut t = if (u / a) * (u / a) + (v / b) * (v / b) + (w / c) * (w / c) < 1.0 {
        0.0
    } else {
        let mut max = a;
        if b > max {
            max = b;
        }
        if c > max {
            max = c;
        }
        max * (u * u + v * v + w * w).sqrt()
    };
    for _ in 0..64 {
        let p = t + a2;
        let p2 = p * p;
        let q = t + b2;
        let q2 = q * q;
        let r = t + c2;
        let r2 = r * r;
        let f = p2 * q2 * r2 - a2u2 * q2 * r2 - b2v2 * p2 * r2 - c2w2 * p2 * q2;
        if f.abs() < 1e-09 {
            return Some(V3::new(a2 * u / p, b2 * v / q, c2 * w / r));
        }
        let pq = p * q;
        let pr = p * r;
        let qr = q * r;
        let pqr = p * q * r;
        let fp = 2.0
            * (pqr * (qr + pr + pq)
                - a2u2 * qr * (q + r)
                - b2v2 * pr * (p + r)
                - c2w2 * pq * (p + q));
        t -= f / fp;
    }
    None
}

/// `closestPointToEllipse`: the point of the ellipse (x/a)² + (y/b)² = 1 closest to (u, v).
fn closest_point_to_ellipse(a: f64, b: f64, u: f64, v: f64) -> (f64, f64) {
    let (a2, b2) = (a * a, b * b);
    let (u2, v2) = (u * u, v * v);
    let (a2u2, b2v2) = (a2 * u2, b2 * v2);
    let near_x_origin = equal_within_error(0.0, u);
    let near_y_origin = equal_within_error(0.0, v);

    if near_x_origin && near_y_origin {
        return if a < b {
            (if u < 0.0 { -a } else { a }, v)
        } else {
            (u, if v < 0.0 { -b } else { b })
        };
    }
    if near_x_origin {
        return if a >= b || v.abs() >= b - a2 / b {
            (u, if v >= 0.0 { b } else { -b })
        } else {
            let y = b2 * v / (b2 - a2);
            let ydb = y / b;
            (a * (1.0 - ydb * ydb).abs().sqrt(), y)
        };
    }
    if near_y_origin {
        return if b >= a || u.abs() >= a - b2 / a {
            (if u >= 0.0 { a } else { -a }, v)
        } else {
            let x = a2 * u / (a2 - b2);
            let xda = x / a;
            (x, b * (1.0 - xda * xda).abs().sqrt())
        };
    }

    let mut t = if (u / a) * (u / a) + (v / b) * (v / b) < 1.0 {
        0.0
    } else {
        let mut max = a;
        if b > max {
            max = b;
        }
        max * (u * u + v * v).sqrt()
    };
    let (mut p, mut q) = (0.0, 0.0);
    for _ in 0..64 {
        p = t + a2;
        let p2 = p * p;
        q = t + b2;
        let q2 = q * q;
        let f = p2 * q2 - a2u2 * q2 - b2v2 * p2;
        if f.abs() < 1e-09 {
            break;
        }
        let fp = 2.0 * (p * q * (p + q) - a2u2 * q - b2v2 * p);
        t -= f / fp;
    }
    (a2 * u / p, b2 * v / q)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn approx_inverse_ok(m: [[f64; 4]; 4]) {
        let inv = invert4(&m);
        for i in 0..4 {
            for j in 0..4 {
                let mut s = 0.0;
                for k in 0..4 {
                    s += m[i][k] * inv[k][j];
                }
                let e = if i == j { 1.0 } else { 0.0 };
                assert!((s - e).abs() < 1e-13, "({i},{j}) {s}");
            }
        }
    }

    #[test]
    fn inverse_of_4x4() {
        approx_inverse_ok([
            [4.0, 1.0, 0.5, 0.1],
            [1.0, 3.0, 0.2, 0.0],
            [0.5, 0.2, 2.0, 1.0],
            [0.1, 0.0, 1.0, 1.5],
        ]);
        // Needs pivoting.
        approx_inverse_ok([
            [0.0, 1.0, 2.0, 0.0],
            [1.0, 0.0, 0.0, 3.0],
            [0.0, 4.0, 1.0, 1.0],
            [2.0, 0.0, 1.0, 0.0],
        ]);
    }

    #[test]
    fn closest_point_on_a_sphere_is_radial() {
        let a = V3::new(1.0, 1.0, 1.0);
        let p = V3::new(0.9, 1.3, -0.4);
        let c = find_closest_point(&a, &a, &p, None).unwrap();
        let e = p / p.norm();
        assert!((c - e).norm() < 1e-9, "{c:?} {e:?}");
    }

    /// An ellipsoid with equal semi-axes wraps a segment in the xy plane like a sphere (to the
    /// ~1 mm chord discretization of the length).
    #[test]
    fn round_ellipsoid_wraps_like_a_sphere() {
        let (r, d, h) = (0.05_f64, 0.2_f64, 0.01_f64);
        let p1 = V3::new(-d, h, 0.0);
        let p2 = V3::new(d, h, 0.0);
        let e = wrap_line(&V3::new(r, r, r), 0, 0, WrapMethod::Hybrid, &p1, &p2);
        let s = super::super::sphere::wrap_line(r, 0, 0, &p1, &p2);
        assert_eq!(e.code, WrapAction::MandatoryWrap);
        assert!((e.r1 - s.r1).norm() < 1e-5, "{:?} {:?}", e.r1, s.r1);
        assert!((e.r2 - s.r2).norm() < 1e-5);
        assert!(
            (e.length - s.length).abs() < 1e-4,
            "{} {}",
            e.length,
            s.length
        );
    }
}
