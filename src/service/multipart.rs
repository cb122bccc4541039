//! `multipart/form-data` requests of both analyses: the files a lab has (.osim, IK/CMC
//! .sto/.mot, actuator forces, ExternalLoads .xml + its GRF data, CMC actuator .xml) with the
//! options as a JSON part, parsed into the same domain types as the JSON requests. The parts
//! are the same for both; only the `options` part differs ([`MultipartOptions`],
//! [`IaaMultipartOptions`]).

use std::collections::BTreeMap;

use axum::http::HeaderMap;
use serde::Deserialize;

use crate::io::external_loads::ExternalLoads;
use crate::io::storage::Storage;
use crate::pipeline::IaaOptions;
use crate::service::error::{parse_json, ApiError};
use crate::service::models::Registry;
use crate::service::request::{
    iaa_job, locate, parse_inline_at, positions_args, trial_inputs, AngleUnitJson, ContactJson,
    EventsJson, FilterJson, ForcesFromJson, GroupsJson, IaaJob, IntegrationJson, IntervalJson,
    Limits, PositionsFields, PositionsJob, Prepared, SideJson,
};
use crate::Error;

/// The parts accepted, each at most once.
pub const PARTS: &[&str] = &[
    "options",
    "model",
    "actuators",
    "kinematics",
    "speeds",
    "accelerations",
    "forces",
    "external_loads",
    "grf",
];

/// The media types of the `options` part (or none: a part without a Content-Type).
pub const OPTIONS_MEDIA_TYPES: &[&str] = &["application/json", "text/plain"];

/// The media types of the file parts (or none), besides any `text/*`: what browsers and curl
/// label .sto, .mot, .osim and .xml files with. The contents are read as UTF-8 text whatever
/// the label; a `charset` other than UTF-8 (or its subset US-ASCII) is refused.
pub const FILE_MEDIA_TYPES: &[&str] = &["text/*", "application/xml", "application/octet-stream"];

/// Refuses a part whose Content-Type is not one of its kind's (415, the part named).
/// Whether a Content-Type's `charset` parameter, if any, is UTF-8 (or US-ASCII, its subset): the
/// service reads every body and part as UTF-8.
pub fn charset_is_utf8(content_type: &str) -> bool {
    content_type
        .split(';')
        .skip(1)
        .all(|param| match param.split_once('=') {
            Some((k, v)) if k.trim().eq_ignore_ascii_case("charset") => {
                let v = v.trim().trim_matches('"');
                ["utf-8", "utf8", "us-ascii"]
                    .iter()
                    .any(|c| v.eq_ignore_ascii_case(c))
            }
            _ => true,
        })
}

fn check_part_type(name: &str, ct: Option<String>) -> Result<(), ApiError> {
    let Some(full) = ct else { return Ok(()) };
    let essence = full
        .split(';')
        .next()
        .unwrap_or("")
        .trim()
        .to_ascii_lowercase();
    let (ok, accepted) = if name == "options" {
        (
            OPTIONS_MEDIA_TYPES.contains(&essence.as_str()),
            "application/json (or text/plain, or none) for the options part",
        )
    } else {
        (
            essence.starts_with("text/") || FILE_MEDIA_TYPES.contains(&essence.as_str()),
            "text/plain (any text/*, application/xml, application/octet-stream, or none) for a file part: the file as UTF-8 text",
        )
    };
    if ok && charset_is_utf8(&full) {
        return Ok(());
    }
    Err(ApiError::UnsupportedMediaType {
        got: full,
        accepted,
        part: Some(name.to_string()),
    })
}

/// The `options` part of a multipart induced position analysis.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MultipartOptions {
    pub model_id: Option<String>,
    /// `{"from": "static_optimization"}`: compute the actuator forces (no `forces` part).
    pub actuator_forces: Option<ForcesFromOnly>,
    pub angle_unit: Option<AngleUnitJson>,
    pub contact: Option<ContactJson>,
    pub filter: Option<FilterJson>,
    pub interval: Option<IntervalJson>,
    pub side: Option<SideJson>,
    pub stride: Option<usize>,
    pub integration: Option<IntegrationJson>,
    pub groups: Option<GroupsJson>,
    pub events: Option<EventsJson>,
    pub induced_velocities: Option<bool>,
    pub time_series: Option<bool>,
    pub residual_threshold_deg: Option<f64>,
}

/// The `options` part of a multipart induced acceleration analysis.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IaaMultipartOptions {
    pub model_id: Option<String>,
    /// `{"from": "static_optimization"}`: compute the actuator forces (no `forces` part).
    pub actuator_forces: Option<ForcesFromOnly>,
    pub angle_unit: Option<AngleUnitJson>,
    pub contact: Option<ContactJson>,
    pub filter: Option<FilterJson>,
    pub interval: Option<IntervalJson>,
    pub joint_moments: Option<bool>,
}

/// The options part's `actuator_forces`: only where they come from (the forces themselves
/// are the `forces` part).
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForcesFromOnly {
    pub from: ForcesFromJson,
}

/// The options both analyses read while preparing the inputs.
struct Common<'a> {
    estimate_forces: bool,
    model_id: &'a Option<String>,
    angle_unit: Option<AngleUnitJson>,
    contact: &'a Option<ContactJson>,
    filter: &'a Option<FilterJson>,
}

/// The parts as text, read on the async side (no parsing of their contents yet).
pub struct Parts {
    pub parts: BTreeMap<String, String>,
    /// The parts' file names, where the client gave one (the HTML report names the model and
    /// the trial by them, as the CLI names them by its files').
    pub file_names: BTreeMap<String, String>,
}

fn bad(detail: impl Into<String>, part: Option<&str>) -> ApiError {
    ApiError::InvalidMultipart {
        detail: detail.into(),
        part: part.map(str::to_string),
        hint: None,
    }
}

/// Reads the parts of a multipart body (already limited in size by the caller, whose limit is
/// the only one: multer with no constraints of its own, so a body within the service's limit is
/// never refused for its size).
pub async fn read_parts(headers: &HeaderMap, body: axum::body::Bytes) -> Result<Parts, ApiError> {
    let content_type = headers
        .get(axum::http::header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .unwrap_or("");
    let boundary = multer::parse_boundary(content_type).map_err(|e| {
        bad(
            format!("multipart/form-data without a usable boundary: {e}"),
            None,
        )
    })?;
    let stream = futures_util::stream::once(async move {
        Ok::<axum::body::Bytes, std::convert::Infallible>(body)
    });
    let mut mp = multer::Multipart::new(stream, boundary);
    let mut parts = BTreeMap::new();
    let mut file_names = BTreeMap::new();
    loop {
        let field = match mp.next_field().await {
            Ok(Some(f)) => f,
            Ok(None) => break,
            Err(e) => return Err(bad(format!("malformed multipart body: {e}"), None)),
        };
        let name = field.name().unwrap_or_default().to_string();
        if !PARTS.contains(&name.as_str()) {
            return Err(bad(format!("unknown part '{name}'"), Some(&name))
                .with_hint(format!("the parts are: {}", PARTS.join(", "))));
        }
        if parts.contains_key(&name) {
            return Err(bad(format!("part '{name}' is given twice"), Some(&name))
                .with_hint("send each part at most once"));
        }
        check_part_type(&name, field.content_type().map(|m| m.to_string()))?;
        if let Some(cte) = field.headers().get("content-transfer-encoding") {
            let cte = String::from_utf8_lossy(cte.as_bytes()).trim().to_string();
            if !["7bit", "8bit", "binary"]
                .iter()
                .any(|c| cte.eq_ignore_ascii_case(c))
            {
                return Err(ApiError::UnsupportedEncoding {
                    got: cte,
                    part: Some(name),
                });
            }
        }
        if let Some(f) = field.file_name().filter(|f| !f.is_empty()) {
            file_names.insert(name.clone(), f.to_string());
        }
        let data = field
            .bytes()
            .await
            .map_err(|e| bad(format!("cannot read part '{name}': {e}"), Some(&name)))?;
        let text = String::from_utf8(data.to_vec()).map_err(|e| {
            bad(format!("part '{name}' is not UTF-8 text: {e}"), Some(&name)).with_hint(
                "send the file as UTF-8 text (OpenSim writes its files in UTF-8 or ASCII)",
            )
        })?;
        parts.insert(name, text);
    }
    Ok(Parts { parts, file_names })
}

fn lib(e: Error) -> ApiError {
    let at = locate(&e, "options#");
    ApiError::library(e, at)
}

impl Parts {
    fn required(&self, name: &str, what: &str) -> Result<&str, ApiError> {
        self.parts
            .get(name)
            .map(String::as_str)
            .ok_or_else(|| bad(format!("part '{name}' ({what}) is missing"), Some(name)))
    }

    fn storage(&self, name: &str, what: &str) -> Result<Storage, ApiError> {
        Storage::parse(self.required(name, what)?, name).map_err(|e| lib(e.into()))
    }

    /// The options part as `T` (all defaults when absent).
    fn options<T: serde::de::DeserializeOwned + Default>(&self) -> Result<T, ApiError> {
        match self.parts.get("options") {
            Some(t) => parse_json(t.as_bytes()).map_err(in_options_part),
            None => Ok(T::default()),
        }
    }

    /// The part both analyses share: model, kinematics (u and u̇ from the parts, or derived
    /// from q), actuator forces, external loads, contact.
    fn prepare(
        &self,
        o: Common,
        registry: &Registry,
        limits: &Limits,
    ) -> Result<(Prepared, IaaOptions), ApiError> {
        let (model_id, model) = match (o.model_id, self.parts.get("model")) {
            (Some(id), None) => {
                let entry = registry.get(id).ok_or_else(|| ApiError::UnknownModel {
                    id: id.clone(),
                    known: registry.ids(),
                    pointer: "options#/model_id".into(),
                })?;
                let mut m = (*entry.model).clone();
                if let Some(a) = self.parts.get("actuators") {
                    crate::commands::add_actuators(&mut m, a, &format!("'{id}'"), "actuators")
                        .map_err(lib)?;
                }
                (id.clone(), m)
            }
            (None, Some(osim)) => {
                let size = osim.len() + self.parts.get("actuators").map_or(0, |a| a.len());
                if size > limits.max_model_bytes {
                    return Err(ApiError::LimitExceeded {
                        what: "model bytes",
                        value: size,
                        limit: limits.max_model_bytes,
                        at: crate::service::error::Location {
                            part: Some("model".into()),
                            ..Default::default()
                        },
                    });
                }
                let m = parse_inline_at(
                    osim,
                    self.parts.get("actuators").map(String::as_str),
                    "model",
                    "actuators",
                )?;
                ("inline".into(), m)
            }
            (Some(_), Some(_)) => {
                return Err(bad("give either the 'model' part or options.model_id, not both", Some("model")))
            }
            (None, None) => {
                return Err(bad(
                    "the model is missing: send the .osim as part 'model', or a registered id as options.model_id",
                    Some("model"),
                ))
            }
        };
        let q = self.storage("kinematics", "generalized coordinates .sto/.mot")?;
        let rates = match (self.parts.get("speeds"), self.parts.get("accelerations")) {
            (None, None) => None,
            (Some(u), Some(ud)) => Some((
                Storage::parse(u, "speeds").map_err(|e| lib(e.into()))?,
                Storage::parse(ud, "accelerations").map_err(|e| lib(e.into()))?,
            )),
            (u, _) => {
                let missing = if u.is_none() {
                    "speeds"
                } else {
                    "accelerations"
                };
                return Err(bad(
                    format!("part '{missing}' is missing: give both speeds and accelerations (the .sto files on the kinematics' grid), or neither (then they are derived from the kinematics part)"),
                    Some(missing),
                ));
            }
        };
        let mut sizes = vec![("kinematics", q.n_rows())];
        if let Some((u, ud)) = &rates {
            sizes.extend([("speeds", u.n_rows()), ("accelerations", ud.n_rows())]);
        }
        for (name, rows) in sizes {
            if rows > limits.max_frames {
                return Err(ApiError::LimitExceeded {
                    what: "kinematics frames",
                    value: rows,
                    limit: limits.max_frames,
                    at: crate::service::error::Location {
                        part: Some(name.into()),
                        ..Default::default()
                    },
                });
            }
        }
        let forces = match self.parts.get("forces") {
            Some(_) if o.estimate_forces => {
                return Err(bad(
                    "part 'forces' is given and options.actuator_forces asks for the forces to be computed: send one or the other",
                    Some("forces"),
                ))
            }
            Some(t) => Some(Storage::parse(t, "forces").map_err(|e| lib(e.into()))?),
            None => None,
        };
        let xml = self.required("external_loads", "ExternalLoads .xml")?;
        let (specs, _datafile) =
            ExternalLoads::parse_xml(xml, "external_loads").map_err(|e| lib(e.into()))?;
        let data = self.storage(
            "grf",
            "the ground reaction data (the ExternalLoads datafile)",
        )?;
        let external = ExternalLoads::from_parts(specs, data).map_err(|e| lib(e.into()))?;
        let mut iaa = IaaOptions {
            angles: o.angle_unit.map(|a| a.unit()),
            estimate_forces: o.estimate_forces,
            ..IaaOptions::default()
        };
        crate::service::request::apply_contact(o.contact, &mut iaa, "options#")
            .map_err(in_options_part)?;
        let model_name = model.name.clone();
        let inputs = trial_inputs(model, q, rates, external, &mut iaa, o.filter, "options#")
            .map_err(in_options_part)?;
        Ok((
            Prepared {
                model_id,
                model_name,
                inputs,
                forces,
                estimate_forces: o.estimate_forces,
                options_at: "options#",
            },
            iaa,
        ))
    }

    /// The induced position analysis of these parts.
    pub fn into_positions_job(
        self,
        registry: &Registry,
        limits: &Limits,
    ) -> Result<PositionsJob, ApiError> {
        let options: MultipartOptions = self.options()?;
        let common = Common {
            estimate_forces: options.actuator_forces.is_some(),
            model_id: &options.model_id,
            angle_unit: options.angle_unit,
            contact: &options.contact,
            filter: &options.filter,
        };
        let (prepared, iaa) = self.prepare(common, registry, limits)?;
        let po = PositionsFields {
            contact: options.contact.clone(),
            interval: options.interval.clone(),
            side: options.side,
            stride: options.stride,
            integration: options.integration,
            groups: options.groups.clone(),
            events: options.events.clone(),
            induced_velocities: options.induced_velocities,
            time_series: options.time_series,
            residual_threshold_deg: options.residual_threshold_deg,
        };
        let (iaa, options, overrides) =
            positions_args(&po, iaa, "options#").map_err(in_options_part)?;
        Ok(PositionsJob {
            prepared,
            overrides,
            iaa,
            options,
        })
    }

    /// The induced acceleration analysis of these parts.
    pub fn into_iaa_job(self, registry: &Registry, limits: &Limits) -> Result<IaaJob, ApiError> {
        let options: IaaMultipartOptions = self.options()?;
        let common = Common {
            estimate_forces: options.actuator_forces.is_some(),
            model_id: &options.model_id,
            angle_unit: options.angle_unit,
            contact: &options.contact,
            filter: &options.filter,
        };
        let (prepared, iaa) = self.prepare(common, registry, limits)?;
        let job = iaa_job(
            prepared,
            iaa,
            options.interval,
            options.joint_moments,
            "options#",
        )
        .map_err(in_options_part)?;
        if !job.options.joint_moments
            && job.prepared.forces.is_none()
            && !job.prepared.estimate_forces
        {
            return Err(bad(
                "part 'forces' (actuator forces .sto, e.g. Actuation_force.sto) is missing: it is required unless options.joint_moments is true or options.actuator_forces is {\"from\": \"static_optimization\"}",
                Some("forces"),
            ));
        }
        Ok(job)
    }
}

/// Errors of the options part: located in part `options` (pointer inside it).
fn in_options_part(e: ApiError) -> ApiError {
    match e {
        ApiError::InvalidJson { detail, .. } => ApiError::InvalidMultipart {
            detail: format!("part 'options' is not well-formed JSON: {detail}"),
            part: Some("options".into()),
            hint: Some("the options part is one JSON object (RFC 8259)".into()),
        },
        ApiError::InvalidField {
            detail,
            pointer,
            hint,
        } => ApiError::Invalid {
            kind: "invalid-field",
            detail: format!("part 'options': {detail}"),
            at: crate::service::error::Location {
                part: Some("options".into()),
                pointer: Some(pointer),
                ..Default::default()
            },
            hint,
        },
        ApiError::Invalid {
            kind,
            detail,
            mut at,
            hint,
        } => {
            if let Some(p) = at.pointer.take() {
                at.pointer = Some(p.trim_start_matches("options#").to_string());
                at.part = Some("options".into());
            }
            ApiError::Invalid {
                kind,
                detail,
                at,
                hint,
            }
        }
        other => other,
    }
}
