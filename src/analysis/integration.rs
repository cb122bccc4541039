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
    /// Natural-spline tridiagonal system, factored (Thomas algorithm): sub-diagonal factors of
    /// the interior unknowns (their pivots are kept inverted, in `inv_pivot`).
    lower: Vec<f64>,
    /// Per-grid constants, so that integrating a series needs no division (the same grid
    /// serves every contributor and coordinate): per interval k, h and the cubic rule's
    /// weights; per interval, 1/h; per interior unknown, 1/pivot.
    h: Vec<f64>,
    weights: Vec<[f64; 6]>,
    inv_h: Vec<f64>,
    inv_pivot: Vec<f64>,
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
        let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        // v += h/2 (a0 + a1) − h³/24 (M0 + M1);
        // q += v h + h²/3 a0 + h²/6 a1 − h⁴/45 M0 − 7h⁴/360 M1
        let weights = h
            .iter()
            .map(|&h| {
                let (h2, h3, h4) = (h * h, h * h * h, h.powi(4));
                [
                    0.5 * h,
                    h3 / 24.0,
                    h2 / 3.0,
                    h2 / 6.0,
                    h4 / 45.0,
                    7.0 * h4 / 360.0,
                ]
            })
            .collect();
        let inv_h = h.iter().map(|&h| 1.0 / h).collect();
        let inv_pivot = pivot.iter().map(|&p| 1.0 / p).collect();
        DoubleIntegrator {
            rule,
            t: t.to_vec(),
            lower,
            h,
            weights,
            inv_h,
            inv_pivot,
        }
    }

    pub fn rule(&self) -> Integration {
        self.rule
    }

    /// Integrates `a` (one sample per grid point) into `v` and `q`.
    pub fn integrate(&self, a: &[f64], v: &mut [f64], q: &mut [f64]) {
        self.integrate_many(1, a, v, q);
    }

    /// Integrates `width` series at once, stored grid point by grid point (`a[k*width + j]`
    /// is series `j` at grid point `k`, and so are `v` and `q`): every series gets the
    /// operations of [`DoubleIntegrator::integrate`] in the same order, with the loop over
    /// the series innermost (contiguous, so that it vectorises).
    pub fn integrate_many(&self, width: usize, a: &[f64], v: &mut [f64], q: &mut [f64]) {
        let n = self.t.len();
        let w = width;
        assert!(a.len() == n * w && v.len() == n * w && q.len() == n * w);
        let t = &self.t;
        let row = |k: usize| k * w..(k + 1) * w;
        v[row(0)].fill(0.0);
        q[row(0)].fill(0.0);
        match self.rule {
            Integration::Trapezoid => {
                for k in 0..n - 1 {
                    let h = t[k + 1] - t[k];
                    let (a0, a1) = (&a[row(k)], &a[row(k + 1)]);
                    let (vk, v1) = v[k * w..(k + 2) * w].split_at_mut(w);
                    for j in 0..w {
                        v1[j] = vk[j] + 0.5 * (a0[j] + a1[j]) * h;
                    }
                    let (qk, q1) = q[k * w..(k + 2) * w].split_at_mut(w);
                    for j in 0..w {
                        q1[j] = qk[j] + 0.5 * (vk[j] + v1[j]) * h;
                    }
                }
            }
            Integration::CubicSpline => {
                // second derivatives M (natural: M_0 = M_{n-1} = 0), by forward elimination and
                // back substitution on the factored system
                let (h, wt, ih) = (&self.h, &self.weights, &self.inv_h);
                let mut m = vec![0.0; n * w];
                let mut rhs = vec![0.0; n * w];
                for i in 1..n - 1 {
                    let (am, a0, ap) = (&a[row(i - 1)], &a[row(i)], &a[row(i + 1)]);
                    let (before, rest) = rhs.split_at_mut(i * w);
                    let (prev, ri) = (&before[(i - 1) * w..], &mut rest[..w]);
                    for j in 0..w {
                        let r = 6.0 * ((ap[j] - a0[j]) * ih[i] - (a0[j] - am[j]) * ih[i - 1]);
                        ri[j] = if i == 1 {
                            r
                        } else {
                            r - self.lower[i - 1] * prev[j]
                        };
                    }
                }
                for i in (1..n - 1).rev() {
                    let (mi, after) = m[i * w..].split_at_mut(w);
                    let ri = &rhs[row(i)];
                    for j in 0..w {
                        let next = if i + 1 < n - 1 { after[j] } else { 0.0 };
                        mi[j] = (ri[j] - h[i] * next) * self.inv_pivot[i - 1];
                    }
                }
                for k in 0..n - 1 {
                    let (a0, a1) = (&a[row(k)], &a[row(k + 1)]);
                    let (m0, m1) = (&m[row(k)], &m[row(k + 1)]);
                    let [half, c3, c2a, c2b, c4a, c4b] = wt[k];
                    let (vk, v1) = v[k * w..(k + 2) * w].split_at_mut(w);
                    let (qk, q1) = q[k * w..(k + 2) * w].split_at_mut(w);
                    for j in 0..w {
                        v1[j] = vk[j] + half * (a0[j] + a1[j]) - c3 * (m0[j] + m1[j]);
                        q1[j] = qk[j] + vk[j] * h[k] + c2a * a0[j] + c2b * a1[j]
                            - c4a * m0[j]
                            - c4b * m1[j];
                    }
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
    fn many_series_at_once_equal_each_alone_bit_for_bit() {
        let t = grid();
        let (n, w) = (t.len(), 7);
        let a: Vec<f64> = (0..n * w)
            .map(|i| ((i * 37 % 11) as f64 - 5.0) * 0.7 + (i as f64).sin())
            .collect();
        for rule in [Integration::Trapezoid, Integration::CubicSpline] {
            let d = DoubleIntegrator::new(&t, rule);
            let (mut v, mut q) = (vec![1.0; n * w], vec![1.0; n * w]);
            d.integrate_many(w, &a, &mut v, &mut q);
            for j in 0..w {
                let aj: Vec<f64> = (0..n).map(|k| a[k * w + j]).collect();
                let (mut vj, mut qj) = (vec![0.0; n], vec![0.0; n]);
                d.integrate(&aj, &mut vj, &mut qj);
                for k in 0..n {
                    assert_eq!(
                        v[k * w + j].to_bits(),
                        vj[k].to_bits(),
                        "{rule:?} v {k} {j}"
                    );
                    assert_eq!(
                        q[k * w + j].to_bits(),
                        qj[k].to_bits(),
                        "{rule:?} q {k} {j}"
                    );
                }
            }
        }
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
