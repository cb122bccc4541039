//! Static optimization as OpenSim 4.6 defines it (`StaticOptimization`, use_muscle_physiology
//! true, activation exponent 2; ../shared/reference/README.md, "static_optimization.json"):
//! each frame on its own,
//!
//!   minimise Σ_i x_i² over every actuator (muscle activations, reserve and residual controls)
//!   subject to Σ_i R_i·Fmax_i·x_i = τ_required = M·u̇ − G − C − F_ext − F_passive,
//!              min_control_i ≤ x_i ≤ max_control_i,
//!
//! R_i the actuator's generalized force per unit force (a muscle's: its moment arms), Fmax_i a
//! muscle's force capacity at activation 1 with a rigid tendon (OpenSim's
//! `calcInextensibleTendonActiveFiberForce`, per class: [`max_force`] for Thelen2003Muscle,
//! [`millard`] for Millard2012EquilibriumMuscle, [`degroote`] for DeGrooteFregly2016Muscle;
//! other classes are refused) or the actuator's optimal force, F_passive the model's passive force elements. The forces are
//! x_i·Fmax_i exactly: no passive fiber force, no tendon compliance, no muscle states. The
//! program is solved to its optimum ([`qp`]); each frame says whether that was verified.
//!
//! Beyond OpenSim, [`StaticOptimizer::with_passive_fiber_force`] (off by default) adds each
//! muscle's elastic passive fiber force: with a rigid tendon the fiber length is known from the
//! path alone, so its passive force along the tendon F_PE,m = F_iso·f_PE(l̃)·cos α (each class's
//! own curve: [`thelen_passive_force`], [`MillardMuscle::passive_force`],
//! [`DeGrooteMuscle::passive_force`]) is a known force; it moves to the right-hand side,
//! Σ_i R_i·Fmax_i·x_i = τ_required − Σ_m R_m·F_PE,m, and a muscle's force is x·Fmax + F_PE.
//!
//! With locked coordinates or CoordinateCouplerConstraints OpenSim's equations are the
//! accelerations of the *unconstrained* coordinates (not locked, not a coupler's dependent):
//! forward dynamics under the model's constraints with the actuators at x must give the target
//! u̇ there ([`reduced`]). That holds exactly when the generalized forces meet the equations
//! of motion up to a constraint force, R·F − τ_required ∈ range(Gᵀ), τ_required taken at the
//! u̇ the constraints imply (locked: 0; dependent: from its coupler); i.e. Zᵀ(R·F − τ) = 0 for
//! a basis Z of the constraints' null space, one row per unconstrained coordinate c:
//! z_c = e_c + Σ_d s·f′_d·e_d over the dependents coupled to c. Same feasible set, same optimum
//! as OpenSim's; the rows of the constrained coordinates are carried by the constraint forces.

pub mod bezier;
pub mod degroote;
pub mod max_force;
pub mod millard;
pub mod power;
pub mod qp;
pub mod reduced;

use nalgebra::{DMatrix, DVector};

use crate::analysis::generalized_forces::{actuator_columns, external_load_force};
use crate::analysis::passive::{passive_elements, PassiveElement};
use crate::dynamics::{self, Data};
use crate::error::{Field, Hint, InputError};

/// The hint of what static optimization cannot do: the forces can be given instead.
pub(crate) fn give_forces() -> Hint {
    Hint::new()
        .text("give the muscle forces instead (")
        .field(Field::Forces)
        .text(")")
}
use crate::geometry::{path_geometry, PathScratch};
use crate::model::{Force, Model};
use crate::trial::AppliedLoad;

pub use degroote::DeGrooteMuscle;
pub use max_force::{
    thelen_max_active_force, thelen_passive_force, thelen_passive_multiplier, MaxActiveForce,
    PassiveFiberForce,
};
pub use millard::MillardMuscle;
pub use qp::{Bound, QpSolution};

/// The muscle classes whose force capacity static optimization computes.
pub const SUPPORTED_MUSCLE_CLASSES: &[&str] = &[
    "Thelen2003Muscle",
    "Millard2012EquilibriumMuscle",
    "DeGrooteFregly2016Muscle",
];

/// One muscle's capacity model, built once per optimizer.
#[derive(Debug, Clone, PartialEq)]
pub enum CapacityModel {
    Thelen,
    Millard(Box<MillardMuscle>),
    DeGroote(DeGrooteMuscle),
}

/// One frame's result, per actuator in [`StaticOptimizer::actuators`] order.
#[derive(Debug, Clone, PartialEq)]
pub struct SoFrame {
    /// x: activations (muscles) and controls (other actuators), dimensionless.
    pub activation: Vec<f64>,
    /// x·Fmax (N; N·m for torque and coordinate actuators), plus the muscle's passive fiber
    /// force along the tendon when the passive fiber force option is on.
    pub force: Vec<f64>,
    /// The passive fiber force along the tendon included in `force` (N): 0 for every
    /// actuator unless the option is on, and 0 for actuators that are not muscles.
    pub passive_force: Vec<f64>,
    /// Fmax (N; N·m).
    pub max_force: Vec<f64>,
    /// Σ x² (Σ|x|^p with another activation exponent) over every actuator, and over the
    /// muscles only.
    pub objective: f64,
    pub objective_muscles: f64,
    /// M·u̇ − G − C − F_ext − F_passive per coordinate (N·m or N); F_passive the passive force
    /// elements only (the muscles' passive fiber forces are in Σ R·F).
    pub tau_required: Vec<f64>,
    /// Σ R·F − τ_required per coordinate at the solution (N·m or N); with locks or couplers,
    /// per unconstrained coordinate along its null-space direction z_c, and 0 on the
    /// constrained coordinates (their rows are met by the constraint forces).
    pub eom_residual: Vec<f64>,
    /// Σ R·F over the muscles alone (their passive fiber forces included), per coordinate
    /// (N·m or N): the rest of τ_required is carried by the reserves and residuals.
    pub muscle_generalized_force: Vec<f64>,
    /// Per muscle (the muscles of `actuators`, in order): path length (m), lengthening speed
    /// (m/s) and the force-capacity quantities.
    pub muscles: Vec<MuscleCapacity>,
    pub solution: QpSolution,
}

impl SoFrame {
    /// max |Σ R·F − τ_required| over the coordinates (N·m or N); NaN if any entry is NaN.
    pub fn eom_residual_max_abs(&self) -> f64 {
        self.eom_residual.iter().fold(0.0, |worst, v| {
            if v.is_nan() || worst.is_nan() {
                f64::NAN
            } else {
                worst.max(v.abs())
            }
        })
    }

    /// [`SoFrame::eom_residual_max_abs`] relative to max(1, max |τ_required|).
    pub fn eom_residual_relative(&self) -> f64 {
        let scale = self
            .tau_required
            .iter()
            .map(|v| v.abs())
            .fold(1.0, f64::max);
        self.eom_residual_max_abs() / scale
    }
}

/// A muscle's path and force capacity at a frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MuscleCapacity {
    pub mtu_length: f64,
    pub mtu_lengthening_speed: f64,
    pub capacity: MaxActiveForce,
    /// The passive fiber force, with the passive fiber force option only.
    pub passive: Option<PassiveFiberForce>,
}

/// The static optimization of one model: its actuators and workspaces, reused frame after
/// frame (one per thread).
pub struct StaticOptimizer<'m> {
    model: &'m Model,
    actuators: Vec<usize>,
    passive: Vec<PassiveElement>,
    /// Per actuator: the muscle's capacity model (None for other actuators).
    capacity: Vec<Option<CapacityModel>>,
    /// The objective's exponent p (Σ|x|^p; OpenSim's activation_exponent, 2 by default).
    exponent: f64,
    /// Whether the muscles' passive fiber forces are known forces (off by default).
    passive_fiber_force: bool,
    data: Data,
    scratch: PathScratch,
    columns: DMatrix<f64>,
    /// One non-muscle actuator's column.
    single: DMatrix<f64>,
    external: Vec<f64>,
    /// The equations' rows when the model has locks or couplers.
    reduction: Option<reduced::Reduction>,
    udot_full: Vec<f64>,
}

impl<'m> StaticOptimizer<'m> {
    /// Checks that the model is one this static optimization solves as OpenSim does: every
    /// muscle of a class whose force capacity is implemented ([`SUPPORTED_MUSCLE_CLASSES`]),
    /// with properties OpenSim accepts, no locked or coupled coordinates, at least one
    /// actuator.
    pub fn new(model: &'m Model) -> Result<Self, InputError> {
        let actuators: Vec<usize> = (0..model.forces.len())
            .filter(|&i| model.forces[i].applies_force && model.forces[i].force.is_actuator())
            .collect();
        if actuators.is_empty() {
            return Err(InputError::new(
                "no-actuators",
                "the model has no actuators to optimize",
            )
            .with_hint("static optimization distributes the joint moments over the model's muscles and the actuator file's reserves"));
        }
        let unsupported: Vec<String> = actuators
            .iter()
            .filter_map(|&i| {
                let f = &model.forces[i];
                match &f.force {
                    Force::Muscle { .. }
                        if !SUPPORTED_MUSCLE_CLASSES.contains(&f.class.as_str()) =>
                    {
                        Some(format!("{} ({})", f.name, f.class))
                    }
                    _ => None,
                }
            })
            .collect();
        if !unsupported.is_empty() {
            return Err(InputError::new(
                "unsupported-muscle-class",
                format!(
                    "static optimization computes the force capacity of {} only; {} muscle(s) of other classes: {}",
                    SUPPORTED_MUSCLE_CLASSES.join(", "),
                    unsupported.len(),
                    cut_list(&unsupported)
                ),
            )
            .with_hint(give_forces().text(", or convert the muscles to one of these classes (OpenSim's Thelen2003Muscle, Millard2012EquilibriumMuscle or DeGrooteFregly2016Muscle)")));
        }
        // Each muscle's curves, built as OpenSim finalizes the muscle.
        let mut capacity = Vec::with_capacity(actuators.len());
        for &i in &actuators {
            let f = &model.forces[i];
            let built = match &f.force {
                Force::Muscle { parameters, .. } => {
                    let built = if parameters.thelen.is_some() {
                        Ok(CapacityModel::Thelen)
                    } else if let Some(c) = &parameters.millard {
                        MillardMuscle::new(parameters, c, f.control_range[0])
                            .map(|m| CapacityModel::Millard(Box::new(m)))
                    } else if let Some(c) = &parameters.degroote {
                        DeGrooteMuscle::new(parameters, c).map(CapacityModel::DeGroote)
                    } else {
                        Err(bezier::CurveError(format!(
                            "the properties of class {} were not read",
                            f.class
                        )))
                    };
                    Some(built.map_err(|e| {
                        InputError::new(
                            "invalid-muscle",
                            format!("muscle {} ({}): {}", f.name, f.class, e.0),
                        )
                        .at(format!("/forceset/{}", f.name))
                        .with_hint("OpenSim refuses this muscle too when it finalizes the model; correct the property in the .osim")
                    })?)
                }
                _ => None,
            };
            capacity.push(built);
        }
        let prescribed: Vec<&str> = model
            .coordinates
            .iter()
            .filter(|c| c.prescribed)
            .map(|c| c.name.as_str())
            .collect();
        if !prescribed.is_empty() {
            return Err(InputError::new(
                "unsupported-constraints",
                format!(
                    "static optimization does not handle prescribed coordinates yet: {}",
                    prescribed.join(", ")
                ),
            )
            .with_hint(give_forces().text(", or unprescribe them in the model")));
        }
        let reduction = reduced::Reduction::new(model)?;
        let passive = passive_elements(model)
            .into_iter()
            .map(|f| PassiveElement::new(model, f))
            .collect::<Result<_, _>>()?;
        let n = model.n_coordinates();
        Ok(StaticOptimizer {
            model,
            columns: DMatrix::zeros(n, actuators.len()),
            single: DMatrix::zeros(n, 1),
            actuators,
            capacity,
            exponent: 2.0,
            passive_fiber_force: false,
            passive,
            data: Data::new(model),
            scratch: PathScratch::new(),
            external: vec![0.0; n],
            reduction,
            udot_full: vec![0.0; n],
        })
    }

    /// Minimise Σ|x|^p instead of Σx² (OpenSim's `activation_exponent`, beyond what its
    /// reference runs use): p in (1, 10]; p = 2 stays the exact QP, other exponents are solved
    /// by [`power`].
    pub fn with_activation_exponent(mut self, p: f64) -> Result<Self, InputError> {
        let (low, high) = power::EXPONENT_RANGE;
        if !(p > low && p <= high) {
            return Err(InputError::new(
                "invalid-activation-exponent",
                format!("the activation exponent must be above {low} and at most {high} (it is {p})"),
            )
            .with_hint("2 is OpenSim's default (the sum of squared activations); exponents at or below 1 make the program non-strictly convex or non-convex"));
        }
        self.exponent = p;
        Ok(self)
    }

    /// The objective's exponent.
    pub fn activation_exponent(&self) -> f64 {
        self.exponent
    }

    /// Includes each muscle's elastic passive fiber force with a rigid tendon as a known force
    /// (beyond OpenSim; see the module's note). Builds and checks the passive curves as OpenSim
    /// does when it finalizes the muscle; the error names the muscle and the property.
    pub fn with_passive_fiber_force(mut self, on: bool) -> Result<Self, InputError> {
        self.passive_fiber_force = on;
        if !on {
            return Ok(self);
        }
        let m = self.model;
        for (j, &a) in self.actuators.iter().enumerate() {
            let f = &m.forces[a];
            let Force::Muscle { parameters, .. } = &f.force else {
                continue;
            };
            let checked = match self.capacity[j].take().expect("built in new") {
                CapacityModel::Thelen => {
                    let t = parameters.thelen.as_ref().expect("checked in new");
                    max_force::check_thelen_passive(t).map(|_| CapacityModel::Thelen)
                }
                CapacityModel::Millard(mm) => {
                    let c = parameters.millard.as_ref().expect("checked in new");
                    mm.with_passive_curve(c)
                        .map(|mm| CapacityModel::Millard(Box::new(mm)))
                        .map_err(|e| e.0)
                }
                d @ CapacityModel::DeGroote(_) => Ok(d),
            };
            match checked {
                Ok(c) => self.capacity[j] = Some(c),
                Err(why) => {
                    return Err(InputError::new(
                        "invalid-muscle",
                        format!("muscle {} ({}): {}", f.name, f.class, why),
                    )
                    .at(format!("/forceset/{}", f.name))
                    .with_hint("the passive fiber force option needs the muscle's passive force-length curve, which OpenSim refuses too; correct the property in the .osim or leave the option off"));
                }
            }
        }
        Ok(self)
    }

    /// Whether the passive fiber forces are included.
    pub fn passive_fiber_force(&self) -> bool {
        self.passive_fiber_force
    }

    /// The optimized actuators (indices into the model's forces), in ForceSet order.
    pub fn actuators(&self) -> &[usize] {
        &self.actuators
    }

    /// The workspace at the last solved frame's state.
    pub fn data(&self) -> &Data {
        &self.data
    }

    /// Solves one frame at (q, u) with target accelerations `udot` and the measured `loads`.
    /// `time` is only used in messages.
    pub fn solve(
        &mut self,
        q: &[f64],
        u: &[f64],
        udot: &[f64],
        loads: &[AppliedLoad],
        time: f64,
    ) -> Result<SoFrame, InputError> {
        let m = self.model;
        let n = m.n_coordinates();
        let d = &mut self.data;
        dynamics::update_positions(m, d, q);
        dynamics::update_velocities(m, d, u);
        let mut tau = DVector::zeros(n);
        // the accelerations the constraints imply on the constrained coordinates
        self.udot_full.copy_from_slice(udot);
        if let Some(r) = &self.reduction {
            r.implied_accelerations(m, q, u, &mut self.udot_full);
        }
        dynamics::inverse_dynamics(m, d, &self.udot_full, &mut tau);
        external_load_force(d, loads, &mut self.external);
        for (t, e) in tau.iter_mut().zip(&self.external) {
            *t -= e;
        }
        for p in &self.passive {
            let k = p.coordinate();
            tau[k] -= p.force(q[k], u[k]);
        }

        // Each actuator's generalized force per unit force; a muscle's path is evaluated once,
        // for its column, its length and its speed together.
        let na = self.actuators.len();
        let mut max_force = vec![0.0; na];
        let mut passive_force = vec![0.0; na];
        let mut muscles = Vec::new();
        for (j, &a) in self.actuators.iter().enumerate() {
            let f = &m.forces[a];
            let column = &mut self.columns.as_mut_slice()[j * n..(j + 1) * n];
            if !f.force.is_muscle() {
                actuator_columns(m, d, q, &[a], &mut self.scratch, &mut self.single);
                column.copy_from_slice(self.single.as_slice());
            }
            max_force[j] = match &f.force {
                Force::Muscle {
                    path, parameters, ..
                } => {
                    let g = path_geometry(m, d, path, q, Some(u), &mut self.scratch, Some(column));
                    let capacity = match self.capacity[j].as_ref().expect("built in new") {
                        CapacityModel::Thelen => {
                            let curves = parameters.thelen.as_ref().expect("checked in new");
                            thelen_max_active_force(parameters, curves, g.length, g.lengthening_speed)
                                .map_err(|e| {
                                    InputError::new(
                                        "force-velocity-diverged",
                                        format!(
                                            "at t = {time} s the force-velocity curve of muscle {} cannot be inverted at normalized fiber velocity {:.6} (as OpenSim's Thelen2003Muscle, which throws)",
                                            f.name, e.normalized_fiber_velocity
                                        ),
                                    )
                                    .with_hint("check the speeds (units, filtering) at that time")
                                })?
                        }
                        CapacityModel::Millard(mm) => mm
                            .max_active_force(g.length, g.lengthening_speed)
                            .map_err(|e| {
                                InputError::new(
                                    "muscle-curve-failed",
                                    format!(
                                        "at t = {time} s the curves of muscle {} cannot be evaluated (path length {} m, speed {} m/s): {} (OpenSim throws here too)",
                                        f.name, g.length, g.lengthening_speed, e.0
                                    ),
                                )
                                .with_hint("check the kinematics at that time")
                            })?,
                        CapacityModel::DeGroote(dm) => {
                            dm.max_active_force(g.length, g.lengthening_speed)
                        }
                    };
                    // OpenSim's formulas give NaN where a fiber has no length (a DeGroote fiber
                    // of zero width at the tendon's slack length): no program can be formed.
                    if !capacity.max_force.is_finite() {
                        return Err(InputError::new(
                            "muscle-capacity-undefined",
                            format!(
                                "at t = {time} s the force capacity of muscle {} is not defined (path length {} m, speed {} m/s, fiber length {} m)",
                                f.name, g.length, g.lengthening_speed, capacity.fiber_length
                            ),
                        )
                        .with_hint("check the kinematics at that time, and the muscle's tendon_slack_length and optimal_fiber_length"));
                    }
                    let passive = if self.passive_fiber_force {
                        let fp = match self.capacity[j].as_ref().expect("built in new") {
                            CapacityModel::Thelen => {
                                let curves = parameters.thelen.as_ref().expect("checked in new");
                                thelen_passive_force(parameters, curves, g.length)
                            }
                            CapacityModel::Millard(mm) => mm
                                .passive_force(g.length)
                                .expect("built by with_passive_fiber_force")
                                .map_err(|e| {
                                    InputError::new(
                                        "muscle-curve-failed",
                                        format!(
                                            "at t = {time} s the passive force-length curve of muscle {} cannot be evaluated (path length {} m): {} (OpenSim throws here too)",
                                            f.name, g.length, e.0
                                        ),
                                    )
                                    .with_hint("check the kinematics at that time")
                                })?,
                            CapacityModel::DeGroote(dm) => dm.passive_force(g.length),
                        };
                        if !fp.force_along_tendon.is_finite() {
                            return Err(InputError::new(
                                "muscle-passive-force-undefined",
                                format!(
                                    "at t = {time} s the passive fiber force of muscle {} is not finite (path length {} m, fiber length {} m, multiplier {})",
                                    f.name, g.length, fp.fiber_length, fp.multiplier
                                ),
                            )
                            .with_hint("check the kinematics at that time, and the muscle's tendon_slack_length, optimal_fiber_length and passive curve properties; or leave the passive fiber force option off"));
                        }
                        passive_force[j] = fp.force_along_tendon;
                        Some(fp)
                    } else {
                        None
                    };
                    muscles.push(MuscleCapacity {
                        mtu_length: g.length,
                        mtu_lengthening_speed: g.lengthening_speed,
                        capacity,
                        passive,
                    });
                    capacity.max_force
                }
                other => other
                    .optimal_force()
                    .expect("actuators have an optimal force"),
            };
        }
        // The known passive fiber forces move to the right-hand side.
        let mut rhs = tau.clone();
        if self.passive_fiber_force {
            for (j, &fp) in passive_force.iter().enumerate() {
                if fp != 0.0 {
                    rhs.axpy(-fp, &self.columns.column(j), 1.0);
                }
            }
        }
        let mut a = self.columns.clone();
        for (j, &fmax) in max_force.iter().enumerate() {
            a.column_mut(j).scale_mut(fmax);
        }
        let (lo, hi): (Vec<f64>, Vec<f64>) = self
            .actuators
            .iter()
            .map(|&i| (m.forces[i].control_range[0], m.forces[i].control_range[1]))
            .unzip();
        let program = |a: &DMatrix<f64>, b: &[f64]| {
            if self.exponent == 2.0 {
                qp::solve(a, b, &lo, &hi)
            } else {
                power::solve(a, b, &lo, &hi, self.exponent)
            }
        };
        let mut solution = match &self.reduction {
            None => program(&a, rhs.as_slice()),
            Some(r) => {
                let (ar, br) = r.rows(m, q, &a, rhs.as_slice());
                let mut s = program(&ar, &br);
                for k in &mut s.unmet_equations {
                    *k = r.free()[*k];
                }
                s
            }
        };
        if !solution.unmet_equations.is_empty() {
            let names: Vec<String> = solution
                .unmet_equations
                .iter()
                .map(|&k| format!("{} ({:.3e})", m.coordinates[k].name, rhs[k]))
                .collect();
            solution.note = Some(format!(
                "no actuator acts on {}, whose required generalized forces (N·m or N) are not zero: the equations of motion cannot be met there",
                names.join(", ")
            ));
        }
        let x = solution.x.clone();
        let force: Vec<f64> = x
            .iter()
            .zip(&max_force)
            .zip(&passive_force)
            .map(|((x, f), p)| x * f + p)
            .collect();
        // Σ R·F − τ_required with the total forces (passive fiber forces included).
        let mut eom = &self.columns * DVector::from_column_slice(&force) - &tau;
        if let Some(r) = &self.reduction {
            r.project(m, q, eom.as_mut_slice());
        }
        let mut muscle_generalized_force = vec![0.0; n];
        for (j, &i) in self.actuators.iter().enumerate() {
            if m.forces[i].force.is_muscle() {
                for (g, r) in muscle_generalized_force
                    .iter_mut()
                    .zip(self.columns.column(j).iter())
                {
                    *g += r * force[j];
                }
            }
        }
        let p = self.exponent;
        let term = |v: f64| if p == 2.0 { v * v } else { v.abs().powf(p) };
        let objective = x.iter().map(|&v| term(v)).sum();
        let objective_muscles = self
            .actuators
            .iter()
            .zip(&x)
            .filter(|(&i, _)| m.forces[i].force.is_muscle())
            .map(|(_, &v)| term(v))
            .sum();
        Ok(SoFrame {
            activation: x,
            force,
            passive_force,
            max_force,
            objective,
            objective_muscles,
            tau_required: tau.as_slice().to_vec(),
            eom_residual: eom.as_slice().to_vec(),
            muscle_generalized_force,
            muscles,
            solution,
        })
    }
}

/// The first few items of a list, and how many more.
fn cut_list(items: &[String]) -> String {
    let shown: Vec<&str> = items.iter().take(5).map(String::as_str).collect();
    if items.len() > shown.len() {
        format!(
            "{}, and {} more",
            shown.join(", "),
            items.len() - shown.len()
        )
    } else {
        shown.join(", ")
    }
}
