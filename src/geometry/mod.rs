//! Muscle geometry: path lengths, lengthening speeds, moment arms.

pub mod muscle_path;
pub mod wrap;

pub use muscle_path::{path_geometry, PathGeometry, PathScratch};
