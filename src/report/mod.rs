//! Reports: JSON documents built from library results (shared by the CLI and the service:
//! `iaa`, `induced_positions`, `primitives`, `static_optimization`),
//! written by serde from typed values (`json.rs`: the conventions they keep), and the HTML gait
//! report drawn from the induced-positions document (`html`).

pub mod html;
pub mod iaa;
pub mod induced_positions;
pub mod json;
pub mod primitives;
pub mod static_optimization;
