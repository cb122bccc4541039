//! Forward dynamics: u̇ from M(q)·u̇ = G + V + τ − Gcᵀλ, with the model's constraints: locked
//! coordinates held (u̇ = 0, as OpenSim's lock constraint does) and the enforced coordinate
//! couplers' acceleration equations (u̇_dep − s·f′·u̇_ind = s·f″·u_ind²) satisfied.

use nalgebra::{DMatrix, DVector};

use crate::dynamics::data::Data;
use crate::dynamics::inverse_dynamics::{rnea, Terms};
use crate::dynamics::mass_matrix::compute_mass_matrix;
use crate::model::Model;

/// Why forward dynamics could not be solved.
#[derive(Debug, Clone, PartialEq)]
pub struct SingularMassMatrix;

/// Computes u̇ for generalized forces `tau` (CoordinateSet order) at the state (q, u) of `data`
/// (position and velocity stages done at that state). Gravity and velocity forces are included.
pub fn forward_dynamics(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    u: &[f64],
    tau: &[f64],
    udot: &mut [f64],
) -> Result<(), SingularMassMatrix> {
    let n = model.n_coordinates();
    compute_mass_matrix(model, data);
    // rhs = τ + G + V = τ − rnea(u̇ = 0)
    let mut bias = DVector::zeros(n);
    rnea(
        model,
        data,
        None,
        Terms {
            gravity: true,
            velocity: true,
        },
        &mut bias,
    );
    let free: Vec<usize> = (0..n).filter(|&k| !model.coordinates[k].locked).collect();
    let m = DMatrix::from_fn(free.len(), free.len(), |i, j| {
        data.mass_matrix[(free[i], free[j])]
    });
    let rhs = DVector::from_iterator(free.len(), free.iter().map(|&k| tau[k] - bias[k]));
    let chol = m.cholesky().ok_or(SingularMassMatrix)?;
    let mut x = chol.solve(&rhs);
    // Couplers: rows Gc over the free coordinates, Gc·u̇ = c; with Y = M⁻¹Gcᵀ,
    // λ = (Gc Y)⁻¹ (Gc·M⁻¹rhs − c) and u̇ = M⁻¹rhs − Y λ.
    let rows: Vec<_> = model.enforced_couplers().map(|c| c.row(q, u)).collect();
    if !rows.is_empty() {
        let slot = |k: usize| free.iter().position(|&f| f == k);
        let mut g = DMatrix::zeros(rows.len(), free.len());
        let mut c = DVector::zeros(rows.len());
        for (i, r) in rows.iter().enumerate() {
            if let Some(d) = slot(r.dependent) {
                g[(i, d)] += 1.0;
            }
            if let Some(k) = slot(r.independent) {
                g[(i, k)] -= r.slope;
            }
            c[i] = r.curvature_term;
        }
        let y = chol.solve(&g.transpose());
        let a = &g * &y;
        let lambda = a
            .cholesky()
            .ok_or(SingularMassMatrix)?
            .solve(&(&g * &x - c));
        x -= y * lambda;
    }
    udot.fill(0.0);
    for (i, &k) in free.iter().enumerate() {
        udot[k] = x[i];
    }
    Ok(())
}
