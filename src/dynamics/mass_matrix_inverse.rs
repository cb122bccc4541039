//! M⁻¹ from the tree-sparse factorization M = LᵀL (Featherstone 2005, "Efficient
//! factorization of the joint space inertia matrix for branched kinematic trees").
//!
//! In a branched tree M(i, j) vanishes unless one coordinate lies on the other's chain to the
//! root, and L keeps exactly that pattern (no fill-in) when it is factored from the leaves
//! towards the root. L⁻¹ has the same pattern, so with X = L⁻¹ the inverse M⁻¹ = X Xᵀ is a dot
//! product over the common root part of two chains: for a gait model whose legs share only the
//! pelvis this is about half the work of a dense Cholesky inverse. Cross-checked against the
//! dense [`spd_inverse`](crate::dynamics::spd::spd_inverse) in the tests.

use nalgebra::DMatrix;

use crate::dynamics::data::Data;
use crate::dynamics::dense::{axpy, dot};
use crate::dynamics::spd::NotPositiveDefinite;

/// Writes M⁻¹ of `data.mass_matrix` into `out` (n × n). A pivot L(k,k)² ≤
/// `relative_tolerance`·max(diag M) counts as singular (`pivot` = that coordinate).
/// Needs [`compute_mass_matrix`](crate::dynamics::mass_matrix::compute_mass_matrix).
pub fn mass_matrix_inverse(
    data: &mut Data,
    out: &mut DMatrix<f64>,
    relative_tolerance: f64,
) -> Result<(), NotPositiveDefinite> {
    inverse_over_free_coordinates(data, &[], out, relative_tolerance)
}

/// The inverse of the mass matrix of the coordinates that are not `locked` (a mask, empty:
/// none), placed in `out` with zeros in the rows and columns of the locked ones:
/// P_L = [M_ff⁻¹ 0; 0 0] (f: free, ordered as the model's coordinates).
///
/// This is the response of the model with its locks enforced as constraints, u̇ = P_L·F for a
/// generalized force F: with the lock rows E (u̇_l = 0), M⁻¹ − M⁻¹E(EᵀM⁻¹E)⁻¹EᵀM⁻¹ = P_L
/// (the Schur complement), so constraints solved with P_L in place of M⁻¹ need no lock rows.
/// It is computed as the inverse of M with the locked rows and columns replaced by the
/// identity's, whose tree-sparse factors are those of M_ff with unit pivots at the locked
/// coordinates (their cross terms stay exact zeros), and the unit entries set back to zero.
/// `relative_tolerance`: as [`mass_matrix_inverse`], on the free pivots.
pub fn inverse_over_free_coordinates(
    data: &mut Data,
    locked: &[bool],
    out: &mut DMatrix<f64>,
    relative_tolerance: f64,
) -> Result<(), NotPositiveDefinite> {
    let n = data.mass_matrix.nrows();
    assert!(out.shape() == (n, n));
    assert!(locked.is_empty() || locked.len() == n);
    let is_locked = |k: usize| locked.get(k).copied().unwrap_or(false);
    let diag_max = (0..n)
        .map(|i| data.mass_matrix[(i, i)])
        .fold(0.0f64, f64::max);
    let tol = relative_tolerance * diag_max;
    // Rows over chain positions: l[k·n + p] = H(k, chain_k[p]). The chain of an ancestor i at
    // position p of k's chain is the prefix chain_k[..=p], so every update below runs over
    // contiguous memory.
    let l = data.factor.as_mut_slice();
    for (k, chain) in data.coordinate_chain.iter().enumerate() {
        for (p, &j) in chain.iter().enumerate() {
            l[k * n + p] = if is_locked(k) || is_locked(j) {
                if k == j {
                    1.0
                } else {
                    0.0
                }
            } else {
                data.mass_matrix[(k, j)]
            };
        }
    }

    // LTL, deepest coordinates first: H(i, ·) −= L(k, i)·L(k, ·) on i's chain for every
    // ancestor i of k; afterwards row k holds L(k, ·).
    for &k in data.chain_order.iter().rev() {
        let chain = &data.coordinate_chain[k];
        let last = chain.len() - 1;
        let (before, rest) = l.split_at_mut(k * n);
        let (row, after) = rest.split_at_mut(n);
        let d = row[last];
        if d.is_nan() || d <= tol {
            return Err(NotPositiveDefinite { pivot: k });
        }
        let lkk = d.sqrt();
        row[last] = lkk;
        let r = 1.0 / lkk;
        for v in &mut row[..last] {
            *v *= r;
        }
        for (pi, &i) in chain[..last].iter().enumerate() {
            let li = if i < k {
                &mut before[i * n..i * n + pi + 1]
            } else {
                &mut after[(i - k - 1) * n..(i - k - 1) * n + pi + 1]
            };
            axpy(li, &row[..=pi], -row[pi]);
        }
    }
    let l = data.factor.as_slice();

    // X = L⁻¹ row by row, ancestors first: from Σ_j L(k, j) X(j, i) = δ_ki,
    // X(k, ·) = −(Σ_{j on k's chain above k} L(k, j) X(j, ·)) / L(k, k), X(k, k) = 1/L(k, k).
    // Row k is stored over k's chain positions, and row j's positions are a prefix of them.
    let x = &mut data.factor_inverse;
    for &k in &data.chain_order {
        let chain = &data.coordinate_chain[k];
        let last = chain.len() - 1;
        let (before, rest) = x.split_at_mut(k * n);
        let (row, after) = rest.split_at_mut(n);
        let row = &mut row[..=last];
        row.fill(0.0);
        for (q, &j) in chain[..last].iter().enumerate() {
            let xj = if j < k {
                &before[j * n..j * n + q + 1]
            } else {
                &after[(j - k - 1) * n..(j - k - 1) * n + q + 1]
            };
            axpy(&mut row[..=q], xj, l[k * n + q]);
        }
        let r = -1.0 / l[k * n + last];
        for v in &mut row[..last] {
            *v *= r;
        }
        row[last] = 1.0 / l[k * n + last];
    }

    // M⁻¹ = X Xᵀ: (r, c) is a dot product over the common root part of the two chains.
    let common = &data.chain_common;
    let o = out.as_mut_slice();
    for c in 0..n {
        let xc = &x[c * n..(c + 1) * n];
        for r in 0..=c {
            let len = common[r * n + c];
            let xr = &x[r * n..(r + 1) * n];
            let v = dot(&xr[..len], &xc[..len]);
            o[c * n + r] = v;
            o[r * n + c] = v;
        }
    }
    for k in (0..n).filter(|&k| is_locked(k)) {
        o[k * n + k] = 0.0;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::spd::spd_inverse;
    use crate::dynamics::{compute_mass_matrix, update_positions};
    use crate::model::load::parse_osim;

    /// The built-in 23-coordinate model (pelvis free, two legs, a back) at several poses.
    #[test]
    fn equals_the_dense_inverse_on_the_built_in_model() {
        let model = parse_osim(crate::fixture::DEFAULT_MODEL).unwrap();
        let n = model.n_coordinates();
        let mut d = Data::new(&model);
        let (mut tree, mut dense, mut work) = (
            DMatrix::zeros(n, n),
            DMatrix::zeros(n, n),
            DMatrix::zeros(n, n),
        );
        for s in 0..5 {
            let q: Vec<f64> = (0..n)
                .map(|k| 0.3 * ((k * 7 + s * 3) as f64).sin())
                .collect();
            update_positions(&model, &mut d, &q);
            compute_mass_matrix(&model, &mut d);
            mass_matrix_inverse(&mut d, &mut tree, 1e-14).unwrap();
            spd_inverse(
                d.mass_matrix.as_slice(),
                n,
                dense.as_mut_slice(),
                work.as_mut_slice(),
                1e-14,
            )
            .unwrap();
            assert!((&tree - &dense).amax() < 1e-12 * dense.amax(), "pose {s}");
        }
    }

    /// With locks: the inverse of the free block, zeros elsewhere, against the dense inverse
    /// of the free block; and the constrained response with lock rows (M⁻¹ − Y A⁻¹ Yᵀ, Y =
    /// M⁻¹Eᵀ) equals it.
    #[test]
    fn locked_coordinates_leave_the_inverse_of_the_free_block() {
        let model = parse_osim(crate::fixture::DEFAULT_MODEL).unwrap();
        let n = model.n_coordinates();
        let locked: Vec<bool> = (0..n).map(|k| k % 5 == 3 || k == n - 1).collect();
        let free: Vec<usize> = (0..n).filter(|&k| !locked[k]).collect();
        let nf = free.len();
        let mut d = Data::new(&model);
        let (mut projected, mut full) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
        for s in 0..5 {
            let q: Vec<f64> = (0..n)
                .map(|k| 0.3 * ((k * 5 + s * 7) as f64).cos())
                .collect();
            update_positions(&model, &mut d, &q);
            compute_mass_matrix(&model, &mut d);
            inverse_over_free_coordinates(&mut d, &locked, &mut projected, 1e-14).unwrap();
            let mff = DMatrix::from_fn(nf, nf, |i, j| d.mass_matrix[(free[i], free[j])]);
            let (mut dense, mut work) = (DMatrix::zeros(nf, nf), DMatrix::zeros(nf, nf));
            spd_inverse(
                mff.as_slice(),
                nf,
                dense.as_mut_slice(),
                work.as_mut_slice(),
                1e-14,
            )
            .unwrap();
            for r in 0..n {
                for c in 0..n {
                    let expected = match (free.binary_search(&r), free.binary_search(&c)) {
                        (Ok(i), Ok(j)) => dense[(i, j)],
                        _ => 0.0,
                    };
                    assert!(
                        (projected[(r, c)] - expected).abs() < 1e-12 * dense.amax(),
                        "pose {s} ({r}, {c})"
                    );
                    if locked[r] || locked[c] {
                        assert_eq!(projected[(r, c)], 0.0, "pose {s} ({r}, {c}) not exactly 0");
                    }
                }
            }
            // The same response as lock rows solved against the full inverse.
            mass_matrix_inverse(&mut d, &mut full, 1e-14).unwrap();
            let lk: Vec<usize> = (0..n).filter(|&k| locked[k]).collect();
            let y = DMatrix::from_fn(n, lk.len(), |r, i| full[(r, lk[i])]);
            let a = DMatrix::from_fn(lk.len(), lk.len(), |i, j| full[(lk[i], lk[j])]);
            let constrained = &full - &y * a.try_inverse().unwrap() * y.transpose();
            assert!(
                (&constrained - &projected).amax() < 1e-10 * dense.amax(),
                "pose {s}: lock rows and the free inverse differ by {:.2e}",
                (&constrained - &projected).amax()
            );
        }
    }

    #[test]
    fn refuses_a_massless_chain() {
        let model = parse_osim(crate::fixture::DEFAULT_MODEL).unwrap();
        let n = model.n_coordinates();
        let mut d = Data::new(&model);
        update_positions(&model, &mut d, &vec![0.0; n]);
        compute_mass_matrix(&model, &mut d);
        // A coordinate that moves nothing: its row and column of M vanish.
        let k = n - 1;
        for j in 0..n {
            d.mass_matrix[(k, j)] = 0.0;
            d.mass_matrix[(j, k)] = 0.0;
        }
        let mut out = DMatrix::zeros(n, n);
        assert_eq!(
            mass_matrix_inverse(&mut d, &mut out, 1e-14),
            Err(NotPositiveDefinite { pivot: k })
        );
    }
}
