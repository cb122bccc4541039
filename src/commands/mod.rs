//! The CLI's commands as library functions: files in, JSON out (the binary only parses flags).

pub mod analyze;
pub mod bench;
pub mod evaluate;
pub mod iaa;
pub mod names;
pub mod static_optimization;

use crate::error::Error;
use crate::model::{self, Model, ModelErrorKind};

/// Adds an actuator file to a model (see [`model::add_actuator_file`]); a reference to a
/// coordinate, body or frame the model lacks is reported as what it most likely is: a model that
/// is not the trial's. `model_source` and `actuator_source` name the files in the message.
pub fn add_actuators(
    m: &mut Model,
    text: &str,
    model_source: &str,
    actuator_source: &str,
) -> Result<(), Error> {
    model::add_actuator_file(m, text).map_err(|mut e| {
        if e.kind == ModelErrorKind::MissingReference {
            let what = e.message.clone();
            e.message = format!(
                "the actuator file refers to something model {model_source} does not have \
                 ({what}): is this the model of this trial?"
            );
            e.hint = Some(format!(
                "an actuator file (CMC/RRA) is written for one model: pass the model the trial \
                 was made with, or the actuator file of model {model_source}"
            ));
        }
        Error::model(actuator_source, e)
    })
}
