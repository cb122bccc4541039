//! Model loading: OpenSim `.osim` documents into an immutable, validated [`Model`].

pub mod constraint;
pub mod error;
pub mod force;
pub mod function;
pub mod load;
pub mod multivariate;
pub mod path;
pub mod types;
pub mod wrap;
pub mod xml;

pub use error::{ModelError, ModelErrorKind};
pub use force::Force;
pub use function::Function;
pub use load::{add_actuator_file, parse_osim};
pub use types::{Body, Coordinate, ForceElement, Joint, Mobilizer, Model, MotionType, Transform};

impl Model {
    /// Reads an `.osim` file.
    pub fn from_osim_file(path: &std::path::Path) -> Result<Model, ModelError> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            ModelError::new(
                ModelErrorKind::Xml,
                format!("cannot read {}: {e}", path.display()),
            )
        })?;
        parse_osim(&text)
    }
}
