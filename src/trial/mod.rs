//! The inputs of an analysis, mapped onto a model: kinematics, actuator forces, external loads.

pub mod actuator_forces;
pub mod angle_units;
pub mod external_loads;
pub mod kinematics;

pub use actuator_forces::ActuatorForces;
pub use external_loads::{AppliedLoad, LoadLayout, LoadSplines, LoadTarget};
pub use kinematics::Kinematics;
