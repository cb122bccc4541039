//! Length, lengthening speed and generalized force per unit tension of a GeometryPath,
//! computed as OpenSim's GeometryPath does (no wrapping); of a FunctionBasedPath, from its
//! functions (`model::path::FunctionBasedPath`).
//!
//! * Active points: fixed points, conditional points whose coordinate lies inside their range
//!   (±1e-5, as OpenSim), moving points (location = functions of the coordinate, evaluated at the
//!   coordinate clamped to its range, as `MovingPathPoint::getLocation`).
//! * Length: Σ |p_{i+1} − p_i| over consecutive active points.
//! * Lengthening speed: Σ e_i·(v_{i+1} − v_i), the moving points' velocity relative to their body
//!   taken with the unclamped coordinate (as `MovingPathPoint::getVelocity`).
//! * Generalized force per unit tension (= OpenSim's moment arm, `MomentArmSolver`): only
//!   segments whose two points lie on different bodies apply forces (`GeometryPath::produceForces`);
//!   a moving point adds `e·∂p/∂q` on its coordinate. This equals −∂length/∂q except where a
//!   moving point borders a segment that lies on one body. Coordinates that move both bodies of
//!   a segment get exactly zero from it (OpenSim's sum cancels there to round-off).

use nalgebra::Vector3;

use crate::dynamics::data::{common_root, Data};
use crate::dynamics::spatial::{force_at_point, point_velocity};
use crate::geometry::wrap::{wrap_segment_for_path, SegmentWrap, WrapAction};
use crate::model::path::{FunctionBasedPath, GeometryPath, PathPointKind};
use crate::model::Model;

/// Tolerance OpenSim adds to a ConditionalPathPoint's range.
const CONDITIONAL_RANGE_TOLERANCE: f64 = 1e-5;

#[derive(Debug, Clone, Copy)]
struct ActivePoint {
    body: usize,
    position: Vector3<f64>,
    velocity: Vector3<f64>,
    /// For moving points: the coordinate and ∂p/∂q in ground.
    moving: Option<(usize, Vector3<f64>)>,
    /// What the point is: a point of the PathPointSet (its index) or a tangent point of a
    /// PathWrap.
    origin: PointOrigin,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum PointOrigin {
    PathPoint(usize),
    /// The first (`second == false`) or second tangent point of PathWrap `wrap`.
    Tangent {
        wrap: usize,
        second: bool,
    },
}

/// One PathWrap's state after the path was computed: whether it wraps, and where.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WrapState {
    pub active: bool,
    /// Tangent points in the frame of the wrap object's body (m); NaN when not active.
    pub r1_in_body: Vector3<f64>,
    pub r2_in_body: Vector3<f64>,
    /// Length on the surface between them (m); 0 when not active.
    pub arc_length: f64,
}

impl WrapState {
    const INACTIVE: WrapState = WrapState {
        active: false,
        r1_in_body: Vector3::new(f64::NAN, f64::NAN, f64::NAN),
        r2_in_body: Vector3::new(f64::NAN, f64::NAN, f64::NAN),
        arc_length: 0.0,
    };
}

/// Reusable scratch for path computations (one per worker).
#[derive(Debug, Clone, Default)]
pub struct PathScratch {
    points: Vec<ActivePoint>,
    /// Per PathWrap of the last path computed.
    wraps: Vec<WrapState>,
    /// The passes of the path being computed (see [`WrapPasses`]).
    passes: WrapPasses,
}

/// What `apply_wraps` keeps while it makes its passes over one path.
#[derive(Debug, Clone, Default)]
struct WrapPasses {
    /// The PathWraps in the order of the passes.
    order: Vec<usize>,
    /// Per position in `order`: the action of the last segment wrapped in this pass.
    results: Vec<WrapAction>,
    /// The stale ground positions of each PathWrap's tangent points (OpenSim's cache).
    stale: Vec<[Option<Vector3<f64>>; 2]>,
    /// The segments wrapped so far in this evaluation: (PathWrap, the end points' bits in the
    /// wrap frame, the result). A wrap is a pure function of its PathWrap and its two end
    /// points, and the passes often wrap a segment they wrapped before (a later pass starts
    /// from tangent points that did not move): such a segment takes its earlier result, bit
    /// for bit what computing it again would give.
    memo: Vec<(usize, [u64; 6], SegmentWrap)>,
}

impl WrapPasses {
    fn start(&mut self, nw: usize) {
        self.order.clear();
        self.order.extend(0..nw);
        self.results.clear();
        self.results.resize(nw, WrapAction::NoWrap);
        self.stale.clear();
        self.stale.resize(nw, [None, None]);
        self.memo.clear();
    }
}

/// The bits of a segment's two end points: the key of [`WrapPasses::memo`].
fn segment_bits(p1: &Vector3<f64>, p2: &Vector3<f64>) -> [u64; 6] {
    [
        p1.x.to_bits(),
        p1.y.to_bits(),
        p1.z.to_bits(),
        p2.x.to_bits(),
        p2.y.to_bits(),
        p2.z.to_bits(),
    ]
}

impl PathScratch {
    pub fn new() -> Self {
        PathScratch {
            points: Vec::with_capacity(16),
            wraps: Vec::new(),
            passes: WrapPasses::default(),
        }
    }

    /// The PathWraps of the last path computed, in PathWrapSet order.
    pub fn wraps(&self) -> &[WrapState] {
        &self.wraps
    }
}

/// Length (m) and lengthening speed (m/s) of a path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathGeometry {
    pub length: f64,
    pub lengthening_speed: f64,
    /// The length OpenSim 4.6 reports: `length`, except on a path with two or more PathWraps,
    /// where OpenSim sums its tangent points' stale ground positions (see `apply_wraps`). Kept
    /// to show that difference; nothing computes with it.
    pub opensim_length: f64,
}

/// Evaluates one path at the state of `data` (position stage; velocity stage when `u` is given).
/// `gen_force` (length n_coordinates) receives the generalized force per unit tension.
pub fn path_geometry(
    model: &Model,
    data: &Data,
    path: &GeometryPath,
    q: &[f64],
    u: Option<&[f64]>,
    scratch: &mut PathScratch,
    gen_force: Option<&mut [f64]>,
) -> PathGeometry {
    if let Some(fb) = &path.function_based {
        return function_based_geometry(fb, q, u, scratch, gen_force);
    }
    scratch.points.clear();
    for (index, p) in path.points.iter().enumerate() {
        let source = PointOrigin::PathPoint(index);
        let r = data.body_rotation[p.body];
        let origin = data.body_origin[p.body];
        match &p.kind {
            PathPointKind::Fixed | PathPointKind::Conditional { .. } => {
                if let PathPointKind::Conditional { coordinate, range } = p.kind {
                    let v = q[coordinate];
                    if !(v >= range[0] - CONDITIONAL_RANGE_TOLERANCE
                        && v <= range[1] + CONDITIONAL_RANGE_TOLERANCE)
                    {
                        continue;
                    }
                }
                let position = origin + r * p.location;
                let velocity = if u.is_some() {
                    point_velocity(&data.body_velocity[p.body], &position)
                } else {
                    Vector3::zeros()
                };
                scratch.points.push(ActivePoint {
                    body: p.body,
                    position,
                    velocity,
                    moving: None,
                    origin: source,
                });
            }
            PathPointKind::Moving {
                coordinates,
                functions,
            } => {
                let mut local = Vector3::zeros();
                let mut dlocal = Vector3::zeros();
                for k in 0..3 {
                    match coordinates[k] {
                        Some(c) => {
                            let range = model.coordinates[c].range;
                            local[k] = functions[k].value(q[c].clamp(range[0], range[1]));
                            dlocal[k] = functions[k].derivs(q[c])[1];
                        }
                        None => local[k] = functions[k].value(0.0),
                    }
                }
                let rf = r * p.frame_rotation;
                let position = origin + r * p.location + rf * local;
                let dpdq = rf * dlocal;
                let coord = coordinates.iter().flatten().next().copied();
                let velocity = match (u, coord) {
                    (Some(u), Some(c)) => {
                        point_velocity(&data.body_velocity[p.body], &position) + dpdq * u[c]
                    }
                    (Some(_), None) => point_velocity(&data.body_velocity[p.body], &position),
                    _ => Vector3::zeros(),
                };
                scratch.points.push(ActivePoint {
                    body: p.body,
                    position,
                    velocity,
                    moving: coord.map(|c| (c, dpdq)),
                    origin: source,
                });
            }
        }
    }

    scratch.wraps.clear();
    let mut opensim_length = None;
    if !path.wraps.is_empty() {
        opensim_length = apply_wraps(model, data, path, u.is_some(), scratch);
    }

    let pts = &scratch.points;
    let length = current_length(pts, &scratch.wraps);
    let opensim_length = opensim_length.unwrap_or(length);
    let mut speed = 0.0;
    if u.is_some() {
        // OpenSim's calcSpeedBetween over every consecutive pair, the two tangent points of a
        // wrap included (points of one rigid body: their chord's speed is zero to round-off).
        for w in pts.windows(2) {
            let d = w[1].position - w[0].position;
            speed += d.dot(&(w[1].velocity - w[0].velocity)) / d.norm();
        }
    }

    if let Some(g) = gen_force {
        g.fill(0.0);
        for w in pts.windows(2) {
            let (a, b) = (&w[0], &w[1]);
            if a.body == b.body {
                continue;
            }
            let e = (b.position - a.position).normalize();
            // Unit tension pulls a towards b and b towards a. The pair has no net force or
            // moment, so on the coordinates that move both bodies (their common chain from the
            // root) it cancels exactly: only the rest of each chain is visited.
            let (chain_a, chain_b) = (
                &data.body_coordinates[a.body],
                &data.body_coordinates[b.body],
            );
            let common = common_root(chain_a, chain_b);
            add_point_force(data, &chain_a[common..], e, &a.position, g);
            add_point_force(data, &chain_b[common..], -e, &b.position, g);
            if let Some((c, dpdq)) = a.moving {
                g[c] += dpdq.dot(&e);
            }
            if let Some((c, dpdq)) = b.moving {
                g[c] -= dpdq.dot(&e);
            }
        }
    }
    PathGeometry {
        length,
        lengthening_speed: speed,
        opensim_length,
    }
}

/// A FunctionBasedPath: its functions of the coordinates, no points (OpenSim's
/// `FunctionBasedPath`: length, lengthening speed, and the moment arms as the only,
/// generalized, forces of a unit tension).
fn function_based_geometry(
    fb: &FunctionBasedPath,
    q: &[f64],
    u: Option<&[f64]>,
    scratch: &mut PathScratch,
    gen_force: Option<&mut [f64]>,
) -> PathGeometry {
    scratch.points.clear();
    scratch.wraps.clear();
    let length = fb.length(q);
    let lengthening_speed = u.map_or(0.0, |u| fb.lengthening_speed(q, u));
    if let Some(g) = gen_force {
        g.fill(0.0);
        fb.add_unit_force(q, g);
    }
    PathGeometry {
        length,
        lengthening_speed,
        opensim_length: length,
    }
}

/// Adds Jᵀ·f for a point force `f` at `p` on a body to the generalized forces `g`, over the
/// `coordinates` of the body's chain that are wanted.
fn add_point_force(
    data: &Data,
    coordinates: &[usize],
    f: Vector3<f64>,
    p: &Vector3<f64>,
    g: &mut [f64],
) {
    let sf = force_at_point(f, p);
    for &k in coordinates {
        g[k] += data.motion[k].dot(&sf);
    }
}

/// The length of the current path: straight segments, and each active wrap's arc between its
/// two tangent points (OpenSim's `calcLengthAfterPathComputation`).
fn current_length(pts: &[ActivePoint], wraps: &[WrapState]) -> f64 {
    length_with(pts, wraps, |p| p.position)
}

/// [`current_length`] with each point placed by `at` (its current or its stale position).
fn length_with(
    pts: &[ActivePoint],
    wraps: &[WrapState],
    at: impl Fn(&ActivePoint) -> Vector3<f64>,
) -> f64 {
    let mut length = 0.0;
    for w in pts.windows(2) {
        length += match (w[0].origin, w[1].origin) {
            (
                PointOrigin::Tangent {
                    wrap: a,
                    second: false,
                },
                PointOrigin::Tangent {
                    wrap: b,
                    second: true,
                },
            ) if a == b => wraps[a].arc_length,
            _ => (at(&w[1]) - at(&w[0])).norm(),
        };
    }
    length
}

/// OpenSim 4.6's `GeometryPath::applyWrapObjects` on the active points of `scratch`, with no
/// state carried from one evaluation to the next (see `geometry/wrap`: OpenSim's "previous
/// wrap" never changes a result), so a frame's path does not depend on the frames evaluated
/// before it.
///
/// Each PathWrap in turn (in `order`) removes its tangent points from the path, wraps every
/// segment of its point range over its object, and inserts the tangent points of the first
/// mandatory wrap, or else of the wrap that lengthens the path least. One PathWrap: one pass.
/// Several: up to 8 passes, each starting from the previous pass's tangent points, until the
/// length changes by less than 0.5 mm; after the first pass, when the first wrap did not wrap
/// and the second had a point inside its object, the two swap order.
///
/// OpenSim keeps a tangent point's ground position in a cache that `PathWrapPoint::setLocation`
/// does not refresh: the first position a point had in this evaluation (../shared/reference/
/// README.md, "Path wrapping"). Its passes decide (which segment wraps least, when to stop) with
/// those stale positions, while each wrap itself starts from the current body-frame locations.
/// Both are reproduced here, so the passes end on OpenSim's own tangent points. Its length and
/// force directions then still use the stale ground positions (mm off with two active wraps):
/// here, unlike OpenSim, the length, its speed and the forces all use the final tangent points,
/// so the path is self-consistent.
///
/// Returns OpenSim's (stale) length when the path has two or more PathWraps.
fn apply_wraps(
    model: &Model,
    data: &Data,
    path: &GeometryPath,
    with_velocity: bool,
    scratch: &mut PathScratch,
) -> Option<f64> {
    let nw = path.wraps.len();
    scratch.wraps.resize(nw, WrapState::INACTIVE);
    let single_wrap = nw == 1;
    let passes = &mut scratch.passes;
    passes.start(nw);
    let max_passes = if nw < 2 { 1 } else { 8 };
    let mut last_length = f64::INFINITY;
    for pass in 0..max_passes {
        for i in 0..nw {
            let w = passes.order[i];
            let (results, stale) = (&mut passes.results, &mut passes.stale);
            results[i] = WrapAction::NoWrap;
            remove_tangent_points(&mut scratch.points, w);
            scratch.wraps[w] = WrapState::INACTIVE;
            let pw = &path.wraps[w];
            let object = &model.wrap_objects[pw.object];
            if !object.active {
                continue;
            }
            // The range's first and last active path points (1-based range; < 1 = the ends).
            let n_points = path.points.len();
            let first = if pw.range[0] < 1 {
                0
            } else {
                pw.range[0] as usize - 1
            };
            let last = if pw.range[1] < 1 {
                n_points - 1
            } else {
                pw.range[1] as usize - 1
            };
            let position_of = |j: usize, pts: &[ActivePoint]| {
                pts.iter()
                    .position(|p| p.origin == PointOrigin::PathPoint(j))
            };
            let Some(start) = (first..=last).find_map(|j| position_of(j, &scratch.points)) else {
                // No active point in the range: OpenSim stops wrapping the path.
                return (nw > 1).then(|| stale_length(&scratch.points, &scratch.wraps, stale));
            };
            let Some(end) = (first..=last)
                .rev()
                .find_map(|j| position_of(j, &scratch.points))
            else {
                return (nw > 1).then(|| stale_length(&scratch.points, &scratch.wraps, stale));
            };
            // The wrap frame in ground.
            let rb = data.body_rotation[object.body];
            let ob = data.body_origin[object.body];
            let rw = rb * object.transform.rotation;
            let ow = ob + rb * object.transform.translation;
            let to_wrap = |p: &Vector3<f64>| rw.transpose() * (p - ow);
            let mut best: Option<(usize, SegmentWrap)> = None;
            let mut min_change = f64::INFINITY;
            for pt1 in start..end {
                let (a, b) = (&scratch.points[pt1], &scratch.points[pt1 + 1]);
                let same_wrap = matches!(
                    (a.origin, b.origin),
                    (PointOrigin::Tangent { wrap: x, .. }, PointOrigin::Tangent { wrap: y, .. })
                        if model_wrap_object(path, x) == model_wrap_object(path, y)
                );
                if same_wrap {
                    continue;
                }
                let (p1, p2) = (to_wrap(&a.position), to_wrap(&b.position));
                let result = if single_wrap {
                    wrap_segment_for_path(object, pw.method, &p1, &p2, true)
                } else {
                    let key = segment_bits(&p1, &p2);
                    let memo = &mut passes.memo;
                    match memo.iter().find(|(mw, mk, _)| *mw == w && *mk == key) {
                        Some((_, _, r)) => r.clone(),
                        None => {
                            let r = wrap_segment_for_path(object, pw.method, &p1, &p2, false);
                            memo.push((w, key, r.clone()));
                            r
                        }
                    }
                };
                results[i] = result.action;
                match result.action {
                    WrapAction::MandatoryWrap => {
                        best = Some((pt1, result));
                        break;
                    }
                    WrapAction::Wrapped => {
                        // OpenSim's calcPathLengthChange, in ground, with the end points'
                        // (possibly stale) ground positions and the new tangent points.
                        let (g1, g2) = (stale_position(a, stale), stale_position(b, stale));
                        let (t1, t2) = (ow + rw * result.r1, ow + rw * result.r2);
                        let change = (g1 - t1).norm() + result.wrap_path_length + (g2 - t2).norm()
                            - (g1 - g2).norm();
                        if change < min_change {
                            min_change = change;
                            best = Some((pt1, result));
                        }
                    }
                    _ => {}
                }
            }
            let Some((pt1, result)) = best.filter(|(_, r)| !r.surface_points.is_empty()) else {
                continue;
            };
            let r1_in_body = object.transform.apply(&result.r1);
            let r2_in_body = object.transform.apply(&result.r2);
            let tangent = |r: &Vector3<f64>, second: bool| {
                let position = ob + rb * r;
                ActivePoint {
                    body: object.body,
                    position,
                    velocity: if with_velocity {
                        point_velocity(&data.body_velocity[object.body], &position)
                    } else {
                        Vector3::zeros()
                    },
                    moving: None,
                    origin: PointOrigin::Tangent { wrap: w, second },
                }
            };
            let (t1, t2) = (tangent(&r1_in_body, false), tangent(&r2_in_body, true));
            stale[w][0].get_or_insert(t1.position);
            stale[w][1].get_or_insert(t2.position);
            scratch.points.insert(pt1 + 1, t1);
            scratch.points.insert(pt1 + 2, t2);
            scratch.wraps[w] = WrapState {
                active: true,
                r1_in_body,
                r2_in_body,
                arc_length: result.wrap_path_length,
            };
        }
        let length = stale_length(&scratch.points, &scratch.wraps, &passes.stale);
        if (length - last_length).abs() < 0.0005 {
            return (nw > 1).then_some(length);
        }
        last_length = length;
        if pass == 0
            && nw > 1
            && passes.results[0] == WrapAction::NoWrap
            && passes.results[1] == WrapAction::InsideRadius
        {
            passes.order.swap(0, 1);
            remove_tangent_points(&mut scratch.points, 0);
            scratch.wraps[0] = WrapState::INACTIVE;
        }
    }
    (nw > 1).then(|| stale_length(&scratch.points, &scratch.wraps, &passes.stale))
}

/// [`current_length`] with the tangent points at their stale ground positions (what OpenSim's
/// passes compare).
fn stale_length(
    pts: &[ActivePoint],
    wraps: &[WrapState],
    stale: &[[Option<Vector3<f64>>; 2]],
) -> f64 {
    length_with(pts, wraps, |p| stale_position(p, stale))
}

/// Where OpenSim's cache puts a point: a tangent point at its first position of this evaluation.
fn stale_position(p: &ActivePoint, stale: &[[Option<Vector3<f64>>; 2]]) -> Vector3<f64> {
    match p.origin {
        PointOrigin::Tangent { wrap, second } => stale[wrap][second as usize].unwrap_or(p.position),
        PointOrigin::PathPoint(_) => p.position,
    }
}

/// The model wrap object of a path's PathWrap `w`.
fn model_wrap_object(path: &GeometryPath, w: usize) -> usize {
    path.wraps[w].object
}

/// Removes PathWrap `w`'s two tangent points from the path, if it has them.
fn remove_tangent_points(points: &mut Vec<ActivePoint>, w: usize) {
    points.retain(|p| !matches!(p.origin, PointOrigin::Tangent { wrap, .. } if wrap == w));
}
