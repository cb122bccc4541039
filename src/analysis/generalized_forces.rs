//! Generalized forces of the individual contributors: each actuator per unit actuation, the
//! measured external loads, passive force elements.

use nalgebra::{DMatrix, Vector3};

use crate::dynamics::data::common_root;
use crate::dynamics::spatial::{force_at_point, spatial, SpatialForce};
use crate::dynamics::Data;
use crate::geometry::{path_geometry, PathScratch};
use crate::model::path::PathPointKind;
use crate::model::{Force, Model};
use crate::trial::AppliedLoad;

/// Adds Jᵀ·F for a spatial force `f` (ground Plücker, about the origin) on `body` to `g`.
pub fn add_body_force(data: &Data, body: usize, f: &SpatialForce, g: &mut [f64]) {
    for &k in &data.body_coordinates[body] {
        g[k] += data.motion[k].dot(f);
    }
}

/// Fills `out` (n_coordinates × actuators.len()) with each actuator's generalized force per
/// unit actuation (per newton of tension, per N·m of torque) at the state of `data`.
pub fn actuator_columns(
    model: &Model,
    data: &Data,
    q: &[f64],
    actuators: &[usize],
    scratch: &mut PathScratch,
    out: &mut DMatrix<f64>,
) {
    let n = out.nrows();
    for (j, &a) in actuators.iter().enumerate() {
        let column = &mut out.as_mut_slice()[j * n..(j + 1) * n];
        column.fill(0.0);
        match &model.forces[a].force {
            Force::Muscle { path, .. } | Force::PathActuator { path, .. } => {
                path_geometry(model, data, path, q, None, scratch, Some(column));
            }
            Force::CoordinateActuator { coordinate, .. } => column[*coordinate] = 1.0,
            Force::PointActuator {
                body,
                point,
                point_is_global,
                direction,
                force_is_global,
                ..
            } => {
                let r = data.body_rotation[*body];
                let d = direction.normalize();
                let d = if *force_is_global { d } else { r * d };
                // A global point is a fixed location in ground (OpenSim re-expresses it in the body
                // at every instant); a body point moves with the body.
                let p = if *point_is_global {
                    *point
                } else {
                    data.body_origin[*body] + r * point
                };
                add_body_force(data, *body, &force_at_point(d, &p), column);
            }
            Force::TorqueActuator {
                body_a,
                body_b,
                axis,
                torque_is_global,
                ..
            } => {
                let a_hat = axis.normalize();
                let a_g = if *torque_is_global {
                    a_hat
                } else {
                    data.body_rotation[*body_a] * a_hat
                };
                let t = spatial(a_g, Vector3::zeros());
                add_body_force(data, *body_a, &t, column);
                add_body_force(data, *body_b, &(-t), column);
            }
            _ => unreachable!("actuators only"),
        }
    }
}

/// The coordinates on which actuator `a` (index into `Model::forces`) can apply generalized
/// force, ascending: [`actuator_columns`] writes exact zeros everywhere else. A path or a torque
/// pair acts on the chains of its bodies except their common root part, where its equal and
/// opposite forces cancel exactly (see `path_geometry`); a moving path point adds its own
/// coordinate; a FunctionBasedPath acts on its coordinates only.
pub fn actuator_coordinates(model: &Model, data: &Data, a: usize) -> Vec<usize> {
    let chains_minus_common = |bodies: &[usize]| -> Vec<usize> {
        let chains: Vec<&Vec<usize>> = bodies.iter().map(|&b| &data.body_coordinates[b]).collect();
        let common = chains
            .iter()
            .map(|c| common_root(c, chains[0]))
            .min()
            .unwrap_or(0);
        chains
            .iter()
            .flat_map(|c| c[common..].iter().copied())
            .collect()
    };
    let mut out = match &model.forces[a].force {
        Force::Muscle { path, .. } | Force::PathActuator { path, .. } => {
            let bodies: Vec<usize> = path.points.iter().map(|p| p.body).collect();
            let mut k = chains_minus_common(&bodies);
            for p in &path.points {
                if let PathPointKind::Moving { coordinates, .. } = &p.kind {
                    k.extend(coordinates.iter().flatten());
                }
            }
            if let Some(fb) = &path.function_based {
                k.extend(&fb.coordinates);
            }
            k
        }
        Force::CoordinateActuator { coordinate, .. } => vec![*coordinate],
        Force::PointActuator { body, .. } => data.body_coordinates[*body].clone(),
        Force::TorqueActuator { body_a, body_b, .. } => chains_minus_common(&[*body_a, *body_b]),
        _ => unreachable!("actuators only"),
    };
    out.sort_unstable();
    out.dedup();
    out
}

/// Generalized force of measured external loads (force at its point plus free torque).
pub fn external_load_force(data: &Data, loads: &[AppliedLoad], g: &mut [f64]) {
    g.fill(0.0);
    for l in loads {
        let f = force_at_point(l.force, &l.point) + spatial(l.torque, Vector3::zeros());
        add_body_force(data, l.body, &f, g);
    }
}
