//! The quadratic program of static optimization: minimise Σ x_i² subject to A·x = b and
//! lo ≤ x ≤ hi (bounds may be infinite).
//!
//! Solved in two steps. Clarabel (an interior-point conic solver, a well-kept crate) finds the
//! optimum to its tolerances; its active set (the variables at a bound) then seeds an exact
//! finish. At the optimum x = clamp(Aᵀy, lo, hi) for the multipliers y of A·x = b (the
//! stationarity of Σx² − 2yᵀ(Ax − b) per variable), so y solves A·clamp(Aᵀy) = b: on a fixed
//! active set that is the linear system A_F A_Fᵀ y = b − A_B x_B (F: free variables, B: at their
//! bounds), and Newton's method on it (the semismooth Newton, or primal–dual active set,
//! method) stops when the active set it implies no longer changes; that active set and y
//! satisfy every KKT condition exactly, up to rounding. The finish is verified (primal
//! residual, bounds, multiplier signs) and reported; when it cannot be verified the interior
//! point's solution is returned with the reason.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT,
};
use nalgebra::{DMatrix, DVector};

/// A variable closer than this to a bound (relative to max(1, |bound|)) in the interior-point
/// solution starts the finish at that bound.
pub(crate) const AT_BOUND: f64 = 1e-7;

/// Which bound each variable of `x` is at (within [`AT_BOUND`], relative to the bound's size
/// or 1): the active set a point suggests.
pub(crate) fn bounds_at(x: &[f64], lo: &[f64], hi: &[f64]) -> Vec<Bound> {
    let near = |v: f64, bnd: f64| (v - bnd).abs() <= AT_BOUND * bnd.abs().max(1.0);
    (0..x.len())
        .map(|i| {
            if lo[i].is_finite() && near(x[i], lo[i]) {
                Bound::Lower
            } else if hi[i].is_finite() && near(x[i], hi[i]) {
                Bound::Upper
            } else {
                Bound::Free
            }
        })
        .collect()
}
/// Steps of the exact finish before it gives up (it needs 1–3 from the interior point).
const MAX_ACTIVE_SET_STEPS: usize = 50;

/// Where a variable ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bound {
    Free,
    Lower,
    Upper,
}

/// The solution and how far to trust it.
#[derive(Debug, Clone, PartialEq)]
pub struct QpSolution {
    pub x: Vec<f64>,
    /// Per variable: free or at which bound.
    pub bound: Vec<Bound>,
    /// True when the exact finish converged and passed its checks.
    pub optimal: bool,
    /// Why the finish was not verified (None when `optimal`).
    pub note: Option<String>,
    /// Clarabel's status and iterations.
    pub interior_point_status: String,
    pub interior_point_iterations: u32,
    pub active_set_steps: usize,
    /// max |A·x − b| (units of b).
    pub primal_residual: f64,
    /// max over the variables of how far x lies outside its bounds.
    pub bound_violation: f64,
    /// The smallest bound multiplier (≥ 0 at the optimum; 0 when no variable is at a bound).
    pub min_bound_multiplier: f64,
    /// Equations no variable acts on whose right-hand side is not zero (they cannot be met).
    pub unmet_equations: Vec<usize>,
}

/// Solves min Σx² s.t. `a`·x = `b`, `lo` ≤ x ≤ `hi`. `a` is m × n.
///
/// A row of `a` that is all zeros (a coordinate no actuator acts on, such as a free pelvis
/// without residual actuators) constrains nothing when its b is zero to rounding (1e-9 of the
/// largest |b|, or of 1) and is left out; otherwise the program has no solution, which the
/// result says.
pub fn solve(a: &DMatrix<f64>, b: &[f64], lo: &[f64], hi: &[f64]) -> QpSolution {
    solve_with(a, b, lo, hi, solve_rows)
}

/// [`solve`]'s handling of the rows no variable acts on, around another program's solver
/// (`inner` solves the kept rows).
pub(crate) fn solve_with(
    a: &DMatrix<f64>,
    b: &[f64],
    lo: &[f64],
    hi: &[f64],
    inner: impl Fn(&DMatrix<f64>, &[f64], &[f64], &[f64]) -> QpSolution,
) -> QpSolution {
    let scale = b.iter().map(|v| v.abs()).fold(1.0, f64::max);
    let empty: Vec<usize> = (0..a.nrows())
        .filter(|&r| a.row(r).iter().all(|&v| v == 0.0))
        .collect();
    if empty.is_empty() {
        return inner(a, b, lo, hi);
    }
    let kept: Vec<usize> = (0..a.nrows()).filter(|r| !empty.contains(r)).collect();
    let a_kept = a.select_rows(kept.iter());
    let b_kept: Vec<f64> = kept.iter().map(|&r| b[r]).collect();
    let mut s = inner(&a_kept, &b_kept, lo, hi);
    let unmet: Vec<usize> = empty
        .iter()
        .copied()
        .filter(|&r| b[r].abs() > 1e-9 * scale)
        .collect();
    s.primal_residual = s
        .primal_residual
        .max(empty.iter().map(|&r| b[r].abs()).fold(0.0, f64::max));
    s.unmet_equations.clone_from(&unmet);
    if !unmet.is_empty() {
        s.optimal = false;
        s.note = Some(format!(
            "no actuator acts on equation(s) {unmet:?}, whose right-hand side is not zero (largest {:.3e}): the equations of motion cannot be met",
            unmet.iter().map(|&r| b[r].abs()).fold(0.0, f64::max)
        ));
    }
    s
}

fn solve_rows(a: &DMatrix<f64>, b: &[f64], lo: &[f64], hi: &[f64]) -> QpSolution {
    let n = a.ncols();
    let (x0, status, iterations) = interior_point(a, b, lo, hi);
    let mut bound = bounds_at(&x0, lo, hi);
    let mut note = None;
    let mut finish = None;
    let mut steps = 0;
    while steps < MAX_ACTIVE_SET_STEPS {
        steps += 1;
        let Some((x, v)) = solve_on_active_set(a, b, lo, hi, &bound) else {
            note = Some("the equations have no solution on the free actuators of the active set (they do not span the coordinates)".to_string());
            break;
        };
        // The active set the multipliers imply: x = clamp(v).
        let next: Vec<Bound> = (0..n)
            .map(|i| {
                if v[i] < lo[i] {
                    Bound::Lower
                } else if v[i] > hi[i] {
                    Bound::Upper
                } else {
                    Bound::Free
                }
            })
            .collect();
        if next == bound {
            finish = Some((x, v));
            break;
        }
        bound = next;
    }
    if finish.is_none() && note.is_none() {
        // The Newton steps can cycle among active sets (many variables at bounds, as when the
        // muscles saturate); the primal active-set method cannot, from a feasible point.
        match primal_active_set(a, b, lo, hi, &x0) {
            Some((x, v, b_set, more)) => {
                steps += more;
                bound = b_set;
                finish = Some((x, v));
            }
            None => {
                note = Some(format!(
                    "the active set did not settle ({MAX_ACTIVE_SET_STEPS} Newton steps, then the primal active-set method)"
                ));
            }
        }
    }
    let (x, optimal, min_multiplier) = match finish {
        Some((x, v)) => {
            let min_multiplier = (0..n)
                .filter_map(|i| match bound[i] {
                    Bound::Lower => Some(2.0 * (lo[i] - v[i])),
                    Bound::Upper => Some(2.0 * (v[i] - hi[i])),
                    Bound::Free => None,
                })
                .fold(f64::INFINITY, f64::min);
            (
                x,
                true,
                if min_multiplier.is_finite() {
                    min_multiplier
                } else {
                    0.0
                },
            )
        }
        None => {
            bound = (0..n).map(|_| Bound::Free).collect();
            (x0, false, f64::NAN)
        }
    };
    let ax = a * DVector::from_column_slice(&x);
    let primal_residual = ax
        .iter()
        .zip(b)
        .map(|(l, r)| (l - r).abs())
        .fold(0.0, f64::max);
    let bound_violation = (0..n)
        .map(|i| (lo[i] - x[i]).max(x[i] - hi[i]).max(0.0))
        .fold(0.0, f64::max);
    let scale = b.iter().map(|v| v.abs()).fold(1.0, f64::max);
    let mut optimal = optimal;
    if optimal && !(primal_residual <= 1e-9 * scale && bound_violation == 0.0) {
        optimal = false;
        note = Some(format!(
            "the exact finish left a residual of {primal_residual:.3e} or a bound violation of {bound_violation:.3e}"
        ));
    }
    QpSolution {
        x,
        bound,
        optimal,
        note,
        interior_point_status: status,
        interior_point_iterations: iterations,
        active_set_steps: steps,
        primal_residual,
        bound_violation,
        min_bound_multiplier: min_multiplier,
        unmet_equations: Vec::new(),
    }
}

/// The primal active-set method from the (nearly) feasible point `x0`: on the working set of
/// bounds, step towards the equality-constrained optimum until a bound blocks (adding it), or
/// reach it and release the bound with the most negative multiplier; stop when none is
/// negative. Returns (x, v = Aᵀy, the active set, steps), or None when it does not finish in
/// its step limit or the working set leaves the equations without a solution.
#[allow(clippy::type_complexity)]
fn primal_active_set(
    a: &DMatrix<f64>,
    b: &[f64],
    lo: &[f64],
    hi: &[f64],
    x0: &[f64],
) -> Option<(Vec<f64>, Vec<f64>, Vec<Bound>, usize)> {
    let n = a.ncols();
    let mut x: Vec<f64> = (0..n).map(|i| x0[i].clamp(lo[i], hi[i])).collect();
    let mut bound = bounds_at(&x, lo, hi);
    for step in 1..=(4 * n + 50) {
        let (target, v) = solve_on_active_set(a, b, lo, hi, &bound)?;
        // The first bound the segment x → target crosses, if any.
        let mut alpha = 1.0;
        let mut blocking = None;
        for i in (0..n).filter(|&i| bound[i] == Bound::Free) {
            let d = target[i] - x[i];
            let (limit, side) = if d < 0.0 {
                (lo[i], Bound::Lower)
            } else {
                (hi[i], Bound::Upper)
            };
            if d != 0.0 && limit.is_finite() && (target[i] < lo[i] || target[i] > hi[i]) {
                let t = ((limit - x[i]) / d).clamp(0.0, 1.0);
                if t < alpha {
                    alpha = t;
                    blocking = Some((i, side, limit));
                }
            }
        }
        match blocking {
            Some((j, side, limit)) => {
                for i in 0..n {
                    x[i] += alpha * (target[i] - x[i]);
                }
                x[j] = limit;
                bound[j] = side;
            }
            None => {
                x = target;
                let scale = v.iter().map(|t| t.abs()).fold(1.0, f64::max);
                let worst = (0..n)
                    .filter_map(|i| match bound[i] {
                        Bound::Lower => Some((i, 2.0 * (lo[i] - v[i]))),
                        Bound::Upper => Some((i, 2.0 * (v[i] - hi[i]))),
                        Bound::Free => None,
                    })
                    .min_by(|p, q| p.1.total_cmp(&q.1));
                match worst {
                    Some((i, mu)) if mu < -1e-12 * scale => bound[i] = Bound::Free,
                    _ => return Some((x, v, bound, step)),
                }
            }
        }
    }
    None
}

/// On a fixed active set: the bound variables at their bounds, the free ones the least-norm
/// solution x_F = A_Fᵀy of A_F·x_F = b − A_B·x_B. Returns (x, v = Aᵀy), or None when A_F A_Fᵀ
/// is singular.
fn solve_on_active_set(
    a: &DMatrix<f64>,
    b: &[f64],
    lo: &[f64],
    hi: &[f64],
    bound: &[Bound],
) -> Option<(Vec<f64>, Vec<f64>)> {
    let (m, n) = a.shape();
    let mut x = vec![0.0; n];
    let mut r = DVector::from_column_slice(b);
    for i in 0..n {
        let fixed = match bound[i] {
            Bound::Lower => lo[i],
            Bound::Upper => hi[i],
            Bound::Free => continue,
        };
        x[i] = fixed;
        r.axpy(-fixed, &a.column(i), 1.0);
    }
    let mut k = DMatrix::zeros(m, m);
    for i in (0..n).filter(|&i| bound[i] == Bound::Free) {
        let c = a.column(i);
        k.ger(1.0, &c, &c, 1.0);
    }
    let y = k.cholesky()?.solve(&r);
    let v = a.tr_mul(&y);
    for i in (0..n).filter(|&i| bound[i] == Bound::Free) {
        x[i] = v[i];
    }
    Some((x, v.as_slice().to_vec()))
}

/// Clarabel on the problem: ½xᵀ(2I)x, A·x = b (zero cone), the finite bounds as −x ≤ −lo and
/// x ≤ hi (non-negative cone). Returns (x, status, iterations).
fn interior_point(a: &DMatrix<f64>, b: &[f64], lo: &[f64], hi: &[f64]) -> (Vec<f64>, String, u32) {
    let (m, n) = a.shape();
    let p = CscMatrix::new(n, n, (0..=n).collect(), (0..n).collect(), vec![2.0; n]);
    let mut colptr = vec![0];
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    let mut rhs: Vec<f64> = b.to_vec();
    let mut bound_rows = 0;
    let mut row_of = Vec::with_capacity(n);
    for i in 0..n {
        let lo_row = lo[i].is_finite().then(|| {
            bound_rows += 1;
            m + bound_rows - 1
        });
        let hi_row = hi[i].is_finite().then(|| {
            bound_rows += 1;
            m + bound_rows - 1
        });
        row_of.push((lo_row, hi_row));
    }
    rhs.resize(m + bound_rows, 0.0);
    for i in 0..n {
        for r in 0..m {
            let v = a[(r, i)];
            if v != 0.0 {
                rowval.push(r);
                nzval.push(v);
            }
        }
        let (lo_row, hi_row) = row_of[i];
        if let Some(r) = lo_row {
            rowval.push(r);
            nzval.push(-1.0);
            rhs[r] = -lo[i];
        }
        if let Some(r) = hi_row {
            rowval.push(r);
            nzval.push(1.0);
            rhs[r] = hi[i];
        }
        colptr.push(rowval.len());
    }
    let constraints = CscMatrix::new(m + bound_rows, n, colptr, rowval, nzval);
    let cones = [ZeroConeT(m), NonnegativeConeT(bound_rows)];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(200)
        .build()
        .expect("valid clarabel settings");
    let q = vec![0.0; n];
    match DefaultSolver::new(&p, &q, &constraints, &rhs, &cones, settings) {
        Ok(mut solver) => {
            solver.solve();
            let status = solver.solution.status;
            let name = match status {
                SolverStatus::Solved => "solved".to_string(),
                SolverStatus::AlmostSolved => "almost solved".to_string(),
                other => format!("{other:?}"),
            };
            (solver.solution.x.clone(), name, solver.solution.iterations)
        }
        Err(e) => (vec![0.0; n], format!("not started: {e:?}"), 0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A zero row with a zero right-hand side constrains nothing; with a non-zero one the
    /// program has no solution.
    #[test]
    fn rows_no_variable_acts_on() {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 1.0, 1.0]);
        let s = solve(&a, &[1e-13, 1.0], &[0.0, 0.0], &[1.0, 1.0]);
        assert!(s.optimal, "{:?}", s.note);
        assert!((s.x[0] - 0.5).abs() < 1e-15);
        let s = solve(&a, &[0.3, 1.0], &[0.0, 0.0], &[1.0, 1.0]);
        assert!(!s.optimal);
        assert!(s
            .note
            .unwrap()
            .contains("no actuator acts on equation(s) [0]"));
    }

    /// Two variables, x1 + x2 = 1: the least-norm point (½, ½); with x1 ≤ 0.2 it is (0.2, 0.8).
    #[test]
    fn least_norm_with_and_without_an_active_bound() {
        let a = DMatrix::from_row_slice(1, 2, &[1.0, 1.0]);
        let s = solve(&a, &[1.0], &[0.0, 0.0], &[1.0, 1.0]);
        assert!(s.optimal, "{:?}", s.note);
        assert!((s.x[0] - 0.5).abs() < 1e-15 && (s.x[1] - 0.5).abs() < 1e-15);
        let s = solve(&a, &[1.0], &[0.0, 0.0], &[0.2, 1.0]);
        assert!(s.optimal);
        assert_eq!(s.bound, vec![Bound::Upper, Bound::Free]);
        assert_eq!(s.x[0], 0.2);
        assert!((s.x[1] - 0.8).abs() < 1e-15);
        assert!(s.min_bound_multiplier > 0.0);
    }

    /// Against brute force over every active set on random small problems: the optimum is the
    /// feasible KKT point, and the finish finds it.
    #[test]
    fn matches_enumeration_of_active_sets() {
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64) / ((1u64 << 53) as f64)
        };
        for case in 0..400 {
            let (m, n) = (2, 6);
            let a = DMatrix::from_fn(m, n, |_, _| rnd() * 2.0 - 1.0);
            // The second half asks for more than most variables can give: many end at 1.
            let reach = if case < 200 { 1.0 } else { 3.0 };
            let b: Vec<f64> = (0..m).map(|_| reach * (rnd() * 2.0 - 1.0)).collect();
            let lo = vec![0.01; n];
            let hi = vec![1.0; n];
            let s = solve(&a, &b, &lo, &hi);
            // Brute force: the best feasible point over all 3^n active sets.
            let mut best = f64::INFINITY;
            let mut best_x = None;
            for code in 0..3usize.pow(n as u32) {
                let mut c = code;
                let bound: Vec<Bound> = (0..n)
                    .map(|_| {
                        let b = [Bound::Free, Bound::Lower, Bound::Upper][c % 3];
                        c /= 3;
                        b
                    })
                    .collect();
                if let Some((x, _)) = solve_on_active_set(&a, &b, &lo, &hi, &bound) {
                    let feasible = (0..n).all(|i| x[i] >= lo[i] - 1e-12 && x[i] <= hi[i] + 1e-12)
                        && (&a * DVector::from_column_slice(&x) - DVector::from_column_slice(&b))
                            .amax()
                            < 1e-9;
                    let f: f64 = x.iter().map(|v| v * v).sum();
                    if feasible && f < best {
                        best = f;
                        best_x = Some(x);
                    }
                }
            }
            match best_x {
                Some(x) => {
                    assert!(s.optimal, "{:?} {}", s.note, s.interior_point_status);
                    for i in 0..n {
                        assert!((s.x[i] - x[i]).abs() < 1e-9, "{:?} vs {:?}", s.x, x);
                    }
                }
                None => assert!(!s.optimal || s.primal_residual > 1e-9),
            }
        }
    }
}
