//! The application: shared state, the router (built from one route table, so the table, the
//! router and the OpenAPI document can be compared), the middleware, and starting/stopping the
//! server. Middleware, outermost first: gzip compression of answers the client accepts gzip for
//! (tower-http), a client's `x-request-id` kept when it is well formed, else one of ours
//! (tower-http `request-id`, set and echoed), the access log (tower-http `trace`), metrics and
//! the problem's `instance`/`request_id` (ours), the one-header rules, then auth on the routes
//! that need it.

use std::net::SocketAddr;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Instant;

use axum::body::Body;
use axum::extract::{MatchedPath, Request, State};
use axum::http::{header, HeaderValue, Method};
use axum::middleware::{self, Next};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post, MethodRouter};
use axum::Router;
use serde_json::Value;
use subtle::ConstantTimeEq;
use tower_http::compression::{CompressionLayer, CompressionLevel};
use tower_http::request_id::{
    MakeRequestId, PropagateRequestIdLayer, RequestId, SetRequestIdLayer,
};
use tower_http::trace::TraceLayer;

use crate::service::config::Config;
use crate::service::error::{excerpted, ApiError};
use crate::service::metrics::Metrics;
use crate::service::models::Registry;
use crate::service::pool::Pool;
use crate::service::request::Limits;
use crate::service::routes;

/// Every route: (method, path, needs an API key when keys are configured).
pub const ROUTES: &[(&str, &str, bool)] = &[
    ("POST", "/v1/induced-positions", true),
    ("POST", "/v1/induced-accelerations", true),
    ("POST", "/v1/models/inspect", true),
    ("GET", "/v1/models", true),
    ("GET", "/v1/models/{id}", true),
    ("GET", "/healthz", false),
    ("GET", "/readyz", false),
    ("GET", "/metrics", false),
    ("GET", "/openapi.json", false),
];

/// The OpenAPI document (YAML source).
pub const OPENAPI_YAML: &str = include_str!("../../openapi/openapi.yaml");

/// What every handler shares.
pub struct AppState {
    pub config: Config,
    pub registry: Registry,
    pub pool: Pool,
    pub metrics: Metrics,
    /// Accepted API keys; None: no authentication.
    pub keys: Option<Vec<Vec<u8>>>,
    /// False once shutdown began (readyz answers 503, new analyses are refused).
    pub ready: AtomicBool,
    pub openapi: Value,
    request_counter: AtomicU64,
}

impl AppState {
    /// Threads for the frames of the job now starting on the pool: all the workers when no
    /// other job runs (a lone request's answer comes sooner), else one (under load, one job
    /// per core is the throughput). The frames are independent: the answer is the same.
    pub fn frame_threads(&self) -> usize {
        if self.pool.running() <= 1 {
            self.pool.workers()
        } else {
            1
        }
    }

    pub fn new(config: Config) -> Result<AppState, String> {
        let registry = Registry::load(config.models_dir.as_deref())?;
        let keys = match &config.api_keys_file {
            None => None,
            Some(p) => {
                let text = std::fs::read_to_string(p)
                    .map_err(|e| format!("--api-keys-file {}: {e}", p.display()))?;
                let keys: Vec<Vec<u8>> = text
                    .lines()
                    .map(str::trim)
                    .filter(|l| !l.is_empty() && !l.starts_with('#'))
                    .map(|l| l.as_bytes().to_vec())
                    .collect();
                if keys.is_empty() {
                    return Err(format!("--api-keys-file {}: no key in it", p.display()));
                }
                Some(keys)
            }
        };
        let openapi: Value = serde_norway::from_str(OPENAPI_YAML)
            .map_err(|e| format!("openapi/openapi.yaml: {e}"))?;
        let pool = Pool::new(config.workers, config.queue);
        Ok(AppState {
            config,
            registry,
            pool,
            metrics: Metrics::default(),
            keys,
            ready: AtomicBool::new(true),
            openapi,
            request_counter: AtomicU64::new(0),
        })
    }

    pub fn limits(&self) -> Limits {
        Limits {
            max_frames: self.config.max_frames,
            max_coordinates: self.config.max_coordinates,
            max_model_bytes: self.config.max_model_bytes,
        }
    }

    /// A new request id: process start (ns, hex) and a counter.
    fn new_request_id(&self) -> String {
        static START: std::sync::OnceLock<u64> = std::sync::OnceLock::new();
        let start = *START.get_or_init(|| {
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map(|d| d.as_nanos() as u64)
                .unwrap_or(0)
                ^ ((std::process::id() as u64) << 40)
        });
        let n = self.request_counter.fetch_add(1, Ordering::Relaxed);
        format!("{start:016x}-{n:08x}")
    }
}

/// Request ids for requests that bring none (or none well formed): ours.
#[derive(Clone)]
struct ServiceRequestIds(Arc<AppState>);

impl MakeRequestId for ServiceRequestIds {
    fn make_request_id<B>(&mut self, _: &axum::http::Request<B>) -> Option<RequestId> {
        HeaderValue::from_str(&self.0.new_request_id())
            .ok()
            .map(RequestId::new)
    }
}

fn handler_for(method: &str, path: &str) -> MethodRouter<Arc<AppState>> {
    let m: MethodRouter<Arc<AppState>> = match (method, path) {
        ("POST", "/v1/induced-positions") => post(routes::induced_positions),
        ("POST", "/v1/induced-accelerations") => post(routes::induced_accelerations),
        ("POST", "/v1/models/inspect") => post(routes::inspect_model),
        ("GET", "/v1/models") => get(routes::list_models),
        ("GET", "/v1/models/{id}") => get(routes::get_model),
        ("GET", "/healthz") => get(routes::healthz),
        ("GET", "/readyz") => get(routes::readyz),
        ("GET", "/metrics") => get(routes::metrics),
        ("GET", "/openapi.json") => get(routes::openapi),
        _ => unreachable!("route table entry without a handler: {method} {path}"),
    };
    let allowed: &'static str = if method == "GET" { "GET, HEAD" } else { "POST" };
    m.fallback(move || async move { ApiError::MethodNotAllowed { allowed } })
}

/// The router over `state`.
pub fn router(state: Arc<AppState>) -> Router {
    let mut protected = Router::new();
    let mut open = Router::new();
    for (method, path, auth) in ROUTES {
        if *auth {
            protected = protected.route(path, handler_for(method, path));
        } else {
            open = open.route(path, handler_for(method, path));
        }
    }
    let protected = protected.layer(middleware::from_fn_with_state(state.clone(), auth));
    open.merge(protected)
        .fallback(|req: Request| async move {
            ApiError::NotFound {
                path: req.uri().path().to_string(),
            }
        })
        .layer(middleware::from_fn(single_headers))
        .layer(middleware::from_fn_with_state(state.clone(), observe))
        .layer(
            TraceLayer::new_for_http()
                .make_span_with(request_span)
                .on_request(())
                .on_response(access_log)
                .on_failure(()),
        )
        .layer(PropagateRequestIdLayer::x_request_id())
        .layer(SetRequestIdLayer::x_request_id(ServiceRequestIds(
            state.clone(),
        )))
        .layer(middleware::from_fn(drop_malformed_request_id))
        .layer(
            CompressionLayer::new()
                .gzip(true)
                .quality(CompressionLevel::Fastest),
        )
        .with_state(state)
}

/// The span of one request: its id, method and route (the matched template, not the path, so
/// no identifier of a caller's data reaches the log).
fn request_span(req: &Request) -> tracing::Span {
    let id = req
        .headers()
        .get("x-request-id")
        .and_then(|v| v.to_str().ok())
        .unwrap_or("");
    let route = req
        .extensions()
        .get::<MatchedPath>()
        .map_or("unmatched", |m| m.as_str());
    tracing::info_span!("request", request_id = %id, method = %req.method(), route = %route)
}

/// One access-log line per answer: status and latency, in the request's span (no bodies).
fn access_log(resp: &Response, latency: std::time::Duration, _: &tracing::Span) {
    tracing::info!(
        status = resp.status().as_u16(),
        latency_ms = latency.as_secs_f64() * 1e3,
        "request answered"
    );
}

/// A client's `x-request-id` is kept only when it is well formed (1–128 of `A-Za-z0-9-_.:`, so
/// it is safe in a log line and a header); a malformed one is replaced by ours. Given twice it
/// is left for the one-header rules to refuse.
async fn drop_malformed_request_id(mut req: Request, next: Next) -> Response {
    let ids = req.headers().get_all("x-request-id");
    let mut it = ids.iter();
    if let (Some(v), None) = (it.next(), it.next()) {
        if !v.to_str().is_ok_and(valid_request_id) {
            req.headers_mut().remove("x-request-id");
        }
    }
    next.run(req).await
}

/// Bearer API keys (RFC 6750), compared in constant time: no bearer credential is 401 with the
/// bare challenge, one that is not a key 401 with `error="invalid_token"` (§3.1). The scheme's
/// name is case-insensitive (RFC 9110 §11.1).
async fn auth(State(state): State<Arc<AppState>>, req: Request, next: Next) -> Response {
    let Some(keys) = &state.keys else {
        return next.run(req).await;
    };
    let Some(value) = req.headers().get(header::AUTHORIZATION) else {
        return ApiError::Unauthorized.into_response();
    };
    let value = value.as_bytes();
    let (scheme, token) = match value.iter().position(|&b| b == b' ') {
        Some(i) => (&value[..i], &value[i + 1..]),
        None => (value, &[][..]),
    };
    if !scheme.eq_ignore_ascii_case(b"bearer") {
        return ApiError::Unauthorized.into_response();
    }
    let token = token.trim_ascii();
    let mut ok = subtle::Choice::from(0u8);
    for k in keys {
        ok |= k.as_slice().ct_eq(token);
    }
    if bool::from(ok) && !token.is_empty() {
        next.run(req).await
    } else {
        ApiError::InvalidToken.into_response()
    }
}

/// The rules every request follows, whatever its route (one place): headers that mean one thing
/// are given at most once (given twice, which one is meant is ambiguous: a proxy and the service
/// may each read another; 400), the body is not compressed (415), there is no query string
/// (400: no route reads one, so its options would be ignored).
const SINGLE_HEADERS: &[(header::HeaderName, &str)] = &[
    (header::CONTENT_TYPE, "Content-Type"),
    (header::CONTENT_LENGTH, "Content-Length"),
    (header::AUTHORIZATION, "Authorization"),
];

async fn single_headers(req: Request, next: Next) -> Response {
    for (h, name) in SINGLE_HEADERS {
        let count = req.headers().get_all(h).iter().count();
        if count > 1 {
            return ApiError::InvalidHeader { name, count }.into_response();
        }
    }
    let count = req.headers().get_all("x-request-id").iter().count();
    if count > 1 {
        return ApiError::InvalidHeader {
            name: "X-Request-Id",
            count,
        }
        .into_response();
    }
    // A compressed body would be parsed as it is, and refused as broken JSON or multipart.
    for v in req.headers().get_all(header::CONTENT_ENCODING) {
        let v = String::from_utf8_lossy(v.as_bytes()).to_string();
        if v.split(',')
            .any(|c| !c.trim().eq_ignore_ascii_case("identity"))
        {
            return ApiError::UnsupportedEncoding { got: v, part: None }.into_response();
        }
    }
    // Options in a query string would be silently ignored (no route reads one).
    if let Some(q) = req.uri().query().filter(|q| !q.is_empty()) {
        return ApiError::QueryNotAccepted {
            query: q.to_string(),
        }
        .into_response();
    }
    next.run(req).await
}

fn valid_request_id(v: &str) -> bool {
    !v.is_empty()
        && v.len() <= 128
        && v.bytes()
            .all(|b| b.is_ascii_alphanumeric() || b"-_.:".contains(&b))
}

/// Metrics, and `instance`/`request_id` in problems (the id set by the request-id layer).
async fn observe(State(state): State<Arc<AppState>>, req: Request, next: Next) -> Response {
    let start = Instant::now();
    let request_id = req
        .headers()
        .get("x-request-id")
        .and_then(|v| v.to_str().ok())
        .unwrap_or("")
        .to_string();
    let route = req
        .extensions()
        .get::<MatchedPath>()
        .map(|m| m.as_str().to_string())
        .unwrap_or_else(|| "unmatched".to_string());
    let method = req.method().clone();
    let path = req.uri().path().to_string();
    let mut resp = next.run(req).await;
    let status = resp.status();
    let is_problem = resp
        .headers()
        .get(header::CONTENT_TYPE)
        .is_some_and(|v| v.as_bytes().starts_with(b"application/problem+json"));
    if is_problem {
        let (mut parts, body) = resp.into_parts();
        let bytes = axum::body::to_bytes(body, 1 << 20)
            .await
            .unwrap_or_default();
        // Problems are short (their echoes of the request are excerpts), so this never fails;
        // if it did, the answer would still be a problem, not `null`.
        let mut v: Value = serde_json::from_slice(&bytes).unwrap_or_else(|_| {
            ApiError::Internal {
                detail: "the problem document could not be built".into(),
            }
            .problem()
        });
        if let Value::Object(m) = &mut v {
            m.insert("instance".into(), Value::String(excerpted(&path)));
            m.insert("request_id".into(), Value::String(request_id.clone()));
        }
        let body = serde_json::to_vec(&v).unwrap_or_default();
        parts.headers.remove(header::CONTENT_LENGTH);
        resp = Response::from_parts(parts, Body::from(body));
    }
    let seconds = start.elapsed().as_secs_f64();
    let method_label = if method == Method::HEAD {
        "HEAD"
    } else {
        method.as_str()
    };
    state
        .metrics
        .observe(&route, method_label, status.as_u16(), seconds);
    resp
}

/// A running server (in this process).
pub struct Server {
    pub addr: SocketAddr,
    pub state: Arc<AppState>,
    shutdown: Option<tokio::sync::oneshot::Sender<()>>,
    thread: Option<std::thread::JoinHandle<Result<(), String>>>,
}

impl Server {
    /// Binds `config.listen` (port 0: any free port) and serves on a thread of its own with
    /// its own runtime. Returns once the socket listens.
    pub fn start(config: Config) -> Result<Server, String> {
        let state = Arc::new(AppState::new(config)?);
        let (tx, rx) = tokio::sync::oneshot::channel::<()>();
        let (addr_tx, addr_rx) = std::sync::mpsc::channel::<Result<SocketAddr, String>>();
        let st = state.clone();
        let thread = std::thread::Builder::new()
            .name("gaitdecomp-http".into())
            .spawn(move || {
                let rt = tokio::runtime::Builder::new_multi_thread()
                    .worker_threads(2)
                    .enable_all()
                    .build()
                    .map_err(|e| e.to_string())?;
                rt.block_on(async move {
                    let listener = match tokio::net::TcpListener::bind(st.config.listen).await {
                        Ok(l) => l,
                        Err(e) => {
                            let msg = format!("cannot listen on {}: {e}", st.config.listen);
                            let _ = addr_tx.send(Err(msg.clone()));
                            return Err(msg);
                        }
                    };
                    let _ = addr_tx.send(listener.local_addr().map_err(|e| e.to_string()));
                    serve_on(listener, st, async {
                        let _ = rx.await;
                    })
                    .await
                })
            })
            .map_err(|e| e.to_string())?;
        let addr = addr_rx
            .recv()
            .map_err(|_| "the server thread stopped".to_string())??;
        Ok(Server {
            addr,
            state,
            shutdown: Some(tx),
            thread: Some(thread),
        })
    }

    /// Base URL, e.g. `http://127.0.0.1:41234`.
    pub fn url(&self) -> String {
        format!("http://{}", self.addr)
    }

    /// Graceful shutdown: in-flight requests finish.
    pub fn stop(mut self) -> Result<(), String> {
        self.stop_inner()
    }

    fn stop_inner(&mut self) -> Result<(), String> {
        if let Some(tx) = self.shutdown.take() {
            let _ = tx.send(());
        }
        match self.thread.take() {
            Some(t) => t.join().map_err(|_| "server thread panicked".to_string())?,
            None => Ok(()),
        }
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.stop_inner();
    }
}

/// Serves until `shutdown` resolves, then drains in-flight requests.
pub async fn serve_on(
    listener: tokio::net::TcpListener,
    state: Arc<AppState>,
    shutdown: impl std::future::Future<Output = ()> + Send + 'static,
) -> Result<(), String> {
    let app = router(state.clone());
    let st = state.clone();
    axum::serve(listener, app)
        .with_graceful_shutdown(async move {
            shutdown.await;
            st.ready.store(false, Ordering::SeqCst);
            tracing::info!("shutdown: finishing in-flight requests");
        })
        .await
        .map_err(|e| e.to_string())
}

/// `gaitdecomp serve`: JSON logs on stderr, serve until SIGTERM or Ctrl-C.
pub fn run_blocking(config: Config) -> Result<(), String> {
    let _ = tracing_subscriber::fmt()
        .json()
        .with_current_span(true)
        .with_span_list(false)
        .with_writer(std::io::stderr)
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_env("GAITDECOMP_LOG")
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info")),
        )
        .try_init();
    let state = Arc::new(AppState::new(config)?);
    let rt = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .map_err(|e| e.to_string())?;
    rt.block_on(async move {
        let listener = tokio::net::TcpListener::bind(state.config.listen)
            .await
            .map_err(|e| format!("cannot listen on {}: {e}", state.config.listen))?;
        let addr = listener.local_addr().map_err(|e| e.to_string())?;
        tracing::info!(
            listen = %addr,
            workers = state.pool.workers(),
            queue = state.pool.queue_capacity(),
            models = state.registry.models.len(),
            "gaitdecomp service listening"
        );
        serve_on(listener, state, shutdown_signal()).await
    })
}

async fn shutdown_signal() {
    let ctrl_c = async {
        let _ = tokio::signal::ctrl_c().await;
    };
    #[cfg(unix)]
    let term = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut s) => {
                s.recv().await;
            }
            Err(_) => std::future::pending::<()>().await,
        }
    };
    #[cfg(not(unix))]
    let term = std::future::pending::<()>();
    tokio::select! {
        _ = ctrl_c => {},
        _ = term => {},
    }
}
