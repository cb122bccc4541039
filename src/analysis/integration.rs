//! Double integration of sampled accelerations on irregular time grids:
//! `v(t_k) = ∫_{t0}^{t_k} a`, `q(t_k) = ∫_{t0}^{t_k} v`, both zero at t0.

/// The integration rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Integration {
    /// Cumulative trapezoid for v and again for q (what the OpenSim-based references use);
    /// error O(h²).
    Trapezoid,
    /// The natural cubic spline through the samples, integrated exactly once for v and twice
    /// for q: fourth order inside the interval (the natural end conditions cost some accuracy at
    /// the ends). Needs ≥ 3 samples (falls back to the trapezoid otherwise).
    CubicSpline,
}

impl Integration {
    pub fn as_str(self) -> &'static str {
        match self {
            Integration::Trapezoid => "trapezoid",
            Integration::CubicSpline => "cubic_spline",
        }
    }

    pub fn description(self) -> &'static str {
        match self {
            Integration::Trapezoid => "cumulative trapezoid twice on the frame grid: v_i(t)=int_t0^t qddot_i, dq_i(t)=int_t0^t v_i; both start at 0 at t0",
            Integration::CubicSpline => "natural cubic spline through the frame accelerations, integrated exactly: v_i(t)=int_t0^t qddot_i, dq_i(t)=int_t0^t v_i; both start at 0 at t0",
        }
    }
}

/// A rule prepared for one grid and applied to many series.
#[derive(Debug, Clone)]
pub struct DoubleIntegrator {
    rule: Integration,
    t: Vec<f64>,
    /// Natural-spline tridiagonal system, factored (Thomas algorithm): sub-diagonal factors and
    /// pivots of the interior unknowns.
    lower: Vec<f64>,
    pivot: Vec<f64>,
}

impl DoubleIntegrator {
    /// `t` strictly increasing, at least one sample.
    pub fn new(t: &[f64], rule: Integration) -> Self {
        let n = t.len();
        let rule = if rule == Integration::CubicSpline && n < 3 {
            Integration::Trapezoid
        } else {
            rule
        };
        let (mut lower, mut pivot) = (Vec::new(), Vec::new());
        if rule == Integration::CubicSpline {
            // Interior unknowns M_1..M_{n-2}: h_{i-1} M_{i-1} + 2(h_{i-1}+h_i) M_i + h_i M_{i+1} = r_i.
            for i in 1..n - 1 {
                let (hl, hr) = (t[i] - t[i - 1], t[i + 1] - t[i]);
                let diag = 2.0 * (hl + hr);
                if i == 1 {
                    lower.push(0.0);
                    pivot.push(diag);
                } else {
                    let l = hl / pivot[i - 2];
                    lower.push(l);
                    pivot.push(diag - l * hl);
                }
            }
        }
        DoubleIntegrator {
            rule,
            t: t.to_vec(),
            lower,
            pivot,
        }
    }

    pub fn rule(&self) -> Integration {
        self.rule
    }

    /// Integrates `a` (one sample per grid point) into `v` and `q`.
    pub fn integrate(&self, a: &[f64], v: &mut [f64], q: &mut [f64]) {
        let n = self.t.len();
        assert!(a.len() == n && v.len() == n && q.len() == n);
        let get = |k: usize| a[k];
        let t = &self.t;
        v[0] = 0.0;
        q[0] = 0.0;
        match self.rule {
            Integration::Trapezoid => {
                for k in 0..n - 1 {
                    let h = t[k + 1] - t[k];
                    v[k + 1] = v[k] + 0.5 * (get(k) + get(k + 1)) * h;
                    q[k + 1] = q[k] + 0.5 * (v[k] + v[k + 1]) * h;
                }
            }
            Integration::CubicSpline => {
                // second derivatives M (natural: M_0 = M_{n-1} = 0), by forward elimination and
                // back substitution on the factored system
                let mut m = vec![0.0; n];
                let mut rhs = vec![0.0; n];
                for i in 1..n - 1 {
                    let (hl, hr) = (t[i] - t[i - 1], t[i + 1] - t[i]);
                    let r = 6.0 * ((get(i + 1) - get(i)) / hr - (get(i) - get(i - 1)) / hl);
                    rhs[i] = if i == 1 {
                        r
                    } else {
                        r - self.lower[i - 1] * rhs[i - 1]
                    };
                }
                for i in (1..n - 1).rev() {
                    let hr = t[i + 1] - t[i];
                    let next = if i + 1 < n - 1 { m[i + 1] } else { 0.0 };
                    m[i] = (rhs[i] - hr * next) / self.pivot[i - 1];
                }
                for k in 0..n - 1 {
                    let h = t[k + 1] - t[k];
                    let (a0, a1) = (get(k), get(k + 1));
                    v[k + 1] = v[k] + 0.5 * h * (a0 + a1) - h * h * h * (m[k] + m[k + 1]) / 24.0;
                    q[k + 1] = q[k] + v[k] * h + h * h * (a0 / 3.0 + a1 / 6.0)
                        - h.powi(4) * (m[k] / 45.0 + 7.0 * m[k + 1] / 360.0);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> Vec<f64> {
        // irregular
        (0..25)
            .map(|i| 0.3 + 0.01 * i as f64 + 0.003 * ((i * 7 % 5) as f64 / 5.0))
            .collect()
    }

    #[test]
    fn trapezoid_integrates_constants_exactly() {
        let t = grid();
        let d = DoubleIntegrator::new(&t, Integration::Trapezoid);
        let (mut v, mut q) = (vec![0.0; t.len()], vec![0.0; t.len()]);
        d.integrate(&vec![2.0; t.len()], &mut v, &mut q);
        let tn = t[t.len() - 1] - t[0];
        assert!((v[t.len() - 1] - 2.0 * tn).abs() < 1e-14);
        // trapezoid of a linear v is exact too
        assert!((q[t.len() - 1] - tn * tn).abs() < 1e-14);
    }

    #[test]
    fn spline_rule_is_exact_for_lines_and_high_order_otherwise() {
        let t = grid();
        let n = t.len();
        let d = DoubleIntegrator::new(&t, Integration::CubicSpline);
        let (mut v, mut q) = (vec![0.0; n], vec![0.0; n]);
        let t0 = t[0];
        let a: Vec<f64> = t.iter().map(|&x| 1.0 - 3.0 * (x - t0)).collect();
        d.integrate(&a, &mut v, &mut q);
        for k in 0..n {
            let s = t[k] - t0;
            assert!((q[k] - (s * s / 2.0 - s.powi(3) / 2.0)).abs() < 1e-15);
            assert!((v[k] - (s - 1.5 * s * s)).abs() < 1e-14);
        }
        // sin: error falls ~h^4
        let err = |m: usize| {
            let tt: Vec<f64> = (0..=m).map(|i| i as f64 / m as f64).collect();
            let d = DoubleIntegrator::new(&tt, Integration::CubicSpline);
            let (mut v, mut q) = (vec![0.0; m + 1], vec![0.0; m + 1]);
            d.integrate(
                &tt.iter().map(|&x| (3.0 * x).sin()).collect::<Vec<_>>(),
                &mut v,
                &mut q,
            );
            (q[m] - (1.0 / 3.0 - (3.0f64).sin() / 9.0)).abs()
        };
        let (e1, e2) = (err(20), err(40));
        let trapezoid = {
            let tt: Vec<f64> = (0..=20).map(|i| i as f64 / 20.0).collect();
            let d = DoubleIntegrator::new(&tt, Integration::Trapezoid);
            let (mut v, mut q) = (vec![0.0; 21], vec![0.0; 21]);
            d.integrate(
                &tt.iter().map(|&x| (3.0 * x).sin()).collect::<Vec<_>>(),
                &mut v,
                &mut q,
            );
            (q[20] - (1.0 / 3.0 - (3.0f64).sin() / 9.0)).abs()
        };
        assert!(e1 / e2 > 7.0, "convergence ratio {}", e1 / e2);
        assert!(
            e1 < trapezoid / 20.0,
            "spline {e1} vs trapezoid {trapezoid}"
        );
    }
}
