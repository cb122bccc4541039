//! The report's typed view of an induced-positions document: exactly the fields the report
//! prints, deserialized from the `analyze` document (a `serde_json::Value` today). Reading
//! through these structs, not through `value["x"]` chains, means a change of the document's
//! layout fails here, at one place, as a typed error instead of a silently empty figure.
//!
//! Fields that a valid document may lack (no forces: no muscle decomposition; no side: no
//! groups; `null` where a ratio was not finite) are `Option`s or defaulted maps: the figure that
//! needs them says in its place that they are missing.

use std::collections::BTreeMap;

use serde::Deserialize;

/// A number that JSON may hold as `null` (serde_json writes NaN and ±∞ as `null`).
pub type Num = Option<f64>;

#[derive(Debug, Deserialize)]
pub struct ResultView {
    pub reconstruction_check: CheckView,
    pub generator: GeneratorView,
    pub method: MethodView,
    pub coordinates: Vec<String>,
    pub q0: Vec<Num>,
    /// The actuator decomposition's parts (absent without actuator forces).
    #[serde(default)]
    pub at_t1: Option<AtT1View>,
    #[serde(default)]
    pub time_series: Option<SeriesView>,
    #[serde(default)]
    pub grouped_at_t1: Option<BTreeMap<String, BTreeMap<String, Num>>>,
    #[serde(default)]
    pub residual_breakdown_at_t1: Option<BreakdownView>,
    #[serde(default)]
    pub muscle_joints_spanned: BTreeMap<String, Vec<String>>,
    #[serde(default)]
    pub per_unit_force_at_t1: Option<PerUnitForceView>,
    pub joint_moment_decomposition: DecompositionView,
    pub forces: ForcesView,
    pub events: EventsView,
    pub processing: ProcessingView,
    #[serde(default)]
    pub warnings: Vec<String>,
}

#[derive(Debug, Deserialize)]
pub struct CheckView {
    pub valid: bool,
    #[serde(default)]
    pub valid_means: String,
    #[serde(default)]
    pub residuals_exceeding_at_t1: BTreeMap<String, Num>,
    #[serde(default)]
    pub analysis: String,
    pub threshold: ThresholdView,
}

#[derive(Debug, Deserialize)]
pub struct ThresholdView {
    pub rotational_deg: Num,
    pub translational_m: Num,
}

#[derive(Debug, Deserialize)]
pub struct GeneratorView {
    pub software: String,
    pub version: String,
    #[serde(default)]
    pub analysis: String,
}

#[derive(Debug, Deserialize)]
pub struct MethodView {
    pub integration: String,
    pub grid_s: Vec<Num>,
    pub t0_s: Num,
    pub t1_s: Num,
    pub n_frames: usize,
}

#[derive(Debug, Deserialize)]
pub struct AtT1View {
    /// Contributor → value per coordinate.
    pub contributors: BTreeMap<String, Vec<Num>>,
}

/// Per-frame series, `[frame][coordinate]`, relative to q0 (the contributions start at 0).
#[derive(Debug, Deserialize)]
pub struct SeriesView {
    pub initial_velocity_term: Vec<Vec<Num>>,
    pub observed: Vec<Vec<Num>>,
    pub sum: Vec<Vec<Num>>,
    pub residual: Vec<Vec<Num>>,
}

#[derive(Debug, Deserialize)]
pub struct PerUnitForceView {
    pub muscles: BTreeMap<String, PerUnitForceMuscle>,
}

#[derive(Debug, Deserialize)]
pub struct PerUnitForceMuscle {
    #[serde(rename = "mean_force_N")]
    pub mean_force_n: Num,
    pub per_newton: BTreeMap<String, Num>,
}

/// The net-joint-moment decomposition (always present).
#[derive(Debug, Deserialize)]
pub struct DecompositionView {
    pub coordinates: Vec<String>,
    #[serde(default)]
    pub time_series: Option<SeriesView>,
    #[serde(default)]
    pub grouped_at_t1: BTreeMap<String, BTreeMap<String, Num>>,
    #[serde(default)]
    pub residual_breakdown_at_t1: Option<BreakdownView>,
}

/// Where the residual at t1 comes from, per coordinate: observed − sum = −superposition −
/// total_vs_measured_udot + integration_of_measured_udot_vs_observed.
#[derive(Debug, Deserialize)]
pub struct BreakdownView {
    pub superposition: Vec<Num>,
    pub total_vs_measured_udot: Vec<Num>,
    pub integration_of_measured_udot_vs_observed: Vec<Num>,
    /// The actuators' total − measured in two, through the net-joint-moment decomposition
    /// (only in the actuators' breakdown).
    #[serde(default)]
    pub total_vs_measured_udot_split: Option<TotalSplitView>,
}

/// `total_vs_measured_udot = actuators_vs_joint_moments + joint_moments_vs_measured_udot`.
#[derive(Debug, Deserialize)]
pub struct TotalSplitView {
    pub actuators_vs_joint_moments: Vec<Num>,
    pub joint_moments_vs_measured_udot: Vec<Num>,
    pub same_contact_sets: bool,
}

#[derive(Debug, Deserialize)]
pub struct ForcesView {
    #[serde(default)]
    pub estimated: bool,
    #[serde(default)]
    pub given: Option<bool>,
    #[serde(default)]
    pub method: Option<String>,
    #[serde(default)]
    pub frames: Option<usize>,
    #[serde(default)]
    pub optimal_frames: Option<usize>,
    #[serde(default)]
    pub reserve_share: Option<ReserveShareView>,
}

#[derive(Debug, Deserialize)]
pub struct ReserveShareView {
    pub max: Num,
}

#[derive(Debug, Deserialize)]
pub struct EventsView {
    pub side: Option<String>,
    #[serde(default)]
    pub side_inferred_from_ground_reaction: bool,
    pub t0_s: Num,
    pub t1_s: Num,
    #[serde(default)]
    pub t_toe_off_grf_s: Num,
    #[serde(default)]
    pub rule: String,
    #[serde(default)]
    pub notes: Vec<String>,
}

#[derive(Debug, Deserialize)]
pub struct ProcessingView {
    pub kinematics: String,
    pub frame_stride_rows: usize,
    pub frames: usize,
    pub contact: String,
    pub integration: String,
}
