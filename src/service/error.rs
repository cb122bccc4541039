//! The service's one error type and its mapping to RFC 9457 `application/problem+json`, in one
//! place: every kind has a stable `type` (`urn:gaitdecomp:problem:<kind>`), a status, a title;
//! the detail says what is wrong, where (JSON pointer, multipart part, file line/column) and
//! how to fix it.

use axum::http::{header, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};
use serde_json::{json, Map, Value};

use crate::io::external_loads::ExternalLoadsError;
use crate::service::names::WireNames;
use crate::Error;

/// Prefix of every problem `type`.
pub const PROBLEM_TYPE_PREFIX: &str = "urn:gaitdecomp:problem:";

/// The kinds of problem the service finds itself ([`ApiError::kind`], and the kinds of its
/// [`ApiError::invalid`] checks); with the library's ([`crate::error::KINDS`]) they are every
/// problem type it can answer ([`problem_kinds`]). A unit test checks the list against this
/// module's and the request parsers' sources.
pub const PROBLEM_KINDS: &[&str] = &[
    "invalid-json",
    "invalid-field",
    "duplicate-key",
    "unknown-model",
    "not-found",
    "method-not-allowed",
    "not-acceptable",
    "unsupported-media-type",
    "invalid-query",
    "invalid-header",
    "body-too-large",
    "limit-exceeded",
    "invalid-multipart",
    "unauthorized",
    "invalid-token",
    "overloaded",
    "deadline-exceeded",
    "internal-error",
    "shutting-down",
    "bad-forces",
    "bad-interval",
    "bad-option",
    "external-loads-data",
    "invalid-encoding",
    "invalid-groups",
    "invalid-model-reference",
    "missing-input",
    "unknown-body",
    "unknown-coordinate",
];

/// Every problem type the service can answer: its own kinds and the library's.
pub fn problem_kinds() -> Vec<&'static str> {
    let mut all: Vec<&'static str> = PROBLEM_KINDS.to_vec();
    for k in crate::error::KINDS {
        if !all.contains(k) {
            all.push(k);
        }
    }
    all
}

/// Where in the request a problem is.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Location {
    /// JSON pointer into the request body (RFC 6901), e.g. `/kinematics/time_s/3`.
    pub pointer: Option<String>,
    /// Multipart part name, e.g. `kinematics`.
    pub part: Option<String>,
    /// 1-based line (and column) in that part's file.
    pub line: Option<usize>,
    pub column: Option<String>,
    /// The XML element concerned.
    pub element: Option<String>,
}

/// Every error the service answers with.
#[derive(Debug, Clone)]
pub enum ApiError {
    /// The body is not well-formed JSON (400 `invalid-json`).
    InvalidJson {
        detail: String,
        line: usize,
        column: usize,
    },
    /// Well-formed JSON of the wrong shape: wrong type, missing or unknown field (422 `invalid-field`).
    InvalidField {
        detail: String,
        pointer: String,
        hint: Option<String>,
    },
    /// A value that is well-typed but not acceptable (422, its own kind).
    Invalid {
        kind: &'static str,
        detail: String,
        at: Location,
        hint: Option<String>,
    },
    /// The request's model id is not known (404 `unknown-model`).
    UnknownModel {
        id: String,
        known: Vec<String>,
        pointer: String,
    },
    /// A route that does not exist (404 `not-found`).
    NotFound { path: String },
    /// A method the route does not have (405 `method-not-allowed`).
    MethodNotAllowed { allowed: &'static str },
    /// No media type the route answers is acceptable to the client's Accept (406
    /// `not-acceptable`).
    NotAcceptable {
        got: String,
        available: &'static [&'static str],
    },
    /// Content-Type not accepted (415 `unsupported-media-type`), of the body or of a part.
    UnsupportedMediaType {
        got: String,
        accepted: &'static str,
        part: Option<String>,
    },
    /// A Content-Encoding (of the body) or Content-Transfer-Encoding (of a part) other than
    /// identity (415 `unsupported-media-type`, RFC 9110 §15.5.16).
    UnsupportedEncoding { got: String, part: Option<String> },
    /// A query string: no route takes one, and options in it would be ignored (400
    /// `invalid-query`).
    QueryNotAccepted { query: String },
    /// A header that must be given at most once is repeated (400 `invalid-header`).
    InvalidHeader { name: &'static str, count: usize },
    /// Body above the limit (413 `body-too-large`).
    BodyTooLarge { limit: usize },
    /// A frame, coordinate or model-size limit (413 `limit-exceeded`).
    LimitExceeded {
        what: &'static str,
        value: usize,
        limit: usize,
        at: Location,
    },
    /// The multipart body is malformed (400 `invalid-multipart`).
    InvalidMultipart {
        detail: String,
        part: Option<String>,
        hint: Option<String>,
    },
    /// An error of the library: kind from `Error::kind()` (422).
    Library { error: Error, at: Location },
    /// No API key (401 `unauthorized`).
    Unauthorized,
    /// A credential that is not one of the service's keys (401 `invalid-token`, RFC 6750 §3.1).
    InvalidToken,
    /// Queue full (503 `overloaded`, `Retry-After`).
    Overloaded { retry_after_s: u64 },
    /// The per-request deadline passed (504 `deadline-exceeded`).
    DeadlineExceeded { deadline_ms: u64 },
    /// The analysis panicked (500 `internal-error`); the service goes on.
    Internal { detail: String },
    /// Shutting down (503 `shutting-down`).
    ShuttingDown,
}

impl ApiError {
    pub fn invalid(
        kind: &'static str,
        detail: impl Into<String>,
        pointer: impl Into<String>,
    ) -> Self {
        ApiError::Invalid {
            kind,
            detail: detail.into(),
            at: Location {
                pointer: Some(pointer.into()),
                ..Location::default()
            },
            hint: None,
        }
    }

    pub fn with_hint(mut self, h: impl Into<String>) -> Self {
        match &mut self {
            ApiError::Invalid { hint, .. }
            | ApiError::InvalidField { hint, .. }
            | ApiError::InvalidMultipart { hint, .. } => *hint = Some(h.into()),
            _ => {}
        }
        self
    }

    /// A library error with what is known of its place in the request.
    pub fn library(error: Error, at: Location) -> Self {
        ApiError::Library { error, at }
    }

    /// The stable kind (last segment of `type`).
    pub fn kind(&self) -> String {
        match self {
            ApiError::InvalidJson { .. } => "invalid-json".into(),
            ApiError::InvalidField { .. } => "invalid-field".into(),
            ApiError::Invalid { kind, .. } => (*kind).into(),
            ApiError::UnknownModel { .. } => "unknown-model".into(),
            ApiError::NotFound { .. } => "not-found".into(),
            ApiError::MethodNotAllowed { .. } => "method-not-allowed".into(),
            ApiError::NotAcceptable { .. } => "not-acceptable".into(),
            ApiError::UnsupportedMediaType { .. } | ApiError::UnsupportedEncoding { .. } => {
                "unsupported-media-type".into()
            }
            ApiError::QueryNotAccepted { .. } => "invalid-query".into(),
            ApiError::BodyTooLarge { .. } => "body-too-large".into(),
            ApiError::LimitExceeded { .. } => "limit-exceeded".into(),
            ApiError::InvalidMultipart { .. } => "invalid-multipart".into(),
            ApiError::InvalidHeader { .. } => "invalid-header".into(),
            ApiError::Library { error, .. } => error.kind(),
            ApiError::Unauthorized => "unauthorized".into(),
            ApiError::InvalidToken => "invalid-token".into(),
            ApiError::Overloaded { .. } => "overloaded".into(),
            ApiError::DeadlineExceeded { .. } => "deadline-exceeded".into(),
            ApiError::Internal { .. } => "internal-error".into(),
            ApiError::ShuttingDown => "shutting-down".into(),
        }
    }

    pub fn status(&self) -> StatusCode {
        match self {
            ApiError::InvalidJson { .. }
            | ApiError::InvalidMultipart { .. }
            | ApiError::InvalidHeader { .. }
            | ApiError::QueryNotAccepted { .. } => StatusCode::BAD_REQUEST,
            ApiError::InvalidField { .. } | ApiError::Invalid { .. } | ApiError::Library { .. } => {
                StatusCode::UNPROCESSABLE_ENTITY
            }
            ApiError::UnknownModel { .. } | ApiError::NotFound { .. } => StatusCode::NOT_FOUND,
            ApiError::MethodNotAllowed { .. } => StatusCode::METHOD_NOT_ALLOWED,
            ApiError::NotAcceptable { .. } => StatusCode::NOT_ACCEPTABLE,
            ApiError::UnsupportedMediaType { .. } | ApiError::UnsupportedEncoding { .. } => {
                StatusCode::UNSUPPORTED_MEDIA_TYPE
            }
            ApiError::BodyTooLarge { .. } | ApiError::LimitExceeded { .. } => {
                StatusCode::PAYLOAD_TOO_LARGE
            }
            ApiError::Unauthorized | ApiError::InvalidToken => StatusCode::UNAUTHORIZED,
            ApiError::Overloaded { .. } | ApiError::ShuttingDown => StatusCode::SERVICE_UNAVAILABLE,
            ApiError::DeadlineExceeded { .. } => StatusCode::GATEWAY_TIMEOUT,
            ApiError::Internal { .. } => StatusCode::INTERNAL_SERVER_ERROR,
        }
    }

    fn title(&self) -> String {
        match self {
            ApiError::InvalidJson { .. } => "The body is not well-formed JSON".into(),
            ApiError::InvalidField { .. } => input_title("invalid-field").into(),
            ApiError::Invalid { kind, .. } => input_title(kind).into(),
            ApiError::UnknownModel { .. } => "Unknown model id".into(),
            ApiError::NotFound { .. } => "No such route".into(),
            ApiError::MethodNotAllowed { .. } => "Method not allowed on this route".into(),
            ApiError::NotAcceptable { .. } => {
                "The answer cannot be given in a media type the client accepts".into()
            }
            ApiError::UnsupportedMediaType { .. } | ApiError::UnsupportedEncoding { .. } => {
                "Unsupported media type or encoding".into()
            }
            ApiError::QueryNotAccepted { .. } => "The route takes no query parameters".into(),
            ApiError::BodyTooLarge { .. } => "Request body too large".into(),
            ApiError::LimitExceeded { .. } => "A size limit of the service is exceeded".into(),
            ApiError::InvalidMultipart { .. } => "Malformed multipart/form-data body".into(),
            ApiError::InvalidHeader { .. } => "A header is repeated".into(),
            ApiError::Library { error, .. } => match error {
                Error::Model { .. } => "The model cannot be used".into(),
                Error::Storage(_) => "A data series or storage file is malformed".into(),
                Error::ExternalLoads(_) => "The external loads are malformed".into(),
                Error::Input(i) => input_title(i.kind).into(),
            },
            ApiError::Unauthorized => "An API key is required".into(),
            ApiError::InvalidToken => "The API key is not accepted".into(),
            ApiError::Overloaded { .. } => "The service is at capacity".into(),
            ApiError::DeadlineExceeded { .. } => {
                "The analysis did not finish before the deadline".into()
            }
            ApiError::Internal { .. } => "Internal error in this analysis".into(),
            ApiError::ShuttingDown => "The service is shutting down".into(),
        }
    }

    /// The problem document (without `instance` and `request_id`, added by the middleware).
    pub fn problem(&self) -> Value {
        let mut p = Map::new();
        p.insert(
            "type".into(),
            json!(format!("{PROBLEM_TYPE_PREFIX}{}", self.kind())),
        );
        p.insert("title".into(), json!(self.title()));
        p.insert("status".into(), json!(self.status().as_u16()));
        let mut loc = Location::default();
        let mut hint: Option<String> = None;
        let detail = match self {
            ApiError::InvalidJson {
                detail,
                line,
                column,
            } => {
                loc.line = Some(*line);
                p.insert("position".into(), json!(column));
                hint =
                    Some("send one JSON object (RFC 8259); NaN and Infinity are not JSON".into());
                detail.clone()
            }
            ApiError::InvalidField {
                detail,
                pointer,
                hint: h,
            } => {
                loc.pointer = Some(pointer.clone());
                hint = h.clone();
                detail.clone()
            }
            ApiError::Invalid {
                detail,
                at,
                hint: h,
                ..
            } => {
                loc = at.clone();
                hint = h.clone();
                detail.clone()
            }
            ApiError::UnknownModel { id, known, pointer } => {
                loc.pointer = Some(pointer.clone());
                hint = Some(format!(
                    "use one of: {} (GET /v1/models), or send the model inline as \"osim\"",
                    known.join(", ")
                ));
                format!("no model with id '{id}'")
            }
            ApiError::NotFound { path } => {
                hint = Some("see GET /openapi.json for the routes".into());
                format!("no route {path}")
            }
            ApiError::MethodNotAllowed { allowed } => format!("allowed: {allowed}"),
            ApiError::NotAcceptable { got, available } => {
                hint = Some(format!(
                    "send Accept: {} (or */*, or no Accept header: {})",
                    available.join(" or "),
                    available[0]
                ));
                format!(
                    "Accept '{got}' matches none of the media types this route answers: {}",
                    available.join(", ")
                )
            }
            ApiError::UnsupportedMediaType {
                got,
                accepted,
                part,
            } => {
                hint = Some(format!("send Content-Type: {accepted}"));
                match part {
                    Some(name) => {
                        loc.part = Some(name.clone());
                        format!("part '{name}' has Content-Type '{got}', not accepted for it")
                    }
                    None => format!("Content-Type '{got}' is not accepted here"),
                }
            }
            ApiError::UnsupportedEncoding { got, part } => match part {
                Some(name) => {
                    loc.part = Some(name.clone());
                    hint = Some("send the part's bytes as they are (multipart/form-data is 8-bit clean, RFC 7578 §4.7)".into());
                    format!(
                        "part '{name}' has Content-Transfer-Encoding '{got}', which is not decoded"
                    )
                }
                None => {
                    hint = Some(
                        "send the body uncompressed, with no Content-Encoding (or identity)".into(),
                    );
                    format!("Content-Encoding '{got}' is not decoded by the service")
                }
            },
            ApiError::QueryNotAccepted { query } => {
                hint = Some("send the options in the body (the JSON request, or the multipart options part)".into());
                format!("the query '?{query}' would be ignored: no route reads query parameters")
            }
            ApiError::InvalidHeader { name, count } => {
                hint = Some(
                    "send each of Content-Type, Content-Length, Authorization and X-Request-Id at most once"
                        .into(),
                );
                let times = if *count == 2 {
                    "twice".to_string()
                } else {
                    format!("{count} times")
                };
                format!("header {name} is given {times}: which one is meant is ambiguous")
            }
            ApiError::BodyTooLarge { limit } => {
                hint = Some(
                    "send fewer frames or a shorter interval, or ask the service's operator to \
                     raise its body limit (GAITDECOMP_BODY_LIMIT)"
                        .into(),
                );
                format!("the request body exceeds the limit of {limit} bytes")
            }
            ApiError::LimitExceeded {
                what,
                value,
                limit,
                at,
            } => {
                loc = at.clone();
                hint = Some("split the trial or raise the service's limit".into());
                format!("{what}: {value} exceeds the limit of {limit}")
            }
            ApiError::InvalidMultipart {
                detail,
                part,
                hint: h,
            } => {
                loc.part = part.clone();
                hint = h.clone();
                detail.clone()
            }
            ApiError::Library { error, at } => {
                loc = at.clone();
                library_location(error, &mut loc, &mut hint)
            }
            ApiError::Unauthorized => {
                hint = Some("send Authorization: Bearer <api key>".into());
                "this route needs an API key".into()
            }
            ApiError::InvalidToken => {
                hint = Some(
                    "send Authorization: Bearer <api key>, a key of the service's API keys file"
                        .into(),
                );
                "the API key sent is not one of the service's keys".into()
            }
            ApiError::Overloaded { retry_after_s } => {
                hint = Some(format!("retry after {retry_after_s} s"));
                "every worker is busy and the queue is full".into()
            }
            ApiError::DeadlineExceeded { deadline_ms } => {
                hint = Some(
                    "send a shorter interval or fewer frames (stride), or ask the service's \
                     operator to raise its deadline (GAITDECOMP_DEADLINE_MS)"
                        .into(),
                );
                format!("the analysis took longer than the deadline of {deadline_ms} ms")
            }
            ApiError::Internal { detail } => detail.clone(),
            ApiError::ShuttingDown => "the service is draining; retry on another replica".into(),
        };
        // Every text that can echo the request (a name, an id, a key, a value) is cut here, in
        // one place, to excerpts: a problem stays short whatever was sent.
        p.insert("detail".into(), json!(excerpted(&detail)));
        if let Some(v) = loc.pointer.filter(|v| !v.is_empty()) {
            p.insert("pointer".into(), json!(excerpted_pointer(&v)));
        }
        if let Some(v) = loc.part {
            p.insert("part".into(), json!(excerpted(&v)));
        }
        if let Some(v) = loc.line {
            p.insert("line".into(), json!(v));
        }
        if let Some(v) = loc.column {
            p.insert("column".into(), json!(excerpted(&v)));
        }
        if let Some(v) = loc.element {
            p.insert("element".into(), json!(excerpted(&v)));
        }
        if let Some(h) = hint {
            p.insert("hint".into(), json!(excerpted(&h)));
        }
        Value::Object(p)
    }
}

/// Fills the location from the library error (file line, column, element) and returns the detail.
fn library_location(error: &Error, loc: &mut Location, hint: &mut Option<String>) -> String {
    match error {
        Error::Model { error: e, .. } => {
            loc.line = loc.line.or(e.line.map(|l| l as usize));
            if loc.element.is_none() {
                loc.element = e.element.clone();
            }
            *hint = e.hint.clone();
            let mut d = String::new();
            if let Some(n) = &e.name {
                d.push_str(&format!("'{n}': "));
            }
            d.push_str(&e.message);
            d
        }
        Error::Storage(e) => {
            loc.line = loc.line.or(e.line);
            if loc.column.is_none() {
                loc.column = e.column.clone();
            }
            *hint = e.hint.as_ref().map(|h| h.render(&WireNames));
            e.message.clone()
        }
        Error::ExternalLoads(e) => match e.as_ref() {
            ExternalLoadsError::Xml {
                line,
                element,
                message,
                hint: h,
                ..
            } => {
                loc.line = loc.line.or(*line);
                if loc.element.is_none() {
                    loc.element = element.clone();
                }
                *hint = h.clone();
                message.clone()
            }
            ExternalLoadsError::Data(s) => {
                loc.line = loc.line.or(s.line);
                if loc.column.is_none() {
                    loc.column = s.column.clone();
                }
                *hint = s.hint.as_ref().map(|h| h.render(&WireNames));
                s.message.clone()
            }
            other => other.to_string(),
        },
        Error::Input(e) => {
            *hint = e.hint.as_ref().map(|h| h.render(&WireNames));
            match &e.location {
                Some(l) if loc.pointer.is_none() && loc.part.is_none() => {
                    format!("{l}: {}", e.message)
                }
                _ => e.message.clone(),
            }
        }
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let status = self.status();
        let body = serde_json::to_vec(&self.problem()).unwrap_or_default();
        let mut r = (status, body).into_response();
        r.headers_mut().insert(
            header::CONTENT_TYPE,
            HeaderValue::from_static("application/problem+json"),
        );
        match &self {
            ApiError::Overloaded { retry_after_s } => {
                if let Ok(v) = HeaderValue::from_str(&retry_after_s.to_string()) {
                    r.headers_mut().insert(header::RETRY_AFTER, v);
                }
            }
            ApiError::ShuttingDown => {
                r.headers_mut()
                    .insert(header::RETRY_AFTER, HeaderValue::from_static("1"));
            }
            ApiError::Unauthorized => {
                r.headers_mut().insert(
                    header::WWW_AUTHENTICATE,
                    HeaderValue::from_static("Bearer realm=\"gaitdecomp\""),
                );
            }
            ApiError::InvalidToken => {
                r.headers_mut().insert(
                    header::WWW_AUTHENTICATE,
                    HeaderValue::from_static(
                        "Bearer realm=\"gaitdecomp\", error=\"invalid_token\"",
                    ),
                );
            }
            ApiError::MethodNotAllowed { allowed } => {
                r.headers_mut()
                    .insert(header::ALLOW, HeaderValue::from_static(allowed));
            }
            _ => {}
        }
        r
    }
}

/// A serde path (`a.b[3].c`) as a JSON pointer (`/a/b/3/c`).
pub fn pointer_of(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut s = String::new();
    for seg in path.iter() {
        s.push('/');
        match seg {
            Segment::Seq { index } => s.push_str(&index.to_string()),
            Segment::Map { key } => s.push_str(&key.replace('~', "~0").replace('/', "~1")),
            Segment::Enum { variant } => s.push_str(variant),
            Segment::Unknown => s.push('?'),
        }
    }
    s
}

/// The title of an input problem type: one per type (RFC 9457: the title does not change
/// from occurrence to occurrence), whether the service or the library found the problem.
fn input_title(kind: &str) -> &'static str {
    match kind {
        "invalid-field" => "A field has the wrong type, is missing or is unknown",
        "bad-interval" => "The interval of frames is not valid",
        "bad-option" => "An option is not valid",
        "bad-filter" => "The filter setting is not valid",
        "bad-kinematics" => "The kinematics are not valid",
        "event-not-found" => "A gait event is not in the trial",
        "missing-input" => "An input the analysis needs is missing",
        "missing-actuator" | "unknown-actuator" => "An actuator force does not match the model",
        "missing-coordinate" | "unknown-coordinate" => "A coordinate does not match the model",
        "unknown-body" | "unknown-contact-body" => "A body does not match the model",
        "invalid-groups" => "The muscle groups are not valid",
        "time-grid-mismatch" | "time-grids-do-not-overlap" | "time-out-of-range" => {
            "The time grids do not fit together"
        }
        "too-few-frames" => "Too few frames",
        "irregular-sampling" => "The kinematics are not uniformly sampled",
        "singular-contact-constraint" | "singular-mass-matrix" => {
            "The equations of motion cannot be solved at a frame"
        }
        "external-loads-data" => "The external loads are malformed",
        "file-unreadable" => "A file cannot be read",
        "invalid-force-element" | "unsupported-force-element" => {
            "A force element of the model cannot be used"
        }
        "invalid-encoding" => "A part is not valid text",
        "invalid-model-reference" => "The model reference is not valid",
        "duplicate-key" => "A JSON object has the same key twice",
        _ => "The inputs do not fit together",
    }
}

/// Parses a JSON body into `T`: syntax errors are 400 `invalid-json`, shape errors 422
/// `invalid-field` with the JSON pointer of the offending field.
pub fn parse_json<T: serde::de::DeserializeOwned>(body: &[u8]) -> Result<T, ApiError> {
    // The typed pass alone on a good body, without tracking where it is (building a `Value`
    // first, or tracking the path of every number, each cost as much as the typed pass itself
    // on an 800 kB trial). Only when it fails is the body read again: as a plain JSON value,
    // to tell a broken body (400, whatever its shape) from a wrong shape (422), and with the
    // path tracked, to say where the shape is wrong.
    // serde keeps the last of a key given twice in a map (a derived struct refuses its own
    // fields twice, with a less useful message): a scan of the body's structure, cheap beside the
    // typed pass, refuses any object with a key twice, whatever the object.
    let mut de = serde_json::Deserializer::from_slice(body);
    if let Ok(v) = T::deserialize(&mut de) {
        if de.end().is_ok() {
            return match duplicate_key(body) {
                Some(e) => Err(e),
                None => Ok(v),
            };
        }
    }
    if let Err(e) = serde_json::from_slice::<serde_json::Value>(body) {
        return Err(ApiError::InvalidJson {
            detail: e.to_string(),
            line: e.line(),
            column: e.column(),
        });
    }
    if let Some(e) = duplicate_key(body) {
        return Err(e);
    }
    let mut de = serde_json::Deserializer::from_slice(body);
    let typed: Result<T, _> = serde_path_to_error::deserialize(&mut de);
    match typed {
        Err(e) => Err(json_error(e)),
        // The typed value parses: what failed is the end of the body (a well-formed value cannot
        // have trailing characters, but the first pass stopped at them).
        Ok(_) => {
            let at = de.end().err();
            Err(ApiError::InvalidJson {
                detail: "trailing characters after the JSON value".into(),
                line: at.as_ref().map_or(0, |e| e.line()),
                column: at.as_ref().map_or(0, |e| e.column()),
            })
        }
    }
}

/// An error of the typed pass on a body that is well-formed JSON (checked after), so every error
/// here is about its shape (serde_json classifies a wrong type for an enum as a syntax error).
fn json_error(e: serde_path_to_error::Error<serde_json::Error>) -> ApiError {
    let pointer = pointer_of(e.path());
    let inner = e.into_inner();
    let msg = inner.to_string();
    // serde's message ends with " at line L column C": drop it, the pointer says where.
    let mut msg = match msg.rfind(" at line ") {
        Some(i) => msg[..i].to_string(),
        None => msg,
    };
    if msg == "expected value" {
        msg = "wrong type: expected one of the documented string values".into();
    }
    let msg = wire_words(&msg);
    let pointer = if pointer.is_empty() {
        "/".to_string()
    } else {
        pointer
    };
    ApiError::InvalidField {
        detail: format!("{pointer}: {msg}"),
        pointer,
        hint: Some("see the request schema in GET /openapi.json".into()),
    }
}

/// serde's message in the words of the wire: the JSON types, not the Rust types they are
/// parsed into (`struct KinematicsJson`, `f64`, `usize`), which a caller neither sent nor can
/// look up (the pointer beside the message says which field).
fn wire_words(msg: &str) -> String {
    let mut out = msg.to_string();
    for (rust, json) in [
        ("expected f64", "expected a number"),
        ("expected f32", "expected a number"),
        ("expected usize", "expected a non-negative whole number"),
        ("expected u64", "expected a non-negative whole number"),
        ("expected u32", "expected a non-negative whole number"),
        ("expected u16", "expected a non-negative whole number"),
        ("expected u8", "expected a non-negative whole number"),
        ("expected i64", "expected a whole number"),
        ("expected i32", "expected a whole number"),
        ("expected a sequence", "expected an array"),
        ("expected a map", "expected an object"),
        ("expected a borrowed string", "expected a string"),
        ("expected unit", "expected null"),
    ] {
        out = out.replace(rust, json);
    }
    // A Rust type's name follows these words: replaced with what it is on the wire.
    for (word, json) in [
        ("untagged enum ", "the documented forms"),
        ("struct variant ", "an object"),
        ("tuple struct ", "an array"),
        ("struct ", "an object"),
        ("enum ", "one of the documented values"),
    ] {
        while let Some(i) = out.find(word) {
            let rest = &out[i + word.len()..];
            let end = rest
                .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
                .unwrap_or(rest.len());
            out = format!("{}{json}{}", &out[..i], &rest[end..]);
        }
    }
    out.replace(
        "any variant of the documented forms",
        "any of the documented forms",
    )
}

/// At most this many characters of one echoed word (a name, an id, a key) in a problem.
pub const EXCERPT_CHARS: usize = 200;
/// At most this many characters in one field of a problem.
pub const FIELD_CHARS: usize = 8192;

const QUOTES: &[char] = &[
    '\'', '"', '`', '(', ')', '[', ']', '{', '}', ',', ';', ':', '.',
];

/// `s` with every word (run of non-blank characters) longer than [`EXCERPT_CHARS`] cut to its
/// first characters, "…" and its length ("'mmmm…' (1900000 characters)"), and the whole cut at
/// [`FIELD_CHARS`] characters the same way.
pub fn excerpted(s: &str) -> String {
    if s.len() <= EXCERPT_CHARS {
        return s.to_string();
    }
    let mut out = String::new();
    for piece in s.split_inclusive(char::is_whitespace) {
        let word = piece.trim_end_matches(char::is_whitespace);
        let blank = &piece[word.len()..];
        if word.len() <= EXCERPT_CHARS || word.chars().count() <= EXCERPT_CHARS {
            out.push_str(piece);
            continue;
        }
        let core = word.trim_start_matches(QUOTES);
        let lead = &word[..word.len() - core.len()];
        let core = core.trim_end_matches(QUOTES);
        let trail = &word[lead.len() + core.len()..];
        let n = core.chars().count();
        let head: String = core.chars().take(EXCERPT_CHARS).collect();
        out.push_str(lead);
        out.push_str(&head);
        if n > EXCERPT_CHARS {
            out.push('…');
        }
        out.push_str(trail);
        if n > EXCERPT_CHARS {
            out.push_str(&format!(" ({n} characters)"));
        }
        out.push_str(blank);
    }
    let n = out.chars().count();
    if n > FIELD_CHARS {
        let mut cut: String = out.chars().take(FIELD_CHARS).collect();
        cut.push_str(&format!("… ({n} characters in all)"));
        return cut;
    }
    out
}

/// A JSON pointer with each segment cut as [`excerpted`] cuts words.
fn excerpted_pointer(p: &str) -> String {
    if p.len() <= EXCERPT_CHARS {
        return p.to_string();
    }
    let segs: Vec<String> = p
        .split('/')
        .map(|seg| {
            let n = seg.chars().count();
            if n <= EXCERPT_CHARS {
                seg.to_string()
            } else {
                let head: String = seg.chars().take(EXCERPT_CHARS).collect();
                format!("{head}… ({n} characters)")
            }
        })
        .collect();
    excerpted(&segs.join("/"))
}

/// The first key given twice in one object of `body` (well-formed JSON, already checked), as a
/// 422 `duplicate-key` at the pointer of that object. One pass over the bytes with no allocation
/// but a set of keys per object; runs of numbers, blanks and commas in arrays are skipped through
/// a table (0.85 ms for a 2.5 MB trial whose typed pass takes 6 ms). Only on a duplicate is the
/// body read again, to say where.
pub fn duplicate_key(body: &[u8]) -> Option<ApiError> {
    let (at, key) = first_duplicate(body)?;
    Some(duplicate(&pointer_of_object_at(body, at), &key, body, at))
}

/// Bytes that need no attention inside an array (numbers, blanks, literals, commas).
const PLAIN_IN_ARRAY: [bool; 256] = {
    let mut t = [true; 256];
    t[b'"' as usize] = false;
    t[b'{' as usize] = false;
    t[b'}' as usize] = false;
    t[b'[' as usize] = false;
    t[b']' as usize] = false;
    t
};

/// The end (index of the closing quote) of the string whose opening quote is at `i`, and whether
/// it has escapes.
fn string_end(body: &[u8], i: usize) -> (usize, bool) {
    let mut j = i + 1;
    let mut escaped = false;
    while j < body.len() && body[j] != b'"' {
        if body[j] == b'\\' {
            escaped = true;
            j += 1;
        }
        j += 1;
    }
    (j.min(body.len()), escaped)
}

/// A key as its text (escapes resolved only when it has any).
fn key_text(body: &[u8], i: usize, j: usize, escaped: bool) -> std::borrow::Cow<'_, [u8]> {
    use std::borrow::Cow;
    if escaped {
        if let Ok(s) = serde_json::from_slice::<String>(&body[i..(j + 1).min(body.len())]) {
            return Cow::Owned(s.into_bytes());
        }
    }
    Cow::Borrowed(&body[i + 1..j])
}

/// Where (the opening quote) and which key is first given twice in one object.
fn first_duplicate(body: &[u8]) -> Option<(usize, Vec<u8>)> {
    use std::collections::HashSet;
    struct Object<'a> {
        keys: HashSet<std::borrow::Cow<'a, [u8]>>,
        expect_key: bool,
    }
    // None: an array.
    let mut stack: Vec<Option<Object>> = Vec::new();
    let n = body.len();
    let mut i = 0;
    while i < n {
        match body[i] {
            b'"' => {
                let (j, escaped) = string_end(body, i);
                if let Some(Some(o)) = stack.last_mut() {
                    if o.expect_key {
                        let k = key_text(body, i, j, escaped);
                        if o.keys.contains(&k) {
                            return Some((i, k.into_owned()));
                        }
                        o.keys.insert(k);
                        o.expect_key = false;
                    }
                }
                i = j;
            }
            b'{' => stack.push(Some(Object {
                keys: HashSet::new(),
                expect_key: true,
            })),
            b'[' => stack.push(None),
            b'}' | b']' => {
                stack.pop();
            }
            b',' => {
                if let Some(Some(o)) = stack.last_mut() {
                    o.expect_key = true;
                }
            }
            _ => {}
        }
        i += 1;
        if let Some(None) = stack.last() {
            i += body[i.min(n)..]
                .iter()
                .position(|&b| !PLAIN_IN_ARRAY[b as usize])
                .unwrap_or(n - i.min(n));
        }
    }
    None
}

/// The JSON pointer of the object holding the byte at `at` (read again from the start, tracking
/// keys and indices).
fn pointer_of_object_at(body: &[u8], at: usize) -> String {
    enum Frame<'a> {
        Object(std::borrow::Cow<'a, [u8]>, bool),
        Array(usize),
    }
    let mut stack: Vec<Frame> = Vec::new();
    let mut i = 0;
    while i < at.min(body.len()) {
        match body[i] {
            b'"' => {
                let (j, escaped) = string_end(body, i);
                if let Some(Frame::Object(key, expect_key)) = stack.last_mut() {
                    if *expect_key {
                        *key = key_text(body, i, j, escaped);
                        *expect_key = false;
                    }
                }
                i = j;
            }
            b'{' => stack.push(Frame::Object(std::borrow::Cow::Borrowed(&[]), true)),
            b'[' => stack.push(Frame::Array(0)),
            b'}' | b']' => {
                stack.pop();
            }
            b',' => match stack.last_mut() {
                Some(Frame::Object(_, expect_key)) => *expect_key = true,
                Some(Frame::Array(index)) => *index += 1,
                None => {}
            },
            _ => {}
        }
        i += 1;
    }
    let mut p = String::new();
    for f in &stack[..stack.len().saturating_sub(1)] {
        p.push('/');
        match f {
            Frame::Object(key, _) => p.push_str(
                &String::from_utf8_lossy(key)
                    .replace('~', "~0")
                    .replace('/', "~1"),
            ),
            Frame::Array(index) => p.push_str(&index.to_string()),
        }
    }
    if p.is_empty() {
        p.push('/');
    }
    p
}

/// The problem, with the line of the second occurrence.
fn duplicate(pointer: &str, key: &[u8], body: &[u8], at: usize) -> ApiError {
    let line = 1 + body[..at].iter().filter(|&&b| b == b'\n').count();
    let key = String::from_utf8_lossy(key);
    ApiError::Invalid {
        kind: "duplicate-key",
        detail: format!(
            "key '{key}' is given twice in the object at {pointer} (again at line {line})"
        ),
        at: Location {
            pointer: Some(pointer.to_string()),
            line: Some(line),
            ..Location::default()
        },
        hint: Some(
            "give each key of an object once: which of two values is meant is ambiguous (RFC 8259 §4), so neither is kept"
                .into(),
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::{wire_words, PROBLEM_KINDS};

    /// The string literals after each of `marks` in `text`.
    fn literals_after(text: &str, marks: &[&str]) -> Vec<String> {
        let mut out = Vec::new();
        for m in marks {
            for (i, _) in text.match_indices(m) {
                let rest =
                    text[i + m.len()..].trim_start_matches(|c: char| c == '{' || c.is_whitespace());
                if let Some(r) = rest.strip_prefix('"') {
                    out.push(r[..r.find('"').unwrap()].to_string());
                }
            }
        }
        out
    }

    /// Every kind the service's sources give a problem is listed, and every listed kind is
    /// given somewhere.
    #[test]
    fn problem_kinds_are_the_sources_kinds() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/src/service");
        let (mut strict, mut any) = (Vec::new(), Vec::new());
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            let text = std::fs::read_to_string(&p).unwrap();
            // (this test's own text names the marks)
            let text = match text.find("#[cfg(test)]") {
                Some(i) => &text[..i],
                None => &text,
            };
            strict.extend(literals_after(text, &["ApiError::invalid("]));
            any.extend(literals_after(text, &["kind: ", "=> ", "| "]));
        }
        // the arms of `fn kind`
        let text = include_str!("error.rs");
        let start = text.find("pub fn kind(&self)").unwrap();
        let end = start + text[start..].find("pub fn status").unwrap();
        strict.extend(literals_after(&text[start..end], &["=> "]));
        for k in &strict {
            assert!(PROBLEM_KINDS.contains(&k.as_str()), "{k} is not listed");
        }
        for k in PROBLEM_KINDS {
            assert!(
                strict.iter().chain(&any).any(|o| o == k),
                "{k} is listed but never given"
            );
        }
    }

    #[test]
    fn rust_types_become_json_types() {
        assert_eq!(
            wire_words("invalid type: string \"x\", expected struct EventsJson"),
            "invalid type: string \"x\", expected an object"
        );
        assert_eq!(
            wire_words("invalid type: string \"x\", expected f64"),
            "invalid type: string \"x\", expected a number"
        );
        assert_eq!(
            wire_words("invalid value: integer `-1`, expected usize"),
            "invalid value: integer `-1`, expected a non-negative whole number"
        );
        assert_eq!(
            wire_words("data did not match any variant of untagged enum X"),
            "data did not match any of the documented forms"
        );
    }
}
