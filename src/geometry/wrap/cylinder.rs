//! `WrapCylinder::wrapLine` and its helical path (`_make_spiral_path`, `_adjust_tangent_point`),
//! step by step as OpenSim 4.6 computes them. The cylinder's axis is its frame's z axis, centred
//! on the origin; `length` only limits where tangent points may lie.
//!
//! The algorithm:
//!
//! 1. **Inside radius**: a point closer to the (infinite) axis than the radius → `InsideRadius`.
//! 2. The closest points of the line p1→p2 and the axis line through z = ±L/2 (`near12` at
//!    parameter `t12` on p1→p2, `near00` on the axis; OpenSim does not check that `near00`
//!    lies between the ends).
//! 3. **Unconstrained** (quadrant `all`): `MandatoryWrap` when |near12 − near00| < r and
//!    0 < t12 < 1 (the segment passes within the radius of the axis), otherwise `NoWrap`.
//! 4. Tangent candidates: from each point p, in the plane through p normal to the axis, the two
//!    points where the lines from p touch the circle (r1a, r1b for p1; r2a, r2b for p2).
//! 5. **Constrained** (quadrant ±x/±y/±z, `_wrapSign`, `_wrapAxis`): if either point is on the
//!    active side, `MandatoryWrap` when the segment passes the core as in 3, else `Wrapped` when
//!    the points are on opposite sides and `near12` is not on the active side, else `NoWrap`.
//!    If *neither* point is on the active side the code falls through with `Wrapped` (an
//!    OpenSim quirk, kept). The tangent pair is chosen by the active side of the candidates
//!    (r1a/r2b or r1b/r2a), `far_side_wrap` from comparing the angles α (r1a–r2b) and β
//!    (r1b–r2a), and `long_wrap` when (r1 − p11 + r2 − p22) · (r1 − p1 + r2 − p2) < 0.
//!    Unconstrained: the pair whose radial directions are the most parallel.
//! 6. The apex: the point of the cylinder (on the side picked by the distance to the point
//!    mpt of p1→p2 split in the ratio of the points' axis distances, or the opposite side when
//!    `far_side_wrap`); the plane through p1, p2 and the apex; r1 and r2 slide along the axis
//!    to that plane (each only when the closest point of the line through p11 *along p22* — the
//!    point p22 used as a direction, as OpenSim does — is nearer the other end than p11 is).
//! 7. **Finite length**: `NoWrap` when both r1 and r2 lie beyond ±L/2 in z.
//! 8. The helix from r1 to r2: angle θ = atan2((u×v)·z, u·v) of the radial vectors (2π − θ for
//!    a long wrap; note that OpenSim passes `long_wrap`, not `far_side_wrap`, here), length
//!    √((rθ)² + Δz²), sampled every 2 mm for display. With a single PathWrap on the path that is
//!    all. With several, at the second sample OpenSim nudges r1 and r2 (1.5× towards the
//!    intersection of p→w with the line through r along the axis) while the helix leaves r at
//!    more than 0.1° from the straight line's direction, restarting up to 100 times.

// Comparisons are written as OpenSim writes them: with NaN operands (which OpenSim's code can
// produce and then test) the forms clippy suggests would branch differently.
#![allow(
    clippy::manual_range_contains,
    clippy::nonminimal_bool,
    clippy::neg_cmp_op_on_partial_ord
)]

use super::math::*;
use super::{Raw, WrapAction};

/// How the helix is laid out once r1 and r2 are known (OpenSim's branches of
/// `_make_spiral_path`). OpenSim has a third: a cylinder of a model whose display hints have
/// visualization disabled (Moco does that), on a path with a single PathWrap, keeps only the
/// helix's two end points as surface points. Its tangent points and length are those of
/// `Sampled { adjust: false }`; only the display points differ. The default display hints
/// (scripts, the GUI) have visualization enabled, which is the case reproduced here.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Helix {
    /// Sampled every 2 mm (n = ⌊length / 2 mm⌋ points from r1, r2 excluded); `adjust`: the
    /// tangent points are adjusted (paths with several PathWraps). `display`: all the samples
    /// are kept; otherwise only the first (the samples after the second never change the
    /// tangent points or the length, and a path needs to know only that there are some).
    Sampled { adjust: bool, display: bool },
}

/// Axis and a point of it.
const P0: V3 = V3::new(0.0, 0.0, -1.0);
const DN: V3 = V3::new(0.0, 0.0, 1.0);
const MAX_ITERATIONS: i32 = 100;
/// `0.1 * SimTK_DEGREE_TO_RADIAN` (the comment in OpenSim says 1 degree).
const TANGENCY_THRESHOLD: f64 = 0.1 * DEGREE_TO_RADIAN;

fn no_result(code: WrapAction) -> Raw {
    Raw {
        code,
        flag: false,
        r1: NAN3,
        r2: NAN3,
        length: 0.0,
        points: Vec::new(),
    }
}

/// The two tangent candidates from `p` (with `pa` its closest point of the axis):
/// `(a, b, |p − pa|)`.
fn tangent_candidates(p: &V3, pa: &V3, radius: f64) -> (V3, V3, f64) {
    let (vv, p_dist) = normalize_or_zero(&(p - pa));
    let sin_theta = radius / p_dist;
    let dist = radius * sin_theta;
    let pp = V3::new(pa.x + dist * vv.x, pa.y + dist * vv.y, pa.z + dist * vv.z);
    let dist = (radius * radius - dist * dist).sqrt();
    let uu = cross(&DN, &vv);
    (
        V3::new(pp.x + dist * uu.x, pp.y + dist * uu.y, pp.z + dist * uu.z),
        V3::new(pp.x - dist * uu.x, pp.y - dist * uu.y, pp.z - dist * uu.z),
        p_dist,
    )
}

/// `WrapCylinder::wrapLine` for a cylinder of this radius and length, quadrant given as
/// OpenSim's `_wrapSign` (0: all) and `_wrapAxis`; points in the cylinder's frame.
pub(crate) fn wrap_line(
    radius: f64,
    length: f64,
    wrap_sign: i32,
    wrap_axis: usize,
    p1: &V3,
    p2: &V3,
    helix: Helix,
) -> Raw {
    use WrapAction::*;
    let r_squared = radius * radius;
    let constrained = wrap_sign != 0;
    let mut return_code = Wrapped;
    let mut far_side_wrap = false;
    let mut long_wrap = false;

    if dist_sq_point_to_line(p1, &P0, &DN) < r_squared
        || dist_sq_point_to_line(p2, &P0, &DN) < r_squared
    {
        return no_result(InsideRadius);
    }

    let cyl_start = V3::new(0.0, 0.0, -0.5 * length);
    let cyl_end = V3::new(0.0, 0.0, 0.5 * length);
    // Parallel lines: OpenSim leaves the points unwritten and t12 = NaN (so every test on them
    // fails); NaN points give the same outcome.
    let (near12, t12, near00) = match intersect_lines(p1, p2, &cyl_start, &cyl_end) {
        Some((a, s, b, _)) => (a, s, b),
        None => (NAN3, f64::NAN, NAN3),
    };
    let through_core = dist_sq(&near12, &near00) < r_squared && t12 > 0.0 && t12 < 1.0;

    if !constrained {
        if through_core {
            return_code = MandatoryWrap;
        } else {
            return no_result(NoWrap);
        }
    }

    let p11 = axis_point(p1);
    let p22 = axis_point(p2);
    let (r1a, r1b, p11_dist) = tangent_candidates(p1, &p11, radius);
    let (r2a, r2b, p22_dist) = tangent_candidates(p2, &p22, radius);

    let (mut r1, mut r2);
    if constrained {
        let ax = wrap_axis;
        let on = |v: f64| dsign(v) == wrap_sign;
        if on(p1[ax]) || on(p2[ax]) {
            if through_core {
                return_code = MandatoryWrap;
            } else if dsign(p1[ax]) != dsign(p2[ax]) && !on(near12[ax]) {
                return_code = Wrapped;
            } else {
                return no_result(NoWrap);
            }
        }
        let r1am = r1a - p11;
        let r1bm = r1b - p11;
        let r2am = r2a - p22;
        let r2bm = r2b - p22;
        let alpha = (dot(&r1am, &r2bm) / (norm(&r1am) * norm(&r2bm))).acos();
        let beta = (dot(&r1bm, &r2am) / (norm(&r1bm) * norm(&r2am))).acos();

        // (r1, r2, far_side_wrap) for the pairs a–b and b–a.
        let pair_ab = (r1a, r2b, alpha > beta);
        let pair_ba = (r1b, r2a, !(alpha > beta));
        let choice = match (on(r1a[ax]), on(r1b[ax])) {
            (true, true) => {
                if on(r2a[ax]) {
                    pair_ba
                } else {
                    pair_ab
                }
            }
            (true, false) => pair_ab,
            (false, true) => pair_ba,
            (false, false) => {
                if on(r2a[ax]) {
                    pair_ba
                } else if on(r2b[ax]) {
                    pair_ab
                } else if alpha > beta {
                    (r1a, r2b, true)
                } else {
                    (r1b, r2a, true)
                }
            }
        };
        (r1, r2, far_side_wrap) = choice;

        let sum_musc = (r1 - p1) + (r2 - p2);
        let sum_r = (r1 - p11) + (r2 - p22);
        if dot(&sum_r, &sum_musc) < 0.0 {
            long_wrap = true;
        }
    } else {
        let r1am = unit_or_zero(&(r1a - p11));
        let r1bm = unit_or_zero(&(r1b - p11));
        let r2am = unit_or_zero(&(r2a - p22));
        let r2bm = unit_or_zero(&(r2b - p22));
        let dot1 = dot(&r1am, &r2am);
        let dot2 = dot(&r1am, &r2bm);
        let dot3 = dot(&r1bm, &r2am);
        let dot4 = dot(&r1bm, &r2bm);
        (r1, r2) = if dot1 > dot2 && dot1 > dot3 && dot1 > dot4 {
            (r1a, r2a)
        } else if dot2 > dot3 && dot2 > dot4 {
            (r1a, r2b)
        } else if dot3 > dot4 {
            (r1b, r2a)
        } else {
            (r1b, r2b)
        };
    }

    // The apex: where the plane through p1, p2 and the axis point below mpt meets the cylinder.
    let t = p11_dist / (p11_dist + p22_dist);
    let mpt = V3::new(
        p1.x + t * (p2.x - p1.x),
        p1.y + t * (p2.y - p1.y),
        p1.z + t * (p2.z - p1.z),
    );
    let axispt = axis_point(&mpt);
    let l1 = unit_or_zero(&(p1 - axispt));
    let l2 = unit_or_zero(&(p2 - axispt));
    let plane_normal = unit_or_zero(&unit_vec(&cross(&l1, &l2)));
    let vert1 = unit_or_zero(&cross(&DN, &plane_normal));
    let vert2 = unit_or_zero(&cross(&plane_normal, &DN));
    let apex1 = V3::new(
        axispt.x + radius * vert1.x,
        axispt.y + radius * vert1.y,
        axispt.z + radius * vert1.z,
    );
    let apex2 = V3::new(
        axispt.x + radius * vert2.x,
        axispt.y + radius * vert2.y,
        axispt.z + radius * vert2.z,
    );
    let dist1 = dist_sq(&mpt, &apex1);
    let dist2 = dist_sq(&mpt, &apex2);
    let apex = if (dist1 < dist2) != far_side_wrap {
        apex1
    } else {
        apex2
    };

    // Slide r1 and r2 along the axis to the plane through p1, p2 and the apex.
    let uu = unit_or_zero(&(p1 - apex));
    let vv = unit_or_zero(&(p2 - apex));
    let plane_normal = unit_vec(&cross(&uu, &vv));
    let d = -p1.x * plane_normal.x - p1.y * plane_normal.y - p1.z * plane_normal.z;
    let along = |r: &V3, s: f64| V3::new(r.x + s * DN.x, r.y + s * DN.y, r.z + s * DN.z);
    let r1_lo = V3::new(r1.x - 10.0 * DN.x, r1.y - 10.0 * DN.y, r1.z - 10.0 * DN.z);
    let r2_lo = V3::new(r2.x - 10.0 * DN.x, r2.y - 10.0 * DN.y, r2.z - 10.0 * DN.z);
    let r1_hi = along(&r1, 10.0);
    let r2_hi = along(&r2, 10.0);
    let r1_inter = intersect_line_seg_plane(&r1_lo, &r1_hi, &plane_normal, d);
    let r2_inter = intersect_line_seg_plane(&r2_lo, &r2_hi, &plane_normal, d);
    if let Some(r1p) = r1_inter {
        let (c, _) = closest_point_on_line(&r1p, &p11, &p22);
        if dist_sq(&c, &p22) < dist_sq(&p11, &p22) {
            r1 = r1p;
        }
    }
    if let Some(r2p) = r2_inter {
        let (c, _) = closest_point_on_line(&r2p, &p11, &p22);
        if dist_sq(&c, &p11) < dist_sq(&p22, &p11) {
            r2 = r2p;
        }
    }

    let half_l = length / 2.0;
    if (r1.z < -half_l || r1.z > half_l) && (r2.z < -half_l || r2.z > half_l) {
        return Raw {
            code: NoWrap,
            flag: false,
            r1,
            r2,
            length: 0.0,
            points: Vec::new(),
        };
    }

    let (path_length, points) =
        make_spiral_path(radius, p1, p2, long_wrap, &mut r1, &mut r2, helix);
    Raw {
        code: return_code,
        flag: true,
        r1,
        r2,
        length: path_length,
        points,
    }
}

// The helix and its adjustment below are `_make_spiral_path` and `_adjust_tangent_point` with
// the cylinder frame's constants folded in by hand, so that the restarts of the adjustment (up
// to 100 per call on a path with several PathWraps, each with two helix samples and two
// adjustments) cost what they must and no more. Every value is the one OpenSim's code
// computes, bit for bit (the digest test `bit_identical_sweep` checks it). The shortcuts, each
// exact in IEEE 754 double arithmetic (round to nearest, no fused operations):
//
// * DN = (0, 0, 1) normalised is itself: |DN| = √(0·0 + 0·0 + 1·1) = √1 = 1, and 1/1 = 1,
//   0·1 = 0, 0/1 = 0; so `normalize_or_zero(DN)` = (DN, 1) and `unit_vec(DN)` = DN.
// * x·1 = x and x − 0 = x (also for −0, ±∞ and NaN); x + 0 is *not* dropped (−0 + 0 = +0),
//   nor x·0 (±0 by the sign of x, NaN for ±∞): those stay written out.
// * The rotation about DN is derived entry by entry below (`helix_point`).
// * Values of the original that are never used (the other parameters and point of
//   `intersect_lines`, the parameter of `closest_point_on_line`) are not computed, and the
//   norm of a vector OpenSim normalises twice is computed once.
// * The acos of `_adjust_tangent_point` only feed a comparison; they are skipped when its
//   outcome is certain (`exceeds_tangency_threshold`).

/// `dot(v, DN)` = v.x·0 + v.y·0 + v.z·1, with v.z·1 = v.z.
#[inline(always)]
fn dot_dn(v: &V3) -> f64 {
    v.x * 0.0 + v.y * 0.0 + v.z
}

/// `closest_point_on_line(pt, line_pt, DN).0` given `normalize_or_zero(pt − line_pt)` =
/// `(unit, mag)`: t = dot(unit, DN)·mag, and the point line_pt + t·DN = line_pt + (t·0, t·0, t).
#[inline(always)]
fn along_dn(line_pt: &V3, unit: &V3, mag: f64) -> V3 {
    let t = dot_dn(unit) * mag;
    V3::new(line_pt.x + t * 0.0, line_pt.y + t * 0.0, line_pt.z + t)
}

/// `closest_point_on_line(r, P0, DN).0`: r − P0 = (r.x − 0, r.y − 0, r.z − (−1)).
#[inline(always)]
fn axis_point(r: &V3) -> V3 {
    let (unit, mag) = normalize_or_zero(&V3::new(r.x, r.y, r.z + 1.0));
    along_dn(&P0, &unit, mag)
}

/// `mat_vec(&rotation_about_vector(angle, &DN), r) + scale(rise, &DN)`: the point of the helix.
///
/// SimTK's rotation goes through the quaternion q = [c, s·0, s·0, s·1] (c = cos(angle/2),
/// s = sin(angle/2), negated both when c < 0), so with z = s·0 (±0 with the sign of s):
/// q0q0 = c², q3q3 = s², q0q3 = c·s, q1q1 = q2q2 = q1q2 = z·z = +0, q1q3 = q2q3 = z·s = +0
/// (equal signs), q0q1 = q0q2 = c·z = z (c > 0). The entries, each as
/// `rotation_from_quaternion` evaluates it (c² > 0: the cosine of a double is never 0, nor
/// below 1e-19 in magnitude, so c² is a positive normal number):
///
/// * (0,0) = ((c² + 0) − 0) − s² = c² − s² (c² > 0, so adding or subtracting +0 is exact);
/// * (1,1) = (c² − 0) + (0 − s²) = c² + (−s²), the same as c² − s² (also for s² = +0);
/// * (2,2) = (c² − 0) − (0 − s²) = c² + s² (likewise);
/// * (0,1) = 2·(+0 − c·s) and (1,0) = 2·(+0 + c·s), kept as written;
/// * (0,2) = 2·(+0 + z), (1,2) = 2·(+0 − z), (2,0) = 2·(+0 − z), (2,1) = 2·(+0 + z): all +0
///   (+0 + ±0 = +0 − ±0 = +0), and their products with r stay written out.
///
/// A NaN angle makes c, s and therefore (0,0), (1,0) and (2,2) NaN: every component is NaN,
/// as in the original. The sums are SimTK's, left to right; `scale(rise, DN)` is
/// (rise·0, rise·0, rise).
#[inline(always)]
fn helix_point(r: &V3, angle: f64, rise: f64) -> V3 {
    let mut ca2 = (angle / 2.0).cos();
    let mut sa2 = (angle / 2.0).sin();
    if ca2 < 0.0 {
        ca2 = -ca2;
        sa2 = -sa2;
    }
    let (cc, ss, cs) = (ca2 * ca2, sa2 * sa2, ca2 * sa2);
    let m00 = cc - ss;
    let m01 = 2.0 * (0.0 - cs);
    let m10 = 2.0 * (0.0 + cs);
    let m22 = cc + ss;
    V3::new(
        m00 * r.x + m01 * r.y + 0.0 * r.z + rise * 0.0,
        m10 * r.x + m00 * r.y + 0.0 * r.z + rise * 0.0,
        0.0 * r.x + 0.0 * r.y + m22 * r.z + rise,
    )
}

/// `_make_spiral_path`: the helix from r1 to r2 (adjusting them when `helix` says so); returns
/// its length and its surface points.
///
/// OpenSim lays the samples out from i = 0 and, at i = 1, adjusts r1 and r2 and restarts when
/// either moved. Here a restart computes only what the adjustment reads (the helix through the
/// current r1 and r2, its sample at t = 1/n, and the sample at 1 − t through the adjusted r1);
/// the samples are laid out once, after the last restart (the sample at i = 0 has no effect on
/// the restarts, and the one at i = 1 is reused: when no end moved, r1 is unchanged).
fn make_spiral_path(
    radius: f64,
    p1: &V3,
    p2: &V3,
    far_side_wrap: bool,
    r1: &mut V3,
    r2: &mut V3,
    helix: Helix,
) -> (f64, Vec<V3>) {
    let Helix::Sampled { adjust, display } = helix;
    let sense = if far_side_wrap { -1.0 } else { 1.0 };
    let mut iterations = 0;
    // 1/n of the last restart: n rarely changes from one restart to the next, and with the
    // quotient at hand the samples need not wait for the division (the same value, bit for bit).
    let (mut last_n, mut last_t) = (0, f64::NAN);
    loop {
        let (r1a, r2a) = (axis_point(r1), axis_point(r2));
        let axial_dist = dot_dn(&(r2a - r1a));
        let uu = *r1 - r1a;
        let vv = *r2 - r2a;
        let mut theta = dot_dn(&cross(&uu, &vv)).atan2(dot(&uu, &vv));
        if far_side_wrap {
            theta = two_pi_minus(theta);
        }
        let x = radius * theta;
        let y = axial_dist;
        let wrap_path_length = (x * x + y * y).sqrt();
        let n = c_int(wrap_path_length / 0.002).max(1);
        // The sample i of n: t = i / n (i and n converted to double exactly).
        let sample = |r1: &V3, t: f64| helix_point(r1, sense * t * theta, t * axial_dist);

        let mut second = None;
        if n >= 2 && iterations < MAX_ITERATIONS && adjust {
            if n != last_n {
                (last_n, last_t) = (n, 1.0 / n as f64);
            }
            let t = last_t;
            let wrap_pt = sample(r1, t);
            let did_adjust_r1 = adjust_tangent_point(p1, r1, &wrap_pt);
            // OpenSim's lambda reads r1 by reference: the already adjusted r1.
            let temp_wrap_pt = sample(r1, 1.0 - t);
            let did_adjust_r2 = adjust_tangent_point(p2, r2, &temp_wrap_pt);
            if did_adjust_r1 || did_adjust_r2 {
                iterations += 1;
                continue;
            }
            second = Some(wrap_pt);
        }

        // The samples of the final helix: all n when displayed, else only the first.
        let kept = if display { n as usize } else { 1 };
        let mut points = Vec::with_capacity(kept.min(4096));
        // t = 0 / n = +0 (n ≥ 1).
        points.push(sample(r1, 0.0));
        for i in 1..kept {
            points.push(match (i, second) {
                (1, Some(p)) => p,
                _ => sample(r1, i as f64 / n as f64),
            });
        }
        return (wrap_path_length, points);
    }
}

/// |acos a − acos b| > TANGENCY_THRESHOLD, as `_adjust_tangent_point` computes it
/// (`(alpha − omega).abs() > threshold` with alpha = acos a, omega = acos b), without the two
/// acos when the outcome is certain; the acos values are used for nothing else.
///
/// For a, b in [−1, 1], with m = max(|a|, |b|), the mean value theorem on acos (whose
/// derivative −1/√(1 − x²) is at least 1 and at most 1/√(1 − m²) in magnitude between a and
/// b) bounds the exact difference: |a − b| ≤ |acos a − acos b| ≤ |a − b| / √(1 − m²). The
/// library's acos is within 1 ulp (≤ 4.5e-16 on [0, π]; glibc documents 1 ulp), the
/// subtractions and the bound's own arithmetic within a few units of 2⁻⁵³ relative; with
/// margins of 1e-9 rad (more than 10⁶ times those errors, 6e-7 of the threshold) the computed
/// `(alpha − omega).abs()` is then certainly above the threshold when |a − b| > threshold +
/// 1e-9, and certainly not above it when |a − b| < (threshold − 1e-9)·√((1 − m)(1 + m)).
/// Otherwise (and for arguments outside [−1, 1] or NaN, whose acos is NaN and the comparison
/// false) the acos are computed as OpenSim does. On the gait models, over 99 % of the calls
/// are decided by the bounds.
#[inline(always)]
fn exceeds_tangency_threshold(a: f64, b: f64) -> bool {
    const CERTAINLY_ABOVE: f64 = TANGENCY_THRESHOLD + 1e-9;
    const CERTAINLY_BELOW: f64 = TANGENCY_THRESHOLD - 1e-9;
    if a >= -1.0 && a <= 1.0 && b >= -1.0 && b <= 1.0 {
        let d = (a - b).abs();
        if d > CERTAINLY_ABOVE {
            return true;
        }
        let m = a.abs().max(b.abs());
        if d < CERTAINLY_BELOW * ((1.0 - m) * (1.0 + m)).sqrt() {
            return false;
        }
    }
    (a.acos() - b.acos()).abs() > TANGENCY_THRESHOLD
}

/// `_adjust_tangent_point`: moves r1 when the helix leaves it (towards w1) at an angle to the
/// axis that differs from that of p→r1 by more than the tangency threshold.
///
/// OpenSim normalises r1 − pt1 and w1 − r1 for the angles, and again (as pt1 − r1 and
/// w1 − r1) for the closest points of the line through r1 along the axis: the norms are the
/// same (|pt1 − r1| = |r1 − pt1| term by term: (−x)² = x², and a zero difference is +0 either
/// way), so they are computed once, and w1 − r1's unit vector serves both.
#[inline(always)]
fn adjust_tangent_point(pt1: &V3, r1: &mut V3, w1: &V3) -> bool {
    let pr = *r1 - pt1;
    let pr_mag = norm(&pr);
    let pr_vec = scaled_unit(&pr, pr_mag);
    let (rw_vec, rw_mag) = normalize_or_zero(&(w1 - *r1));
    if !exceeds_tangency_threshold(dot_dn(&pr_vec), dot_dn(&rw_vec)) {
        return false;
    }
    // closest_point_on_line(pt1, r1, DN) and closest_point_on_line(w1, r1, DN).
    let p1a = along_dn(r1, &scaled_unit(&(pt1 - *r1), pr_mag), pr_mag);
    let w1a = along_dn(r1, &rw_vec, rw_mag);
    // intersect_lines(pt1, w1, p1a, w1a): only its point on p1a→w1a is used.
    let (vec1, _) = normalize_or_zero(&(w1 - pt1));
    let (vec2, _) = normalize_or_zero(&(w1a - p1a));
    let cross_prod = cross(&vec1, &vec2);
    let denom = dot(&cross_prod, &cross_prod);
    let p1aw1a_int = if equal_within_error(denom, 0.0) {
        NAN3
    } else {
        let d = p1a - pt1;
        let mat = [
            [d.x, d.y, d.z],
            [vec1.x, vec1.y, vec1.z],
            [cross_prod.x, cross_prod.y, cross_prod.z],
        ];
        let t = det3(&mat) / denom;
        p1a + scale(t, &vec2)
    };
    *r1 = V3::new(
        r1.x + 1.5 * (p1aw1a_int.x - r1.x),
        r1.y + 1.5 * (p1aw1a_int.y - r1.y),
        r1.z + 1.5 * (p1aw1a_int.z - r1.z),
    );
    true
}

/// `normalize_or_zero(v).0` given `mag` = |v|: v·(1/|v|), or zero when |v| < ε.
#[inline(always)]
fn scaled_unit(v: &V3, mag: f64) -> V3 {
    if mag >= f64::EPSILON {
        let s = 1.0 / mag;
        V3::new(v.x * s, v.y * s, v.z * s)
    } else {
        V3::zeros()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wrap(p1: V3, p2: V3, sign: i32, axis: usize) -> Raw {
        wrap_line(
            0.05,
            1.0,
            sign,
            axis,
            &p1,
            &p2,
            Helix::Sampled {
                adjust: false,
                display: true,
            },
        )
    }

    /// A segment in the plane z = 0 passing the cylinder symmetrically: the tangent points and
    /// the arc by hand.
    #[test]
    fn symmetric_pass_by_hand() {
        let r = 0.05;
        let d = 0.2;
        let w = wrap(V3::new(-d, 0.01, 0.0), V3::new(d, 0.01, 0.0), 0, 0);
        assert_eq!(w.code, WrapAction::MandatoryWrap);
        assert!(w.flag);
        // Tangent from (±d, 0.01): the exact wrap of a line at height h over a circle needs the
        // tangent from each point; both points are at distance ρ = √(d² + h²) from the axis.
        let h: f64 = 0.01;
        let rho = (d * d + h * h).sqrt();
        // Angle of each point from +x and of the tangent point relative to it.
        let phi1 = h.atan2(-d);
        let phi2 = h.atan2(d);
        let gamma = (r / rho).acos();
        // Tangent points on the upper side (the line passes above the axis).
        let t1 = phi1 - gamma;
        let t2 = phi2 + gamma;
        let e1 = V3::new(r * t1.cos(), r * t1.sin(), 0.0);
        let e2 = V3::new(r * t2.cos(), r * t2.sin(), 0.0);
        assert!((w.r1 - e1).norm() < 1e-15, "{:?} vs {e1:?}", w.r1);
        assert!((w.r2 - e2).norm() < 1e-15, "{:?} vs {e2:?}", w.r2);
        let arc = r * (t1 - t2);
        assert!((w.length - arc).abs() < 1e-15, "{} vs {arc}", w.length);
    }

    #[test]
    fn inside_radius_and_misses() {
        let w = wrap(V3::new(0.03, 0.0, 0.0), V3::new(0.3, 0.2, 0.0), 0, 0);
        assert_eq!(w.code, WrapAction::InsideRadius);
        let w = wrap(V3::new(-0.2, 0.06, 0.0), V3::new(0.2, 0.06, 0.0), 0, 0);
        assert_eq!(w.code, WrapAction::NoWrap);
        // Beyond the cylinder's end: the segment passes the axis line at z = 0.6 > L/2.
        let w = wrap(V3::new(-0.2, 0.01, 0.6), V3::new(0.2, 0.01, 0.6), 0, 0);
        assert_eq!(w.code, WrapAction::NoWrap);
    }

    /// Mirroring the segment in the xz plane mirrors the wrap.
    #[test]
    fn mirror_symmetry() {
        let p1 = V3::new(-0.2, 0.013, -0.05);
        let p2 = V3::new(0.17, 0.021, 0.08);
        let m = |v: V3| V3::new(v.x, -v.y, v.z);
        let a = wrap(p1, p2, 0, 0);
        let b = wrap(m(p1), m(p2), 0, 0);
        assert_eq!(a.code, WrapAction::MandatoryWrap);
        assert_eq!(b.code, WrapAction::MandatoryWrap);
        assert!((m(a.r1) - b.r1).norm() < 1e-15 && (m(a.r2) - b.r2).norm() < 1e-15);
        assert!((a.length - b.length).abs() < 1e-15);
    }

    /// A constrained (+y) cylinder wraps a segment passing below the axis the long way round.
    #[test]
    fn constrained_wraps_over_the_active_side() {
        let p1 = V3::new(-0.2, -0.01, 0.0);
        let p2 = V3::new(0.2, -0.01, 0.0);
        let free = wrap(p1, p2, 0, 1);
        let plus_y = wrap(p1, p2, 1, 1);
        assert_eq!(free.code, WrapAction::MandatoryWrap);
        assert!(free.r1.y < 0.0 && free.r2.y < 0.0);
        // Both points on the inactive side: OpenSim falls through with `Wrapped`.
        assert_eq!(plus_y.code, WrapAction::Wrapped);
        assert!(plus_y.length > free.length);
    }

    /// A deterministic pseudo-random sweep of segments (SplitMix64).
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> u64 {
            self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^ (z >> 31)
        }
        /// Uniform in [0, 1).
        fn unit(&mut self) -> f64 {
            (self.next() >> 11) as f64 / (1u64 << 53) as f64
        }
        fn range(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * self.unit()
        }
        /// Heads or tails (the lowest bit).
        fn coin(&mut self) -> bool {
            self.next() & 1 == 0
        }
        fn pick<T: Copy>(&mut self, items: &[T]) -> T {
            items[(self.next() % items.len() as u64) as usize]
        }
    }

    /// FNV-1a over the bytes of 64-bit words.
    struct Fnv(u64, Coverage);
    /// How many output numbers were NaN, infinite, −0 and +0.
    #[derive(Debug, Default)]
    struct Coverage {
        nan: usize,
        infinite: usize,
        negative_zero: usize,
        positive_zero: usize,
    }
    impl Fnv {
        fn word(&mut self, w: u64) {
            for byte in w.to_le_bytes() {
                self.0 ^= byte as u64;
                self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
            }
        }
        /// The bits of a float; every NaN as one pattern (IEEE 754 and Rust leave the sign and
        /// payload of a NaN result unspecified, and the compiler may commute the operands of
        /// an addition or multiplication, which picks the payload that propagates).
        fn f(&mut self, x: f64) {
            let c = &mut self.1;
            match x {
                _ if x.is_nan() => c.nan += 1,
                _ if x.is_infinite() => c.infinite += 1,
                0.0 if x.is_sign_negative() => c.negative_zero += 1,
                0.0 => c.positive_zero += 1,
                _ => {}
            }
            self.word(if x.is_nan() {
                0x7ff8_0000_0000_0000
            } else {
                x.to_bits()
            });
        }
        fn v3(&mut self, v: &V3) {
            self.f(v.x);
            self.f(v.y);
            self.f(v.z);
        }
    }

    fn bits(v: &V3) -> [u64; 3] {
        [v.x, v.y, v.z].map(|x| if x.is_nan() { u64::MAX } else { x.to_bits() })
    }

    /// A point at distance `rho` from the axis, at angle `phi`, height `z`.
    fn polar(rho: f64, phi: f64, z: f64) -> V3 {
        V3::new(rho * phi.cos(), rho * phi.sin(), z)
    }

    /// One segment of the sweep around a cylinder of this radius and length: general
    /// positions, parallel to the axis, an end inside the radius, through or grazing the axis,
    /// dyadic grid points (exact zeros and signed zeros), equal ends, beyond the ends, far away,
    /// special values.
    fn segment(rng: &mut Rng, radius: f64, length: f64) -> (V3, V3) {
        let zr = if length > 1.0 {
            10.0 * radius
        } else {
            0.9 * length
        };
        let z = |rng: &mut Rng| rng.range(-zr, zr);
        let rho = |rng: &mut Rng| radius * rng.range(1.0, 8.0);
        let phi = |rng: &mut Rng| rng.range(-std::f64::consts::PI, std::f64::consts::PI);
        match rng.next() % 16 {
            // Parallel to the axis.
            0 => {
                let p1 = polar(rho(rng), phi(rng), z(rng));
                (p1, V3::new(p1.x, p1.y, z(rng)))
            }
            // An end inside the radius (or on it).
            1 => {
                let inside = polar(radius * rng.range(0.0, 1.0), phi(rng), z(rng));
                let other = polar(rho(rng), phi(rng), z(rng));
                if rng.coin() {
                    (inside, other)
                } else {
                    (other, inside)
                }
            }
            // Nearly opposite: the segment passes close to the axis.
            2 => {
                let p1 = polar(rho(rng), phi(rng), z(rng));
                let e = radius * rng.range(-1.5, 1.5);
                let a = phi(rng);
                let p2 = V3::new(-p1.x + e * a.cos(), -p1.y + e * a.sin(), z(rng));
                (p1, p2)
            }
            // Dyadic grid: exact zeros, signed zeros, symmetric positions.
            3 | 4 => {
                let g = [
                    -4.0, -3.0, -2.0, -1.5, -1.0, -0.5, -0.0, 0.0, 0.5, 1.0, 1.5, 2.0, 3.0,
                ];
                let s = radius;
                let zs = if length > 1.0 { s } else { 0.25 * length };
                let mut c = || rng.pick(&g);
                let p1 = V3::new(c() * s, c() * s, c() * zs);
                let p2 = V3::new(c() * s, c() * s, c() * zs);
                (p1, p2)
            }
            // Equal ends.
            5 => {
                let p = polar(rho(rng), phi(rng), z(rng));
                (p, p)
            }
            // Beyond the ends (one or both).
            6 if length <= 1.0 => {
                let h = 0.5 * length;
                let beyond = |rng: &mut Rng| {
                    let s = if rng.coin() { 1.0 } else { -1.0 };
                    s * rng.range(h, h + 4.0 * radius)
                };
                let p1 = polar(rho(rng), phi(rng), beyond(rng));
                let z2 = if rng.coin() { beyond(rng) } else { z(rng) };
                (p1, polar(rho(rng), phi(rng), z2))
            }
            // Grazing: the segment's distance to the axis close to the radius.
            7 => {
                let a = phi(rng);
                let d = radius * (1.0 + rng.range(-1e-3, 1e-3));
                let n = V3::new(a.cos(), a.sin(), 0.0);
                let t = V3::new(-a.sin(), a.cos(), rng.range(-0.5, 0.5));
                let (s1, s2) = (radius * rng.range(1.0, 6.0), radius * rng.range(1.0, 6.0));
                (d * n - s1 * t, d * n + s2 * t)
            }
            // Far away and steep.
            8 => {
                let p1 = polar(radius * rng.range(8.0, 40.0), phi(rng), z(rng));
                let p2 = polar(radius * rng.range(8.0, 40.0), phi(rng), z(rng));
                (p1, p2)
            }
            // A coordinate replaced by a special value (OpenSim never sees these, but the
            // transcription must treat them alike).
            9 => {
                let specials = [
                    f64::NAN,
                    f64::INFINITY,
                    -f64::INFINITY,
                    1e300,
                    -1e300,
                    1e-300,
                ];
                let mut p = [
                    polar(rho(rng), phi(rng), z(rng)),
                    polar(rho(rng), phi(rng), z(rng)),
                ];
                let k = (rng.next() % 6) as usize;
                p[k / 3][k % 3] = rng.pick(&specials);
                (p[0], p[1])
            }
            // General positions.
            _ => (
                polar(rho(rng), phi(rng), z(rng)),
                polar(rho(rng), phi(rng), z(rng)),
            ),
        }
    }

    /// The digest of every output bit of `wrap_line` over the sweep.
    fn sweep_digest(segments: usize) -> (u64, [usize; 4], usize, Coverage) {
        let mut rng = Rng(0x5eed_cafe_f00d_0001);
        let mut h = Fnv(0xcbf2_9ce4_8422_2325, Coverage::default());
        let mut codes = [0usize; 4];
        let mut adjusted = 0;
        let radii = [0.004, 0.015, 0.032, 0.05, 0.12];
        let lengths = [0.01, 0.08, 0.3, 1.0, 10000.0];
        let quadrants = [(0, 0), (1, 0), (-1, 0), (1, 1), (-1, 1), (1, 2), (-1, 2)];
        for _ in 0..segments {
            let radius = rng.pick(&radii);
            let length = rng.pick(&lengths);
            let (sign, axis) = rng.pick(&quadrants);
            let (p1, p2) = segment(&mut rng, radius, length);
            let mut unadjusted = None;
            for adjust in [false, true] {
                for display in [false, true] {
                    let helix = Helix::Sampled { adjust, display };
                    let w = wrap_line(radius, length, sign, axis, &p1, &p2, helix);
                    if display {
                        match &unadjusted {
                            None => unadjusted = Some(w.clone()),
                            Some(u) if bits(&u.r1) != bits(&w.r1) || bits(&u.r2) != bits(&w.r2) => {
                                adjusted += 1
                            }
                            _ => {}
                        }
                    }
                    codes[w.code as usize] += 1;
                    h.word(w.code as u64);
                    h.word(w.flag as u64);
                    h.v3(&w.r1);
                    h.v3(&w.r2);
                    h.f(w.length);
                    h.word(w.points.len() as u64);
                    for q in &w.points {
                        h.v3(q);
                    }
                }
            }
        }
        (h.0, codes, adjusted, h.1)
    }

    /// Every output bit of `wrap_line` (action, flag, r1, r2, length, every surface point; NaN
    /// as NaN) over 200 000 pseudo-random segments, each in the four helix modes, folded into
    /// one FNV-1a digest. The expected value was recorded from the straightforward transcription of
    /// OpenSim's code; the specialised hot path must reproduce it bit for bit.
    #[test]
    fn bit_identical_sweep() {
        let (digest, codes, adjusted, coverage) = sweep_digest(200_000);
        println!(
            "wrap_line sweep: digest {digest:#018x}; actions (none, inside radius, wrapped, \
             mandatory) {codes:?}; segments whose tangent points the adjustment moved \
             {adjusted}; output numbers {coverage:?}"
        );
        assert_eq!(digest, EXPECTED_DIGEST, "{digest:#018x}");
    }

    const EXPECTED_DIGEST: u64 = 0x3b30_50d1_b055_60b2;
}
