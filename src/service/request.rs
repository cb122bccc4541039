//! The JSON request types of the API (units in the field names) and their parsing into the
//! library's domain types ("parse, don't validate"): once a request is a [`PositionsJob`] or
//! an [`IaaJob`], it is a valid input of the analysis.

use std::collections::BTreeMap;

use serde::Deserialize;

use crate::analysis::events::EndEvent;
use crate::analysis::groups::{GroupOverrides, Side};
use crate::analysis::integration::Integration;
use crate::analysis::{ContactModel, SwitchRule};
use crate::io::external_loads::{ExternalForceSpec, ExternalLoads};
use crate::io::storage::Storage;
use crate::model::Model;
use crate::pipeline::{IaaOptions, Interval, PositionsOptions, TrialInputs};
use crate::service::error::{ApiError, Location};
use crate::service::models::{parse_inline, Registry};
use crate::trial::angle_units::AngleUnit;
use crate::Error;

/// The model of a request: a registered id, or the `.osim` text inline.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelRef {
    pub id: Option<String>,
    pub osim: Option<String>,
    pub actuators_xml: Option<String>,
}

/// The unit of rotational coordinates (and their speeds, accelerations).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AngleUnitJson {
    Deg,
    Rad,
}

impl AngleUnitJson {
    pub fn unit(self) -> AngleUnit {
        match self {
            AngleUnitJson::Deg => AngleUnit::Degrees,
            AngleUnitJson::Rad => AngleUnit::Radians,
        }
    }
}

/// Kinematics on one time grid, one series per coordinate (by the model's names). Speeds and
/// accelerations both, or neither: then they are derived from the coordinates (see [`FilterJson`]).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KinematicsJson {
    pub time_s: Vec<f64>,
    pub angle_unit: AngleUnitJson,
    pub coordinates: BTreeMap<String, Vec<f64>>,
    pub speeds: Option<BTreeMap<String, Vec<f64>>>,
    pub accelerations: Option<BTreeMap<String, Vec<f64>>>,
}

/// The low-pass filter on q when speeds and accelerations are derived from it (the CLI's
/// `--filter-hz` / `--no-filter`): a zero-lag Butterworth at `cutoff_Hz` (default 6 Hz), or
/// none with `enabled: false`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FilterJson {
    pub enabled: Option<bool>,
    #[serde(rename = "cutoff_Hz")]
    pub cutoff_hz: Option<f64>,
}

/// Actuator forces by actuator name (N; N·m for torque and coordinate actuators), or how to
/// compute them: `{"from": "static_optimization"}`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorForcesJson {
    pub from: Option<ForcesFromJson>,
    pub time_s: Option<Vec<f64>>,
    #[serde(rename = "forces_N")]
    pub forces_n: Option<BTreeMap<String, Vec<f64>>>,
}

/// Where the actuator forces come from when they are not sent.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ForcesFromJson {
    /// OpenSim 4.6's Static Optimization at the analysed frames.
    StaticOptimization,
}

/// Three series.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Xyz {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub z: Vec<f64>,
}

/// One external force (OpenSim's ExternalForce), its series on the loads' time grid.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExternalForceJson {
    pub name: Option<String>,
    pub applied_to_body: String,
    pub force_expressed_in_body: Option<String>,
    pub point_expressed_in_body: Option<String>,
    #[serde(rename = "force_N")]
    pub force_n: Option<Xyz>,
    pub point_m: Option<Xyz>,
    #[serde(rename = "torque_Nm")]
    pub torque_nm: Option<Xyz>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExternalLoadsJson {
    pub time_s: Vec<f64>,
    pub forces: Vec<ExternalForceJson>,
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ContactKind {
    Rolling,
    Weld,
    Point,
    None,
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RuleJson {
    Norm,
    Vertical,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactJson {
    pub model: Option<ContactKind>,
    pub bodies: Option<Vec<String>>,
    #[serde(rename = "force_threshold_N")]
    pub force_threshold_n: Option<f64>,
    pub switching_rule: Option<RuleJson>,
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StartEventJson {
    ToeOff,
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EndEventJson {
    PeakKneeFlexion,
    HeelStrike,
}

/// The frames analysed: `from_s`/`to_s`, or `times_s`, or (induced positions) gait events.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntervalJson {
    pub from_s: Option<f64>,
    pub to_s: Option<f64>,
    pub times_s: Option<Vec<f64>>,
    pub start_event: Option<StartEventJson>,
    pub end_event: Option<EndEventJson>,
}

#[derive(Debug, Clone, Copy, Deserialize)]
pub enum SideJson {
    #[serde(rename = "r")]
    R,
    #[serde(rename = "l")]
    L,
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum IntegrationJson {
    Trapezoid,
    Cubic,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroupsJson {
    pub anatomical: Option<BTreeMap<String, Vec<String>>>,
    pub custom: Option<BTreeMap<String, Vec<String>>>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EventsJson {
    #[serde(rename = "threshold_N")]
    pub threshold_n: Option<f64>,
    #[serde(rename = "hysteresis_N")]
    pub hysteresis_n: Option<f64>,
}

/// The options of an induced position analysis, gathered from where a request gives them
/// (the JSON body's fields, or the multipart `options` part: both keep their own field lists,
/// since serde's `flatten` does not combine with `deny_unknown_fields`).
#[derive(Debug, Clone, Default)]
pub struct PositionsFields {
    pub contact: Option<ContactJson>,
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

/// `POST /v1/induced-positions` (JSON).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PositionsRequest {
    pub model: ModelRef,
    pub kinematics: KinematicsJson,
    pub actuator_forces: Option<ActuatorForcesJson>,
    pub external_loads: ExternalLoadsJson,
    pub contact: Option<ContactJson>,
    pub interval: Option<IntervalJson>,
    pub side: Option<SideJson>,
    pub stride: Option<usize>,
    pub integration: Option<IntegrationJson>,
    pub groups: Option<GroupsJson>,
    pub events: Option<EventsJson>,
    pub induced_velocities: Option<bool>,
    pub time_series: Option<bool>,
    pub residual_threshold_deg: Option<f64>,
    pub filter: Option<FilterJson>,
}

/// `POST /v1/induced-accelerations` (JSON).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IaaRequest {
    pub model: ModelRef,
    pub kinematics: KinematicsJson,
    pub actuator_forces: Option<ActuatorForcesJson>,
    pub external_loads: ExternalLoadsJson,
    pub contact: Option<ContactJson>,
    pub interval: Option<IntervalJson>,
    pub joint_moments: Option<bool>,
    pub filter: Option<FilterJson>,
}

/// `POST /v1/models/inspect`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InspectRequest {
    pub osim: String,
    pub actuators_xml: Option<String>,
}

/// Limits applied while parsing.
#[derive(Debug, Clone, Copy)]
pub struct Limits {
    pub max_frames: usize,
    pub max_coordinates: usize,
    pub max_model_bytes: usize,
}

/// Inputs in memory, mapped onto the model.
pub struct Prepared {
    pub model_id: String,
    pub model_name: String,
    pub inputs: TrialInputs,
    pub forces: Option<Storage>,
    /// The forces are to be computed by static optimization (`forces` is then None).
    pub estimate_forces: bool,
    /// Where the request's options are, for locating the analysis' errors: `""` (the JSON
    /// body) or `"options#"` (the multipart `options` part).
    pub options_at: &'static str,
}

/// A valid induced position analysis.
pub struct PositionsJob {
    pub prepared: Prepared,
    pub overrides: GroupOverrides,
    /// The inputs' and forces' options.
    pub iaa: IaaOptions,
    pub options: PositionsOptions,
}

/// A valid induced acceleration analysis.
pub struct IaaJob {
    pub prepared: Prepared,
    pub options: IaaOptions,
}

/// Where a location named by the library (a storage source, a CLI option) is in the request.
/// Sources starting with `/` are JSON pointers; other sources are multipart part names.
pub fn locate(error: &Error, options_prefix: &str) -> Location {
    let source = match error {
        Error::Model { source_name, .. } => Some(source_name.clone()),
        Error::Storage(s) => Some(s.source.clone()),
        Error::ExternalLoads(e) => match e.as_ref() {
            crate::io::external_loads::ExternalLoadsError::Xml { source, .. } => {
                Some(source.clone())
            }
            crate::io::external_loads::ExternalLoadsError::Data(s) => Some(s.source.clone()),
            crate::io::external_loads::ExternalLoadsError::Columns { data_source, .. } => {
                Some(data_source.clone())
            }
        },
        Error::Input(i) => i.location.clone().or_else(|| {
            i.field
                .and_then(|f| crate::service::names::pointer(f, options_prefix))
        }),
    };
    let mut loc = Location::default();
    let column = match error {
        Error::Storage(s) => s.column.clone(),
        _ => None,
    };
    if let Some(s) = source {
        if s.starts_with('/') {
            let mut p = s;
            if let Some(c) = &column {
                if c == "time" {
                    p = time_pointer(&p);
                } else {
                    p = format!("{p}/{}", escape(c));
                }
            }
            loc.pointer = Some(p);
        } else if let Some((part, pointer)) = s.split_once("#") {
            loc.part = Some(part.to_string());
            loc.pointer = Some(pointer.to_string());
        } else if !s.is_empty() {
            loc.part = Some(s);
        }
    }
    loc
}

/// The pointer of the time series that belongs to a series map (`/kinematics/speeds` → `/kinematics/time_s`).
fn time_pointer(p: &str) -> String {
    match p.rsplit_once('/') {
        Some((parent, _)) if p.starts_with("/kinematics") => format!("{parent}/time_s"),
        _ => format!("{p}/time_s"),
    }
}

fn escape(s: &str) -> String {
    s.replace('~', "~0").replace('/', "~1")
}

fn lib(e: Error, prefix: &str) -> ApiError {
    let at = locate(&e, prefix);
    ApiError::library(e, at)
}

fn limit(what: &'static str, value: usize, limit: usize, pointer: &str) -> Result<(), ApiError> {
    if value > limit {
        return Err(ApiError::LimitExceeded {
            what,
            value,
            limit,
            at: Location {
                pointer: Some(pointer.to_string()),
                ..Location::default()
            },
        });
    }
    Ok(())
}

/// The model of a request, owned.
fn resolve_model(
    m: &ModelRef,
    registry: &Registry,
    limits: &Limits,
) -> Result<(String, Model), ApiError> {
    match (&m.id, &m.osim) {
        (Some(id), None) => {
            let entry = registry.get(id).ok_or_else(|| ApiError::UnknownModel {
                id: id.clone(),
                known: registry.ids(),
                pointer: "/model/id".into(),
            })?;
            let mut model = (*entry.model).clone();
            if let Some(a) = &m.actuators_xml {
                limit("actuator file bytes", a.len(), limits.max_model_bytes, "/model/actuators_xml")?;
                crate::commands::add_actuators(
                    &mut model,
                    a,
                    &format!("'{id}'"),
                    "/model/actuators_xml",
                )
                .map_err(|e| lib(e, ""))?;
            }
            Ok((id.clone(), model))
        }
        (None, Some(osim)) => {
            let size = osim.len() + m.actuators_xml.as_ref().map_or(0, |a| a.len());
            limit("model bytes", size, limits.max_model_bytes, "/model/osim")?;
            let model = parse_inline_at(osim, m.actuators_xml.as_deref(), "/model/osim", "/model/actuators_xml")?;
            Ok(("inline".into(), model))
        }
        (Some(_), Some(_)) => Err(ApiError::invalid(
            "invalid-model-reference",
            "give either \"id\" or \"osim\", not both",
            "/model",
        )),
        (None, None) => Err(ApiError::invalid(
            "invalid-model-reference",
            "the model needs \"id\" (a registered model, see GET /v1/models) or \"osim\" (the .osim text)",
            "/model",
        )),
    }
}

/// Parses an inline model; errors located at `osim_at` / `act_at` (pointers or part names).
pub fn parse_inline_at(
    osim: &str,
    actuators: Option<&str>,
    osim_at: &str,
    act_at: &str,
) -> Result<Model, ApiError> {
    let mut m = (*crate::service::model_cache::parsed(osim)
        .map_err(|e| lib(Error::model(osim_at, e), ""))?)
    .clone();
    if let Some(a) = actuators {
        crate::commands::add_actuators(&mut m, a, "inline", act_at).map_err(|e| lib(e, ""))?;
    }
    let _ = parse_inline; // the same as models::parse_inline, with request locations
    Ok(m)
}

/// Builds the kinematics storages from JSON, refusing names that are not coordinates: q, and
/// u, u̇ when both are given (neither: they are derived from q).
fn kinematics_storages(
    k: &KinematicsJson,
    model: &Model,
    limits: &Limits,
) -> Result<(Storage, Option<(Storage, Storage)>), ApiError> {
    limit(
        "kinematics frames",
        k.time_s.len(),
        limits.max_frames,
        "/kinematics/time_s",
    )?;
    let storage = |field: &str, map: &BTreeMap<String, Vec<f64>>| -> Result<Storage, ApiError> {
        let at = format!("/kinematics/{field}");
        limit("series", map.len(), limits.max_coordinates, &at)?;
        for name in map.keys() {
            if model.coordinate_index(name).is_none() {
                return Err(ApiError::invalid(
                    "unknown-coordinate",
                    format!("'{name}' is not a coordinate of model '{}'", model.name),
                    format!("{at}/{}", escape(name)),
                )
                .with_hint(format!(
                    "coordinates: {}",
                    model
                        .coordinates
                        .iter()
                        .map(|c| c.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                )));
            }
        }
        let mut s = Storage::from_columns(
            &at,
            map.keys().cloned().collect(),
            k.time_s.clone(),
            map.values().cloned().collect(),
        )
        .map_err(|e| lib(e.into(), ""))?;
        s.in_degrees = Some(k.angle_unit == AngleUnitJson::Deg);
        Ok(s)
    };
    let q = storage("coordinates", &k.coordinates)?;
    let rates = match (&k.speeds, &k.accelerations) {
        (Some(u), Some(a)) => Some((storage("speeds", u)?, storage("accelerations", a)?)),
        (None, None) => None,
        (Some(_), None) | (None, Some(_)) => {
            let missing = if k.speeds.is_none() {
                "speeds"
            } else {
                "accelerations"
            };
            return Err(ApiError::invalid(
                "missing-input",
                format!("kinematics.{missing} is missing: give both speeds and accelerations, or neither (then they are derived from the coordinates)"),
                format!("/kinematics/{missing}"),
            ));
        }
    };
    Ok((q, rates))
}

/// The cutoff (Hz) of the low-pass on q the request asks for (`None`: no filtering). The
/// cutoff itself is checked where the CLI's `--filter-hz` is, by the filter against the
/// kinematics' sampling rate (positive, and below it: its error is located at
/// `{prefix}/filter/cutoff_Hz`).
pub fn filter_cutoff(f: &Option<FilterJson>, prefix: &str) -> Result<Option<f64>, ApiError> {
    let default = IaaOptions::default().filter_hz;
    match f {
        None => Ok(default),
        Some(FilterJson {
            enabled: Some(false),
            cutoff_hz: None,
        }) => Ok(None),
        Some(FilterJson {
            enabled: Some(false),
            cutoff_hz: Some(_),
        }) => Err(ApiError::invalid(
            "bad-option",
            "filter: cutoff_Hz is given with enabled false",
            format!("{prefix}/filter"),
        )
        .with_hint("drop cutoff_Hz to derive the rates from unfiltered q, or drop enabled: false")),
        Some(FilterJson { cutoff_hz, .. }) => Ok(cutoff_hz.or(default)),
    }
}

/// The inputs mapped onto the model: q, u and u̇ as given, or (`rates` None) u and u̇ derived
/// from q low-pass filtered as `filter` asks (the CLI's path for inverse-kinematics output).
/// `options_at`: where the options are (`""` in a JSON body, `"options#"` in a multipart part).
pub fn trial_inputs(
    model: Model,
    q: Storage,
    rates: Option<(Storage, Storage)>,
    external: ExternalLoads,
    args: &mut IaaOptions,
    filter: &Option<FilterJson>,
    options_at: &str,
) -> Result<TrialInputs, ApiError> {
    if rates.is_some() && filter.is_some() {
        return Err(ApiError::invalid(
            "bad-option",
            "filter applies only when speeds and accelerations are derived from the coordinates, and these kinematics give them",
            format!("{options_at}/filter"),
        )
        .with_hint("drop filter, or send the coordinates only"));
    }
    args.filter_hz = filter_cutoff(filter, options_at)?;
    match rates {
        Some((u, ud)) => TrialInputs::new(model, q, u, ud, external, args),
        None => TrialInputs::from_positions(model, q, external, args),
    }
    .map_err(|e| lib(e, options_at))
}

/// The actuator forces of a request: `Ok(None)` when they are to be computed (`from`).
pub fn forces_storage(
    f: &ActuatorForcesJson,
    limits: &Limits,
) -> Result<Option<Storage>, ApiError> {
    let (time_s, forces_n) = match (f.from, &f.time_s, &f.forces_n) {
        (Some(ForcesFromJson::StaticOptimization), None, None) => return Ok(None),
        (Some(_), _, _) => {
            return Err(ApiError::invalid(
                "bad-forces",
                "actuator_forces gives both \"from\" and force series: send the forces, or ask for them to be computed, not both",
                "/actuator_forces",
            ))
        }
        (None, Some(t), Some(f)) => (t, f),
        (None, None, _) => {
            return Err(ApiError::invalid(
                "missing-input",
                "actuator_forces needs time_s and forces_N (or {\"from\": \"static_optimization\"} to compute them)",
                "/actuator_forces/time_s",
            ))
        }
        (None, Some(_), None) => {
            return Err(ApiError::invalid(
                "missing-input",
                "actuator_forces needs forces_N beside time_s",
                "/actuator_forces/forces_N",
            ))
        }
    };
    limit(
        "actuator force frames",
        time_s.len(),
        limits.max_frames,
        "/actuator_forces/time_s",
    )?;
    limit(
        "actuator series",
        forces_n.len(),
        limits.max_coordinates,
        "/actuator_forces/forces_N",
    )?;
    // The time column's errors point at /actuator_forces/time_s, a column's at forces_N/<name>.
    Storage::from_columns(
        "/actuator_forces/forces_N",
        forces_n.keys().cloned().collect(),
        time_s.clone(),
        forces_n.values().cloned().collect(),
    )
    .map(Some)
    .map_err(|e| {
        let time = e.column.as_deref() == Some("time");
        let mut err = lib(e.into(), "");
        if time {
            if let ApiError::Library { at, .. } = &mut err {
                at.pointer = Some("/actuator_forces/time_s".into());
            }
        }
        err
    })
}

fn external_loads(
    e: &ExternalLoadsJson,
    model: &Model,
    limits: &Limits,
) -> Result<ExternalLoads, ApiError> {
    limit(
        "external load frames",
        e.time_s.len(),
        limits.max_frames,
        "/external_loads/time_s",
    )?;
    limit(
        "external forces",
        e.forces.len() * 9,
        limits.max_coordinates,
        "/external_loads/forces",
    )?;
    if e.forces.is_empty() {
        return Err(ApiError::invalid(
            "missing-input",
            "no external force: the analysis needs the measured ground reactions",
            "/external_loads/forces",
        ));
    }
    let mut labels = Vec::new();
    let mut columns = Vec::new();
    let mut specs = Vec::new();
    let mut pointers = Vec::new();
    for (i, f) in e.forces.iter().enumerate() {
        let at = format!("/external_loads/forces/{i}");
        // A load's name names it in the results: two alike would be one.
        let name_of = |k: usize| {
            e.forces[k]
                .name
                .clone()
                .unwrap_or_else(|| format!("load{k}"))
        };
        let name = name_of(i);
        if name.trim().is_empty() || (0..i).any(|k| name_of(k) == name) {
            let what = if name.trim().is_empty() {
                "has no name".to_string()
            } else {
                format!("has the name '{name}' of an earlier load")
            };
            return Err(ApiError::invalid(
                "external-loads-data",
                format!("external force {i} {what}"),
                format!("{at}/name"),
            )
            .with_hint("give each external force a name of its own (e.g. right, left)"));
        }
        for (field, body) in [
            ("applied_to_body", Some(&f.applied_to_body)),
            (
                "force_expressed_in_body",
                f.force_expressed_in_body.as_ref(),
            ),
            (
                "point_expressed_in_body",
                f.point_expressed_in_body.as_ref(),
            ),
        ] {
            if let Some(b) = body {
                if model.body_index(b).is_none() {
                    return Err(ApiError::invalid(
                        "unknown-body",
                        format!("'{b}' is not a body of model '{}'", model.name),
                        format!("{at}/{field}"),
                    )
                    .with_hint(format!("bodies: {}", model.body_list())));
                }
            }
        }
        if f.force_n.is_none() && f.torque_nm.is_none() {
            return Err(ApiError::invalid(
                "missing-input",
                "an external force needs force_N or torque_Nm",
                at.clone(),
            ));
        }
        let mut id = |kind: &str, xyz: &Option<Xyz>, field: &str| -> Option<String> {
            let xyz = xyz.as_ref()?;
            let prefix = format!("load{i}_{kind}_");
            for (c, v) in [("x", &xyz.x), ("y", &xyz.y), ("z", &xyz.z)] {
                labels.push(format!("{prefix}{c}"));
                columns.push(v.clone());
                pointers.push(format!("{at}/{field}/{c}"));
            }
            Some(prefix)
        };
        let force_identifier = id("force", &f.force_n, "force_N");
        let point_identifier = id("point", &f.point_m, "point_m");
        let torque_identifier = id("torque", &f.torque_nm, "torque_Nm");
        specs.push(ExternalForceSpec {
            name: f.name.clone().unwrap_or_else(|| format!("load{i}")),
            applied_to_body: f.applied_to_body.clone(),
            force_expressed_in_body: f
                .force_expressed_in_body
                .clone()
                .unwrap_or_else(|| "ground".into()),
            point_expressed_in_body: f
                .point_expressed_in_body
                .clone()
                .unwrap_or_else(|| "ground".into()),
            force_identifier,
            point_identifier,
            torque_identifier,
            data_source_name: None,
            line: 0,
        });
    }
    let data = Storage::from_columns("/external_loads", labels.clone(), e.time_s.clone(), columns)
        .map_err(|err| {
            let p = match err.column.as_deref() {
                Some("time") => "/external_loads/time_s".to_string(),
                Some(c) => labels
                    .iter()
                    .position(|l| l == c)
                    .map(|i| pointers[i].clone())
                    .unwrap_or_else(|| "/external_loads".into()),
                None => "/external_loads".into(),
            };
            ApiError::library(
                err.into(),
                Location {
                    pointer: Some(p),
                    ..Location::default()
                },
            )
        })?;
    ExternalLoads::from_parts(specs, data).map_err(|err| lib(err.into(), ""))
}

/// The contact options onto the analysis' arguments (pointers under `prefix`): a body listed
/// twice (two identical constraints, then a singular system) and options that `"model": "none"`
/// would ignore are refused.
pub fn apply_contact(
    c: &Option<ContactJson>,
    args: &mut IaaOptions,
    prefix: &str,
) -> Result<(), ApiError> {
    if let Some(c) = c {
        if let Some(m) = c.model {
            args.contact = match m {
                ContactKind::Rolling => ContactModel::Rolling,
                ContactKind::Weld => ContactModel::Weld,
                ContactKind::Point => ContactModel::Point,
                ContactKind::None => ContactModel::None,
            };
            if matches!(m, ContactKind::None) {
                let ignored: Vec<&str> = [
                    ("bodies", c.bodies.is_some()),
                    ("force_threshold_N", c.force_threshold_n.is_some()),
                    ("switching_rule", c.switching_rule.is_some()),
                ]
                .iter()
                .filter(|x| x.1)
                .map(|x| x.0)
                .collect();
                if !ignored.is_empty() {
                    return Err(ApiError::invalid(
                        "bad-option",
                        format!(
                            "contact model \"none\" has no contacts: {} would be ignored",
                            ignored.join(", ")
                        ),
                        format!("{prefix}/contact"),
                    )
                    .with_hint("drop them, or choose a contact model (rolling, weld, point)"));
                }
            }
        }
        if let Some(b) = &c.bodies {
            for (i, body) in b.iter().enumerate() {
                if b[..i].contains(body) {
                    return Err(ApiError::invalid(
                        "bad-option",
                        format!("contact body '{body}' is listed twice"),
                        format!("{prefix}/contact/bodies/{i}"),
                    )
                    .with_hint("list each contact body once"));
                }
            }
            args.contact_bodies = b.clone();
        }
        if let Some(t) = c.force_threshold_n {
            args.force_threshold = t;
        }
        if let Some(r) = c.switching_rule {
            args.rule = match r {
                RuleJson::Norm => SwitchRule::ForceNorm,
                RuleJson::Vertical => SwitchRule::VerticalForce,
            };
        }
    }
    Ok(())
}

/// The common part of both analyses: model, kinematics (and their filter), forces, loads, contact.
#[allow(clippy::too_many_arguments)]
fn prepare(
    model: &ModelRef,
    kin: &KinematicsJson,
    forces: &Option<ActuatorForcesJson>,
    loads: &ExternalLoadsJson,
    contact: &Option<ContactJson>,
    filter: &Option<FilterJson>,
    registry: &Registry,
    limits: &Limits,
) -> Result<(Prepared, IaaOptions), ApiError> {
    let (model_id, model) = resolve_model(model, registry, limits)?;
    let (q, rates) = kinematics_storages(kin, &model, limits)?;
    let estimate_forces = forces.as_ref().is_some_and(|f| f.from.is_some());
    let forces = match forces {
        Some(f) => forces_storage(f, limits)?,
        None => None,
    };
    let external = external_loads(loads, &model, limits)?;
    let mut args = IaaOptions {
        angles: Some(kin.angle_unit.unit()),
        estimate_forces,
        ..IaaOptions::default()
    };
    apply_contact(contact, &mut args, "")?;
    let model_name = model.name.clone();
    let inputs = trial_inputs(model, q, rates, external, &mut args, filter, "")?;
    Ok((
        Prepared {
            model_id,
            model_name,
            inputs,
            forces,
            estimate_forces,
            options_at: "",
        },
        args,
    ))
}

/// A `times_s` list of either analysis: at least one time, each once (pointers at `at`).
fn check_times(t: &[f64], at: &str) -> Result<(), ApiError> {
    if t.is_empty() {
        return Err(ApiError::invalid(
            "bad-interval",
            "times_s is empty: no frame would be analysed",
            at,
        )
        .with_hint("give at least one time, or from_s/to_s, or no interval (every frame)"));
    }
    for (k, x) in t.iter().enumerate() {
        if t[..k].contains(x) {
            return Err(ApiError::invalid(
                "bad-interval",
                format!("time {x} s is listed twice in times_s"),
                format!("{at}/{k}"),
            )
            .with_hint("list each time once"));
        }
    }
    Ok(())
}

/// The interval of an induced position analysis.
pub fn positions_interval(i: &Option<IntervalJson>, prefix: &str) -> Result<Interval, ApiError> {
    let Some(i) = i else {
        return Ok(Interval::Explicit {
            from: None,
            to: None,
        });
    };
    let at = format!("{prefix}/interval");
    let explicit = i.from_s.is_some() || i.to_s.is_some();
    match (explicit, &i.times_s, i.start_event, i.end_event) {
        (false, None, None, None) => Ok(Interval::Explicit { from: None, to: None }),
        (true, None, None, None) => Ok(Interval::Explicit { from: i.from_s, to: i.to_s }),
        (false, Some(t), None, None) => {
            check_times(t, &format!("{at}/times_s"))?;
            Ok(Interval::Times(t.clone()))
        }
        (false, None, Some(StartEventJson::ToeOff), Some(end)) => Ok(Interval::Events {
            end: match end {
                EndEventJson::PeakKneeFlexion => EndEvent::PeakKneeFlexion,
                EndEventJson::HeelStrike => EndEvent::HeelStrike,
            },
        }),
        (false, None, Some(_), None) | (false, None, None, Some(_)) => Err(ApiError::invalid(
            "bad-interval",
            "events need both start_event (toe-off) and end_event (peak-knee-flexion or heel-strike)",
            at,
        )),
        _ => Err(ApiError::invalid(
            "bad-interval",
            "give one of: from_s/to_s, times_s, or start_event/end_event",
            at,
        )),
    }
}

/// The options of an induced position analysis as the pipeline's options (defaults: the
/// pipeline's, but for the time series), checked as the CLI's are.
pub fn positions_args(
    o: &PositionsFields,
    iaa: IaaOptions,
    prefix: &str,
) -> Result<(IaaOptions, PositionsOptions, GroupOverrides), ApiError> {
    let interval = positions_interval(&o.interval, prefix)?;
    let default = PositionsOptions::default();
    let ev = o.events.clone().unwrap_or_default();
    let options = PositionsOptions {
        interval,
        side: o.side.map(|s| match s {
            SideJson::R => Side::Right,
            SideJson::L => Side::Left,
        }),
        stride: o.stride.unwrap_or(default.stride),
        integration: match o.integration {
            Some(IntegrationJson::Cubic) => Integration::CubicSpline,
            Some(IntegrationJson::Trapezoid) => Integration::Trapezoid,
            None => default.integration,
        },
        event_threshold: ev.threshold_n.unwrap_or(default.event_threshold),
        event_hysteresis: ev.hysteresis_n.unwrap_or(default.event_hysteresis),
        velocities: o.induced_velocities.unwrap_or(default.velocities),
        // The per-frame series are nearly all of an answer's size (MBs for a stride): a report
        // pipeline wants the contributions at t1, a plotting client asks for the series.
        time_series: o.time_series.unwrap_or(false),
        threads: default.threads,
        residual_threshold: o
            .residual_threshold_deg
            .unwrap_or(default.residual_threshold),
    };
    options.check().map_err(|e| lib(e.into(), prefix))?;
    let mut overrides = GroupOverrides::default();
    if let Some(g) = &o.groups {
        for (kind, groups) in [("anatomical", &g.anatomical), ("custom", &g.custom)] {
            for (name, members) in groups.iter().flatten() {
                let at = format!("{prefix}/groups/{kind}/{}", escape(name));
                if name.trim().is_empty() {
                    return Err(ApiError::invalid(
                        "invalid-groups",
                        format!("a {kind} group has no name"),
                        at,
                    )
                    .with_hint("name each group (the name is its key in the results)"));
                }
                for (k, m) in members.iter().enumerate() {
                    if members[..k].contains(m) {
                        return Err(ApiError::invalid(
                            "invalid-groups",
                            format!("'{m}' is listed twice in group '{name}': it would count twice in the group's sum"),
                            format!("{at}/{k}"),
                        )
                        .with_hint("list each member of a group once"));
                    }
                }
            }
        }
        overrides.anatomical = g.anatomical.clone().unwrap_or_default();
        overrides.custom = g.custom.clone().unwrap_or_default();
    }
    Ok((iaa, options, overrides))
}

impl PositionsRequest {
    fn options(&self) -> PositionsFields {
        let o = self;
        PositionsFields {
            contact: o.contact.clone(),
            interval: o.interval.clone(),
            side: o.side,
            stride: o.stride,
            integration: o.integration,
            groups: o.groups.clone(),
            events: o.events.clone(),
            induced_velocities: o.induced_velocities,
            time_series: o.time_series,
            residual_threshold_deg: o.residual_threshold_deg,
        }
    }

    pub fn into_job(self, registry: &Registry, limits: &Limits) -> Result<PositionsJob, ApiError> {
        let options = self.options();
        let (prepared, iaa) = prepare(
            &self.model,
            &self.kinematics,
            &self.actuator_forces,
            &self.external_loads,
            &options.contact,
            &self.filter,
            registry,
            limits,
        )?;
        let (iaa, options, overrides) = positions_args(&options, iaa, "")?;
        Ok(PositionsJob {
            prepared,
            overrides,
            iaa,
            options,
        })
    }
}

/// The frames and mode of an induced acceleration analysis (the JSON body's fields, or the
/// multipart `options` part's): pointers under `prefix`. The check that actuator forces are
/// given unless `joint_moments` is the caller's (a field of the body, or a part).
pub fn iaa_job(
    prepared: Prepared,
    options: IaaOptions,
    interval: Option<IntervalJson>,
    joint_moments: Option<bool>,
    prefix: &str,
) -> Result<IaaJob, ApiError> {
    let i = interval.unwrap_or_default();
    if i.start_event.is_some() || i.end_event.is_some() {
        return Err(ApiError::invalid(
            "bad-interval",
            "induced accelerations take from_s/to_s or times_s (events are for induced positions)",
            format!("{prefix}/interval"),
        ));
    }
    if i.times_s.is_some() && (i.from_s.is_some() || i.to_s.is_some()) {
        return Err(ApiError::invalid(
            "bad-interval",
            "give from_s/to_s or times_s, not both",
            format!("{prefix}/interval"),
        ));
    }
    if let Some(t) = &i.times_s {
        check_times(t, &format!("{prefix}/interval/times_s"))?;
    }
    Ok(IaaJob {
        prepared,
        options: IaaOptions {
            from: i.from_s,
            to: i.to_s,
            times: i.times_s.unwrap_or_default(),
            joint_moments: joint_moments.unwrap_or(IaaOptions::default().joint_moments),
            ..options
        },
    })
}

impl IaaRequest {
    pub fn into_job(self, registry: &Registry, limits: &Limits) -> Result<IaaJob, ApiError> {
        let (prepared, options) = prepare(
            &self.model,
            &self.kinematics,
            &self.actuator_forces,
            &self.external_loads,
            &self.contact,
            &self.filter,
            registry,
            limits,
        )?;
        let job = iaa_job(prepared, options, self.interval, self.joint_moments, "")?;
        if !job.options.joint_moments
            && job.prepared.forces.is_none()
            && !job.prepared.estimate_forces
        {
            return Err(ApiError::invalid(
                "missing-input",
                "actuator_forces are required unless joint_moments is true (send them, or {\"from\": \"static_optimization\"} to compute them)",
                "/actuator_forces",
            ));
        }
        Ok(job)
    }
}
