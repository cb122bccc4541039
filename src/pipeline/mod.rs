//! The analyses as library functions on inputs in memory, shared by both surfaces: the CLI
//! (`commands/`: files read into [`TrialInputs`], then these) and the service (`service/`:
//! requests parsed into the same inputs and options, then these).
//!
//! * `options.rs` — each analysis' options with their one `Default`, and the checks of
//!   their values;
//! * `field.rs` — the options as error locations and in hints, named by each surface;
//! * `inputs.rs` — a trial's inputs mapped onto the model (locks, contact settings);
//! * `iaa.rs` — rows, the IAA problem, its run over the frames on threads;
//! * `analyze.rs` — the induced position analysis and its document;
//! * `progress.rs` — frames solved so far, for a caller that shows it.

pub mod analyze;
pub mod field;
pub mod iaa;
pub mod inputs;
pub mod options;
pub mod progress;

pub use inputs::TrialInputs;
pub use options::{IaaOptions, Interval, PositionsOptions};
pub use progress::Progress;
