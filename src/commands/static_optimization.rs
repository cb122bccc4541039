//! `gaitdecomp static-optimization`: OpenSim's Static Optimization on a trial (muscle
//! activations and forces from the motion and the ground reaction), JSON on stdout in the
//! layout of ../shared/reference/*/static_optimization.json; optionally the `_activation.sto`
//! and `_force.sto` files OpenSim writes.

use std::path::PathBuf;

use serde::Serialize;
use serde_json::Value;

use crate::analysis::static_optimization::{Bound, SoFrame, StaticOptimizer};
use crate::commands::evaluate::load_model;
use crate::commands::iaa::{read_inputs, select_rows, IaaArgs, IaaOptions, TrialInputs};
use crate::dynamics::{self, Data};
use crate::error::{Error, Field, InputError};
use crate::io::external_loads::ExternalLoads;
use crate::io::storage::Storage;
use crate::model::Model;
use crate::report::static_optimization::{ForcesReport, ForcesSummary, StaticOptimizationDocument};
use crate::trial::angle_units::AngleUnit;
use crate::trial::LoadSplines;

/// The inputs of a static optimization.
#[derive(Debug, Clone, Default)]
pub struct StaticOptimizationArgs {
    pub model: PathBuf,
    pub actuators: Option<PathBuf>,
    pub kinematics: PathBuf,
    pub speeds: Option<PathBuf>,
    pub accelerations: Option<PathBuf>,
    /// When u and u̇ are derived from q: the low-pass cutoff (Hz), None: no filter.
    pub filter_hz: Option<f64>,
    pub external_loads: PathBuf,
    pub from: Option<f64>,
    pub to: Option<f64>,
    pub times: Vec<f64>,
    pub angles: Option<AngleUnit>,
    /// Also write `<trial>_StaticOptimization_activation.sto` and `_force.sto` here.
    pub sto: Option<PathBuf>,
    /// The objective's exponent p (Σ|x|^p); None: 2, OpenSim's default (the exact QP).
    pub activation_exponent: Option<f64>,
    /// Include each muscle's elastic passive fiber force (rigid tendon) as a known force
    /// (beyond OpenSim; off by default): `force` is then a·Fmax + F_passive.
    pub passive_fiber_force: bool,
}

/// One solved frame and the row it was solved at.
pub struct SolvedFrame {
    pub row: usize,
    pub frame: SoFrame,
}

/// A static optimization over chosen rows of a trial.
pub struct StaticOptimizationRun {
    pub inputs: TrialInputs,
    pub actuators: Vec<usize>,
    pub frames: Vec<SolvedFrame>,
    /// The objective's exponent p (Σ|x|^p).
    pub activation_exponent: f64,
    /// Whether the muscles' passive fiber forces were included.
    pub passive_fiber_force: bool,
}

/// Reads the inputs: q and u as given with u̇ from the spline of u (OpenSim's own), or q, u
/// and u̇ as given, or u and u̇ derived from q as the other analyses derive them.
pub fn read(args: &StaticOptimizationArgs) -> Result<TrialInputs, Error> {
    let iaa = IaaArgs {
        model: args.model.clone(),
        actuators: args.actuators.clone(),
        kinematics: args.kinematics.clone(),
        speeds: args.speeds.clone(),
        accelerations: args.accelerations.clone(),
        external_loads: args.external_loads.clone(),
        options: IaaOptions {
            filter_hz: args.filter_hz,
            angles: args.angles,
            ..IaaOptions::default()
        },
        ..IaaArgs::default()
    };
    match (&args.speeds, &args.accelerations) {
        (Some(u), None) => {
            let model = load_model(&args.model, args.actuators.as_deref())?;
            let q = Storage::read(&args.kinematics)?;
            let external = ExternalLoads::read(&args.external_loads)?;
            TrialInputs::from_speeds(model, q, Storage::read(u)?, external, &iaa.options)
        }
        (None, Some(_)) => Err(InputError::new(
            "missing-input",
            "accelerations were given without speeds",
        )
        .at_field(Field::Speeds)
        .with_hint("give the speeds too (u̇ is then used as given), or only the speeds (u̇ from their spline, as OpenSim), or neither (both derived from q)")
        .into()),
        _ => read_inputs(&iaa),
    }
}

/// Solves the rows of `inputs` chosen by `from`/`to`/`times`.
pub fn solve(
    inputs: TrialInputs,
    from: Option<f64>,
    to: Option<f64>,
    times: &[f64],
) -> Result<StaticOptimizationRun, Error> {
    solve_with_exponent(inputs, from, to, times, 2.0)
}

/// [`solve`] with the objective Σ|x|^p (`p` = 2: OpenSim's default, the exact QP).
pub fn solve_with_exponent(
    inputs: TrialInputs,
    from: Option<f64>,
    to: Option<f64>,
    times: &[f64],
    p: f64,
) -> Result<StaticOptimizationRun, Error> {
    solve_with_options(inputs, from, to, times, p, false)
}

/// [`solve_with_exponent`], with the muscles' passive fiber forces as known forces when
/// `passive` is true.
pub fn solve_with_options(
    inputs: TrialInputs,
    from: Option<f64>,
    to: Option<f64>,
    times: &[f64],
    p: f64,
    passive: bool,
) -> Result<StaticOptimizationRun, Error> {
    let rows = select_rows(&inputs.kinematics, from, to, times)?;
    let (actuators, frames) = solve_rows_with_options(&inputs, &rows, p, passive)?;
    Ok(StaticOptimizationRun {
        inputs,
        actuators,
        frames,
        activation_exponent: p,
        passive_fiber_force: passive,
    })
}

/// Solves the kinematics rows `rows` of `inputs` (in order): the optimized actuators (indices
/// into the model's forces) and each row's frame.
pub fn solve_rows(
    inputs: &TrialInputs,
    rows: &[usize],
) -> Result<(Vec<usize>, Vec<SolvedFrame>), Error> {
    solve_rows_with_exponent(inputs, rows, 2.0)
}

/// [`solve_rows`] with the objective Σ|x|^p.
pub fn solve_rows_with_exponent(
    inputs: &TrialInputs,
    rows: &[usize],
    p: f64,
) -> Result<(Vec<usize>, Vec<SolvedFrame>), Error> {
    solve_rows_with_options(inputs, rows, p, false)
}

/// [`solve_rows_with_exponent`], with the muscles' passive fiber forces as known forces when
/// `passive` is true.
pub fn solve_rows_with_options(
    inputs: &TrialInputs,
    rows: &[usize],
    p: f64,
    passive: bool,
) -> Result<(Vec<usize>, Vec<SolvedFrame>), Error> {
    let kin = &inputs.kinematics;
    let span = [kin.time[rows[0]], kin.time[rows[rows.len() - 1]]];
    let loads = LoadSplines::fit(&inputs.model, &inputs.external, span)?;
    let udot = kin
        .udot
        .as_ref()
        .expect("static optimization inputs have u̇");
    let mut optimizer = StaticOptimizer::new(&inputs.model)?
        .with_activation_exponent(p)
        .map_err(|e| e.at_field(Field::ActivationExponent))?
        .with_passive_fiber_force(passive)?;
    let mut poses = Data::new(&inputs.model);
    let (mut applied, mut norms) = (Vec::new(), Vec::new());
    let mut frames = Vec::with_capacity(rows.len());
    for &r in rows {
        let t = kin.time[r];
        dynamics::update_positions(&inputs.model, &mut poses, &kin.q[r]);
        loads.evaluate(t, &poses, &mut applied, &mut norms);
        let frame = optimizer
            .solve(&kin.q[r], &kin.u[r], &udot[r], &applied, t)
            .map_err(|e| e.at(format!("kinematics row {r} (t = {t} s)")))?;
        frames.push(SolvedFrame { row: r, frame });
    }
    Ok((optimizer.actuators().to_vec(), frames))
}

/// Forces estimated by static optimization for an analysis: what `--forces` would read from
/// a file, and what the answer says about how they were found.
pub struct EstimatedForces {
    /// The forces by actuator name at the rows' times (N; N·m).
    pub storage: Storage,
    /// The `forces` block of the answer: method, convergence, the reserves' share, the
    /// activations and forces per frame.
    pub report: ForcesReport,
    pub warnings: Vec<String>,
    /// Of `report`, what the analyses' summaries quote: frames solved, of them at a verified
    /// optimum, and the reserves' largest share of the joint moments.
    pub frames: usize,
    pub optimal_frames: usize,
    pub reserve_share_max: f64,
}

/// Runs static optimization at `rows` of `inputs` and returns its forces for an analysis of
/// the same rows (the same q, u, u̇: the forces close the equations of motion the analysis
/// solves, so the decomposition still adds up).
pub fn estimated_forces(inputs: &TrialInputs, rows: &[usize]) -> Result<EstimatedForces, Error> {
    estimated_forces_with(inputs, rows, false)
}

/// [`estimated_forces`], with the muscles' passive fiber forces as known forces when
/// `passive` is true (`--passive-fiber-force`): the forces are then a·Fmax + F_PE.
pub fn estimated_forces_with(
    inputs: &TrialInputs,
    rows: &[usize],
    passive: bool,
) -> Result<EstimatedForces, Error> {
    let (actuators, frames) = solve_rows_with_options(inputs, rows, 2.0, passive)?;
    let m = &inputs.model;
    let kin = &inputs.kinematics;
    // Forces that do not close the equations of motion would make every contribution wrong.
    if let Some(bad) = frames.iter().find(|f| {
        let eom = f.frame.eom_residual_relative();
        eom.is_nan() || eom > 1e-6
    }) {
        let t = kin.time[bad.row];
        let why = bad.frame.solution.note.clone().unwrap_or_else(|| {
            format!(
                "the solver ended {}",
                bad.frame.solution.interior_point_status
            )
        });
        return Err(InputError::new(
            "static-optimization-infeasible",
            format!("static optimization cannot meet the equations of motion at t = {t} s: {why}"),
        )
        .at(format!("kinematics row {} (t = {t} s)", bad.row))
        .with_hint(
            crate::error::Hint::new()
                .text("add the trial's reserve and residual actuators (")
                .field(Field::Actuators)
                .text(", e.g. the CMC actuator file), or give the forces"),
        )
        .into());
    }
    let names: Vec<String> = actuators
        .iter()
        .map(|&i| m.forces[i].name.clone())
        .collect();
    let time: Vec<f64> = frames.iter().map(|f| kin.time[f.row]).collect();
    let columns: Vec<Vec<f64>> = (0..actuators.len())
        .map(|j| frames.iter().map(|f| f.frame.force[j]).collect())
        .collect();
    let storage = Storage::from_columns(
        "<static optimization>",
        names.clone(),
        time.clone(),
        columns,
    )
    .map_err(Error::from)?;
    // The reserves' and residuals' share of the required generalized forces: per frame,
    // Σ_k |τ_required,k − τ_muscles,k| / Σ_k |τ_required,k| over the coordinates.
    let share: Vec<f64> = frames
        .iter()
        .map(|f| {
            let total: f64 = f.frame.tau_required.iter().map(|v| v.abs()).sum();
            let rest: f64 = f
                .frame
                .tau_required
                .iter()
                .zip(&f.frame.muscle_generalized_force)
                .map(|(t, mu)| (t - mu).abs())
                .sum();
            if total > 0.0 {
                rest / total
            } else {
                0.0
            }
        })
        .collect();
    let optimal = frames.iter().filter(|f| f.frame.solution.optimal).count();
    let eom = frames
        .iter()
        .map(|f| f.frame.eom_residual_relative())
        .fold(0.0, f64::max);
    let limits = limits(m, &actuators, &frames, &kin.time);
    let mut warnings = limits.warnings();
    if optimal < frames.len() {
        warnings.push(format!(
            "static optimization: {} of {} frames were not solved to a verified optimum (forces.frames_not_optimal)",
            frames.len() - optimal,
            frames.len()
        ));
    }
    let max_share = share.iter().copied().fold(0.0, f64::max);
    if max_share > 0.1 {
        warnings.push(format!(
            "static optimization: the reserves and residuals carry up to {:.0} % of the required joint moments (forces.reserve_share): the muscles alone cannot produce this motion as modelled there",
            100.0 * max_share
        ));
    }
    let not_optimal: Vec<f64> = frames
        .iter()
        .filter(|f| !f.frame.solution.optimal)
        .map(|f| kin.time[f.row])
        .collect();
    let report = ForcesReport::new(
        ForcesSummary {
            passive_fiber_force: passive,
            optimal_frames: optimal,
            frames_not_optimal_time_s: not_optimal,
            eom_residual_max_relative: eom,
            reserve_share: share,
            limits,
            actuators: names,
            time_s: time,
        },
        &frames,
    );
    Ok(EstimatedForces {
        storage,
        report,
        warnings,
        frames: frames.len(),
        optimal_frames: optimal,
        reserve_share_max: max_share,
    })
}

/// Reads and solves (and writes the .sto files when asked): the run, whose
/// [`StaticOptimizationRun::document`] is the answer, and the warnings.
pub fn run(args: &StaticOptimizationArgs) -> Result<(StaticOptimizationRun, Vec<String>), Error> {
    let inputs = read(args)?;
    let run = solve_with_options(
        inputs,
        args.from,
        args.to,
        &args.times,
        args.activation_exponent.unwrap_or(2.0),
        args.passive_fiber_force,
    )?;
    let mut warnings = run.inputs.warnings.clone();
    let not_optimal = run
        .frames
        .iter()
        .filter(|f| !f.frame.solution.optimal)
        .count();
    if not_optimal > 0 {
        warnings.push(format!(
            "{not_optimal} of {} frames were not solved to a verified optimum (see frames[].convergence)",
            run.frames.len()
        ));
    }
    warnings.extend(
        limits(
            &run.inputs.model,
            &run.actuators,
            &run.frames,
            &run.inputs.kinematics.time,
        )
        .warnings(),
    );
    if let Some(dir) = &args.sto {
        write_sto(&run, dir, &trial_name(&args.kinematics))?;
    }
    Ok((run, warnings))
}

fn trial_name(kinematics: &std::path::Path) -> String {
    let stem = kinematics
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("trial");
    let stem = stem
        .strip_suffix("_Kinematics_q")
        .or_else(|| stem.strip_suffix("_ik"))
        .unwrap_or(stem);
    stem.to_string()
}

impl StaticOptimizationRun {
    /// The JSON document (layout of the OpenSim reference `static_optimization.json`).
    pub fn document(&self) -> StaticOptimizationDocument<'_> {
        StaticOptimizationDocument::new(self)
    }

    /// The document as a `serde_json::Value`, for callers that index it by name (tests, tools);
    /// the CLI writes the typed document directly.
    pub fn document_value(&self) -> Value {
        serde_json::to_value(self.document()).unwrap_or(Value::Null)
    }
}

/// OpenSim's `<trial>_StaticOptimization_activation.sto` and `_force.sto` (one column per
/// actuator, in order; `inDegrees=no`).
fn write_sto(run: &StaticOptimizationRun, dir: &std::path::Path, trial: &str) -> Result<(), Error> {
    std::fs::create_dir_all(dir).map_err(|e| {
        Error::from(
            InputError::new(
                "cannot-write",
                format!("cannot create {}: {e}", dir.display()),
            )
            .at_field(Field::StoFolder),
        )
    })?;
    let m = &run.inputs.model;
    let names: Vec<&str> = run
        .actuators
        .iter()
        .map(|&i| m.forces[i].name.as_str())
        .collect();
    for (suffix, pick) in [
        (
            "activation",
            (|f: &SoFrame| f.activation.clone()) as fn(&SoFrame) -> Vec<f64>,
        ),
        ("force", |f: &SoFrame| f.force.clone()),
    ] {
        let name = format!("{trial}_StaticOptimization_{suffix}");
        let mut text = format!(
            "{name}\nversion=1\nnRows={}\nnColumns={}\ninDegrees=no\nendheader\ntime\t{}\n",
            run.frames.len(),
            names.len() + 1,
            names.join("\t")
        );
        for sf in &run.frames {
            let values: Vec<String> = pick(&sf.frame).iter().map(|v| format!("{v:e}")).collect();
            text += &format!(
                "{:e}\t{}\n",
                run.inputs.kinematics.time[sf.row],
                values.join("\t")
            );
        }
        let path = dir.join(format!("{name}.sto"));
        std::fs::write(&path, text).map_err(|e| {
            Error::from(
                InputError::new(
                    "cannot-write",
                    format!("cannot write {}: {e}", path.display()),
                )
                .at_field(Field::StoFolder),
            )
        })?;
    }
    Ok(())
}

/// Where the optimum was held by a limit rather than chosen: actuators other than muscles at
/// a finite bound of their control range (a reserve at its bound: the joint moments it could
/// not carry went to the muscles, or cannot be met), muscles at full activation (their force
/// capacity, not the cost, set their force), and muscles that can produce no force at all
/// (force capacity zero: fiber at its minimum length, or shortening at its maximum speed).
/// Each as `name (frames, t = first–last s)`, in ForceSet order; also in the answer's
/// `forces.limits`.
#[derive(Debug, Clone, Serialize)]
pub struct Limits {
    pub actuators_at_bounds: Vec<String>,
    pub muscles_at_full_activation: Vec<String>,
    pub muscles_without_capacity: Vec<String>,
}

pub fn limits(model: &Model, actuators: &[usize], frames: &[SolvedFrame], time: &[f64]) -> Limits {
    let describe = |j: usize, hit: &dyn Fn(&SolvedFrame) -> bool| -> Option<String> {
        let at: Vec<f64> = frames
            .iter()
            .filter(|f| hit(f))
            .map(|f| time[f.row])
            .collect();
        let (first, last) = (seconds(*at.first()?), seconds(*at.last()?));
        let name = &model.forces[actuators[j]].name;
        Some(if at.len() == 1 {
            format!("{name} (1 frame, t = {first} s)")
        } else {
            format!("{name} ({} frames, t = {first}–{last} s)", at.len())
        })
    };
    let mut out = Limits {
        actuators_at_bounds: vec![],
        muscles_at_full_activation: vec![],
        muscles_without_capacity: vec![],
    };
    for (j, &i) in actuators.iter().enumerate() {
        let f = &model.forces[i];
        if f.force.is_muscle() {
            out.muscles_at_full_activation
                .extend(describe(j, &|s| s.frame.solution.bound[j] == Bound::Upper));
            out.muscles_without_capacity
                .extend(describe(j, &|s| s.frame.max_force[j] == 0.0));
        } else if f.control_range.iter().all(|b| b.is_finite()) {
            out.actuators_at_bounds
                .extend(describe(j, &|s| s.frame.solution.bound[j] != Bound::Free));
        }
    }
    out
}

impl Limits {
    pub fn warnings(&self) -> Vec<String> {
        let mut w = Vec::new();
        if !self.actuators_at_bounds.is_empty() {
            w.push(format!(
                "static optimization: actuators at a bound of their control range (min_control/max_control), so the optimum was limited there: {} (forces.limits)",
                cut_list(&self.actuators_at_bounds)
            ));
        }
        if !self.muscles_without_capacity.is_empty() {
            w.push(format!(
                "static optimization: muscles that cannot produce force at some frames (force capacity 0: fiber at its minimum length, or shortening at its maximum contraction velocity), left at their minimum activation there: {} (forces.limits)",
                cut_list(&self.muscles_without_capacity)
            ));
        }
        w
    }
}

/// A time for a message: to the microsecond, without trailing zeros (0.013, not
/// 0.013000000000000001).
fn seconds(t: f64) -> String {
    let s = format!("{t:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s.is_empty() || s == "-" {
        "0".into()
    } else {
        s.into()
    }
}

/// The first few items of a list, and how many more.
fn cut_list(items: &[String]) -> String {
    let shown = items.iter().take(5).cloned().collect::<Vec<_>>().join("; ");
    if items.len() > 5 {
        format!("{shown}; and {} more", items.len() - 5)
    } else {
        shown
    }
}
