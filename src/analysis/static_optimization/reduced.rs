//! The equations of static optimization for a model with locked coordinates or enforced
//! CoordinateCouplerConstraints (the Rajagopal and LaiUhlrich patellae, the locked subtalar
//! and mtp joints of many models).
//!
//! OpenSim's StaticOptimizationTarget asks that forward dynamics under the model's
//! constraints, with the actuators at x, give the target accelerations of the *unconstrained*
//! coordinates (`Coordinate::isConstrained`: not locked, not prescribed, not a coupler's
//! dependent). Forward dynamics gives u̇ with M·u̇ = f + Gᵀλ for some λ and G·u̇ = c, so the
//! target is met exactly when the constrained coordinates' accelerations are the ones the
//! constraints imply ([`Reduction::implied_accelerations`]) and R·F − τ_required lies in the
//! range of Gᵀ, τ_required = M·u̇ − G − C − F_ext − F_passive at those accelerations. With Z a
//! basis of G's null space that is Zᵀ·(R·F − τ_required) = 0: one equation per unconstrained
//! coordinate c along z_c = e_c + Σ_d s·f′(q_c)·e_d, d the dependents coupled to c (a locked
//! coordinate contributes no direction). The feasible set is OpenSim's, so the optimum is too.

use nalgebra::DMatrix;

use crate::analysis::static_optimization::give_forces;
use crate::error::InputError;
use crate::model::Model;

/// Which coordinates are constrained, and the equations' directions.
#[derive(Debug, Clone)]
pub struct Reduction {
    /// The unconstrained coordinates, in CoordinateSet order: one equation each.
    free: Vec<usize>,
    locked: Vec<usize>,
}

impl Reduction {
    /// `None` when the model has no locked coordinate and no enforced coupler (the equations
    /// are then the coordinates' own rows). Couplers whose independent coordinate is itself a
    /// dependent, or a coordinate made dependent twice, are refused (not a tree of couplers).
    pub fn new(model: &Model) -> Result<Option<Reduction>, InputError> {
        let n = model.n_coordinates();
        let locked: Vec<usize> = (0..n).filter(|&k| model.coordinates[k].locked).collect();
        let mut dependent = vec![false; n];
        for c in model.enforced_couplers() {
            if dependent[c.dependent] {
                return Err(InputError::new(
                    "unsupported-constraints",
                    format!(
                        "static optimization: coordinate {} is the dependent of more than one CoordinateCouplerConstraint",
                        model.coordinates[c.dependent].name
                    ),
                )
                .with_hint(give_forces()));
            }
            dependent[c.dependent] = true;
        }
        for c in model.enforced_couplers() {
            if dependent[c.independent] {
                return Err(InputError::new(
                    "unsupported-constraints",
                    format!(
                        "static optimization: CoordinateCouplerConstraint {} couples {} to {}, itself the dependent of another coupler (chained couplers are not supported)",
                        c.name,
                        model.coordinates[c.dependent].name,
                        model.coordinates[c.independent].name
                    ),
                )
                .with_hint(give_forces()));
            }
        }
        if locked.is_empty() && !dependent.contains(&true) {
            return Ok(None);
        }
        let free = (0..n)
            .filter(|&k| !model.coordinates[k].locked && !dependent[k])
            .collect();
        Ok(Some(Reduction { free, locked }))
    }

    /// The unconstrained coordinates (the equations' order).
    pub fn free(&self) -> &[usize] {
        &self.free
    }

    /// Overwrites the constrained coordinates' accelerations with those the constraints imply:
    /// 0 for a locked coordinate (OpenSim's lock holds it still), and for a coupler's dependent
    /// s·(f′·u̇_ind + f″·u_ind²).
    pub fn implied_accelerations(&self, model: &Model, q: &[f64], u: &[f64], udot: &mut [f64]) {
        for &k in &self.locked {
            udot[k] = 0.0;
        }
        for c in model.enforced_couplers() {
            let i = c.independent;
            udot[c.dependent] = c.implied(q[i], u[i], udot[i])[2];
        }
    }

    /// The equations Zᵀ·a·x = Zᵀ·τ: one row per unconstrained coordinate.
    pub fn rows(
        &self,
        model: &Model,
        q: &[f64],
        a: &DMatrix<f64>,
        tau: &[f64],
    ) -> (DMatrix<f64>, Vec<f64>) {
        let mut ar = DMatrix::zeros(self.free.len(), a.ncols());
        let mut br = vec![0.0; self.free.len()];
        for (r, &c) in self.free.iter().enumerate() {
            ar.row_mut(r).copy_from(&a.row(c));
            br[r] = tau[c];
        }
        for (c, slope) in self.couplings(model, q) {
            let (r, d) = c;
            for j in 0..a.ncols() {
                ar[(r, j)] += slope * a[(d, j)];
            }
            br[r] += slope * tau[d];
        }
        (ar, br)
    }

    /// A per-coordinate residual v replaced by Zᵀ·v on the unconstrained coordinates and 0 on
    /// the constrained ones.
    pub fn project(&self, model: &Model, q: &[f64], v: &mut [f64]) {
        let mut reduced: Vec<f64> = self.free.iter().map(|&c| v[c]).collect();
        for ((r, d), slope) in self.couplings(model, q) {
            reduced[r] += slope * v[d];
        }
        v.fill(0.0);
        for (&c, x) in self.free.iter().zip(reduced) {
            v[c] = x;
        }
    }

    /// ((row of the independent coordinate, dependent), s·f′) for each enforced coupler whose
    /// independent coordinate is free.
    fn couplings<'a>(
        &'a self,
        model: &'a Model,
        q: &'a [f64],
    ) -> impl Iterator<Item = ((usize, usize), f64)> + 'a {
        model.enforced_couplers().filter_map(move |c| {
            let r = self.free.binary_search(&c.independent).ok()?;
            Some(((r, c.dependent), c.row(q, q).slope))
        })
    }
}
