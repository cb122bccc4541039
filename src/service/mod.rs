//! The HTTP service: a stateless, thin shell over the library (see `openapi/openapi.yaml`).
//!
//! One job per module: [`config`] (settings), [`accept`] (content negotiation), [`app`] (state, router, middleware: request id,
//! auth, metrics, access log; start/stop), [`routes`] (handlers), [`request`] and
//! [`multipart`] (requests parsed into the library's domain types), [`error`] (the one error
//! enum and its RFC 9457 problem mapping), [`pool`] (bounded worker pool, deadline, panic
//! isolation), [`metrics`] (Prometheus text), [`models`] (the model registry and `inspect`), [`model_cache`] (inline models parsed once, by
//! their exact text).

// One problem per request, built once: its size does not matter, and keeping the location and
// library error inline keeps the mapping in one readable place.
#![allow(clippy::result_large_err)]

pub mod accept;
pub mod app;
pub mod config;
pub mod error;
pub mod metrics;
pub mod model_cache;
pub mod models;
pub mod multipart;
pub mod names;
pub mod pool;
pub mod request;
pub mod routes;

pub use app::{router, run_blocking, AppState, Server, ROUTES};
pub use config::Config;
