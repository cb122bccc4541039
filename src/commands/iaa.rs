//! `gaitdecomp iaa`: induced accelerations per frame, in the layout of OpenSim-generated
//! reference files (`iaa.json`; `iaa_joint_moments.json` with `--joint-moments`). The files
//! are read here; the analysis is [`crate::pipeline::iaa`].

use std::path::PathBuf;

use crate::commands::evaluate::load_model;
use crate::error::{Error, Field, InputError};
use crate::io::external_loads::ExternalLoads;
use crate::io::storage::Storage;
pub use crate::pipeline::iaa::{
    inverse_dynamics_with_loads, joint_moment_model, problem_for_rows, problem_sharing_loads,
    run_problem, run_problem_parallel, run_problems_parallel, select_rows, IaaDocument, IaaOutput,
    IaaProblem, IaaRun,
};
pub use crate::pipeline::options::IaaOptions;
pub use crate::pipeline::TrialInputs;
use crate::report::static_optimization::ForcesReport;

/// Inputs of `iaa`: the files, and the options.
#[derive(Debug, Clone, Default)]
pub struct IaaArgs {
    pub model: PathBuf,
    pub actuators: Option<PathBuf>,
    pub kinematics: PathBuf,
    /// Speeds and accelerations; when both are absent they are derived from q (IK output),
    /// low-pass filtered at `options.filter_hz`.
    pub speeds: Option<PathBuf>,
    pub accelerations: Option<PathBuf>,
    /// Actuator forces by name; required unless `options.joint_moments` or
    /// `options.estimate_forces`.
    pub forces: Option<PathBuf>,
    pub external_loads: PathBuf,
    pub options: IaaOptions,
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
            &args.options,
        ),
        (None, None) => TrialInputs::from_positions(model, q, external, &args.options),
        _ => Err(InputError::new(
            "missing-input",
            "give both speeds and accelerations, or neither (then they are derived from q)",
        )
        .at_field(Field::SpeedsAndAccelerations)
        .into()),
    }
}

/// Reads the files of an IAA problem.
pub fn read_problem(args: &IaaArgs) -> Result<IaaProblem, Error> {
    read_problem_with_forces(args).map(|(p, _)| p)
}

/// [`read_problem`], and the `forces` block of the answer when the forces were estimated by
/// static optimization (`options.estimate_forces`).
pub fn read_problem_with_forces(
    args: &IaaArgs,
) -> Result<(IaaProblem, Option<ForcesReport>), Error> {
    args.options.check_forces()?;
    let inputs = read_inputs(args)?;
    // (given forces are not read in joint-moment mode: they would not be used)
    let forces = match &args.forces {
        Some(p) if !args.options.joint_moments => Some(Storage::read(p)?),
        _ => None,
    };
    crate::pipeline::iaa::iaa_problem(&inputs, forces.as_ref(), &args.options)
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
