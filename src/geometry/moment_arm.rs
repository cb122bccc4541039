//! Moment arms by OpenSim's definition (`MomentArmSolver`): the generalized force per unit
//! path tension g, taken along the coordinate's *coupling vector*,
//! `r_c = c_vec(c) · g`.
//!
//! `c_vec(c)` is a unit speed on c projected onto the model's velocity constraints (here the
//! enforced CoordinateCouplerConstraints; locks of other coordinates, which OpenSim's solver
//! keeps, only matter where a locked coordinate is itself coupled), divided by c's projected
//! speed. For the coupler `u_d = a·u_i` (a = s·f′(q_i)) this gives c_vec(i) = e_i + a·e_d and
//! c_vec(d) = e_d + e_i / a, whatever the projection's weights; a coordinate that no coupler
//! involves has c_vec = e_c, so its moment arm is g_c. For the Rajagopal knee,
//! r(knee_angle_r) = g[knee_angle_r] + g[knee_angle_r_beta]: the total −dl/dq with the patella
//! following the knee.

use crate::model::Model;

/// The coupling vectors of a model at a configuration, as sparse columns: `None` for the
/// coordinates no coupler involves (c_vec = e_c).
#[derive(Debug, Clone, Default)]
pub struct CouplingVectors {
    columns: Vec<Option<Vec<(usize, f64)>>>,
}

impl CouplingVectors {
    /// The coupling vectors at q.
    pub fn new(model: &Model, q: &[f64]) -> Self {
        let n = model.n_coordinates();
        let mut columns = vec![None; n];
        // Rows of the velocity constraints: (dependent, independent, a) for u_d − a·u_i = 0.
        let rows: Vec<(usize, usize, f64)> = model
            .enforced_couplers()
            .map(|c| {
                let r = c.row(q, q);
                (r.dependent, r.independent, r.slope)
            })
            .collect();
        if rows.is_empty() {
            return CouplingVectors { columns };
        }
        // The coordinates the rows involve, and the rows as dense vectors over them.
        let mut involved: Vec<usize> = rows.iter().flat_map(|r| [r.0, r.1]).collect();
        involved.sort_unstable();
        involved.dedup();
        let slot = |k: usize| involved.binary_search(&k).expect("involved");
        let m = involved.len();
        // Each row with the coordinate it locks, if it is a lock.
        let mut g: Vec<(Vec<f64>, Option<usize>)> = rows
            .iter()
            .map(|&(d, i, a)| {
                let mut row = vec![0.0; m];
                row[slot(d)] += 1.0;
                row[slot(i)] -= a;
                (row, None)
            })
            .collect();
        for &k in &involved {
            if model.coordinates[k].locked {
                let mut row = vec![0.0; m];
                row[slot(k)] = 1.0;
                g.push((row, Some(k)));
            }
        }
        for &c in &involved {
            // Unlock c itself (OpenSim's solver does), then project e_c onto G·u = 0:
            // u = e_c − Gᵀ (G Gᵀ)⁻¹ G e_c, by the normal equations of the kept rows.
            let kept: Vec<&Vec<f64>> = g
                .iter()
                .filter(|(_, lock)| *lock != Some(c))
                .map(|(row, _)| row)
                .collect();
            let r = kept.len();
            let ggt = nalgebra::DMatrix::from_fn(r, r, |a, b| {
                kept[a].iter().zip(kept[b]).map(|(x, y)| x * y).sum::<f64>()
            });
            let ge = nalgebra::DVector::from_fn(r, |a, _| kept[a][slot(c)]);
            let lambda = ggt
                .clone()
                .cholesky()
                .map(|ch| ch.solve(&ge))
                .unwrap_or_else(|| ggt.pseudo_inverse(1e-14).expect("pseudo-inverse") * &ge);
            let mut u = vec![0.0; m];
            u[slot(c)] = 1.0;
            for (a, row) in kept.iter().enumerate() {
                for (x, y) in u.iter_mut().zip(row.iter()) {
                    *x -= y * lambda[a];
                }
            }
            let uc = u[slot(c)];
            columns[c] = Some(
                involved
                    .iter()
                    .zip(&u)
                    .filter(|(_, x)| **x != 0.0)
                    .map(|(&k, x)| (k, x / uc))
                    .collect(),
            );
        }
        CouplingVectors { columns }
    }

    /// c_vec(c) as (coordinate, entry) pairs; `None` when it is e_c.
    pub fn of(&self, c: usize) -> Option<&[(usize, f64)]> {
        self.columns.get(c).and_then(|x| x.as_deref())
    }

    /// Moment arms r = c_vec(c)·g for every coordinate c, into `out`.
    pub fn moment_arms(&self, g: &[f64], out: &mut [f64]) {
        for (c, r) in out.iter_mut().enumerate() {
            *r = match self.of(c) {
                None => g[c],
                Some(col) => col.iter().map(|&(k, x)| x * g[k]).sum(),
            };
        }
    }
}
