//! The route handlers. Each reads its body (limited), hands every CPU-bound step (parsing the
//! data, the analysis, serialising the result) to the worker pool, and answers JSON (or, for
//! the induced positions, the HTML report when Accept asks for it) or a problem.

use std::sync::atomic::Ordering;
use std::sync::Arc;
use std::time::Instant;

use axum::body::{Body, Bytes};
use axum::extract::{Path, State};
use axum::http::{header, HeaderMap, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};
use serde_json::{json, Value};

use crate::pipeline::analyze::{analyze, analyze_keeping, SeriesKept};
use crate::pipeline::iaa::{iaa_problem, run_problem_parallel, IaaDocument};
use crate::report::html;
use crate::service::accept::negotiate;
use crate::service::app::AppState;
use crate::service::error::{parse_json, ApiError, Location};
use crate::service::models::{describe, summary};
use crate::service::multipart::{charset_is_utf8, read_parts, Parts};
use crate::service::pool::PoolError;
use crate::service::request::{
    locate, parse_inline_at, IaaJob, IaaRequest, InspectRequest, PositionsJob, PositionsRequest,
    Prepared,
};

/// A JSON answer (already serialised).
fn json_bytes(status: StatusCode, body: Vec<u8>) -> Response {
    let mut r = (status, body).into_response();
    r.headers_mut().insert(
        header::CONTENT_TYPE,
        HeaderValue::from_static("application/json"),
    );
    r
}

fn json_value(v: &Value) -> Response {
    json_bytes(StatusCode::OK, serde_json::to_vec(v).unwrap_or_default())
}

/// The body's media type (without parameters), lower case; the whole Content-Type when its
/// charset is not UTF-8 (every body is read as UTF-8), so that it matches no accepted type.
fn media_type(headers: &HeaderMap) -> String {
    headers
        .get(header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .map(|v| {
            if !charset_is_utf8(v) {
                return v.trim().to_string();
            }
            v.split(';')
                .next()
                .unwrap_or("")
                .trim()
                .to_ascii_lowercase()
        })
        .unwrap_or_default()
}

/// Reads the body up to the configured limit (413 above it).
async fn read_body(state: &AppState, headers: &HeaderMap, body: Body) -> Result<Bytes, ApiError> {
    let limit = state.config.body_limit;
    if let Some(len) = headers
        .get(header::CONTENT_LENGTH)
        .and_then(|v| v.to_str().ok())
        .and_then(|v| v.parse::<usize>().ok())
    {
        if len > limit {
            return Err(ApiError::BodyTooLarge { limit });
        }
    }
    axum::body::to_bytes(body, limit).await.map_err(|e| {
        let too_large = std::error::Error::source(&e)
            .is_some_and(|s| s.is::<http_body_util::LengthLimitError>())
            || e.to_string().contains("length limit");
        if too_large {
            ApiError::BodyTooLarge { limit }
        } else {
            ApiError::InvalidMultipart {
                detail: format!("cannot read the request body: {e}"),
                part: None,
                hint: None,
            }
        }
    })
}

/// Runs `f` on the pool with the request's deadline; pool failures become problems.
async fn on_pool<F>(state: &Arc<AppState>, f: F) -> Result<Vec<u8>, ApiError>
where
    F: FnOnce() -> Result<Vec<u8>, ApiError> + Send + 'static,
{
    if !state.ready.load(Ordering::SeqCst) {
        return Err(ApiError::ShuttingDown);
    }
    let deadline = Instant::now() + state.config.deadline;
    match state.pool.run(deadline, f).await {
        Ok(r) => r,
        Err(PoolError::Busy) => {
            state.metrics.rejected_overloaded.inc();
            Err(ApiError::Overloaded { retry_after_s: 1 })
        }
        Err(PoolError::Deadline) => {
            state.metrics.deadline_exceeded.inc();
            Err(ApiError::DeadlineExceeded {
                deadline_ms: state.config.deadline.as_millis() as u64,
            })
        }
        Err(PoolError::Panicked(msg)) => {
            state.metrics.panics.inc();
            tracing::error!(panic = %msg, "an analysis panicked");
            Err(ApiError::Internal {
                detail: "the analysis failed unexpectedly; the service goes on (please report with the request id)".into(),
            })
        }
    }
}

fn test_panic(state: &AppState, headers: &HeaderMap) -> bool {
    state.config.enable_test_hooks && headers.contains_key("x-gaitdecomp-test-panic")
}

/// Who computed a result.
fn computed_by(p: &Prepared) -> Value {
    json!({
        "software": "gaitdecomp",
        "version": env!("CARGO_PKG_VERSION"),
        "model_id": p.model_id,
        "model_name": p.model_name,
    })
}

/// The induced position analysis of a valid job, serialised (the typed document is written
/// from the results, with no tree between).
pub fn run_positions(job: PositionsJob) -> Result<Vec<u8>, ApiError> {
    let p = &job.prepared;
    let out = analyze(
        &p.inputs,
        p.forces.as_ref(),
        &job.overrides,
        &job.iaa,
        &job.options,
    )
    .map_err(|e| {
        let at = locate(&e, p.options_at);
        ApiError::library(e, at)
    })?;
    Ok(serialised(&WithComputedBy {
        doc: &out.document,
        computed_by: computed_by(p),
    }))
}

/// What the HTML report names the model and the trial by: the multipart parts' file names
/// (what the CLI names them by: its files' names), else how they were sent.
pub struct ReportNames {
    pub model: Option<String>,
    pub trial: Option<String>,
}

/// The HTML report of a valid job: the analysis with the reconstruction's series (Fig. 1 draws
/// them, whatever `time_series` asked), drawn by `report::html` from the document the CLI's
/// `--report` draws (without `computed_by`, which the CLI's has not: the two are the same file).
pub fn run_positions_report(job: PositionsJob, names: ReportNames) -> Result<Vec<u8>, ApiError> {
    let p = &job.prepared;
    let out = analyze_keeping(
        &p.inputs,
        p.forces.as_ref(),
        &job.overrides,
        &job.iaa,
        &job.options,
        SeriesKept::Reconstruction,
    )
    .map_err(|e| {
        let at = locate(&e, p.options_at);
        ApiError::library(e, at)
    })?;
    let model = names.model.unwrap_or_else(|| match p.model_id.as_str() {
        "inline" => "sent inline in the request".to_string(),
        id => format!("registered model '{id}'"),
    });
    let trial = names
        .trial
        .unwrap_or_else(|| "kinematics sent in the request (no file name)".to_string());
    let ctx = html::Context::for_model(&p.inputs.model, model, trial);
    html::render(&out.document_value(), &ctx)
        .map(String::into_bytes)
        .map_err(|e| ApiError::Internal {
            detail: format!("the report could not be drawn: {e}"),
        })
}

/// The induced acceleration analysis of a valid job on `threads` threads, serialised (the
/// typed document is written from the results, with no tree between).
pub fn run_iaa(job: IaaJob, threads: usize) -> Result<Vec<u8>, ApiError> {
    let p = &job.prepared;
    let lib = |e: crate::Error| {
        let at = locate(&e, p.options_at);
        ApiError::library(e, at)
    };
    let (problem, forces) = iaa_problem(&p.inputs, p.forces.as_ref(), &job.options).map_err(lib)?;
    let run = run_problem_parallel(&problem, threads).map_err(lib)?;
    let doc = IaaDocument::new(&problem, &run, forces.as_ref()).map_err(lib)?;
    Ok(serialised(&WithComputedBy {
        doc: &doc,
        computed_by: computed_by(p),
    }))
}

/// A document with the service's `computed_by` last.
#[derive(serde::Serialize)]
struct WithComputedBy<'a, T: serde::Serialize> {
    #[serde(flatten)]
    doc: &'a T,
    computed_by: Value,
}

fn serialised<T: serde::Serialize + ?Sized>(doc: &T) -> Vec<u8> {
    serde_json::to_vec(doc).unwrap_or_default()
}

/// The media types of the analysis routes' answers, the default first.
const POSITIONS_ANSWERS: &[&str] = &["application/json", "text/html"];
const JSON_ONLY: &[&str] = &["application/json"];

/// A route's job from a JSON body, answered in the negotiated media type (the answer's bytes).
type FromJson = fn(&AppState, &[u8], &'static str) -> Result<Vec<u8>, ApiError>;
/// The same from multipart parts.
type FromParts = fn(&AppState, Parts, &'static str) -> Result<Vec<u8>, ApiError>;

/// An analysis route: a JSON body (`from_json`) or `multipart/form-data` files (`from_parts`),
/// parsed, run and serialised on the pool, answered in the media type negotiated from Accept
/// among `answers` (none acceptable: 406, before anything is parsed).
async fn analysis(
    state: Arc<AppState>,
    headers: HeaderMap,
    body: Body,
    answers: &'static [&'static str],
    from_json: FromJson,
    from_parts: FromParts,
) -> Result<Response, ApiError> {
    let answer = negotiate(&headers, answers);
    let media = media_type(&headers);
    let multipart = match media.as_str() {
        "application/json" => false,
        "multipart/form-data" => true,
        _ => {
            return Err(ApiError::UnsupportedMediaType {
                got: media,
                accepted: "application/json or multipart/form-data",
                part: None,
            })
        }
    };
    let bytes = read_body(&state, &headers, body).await?;
    // Refused only once the body is read: a client still sending it when the answer comes
    // would see a broken connection, not the 406.
    let answer = answer?;
    let panic = test_panic(&state, &headers);
    enum Input {
        Json(Bytes),
        Files(Parts),
    }
    let input = if multipart {
        Input::Files(read_parts(&headers, bytes).await?)
    } else {
        Input::Json(bytes)
    };
    let st = state.clone();
    let out = on_pool(&state, move || {
        if panic {
            panic!("test panic");
        }
        match input {
            Input::Files(parts) => from_parts(&st, parts, answer),
            Input::Json(bytes) => from_json(&st, &bytes, answer),
        }
    })
    .await?;
    let mut r = json_bytes(StatusCode::OK, out);
    if answer == "text/html" {
        r.headers_mut().insert(
            header::CONTENT_TYPE,
            HeaderValue::from_static("text/html; charset=utf-8"),
        );
    }
    if answers.len() > 1 {
        // the answer depends on Accept: caches must keep one per Accept
        r.headers_mut()
            .insert(header::VARY, HeaderValue::from_static("accept"));
    }
    Ok(r)
}

pub async fn induced_positions(
    State(state): State<Arc<AppState>>,
    headers: HeaderMap,
    body: Body,
) -> Result<Response, ApiError> {
    analysis(
        state,
        headers,
        body,
        POSITIONS_ANSWERS,
        |st, bytes, answer| {
            let req: PositionsRequest = parse_json(bytes)?;
            let mut job = req.into_job(&st.registry, &st.limits())?;
            job.options.threads = st.frame_threads();
            if answer == "text/html" {
                run_positions_report(
                    job,
                    ReportNames {
                        model: None,
                        trial: None,
                    },
                )
            } else {
                run_positions(job)
            }
        },
        |st, parts, answer| {
            let names = ReportNames {
                model: parts.file_names.get("model").cloned(),
                trial: parts.file_names.get("kinematics").cloned(),
            };
            let mut job = parts.into_positions_job(&st.registry, &st.limits())?;
            job.options.threads = st.frame_threads();
            if answer == "text/html" {
                run_positions_report(job, names)
            } else {
                run_positions(job)
            }
        },
    )
    .await
}

pub async fn induced_accelerations(
    State(state): State<Arc<AppState>>,
    headers: HeaderMap,
    body: Body,
) -> Result<Response, ApiError> {
    analysis(
        state,
        headers,
        body,
        JSON_ONLY,
        |st, bytes, _| {
            let req: IaaRequest = parse_json(bytes)?;
            run_iaa(
                req.into_job(&st.registry, &st.limits())?,
                st.frame_threads(),
            )
        },
        |st, parts, _| {
            run_iaa(
                parts.into_iaa_job(&st.registry, &st.limits())?,
                st.frame_threads(),
            )
        },
    )
    .await
}

pub async fn inspect_model(
    State(state): State<Arc<AppState>>,
    headers: HeaderMap,
    body: Body,
) -> Result<Response, ApiError> {
    let answer = negotiate(&headers, JSON_ONLY);
    let media = media_type(&headers);
    let bytes = read_body(&state, &headers, body).await?;
    answer?;
    let max = state.config.max_model_bytes;
    let out = on_pool(&state, move || {
        let (osim, act) = match media.as_str() {
            "application/json" => {
                let r: InspectRequest = parse_json(&bytes)?;
                (r.osim, r.actuators_xml)
            }
            "application/xml" | "text/xml" => (
                String::from_utf8(bytes.to_vec()).map_err(|e| {
                    ApiError::invalid(
                        "invalid-encoding",
                        format!("the model is not UTF-8: {e}"),
                        "",
                    )
                })?,
                None,
            ),
            _ => {
                return Err(ApiError::UnsupportedMediaType {
                    got: media,
                    accepted: "application/json or application/xml",
                    part: None,
                })
            }
        };
        let size = osim.len() + act.as_ref().map_or(0, |a| a.len());
        if size > max {
            return Err(ApiError::LimitExceeded {
                what: "model bytes",
                value: size,
                limit: max,
                at: Location {
                    pointer: Some("/osim".into()),
                    ..Location::default()
                },
            });
        }
        let m = parse_inline_at(&osim, act.as_deref(), "/osim", "/actuators_xml")?;
        Ok(serde_json::to_vec(&describe(&m, None)).unwrap_or_default())
    })
    .await?;
    Ok(json_bytes(StatusCode::OK, out))
}

pub async fn list_models(State(state): State<Arc<AppState>>) -> Response {
    let models: Vec<Value> = state.registry.models.values().map(summary).collect();
    json_value(&json!({ "models": models }))
}

pub async fn get_model(
    State(state): State<Arc<AppState>>,
    Path(id): Path<String>,
) -> Result<Response, ApiError> {
    let entry = state
        .registry
        .get(&id)
        .ok_or_else(|| ApiError::UnknownModel {
            id: id.clone(),
            known: state.registry.ids(),
            pointer: String::new(),
        })?;
    let mut d = describe(&entry.model, Some(&entry.id));
    if let Value::Object(m) = &mut d {
        m.insert("source".into(), json!(entry.source));
        m.insert("size_bytes".into(), json!(entry.size_bytes));
    }
    Ok(json_value(&d))
}

pub async fn healthz() -> Response {
    json_value(&json!({"status": "ok"}))
}

pub async fn readyz(State(state): State<Arc<AppState>>) -> Response {
    let ready = state.ready.load(Ordering::SeqCst);
    let body = json!({
        "status": if ready { "ready" } else { "shutting-down" },
        "workers": state.pool.workers(),
        "queue_depth": state.pool.queue_depth(),
        "queue_capacity": state.pool.queue_capacity(),
        "models": state.registry.models.len(),
    });
    let status = if ready {
        StatusCode::OK
    } else {
        StatusCode::SERVICE_UNAVAILABLE
    };
    json_bytes(status, serde_json::to_vec(&body).unwrap_or_default())
}

pub async fn metrics(State(state): State<Arc<AppState>>) -> Response {
    let text = state.metrics.render(
        state.pool.queue_depth(),
        state.pool.running(),
        state.pool.workers(),
        state.pool.queue_capacity(),
    );
    let mut r = text.into_response();
    r.headers_mut().insert(
        header::CONTENT_TYPE,
        HeaderValue::from_static(crate::service::metrics::CONTENT_TYPE),
    );
    r
}

pub async fn openapi(State(state): State<Arc<AppState>>) -> Response {
    json_value(&state.openapi)
}
