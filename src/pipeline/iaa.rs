//! The induced acceleration analysis on inputs in memory: the rows chosen, the problem (the
//! model whose actuators contribute, the forces per frame, the load splines of the span), the
//! run over the frames on threads, the output its document is written from.

use std::sync::Arc;

use crate::report::static_optimization::ForcesReport;
use nalgebra::DVector;

use crate::analysis::generalized_forces::external_load_force;
use crate::analysis::{ContactSettings, IaaFrame, IaaFrameInput, IaaSolver};
use crate::dynamics::{self, Data};
use crate::error::{Error, Field, Hint, InputError, Setting};
use crate::io::storage::Storage;
use crate::model::{Force, ForceElement, Model};
use crate::pipeline::inputs::TrialInputs;
use crate::pipeline::options::IaaOptions;
use crate::pipeline::progress::Progress;
pub use crate::report::iaa::IaaDocument;
use crate::trial::{ActuatorForces, AppliedLoad, Kinematics, LoadSplines};

/// A fully read and validated IAA problem (the library's input type; the service builds the
/// same from JSON).
pub struct IaaProblem {
    /// The model whose actuators are the contributors (in joint-moment mode: one
    /// CoordinateActuator `<coordinate>_moment` per coordinate, all other forces removed).
    pub model: Model,
    pub kinematics: Kinematics,
    /// Actuator forces per analysed frame.
    pub forces: ActuatorForces,
    /// The measured loads, shared by the problems of one request on the same rows.
    pub loads: Arc<LoadSplines>,
    pub settings: ContactSettings,
    /// Kinematics rows analysed.
    pub rows: Vec<usize>,
    pub joint_moments: bool,
    pub warnings: Vec<String>,
    /// Where its runs count the frames they solve.
    pub progress: Progress,
}

/// Per-frame results with the frame's inputs as used.
pub struct IaaRun {
    pub contributors: Vec<String>,
    pub frames: Vec<IaaFrame>,
    pub loads: Vec<Vec<AppliedLoad>>,
    pub load_norms: Vec<Vec<f64>>,
    /// Inverse dynamics with the measured loads (τ_required), per frame.
    pub inverse_dynamics: Vec<DVector<f64>>,
    /// Generalized force of the input actuator forces, per frame.
    pub actuator_generalized_force: Vec<DVector<f64>>,
}

/// Selects kinematics rows: explicit times (nearest rows), an interval, or all rows.
pub fn select_rows(
    kin: &Kinematics,
    from: Option<f64>,
    to: Option<f64>,
    times: &[f64],
) -> Result<Vec<usize>, InputError> {
    if !times.is_empty() {
        return kin.rows_nearest(times);
    }
    let (t0, t1) = (kin.time[0], kin.time[kin.n_frames() - 1]);
    let a = from.unwrap_or(t0);
    let b = to.unwrap_or(t1);
    if a > b {
        return Err(InputError::new(
            "bad-interval",
            format!("the interval starts at {a} s, after its end at {b} s"),
        )
        .at_field(Field::Interval));
    }
    if b < t0 - 1e-9 || a > t1 + 1e-9 {
        return Err(InputError::new(
            "time-out-of-range",
            format!("interval [{a}, {b}] s does not overlap the kinematics [{t0}, {t1}] s"),
        )
        .at_field(Field::Interval));
    }
    let rows: Vec<usize> = (0..kin.n_frames())
        .filter(|&r| kin.time[r] >= a - 1e-9 && kin.time[r] <= b + 1e-9)
        .collect();
    if rows.is_empty() {
        return Err(InputError::new(
            "time-out-of-range",
            format!("no kinematics row lies in [{a}, {b}] s"),
        )
        .at_field(Field::Interval));
    }
    Ok(rows)
}

/// A warning when the requested interval's ends reach beyond the kinematics and were cut back
/// to the data (`rows`: the rows used).
pub fn interval_cut_warning(
    kin: &Kinematics,
    from: Option<f64>,
    to: Option<f64>,
    rows: &[usize],
) -> Option<String> {
    let (t0, t1) = (kin.time[0], kin.time[kin.n_frames() - 1]);
    let before = from.is_some_and(|a| a < t0 - 1e-9);
    let after = to.is_some_and(|b| b > t1 + 1e-9);
    if !(before || after) || rows.is_empty() {
        return None;
    }
    use crate::analysis::events::secs;
    let fmt = |x: Option<f64>| x.map_or("-".to_string(), secs);
    Some(format!(
        "requested interval {}–{} s reaches beyond the kinematics ({}–{} s): cut back to the \
         data, the analysis covers {}–{} s",
        fmt(from),
        fmt(to),
        secs(t0),
        secs(t1),
        secs(kin.time[rows[0]]),
        secs(kin.time[rows[rows.len() - 1]])
    ))
}

/// An IAA problem on chosen kinematics rows: with the actuator forces of `forces` (a storage
/// of forces by actuator name), or in joint-moment mode (forces from inverse dynamics).
pub fn problem_for_rows(
    inputs: &TrialInputs,
    rows: Vec<usize>,
    forces: Option<&Storage>,
    joint_moments: bool,
) -> Result<IaaProblem, Error> {
    problem_sharing_loads(inputs, rows, forces, joint_moments, None)
}

/// [`problem_for_rows`], taking the load splines of `fitted` (a problem on the same rows of
/// the same inputs) instead of fitting them again: the actuator and joint-moment analyses of
/// one request share one fit.
pub fn problem_sharing_loads(
    inputs: &TrialInputs,
    rows: Vec<usize>,
    forces: Option<&Storage>,
    joint_moments: bool,
    fitted: Option<&IaaProblem>,
) -> Result<IaaProblem, Error> {
    let kin = &inputs.kinematics;
    let load_time = &inputs.external.data.time;
    let range = [load_time[0], load_time[load_time.len() - 1]];
    let times: Vec<f64> = rows.iter().map(|&r| kin.time[r]).collect();
    for &t in &times {
        if t < range[0] - 1e-9 || t > range[1] + 1e-9 {
            return Err(InputError::new(
                "time-grids-do-not-overlap",
                format!(
                    "kinematics time {t} s is outside the external loads' time range [{}, {}] s",
                    range[0], range[1]
                ),
            )
            .at(loads_source(inputs))
            .into());
        }
    }
    // The load splines of the analysed rows' span (plus a margin of samples; equal to the
    // whole-file fit there to rounding), or those of a problem on the same rows.
    let span = [times[0], times[times.len() - 1]];
    let loads = match fitted.filter(|p| p.rows == rows) {
        Some(p) => Arc::clone(&p.loads),
        None => Arc::new(LoadSplines::fit(&inputs.model, &inputs.external, span)?),
    };
    let mut warnings = inputs.warnings.clone();
    let mut model = inputs.model.clone();
    let actuator_forces = if joint_moments {
        model = joint_moment_model(&model);
        ActuatorForces {
            actuators: ActuatorForces::model_actuators(&model),
            values: vec![],
            warnings: vec![],
        }
    } else {
        let s = forces.ok_or_else(|| {
            Error::from(
                InputError::new("missing-input", "actuator forces are required")
                    .at_field(Field::Forces)
                    .with_hint(
                        Hint::new()
                            .text("pass the CMC/SO Actuation_force.sto, or use ")
                            .setting(Setting::JointMoments),
                    ),
            )
        })?;
        let f = ActuatorForces::from_storage(&model, s, &times)?;
        warnings.extend(f.warnings.iter().cloned());
        f
    };
    let mut problem = IaaProblem {
        model,
        kinematics: kin.clone(),
        forces: actuator_forces,
        loads,
        settings: inputs.settings.clone(),
        rows,
        joint_moments,
        warnings,
        progress: Progress::default(),
    };
    if joint_moments {
        problem.forces.values = inverse_dynamics_with_loads(&problem)
            .into_iter()
            .map(|t| t.as_slice().to_vec())
            .collect();
    }
    Ok(problem)
}

fn loads_source(inputs: &TrialInputs) -> String {
    inputs.external.data.source.clone()
}

/// The model of the net-joint-moment decomposition: every force removed, one
/// CoordinateActuator `<coordinate>_moment` (optimal force 1) per coordinate.
pub fn joint_moment_model(model: &Model) -> Model {
    let mut m = model.clone();
    m.forces = model
        .coordinates
        .iter()
        .enumerate()
        .map(|(k, c)| ForceElement {
            name: format!("{}_moment", c.name),
            class: "CoordinateActuator".into(),
            applies_force: true,
            force: Force::CoordinateActuator {
                coordinate: k,
                optimal_force: 1.0,
            },
            from_actuator_file: false,
            control_range: [f64::NEG_INFINITY, f64::INFINITY],
        })
        .collect();
    m
}

/// The measured loads at a row's time (ground frame) and each one's force norm as OpenSim
/// thresholds it. `poses` (from [`load_poses`]) is the workspace for loads expressed in or
/// applied at a body frame; without it only ground-frame loads exist, and `ground` (any
/// workspace of the model: only its ground entries are read) serves.
fn frame_loads(
    problem: &IaaProblem,
    poses: &mut Option<Data>,
    ground: &Data,
    row: usize,
) -> (Vec<AppliedLoad>, Vec<f64>) {
    let t = problem.kinematics.time[row];
    let d = match poses {
        Some(d) => {
            dynamics::update_positions(&problem.model, d, &problem.kinematics.q[row]);
            &*d
        }
        None => ground,
    };
    let mut loads = Vec::new();
    let mut norms = Vec::new();
    problem.loads.evaluate(t, d, &mut loads, &mut norms);
    (loads, norms)
}

/// A pose workspace if some load is expressed in, or applied at the origin of, a body frame.
fn load_poses(problem: &IaaProblem) -> Option<Data> {
    problem
        .loads
        .channels
        .iter()
        .any(|c| c.target.force_frame != 0 || c.target.point_frame != 0 || c.point.is_none())
        .then(|| Data::new(&problem.model))
}

/// τ = M·u̇ − G − V − Jᵀ·F_measured per analysed frame (OpenSim's InverseDynamicsSolver with
/// the trial's external loads).
pub fn inverse_dynamics_with_loads(problem: &IaaProblem) -> Vec<DVector<f64>> {
    let m = &problem.model;
    let n = m.n_coordinates();
    let mut d = Data::new(m);
    let mut poses = load_poses(problem);
    let mut ext = vec![0.0; n];
    let udot = problem
        .kinematics
        .udot
        .as_ref()
        .expect("accelerations are read for IAA");
    problem
        .rows
        .iter()
        .map(|&r| {
            let (loads, _) = frame_loads(problem, &mut poses, &d, r);
            dynamics::update_positions(m, &mut d, &problem.kinematics.q[r]);
            dynamics::update_velocities(m, &mut d, &problem.kinematics.u[r]);
            let mut tau = DVector::zeros(n);
            dynamics::inverse_dynamics(m, &mut d, &udot[r], &mut tau);
            external_load_force(&d, &loads, &mut ext);
            tau - DVector::from_column_slice(&ext)
        })
        .collect()
}

/// One analysed frame with the inputs it used.
struct FrameOut {
    frame: IaaFrame,
    inverse_dynamics: DVector<f64>,
    loads: Vec<AppliedLoad>,
    norms: Vec<f64>,
    actuator_generalized_force: DVector<f64>,
}

/// One solver's share of a run: the contributor names and its frames, each with its index.
type RangeOut = (Vec<String>, Vec<(usize, FrameOut)>);

fn solver_for(problem: &IaaProblem) -> Result<IaaSolver<'_>, Error> {
    Ok(IaaSolver::new(
        &problem.model,
        problem.forces.actuators.clone(),
        problem.settings.clone(),
    )?)
}

fn contributor_names(solver: &IaaSolver) -> Vec<String> {
    solver.contributors.iter().map(|c| c.0.clone()).collect()
}

/// The measured loads of a frame and their force norms (see [`frame_loads`]).
type FrameLoads = (Vec<AppliedLoad>, Vec<f64>);

/// Solves frame `i` (an index into `problem.rows`) with `solver` and the frame's `loads`;
/// with `state_of`, at the frame state that solver has just computed (see
/// [`IaaSolver::solve_at_state_of`]).
fn solve_frame(
    problem: &IaaProblem,
    solver: &mut IaaSolver,
    (loads, norms): FrameLoads,
    i: usize,
    state_of: Option<&IaaSolver>,
) -> Result<FrameOut, Error> {
    let r = problem.rows[i];
    let k = &problem.kinematics;
    let f = &problem.forces.values[i];
    let input = IaaFrameInput {
        q: &k.q[r],
        u: &k.u[r],
        actuator_forces: f,
        loads: &loads,
        load_force_norms: &norms,
    };
    let frame = match state_of {
        None => solver.solve(&input, k.time[r]),
        Some(other) => solver.solve_at_state_of(other, &input, k.time[r]),
    }
    .map_err(|e| Error::from(e.at(format!("kinematics row {r} (t = {} s)", k.time[r]))))?;
    let actuator_generalized_force = solver.actuator_unit_columns() * DVector::from_column_slice(f);
    let udot = k.udot.as_ref().expect("accelerations are read for IAA");
    let inverse_dynamics = solver.inverse_dynamics_with_loads(&udot[r], &loads);
    Ok(FrameOut {
        frame,
        inverse_dynamics,
        loads,
        norms,
        actuator_generalized_force,
    })
}

/// Solves the rows `frames` hands out, with one solver.
fn solve_range(problem: &IaaProblem, frames: &FrameQueue) -> Result<RangeOut, FrameError> {
    let mut solver = solver_for(problem).map_err(|e| (0, e))?;
    let mut poses = load_poses(problem);
    let mut out = Vec::new();
    while let Some(i) = frames.next() {
        let loads = frame_loads(problem, &mut poses, solver.data(), problem.rows[i]);
        out.push((
            i,
            solve_frame(problem, &mut solver, loads, i, None).map_err(|e| (i, e))?,
        ));
        frames.solved();
    }
    Ok((contributor_names(&solver), out))
}

/// Solves the rows `range` of two problems on the same rows of the same kinematics (the
/// actuator and joint-moment analyses of one trial) frame by frame, the second at the
/// first's frame state.
fn solve_range_pair(
    a: &IaaProblem,
    b: &IaaProblem,
    frames: &FrameQueue,
) -> Result<(RangeOut, RangeOut), FrameError> {
    let (mut sa, mut sb) = (
        solver_for(a).map_err(|e| (0, e))?,
        solver_for(b).map_err(|e| (0, e))?,
    );
    let same_state = sb.has_dynamics_of(&sa);
    // One set of load splines (shared by `problem_sharing_loads`): evaluated once a frame.
    let same_loads = Arc::ptr_eq(&a.loads, &b.loads);
    let (mut pa, mut pb) = (load_poses(a), load_poses(b));
    let (mut fa, mut fb) = (Vec::new(), Vec::new());
    while let Some(i) = frames.next() {
        let r = a.rows[i];
        let loads_a = frame_loads(a, &mut pa, sa.data(), r);
        let loads_b = if same_loads {
            loads_a.clone()
        } else {
            frame_loads(b, &mut pb, sb.data(), r)
        };
        let frame_a = solve_frame(a, &mut sa, loads_a, i, None).map_err(|e| (i, e))?;
        fa.push((i, frame_a));
        let frame_b =
            solve_frame(b, &mut sb, loads_b, i, same_state.then_some(&sa)).map_err(|e| (i, e))?;
        fb.push((i, frame_b));
        frames.solved();
    }
    Ok(((contributor_names(&sa), fa), (contributor_names(&sb), fb)))
}

/// The frames `0..n`, handed out one at a time to whichever thread asks next: frames differ
/// in cost (how many paths wrap, and how often their tangent points are refined), so fixed
/// shares would leave a thread idle while the other finishes.
struct FrameQueue {
    next: std::sync::atomic::AtomicUsize,
    n: usize,
    /// Where the frames solved are counted.
    progress: Progress,
}

impl FrameQueue {
    fn new(n: usize, progress: Progress) -> Self {
        progress.add_frames(n);
        FrameQueue {
            next: std::sync::atomic::AtomicUsize::new(0),
            n,
            progress,
        }
    }

    fn next(&self) -> Option<usize> {
        let i = self.next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        (i < self.n).then_some(i)
    }

    /// A frame handed out is solved.
    fn solved(&self) {
        self.progress.frame_done();
    }
}

/// An error and the frame it arose at.
type FrameError = (usize, Error);

/// `solve(queue)` on `threads` threads sharing one queue of the frames `0..n` (each thread
/// with its own solvers and workspaces; the models are shared). A frame's result does not
/// depend on the thread or the order: each is solved from its own inputs alone. On failure,
/// the error of the first failing frame, as on one thread: frames are handed out in order,
/// so every frame before the first failure was solved by some thread.
fn in_threads<T: Send>(
    n: usize,
    threads: usize,
    progress: &Progress,
    solve: impl Fn(&FrameQueue) -> Result<T, FrameError> + Sync,
) -> Result<Vec<T>, Error> {
    let threads = threads.clamp(1, n.max(1));
    let queue = FrameQueue::new(n, progress.clone());
    if threads == 1 {
        return solve(&queue).map(|t| vec![t]).map_err(|(_, e)| e);
    }
    let (solve, queue) = (&solve, &queue);
    let results: Vec<Result<T, FrameError>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..threads)
            .map(|_| s.spawn(move || solve(queue)))
            .collect();
        handles
            .into_iter()
            .map(|h| {
                h.join().unwrap_or_else(|_| {
                    Err((
                        0,
                        InputError::new("internal-error", "an analysis thread panicked").into(),
                    ))
                })
            })
            .collect()
    });
    let mut parts = Vec::with_capacity(threads);
    let mut first_error: Option<FrameError> = None;
    for r in results {
        match r {
            Ok(t) => parts.push(t),
            Err((i, e)) => {
                if first_error.as_ref().is_none_or(|(j, _)| i < *j) {
                    first_error = Some((i, e));
                }
            }
        }
    }
    match first_error {
        Some((_, e)) => Err(e),
        None => Ok(parts),
    }
}

/// The parts of a run, in frame order, as one run.
fn collect_run(parts: Vec<RangeOut>, n: usize) -> IaaRun {
    let mut run = IaaRun {
        contributors: Vec::new(),
        frames: Vec::with_capacity(n),
        loads: vec![],
        load_norms: vec![],
        inverse_dynamics: Vec::with_capacity(n),
        actuator_generalized_force: vec![],
    };
    let mut frames: Vec<(usize, FrameOut)> = Vec::with_capacity(n);
    for (names, part) in parts {
        run.contributors = names;
        frames.extend(part);
    }
    frames.sort_unstable_by_key(|(i, _)| *i);
    for (_, f) in frames {
        run.frames.push(f.frame);
        run.inverse_dynamics.push(f.inverse_dynamics);
        run.loads.push(f.loads);
        run.load_norms.push(f.norms);
        run.actuator_generalized_force
            .push(f.actuator_generalized_force);
    }
    run
}

/// Runs the analysis over the problem's rows on one thread.
pub fn run_problem(problem: &IaaProblem) -> Result<IaaRun, Error> {
    run_problem_parallel(problem, 1)
}

/// Runs the analysis with the frames split over `threads` threads (each with its own solver
/// and workspace; the model is shared). Results are in frame order whatever the thread count.
pub fn run_problem_parallel(problem: &IaaProblem, threads: usize) -> Result<IaaRun, Error> {
    let n = problem.rows.len();
    let parts = in_threads(n, threads, &problem.progress, |r| solve_range(problem, r))?;
    Ok(collect_run(parts, n))
}

/// [`run_problem_parallel`] for two problems on the same rows of the same kinematics (the
/// actuator and joint-moment analyses of one trial): both solve the same equations of motion
/// at each frame, so the second takes the first's frame state (kinematics, mass matrix and
/// its inverse) instead of computing it again. The runs are what each problem gives alone.
pub fn run_problems_parallel(
    a: &IaaProblem,
    b: &IaaProblem,
    threads: usize,
) -> Result<(IaaRun, IaaRun), Error> {
    let n = a.rows.len();
    if a.rows != b.rows || a.kinematics.time != b.kinematics.time {
        return Ok((
            run_problem_parallel(a, threads)?,
            run_problem_parallel(b, threads)?,
        ));
    }
    let parts = in_threads(n, threads, &a.progress, |r| solve_range_pair(a, b, r))?;
    let (pa, pb): (Vec<RangeOut>, Vec<RangeOut>) = parts.into_iter().unzip();
    Ok((collect_run(pa, n), collect_run(pb, n)))
}

/// A run with what its document needs: serialize [`IaaOutput::document`].
pub struct IaaOutput {
    pub problem: IaaProblem,
    pub run: IaaRun,
    /// The `forces` block, when the forces were estimated by static optimization.
    pub forces: Option<ForcesReport>,
}

impl IaaOutput {
    /// The `iaa` document (layout of the OpenSim reference `iaa.json`).
    pub fn document(&self) -> Result<IaaDocument<'_>, Error> {
        IaaDocument::new(&self.problem, &self.run, self.forces.as_ref())
    }
}

/// The analysis of `inputs` as `options` ask (their rows, their forces: `forces` as given, by
/// actuator name, or estimated by static optimization when `options.estimate_forces`), on
/// `threads` threads.
pub fn iaa(
    inputs: &TrialInputs,
    forces: Option<&Storage>,
    options: &IaaOptions,
    threads: usize,
) -> Result<IaaOutput, Error> {
    let (problem, forces) = iaa_problem(inputs, forces, options)?;
    let run = run_problem_parallel(&problem, threads)?;
    Ok(IaaOutput {
        problem,
        run,
        forces,
    })
}

/// The problem of [`iaa`] (its rows, its forces), and the `forces` block of the answer when
/// the forces were estimated by static optimization.
pub fn iaa_problem(
    inputs: &TrialInputs,
    forces: Option<&Storage>,
    options: &IaaOptions,
) -> Result<(IaaProblem, Option<ForcesReport>), Error> {
    options.check_forces()?;
    let rows = select_rows(&inputs.kinematics, options.from, options.to, &options.times)?;
    if forces.is_some() && options.estimate_forces {
        return Err(InputError::new(
            "conflicting-forces",
            "actuator forces were given and also asked to be estimated by static optimization",
        )
        .at_field(Field::Forces)
        .into());
    }
    let estimated = if options.estimate_forces && !options.joint_moments {
        Some(crate::commands::static_optimization::estimated_forces_with(
            inputs,
            &rows,
            options.passive_fiber_force,
        )?)
    } else {
        None
    };
    let forces = forces.filter(|_| !options.joint_moments);
    let cut = if options.times.is_empty() {
        interval_cut_warning(&inputs.kinematics, options.from, options.to, &rows)
    } else {
        None
    };
    let forces_used = forces.or(estimated.as_ref().map(|e| &e.storage));
    let mut problem = problem_for_rows(inputs, rows, forces_used, options.joint_moments)?;
    problem.warnings.extend(cut);
    problem.progress = options.progress.clone();
    let report = estimated.map(|e| {
        problem.warnings.extend(e.warnings);
        e.report
    });
    Ok((problem, report))
}
