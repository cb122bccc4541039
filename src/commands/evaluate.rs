//! `gaitdecomp evaluate`: model primitives at kinematics rows, in the reference layout.

use std::path::{Path, PathBuf};

use serde_json::{json, Map, Value};

use crate::error::{Error, InputError};
use crate::io::storage::Storage;
use crate::model::Model;
use crate::report::primitives::{Evaluator, FrameInput};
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

pub fn run(args: &EvaluateArgs) -> Result<(Value, Vec<String>), Error> {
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
    let mut doc = Map::new();
    doc.insert(
        "generator".into(),
        json!({"software": "gaitdecomp", "version": env!("CARGO_PKG_VERSION"), "command": "evaluate"}),
    );
    doc.insert("model_file".into(), json!(args.model.display().to_string()));
    let header = ev.header();
    doc.insert("model_name".into(), header["model_name"].clone());
    let mut kf = Map::new();
    kf.insert("q".into(), json!(args.kinematics.display().to_string()));
    if let Some(p) = &args.speeds {
        kf.insert("u".into(), json!(p.display().to_string()));
    }
    if let Some(p) = &args.accelerations {
        kf.insert("udot".into(), json!(p.display().to_string()));
    }
    doc.insert("kinematics_files".into(), Value::Object(kf));
    doc.insert(
        "angle_unit_of_files".into(),
        json!({"unit": kin.angle_unit.unit.as_str(), "decided_by": format!("{:?}", kin.angle_unit.source).to_lowercase()}),
    );
    for (k, v) in header {
        if k != "model_name" {
            doc.insert(k, v);
        }
    }
    let frames: Vec<Value> = rows
        .iter()
        .enumerate()
        .map(|(i, &r)| {
            let tags = if args.times.is_empty() {
                vec![]
            } else {
                vec![json!({"tag": "requested", "requested_time_s": args.times[i], "frame_minus_requested_s": kin.time[r] - args.times[i]})]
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
    doc.insert("frames".into(), Value::Array(frames));
    let mut warnings = m.warnings.clone();
    warnings.extend(kin.warnings.iter().cloned());
    doc.insert("warnings".into(), json!(warnings));
    Ok((Value::Object(doc), warnings))
}
