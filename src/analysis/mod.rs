//! Analyses on top of the numeric core: induced accelerations, induced positions and static
//! optimization.

mod constraint_system;
pub mod contact;
pub mod conventions;
pub mod events;
pub mod generalized_forces;
pub mod groups;
pub mod iaa;
pub mod induced_positions;
pub mod integration;
pub mod passive;
pub mod static_optimization;

pub use contact::{ContactModel, Equation, SwitchRule};
pub use iaa::{ContactSettings, ContributorKind, IaaFrame, IaaFrameInput, IaaSolver};
