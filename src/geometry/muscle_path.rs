//! Length, lengthening speed and generalized force per unit tension of a GeometryPath,
//! computed as OpenSim's GeometryPath does (no wrapping).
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
use crate::model::path::{GeometryPath, PathPointKind};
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
}

/// Reusable scratch for path computations (one per worker).
#[derive(Debug, Clone, Default)]
pub struct PathScratch {
    points: Vec<ActivePoint>,
}

impl PathScratch {
    pub fn new() -> Self {
        PathScratch {
            points: Vec::with_capacity(16),
        }
    }
}

/// Length (m) and lengthening speed (m/s) of a path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathGeometry {
    pub length: f64,
    pub lengthening_speed: f64,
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
    scratch.points.clear();
    for p in &path.points {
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
                });
            }
        }
    }

    let pts = &scratch.points;
    let mut length = 0.0;
    let mut speed = 0.0;
    for w in pts.windows(2) {
        let d = w[1].position - w[0].position;
        let l = d.norm();
        length += l;
        if u.is_some() {
            speed += d.dot(&(w[1].velocity - w[0].velocity)) / l;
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
