//! Wrapping of one straight path segment over one wrap object, as OpenSim 4.6's
//! `WrapObject::wrapPathSegment` / `<Shape>::wrapLine` compute it: pure functions of the two
//! segment end points in the wrap object's frame.
//!
//! # What each shape's `wrapLine` does
//!
//! * **Cylinder** (`cylinder.rs`; axis = the frame's z axis): a point nearer the axis than the
//!   radius → `InsideRadius`. Unconstrained: wraps (`MandatoryWrap`) only when the segment
//!   passes within the radius of the axis at an interior point of the segment (the closest
//!   points of the two lines; where that lies along the axis is not checked against the ends).
//!   Constrained to a quadrant: `MandatoryWrap` on such a crossing with a point on the active
//!   side, `Wrapped` when the points straddle the active axis and the segment's closest point
//!   is on the inactive side, and also (OpenSim's fall-through) when neither point is on the
//!   active side. Tangent points from each end point in its plane normal to the axis, slid
//!   along the axis onto the plane through p1, p2 and the apex; no wrap when both lie beyond
//!   ±L/2; the arc is the helix √((rθ)² + Δz²). See `cylinder.rs` for the steps.
//! * **Sphere** (`sphere.rs`; centre = origin): a point inside the sphere → `InsideRadius`;
//!   the segment must cut the sphere (both roots of the line–sphere quadratic in (0, 1)), for
//!   constrained spheres too; then tangent points in the plane through p1, p2 and the centre,
//!   the great-circle arc r·θ (`Wrapped`, or `MandatoryWrap` for a constrained sphere whose
//!   segment passes the centre within the radius). Constrained: tangent points towards the
//!   active side, and a *far side* wrap gives the arc −(2π − θ)·r, a negative length
//!   (OpenSim's sign, kept).
//! * **Ellipsoid** (`ellipsoid.rs`): a point inside (|p/a|² − 1 < −1e-4) → `InsideRadius`;
//!   the segment must cut the ellipsoid; the wrapping plane from `c1` (the surface point found by
//!   the PathWrap's `method`: hybrid blends Frans' axis-plane point and the averaged fan of
//!   300 closest-point directions, midpoint uses the segment's midpoint, axial Frans' point),
//!   the tangent points by OpenSim's damped Newton iteration, and the wrap length as the
//!   polyline of ~1 mm chords (at most 499) over the plane's section of the surface. Always
//!   `MandatoryWrap` when it wraps (with a NaN length in some far-side wraps of constrained
//!   ellipsoids, as OpenSim). The computation runs in coordinates scaled by 3 / (a + b + c).
//! * **Torus** (`torus.rs`; ring of radius `outer_radius` in the xy plane, tube of radius
//!   `inner_radius`): the point of the ring closest to the segment's line (MINPACK's `lmdif`,
//!   from both ends; with a quadrant, a point on the active side), then a cylinder of the tube's
//!   radius, 10 000 m long, tangent to the ring there (constrained to its +x side), wraps the
//!   segment. Returns `Wrapped` whenever a ring point was found, even when that cylinder did
//!   not wrap (then the result has no surface points and OpenSim does not use it).
//!
//! # The previous wrap (OpenSim's `PathWrap::getPreviousWrap`)
//!
//! OpenSim starts every `wrapLine` by copying `r1`, `r2` (multiplied by the previous
//! `factor`), `c1` and `sv` from the PathWrap's previous result. This module has no such state,
//! and needs none to agree with OpenSim:
//!
//! * `WrapResult`'s copy constructor and assignment set `factor` to NaN, and the previous wrap
//!   is stored by assignment, so the copied `r1`/`r2` are **always NaN**, whatever was wrapped
//!   before. Cylinder, ellipsoid and torus overwrite them on every path that uses them (the
//!   cylinder's four-way choice of tangent points is exhaustive; the ellipsoid sets them to the
//!   segment's intersections with the surface). The sphere reads them only when the segment
//!   passes within 1e-5 (direction sine) of the centre: OpenSim then returns `Wrapped` with
//!   NaN tangent points, which its path never adopts (a NaN length change is never the
//!   minimum); here the same result.
//! * `c1`/`sv` are read only by the ellipsoid, and only `c1` survives to a use: when
//!   `findClosestPoint`'s general case (64 Newton steps) fails to converge in the midpoint
//!   method or in the hybrid method's pure-fan branch, OpenSim keeps the previous `c1`. Here
//!   that `c1` is NaN, which is OpenSim's value on a fresh PathWrap (`resetPreviousWrap` does
//!   not touch `c1`, so on a PathWrap that has wrapped before OpenSim would use that old,
//!   order-dependent point); the wrap then comes out NaN.
//!
//! # Single or several PathWraps
//!
//! OpenSim's cylinder (and the torus's cylinder) adjusts its tangent points to the sampled
//! helix only when the path has two or more PathWraps (`WrapResult::singleWrap` false), which
//! changes the length by up to ~1e-4 m. [`wrap_segment`] is the single-PathWrap case (almost
//! every muscle of today's gait models); [`wrap_segment_with`] takes the flag. (Surface points
//! are those of OpenSim's default display hints, visualization enabled; see `cylinder.rs`.)
//!
//! # Choosing the segment
//!
//! OpenSim wraps each segment of a PathWrap's range and keeps the first `MandatoryWrap`, or
//! else the `Wrapped` segment with the smallest length change (and then only if it has
//! surface points): [`best_segment`].

mod cylinder;
mod ellipsoid;
mod lmdif;
mod math;
mod sphere;
mod torus;

use nalgebra::Vector3;

use crate::model::wrap::{Quadrant, WrapMethod, WrapObject, WrapShape};

/// OpenSim's `WrapObject::WrapAction`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WrapAction {
    /// The segment does not wrap (misses the object, is on its inactive side, or the object is
    /// inactive).
    NoWrap = 0,
    /// An end point lies inside the object: no wrap.
    InsideRadius = 1,
    /// A wrap, but possibly not the best one (OpenSim compares length changes).
    Wrapped = 2,
    /// A wrap that must be used (the segment passes through the object).
    MandatoryWrap = 3,
}

/// The result of wrapping one segment; points in the wrap object's frame.
#[derive(Debug, Clone, PartialEq)]
pub struct SegmentWrap {
    pub action: WrapAction,
    /// Tangent point nearest the segment's first point (NaN when the algorithm did not get
    /// that far).
    pub r1: Vector3<f64>,
    /// Tangent point nearest the segment's second point.
    pub r2: Vector3<f64>,
    /// Length of the path on the surface from r1 to r2, m (OpenSim's `wrap_path_length`, the
    /// length `GeometryPath` adds for the wrap: `PathWrapPoint::getWrapLength` of the second
    /// wrap point). 0 when not wrapped.
    pub wrap_path_length: f64,
    /// OpenSim's `wrap_pts` (for display; the length does not use them).
    pub surface_points: Vec<Vector3<f64>>,
}

impl SegmentWrap {
    /// `Wrapped` or `MandatoryWrap`.
    pub fn is_wrap(&self) -> bool {
        matches!(self.action, WrapAction::Wrapped | WrapAction::MandatoryWrap)
    }

    /// The wrapped segment's length, |p1 − r1| + arc + |r2 − p2| (p1, p2 in the wrap frame).
    pub fn wrapped_length(&self, p1: &Vector3<f64>, p2: &Vector3<f64>) -> f64 {
        (p1 - self.r1).norm() + self.wrap_path_length + (self.r2 - p2).norm()
    }

    /// OpenSim's `calcPathLengthChange`: wrapped minus straight length.
    pub fn length_change(&self, p1: &Vector3<f64>, p2: &Vector3<f64>) -> f64 {
        self.wrapped_length(p1, p2) - (p1 - p2).norm()
    }
}

/// The result of one `wrapLine` before it is packaged: OpenSim's return code, `aFlag` (tangent
/// points and surface points computed) and the `WrapResult` fields.
#[derive(Debug, Clone)]
pub(crate) struct Raw {
    pub code: WrapAction,
    pub flag: bool,
    pub r1: Vector3<f64>,
    pub r2: Vector3<f64>,
    pub length: f64,
    pub points: Vec<Vector3<f64>>,
}

/// OpenSim's `_wrapSign` (0: all quadrants) and `_wrapAxis`.
pub(crate) fn sign_and_axis(q: Quadrant) -> (i32, usize) {
    match q {
        Quadrant::All => (0, 0),
        Quadrant::Half { axis, positive } => (if positive { 1 } else { -1 }, axis),
    }
}

/// Wraps the segment p1→p2 (in the wrap object's frame) over `object`, on a path with a single
/// PathWrap (see the module documentation); `method` matters for ellipsoids only.
pub fn wrap_segment(
    object: &WrapObject,
    method: WrapMethod,
    p1: &Vector3<f64>,
    p2: &Vector3<f64>,
) -> SegmentWrap {
    wrap_segment_with(object, method, p1, p2, true)
}

/// [`wrap_segment`] with OpenSim's `singleWrap` flag: `true` when the path has exactly one
/// PathWrap (OpenSim run without a visualizer), `false` otherwise.
pub fn wrap_segment_with(
    object: &WrapObject,
    method: WrapMethod,
    p1: &Vector3<f64>,
    p2: &Vector3<f64>,
    single_wrap: bool,
) -> SegmentWrap {
    wrap(object, method, p1, p2, single_wrap, true)
}

/// [`wrap_segment_with`] for computing a path: the same action, tangent points and arc length,
/// bit for bit, but the cylinder's (and torus's) display samples are not laid out (only the
/// first, so that `surface_points` is non-empty exactly when OpenSim's is): on a path with
/// several PathWraps that sampling was most of the cost of a frame.
pub fn wrap_segment_for_path(
    object: &WrapObject,
    method: WrapMethod,
    p1: &Vector3<f64>,
    p2: &Vector3<f64>,
    single_wrap: bool,
) -> SegmentWrap {
    wrap(object, method, p1, p2, single_wrap, false)
}

fn wrap(
    object: &WrapObject,
    method: WrapMethod,
    p1: &Vector3<f64>,
    p2: &Vector3<f64>,
    single_wrap: bool,
    display: bool,
) -> SegmentWrap {
    if !object.active {
        return SegmentWrap {
            action: WrapAction::NoWrap,
            r1: math::NAN3,
            r2: math::NAN3,
            wrap_path_length: 0.0,
            surface_points: Vec::new(),
        };
    }
    let (sign, axis) = sign_and_axis(object.quadrant);
    let raw = match object.shape {
        WrapShape::Cylinder { radius, length } => {
            let helix = cylinder::Helix::Sampled {
                adjust: !single_wrap,
                display,
            };
            cylinder::wrap_line(radius, length, sign, axis, p1, p2, helix)
        }
        WrapShape::Sphere { radius } => sphere::wrap_line(radius, sign, axis, p1, p2),
        WrapShape::Ellipsoid { dimensions } => {
            ellipsoid::wrap_line(&dimensions, sign, axis, method, p1, p2)
        }
        WrapShape::Torus {
            inner_radius,
            outer_radius,
        } => torus::wrap_line(
            inner_radius,
            outer_radius,
            sign,
            axis,
            p1,
            p2,
            single_wrap,
            display,
        ),
    };
    SegmentWrap {
        action: raw.code,
        r1: raw.r1,
        r2: raw.r2,
        wrap_path_length: raw.length,
        surface_points: raw.points,
    }
}

/// OpenSim's choice among the segments of a PathWrap's range (`applyWrapObjects`): given each
/// segment's wrap and end points in path order, the first `MandatoryWrap` (later segments are
/// not looked at), else the `Wrapped` one with the smallest [`SegmentWrap::length_change`]
/// (strictly smaller than the earlier ones'; NaN never wins); `None` when nothing wraps or the
/// chosen wrap has no surface points.
pub fn best_segment<'a, I>(candidates: I) -> Option<usize>
where
    I: IntoIterator<Item = (&'a SegmentWrap, Vector3<f64>, Vector3<f64>)>,
{
    let mut best: Option<(usize, &SegmentWrap)> = None;
    let mut min_change = f64::INFINITY;
    for (i, (w, p1, p2)) in candidates.into_iter().enumerate() {
        match w.action {
            WrapAction::MandatoryWrap => {
                best = Some((i, w));
                break;
            }
            WrapAction::Wrapped => {
                let change = w.length_change(&p1, &p2);
                if change < min_change {
                    best = Some((i, w));
                    min_change = change;
                }
            }
            _ => {}
        }
    }
    best.filter(|(_, w)| !w.surface_points.is_empty())
        .map(|(i, _)| i)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::types::Transform;

    fn object(shape: WrapShape, quadrant: Quadrant) -> WrapObject {
        WrapObject {
            name: "w".into(),
            body: 0,
            active: true,
            transform: Transform::identity(),
            quadrant,
            shape,
        }
    }

    #[test]
    fn quadrants_parse_as_opensim() {
        assert_eq!(Quadrant::parse("Unassigned"), Ok(Quadrant::All));
        assert_eq!(Quadrant::parse(" all "), Ok(Quadrant::All));
        assert_eq!(
            Quadrant::parse("+Y"),
            Ok(Quadrant::Half {
                axis: 1,
                positive: true
            })
        );
        assert_eq!(
            Quadrant::parse("-z"),
            Ok(Quadrant::Half {
                axis: 2,
                positive: false
            })
        );
        assert!(Quadrant::parse("xy").is_err());
    }

    #[test]
    fn inactive_objects_never_wrap() {
        let mut o = object(
            WrapShape::Cylinder {
                radius: 0.05,
                length: 1.0,
            },
            Quadrant::All,
        );
        let (p1, p2) = (Vector3::new(-0.2, 0.01, 0.0), Vector3::new(0.2, 0.01, 0.0));
        assert_eq!(
            wrap_segment(&o, WrapMethod::Hybrid, &p1, &p2).action,
            WrapAction::MandatoryWrap
        );
        o.active = false;
        assert_eq!(
            wrap_segment(&o, WrapMethod::Hybrid, &p1, &p2).action,
            WrapAction::NoWrap
        );
    }

    #[test]
    fn every_shape_reports_inside_radius() {
        let shapes = [
            WrapShape::Cylinder {
                radius: 0.05,
                length: 1.0,
            },
            WrapShape::Sphere { radius: 0.05 },
            WrapShape::Ellipsoid {
                dimensions: Vector3::new(0.05, 0.07, 0.04),
            },
        ];
        let (p1, p2) = (Vector3::new(0.01, 0.01, 0.0), Vector3::new(0.3, 0.01, 0.0));
        for s in shapes {
            let w = wrap_segment(&object(s, Quadrant::All), WrapMethod::Hybrid, &p1, &p2);
            assert_eq!(w.action, WrapAction::InsideRadius);
            assert!(!w.is_wrap() && w.surface_points.is_empty());
        }
    }

    #[test]
    fn best_segment_prefers_mandatory_then_smallest_change() {
        let p = Vector3::zeros();
        let w = |action, len: f64| SegmentWrap {
            action,
            r1: p,
            r2: p,
            wrap_path_length: len,
            surface_points: vec![p],
        };
        let a = w(WrapAction::Wrapped, 0.3);
        let b = w(WrapAction::Wrapped, 0.1);
        let c = w(WrapAction::MandatoryWrap, 0.5);
        let n = w(WrapAction::NoWrap, 0.0);
        assert_eq!(best_segment([(&a, p, p), (&b, p, p)]), Some(1));
        assert_eq!(best_segment([(&a, p, p), (&c, p, p), (&b, p, p)]), Some(1));
        assert_eq!(best_segment([(&n, p, p)]), None);
        let mut nan = w(WrapAction::Wrapped, f64::NAN);
        assert_eq!(best_segment([(&nan, p, p)]), None);
        nan.surface_points.clear();
        nan.wrap_path_length = 0.0;
        assert_eq!(best_segment([(&nan, p, p)]), None);
    }
}
