//! Induced positions (Anderson et al. 2004, Eq. 6–8): over [t0, t1],
//! `q(t) = q0 + q̇0·(t − t0) + Σ_i ∫∫ q̈_i`, with each contributor's double integral, the
//! initial-velocity term, the observed change and the reconstruction residual.

use crate::analysis::integration::{DoubleIntegrator, Integration};

/// Per-frame accelerations of the contributors on the interval's grid.
pub struct AccelerationSeries<'a> {
    /// Frame times (s), strictly increasing; the first is t0.
    pub time: &'a [f64],
    pub contributors: &'a [String],
    /// `acc(frame, contributor)`: the accelerations the contributor induces at the frame,
    /// one per coordinate (rad/s², m/s²).
    pub acc: &'a dyn Fn(usize, usize) -> &'a [f64],
    /// Generalized coordinates and measured accelerations per frame (rad, m; rad/s², m/s²).
    pub q: &'a [&'a [f64]],
    pub udot_measured: &'a [&'a [f64]],
    /// Speeds at t0.
    pub u0: &'a [f64],
}

/// Coordinate values on the frames of the grid: `frame(f)` is the `nq` values at frame `f`
/// (one allocation per series, frames contiguous).
#[derive(Debug, Clone, PartialEq)]
pub struct FrameSeries {
    n_frames: usize,
    nq: usize,
    values: Vec<f64>,
}

impl FrameSeries {
    pub fn zeros(n_frames: usize, nq: usize) -> FrameSeries {
        FrameSeries {
            n_frames,
            nq,
            values: vec![0.0; n_frames * nq],
        }
    }

    /// Frame by frame from `value(frame, coordinate)`.
    pub fn from_fn(n_frames: usize, nq: usize, value: impl Fn(usize, usize) -> f64) -> FrameSeries {
        let mut s = FrameSeries::zeros(n_frames, nq);
        for f in 0..n_frames {
            for (k, v) in s.frame_mut(f).iter_mut().enumerate() {
                *v = value(f, k);
            }
        }
        s
    }

    pub fn n_frames(&self) -> usize {
        self.n_frames
    }

    /// The coordinates' values at frame `f`.
    pub fn frame(&self, f: usize) -> &[f64] {
        &self.values[f * self.nq..(f + 1) * self.nq]
    }

    fn frame_mut(&mut self, f: usize) -> &mut [f64] {
        &mut self.values[f * self.nq..(f + 1) * self.nq]
    }

    /// The frames in order.
    pub fn frames(&self) -> impl Iterator<Item = &[f64]> + '_ {
        (0..self.n_frames).map(|f| self.frame(f))
    }
}

/// Results in SI (rad, m; rad/s, m/s), one [`FrameSeries`] per series.
#[derive(Debug, Clone)]
pub struct InducedPositions {
    pub rule: Integration,
    pub time: Vec<f64>,
    pub q0: Vec<f64>,
    pub qdot0: Vec<f64>,
    pub initial_velocity_term: FrameSeries,
    pub observed: FrameSeries,
    /// Per contributor: induced position change and induced velocity.
    pub positions: Vec<FrameSeries>,
    pub velocities: Vec<FrameSeries>,
    /// initial-velocity term + all contributors except `total`.
    pub sum: FrameSeries,
    /// observed − sum.
    pub residual: FrameSeries,
    pub measured_double_integrated: FrameSeries,
    /// Index of the `total` contributor, if present.
    pub total: Option<usize>,
}

pub fn induced_positions(s: &AccelerationSeries, rule: Integration) -> InducedPositions {
    let nf = s.time.len();
    let nc = s.contributors.len();
    let nq = s.u0.len();
    let integ = DoubleIntegrator::new(s.time, rule);
    // Every series of a contributor at once, frame by frame (the layout of `FrameSeries`).
    let mut a = FrameSeries::zeros(nf, nq);
    let zeros = || {
        (0..nc)
            .map(|_| FrameSeries::zeros(nf, nq))
            .collect::<Vec<_>>()
    };
    let (mut positions, mut velocities) = (zeros(), zeros());
    for c in 0..nc {
        for f in 0..nf {
            a.frame_mut(f).copy_from_slice((s.acc)(f, c));
        }
        integ.integrate_many(
            nq,
            &a.values,
            &mut velocities[c].values,
            &mut positions[c].values,
        );
    }
    let mut measured = FrameSeries::zeros(nf, nq);
    let mut measured_v = FrameSeries::zeros(nf, nq);
    for f in 0..nf {
        a.frame_mut(f).copy_from_slice(&s.udot_measured[f][..nq]);
    }
    integ.integrate_many(nq, &a.values, &mut measured_v.values, &mut measured.values);
    let t0 = s.time[0];
    let q0 = s.q[0].to_vec();
    let initial = FrameSeries::from_fn(nf, nq, |f, k| s.u0[k] * (s.time[f] - t0));
    let observed = FrameSeries::from_fn(nf, nq, |f, k| s.q[f][k] - q0[k]);
    let total = s.contributors.iter().position(|c| c == "total");
    let mut sum = initial.clone();
    for (c, p) in positions.iter().enumerate() {
        if Some(c) == total {
            continue;
        }
        for (acc, x) in sum.values.iter_mut().zip(&p.values) {
            *acc += x;
        }
    }
    let residual = FrameSeries::from_fn(nf, nq, |f, k| observed.frame(f)[k] - sum.frame(f)[k]);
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
