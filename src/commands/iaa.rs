//! `gaitdecomp iaa`: induced accelerations per frame, in the layout of OpenSim-generated
//! reference files (`iaa.json`; `iaa_joint_moments.json` with `--joint-moments`).

use std::path::PathBuf;
use std::sync::Arc;

use nalgebra::DVector;

use crate::analysis::generalized_forces::external_load_force;
use crate::analysis::{
    ContactModel, ContactSettings, IaaFrame, IaaFrameInput, IaaSolver, SwitchRule,
};
use crate::commands::evaluate::load_model;
use crate::dynamics::{self, Data};
use crate::error::{Error, InputError};
use crate::io::external_loads::ExternalLoads;
use crate::io::storage::Storage;
use crate::model::{Force, ForceElement, Model};
pub use crate::report::iaa::IaaDocument;
use crate::report::static_optimization::ForcesReport;
use crate::trial::angle_units::AngleUnit;
use crate::trial::{ActuatorForces, AppliedLoad, Kinematics, LoadLayout, LoadSplines};

/// Inputs of `iaa` as files.
#[derive(Debug, Clone)]
pub struct IaaArgs {
    pub model: PathBuf,
    pub actuators: Option<PathBuf>,
    pub kinematics: PathBuf,
    /// Speeds and accelerations; when both are absent they are derived from q (IK output),
    /// low-pass filtered at `filter_hz`.
    pub speeds: Option<PathBuf>,
    pub accelerations: Option<PathBuf>,
    /// Cutoff (Hz) of the zero-lag Butterworth filter applied to q when u and u̇ are derived;
    /// None = no filtering.
    pub filter_hz: Option<f64>,
    /// Required unless `joint_moments` or `estimate_forces`.
    pub forces: Option<PathBuf>,
    /// Compute the actuator forces by static optimization at the analysed rows instead of
    /// reading them (`--forces static-optimization`).
    pub estimate_forces: bool,
    /// With `estimate_forces`: include the muscles' passive fiber forces in the static
    /// optimization (`--passive-fiber-force`, beyond OpenSim).
    pub passive_fiber_force: bool,
    pub external_loads: PathBuf,
    pub contact: ContactModel,
    /// Default: every body an external load is applied to.
    pub contact_bodies: Vec<String>,
    pub force_threshold: f64,
    pub rule: SwitchRule,
    pub from: Option<f64>,
    pub to: Option<f64>,
    pub times: Vec<f64>,
    pub joint_moments: bool,
    pub angles: Option<AngleUnit>,
}

impl Default for IaaArgs {
    fn default() -> Self {
        IaaArgs {
            model: PathBuf::new(),
            actuators: None,
            kinematics: PathBuf::new(),
            speeds: None,
            accelerations: None,
            filter_hz: Some(6.0),
            forces: None,
            estimate_forces: false,
            passive_fiber_force: false,
            external_loads: PathBuf::new(),
            contact: ContactModel::Rolling,
            contact_bodies: vec![],
            force_threshold: 10.0,
            rule: SwitchRule::ForceNorm,
            from: None,
            to: None,
            times: vec![],
            joint_moments: false,
            angles: None,
        }
    }
}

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
        return Err(
            InputError::new("bad-interval", format!("--from {a} s is after --to {b} s"))
                .at("--from/--to"),
        );
    }
    if b < t0 - 1e-9 || a > t1 + 1e-9 {
        return Err(InputError::new(
            "time-out-of-range",
            format!("interval [{a}, {b}] s does not overlap the kinematics [{t0}, {t1}] s"),
        )
        .at("--from/--to"));
    }
    let rows: Vec<usize> = (0..kin.n_frames())
        .filter(|&r| kin.time[r] >= a - 1e-9 && kin.time[r] <= b + 1e-9)
        .collect();
    if rows.is_empty() {
        return Err(InputError::new(
            "time-out-of-range",
            format!("no kinematics row lies in [{a}, {b}] s"),
        )
        .at("--from/--to"));
    }
    Ok(rows)
}

/// A warning when the requested `--from`/`--to` reach beyond the kinematics and were cut back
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

/// Holds locked coordinates at their default value with zero speed, as OpenSim's AnalyzeTool does.
fn apply_locks(model: &Model, kin: &mut Kinematics) {
    for (k, c) in model.coordinates.iter().enumerate() {
        if c.locked {
            for r in 0..kin.n_frames() {
                kin.q[r][k] = c.default_value;
                kin.u[r][k] = 0.0;
                if let Some(a) = kin.udot.as_mut() {
                    a[r][k] = 0.0;
                }
            }
        }
    }
}

/// The inputs of a trial read from files and mapped onto the model, before choosing frames.
#[derive(Clone)]
pub struct TrialInputs {
    pub model: Model,
    pub kinematics: Kinematics,
    /// Where the external loads act (bodies, frames), checked against the model. Their data
    /// are fitted by each analysis on its own span ([`problem_for_rows`]): a lab that sends a
    /// whole trial and asks for part of it pays for that part only.
    pub load_layout: LoadLayout,
    /// The measured loads as read (for events).
    pub external: ExternalLoads,
    pub settings: ContactSettings,
    pub warnings: Vec<String>,
    /// How the kinematics were processed (said in the output).
    pub processing: String,
}

/// Reads the model, kinematics and external loads of `args`.
pub fn read_inputs(args: &IaaArgs) -> Result<TrialInputs, Error> {
    let model = load_model(&args.model, args.actuators.as_deref())?;
    let q = Storage::read(&args.kinematics)?;
    let external = ExternalLoads::read(&args.external_loads)?;
    match (&args.speeds, &args.accelerations) {
        (Some(u), Some(a)) => TrialInputs::new(
            model,
            q,
            Storage::read(u)?,
            Storage::read(a)?,
            external,
            args,
        ),
        (None, None) => TrialInputs::from_positions(model, q, external, args),
        _ => Err(InputError::new(
            "missing-input",
            "give both speeds and accelerations, or neither (then they are derived from q)",
        )
        .at("--speeds/--accelerations")
        .into()),
    }
}

impl TrialInputs {
    /// Maps already-read inputs (files, or the same parsed from a request) onto the model.
    /// Of `options` only the contact settings and the angle unit are used.
    pub fn new(
        model: Model,
        q: Storage,
        u: Storage,
        udot: Storage,
        external: ExternalLoads,
        options: &IaaArgs,
    ) -> Result<TrialInputs, Error> {
        let kinematics = Kinematics::from_storages(&model, q, Some(u), Some(udot), options.angles)?;
        Self::assemble(
            model,
            kinematics,
            external,
            options,
            "q, u, udot as given (no filtering)".into(),
        )
    }

    /// Inputs from coordinates and speeds (e.g. the states of a CMC or RRA run): u̇ is the
    /// derivative of the natural quintic interpolating spline through u at the rows (OpenSim's
    /// GCVSpline of half order 3, error variance 0), which is what OpenSim's StaticOptimization
    /// computes from the same states.
    pub fn from_speeds(
        model: Model,
        q: Storage,
        u: Storage,
        external: ExternalLoads,
        options: &IaaArgs,
    ) -> Result<TrialInputs, Error> {
        let source = u.source.clone();
        let mut kinematics = Kinematics::from_storages(&model, q, Some(u), None, options.angles)?;
        let n = kinematics.n_frames();
        if n < 6 {
            return Err(InputError::new(
                "too-few-frames",
                format!("{n} frames are too few to differentiate the speeds (need at least 6)"),
            )
            .at(source)
            .into());
        }
        let nq = kinematics.u[0].len();
        let mut udot = vec![vec![0.0; nq]; n];
        for k in 0..nq {
            let y: Vec<f64> = kinematics.u.iter().map(|r| r[k]).collect();
            let (_, d1, _) = crate::signal::spline_derivatives(&kinematics.time, &y)
                .map_err(|e| InputError::new("bad-speeds", e).at(source.clone()))?;
            for (row, v) in udot.iter_mut().zip(d1) {
                row[k] = v;
            }
        }
        kinematics.udot = Some(udot);
        Self::assemble(
            model,
            kinematics,
            external,
            options,
            "q and u as given; u̇ the derivative of the natural quintic interpolating spline through u at the rows (as OpenSim's StaticOptimization)".into(),
        )
    }

    /// Inputs from coordinates only (e.g. inverse-kinematics output in degrees): q filtered at
    /// `options.filter_hz`, u and u̇ from a spline through it.
    pub fn from_positions(
        model: Model,
        q: Storage,
        external: ExternalLoads,
        options: &IaaArgs,
    ) -> Result<TrialInputs, Error> {
        let source = q.source.clone();
        let mut kinematics = Kinematics::from_storages(&model, q, None, None, options.angles)?;
        // (too few frames, irregular sampling: a property of the coordinates' table)
        let processing =
            kinematics
                .derive_rates(options.filter_hz)
                .map_err(|e| match e.location {
                    None => e.at(source),
                    Some(_) => e,
                })?;
        Self::assemble(model, kinematics, external, options, processing)
    }

    /// Locks, load splines on the kinematics' span, contact settings, warnings.
    fn assemble(
        model: Model,
        mut kinematics: Kinematics,
        external: ExternalLoads,
        options: &IaaArgs,
        processing: String,
    ) -> Result<TrialInputs, Error> {
        apply_locks(&model, &mut kinematics);
        let load_layout = LoadLayout::new(&model, &external)?;
        let settings = contact_settings(&model, &load_layout, options)?;
        let mut warnings: Vec<String> = model.warnings.clone();
        warnings.extend(kinematics.warnings.iter().cloned());
        Ok(TrialInputs {
            model,
            kinematics,
            load_layout,
            external,
            settings,
            warnings,
            processing,
        })
    }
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
                    .at("--forces")
                    .with_hint("pass the CMC/SO Actuation_force.sto, or use --joint-moments"),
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

/// Reads the files of an IAA problem.
pub fn read_problem(args: &IaaArgs) -> Result<IaaProblem, Error> {
    read_problem_with_forces(args).map(|(p, _)| p)
}

/// [`read_problem`], and the `forces` block of the answer when the forces were estimated by
/// static optimization (`estimate_forces`).
pub fn read_problem_with_forces(
    args: &IaaArgs,
) -> Result<(IaaProblem, Option<ForcesReport>), Error> {
    passive_needs_estimate(args)?;
    let inputs = read_inputs(args)?;
    let rows = select_rows(&inputs.kinematics, args.from, args.to, &args.times)?;
    let mut estimated = None;
    let forces =
        match (&args.forces, args.joint_moments, args.estimate_forces) {
            (Some(_), _, true) => return Err(InputError::new(
                "conflicting-forces",
                "actuator forces were given and also asked to be estimated by static optimization",
            )
            .at("--forces")
            .into()),
            (Some(p), false, false) => Some(Storage::read(p)?),
            (None, false, true) => {
                let e = crate::commands::static_optimization::estimated_forces_with(
                    &inputs,
                    &rows,
                    args.passive_fiber_force,
                )?;
                let storage = e.storage.clone();
                estimated = Some(e);
                Some(storage)
            }
            _ => None,
        };
    let cut = if args.times.is_empty() {
        interval_cut_warning(&inputs.kinematics, args.from, args.to, &rows)
    } else {
        None
    };
    let mut problem = problem_for_rows(&inputs, rows, forces.as_ref(), args.joint_moments)?;
    problem.warnings.extend(cut);
    let report = estimated.map(|e| {
        problem.warnings.extend(e.warnings);
        e.report
    });
    Ok((problem, report))
}

fn contact_settings(
    model: &Model,
    loads: &LoadLayout,
    args: &IaaArgs,
) -> Result<ContactSettings, Error> {
    let bodies: Vec<usize> = if args.contact_bodies.is_empty() {
        let mut b: Vec<usize> = Vec::new();
        for ch in &loads.targets {
            if !b.contains(&ch.body) {
                b.push(ch.body);
            }
        }
        b
    } else {
        args.contact_bodies
            .iter()
            .map(|name| {
                let body = model.body_index(name).ok_or_else(|| {
                    Error::from(InputError::new("unknown-contact-body", format!("contact body '{name}' is not a body of the model")).at("--contact-bodies").with_hint(format!("bodies: {}", model.body_list())))
                })?;
                if !loads.targets.iter().any(|c| c.body == body) && args.contact != ContactModel::None {
                    return Err(InputError::new("unknown-contact-body", format!("contact body '{name}' has no external load applied to it"))
                        .at("--contact-bodies")
                        .with_hint("each contact body needs an ExternalForce (its measured force decides when it is constrained and where)")
                        .into());
                }
                Ok(body)
            })
            .collect::<Result<_, Error>>()?
    };
    if !(args.force_threshold.is_finite() && args.force_threshold >= 0.0) {
        return Err(InputError::new(
            "bad-option",
            format!(
                "force threshold {} N must be a finite, non-negative number",
                args.force_threshold
            ),
        )
        .at("--force-threshold")
        .into());
    }
    Ok(ContactSettings {
        model: args.contact,
        bodies,
        rule: args.rule,
        force_threshold: args.force_threshold,
        friction_coefficient: 0.75,
        contact_radius: 0.01,
    })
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
    }
    Ok(((contributor_names(&sa), fa), (contributor_names(&sb), fb)))
}

/// The frames `0..n`, handed out one at a time to whichever thread asks next: frames differ
/// in cost (how many paths wrap, and how often their tangent points are refined), so fixed
/// shares would leave a thread idle while the other finishes.
struct FrameQueue {
    next: std::sync::atomic::AtomicUsize,
    n: usize,
}

impl FrameQueue {
    fn new(n: usize) -> Self {
        FrameQueue {
            next: std::sync::atomic::AtomicUsize::new(0),
            n,
        }
    }

    fn next(&self) -> Option<usize> {
        let i = self.next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        (i < self.n).then_some(i)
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
    solve: impl Fn(&FrameQueue) -> Result<T, FrameError> + Sync,
) -> Result<Vec<T>, Error> {
    let threads = threads.clamp(1, n.max(1));
    let queue = FrameQueue::new(n);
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
    let parts = in_threads(n, threads, |r| solve_range(problem, r))?;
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
    let parts = in_threads(n, threads, |r| solve_range_pair(a, b, r))?;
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

/// Reads, runs (on `threads` threads) and returns the run with its warnings.
pub fn run(args: &IaaArgs, threads: usize) -> Result<(IaaOutput, Vec<String>), Error> {
    let (problem, forces) = read_problem_with_forces(args)?;
    let run = run_problem_parallel(&problem, threads)?;
    let warnings = problem.warnings.clone();
    Ok((
        IaaOutput {
            problem,
            run,
            forces,
        },
        warnings,
    ))
}

/// `--passive-fiber-force` is an option of the static optimization that estimates the forces:
/// refused without `--forces static-optimization`.
pub fn passive_needs_estimate(args: &IaaArgs) -> Result<(), Error> {
    if args.passive_fiber_force && !args.estimate_forces {
        return Err(InputError::new(
            "passive-fiber-force-without-static-optimization",
            "--passive-fiber-force applies to the forces static optimization estimates, and they were not asked for",
        )
        .at("--passive-fiber-force")
        .with_hint("add --forces static-optimization, or leave --passive-fiber-force out (given forces are used as they are)")
        .into());
    }
    Ok(())
}
