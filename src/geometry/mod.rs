//! Muscle geometry: path lengths, lengthening speeds, moment arms.

pub mod moment_arm;
pub mod muscle_path;
pub mod wrap;

pub use moment_arm::CouplingVectors;
pub use muscle_path::{path_geometry, PathGeometry, PathScratch};
