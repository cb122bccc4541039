//! The `analyze` document (layout of the OpenSim-based `induced_positions.json`): each
//! decomposition's values at t1 computed once ([`Decomposition::new`], in the document's units:
//! deg for rotational coordinates, m for translational), its series written from the
//! [`InducedPositions`] as they are serialized. The bytes are those of the `serde_json::Value`
//! document it replaces (see [`super::json`]), including its one oddity: when the actuator
//! decomposition is there, the top-level `warnings` stand where its `reconstruction_check` was
//! (the check was moved to the top with serde_json's `Map::remove`, a `swap_remove` under
//! `preserve_order`, which puts the last entry in the hole).

use std::collections::BTreeMap;

use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;

use super::json::{Entries, KeyPlan, Pairs, Seq};
use super::static_optimization::ForcesReport;
use crate::analysis::induced_positions::{FrameSeries, InducedPositions};
use crate::commands::iaa::{IaaProblem, IaaRun};
use crate::model::Model;

/// A value of coordinate `k` in the document's unit: deg if rotational, else as it is (m).
pub fn deg_or_m(model: &Model, k: usize, x: f64) -> f64 {
    if model.coordinates[k].is_rotational {
        x.to_degrees()
    } else {
        x
    }
}

/// Which per-frame series a document holds (`time_series`, and the induced velocities').
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeriesKept {
    /// None: the values at t1 only (`--no-time-series`).
    None,
    /// Every contributor's series and the four of the reconstruction (`time_series`).
    All,
    /// Only the initial-velocity term, observed, sum and residual series: what the HTML
    /// report draws (Fig. 1), without the per-contributor series it does not draw (nearly all
    /// of a document's size and of its time).
    Reconstruction,
}

/// What a [`Decomposition`] is asked for.
#[derive(Debug, Clone, Copy)]
pub struct DecompositionOptions {
    pub series: SeriesKept,
    pub velocities: bool,
    /// deg (rotational); m/100 (translational)
    pub residual_threshold: f64,
}

/// One decomposition (by actuator or by net joint moment): the run, its induced positions and
/// the values the document and the summary show, in the document's units.
pub struct Decomposition {
    pub problem: IaaProblem,
    pub run: IaaRun,
    pub ip: InducedPositions,
    options: DecompositionOptions,
    contributors: KeyPlan,
    q0: Vec<f64>,
    qdot0: Vec<f64>,
    /// Per contributor, its induced position at t1.
    contrib_t1: Vec<Vec<f64>>,
    total_di: Vec<f64>,
    meas: Vec<f64>,
    init: Vec<f64>,
    obs: Vec<f64>,
    sum: Vec<f64>,
    residual: Vec<f64>,
    /// Per contributor, its induced velocity at t1 (with `velocities`).
    velocities_t1: Vec<Vec<f64>>,
    /// Per focus coordinate: its index and its `grouped_at_t1` entries in order (keys may repeat:
    /// a group named like a fixed entry; the last value is the one shown).
    grouped: Vec<(usize, Vec<(String, f64)>)>,
    groups: Vec<(String, Vec<String>)>,
    /// Coordinates whose residual at t1 is above the threshold, with the residual.
    exceeding: Vec<(String, f64)>,
    focus_ok: bool,
    valid: bool,
    focus_empty: bool,
}

impl Decomposition {
    pub fn new(
        problem: IaaProblem,
        run: IaaRun,
        ip: InducedPositions,
        groups: Vec<(String, Vec<String>)>,
        focus: &[usize],
        options: DecompositionOptions,
    ) -> Self {
        let m = &problem.model;
        let nq = m.n_coordinates();
        let last = ip.time.len().saturating_sub(1);
        let row = |v: &[f64]| -> Vec<f64> { (0..nq).map(|k| deg_or_m(m, k, v[k])).collect() };
        let contrib_t1: Vec<Vec<f64>> = ip.positions.iter().map(|p| row(p.frame(last))).collect();
        let total_di = ip
            .total
            .map(|t| contrib_t1[t].clone())
            .unwrap_or_else(|| vec![0.0; nq]);
        let meas = row(ip.measured_double_integrated.frame(last));
        let init = row(ip.initial_velocity_term.frame(last));
        let obs = row(ip.observed.frame(last));
        let sum = row(ip.sum.frame(last));
        let residual = row(ip.residual.frame(last));
        let velocities_t1 = if options.velocities {
            ip.velocities.iter().map(|v| row(v.frame(last))).collect()
        } else {
            vec![]
        };
        // groups at t1 for the focus coordinates
        let index: BTreeMap<&str, usize> = run
            .contributors
            .iter()
            .enumerate()
            .map(|(i, c)| (c.as_str(), i))
            .collect();
        let grouped = focus
            .iter()
            .map(|&k| {
                let mut g = vec![("velocity_term_initial_speed".to_string(), init[k])];
                for (name, members) in &groups {
                    let v: f64 = members
                        .iter()
                        .filter_map(|mname| index.get(mname.as_str()))
                        .map(|&c| contrib_t1[c][k])
                        .sum();
                    g.push((name.clone(), v));
                }
                g.push(("observed_change".into(), obs[k]));
                g.push(("sum_all_terms".into(), sum[k]));
                g.push(("residual".into(), residual[k]));
                (k, g)
            })
            .collect();
        // the reconstruction check
        let threshold = options.residual_threshold;
        let flagged: Vec<&str> = (0..nq)
            .filter(|&k| {
                residual[k].abs()
                    > threshold
                        * if m.coordinates[k].is_rotational {
                            1.0
                        } else {
                            0.01
                        }
            })
            .map(|k| m.coordinates[k].name.as_str())
            .collect();
        let focus_ok = focus
            .iter()
            .all(|&k| !flagged.contains(&m.coordinates[k].name.as_str()));
        let valid = if focus.is_empty() {
            flagged.is_empty()
        } else {
            focus_ok
        };
        // (a coordinate's residual as found by its name: the first coordinate of that name)
        let exceeding = flagged
            .iter()
            .filter_map(|&name| {
                m.coordinate_index(name)
                    .map(|k| (name.to_string(), residual[k]))
            })
            .collect();
        let contributors = KeyPlan::new(run.contributors.iter().map(String::as_str));
        Decomposition {
            q0: row(&ip.q0),
            qdot0: row(&ip.qdot0),
            contrib_t1,
            total_di,
            meas,
            init,
            obs,
            sum,
            residual,
            velocities_t1,
            grouped,
            groups,
            exceeding,
            focus_ok,
            valid,
            focus_empty: focus.is_empty(),
            options,
            contributors,
            problem,
            run,
            ip,
        }
    }

    /// The value of group `name` at t1 for coordinate `k` (a focus coordinate), as the document
    /// shows it: the last entry of that name, None for a non-finite value (`null`).
    pub fn grouped_value(&self, k: usize, name: &str) -> Option<f64> {
        let (_, g) = self.grouped.iter().find(|(c, _)| *c == k)?;
        let (_, v) = g.iter().rev().find(|(n, _)| n == name)?;
        v.is_finite().then_some(*v)
    }

    /// Whether coordinate `k` has a `grouped_at_t1` entry.
    pub fn has_grouped(&self, k: usize) -> bool {
        self.grouped.iter().any(|(c, _)| *c == k)
    }

    /// q0 of coordinate `k` (deg or m).
    pub fn q0(&self, k: usize) -> f64 {
        self.q0[k]
    }

    /// t0 and t1 (s).
    pub fn interval(&self) -> (f64, f64) {
        let t = &self.ip.time;
        (t[0], t[t.len() - 1])
    }

    pub fn valid(&self) -> bool {
        self.valid
    }

    pub fn threshold_deg(&self) -> f64 {
        self.options.residual_threshold
    }

    /// `residuals_exceeding_at_t1` as the document has it (a repeated name once, last value).
    pub fn exceeding(&self) -> Vec<(&str, f64)> {
        let plan = KeyPlan::new(self.exceeding.iter().map(|(n, _)| n.as_str()));
        plan.slots()
            .iter()
            .map(|&i| (self.exceeding[i].0.as_str(), self.exceeding[i].1))
            .collect()
    }

    fn model(&self) -> &Model {
        &self.problem.model
    }

    /// A series as `[frame][coordinate]`, converted.
    fn series<'s>(&'s self, s: &'s FrameSeries) -> impl Serialize + 's {
        let m = self.model();
        let nq = m.n_coordinates();
        Seq {
            len: s.frames().count(),
            item: move |f: usize| {
                let frame = s.frame(f);
                Seq {
                    len: nq,
                    item: move |k: usize| deg_or_m(m, k, frame[k]),
                }
            },
        }
    }

    /// This (actuator) decomposition's total − measured split by the net-joint-moment
    /// decomposition `jm` of the same frames: (total − total_jm) + (total_jm − measured).
    fn split_by_moments(&self, jm: &Decomposition) -> TotalSplit {
        let nq = self.total_di.len();
        let (a, b) = (&self.run.frames, &jm.run.frames);
        let same_contact_sets = a.len() == b.len()
            && a.iter().zip(b).all(|(x, y)| {
                x.feet.len() == y.feet.len()
                    && x.feet
                        .iter()
                        .zip(&y.feet)
                        .all(|(f, g)| f.active == g.active && f.equations == g.equations)
            });
        TotalSplit {
            actuators_vs_joint_moments: (0..nq).map(|k| self.total_di[k] - jm.total_di[k]).collect(),
            joint_moments_vs_measured_udot: (0..nq).map(|k| jm.total_di[k] - self.meas[k]).collect(),
            same_contact_sets,
            note: "total_vs_measured_udot = actuators_vs_joint_moments + joint_moments_vs_measured_udot. joint_moments_vs_measured_udot is the net-joint-moment decomposition's total - measured: its moments are inverse dynamics of the measured motion with the measured loads, so what remains is the contact model's (the measured motion and ground reaction not satisfying the enforced contact equations, e.g. a foot that slides or turns); 0 without a contact model. actuators_vs_joint_moments is the actuator forces not producing the inverse-dynamics moments (the forces not dynamically consistent with the kinematics and loads). Exact as a sum; its reading holds when same_contact_sets (both analyses enforced the same contact equations at every frame)",
        }
    }

    /// `{contributor: value(c)}`
    fn by_contributor<'s, V: Serialize + 's>(
        &'s self,
        value: impl Fn(usize) -> V + 's,
    ) -> impl Serialize + 's {
        Entries {
            plan: &self.contributors,
            key: move |c: usize| self.run.contributors[c].as_str(),
            value,
        }
    }

    /// The decomposition's entries, `reconstruction_check` last when `with_check`. `moments`:
    /// the net-joint-moment decomposition of the same frames, given with the actuators' one,
    /// whose `total_vs_measured_udot` its residual breakdown then splits in two
    /// (`total_vs_measured_udot_split`).
    pub fn write_entries<M: SerializeMap>(
        &self,
        d: &mut M,
        with_check: bool,
        moments: Option<&Decomposition>,
    ) -> Result<(), M::Error> {
        let m = self.model();
        let ip = &self.ip;
        let nq = m.n_coordinates();
        d.serialize_entry(
            "variant",
            if self.problem.joint_moments {
                "joint_moments"
            } else {
                "pathactuator"
            },
        )?;
        self.write_common_entries(d)?;
        d.serialize_entry(
            "at_t1",
            &AtT1 {
                initial_velocity_term: &self.init,
                contributors: self.by_contributor(|c| &self.contrib_t1[c]),
                observed: &self.obs,
                sum: &self.sum,
                residual: &self.residual,
                total_double_integrated: &self.total_di,
                measured_udot_double_integrated: &self.meas,
            },
        )?;
        d.serialize_entry(
            "residual_breakdown_at_t1",
            &ResidualBreakdown {
                superposition: (0..nq)
                    .map(|k| self.sum[k] - self.init[k] - self.total_di[k])
                    .collect(),
                total_vs_measured_udot: (0..nq).map(|k| self.total_di[k] - self.meas[k]).collect(),
                integration_of_measured_udot_vs_observed: (0..nq)
                    .map(|k| self.obs[k] - self.init[k] - self.meas[k])
                    .collect(),
                note: "observed - sum = -(superposition) - (total_vs_measured_udot) + (integration_of_measured_udot_vs_observed)",
                total_vs_measured_udot_split: moments.map(|jm| self.split_by_moments(jm)),
            },
        )?;
        let all_series = self.options.series == SeriesKept::All;
        if self.options.series != SeriesKept::None {
            d.serialize_entry(
                "time_series",
                &TimeSeries {
                    initial_velocity_term: self.series(&ip.initial_velocity_term),
                    observed: self.series(&ip.observed),
                    sum: self.series(&ip.sum),
                    residual: self.series(&ip.residual),
                    contributors: all_series
                        .then(|| self.by_contributor(|c| self.series(&ip.positions[c]))),
                    layout: "[frame][coordinate]",
                },
            )?;
        }
        if self.options.velocities {
            d.serialize_entry(
                "induced_velocities",
                &InducedVelocities {
                    units: "deg/s for rotational coordinates, m/s for translational",
                    at_t1: self.by_contributor(|c| &self.velocities_t1[c]),
                    time_series: all_series
                        .then(|| self.by_contributor(|c| self.series(&ip.velocities[c]))),
                    layout: all_series.then_some("[frame][coordinate]"),
                },
            )?;
        }
        let focus_plan = KeyPlan::new(
            self.grouped
                .iter()
                .map(|(k, _)| m.coordinates[*k].name.as_str()),
        );
        d.serialize_entry(
            "grouped_at_t1",
            &Entries {
                plan: &focus_plan,
                key: |i: usize| m.coordinates[self.grouped[i].0].name.as_str(),
                value: |i: usize| Pairs(&self.grouped[i].1),
            },
        )?;
        let mut groups: Vec<(&str, GroupEntry)> = Vec::with_capacity(self.groups.len() + 1);
        groups.push((
            "velocity_term_initial_speed",
            GroupEntry::Rule("qdot0*(t1-t0)"),
        ));
        for (name, members) in &self.groups {
            groups.push((name, GroupEntry::Members(members)));
        }
        d.serialize_entry("groups", &Pairs(&groups))?;
        if with_check {
            self.write_check(d)?;
        }
        Ok(())
    }

    /// `method`, `coordinates`, `q0`, `qdot0` (also the top level's without actuator forces).
    fn write_common_entries<M: SerializeMap>(&self, d: &mut M) -> Result<(), M::Error> {
        let m = self.model();
        let ip = &self.ip;
        let nf = ip.time.len();
        d.serialize_entry(
            "method",
            &Method {
                integration: ip.rule.description(),
                rule: ip.rule.as_str(),
                grid_s: &ip.time,
                t0_s: ip.time[0],
                t1_s: ip.time[nf - 1],
                n_frames: nf,
                units: "deg for rotational coordinates, m for translational",
                sum_definition: "velocity_term + sum over contributors except \"total\" (gravity, velocity, every actuator and passive element); residual = observed - sum",
            },
        )?;
        d.serialize_entry(
            "coordinates",
            &m.coordinates
                .iter()
                .map(|c| c.name.as_str())
                .collect::<Vec<_>>(),
        )?;
        d.serialize_entry("q0", &self.q0)?;
        d.serialize_entry("qdot0", &self.qdot0)
    }

    /// The `reconstruction_check` entry.
    pub fn write_check<M: SerializeMap>(&self, d: &mut M) -> Result<(), M::Error> {
        let threshold = self.options.residual_threshold;
        d.serialize_entry(
            "reconstruction_check",
            &ReconstructionCheck {
                valid: self.valid,
                valid_means: if self.focus_empty {
                    "no coordinate's residual at t1 is above the threshold"
                } else {
                    "no residual at t1 of the swing side's knee, hip and ankle is above the threshold"
                },
                residuals_exceeding_at_t1: Pairs(&self.exceeding),
                analysis: if self.problem.joint_moments {
                    "net joint moments"
                } else {
                    "actuators"
                },
                threshold: Threshold {
                    rotational_deg: threshold,
                    translational_m: threshold * 0.01,
                },
                coordinates_exceeding: self.exceeding.iter().map(|(n, _)| n.as_str()).collect(),
                valid_for_focus_coordinates: self.focus_ok,
                note: "the analysis is valid only where the contributions add up to the observed motion: |observed - sum| at t1 above the threshold is flagged",
            },
        )
    }
}

/// A decomposition as a nested object (`joint_moment_decomposition`).
struct Whole<'a>(&'a Decomposition);

impl Serialize for Whole<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut d = s.serialize_map(None)?;
        self.0.write_entries(&mut d, true, None)?;
        d.end()
    }
}

#[derive(Serialize)]
struct Method<'a> {
    integration: &'static str,
    rule: &'static str,
    grid_s: &'a [f64],
    t0_s: f64,
    t1_s: f64,
    n_frames: usize,
    units: &'static str,
    sum_definition: &'static str,
}

#[derive(Serialize)]
struct AtT1<'a, C> {
    initial_velocity_term: &'a [f64],
    contributors: C,
    observed: &'a [f64],
    sum: &'a [f64],
    residual: &'a [f64],
    total_double_integrated: &'a [f64],
    measured_udot_double_integrated: &'a [f64],
}

#[derive(Serialize)]
struct ResidualBreakdown {
    superposition: Vec<f64>,
    total_vs_measured_udot: Vec<f64>,
    integration_of_measured_udot_vs_observed: Vec<f64>,
    note: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    total_vs_measured_udot_split: Option<TotalSplit>,
}

/// The actuators' `total_vs_measured_udot` in two, through the net-joint-moment decomposition of
/// the same frames, whose moments are inverse dynamics of the measured motion with the measured
/// loads (dynamically consistent by construction): its own total − measured is what the contact
/// model leaves; the rest is the actuator forces not producing those moments.
#[derive(Serialize)]
struct TotalSplit {
    actuators_vs_joint_moments: Vec<f64>,
    joint_moments_vs_measured_udot: Vec<f64>,
    same_contact_sets: bool,
    note: &'static str,
}

#[derive(Serialize)]
struct TimeSeries<S1, S2, S3, S4, C> {
    initial_velocity_term: S1,
    observed: S2,
    sum: S3,
    residual: S4,
    #[serde(skip_serializing_if = "Option::is_none")]
    contributors: Option<C>,
    layout: &'static str,
}

#[derive(Serialize)]
struct InducedVelocities<A, T> {
    units: &'static str,
    at_t1: A,
    #[serde(skip_serializing_if = "Option::is_none")]
    time_series: Option<T>,
    #[serde(skip_serializing_if = "Option::is_none")]
    layout: Option<&'static str>,
}

/// An entry of `groups`: the velocity term's rule, or a group's members.
enum GroupEntry<'a> {
    Rule(&'static str),
    Members(&'a [String]),
}

impl Serialize for GroupEntry<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            GroupEntry::Rule(r) => r.serialize(s),
            GroupEntry::Members(m) => m.serialize(s),
        }
    }
}

#[derive(Serialize)]
struct Threshold {
    rotational_deg: f64,
    translational_m: f64,
}

#[derive(Serialize)]
struct ReconstructionCheck<'a> {
    valid: bool,
    valid_means: &'static str,
    residuals_exceeding_at_t1: Pairs<'a, String, f64>,
    analysis: &'static str,
    threshold: Threshold,
    coordinates_exceeding: Vec<&'a str>,
    valid_for_focus_coordinates: bool,
    note: &'static str,
}

/// The decomposition by actuator, with what only it has.
pub struct ActuatorPart {
    pub decomposition: Decomposition,
    pub muscle_joints_spanned: BTreeMap<String, Vec<String>>,
    pub group_notes: String,
    /// Per muscle: its mean force and its induced position at t1 per newton, per focus
    /// coordinate.
    pub per_unit_force: Vec<(String, PerUnitForce)>,
}

#[derive(Debug, Clone, Serialize)]
pub struct PerUnitForce {
    #[serde(rename = "mean_force_N")]
    pub mean_force_n: f64,
    pub per_newton: PerNewton,
}

/// `{coordinate: value}` of the focus coordinates.
#[derive(Debug, Clone)]
pub struct PerNewton(pub Vec<(String, f64)>);

impl Serialize for PerNewton {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        Pairs(&self.0).serialize(s)
    }
}

#[derive(Serialize)]
struct PerUnitForceBlock<'a> {
    definition: &'static str,
    muscles: Pairs<'a, String, PerUnitForce>,
}

/// The `forces` block.
// One per document, moved once into it: boxing the large variant would buy nothing.
#[allow(clippy::large_enum_variant)]
pub enum ForcesBlock {
    /// Static optimization's report.
    Estimated(ForcesReport),
    /// `{"estimated": false, "given": …}`
    NotEstimated { given: bool },
}

#[derive(Serialize)]
struct NotEstimated {
    estimated: bool,
    given: bool,
}

impl Serialize for ForcesBlock {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            ForcesBlock::Estimated(v) => v.serialize(s),
            ForcesBlock::NotEstimated { given } => NotEstimated {
                estimated: false,
                given: *given,
            }
            .serialize(s),
        }
    }
}

/// The swing's events, when the interval came from them.
#[derive(Debug, Clone)]
pub struct SwingEvents {
    pub toe_off_s: f64,
    pub heel_strike_s: Option<f64>,
    pub clamped_to_first_frame: bool,
    pub notes: Vec<String>,
}

/// The `events` block.
#[derive(Debug, Clone)]
pub struct Events {
    pub side: Option<&'static str>,
    pub side_inferred: bool,
    pub t0_s: f64,
    pub t1_s: f64,
    pub swing: Option<SwingEvents>,
    pub rule: String,
}

impl Serialize for Events {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut e = s.serialize_map(None)?;
        e.serialize_entry("side", &self.side)?;
        e.serialize_entry("side_inferred_from_ground_reaction", &self.side_inferred)?;
        e.serialize_entry("t0_s", &self.t0_s)?;
        e.serialize_entry("t1_s", &self.t1_s)?;
        if let Some(sw) = &self.swing {
            e.serialize_entry("t_toe_off_grf_s", &sw.toe_off_s)?;
            e.serialize_entry("t_heel_strike_grf_s", &sw.heel_strike_s)?;
            e.serialize_entry("clamped_to_first_frame", &sw.clamped_to_first_frame)?;
            e.serialize_entry("notes", &sw.notes)?;
        }
        e.serialize_entry("rule", &self.rule)?;
        e.end()
    }
}

/// The `processing` block.
#[derive(Debug, Clone, Serialize)]
pub struct Processing {
    pub kinematics: String,
    pub angle_unit_of_files: &'static str,
    pub frame_stride_rows: usize,
    pub frames: usize,
    pub contact: &'static str,
    pub integration: &'static str,
}

/// The whole `analyze` document (serialize it).
pub struct AnalyzeDocument {
    pub actuators: Option<ActuatorPart>,
    pub joint_moments: Decomposition,
    /// Said in `per_muscle_results` without actuator forces.
    pub no_forces_note: &'static str,
    pub forces: ForcesBlock,
    pub events: Events,
    pub processing: Processing,
    pub warnings: Vec<String>,
}

#[derive(Serialize)]
struct Generator {
    software: &'static str,
    version: &'static str,
    analysis: &'static str,
}

impl AnalyzeDocument {
    /// Which per-frame series the document writes from now on (the analysis keeps them all in
    /// memory): e.g. the HTML report drew the reconstruction's, and stdout asked for none.
    pub fn write_series(&mut self, series: SeriesKept) {
        if let Some(a) = &mut self.actuators {
            a.decomposition.options.series = series;
        }
        self.joint_moments.options.series = series;
    }

    /// The decomposition whose check heads the document and whose method, coordinates and q0
    /// are the top level's: by actuator when the forces are known, else by net joint moment.
    pub fn top(&self) -> &Decomposition {
        match &self.actuators {
            Some(a) => &a.decomposition,
            None => &self.joint_moments,
        }
    }

    /// The decomposition of the top-level `reconstruction_check` (see [`AnalyzeDocument::top`]).
    pub fn checked(&self) -> &Decomposition {
        self.top()
    }
}

impl Serialize for AnalyzeDocument {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut d = s.serialize_map(None)?;
        // The reconstruction check first: a failed check must be impossible to miss.
        match &self.actuators {
            Some(a) => a.decomposition.write_check(&mut d)?,
            None => self.joint_moments.write_check(&mut d)?,
        }
        d.serialize_entry(
            "generator",
            &Generator {
                software: "gaitdecomp",
                version: env!("CARGO_PKG_VERSION"),
                analysis: "induced positions (Anderson, Goldberg, Pandy & Delp 2004)",
            },
        )?;
        match &self.actuators {
            Some(a) => {
                a.decomposition
                    .write_entries(&mut d, false, Some(&self.joint_moments))?;
                // (where the check was: see the module's note)
                d.serialize_entry("warnings", &self.warnings)?;
                d.serialize_entry("muscle_joints_spanned", &a.muscle_joints_spanned)?;
                d.serialize_entry("group_notes", &a.group_notes)?;
                d.serialize_entry(
                    "per_unit_force_at_t1",
                    &PerUnitForceBlock {
                        definition: "dq_muscle(t1) / mean force, mean force = trapz(F, t)/(t1-t0) over the frames; units deg/N (rotational)",
                        muscles: Pairs(&a.per_unit_force),
                    },
                )?;
            }
            None => {
                self.joint_moments.write_common_entries(&mut d)?;
                d.serialize_entry("per_muscle_results", self.no_forces_note)?;
            }
        }
        d.serialize_entry("joint_moment_decomposition", &Whole(&self.joint_moments))?;
        d.serialize_entry("forces", &self.forces)?;
        d.serialize_entry("events", &self.events)?;
        d.serialize_entry("processing", &self.processing)?;
        if self.actuators.is_none() {
            d.serialize_entry("warnings", &self.warnings)?;
        }
        d.end()
    }
}
