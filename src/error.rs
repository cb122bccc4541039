//! The library's one error type. Every variant says what is wrong, where, and how to fix it;
//! the CLI prints it, the service maps each kind to an HTTP problem in one place.

use std::fmt;

use crate::io::external_loads::ExternalLoadsError;
use crate::io::storage::StorageError;
use crate::model::ModelError;

pub use crate::pipeline::field::{Field, Hint, Names, Setting};

/// A problem with the inputs of an analysis that is not tied to one file's syntax: a coordinate
/// missing from the kinematics, grids that do not match, a time outside the data, ...
#[derive(Debug, Clone, PartialEq)]
pub struct InputError {
    /// Stable machine-readable kind, e.g. `missing-coordinate`, `time-out-of-range`.
    pub kind: &'static str,
    pub message: String,
    /// Where, in the inputs' sources: a file, column or JSON pointer.
    pub location: Option<String>,
    /// Where, among the analysis' options: each surface names it its own way (a CLI flag, a
    /// JSON field); see [`Names`].
    pub field: Option<Field>,
    /// How to fix it; may name options ([`Setting`]), named per surface too.
    pub hint: Option<Hint>,
}

impl InputError {
    pub fn new(kind: &'static str, message: impl Into<String>) -> Self {
        InputError {
            kind,
            message: message.into(),
            location: None,
            field: None,
            hint: None,
        }
    }

    /// Located in a source (a file, a column, a JSON pointer).
    pub fn at(mut self, location: impl Into<String>) -> Self {
        self.location = Some(location.into());
        self
    }

    /// Located at an option of the analysis.
    pub fn at_field(mut self, field: Field) -> Self {
        self.field = Some(field);
        self
    }

    pub fn with_hint(mut self, hint: impl Into<Hint>) -> Self {
        self.hint = Some(hint.into());
        self
    }

    /// The error as one line, its options named by `names`.
    pub fn render(&self, names: &dyn Names) -> String {
        let mut out = String::new();
        if let Some(l) = &self.location {
            out += &format!("{l}: ");
        } else if let Some(field) = self.field {
            out += &format!("{}: ", names.field(field));
        }
        out += &self.message;
        if let Some(h) = &self.hint {
            out += &format!(" ({})", h.render(names));
        }
        out
    }
}

/// The command line's wording (the library's errors print as the CLI writes them; the service
/// renders them with its own [`Names`]).
impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.render(&crate::commands::names::CliNames))
    }
}

impl std::error::Error for InputError {}

/// Any error of the library.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// The model file (or an actuator file) is malformed or unsupported.
    Model {
        source_name: String,
        error: Box<ModelError>,
    },
    /// A storage or ExternalLoads file is malformed.
    Storage(Box<StorageError>),
    /// An ExternalLoads file (or its data) is malformed.
    ExternalLoads(Box<ExternalLoadsError>),
    /// The inputs do not fit together (or do not fit the model).
    Input(Box<InputError>),
}

impl Error {
    pub fn model(source_name: impl Into<String>, error: ModelError) -> Self {
        Error::Model {
            source_name: source_name.into(),
            error: Box::new(error),
        }
    }

    /// Stable kind, used as the last segment of the HTTP problem type.
    pub fn kind(&self) -> String {
        match self {
            Error::Model { error, .. } => format!("model-{}", error.kind.as_str()),
            Error::Storage(_) => "storage-file".to_string(),
            Error::ExternalLoads(_) => "external-loads-file".to_string(),
            Error::Input(e) => e.kind.to_string(),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Model { source_name, error } => write!(f, "{source_name}: {error}"),
            Error::Storage(e) => write!(f, "{e}"),
            Error::ExternalLoads(e) => write!(f, "{e}"),
            Error::Input(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for Error {}

impl From<StorageError> for Error {
    fn from(e: StorageError) -> Self {
        Error::Storage(Box::new(e))
    }
}

impl From<ExternalLoadsError> for Error {
    fn from(e: ExternalLoadsError) -> Self {
        Error::ExternalLoads(Box::new(e))
    }
}

impl From<InputError> for Error {
    fn from(e: InputError) -> Self {
        Error::Input(Box::new(e))
    }
}

/// Every kind [`Error::kind`] can answer: the model's, the files', and each kind of
/// [`InputError`] the library builds (checked against the sources by a test below). The
/// service answers each as a problem type of its own.
pub const KINDS: &[&str] = &[
    "model-xml",
    "model-unsupported",
    "model-invalid",
    "model-missing-reference",
    "storage-file",
    "external-loads-file",
    "bad-filter",
    "bad-interval",
    "bad-kinematics",
    "bad-option",
    "bad-speeds",
    "bad-stride",
    "cannot-write",
    "conflicting-forces",
    "event-not-found",
    "external-loads-data",
    "file-unreadable",
    "file-unwritable",
    "fixture",
    "force-velocity-diverged",
    "implausible-value",
    "internal-error",
    "invalid-activation-exponent",
    "invalid-force-element",
    "invalid-groups",
    "invalid-muscle",
    "irregular-sampling",
    "missing-actuator",
    "missing-coordinate",
    "missing-input",
    "muscle-capacity-undefined",
    "muscle-curve-failed",
    "muscle-passive-force-undefined",
    "no-actuators",
    "passive-fiber-force-without-static-optimization",
    "report-failed",
    "singular-contact-constraint",
    "singular-mass-matrix",
    "static-optimization-infeasible",
    "time-grid-mismatch",
    "time-grids-do-not-overlap",
    "time-out-of-range",
    "too-few-frames",
    "unknown-actuator",
    "unknown-body",
    "unknown-contact-body",
    "unknown-coordinate",
    "unsupported-constraints",
    "unsupported-force-element",
    "unsupported-muscle-class",
];

#[cfg(test)]
mod tests {
    use super::KINDS;
    use crate::model::ModelErrorKind;

    /// The kind literals of every `InputError::new(` in the crate's sources (a kind that is
    /// not a literal is reported as such: the list could not be checked).
    fn kinds_in_sources() -> Vec<(String, String)> {
        let mut found = Vec::new();
        let mut dirs = vec![std::path::PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/src"
        ))];
        while let Some(d) = dirs.pop() {
            for e in std::fs::read_dir(&d).unwrap() {
                let p = e.unwrap().path();
                if p.is_dir() {
                    dirs.push(p);
                    continue;
                }
                if p.extension().is_none_or(|x| x != "rs") {
                    continue;
                }
                let text = std::fs::read_to_string(&p).unwrap();
                for (i, _) in text.match_indices("InputError::new(") {
                    let rest = text[i + "InputError::new(".len()..].trim_start();
                    let kind = match rest.strip_prefix('"') {
                        Some(r) => r[..r.find('"').unwrap()].to_string(),
                        None => format!("(not a literal: {})", &rest[..rest.len().min(30)]),
                    };
                    found.push((kind, p.display().to_string()));
                }
            }
        }
        found
    }

    #[test]
    fn every_kind_the_library_builds_is_listed() {
        let found = kinds_in_sources();
        assert!(found.len() > 50, "{} InputErrors found", found.len());
        // (this file's own mentions are this test's)
        let missing: Vec<_> = found
            .iter()
            .filter(|(k, p)| !KINDS.contains(&k.as_str()) && !p.ends_with("/src/error.rs"))
            .collect();
        assert!(missing.is_empty(), "kinds not in KINDS: {missing:?}");
        let models = [
            ModelErrorKind::Xml,
            ModelErrorKind::Unsupported,
            ModelErrorKind::Invalid,
            ModelErrorKind::MissingReference,
        ];
        for k in models {
            // (exhaustive: a new kind of model error fails to compile here)
            match k {
                ModelErrorKind::Xml
                | ModelErrorKind::Unsupported
                | ModelErrorKind::Invalid
                | ModelErrorKind::MissingReference => {}
            }
            assert!(KINDS.contains(&format!("model-{}", k.as_str()).as_str()));
        }
        // and nothing stale: every listed input kind is built somewhere
        for k in KINDS.iter().filter(|k| {
            !k.starts_with("model-") && !["storage-file", "external-loads-file"].contains(k)
        }) {
            assert!(
                found.iter().any(|(f, _)| f == k),
                "{k} is listed but never built"
            );
        }
    }
}
