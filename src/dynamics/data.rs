//! The per-thread workspace: everything computed for one state, allocated once per model.
//!
//! A [`Model`] is immutable and shared; each worker owns a `Data` and reuses it frame after
//! frame, so evaluating a frame allocates nothing (Pinocchio's Model/Data split).

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

use crate::dynamics::spatial::{Motion, SpatialForce, SpatialInertia};
use crate::model::Model;

/// Per-joint results of the position and velocity stages.
#[derive(Debug, Clone)]
pub struct JointData {
    /// Function values and first and second derivatives of the six mobilizer axes.
    pub axis_values: [[f64; 3]; 6],
    /// Pose of M in F.
    pub r_fm: Matrix3<f64>,
    pub p_fm: Vector3<f64>,
    /// Simbody's H_FM columns, in F: (angular velocity, velocity of M's origin) per unit speed.
    pub h: [(Vector3<f64>, Vector3<f64>); 6],
    /// W = [a0, R1·a1, R1·R2·a2]: the rotation axes as they stand in F.
    pub w: [Vector3<f64>; 3],
    /// F and M in ground.
    pub r_gf: Matrix3<f64>,
    pub p_gf: Vector3<f64>,
    pub p_gm: Vector3<f64>,
    /// Relative spatial velocity of the child w.r.t. the parent (ground Plücker).
    pub v_rel: Motion,
    /// Velocity-dependent part of the child's spatial acceleration: Ṡ·u (ground Plücker).
    pub bias: Motion,
}

/// Workspace for one model.
#[derive(Debug, Clone)]
pub struct Data {
    /// Body poses in ground (index 0 = ground).
    pub body_rotation: Vec<Matrix3<f64>>,
    pub body_origin: Vec<Vector3<f64>>,
    pub body_com: Vec<Vector3<f64>>,
    /// Spatial velocities (ground Plücker).
    pub body_velocity: Vec<Motion>,
    /// Spatial inertias about the ground origin.
    pub body_inertia: Vec<SpatialInertia>,
    pub joints: Vec<JointData>,
    /// Motion column S_k of each coordinate (ground Plücker, per unit speed).
    pub motion: Vec<Motion>,
    /// Joint index of each coordinate's ancestors, flattened: for coordinate k, the coordinates
    /// whose motion moves body(k) (including k), from the root down.
    pub ancestors: Vec<Vec<usize>>,
    /// For each body, the coordinates whose motion moves it, from the root down.
    pub body_coordinates: Vec<Vec<usize>>,
    /// The coordinates as one tree (a joint's coordinates chained in their joint order): for
    /// coordinate k, its chain from the root down to k itself. M(i, j) ≠ 0 only when one of
    /// i, j lies on the other's chain, which is what the tree-sparse factorization uses.
    pub coordinate_chain: Vec<Vec<usize>>,
    /// The coordinates ordered so that every one comes after its whole chain.
    pub chain_order: Vec<usize>,
    /// `chain_common[r * n + c]`: length of the common root part of the chains of r and c.
    pub chain_common: Vec<usize>,
    /// Scratch of the tree-sparse factorization: row k of L over k's chain positions.
    pub factor: DMatrix<f64>,
    /// Scratch: row k of L⁻¹ on k's chain, `factor_inverse[k * n + p]` for chain position p.
    pub factor_inverse: Vec<f64>,
    /// Scratch for recursive algorithms.
    pub acc: Vec<Motion>,
    pub force: Vec<SpatialForce>,
    pub composite: Vec<SpatialInertia>,
    /// Mass matrix (CoordinateSet order).
    pub mass_matrix: DMatrix<f64>,
    /// Generalized-force scratch.
    pub tau: DVector<f64>,
}

/// The length of the common root part of two chains of coordinates (each from the root down):
/// the coordinates that move both.
pub fn common_root(a: &[usize], b: &[usize]) -> usize {
    a.iter().zip(b).take_while(|(x, y)| x == y).count()
}

impl Data {
    /// Copies the state-dependent contents (poses, velocities, inertias, the mass matrix and
    /// the scratch) of `other`, a workspace of a model with the same bodies, joints and
    /// coordinates; the topology tables, which depend on the model only, are kept.
    pub fn copy_state_from(&mut self, other: &Data) {
        self.body_rotation.copy_from_slice(&other.body_rotation);
        self.body_origin.copy_from_slice(&other.body_origin);
        self.body_com.copy_from_slice(&other.body_com);
        self.body_velocity.copy_from_slice(&other.body_velocity);
        self.body_inertia.copy_from_slice(&other.body_inertia);
        self.joints.clone_from_slice(&other.joints);
        self.motion.copy_from_slice(&other.motion);
        self.factor.copy_from(&other.factor);
        self.factor_inverse.copy_from_slice(&other.factor_inverse);
        self.acc.copy_from_slice(&other.acc);
        self.force.copy_from_slice(&other.force);
        self.composite.copy_from_slice(&other.composite);
        self.mass_matrix.copy_from(&other.mass_matrix);
        self.tau.copy_from(&other.tau);
    }

    pub fn new(model: &Model) -> Data {
        let nb = model.bodies.len();
        let nq = model.n_coordinates();
        let zero_joint = JointData {
            axis_values: [[0.0; 3]; 6],
            r_fm: Matrix3::identity(),
            p_fm: Vector3::zeros(),
            h: [(Vector3::zeros(), Vector3::zeros()); 6],
            w: [Vector3::zeros(); 3],
            r_gf: Matrix3::identity(),
            p_gf: Vector3::zeros(),
            p_gm: Vector3::zeros(),
            v_rel: Motion::zeros(),
            bias: Motion::zeros(),
        };
        let mut ancestors = vec![Vec::new(); nq];
        for (k, c) in model.coordinates.iter().enumerate() {
            let mut chain = Vec::new();
            let mut j = Some(c.joint);
            while let Some(ji) = j {
                let joint = &model.joints[ji];
                for &ck in joint.coordinates.iter().rev() {
                    chain.push(ck);
                }
                j = model.bodies[joint.parent_body].joint;
            }
            chain.reverse();
            ancestors[k] = chain;
        }
        let mut body_coordinates = vec![Vec::new(); nb];
        for (b, list) in body_coordinates.iter_mut().enumerate() {
            let mut j = model.bodies[b].joint;
            while let Some(ji) = j {
                let joint = &model.joints[ji];
                list.extend(joint.coordinates.iter().rev());
                j = model.bodies[joint.parent_body].joint;
            }
            list.reverse();
        }
        let coordinate_chain: Vec<Vec<usize>> = (0..nq)
            .map(|k| {
                let list = &body_coordinates[model.joints[model.coordinates[k].joint].child_body];
                let at = list
                    .iter()
                    .position(|&c| c == k)
                    .expect("a coordinate moves its joint's child body");
                list[..=at].to_vec()
            })
            .collect();
        let mut chain_order: Vec<usize> = (0..nq).collect();
        chain_order.sort_by_key(|&k| coordinate_chain[k].len());
        let mut chain_common = vec![0; nq * nq];
        for r in 0..nq {
            for c in 0..nq {
                chain_common[r * nq + c] = common_root(&coordinate_chain[r], &coordinate_chain[c]);
            }
        }
        Data {
            coordinate_chain,
            chain_order,
            chain_common,
            factor: DMatrix::zeros(nq, nq),
            factor_inverse: vec![0.0; nq * nq],
            body_coordinates,
            body_rotation: vec![Matrix3::identity(); nb],
            body_origin: vec![Vector3::zeros(); nb],
            body_com: vec![Vector3::zeros(); nb],
            body_velocity: vec![Motion::zeros(); nb],
            body_inertia: vec![SpatialInertia::zeros(); nb],
            joints: vec![zero_joint; model.joints.len()],
            motion: vec![Motion::zeros(); nq],
            ancestors,
            acc: vec![Motion::zeros(); nb],
            force: vec![SpatialForce::zeros(); nb],
            composite: vec![SpatialInertia::zeros(); nb],
            mass_matrix: DMatrix::zeros(nq, nq),
            tau: DVector::zeros(nq),
        }
    }
}
