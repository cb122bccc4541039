//! Dynamics: pure functions of (Model, state) writing into a reusable [`Data`] workspace.

pub mod center_of_mass;
pub mod data;
pub mod dense;
pub mod forward_dynamics;
pub mod inverse_dynamics;
pub mod kinematics;
pub mod mass_matrix;
pub mod mass_matrix_inverse;
pub mod spatial;
pub mod spd;

pub use data::Data;
pub use forward_dynamics::forward_dynamics;
pub use inverse_dynamics::{gravity_force, inverse_dynamics, rnea, velocity_force, Terms};
pub use kinematics::{update_positions, update_velocities};
pub use mass_matrix::compute_mass_matrix;
pub use mass_matrix_inverse::{inverse_over_free_coordinates, mass_matrix_inverse};
