//! Wrapping of one straight path segment over one wrap object, as OpenSim 4.6's
//! `WrapObject::wrapPathSegment` / `<Shape>::wrapLine` compute it: pure functions of the two
//! segment end points in the wrap object's frame.
//!
//! (Placeholder: the algorithms land in `cylinder.rs`, `sphere.rs`, `ellipsoid.rs`, `torus.rs`.)
