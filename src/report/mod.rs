//! Reports: JSON documents built from library results (shared by the CLI and the service), and
//! the HTML gait report drawn from the induced-positions document (`html`).

pub mod html;
pub mod primitives;
