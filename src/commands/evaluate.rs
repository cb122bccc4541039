//! `gaitdecomp evaluate`: model primitives at kinematics rows, in the reference layout.

use std::path::{Path, PathBuf};

use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;

use crate::error::{Error, InputError};
use crate::io::storage::Storage;
use crate::model::Model;
use crate::report::json::{Pairs, Seq};
use crate::report::primitives::{
    Evaluator, FrameInput, FramePrimitives, FrameView, Header, Names, Tag,
};
use crate::trial::angle_units::AngleUnit;
use crate::trial::Kinematics;

/// Inputs of `evaluate`.
#[derive(Debug, Clone, Default)]
pub struct EvaluateArgs {
    pub model: PathBuf,
    pub kinematics: PathBuf,
    pub speeds: Option<PathBuf>,
    pub accelerations: Option<PathBuf>,
    pub actuators: Option<PathBuf>,
    /// Evaluate the rows nearest these times (s); all rows when empty.
    pub times: Vec<f64>,
    pub angles: Option<AngleUnit>,
}

/// Reads a model file and optional actuator file.
pub fn load_model(path: &Path, actuators: Option<&Path>) -> Result<Model, Error> {
    let name = path.display().to_string();
    let mut m = Model::from_osim_file(path).map_err(|e| Error::model(&name, e))?;
    if let Some(a) = actuators {
        let an = a.display().to_string();
        let text = std::fs::read_to_string(a).map_err(|e| {
            Error::from(
                InputError::new(
                    "file-unreadable",
                    format!("cannot read the actuator file: {e}"),
                )
                .at(an.clone()),
            )
        })?;
        super::add_actuators(&mut m, &text, &path.display().to_string(), &an)?;
    }
    Ok(m)
}

/// The `evaluate` document: the model, its primitives at the chosen rows, and where they came
/// from (serialize it).
pub struct EvaluateOutput {
    model: Model,
    model_file: String,
    /// ("q" | "u" | "udot", file)
    kinematics_files: Vec<(&'static str, String)>,
    angle_unit: &'static str,
    angle_unit_decided_by: String,
    frames: Vec<FramePrimitives>,
    warnings: Vec<String>,
}

#[derive(Serialize)]
struct Generator {
    software: &'static str,
    version: &'static str,
    command: &'static str,
}

#[derive(Serialize)]
struct AngleUnitOfFiles<'a> {
    unit: &'a str,
    decided_by: &'a str,
}

impl Serialize for EvaluateOutput {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let m = &self.model;
        let header = Header(m);
        let names = Names::new(m);
        let mut doc = s.serialize_map(None)?;
        doc.serialize_entry(
            "generator",
            &Generator {
                software: "gaitdecomp",
                version: env!("CARGO_PKG_VERSION"),
                command: "evaluate",
            },
        )?;
        doc.serialize_entry("model_file", &self.model_file)?;
        doc.serialize_entry("model_name", header.model_name())?;
        doc.serialize_entry("kinematics_files", &Pairs(&self.kinematics_files))?;
        doc.serialize_entry(
            "angle_unit_of_files",
            &AngleUnitOfFiles {
                unit: self.angle_unit,
                decided_by: &self.angle_unit_decided_by,
            },
        )?;
        header.write_entries(&mut doc)?;
        doc.serialize_entry(
            "frames",
            &Seq {
                len: self.frames.len(),
                item: |i: usize| FrameView {
                    model: m,
                    names: &names,
                    frame: &self.frames[i],
                },
            },
        )?;
        doc.serialize_entry("warnings", &self.warnings)?;
        doc.end()
    }
}

/// Reads the files, evaluates the rows and returns the document with its warnings.
pub fn run(args: &EvaluateArgs) -> Result<(EvaluateOutput, Vec<String>), Error> {
    let m = load_model(&args.model, args.actuators.as_deref())?;
    let q = Storage::read(&args.kinematics)?;
    let u = args.speeds.as_deref().map(Storage::read).transpose()?;
    let ud = args
        .accelerations
        .as_deref()
        .map(Storage::read)
        .transpose()?;
    let kin = Kinematics::from_storages(&m, q, u, ud, args.angles)?;
    let rows: Vec<usize> = if args.times.is_empty() {
        (0..kin.n_frames()).collect()
    } else {
        kin.rows_nearest(&args.times)?
    };

    let mut ev = Evaluator::new(&m);
    let frames: Vec<FramePrimitives> = rows
        .iter()
        .enumerate()
        .map(|(i, &r)| {
            let tags = if args.times.is_empty() {
                vec![]
            } else {
                vec![Tag {
                    tag: "requested",
                    requested_time_s: args.times[i],
                    frame_minus_requested_s: kin.time[r] - args.times[i],
                }]
            };
            ev.frame(&FrameInput {
                kinematics_row: r,
                time_s: kin.time[r],
                tags,
                q: &kin.q[r],
                u: &kin.u[r],
                udot: kin.udot.as_ref().map(|a| a[r].as_slice()),
            })
        })
        .collect();
    let mut kinematics_files = vec![("q", args.kinematics.display().to_string())];
    if let Some(p) = &args.speeds {
        kinematics_files.push(("u", p.display().to_string()));
    }
    if let Some(p) = &args.accelerations {
        kinematics_files.push(("udot", p.display().to_string()));
    }
    let mut warnings = m.warnings.clone();
    warnings.extend(kin.warnings.iter().cloned());
    Ok((
        EvaluateOutput {
            model_file: args.model.display().to_string(),
            kinematics_files,
            angle_unit: kin.angle_unit.unit.as_str(),
            angle_unit_decided_by: format!("{:?}", kin.angle_unit.source).to_lowercase(),
            frames,
            warnings: warnings.clone(),
            model: m,
        },
        warnings,
    ))
}
