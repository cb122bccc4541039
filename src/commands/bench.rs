//! `gaitdecomp bench`: timing of the numeric core on a real model and trial (one core).
//!
//! Measures one frame's full evaluation — poses, mass matrix, gravity and velocity forces, and
//! every path's length, speed and generalized-force column — the work an analysis does per
//! frame before it solves anything. No JSON is built inside the timed loop.

use std::path::PathBuf;
use std::time::Instant;

use nalgebra::{DMatrix, DVector};
use serde_json::{json, Value};

use crate::commands::evaluate::load_model;
use crate::dynamics::{self, Data};
use crate::error::Error;
use crate::geometry::{path_geometry, PathScratch};
use crate::io::storage::Storage;
use crate::model::Model;
use crate::trial::Kinematics;

#[derive(Debug, Clone)]
pub struct BenchArgs {
    pub model: PathBuf,
    pub kinematics: PathBuf,
    pub speeds: Option<PathBuf>,
    /// Minimum measuring time per repetition (s).
    pub seconds: f64,
    pub repetitions: usize,
}

/// Workspace and outputs of one frame's evaluation.
pub struct FrameCore<'m> {
    model: &'m Model,
    pub data: Data,
    scratch: PathScratch,
    pub gravity: DVector<f64>,
    pub velocity: DVector<f64>,
    /// Generalized force per unit tension, one column per path.
    pub moment_arms: DMatrix<f64>,
    pub lengths: Vec<f64>,
    pub speeds: Vec<f64>,
    column: Vec<f64>,
}

impl<'m> FrameCore<'m> {
    pub fn new(model: &'m Model) -> Self {
        let n = model.n_coordinates();
        let np = model.paths().count();
        FrameCore {
            model,
            data: Data::new(model),
            scratch: PathScratch::new(),
            gravity: DVector::zeros(n),
            velocity: DVector::zeros(n),
            moment_arms: DMatrix::zeros(n, np),
            lengths: vec![0.0; np],
            speeds: vec![0.0; np],
            column: vec![0.0; n],
        }
    }

    /// Evaluates everything at (q, u). Allocates nothing.
    pub fn evaluate(&mut self, q: &[f64], u: &[f64]) {
        let m = self.model;
        let d = &mut self.data;
        dynamics::update_positions(m, d, q);
        dynamics::update_velocities(m, d, u);
        dynamics::compute_mass_matrix(m, d);
        dynamics::gravity_force(m, d, &mut self.gravity);
        dynamics::velocity_force(m, d, &mut self.velocity);
        for (i, (_, _, path)) in m.paths().enumerate() {
            let g = path_geometry(
                m,
                d,
                path,
                q,
                Some(u),
                &mut self.scratch,
                Some(&mut self.column),
            );
            self.lengths[i] = g.length;
            self.speeds[i] = g.lengthening_speed;
            self.moment_arms.column_mut(i).copy_from_slice(&self.column);
        }
    }
}

pub fn run(args: &BenchArgs) -> Result<Value, Error> {
    let m = load_model(&args.model, None)?;
    let q = Storage::read(&args.kinematics)?;
    let u = args.speeds.as_deref().map(Storage::read).transpose()?;
    let kin = Kinematics::from_storages(&m, q, u, None, None)?;
    let mut core = FrameCore::new(&m);
    let frames = kin.n_frames();
    // warm-up
    for f in 0..frames {
        core.evaluate(&kin.q[f], &kin.u[f]);
    }
    let mut per_frame = Vec::new();
    for _ in 0..args.repetitions.max(1) {
        let start = Instant::now();
        let mut n = 0usize;
        while start.elapsed().as_secs_f64() < args.seconds {
            for f in 0..frames {
                core.evaluate(&kin.q[f], &kin.u[f]);
            }
            n += frames;
        }
        per_frame.push(start.elapsed().as_secs_f64() / n as f64);
    }
    per_frame.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let median = per_frame[per_frame.len() / 2];
    let paths = path_costs(&m, &kin, &mut core, args.seconds);
    Ok(json!({
        "benchmark": "frame evaluation: poses, mass matrix, gravity and velocity forces, all path lengths, speeds and moment-arm columns",
        "per_path": paths,
        "model": args.model.display().to_string(),
        "coordinates": m.n_coordinates(),
        "paths": m.paths().count(),
        "frames_in_trial": frames,
        "repetitions": per_frame.len(),
        "per_frame_us": {"median": median * 1e6, "min": per_frame[0] * 1e6, "max": per_frame[per_frame.len() - 1] * 1e6},
        "threads": 1,
        "checksum": core.moment_arms.sum() + core.gravity.sum() + core.lengths.iter().sum::<f64>(),
    }))
}

/// The cost of each path per frame (its length, speed and moment-arm column at a posed state),
/// grouped by how many PathWraps the path has: the cost of wrapping. Each path is timed over
/// all frames in turn, for about `seconds` in all.
fn path_costs(m: &Model, kin: &Kinematics, core: &mut FrameCore, seconds: f64) -> Value {
    let frames = kin.n_frames();
    let paths: Vec<_> = m.paths().collect();
    let mut datas = Vec::with_capacity(frames);
    for f in 0..frames {
        let d = &mut core.data;
        dynamics::update_positions(m, d, &kin.q[f]);
        dynamics::update_velocities(m, d, &kin.u[f]);
        datas.push(d.clone());
    }
    // Enough rounds over the frames for the total to take about `seconds`.
    let probe = Instant::now();
    for (_, _, path) in &paths {
        path_geometry(
            m,
            &datas[0],
            path,
            &kin.q[0],
            Some(&kin.u[0]),
            &mut core.scratch,
            Some(&mut core.column),
        );
    }
    let one_round = probe.elapsed().as_secs_f64() * frames as f64;
    let rounds = ((seconds / one_round.max(1e-9)) as usize).clamp(1, 10_000);
    let mut cost: Vec<(String, usize, f64)> = Vec::with_capacity(paths.len());
    for (_, force, path) in &paths {
        let start = Instant::now();
        for _ in 0..rounds {
            for f in 0..frames {
                let g = path_geometry(
                    m,
                    &datas[f],
                    path,
                    &kin.q[f],
                    Some(&kin.u[f]),
                    &mut core.scratch,
                    Some(&mut core.column),
                );
                std::hint::black_box(g);
            }
        }
        let us = start.elapsed().as_secs_f64() / (rounds * frames) as f64 * 1e6;
        cost.push((force.name.clone(), path.wraps.len(), us));
    }
    let mut groups = serde_json::Map::new();
    let max_wraps = cost.iter().map(|c| c.1).max().unwrap_or(0);
    for w in 0..=max_wraps {
        let group: Vec<f64> = cost.iter().filter(|c| c.1 == w).map(|c| c.2).collect();
        if group.is_empty() {
            continue;
        }
        let mean = group.iter().sum::<f64>() / group.len() as f64;
        let max = group.iter().copied().fold(0.0, f64::max);
        groups.insert(
            format!("{w}_pathwraps"),
            json!({"paths": group.len(), "mean_us": mean, "max_us": max, "total_us": mean * group.len() as f64}),
        );
    }
    cost.sort_by(|a, b| b.2.total_cmp(&a.2));
    let costliest: Vec<Value> = cost
        .iter()
        .take(6)
        .map(|(name, w, us)| json!({"path": name, "pathwraps": w, "us": us}))
        .collect();
    json!({
        "what": "one path's length, lengthening speed and moment-arm column per frame (µs), at the trial's posed frames, by number of PathWraps",
        "rounds_over_frames": rounds,
        "by_pathwraps": groups,
        "costliest": costliest,
    })
}

/// Times the whole induced acceleration analysis (external loads at each frame, inverse
/// dynamics, every contributor's solve) over the problem's frames; files are read once.
pub fn run_iaa(
    args: &crate::commands::iaa::IaaArgs,
    threads: usize,
    seconds: f64,
    repetitions: usize,
) -> Result<Value, Error> {
    use crate::commands::iaa::{read_problem, run_problem_parallel};
    let problem = read_problem(args)?;
    let frames = problem.rows.len();
    let warm = run_problem_parallel(&problem, threads)?;
    let contributors = warm.contributors.len();
    let mut per_frame = Vec::new();
    for _ in 0..repetitions.max(1) {
        let start = Instant::now();
        let mut n = 0usize;
        while start.elapsed().as_secs_f64() < seconds {
            let r = run_problem_parallel(&problem, threads)?;
            n += r.frames.len();
        }
        per_frame.push(start.elapsed().as_secs_f64() / n as f64);
    }
    per_frame.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let median = per_frame[per_frame.len() / 2];
    Ok(json!({
        "benchmark": "induced acceleration analysis per frame: external loads, inverse dynamics with loads, active contact set, every contributor",
        "model": args.model.display().to_string(),
        "frames": frames,
        "contributors": contributors,
        "threads": threads,
        "repetitions": per_frame.len(),
        "per_frame_us": {"median": median * 1e6, "min": per_frame[0] * 1e6, "max": per_frame[per_frame.len() - 1] * 1e6},
        "frames_per_second": 1.0 / median,
    }))
}
