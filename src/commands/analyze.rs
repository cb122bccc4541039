//! `gaitdecomp analyze`: induced positions over an interval (explicit, or from gait events),
//! by actuator and by net joint moment — JSON in the layout of the OpenSim-based
//! `induced_positions.json`, and a short summary for a person. The files are read here; the
//! analysis is [`crate::pipeline::analyze`].

use std::path::PathBuf;

use serde_json::Value;

use crate::analysis::groups::GroupOverrides;
use crate::commands::iaa::{read_inputs, IaaArgs};
use crate::error::{Error, InputError};
use crate::io::storage::Storage;
pub use crate::pipeline::analyze::{analyze, analyze_keeping, AnalyzeOutput, SeriesKept};
pub use crate::pipeline::options::{Interval, PositionsOptions};
use crate::pipeline::TrialInputs;

/// Inputs of `analyze`: the files, and the options.
#[derive(Debug, Clone, Default)]
pub struct AnalyzeArgs {
    pub iaa: IaaArgs,
    /// JSON: {"anatomical": {group: [base muscle names]}, "custom": {group: [contributors]}}.
    pub groups: Option<PathBuf>,
    pub options: PositionsOptions,
}

fn read_overrides(path: &Option<PathBuf>) -> Result<GroupOverrides, Error> {
    let Some(p) = path else {
        return Ok(GroupOverrides::default());
    };
    let text = std::fs::read_to_string(p).map_err(|e| {
        Error::from(
            InputError::new(
                "file-unreadable",
                format!("cannot read the groups file: {e}"),
            )
            .at(p.display().to_string()),
        )
    })?;
    let v: Value = serde_json::from_str(&text).map_err(|e| {
        Error::from(
            InputError::new(
                "invalid-groups",
                format!("the groups file is not valid JSON: {e}"),
            )
            .at(p.display().to_string()),
        )
    })?;
    let mut o = GroupOverrides::default();
    let obj = v.as_object().ok_or_else(|| {
        Error::from(
            InputError::new(
                "invalid-groups",
                "the groups file must be a JSON object with \"anatomical\" and/or \"custom\"",
            )
            .at(p.display().to_string()),
        )
    })?;
    for (key, target) in [("anatomical", &mut o.anatomical), ("custom", &mut o.custom)] {
        if let Some(m) = obj.get(key) {
            let m = m.as_object().ok_or_else(|| {
                Error::from(
                    InputError::new(
                        "invalid-groups",
                        format!("\"{key}\" must map group names to lists of names"),
                    )
                    .at(format!("{}: /{key}", p.display())),
                )
            })?;
            for (g, members) in m {
                let list = members
                    .as_array()
                    .and_then(|a| {
                        a.iter()
                            .map(|x| x.as_str().map(str::to_string))
                            .collect::<Option<Vec<_>>>()
                    })
                    .ok_or_else(|| {
                        Error::from(
                            InputError::new(
                                "invalid-groups",
                                format!("group \"{g}\" must be a list of names"),
                            )
                            .at(format!("{}: /{key}/{g}", p.display())),
                        )
                    })?;
                target.insert(g.clone(), list);
            }
        }
    }
    for k in obj.keys() {
        if k != "anatomical" && k != "custom" {
            return Err(InputError::new(
                "invalid-groups",
                format!("unknown key \"{k}\" in the groups file"),
            )
            .at(p.display().to_string())
            .with_hint("use \"anatomical\" and/or \"custom\"")
            .into());
        }
    }
    Ok(o)
}

/// Reads the files of `args` and runs the analysis.
pub fn run(args: &AnalyzeArgs) -> Result<AnalyzeOutput, Error> {
    run_keeping_inputs(args, SeriesKept::of(&args.options)).map(|(out, _)| out)
}

/// The same with the series `kept` (not `args.options.time_series`), and the inputs it read
/// (the HTML report reads the model's name and conventions).
pub fn run_keeping_inputs(
    args: &AnalyzeArgs,
    kept: SeriesKept,
) -> Result<(AnalyzeOutput, TrialInputs), Error> {
    let inputs = read_inputs(&args.iaa)?;
    let overrides = read_overrides(&args.groups)?;
    let forces = match &args.iaa.forces {
        Some(p) => Some(Storage::read(p)?),
        None => None,
    };
    let out = analyze_keeping(
        &inputs,
        forces.as_ref(),
        &overrides,
        &args.iaa.options,
        &args.options,
        kept,
    )?;
    Ok((out, inputs))
}
