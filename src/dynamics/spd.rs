//! Inverse of a small symmetric positive-definite matrix (mass matrices, constraint-space
//! matrices) by Cholesky factorization, written for the sizes of gait models (n ≲ 50) where
//! one explicit inverse followed by matrix products is faster than repeated triangular solves.

use crate::dynamics::dense::dot;

/// Why an inversion failed: the matrix is not (numerically) positive definite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NotPositiveDefinite {
    /// Index of the first pivot that failed.
    pub pivot: usize,
}

/// Writes A⁻¹ into `out` for the n × n matrix `a` (column-major slices of length n², like
/// nalgebra's storage; A is symmetric so the order does not matter). A pivot d_k² ≤
/// `relative_tolerance`·max(diag A) counts as singular. `work` is scratch of the same size.
pub fn spd_inverse(
    a: &[f64],
    n: usize,
    out: &mut [f64],
    work: &mut [f64],
    relative_tolerance: f64,
) -> Result<(), NotPositiveDefinite> {
    assert!(a.len() == n * n && out.len() == n * n && work.len() == n * n);
    let diag_max = (0..n).map(|i| a[i * n + i]).fold(0.0f64, f64::max);
    let tol = relative_tolerance * diag_max;
    // Row-major lower factor: l[i * n + k] = L(i, k) for k ≤ i (rows are contiguous, so the
    // inner products below run over contiguous memory).
    let l = work;
    l.fill(0.0);
    for j in 0..n {
        let (done, rest) = l.split_at_mut(j * n);
        let lj = &mut rest[..n];
        // L(j, k) for k < j, then the pivot
        for k in 0..j {
            let lk = &done[k * n..k * n + k];
            let s = dot(lk, &lj[..k]);
            lj[k] = (a[j * n + k] - s) / done[k * n + k];
        }
        let d = a[j * n + j] - dot(&lj[..j], &lj[..j]);
        if d.is_nan() || d <= tol {
            return Err(NotPositiveDefinite { pivot: j });
        }
        lj[j] = d.sqrt();
    }
    // Columns of W = L⁻¹ by forward substitution, each stored contiguously in `out`:
    // w_j = out[j·n ..], with w_j[i] = (δ_ij − Σ_{k=j}^{i−1} L(i, k) w_j[k]) / L(i, i).
    let w = out;
    w.fill(0.0);
    for j in 0..n {
        let wj = &mut w[j * n..(j + 1) * n];
        wj[j] = 1.0 / l[j * n + j];
        for i in j + 1..n {
            let s = dot(&l[i * n + j..i * n + i], &wj[j..i]);
            wj[i] = -s / l[i * n + i];
        }
    }
    // A⁻¹ = Wᵀ W: (A⁻¹)(r, c) = Σ_{k ≥ max(r, c)} w_r[k] w_c[k]. Computed into `work` (L is
    // no longer needed), then copied out.
    let inv = l;
    for c in 0..n {
        for r in 0..=c {
            let s = dot(&w[r * n + c..r * n + n], &w[c * n + c..c * n + n]);
            inv[r + c * n] = s;
            inv[c + r * n] = s;
        }
    }
    w.copy_from_slice(inv);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    #[test]
    fn inverts_an_spd_matrix() {
        for n in [1usize, 2, 7, 23] {
            let b = DMatrix::from_fn(n, n, |i, j| {
                ((i * 7 + j * 3) % 5) as f64 - 2.0 + if i == j { 0.5 } else { 0.0 }
            });
            let a = &b * b.transpose() + DMatrix::identity(n, n);
            let (mut inv, mut w) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
            spd_inverse(a.as_slice(), n, inv.as_mut_slice(), w.as_mut_slice(), 1e-14).unwrap();
            assert!(
                (&a * &inv - DMatrix::identity(n, n)).amax() < 1e-10,
                "n = {n}"
            );
            assert!((&inv - inv.transpose()).amax() == 0.0);
        }
    }

    #[test]
    fn refuses_a_singular_matrix() {
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, 1.0]);
        let (mut inv, mut w) = ([0.0; 4], [0.0; 4]);
        assert_eq!(
            spd_inverse(a.as_slice(), 2, &mut inv, &mut w, 1e-12),
            Err(NotPositiveDefinite { pivot: 1 })
        );
    }
}
