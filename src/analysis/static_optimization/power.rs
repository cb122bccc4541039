//! Static optimization with an activation exponent p ≠ 2 (OpenSim's `activation_exponent`):
//! minimise Σ|x_i|^p subject to A·x = b and lo ≤ x ≤ hi. For p > 1 the program is convex but
//! no longer a QP, so it is solved as a conic program: Σ t_i with (t_i, 1, x_i) in the power
//! cone t^(1/p)·1^(1−1/p) ≥ |x|, i.e. t_i ≥ |x_i|^p (clarabel's power cones, an interior
//! point), and then finished exactly: on the active set the interior point implies, Newton's
//! method on the stationarity and feasibility conditions
//!
//!   g(x_i) = p·|x_i|^(p−1)·sign(x_i) = (Aᵀy)_i (free variables), A·x = b
//!
//! (for p < 2 on y alone, through the smooth inverse of g), with backtracking, correcting the
//! active set until the point satisfies it,
//! whose solution satisfies every KKT condition when the free variables stay inside their
//! bounds and the bound multipliers g(x_i) − (Aᵀy)_i (lower) and (Aᵀy)_i − g(x_i) (upper) are
//! not negative. Those conditions are verified per frame and reported, as `qp` does; when the
//! finish cannot be verified the interior point's solution is returned with the reason.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, PowerConeT, SolverStatus,
    SupportedConeT, ZeroConeT,
};
use nalgebra::{DMatrix, DVector};

use super::qp::{bounds_at, solve_with, Bound, QpSolution};

/// Newton steps of the finish per active set (it needs a few from the interior point), and
/// corrections of the active set.
const MAX_NEWTON_STEPS: usize = 60;
const MAX_ACTIVE_SET_ROUNDS: usize = 30;
/// The verified KKT conditions' tolerance, relative to their scale.
const KKT_TOLERANCE: f64 = 1e-9;

/// The exponents accepted: the program is convex (and its optimum unique) for p > 1; above
/// 10 the powers of controls of order 10–100 (reserves) overflow the conic solver's scaling.
pub const EXPONENT_RANGE: (f64, f64) = (1.0, 10.0);

/// Solves min Σ|x|^p s.t. `a`·x = `b`, `lo` ≤ x ≤ `hi` for p in (1, 10]. `a` is m × n.
pub fn solve(a: &DMatrix<f64>, b: &[f64], lo: &[f64], hi: &[f64], p: f64) -> QpSolution {
    solve_with(a, b, lo, hi, |a, b, lo, hi| solve_rows(a, b, lo, hi, p))
}

fn gradient(x: f64, p: f64) -> f64 {
    p * x.abs().powf(p - 1.0) * x.signum()
}

fn curvature(x: f64, p: f64) -> f64 {
    p * (p - 1.0) * x.abs().powf(p - 2.0)
}

/// The inverse of the gradient: the x with g(x) = v, and its derivative dx/dv.
fn inverse_gradient(v: f64, p: f64) -> (f64, f64) {
    let e = 1.0 / (p - 1.0);
    let w = (v / p).abs();
    (w.powf(e) * v.signum(), e * w.powf(e - 1.0) / p)
}

/// Newton's method on the KKT conditions of the active set `bound` (the variables at a bound
/// held there), from `x`, with backtracking on the residual norm. For p > 2 on (x_F, y):
/// g(x_F) − A_Fᵀy = 0, A·x − b = 0 (g is smooth, its slope vanishing at 0); for p < 2 g is not
/// differentiable at 0 but its inverse is, so on y alone: A_F·g⁻¹(A_Fᵀy) + A_B·x_B − b = 0.
/// Returns (x, y, steps, why it failed).
#[allow(clippy::type_complexity)]
fn newton(
    a: &DMatrix<f64>,
    b: &[f64],
    lo: &[f64],
    hi: &[f64],
    p: f64,
    bound: &[Bound],
    mut x: Vec<f64>,
) -> (Vec<f64>, DVector<f64>, usize, Option<String>) {
    let (m, n) = a.shape();
    for i in 0..n {
        match bound[i] {
            Bound::Lower => x[i] = lo[i],
            Bound::Upper => x[i] = hi[i],
            Bound::Free => {}
        }
    }
    let bv = DVector::from_column_slice(b);
    let scale = b.iter().map(|v| v.abs()).fold(1.0, f64::max);
    let free: Vec<usize> = (0..n).filter(|&i| bound[i] == Bound::Free).collect();
    let k = free.len();
    let a_free = a.select_columns(free.iter());
    let g_free = DVector::from_iterator(k, free.iter().map(|&i| gradient(x[i], p)));
    // With every variable at a bound there is no stationarity to meet (and nothing to solve).
    let mut y = if k == 0 {
        DVector::zeros(m)
    } else {
        a_free
            .transpose()
            .svd(true, true)
            .solve(&g_free, 1e-14)
            .unwrap_or_else(|_| DVector::zeros(m))
    };
    let g_scale = g_free.amax().max(1.0);
    let dual = p < 2.0;
    // The residuals, scaled, at (x, y); in the dual form x_F follows from y.
    let residual = |x: &mut Vec<f64>, y: &DVector<f64>| -> (DVector<f64>, DVector<f64>) {
        let v = a_free.tr_mul(y);
        if dual {
            for c in 0..k {
                x[free[c]] = inverse_gradient(v[c], p).0;
            }
        }
        let r_stat = DVector::from_iterator(k, (0..k).map(|c| gradient(x[free[c]], p) - v[c]));
        let r_feas = a * DVector::from_column_slice(x) - &bv;
        (r_stat, r_feas)
    };
    let merit = |r: &(DVector<f64>, DVector<f64>)| {
        let s = if dual { 0.0 } else { r.0.amax() / g_scale };
        s.max(r.1.amax() / scale)
    };
    let mut r = residual(&mut x, &y);
    let mut steps = 0;
    while steps < MAX_NEWTON_STEPS {
        if merit(&r) <= 1e-14 {
            return (x, y, steps, None);
        }
        steps += 1;
        let d = if dual {
            let v = a_free.tr_mul(&y);
            let mut jac = DMatrix::zeros(m, m);
            for c in 0..k {
                let slope = inverse_gradient(v[c], p).1;
                jac.ger(slope, &a_free.column(c), &a_free.column(c), 1.0);
            }
            jac.lu().solve(&(-&r.1))
        } else {
            let mut jac = DMatrix::zeros(k + m, k + m);
            for c in 0..k {
                jac[(c, c)] = curvature(x[free[c]], p);
                for row in 0..m {
                    jac[(c, k + row)] = -a_free[(row, c)];
                    jac[(k + row, c)] = a_free[(row, c)];
                }
            }
            let mut rhs = DVector::zeros(k + m);
            rhs.rows_mut(0, k).copy_from(&(-&r.0));
            rhs.rows_mut(k, m).copy_from(&(-&r.1));
            jac.lu().solve(&rhs)
        };
        let Some(d) = d.filter(|d| d.iter().all(|v| v.is_finite())) else {
            return (
                x,
                y,
                steps,
                Some("the exact finish's Newton system is singular on its active set".into()),
            );
        };
        // Full Newton steps first (far from the solution, as after an interior point that
        // stopped early, they converge where shortened ones stall); then backtracking: the
        // longest of 1, 1/2, 1/4, ... that lowers the residual.
        let now = merit(&r);
        let lenient = steps <= MAX_NEWTON_STEPS / 2;
        let mut t = 1.0;
        let mut accepted = false;
        for _ in 0..40 {
            let mut xt = x.clone();
            let yt = if dual {
                &y + &d * t
            } else {
                for c in 0..k {
                    xt[free[c]] += t * d[c];
                }
                &y + d.rows(k, m) * t
            };
            let rt = residual(&mut xt, &yt);
            let after = merit(&rt);
            if after < now || (t == 1.0 && lenient && after.is_finite()) {
                x = xt;
                y = yt;
                r = rt;
                accepted = true;
                break;
            }
            t *= 0.5;
        }
        if !accepted {
            // No step lowers the residual: it is at rounding level.
            // (What is left is then judged by the KKT verification after the finish.)
            return if now <= 1e-9 {
                (x, y, steps, None)
            } else {
                (
                    x,
                    y,
                    steps,
                    Some(format!(
                        "the exact finish stalled at a residual of {now:.3e}"
                    )),
                )
            };
        }
    }
    if merit(&r) <= 1e-9 {
        return (x, y, steps, None);
    }
    (
        x,
        y,
        steps,
        Some(format!(
            "the exact finish did not converge in {MAX_NEWTON_STEPS} Newton steps"
        )),
    )
}

fn solve_rows(a: &DMatrix<f64>, b: &[f64], lo: &[f64], hi: &[f64], p: f64) -> QpSolution {
    let n = a.ncols();
    let (x0, status, iterations) = interior_point(a, b, lo, hi, p);
    let mut bound = bounds_at(&x0, lo, hi);
    let scale = b.iter().map(|v| v.abs()).fold(1.0, f64::max);
    // The active set is corrected until Newton's point satisfies it: free variables that leave
    // their bounds are held at them, bound ones with a negative multiplier are released.
    let mut steps = 0;
    let mut finished = None;
    let mut note = None;
    let mut start = x0.clone();
    for _ in 0..MAX_ACTIVE_SET_ROUNDS {
        let (x, y, more, why) = newton(a, b, lo, hi, p, &bound, start.clone());
        steps += more;
        if let Some(w) = why {
            note = Some(w);
            break;
        }
        let v = a.tr_mul(&y);
        let g: Vec<f64> = x.iter().map(|&xi| gradient(xi, p)).collect();
        let g_scale = g.iter().fold(1.0f64, |w, v| w.max(v.abs()));
        let tol = KKT_TOLERANCE * g_scale;
        let next: Vec<Bound> = (0..n)
            .map(|i| match bound[i] {
                Bound::Free if x[i] < lo[i] => Bound::Lower,
                Bound::Free if x[i] > hi[i] => Bound::Upper,
                Bound::Lower if g[i] - v[i] < -tol => Bound::Free,
                Bound::Upper if v[i] - g[i] < -tol => Bound::Free,
                other => other,
            })
            .collect();
        if next == bound {
            finished = Some((x, v, g, g_scale));
            break;
        }
        // Released variables start from their bound, held ones are set to it by `newton`.
        start = x
            .iter()
            .enumerate()
            .map(|(i, &xi)| xi.clamp(lo[i], hi[i]))
            .collect();
        bound = next;
    }
    if finished.is_none() && note.is_none() {
        note = Some(format!(
            "the active set did not settle in {MAX_ACTIVE_SET_ROUNDS} rounds"
        ));
    }
    if let Some((x, v, g, g_scale)) = finished {
        // Verify every KKT condition at the finished point.
        let xv = DVector::from_column_slice(&x);
        let primal_residual = (a * &xv - DVector::from_column_slice(b)).amax();
        let bound_violation = (0..n)
            .map(|i| (lo[i] - x[i]).max(x[i] - hi[i]).max(0.0))
            .fold(0.0, f64::max);
        let stationarity = (0..n)
            .filter(|&i| bound[i] == Bound::Free)
            .map(|i| (g[i] - v[i]).abs())
            .fold(0.0, f64::max);
        let min_multiplier = (0..n)
            .filter_map(|i| match bound[i] {
                Bound::Lower => Some(g[i] - v[i]),
                Bound::Upper => Some(v[i] - g[i]),
                Bound::Free => None,
            })
            .fold(f64::INFINITY, f64::min);
        let min_multiplier = if min_multiplier.is_finite() {
            min_multiplier
        } else {
            0.0
        };
        if primal_residual <= KKT_TOLERANCE * scale
            && bound_violation == 0.0
            && stationarity <= KKT_TOLERANCE * g_scale
            && min_multiplier >= -KKT_TOLERANCE * g_scale
        {
            return QpSolution {
                x,
                bound,
                optimal: true,
                note: None,
                interior_point_status: status,
                interior_point_iterations: iterations,
                active_set_steps: steps,
                primal_residual,
                bound_violation,
                min_bound_multiplier: min_multiplier,
                unmet_equations: Vec::new(),
            };
        }
        note = Some(format!(
            "the exact finish left a residual of {primal_residual:.3e}, a bound violation of {bound_violation:.3e}, a stationarity error of {stationarity:.3e} or a bound multiplier of {min_multiplier:.3e}"
        ));
    }
    let x0v = DVector::from_column_slice(&x0);
    QpSolution {
        primal_residual: (a * &x0v - DVector::from_column_slice(b)).amax(),
        bound_violation: (0..n)
            .map(|i| (lo[i] - x0[i]).max(x0[i] - hi[i]).max(0.0))
            .fold(0.0, f64::max),
        x: x0,
        bound: vec![Bound::Free; n],
        optimal: false,
        note,
        interior_point_status: status,
        interior_point_iterations: iterations,
        active_set_steps: steps,
        min_bound_multiplier: f64::NAN,
        unmet_equations: Vec::new(),
    }
}

/// Clarabel on min Σ t_i over z = (x, t): A·x = b (zero cone), the finite bounds (non-negative
/// cone), and (t_i, 1, x_i) in the power cone of exponent 1/p. Returns (x, status, iterations).
fn interior_point(
    a: &DMatrix<f64>,
    b: &[f64],
    lo: &[f64],
    hi: &[f64],
    p: f64,
) -> (Vec<f64>, String, u32) {
    let (m, n) = a.shape();
    let n_bounds = (0..n)
        .map(|i| lo[i].is_finite() as usize + hi[i].is_finite() as usize)
        .sum::<usize>();
    let power_row = |i: usize| m + n_bounds + 3 * i;
    let mut rhs = vec![0.0; m + n_bounds + 3 * n];
    rhs[..m].copy_from_slice(b);
    let (mut colptr, mut rowval, mut nzval) = (vec![0], Vec::new(), Vec::new());
    let mut next_bound = m;
    for i in 0..n {
        for r in 0..m {
            if a[(r, i)] != 0.0 {
                rowval.push(r);
                nzval.push(a[(r, i)]);
            }
        }
        if lo[i].is_finite() {
            rowval.push(next_bound);
            nzval.push(-1.0);
            rhs[next_bound] = -lo[i];
            next_bound += 1;
        }
        if hi[i].is_finite() {
            rowval.push(next_bound);
            nzval.push(1.0);
            rhs[next_bound] = hi[i];
            next_bound += 1;
        }
        rowval.push(power_row(i) + 2);
        nzval.push(-1.0);
        colptr.push(rowval.len());
    }
    for i in 0..n {
        rowval.push(power_row(i));
        nzval.push(-1.0);
        rhs[power_row(i) + 1] = 1.0;
        colptr.push(rowval.len());
    }
    let constraints = CscMatrix::new(m + n_bounds + 3 * n, 2 * n, colptr, rowval, nzval);
    let mut cones: Vec<SupportedConeT<f64>> = vec![ZeroConeT(m), NonnegativeConeT(n_bounds)];
    cones.extend((0..n).map(|_| PowerConeT(1.0 / p)));
    let objective = CscMatrix::new(2 * n, 2 * n, vec![0; 2 * n + 1], Vec::new(), Vec::new());
    let q: Vec<f64> = (0..2 * n).map(|j| if j < n { 0.0 } else { 1.0 }).collect();
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(300)
        .build()
        .expect("valid clarabel settings");
    match DefaultSolver::new(&objective, &q, &constraints, &rhs, &cones, settings) {
        Ok(mut solver) => {
            solver.solve();
            let name = match solver.solution.status {
                SolverStatus::Solved => "solved".to_string(),
                SolverStatus::AlmostSolved => "almost solved".to_string(),
                other => format!("{other:?}"),
            };
            (
                solver.solution.x[..n].to_vec(),
                name,
                solver.solution.iterations,
            )
        }
        Err(e) => (vec![0.0; n], format!("not started: {e:?}"), 0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One equation x1 + x2 = 1, no active bound: by symmetry x = (½, ½) for every p; with
    /// weights (columns 1 and 2) the optimum has g(x1)/1 = g(x2)/2.
    #[test]
    fn stationarity_on_a_small_program() {
        for p in [1.5, 3.0, 4.0] {
            let a = DMatrix::from_row_slice(1, 2, &[1.0, 1.0]);
            let s = solve(&a, &[1.0], &[0.0, 0.0], &[1.0, 1.0], p);
            assert!(s.optimal, "p {p}: {:?}", s.note);
            assert!((s.x[0] - 0.5).abs() < 1e-12 && (s.x[1] - 0.5).abs() < 1e-12);
            let a = DMatrix::from_row_slice(1, 2, &[1.0, 2.0]);
            let s = solve(&a, &[1.0], &[-5.0, -5.0], &[5.0, 5.0], p);
            assert!(s.optimal, "p {p}: {:?}", s.note);
            assert!((gradient(s.x[0], p) * 2.0 - gradient(s.x[1], p)).abs() < 1e-9);
            assert!((s.x[0] + 2.0 * s.x[1] - 1.0).abs() < 1e-14);
        }
    }

    /// Every variable at a bound (x = hi solves A·x = b): verified, no panic on the empty
    /// free set.
    #[test]
    fn every_variable_at_a_bound() {
        let a = DMatrix::from_row_slice(1, 2, &[1.0, 1.0]);
        let s = solve(&a, &[2.0], &[0.0, 0.0], &[1.0, 1.0], 3.0);
        assert_eq!(s.x, vec![1.0, 1.0]);
        assert!(s.primal_residual <= 1e-12, "{s:?}");
    }

    /// A bound that binds: x1 ≤ 0.2 on x1 + x2 = 1 gives (0.2, 0.8), the upper multiplier
    /// g(0.8) − g(0.2) > 0.
    #[test]
    fn a_binding_bound() {
        let a = DMatrix::from_row_slice(1, 2, &[1.0, 1.0]);
        let s = solve(&a, &[1.0], &[0.0, 0.0], &[0.2, 1.0], 3.0);
        assert!(s.optimal, "{:?}", s.note);
        assert_eq!(s.bound, vec![Bound::Upper, Bound::Free]);
        assert_eq!(s.x[0], 0.2);
        assert!((s.x[1] - 0.8).abs() < 1e-14);
        assert!(s.min_bound_multiplier > 0.0);
    }
}
