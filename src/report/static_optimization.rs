//! The `static-optimization` document (layout of the OpenSim reference
//! `static_optimization.json`) and the `forces` block static optimization lends the `iaa` and
//! `analyze` documents when it estimated their forces. Both are written by serde from typed
//! values, the frames straight from the run's results; the bytes are those of the
//! `serde_json::Value` documents they replace (see [`super::json`]): keys in the order the
//! `json!` literals had them, an absent key where the `Map` had none, non-finite numbers as
//! `null` (serde_json writes a non-finite f64 so, as `json!` made it `Value::Null`).

use serde::ser::{SerializeMap, SerializeSeq, Serializer};
use serde::Serialize;

use super::json::{Entries, KeyPlan, Seq};
use crate::analysis::static_optimization::{Bound, MuscleCapacity};
use crate::commands::static_optimization::{limits, Limits, SolvedFrame, StaticOptimizationRun};
use crate::model::Force;

/// How the forces of an analysis were estimated (`forces.method`), without and with
/// `--passive-fiber-force`.
const METHOD: &str = "static optimization as OpenSim 4.6's StaticOptimization: per frame, the sum of squared activations and controls over every actuator, minimised subject to the equations of motion at the analysed q, u, u̇ (muscles: rigid-tendon active force capacity, activations 0.01..1; no passive fiber force, no tendon compliance)";
const METHOD_PASSIVE: &str = "static optimization as OpenSim 4.6's StaticOptimization, with the muscles' passive fiber forces (beyond OpenSim, --passive-fiber-force): per frame, the sum of squared activations and controls over every actuator, minimised subject to the equations of motion at the analysed q, u, u̇ (muscles: rigid-tendon active force capacity, activations 0.01..1, plus the elastic passive fiber force along the tendon as a known force; no tendon compliance)";

/// The `forces` block of an analysis whose forces static optimization estimated: what the
/// answer says about how they were found, and the activations and forces per frame. Owned:
/// it outlives the optimization's run (the analysis keeps only the forces).
#[derive(Debug, Clone, Serialize)]
pub struct ForcesReport {
    /// Always true: `{"estimated": false, …}` is the analysis' own block for given forces.
    estimated: bool,
    method: &'static str,
    passive_fiber_force: bool,
    note: &'static str,
    frames: usize,
    optimal_frames: usize,
    frames_not_optimal_time_s: Vec<f64>,
    eom_residual_max_relative: f64,
    reserve_share: ReserveShare,
    limits: Limits,
    actuators: Vec<String>,
    time_s: Vec<f64>,
    activation: Vec<Vec<f64>>,
    force: Vec<Vec<f64>>,
}

/// The reserves' and residuals' share of the required generalized forces.
#[derive(Debug, Clone, Serialize)]
pub struct ReserveShare {
    definition: &'static str,
    max: f64,
    mean: f64,
    per_frame: Vec<f64>,
}

/// What [`ForcesReport::new`] reports besides the frames themselves.
pub struct ForcesSummary {
    pub passive_fiber_force: bool,
    /// Of the frames solved, how many at a verified optimum.
    pub optimal_frames: usize,
    /// The times of the frames that were not.
    pub frames_not_optimal_time_s: Vec<f64>,
    pub eom_residual_max_relative: f64,
    /// The reserves' share per frame.
    pub reserve_share: Vec<f64>,
    pub limits: Limits,
    /// The optimized actuators' names and the frames' times.
    pub actuators: Vec<String>,
    pub time_s: Vec<f64>,
}

impl ForcesReport {
    /// The block of `frames` (solved at `summary.time_s`).
    pub fn new(summary: ForcesSummary, frames: &[SolvedFrame]) -> Self {
        let share = summary.reserve_share;
        ForcesReport {
            estimated: true,
            method: if summary.passive_fiber_force {
                METHOD_PASSIVE
            } else {
                METHOD
            },
            passive_fiber_force: summary.passive_fiber_force,
            note: "the actuator forces were not measured or given: they were estimated by static optimization, and the per-muscle results depend on that estimate",
            frames: frames.len(),
            optimal_frames: summary.optimal_frames,
            frames_not_optimal_time_s: summary.frames_not_optimal_time_s,
            eom_residual_max_relative: summary.eom_residual_max_relative,
            reserve_share: ReserveShare {
                definition: "per frame, sum over coordinates of |required generalized force − the muscles' part| / sum of |required generalized force|",
                max: share.iter().copied().fold(0.0, f64::max),
                mean: share.iter().sum::<f64>() / share.len().max(1) as f64,
                per_frame: share,
            },
            limits: summary.limits,
            actuators: summary.actuators,
            time_s: summary.time_s,
            activation: frames.iter().map(|f| f.frame.activation.clone()).collect(),
            force: frames.iter().map(|f| f.frame.force.clone()).collect(),
        }
    }
}

/// The `static-optimization` document of a run: serialize it (it borrows the run).
#[derive(Serialize)]
pub struct StaticOptimizationDocument<'a> {
    generator: Generator,
    settings: Settings<'a>,
    coordinates: Vec<&'a str>,
    actuators: Vec<Actuator<'a>>,
    frames: Frames<'a>,
    checks: Checks,
}

#[derive(Serialize)]
struct Generator {
    software: &'static str,
    version: &'static str,
    analysis: &'static str,
}

#[derive(Serialize)]
struct Settings<'a> {
    objective: String,
    constraints: &'static str,
    passive_fiber_force: bool,
    max_force: &'static str,
    force: &'static str,
    not_included: [&'static str; 3],
    solver: &'static str,
    kinematics: &'a str,
}

#[derive(Serialize)]
struct Actuator<'a> {
    name: &'a str,
    class: &'a str,
    kind: &'static str,
    min_control: f64,
    max_control: f64,
    /// Actuators other than muscles only (`null` when the actuator has none).
    #[serde(skip_serializing_if = "Option::is_none")]
    optimal_force: Option<Option<f64>>,
    /// CoordinateActuators only.
    #[serde(skip_serializing_if = "Option::is_none")]
    coordinate: Option<&'a str>,
}

#[derive(Serialize)]
struct Checks {
    frames: usize,
    optimal_frames: usize,
    eom_residual_max_relative: f64,
    limits: Limits,
}

/// The frames, each written as it is serialized.
struct Frames<'a> {
    run: &'a StaticOptimizationRun,
    /// The model's coordinate names as object keys.
    coordinates: KeyPlan,
    coordinate_names: Vec<&'a str>,
    /// The optimized actuators' names, for the frames' `at_bound` lists.
    names: Vec<&'a str>,
}

impl<'a> StaticOptimizationDocument<'a> {
    /// The document of `run`.
    pub fn new(run: &'a StaticOptimizationRun) -> Self {
        let m = &run.inputs.model;
        let coordinate_names: Vec<&str> = m.coordinates.iter().map(|c| c.name.as_str()).collect();
        let actuators = run
            .actuators
            .iter()
            .map(|&i| {
                let f = &m.forces[i];
                Actuator {
                    name: &f.name,
                    class: &f.class,
                    kind: f.actuator_kind().unwrap_or("actuator"),
                    min_control: f.control_range[0],
                    max_control: f.control_range[1],
                    optimal_force: (!f.force.is_muscle()).then(|| f.force.optimal_force()),
                    coordinate: match f.force {
                        Force::CoordinateActuator { coordinate, .. } => {
                            Some(m.coordinates[coordinate].name.as_str())
                        }
                        _ => None,
                    },
                }
            })
            .collect();
        // f64::max ignores a NaN, as the frame loop that used to compute this did.
        let worst_eom = run
            .frames
            .iter()
            .fold(0.0f64, |w, f| w.max(f.frame.eom_residual_relative()));
        let optimal = run
            .frames
            .iter()
            .filter(|f| f.frame.solution.optimal)
            .count();
        StaticOptimizationDocument {
            generator: Generator {
                software: "gaitdecomp",
                version: env!("CARGO_PKG_VERSION"),
                analysis: "static optimization",
            },
            settings: Settings::of(run),
            coordinates: coordinate_names.clone(),
            actuators,
            frames: Frames {
                run,
                coordinates: KeyPlan::new(coordinate_names.iter().copied()),
                coordinate_names,
                names: run
                    .actuators
                    .iter()
                    .map(|&i| m.forces[i].name.as_str())
                    .collect(),
            },
            checks: Checks {
                frames: run.frames.len(),
                optimal_frames: optimal,
                eom_residual_max_relative: worst_eom,
                limits: limits(m, &run.actuators, &run.frames, &run.inputs.kinematics.time),
            },
        }
    }
}

impl<'a> Settings<'a> {
    fn of(run: &'a StaticOptimizationRun) -> Self {
        let p = run.activation_exponent;
        let (objective, solver) = if p == 2.0 {
            (
                "sum of squared activations and controls over every actuator (activation_exponent 2)"
                    .to_string(),
                "clarabel (interior point), then the exact active-set finish (see convergence)",
            )
        } else {
            (
                format!("sum of |activation or control|^{p} over every actuator (activation_exponent {p}; OpenSim's default and reference runs use 2)"),
                "clarabel with power cones (interior point), then Newton's method on the KKT conditions of its active set, verified (see convergence)",
            )
        };
        let passive = run.passive_fiber_force;
        let (constraints, force, not_included) = if passive {
            (
                "sum_i R_i Fmax_i x_i = M u̇ − G − C − F_ext − F_passive − sum_m R_m F_PE,m on every coordinate, F_PE,m each muscle's elastic passive fiber force along the tendon with a rigid tendon (beyond OpenSim: --passive-fiber-force)",
                "x Fmax + the muscle's passive fiber force (passive_force, per frame; 0 for other actuators); the _force.sto file too",
                ["fiber damping", "tendon compliance", "muscle states"],
            )
        } else {
            (
                "sum_i R_i Fmax_i x_i = M u̇ − G − C − F_ext − F_passive on every coordinate",
                "x Fmax (passive_force is 0: --passive-fiber-force was off, as OpenSim)",
                ["passive fiber force", "tendon compliance", "muscle states"],
            )
        };
        Settings {
            objective,
            constraints,
            passive_fiber_force: passive,
            max_force: "muscles: OpenSim's calcInextensibleTendonActiveFiberForce(state, 1) (use_muscle_physiology): the rigid-tendon active fiber force at activation 1, along the tendon for Thelen2003Muscle and Millard2012EquilibriumMuscle, the fiber's own for DeGrooteFregly2016Muscle (as OpenSim returns it); other actuators: optimal_force",
            force,
            not_included,
            solver,
            kinematics: &run.inputs.processing,
        }
    }
}

#[derive(Serialize)]
struct Frame<'a> {
    time_s: f64,
    kinematics_row: usize,
    activation: &'a [f64],
    force: &'a [f64],
    passive_force: &'a [f64],
    max_force: &'a [f64],
    objective: f64,
    objective_muscles: f64,
    at_bound: AtBound<'a>,
    tau_required: ByCoordinate<'a>,
    eom_residual: ByCoordinate<'a>,
    convergence: Convergence<'a>,
    muscles: Muscles<'a>,
}

#[derive(Serialize)]
struct AtBound<'a> {
    lower: Vec<&'a str>,
    upper: Vec<&'a str>,
}

#[derive(Serialize)]
struct Convergence<'a> {
    optimal: bool,
    note: &'a Option<String>,
    interior_point: InteriorPoint<'a>,
    active_set_steps: usize,
    primal_residual: f64,
    eom_residual_max_abs: f64,
    eom_residual_relative: f64,
    bound_violation: f64,
    min_bound_multiplier: f64,
}

#[derive(Serialize)]
struct InteriorPoint<'a> {
    solver: &'static str,
    status: &'a str,
    iterations: u32,
}

impl Serialize for Frames<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let run = self.run;
        let mut q = s.serialize_seq(Some(run.frames.len()))?;
        for sf in &run.frames {
            let f = &sf.frame;
            let sol = &f.solution;
            let at = |b: Bound| -> Vec<&str> {
                self.names
                    .iter()
                    .zip(&sol.bound)
                    .filter(|(_, x)| **x == b)
                    .map(|(n, _)| *n)
                    .collect()
            };
            let by_coordinate = |values| ByCoordinate {
                plan: &self.coordinates,
                names: &self.coordinate_names,
                values,
            };
            q.serialize_element(&Frame {
                time_s: run.inputs.kinematics.time[sf.row],
                kinematics_row: sf.row,
                activation: &f.activation,
                force: &f.force,
                passive_force: &f.passive_force,
                max_force: &f.max_force,
                objective: f.objective,
                objective_muscles: f.objective_muscles,
                at_bound: AtBound {
                    lower: at(Bound::Lower),
                    upper: at(Bound::Upper),
                },
                tau_required: by_coordinate(&f.tau_required),
                eom_residual: by_coordinate(&f.eom_residual),
                convergence: Convergence {
                    optimal: sol.optimal,
                    note: &sol.note,
                    interior_point: InteriorPoint {
                        solver: "clarabel",
                        status: &sol.interior_point_status,
                        iterations: sol.interior_point_iterations,
                    },
                    active_set_steps: sol.active_set_steps,
                    primal_residual: sol.primal_residual,
                    eom_residual_max_abs: f.eom_residual_max_abs(),
                    eom_residual_relative: f.eom_residual_relative(),
                    bound_violation: sol.bound_violation,
                    min_bound_multiplier: sol.min_bound_multiplier,
                },
                muscles: Muscles(&f.muscles),
            })?;
        }
        q.end()
    }
}

/// An object of one value per coordinate, keyed by the coordinates' names.
struct ByCoordinate<'a> {
    plan: &'a KeyPlan,
    names: &'a [&'a str],
    values: &'a [f64],
}

impl Serialize for ByCoordinate<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let key = |i: usize| self.names[i];
        let value = |i: usize| self.values[i];
        if self.values.len() == self.names.len() {
            return Entries {
                plan: self.plan,
                key,
                value,
            }
            .serialize(s);
        }
        // One value per coordinate by construction; were there fewer, the object holds the
        // first coordinates' (as zipping names and values did), never an index out of range.
        let n = self.values.len().min(self.names.len());
        Entries {
            plan: &KeyPlan::new(self.names[..n].iter().copied()),
            key,
            value,
        }
        .serialize(s)
    }
}

/// The muscles' per-frame quantities, one array per quantity (`null` where a muscle's class
/// has none).
struct Muscles<'a>(&'a [MuscleCapacity]);

type MuscleField = (&'static str, fn(&MuscleCapacity) -> Option<f64>);

const MUSCLE_FIELDS: [MuscleField; 10] = [
    ("mtu_length_m", |c| Some(c.mtu_length)),
    ("mtu_lengthening_speed_m_s", |c| {
        Some(c.mtu_lengthening_speed)
    }),
    ("fiber_length_m", |c| Some(c.capacity.fiber_length)),
    ("fiber_velocity_m_s", |c| c.capacity.fiber_velocity),
    ("pennation_angle_rad", |c| c.capacity.pennation_angle),
    ("active_force_length_multiplier", |c| {
        c.capacity.active_force_length
    }),
    ("force_velocity_multiplier", |c| c.capacity.force_velocity),
    ("max_active_force_N", |c| Some(c.capacity.max_force)),
    ("passive_force_length_multiplier", |c| {
        c.passive.map(|p| p.multiplier)
    }),
    ("passive_fiber_force_along_tendon_N", |c| {
        c.passive.map(|p| p.force_along_tendon)
    }),
];

impl Serialize for Muscles<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(MUSCLE_FIELDS.len()))?;
        for (key, get) in MUSCLE_FIELDS {
            m.serialize_entry(
                key,
                &Seq {
                    len: self.0.len(),
                    item: |i: usize| get(&self.0[i]),
                },
            )?;
        }
        m.end()
    }
}
