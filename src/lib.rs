//! gaitdecomp: induced acceleration and induced position analysis of human gait on OpenSim models.
//!
//! The pipeline, one folder per stage: [`model`] (load `.osim`), [`io`] (storage files),
//! [`trial`] (inputs mapped onto a model), [`dynamics`] and [`geometry`] (the numeric core, no
//! I/O), [`report`] (JSON documents), [`pipeline`] (the analyses on inputs in memory, with their
//! options: what the CLI and the service run), [`commands`] (the CLI's commands: files in).

// Index loops over coordinates and frames read like the equations they implement.
#![allow(clippy::needless_range_loop)]

pub mod analysis;
pub mod commands;
pub mod dynamics;
pub mod error;
pub mod fixture;
pub mod geometry;
pub mod io;
pub mod model;
pub mod pipeline;
pub mod report;
pub mod service;
pub mod signal;
pub mod trial;

pub use error::{Error, InputError};
