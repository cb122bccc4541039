//! Induced positions (Anderson et al. 2004, Eq. 6–8): over [t0, t1],
//! `q(t) = q0 + q̇0·(t − t0) + Σ_i ∫∫ q̈_i`, with each contributor's double integral, the
//! initial-velocity term, the observed change and the reconstruction residual.

use crate::analysis::integration::{DoubleIntegrator, Integration};

/// Per-frame accelerations of the contributors on the interval's grid.
pub struct AccelerationSeries<'a> {
    /// Frame times (s), strictly increasing; the first is t0.
    pub time: &'a [f64],
    pub contributors: &'a [String],
    /// `acc(frame, contributor, coordinate)` (rad/s², m/s²).
    pub acc: &'a dyn Fn(usize, usize, usize) -> f64,
    /// Generalized coordinates and measured accelerations per frame (rad, m; rad/s², m/s²).
    pub q: &'a [&'a [f64]],
    pub udot_measured: &'a [&'a [f64]],
    /// Speeds at t0.
    pub u0: &'a [f64],
}

/// Results in SI (rad, m; rad/s, m/s), `[frame][coordinate]` per series.
#[derive(Debug, Clone)]
pub struct InducedPositions {
    pub rule: Integration,
    pub time: Vec<f64>,
    pub q0: Vec<f64>,
    pub qdot0: Vec<f64>,
    pub initial_velocity_term: Vec<Vec<f64>>,
    pub observed: Vec<Vec<f64>>,
    /// Per contributor: induced position change and induced velocity.
    pub positions: Vec<Vec<Vec<f64>>>,
    pub velocities: Vec<Vec<Vec<f64>>>,
    /// initial-velocity term + all contributors except `total`.
    pub sum: Vec<Vec<f64>>,
    /// observed − sum.
    pub residual: Vec<Vec<f64>>,
    pub measured_double_integrated: Vec<Vec<f64>>,
    /// Index of the `total` contributor, if present.
    pub total: Option<usize>,
}

pub fn induced_positions(s: &AccelerationSeries, rule: Integration) -> InducedPositions {
    let nf = s.time.len();
    let nc = s.contributors.len();
    let nq = s.u0.len();
    let integ = DoubleIntegrator::new(s.time, rule);
    let (mut v, mut q) = (vec![0.0; nf], vec![0.0; nf]);
    let zeros = || vec![vec![0.0; nq]; nf];
    let mut positions = vec![zeros(); nc];
    let mut velocities = vec![zeros(); nc];
    let mut a = vec![0.0; nf];
    for c in 0..nc {
        for k in 0..nq {
            for (f, x) in a.iter_mut().enumerate() {
                *x = (s.acc)(f, c, k);
            }
            integ.integrate(&a, &mut v, &mut q);
            for f in 0..nf {
                positions[c][f][k] = q[f];
                velocities[c][f][k] = v[f];
            }
        }
    }
    let mut measured = zeros();
    for k in 0..nq {
        for (f, x) in a.iter_mut().enumerate() {
            *x = s.udot_measured[f][k];
        }
        integ.integrate(&a, &mut v, &mut q);
        for f in 0..nf {
            measured[f][k] = q[f];
        }
    }
    let t0 = s.time[0];
    let q0 = s.q[0].to_vec();
    let initial: Vec<Vec<f64>> = (0..nf)
        .map(|f| s.u0.iter().map(|u| u * (s.time[f] - t0)).collect())
        .collect();
    let observed: Vec<Vec<f64>> = (0..nf)
        .map(|f| (0..nq).map(|k| s.q[f][k] - q0[k]).collect())
        .collect();
    let total = s.contributors.iter().position(|c| c == "total");
    let mut sum = initial.clone();
    for (c, p) in positions.iter().enumerate() {
        if Some(c) == total {
            continue;
        }
        for f in 0..nf {
            for k in 0..nq {
                sum[f][k] += p[f][k];
            }
        }
    }
    let residual = (0..nf)
        .map(|f| (0..nq).map(|k| observed[f][k] - sum[f][k]).collect())
        .collect();
    InducedPositions {
        rule: integ.rule(),
        time: s.time.to_vec(),
        q0,
        qdot0: s.u0.to_vec(),
        initial_velocity_term: initial,
        observed,
        positions,
        velocities,
        sum,
        residual,
        measured_double_integrated: measured,
        total,
    }
}
