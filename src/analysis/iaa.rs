//! Induced acceleration analysis: the acceleration each contributor induces,
//! `M·u̇_i = F_i − Gᵀλ_i`, `G·u̇_i = −b_i`, with foot contact as constraints whose active set is
//! decided once per frame on the `total` solution (OpenSim's InducedAccelerations).

use nalgebra::{DMatrix, DVector, Vector3};

use crate::analysis::constraint_system::{ConstraintSystem, ModelConstraints, Response};
use crate::analysis::contact::{ContactModel, Equation, SwitchRule};
use crate::analysis::generalized_forces::{
    actuator_columns, actuator_coordinates, external_load_force,
};
use crate::analysis::passive::{passive_elements, PassiveElement};
use crate::dynamics::dense::axpy;
use crate::dynamics::spatial::{angular, linear, Motion};
use crate::dynamics::{self, Data};
use crate::error::InputError;
use crate::geometry::PathScratch;
use crate::model::Model;
use crate::trial::AppliedLoad;

/// How the ground reaction is modelled and when a foot is constrained.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactSettings {
    pub model: ContactModel,
    /// Bodies that can contact the ground, each paired with the external load applied to it.
    pub bodies: Vec<usize>,
    pub rule: SwitchRule,
    /// N.
    pub force_threshold: f64,
    pub friction_coefficient: f64,
    /// m.
    pub contact_radius: f64,
}

impl ContactSettings {
    /// OpenSim's defaults for InducedAccelerations (rolling, 10 N, μ = 0.75, r = 0.01 m).
    pub fn rolling(bodies: Vec<usize>) -> Self {
        ContactSettings {
            model: ContactModel::Rolling,
            bodies,
            rule: SwitchRule::ForceNorm,
            force_threshold: 10.0,
            friction_coefficient: 0.75,
            contact_radius: 0.01,
        }
    }
}

/// What a contributor is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContributorKind {
    /// Everything together (all actuators, gravity, velocity, and the measured loads when no contact model is used).
    Total,
    /// One actuator (index into `IaaSolver::actuators`).
    Actuator(usize),
    /// One passive force element (index into `IaaSolver::passive`).
    Passive(usize),
    Gravity,
    /// Coriolis, centripetal and gyroscopic forces with the velocity-dependent constraint terms.
    Velocity,
    /// The measured external loads (only without a contact model).
    ExternalLoads,
}

/// One frame's inputs.
pub struct IaaFrameInput<'a> {
    pub q: &'a [f64],
    pub u: &'a [f64],
    /// Force of each actuator (order of `IaaSolver::actuators`).
    pub actuator_forces: &'a [f64],
    /// Measured loads at this frame, one per external force (ground frame).
    pub loads: &'a [AppliedLoad],
    /// For each load, the force in its own frame as OpenSim thresholds it (its norm is frame-free).
    pub load_force_norms: &'a [f64],
}

/// One foot's contact state at a frame.
#[derive(Debug, Clone, PartialEq)]
pub struct FootContact {
    pub body: usize,
    /// Index of the external load paired with this foot.
    pub load: Option<usize>,
    pub active: bool,
    pub point_ground: Vector3<f64>,
    /// (equation, enforced)
    pub equations: Vec<(Equation, bool)>,
}

/// One frame's results.
#[derive(Debug, Clone)]
pub struct IaaFrame {
    /// Generalized accelerations, `acc[(coordinate, contributor)]`.
    pub acc: DMatrix<f64>,
    /// Whole-body COM acceleration per contributor (m/s², ground).
    pub com_acc: Vec<Vector3<f64>>,
    /// Per contributor, per foot: [Fx, Fy, Fz, Mx, My, Mz] of the constraint on the foot as
    /// OpenSim reports it (the Gᵀλ force, i.e. minus the ground-on-foot force; moment about the
    /// foot's origin; ground frame).
    pub reactions: DMatrix<f64>,
    pub feet: Vec<FootContact>,
    pub n_multipliers: usize,
}

impl IaaFrame {
    /// The constraint reaction on `foot` for contributor `c`: [Fx, Fy, Fz, Mx, My, Mz].
    pub fn reaction(&self, c: usize, foot: usize) -> [f64; 6] {
        let mut r = [0.0; 6];
        for (k, x) in r.iter_mut().enumerate() {
            *x = self.reactions[(6 * foot + k, c)];
        }
        r
    }
}

/// Reusable per-thread solver for one model and contributor set.
pub struct IaaSolver<'m> {
    model: &'m Model,
    settings: ContactSettings,
    /// Indices into `Model::forces` of the actuators.
    pub actuators: Vec<usize>,
    /// The passive force elements and their indices into `Model::forces`.
    pub passive: Vec<(usize, PassiveElement)>,
    pub contributors: Vec<(String, ContributorKind)>,
    data: Data,
    scratch: PathScratch,
    column: Vec<f64>,
    unit_columns: DMatrix<f64>,
    gravity: DVector<f64>,
    velocity: DVector<f64>,
    external: Vec<f64>,
    vel_acc: Vec<Motion>,
    /// Locks and couplers; the couplers' rows at the prepared frame state.
    constraints: ModelConstraints,
    /// For each actuator, the coordinates its generalized force can reach.
    actuator_coordinates: Vec<Vec<usize>>,
    /// M⁻¹ of the free coordinates, zero on the locked ones (`locked_mask`).
    minv: DMatrix<f64>,
    locked_mask: Vec<bool>,
    sparse: SparseColumns,
    system: ConstraintSystem,
    response: Response,
    with_velocity: Vec<bool>,
    /// The (q, u) of the prepared frame state, bit patterns (empty before the first frame).
    state: Vec<u64>,
}

impl<'m> IaaSolver<'m> {
    /// A solver whose contributors are `actuators` (indices into `Model::forces`), every passive
    /// element of the model that applies force, gravity and velocity.
    pub fn new(
        model: &'m Model,
        actuators: Vec<usize>,
        settings: ContactSettings,
    ) -> Result<Self, InputError> {
        let n = model.n_coordinates();
        let mut contributors = vec![("total".to_string(), ContributorKind::Total)];
        for (j, &a) in actuators.iter().enumerate() {
            contributors.push((model.forces[a].name.clone(), ContributorKind::Actuator(j)));
        }
        let mut passive = Vec::new();
        for f in passive_elements(model) {
            contributors.push((
                model.forces[f].name.clone(),
                ContributorKind::Passive(passive.len()),
            ));
            passive.push((f, PassiveElement::new(model, f)?));
        }
        contributors.push(("gravity".into(), ContributorKind::Gravity));
        contributors.push(("velocity".into(), ContributorKind::Velocity));
        if settings.model == ContactModel::None {
            contributors.push(("external_loads".into(), ContributorKind::ExternalLoads));
        }
        let nc = contributors.len();
        let data = Data::new(model);
        let actuator_coordinates = actuators
            .iter()
            .map(|&a| actuator_coordinates(model, &data, a))
            .collect();
        Ok(IaaSolver {
            model,
            settings,
            passive,
            unit_columns: DMatrix::zeros(n, actuators.len()),
            actuators,
            contributors,
            data,
            actuator_coordinates,
            scratch: PathScratch::new(),
            column: vec![0.0; n],
            gravity: DVector::zeros(n),
            velocity: DVector::zeros(n),
            external: vec![0.0; n],
            vel_acc: vec![Motion::zeros(); model.bodies.len()],
            constraints: ModelConstraints {
                locked: (0..n).filter(|&k| model.coordinates[k].locked).collect(),
                couplers: Vec::new(),
            },
            minv: DMatrix::zeros(n, n),
            locked_mask: model.coordinates.iter().map(|c| c.locked).collect(),
            sparse: SparseColumns::default(),
            system: ConstraintSystem::default(),
            response: Response::default(),
            with_velocity: vec![false; nc],
            state: Vec::new(),
        })
    }

    /// The workspace, at the state of the last solved frame.
    pub fn data(&self) -> &Data {
        &self.data
    }

    pub fn settings(&self) -> &ContactSettings {
        &self.settings
    }

    /// Inverse dynamics with the measured loads at the last solved frame's state:
    /// τ = M·u̇ − G − V − Jᵀ·F_measured (OpenSim's InverseDynamicsSolver with ExternalLoads).
    pub fn inverse_dynamics_with_loads(
        &mut self,
        udot: &[f64],
        loads: &[AppliedLoad],
    ) -> DVector<f64> {
        let n = self.model.n_coordinates();
        let mut tau = DVector::zeros(n);
        dynamics::inverse_dynamics(self.model, &mut self.data, udot, &mut tau);
        external_load_force(&self.data, loads, &mut self.external);
        for (t, e) in tau.iter_mut().zip(&self.external) {
            *t -= e;
        }
        tau
    }

    /// Each actuator's generalized force per unit actuation at the last solved frame.
    pub fn actuator_unit_columns(&self) -> &DMatrix<f64> {
        &self.unit_columns
    }

    /// Solves one frame. `time` is only used in messages.
    pub fn solve(&mut self, input: &IaaFrameInput, time: f64) -> Result<IaaFrame, InputError> {
        self.prepare(input.q, input.u, time)?;
        self.decompose(input, time)
    }

    /// Whether `other` solves the same equations of motion (same bodies, joints, coordinates
    /// and gravity; the forces may differ): what [`IaaSolver::solve_at_state_of`] needs.
    pub fn has_dynamics_of(&self, other: &IaaSolver) -> bool {
        let (a, b) = (self.model, other.model);
        std::ptr::eq(a, b)
            || (a.gravity == b.gravity
                && a.bodies == b.bodies
                && a.joints == b.joints
                && a.coordinates == b.coordinates)
    }

    /// [`IaaSolver::solve`] for a frame whose state `other` has just solved, `other` having the
    /// dynamics of this solver ([`IaaSolver::has_dynamics_of`]: the joint-moment model of this
    /// one's, say): the frame's kinematics, mass matrix, gravity and velocity forces and M⁻¹
    /// are taken from it instead of being computed again (the same numbers, bit for bit).
    /// When `other`'s last state is not this frame's, they are computed.
    pub fn solve_at_state_of(
        &mut self,
        other: &IaaSolver,
        input: &IaaFrameInput,
        time: f64,
    ) -> Result<IaaFrame, InputError> {
        debug_assert!(self.has_dynamics_of(other));
        if is_state(&other.state, input.q, input.u) {
            self.data.copy_state_from(&other.data);
            self.velocity.copy_from(&other.velocity);
            self.gravity.copy_from(&other.gravity);
            self.vel_acc.copy_from_slice(&other.vel_acc);
            self.minv.copy_from(&other.minv);
            self.constraints
                .couplers
                .clone_from(&other.constraints.couplers);
            self.state.clone_from(&other.state);
        } else {
            self.prepare(input.q, input.u, time)?;
        }
        self.decompose(input, time)
    }

    /// The frame state at (q, u): kinematics, mass matrix, velocity and gravity forces, M⁻¹.
    fn prepare(&mut self, q: &[f64], u: &[f64], time: f64) -> Result<(), InputError> {
        let m = self.model;
        let d = &mut self.data;
        self.state.clear();
        dynamics::update_positions(m, d, q);
        dynamics::update_velocities(m, d, u);
        dynamics::compute_mass_matrix(m, d);
        dynamics::velocity_force(m, d, &mut self.velocity);
        self.vel_acc.copy_from_slice(&d.acc);
        dynamics::gravity_force(m, d, &mut self.gravity);
        // M⁻¹ of the free coordinates: the locks hold in every solve without rows of their own.
        dynamics::inverse_over_free_coordinates(d, &self.locked_mask, &mut self.minv, 1e-14)
            .map_err(|_| {
                InputError::new(
                    "singular-mass-matrix",
                    format!("at t = {time} s the mass matrix is not positive definite"),
                )
                .with_hint("check the model's masses and inertias")
            })?;
        let couplers = &mut self.constraints.couplers;
        couplers.clear();
        couplers.extend(m.enforced_couplers().map(|c| c.row(q, u)));
        self.state.extend(q.iter().chain(u).map(|x| x.to_bits()));
        Ok(())
    }

    /// The contributors' accelerations, reactions and COM accelerations at the prepared
    /// frame state.
    fn decompose(&mut self, input: &IaaFrameInput, time: f64) -> Result<IaaFrame, InputError> {
        let m = self.model;
        let n = m.n_coordinates();
        let d = &mut self.data;
        actuator_columns(
            m,
            d,
            input.q,
            &self.actuators,
            &mut self.scratch,
            &mut self.unit_columns,
        );
        if self.settings.model == ContactModel::None {
            external_load_force(d, input.loads, &mut self.external);
        }

        // Contributors' generalized forces, as their nonzeros, and whether they carry the
        // velocity terms. An actuator's column is nonzero only on its coordinates (fixed by
        // the model), so its entries are read there and nowhere else.
        let nc = self.contributors.len();
        let with_velocity = &mut self.with_velocity;
        let sparse = &mut self.sparse;
        sparse.clear();
        let unit = self.unit_columns.as_slice();
        for (c, (_, kind)) in self.contributors.iter().enumerate() {
            with_velocity[c] = matches!(kind, ContributorKind::Total | ContributorKind::Velocity);
            match *kind {
                ContributorKind::Total => {
                    let col = &mut self.column;
                    for (k, x) in col.iter_mut().enumerate() {
                        *x = self.gravity[k] + self.velocity[k];
                    }
                    for (j, &f) in input.actuator_forces.iter().enumerate() {
                        for &k in &self.actuator_coordinates[j] {
                            col[k] += unit[j * n + k] * f;
                        }
                    }
                    if self.settings.model == ContactModel::None {
                        for (x, e) in col.iter_mut().zip(&self.external) {
                            *x += e;
                        }
                    }
                    for (_, p) in &self.passive {
                        let k = p.coordinate();
                        col[k] += p.force(input.q[k], input.u[k]);
                    }
                    sparse.push_dense(col);
                }
                ContributorKind::Actuator(j) => {
                    let f = input.actuator_forces[j];
                    let r = &unit[j * n..(j + 1) * n];
                    sparse.push_column(self.actuator_coordinates[j].iter().map(|&k| (k, r[k] * f)));
                }
                ContributorKind::Passive(j) => {
                    let p = &self.passive[j].1;
                    let k = p.coordinate();
                    sparse.push_column(std::iter::once((k, p.force(input.q[k], input.u[k]))));
                }
                ContributorKind::Gravity => sparse.push_dense(self.gravity.as_slice()),
                ContributorKind::Velocity => sparse.push_dense(self.velocity.as_slice()),
                ContributorKind::ExternalLoads => sparse.push_dense(&self.external),
            }
        }
        debug_assert!(self
            .actuator_coordinates
            .iter()
            .enumerate()
            .all(|(j, ks)| { (0..n).all(|k| ks.contains(&k) || unit[j * n + k] == 0.0) }));

        // Which feet are on, and where.
        let mut feet: Vec<FootContact> = Vec::new();
        for &body in &self.settings.bodies {
            let load = input.loads.iter().position(|l| l.body == body);
            let (active, point) = match (self.settings.model, load) {
                (ContactModel::None, _) | (_, None) => (false, Vector3::zeros()),
                (_, Some(i)) => {
                    let measure = match self.settings.rule {
                        SwitchRule::ForceNorm => input.load_force_norms[i],
                        SwitchRule::VerticalForce => input.loads[i].force.y,
                    };
                    (
                        measure > self.settings.force_threshold,
                        input.loads[i].point,
                    )
                }
            };
            let equations = Equation::set_for(self.settings.model)
                .iter()
                .map(|&e| (e, active))
                .collect();
            feet.push(FootContact {
                body,
                load,
                active,
                point_ground: point,
                equations,
            });
        }

        // M⁻¹ (once per frame, in `prepare`): every contributor's answer is a sparse product
        // with it.
        let minv = &self.minv;

        // The active set: OpenSim's unilateral conditions on the total solution, foot by foot,
        // re-solving after each foot. A system is rebuilt only when the set has changed.
        let sys = &mut self.system;
        sys.build(d, &feet, &self.constraints, &self.vel_acc, minv, time)?;
        if self.settings.model == ContactModel::Rolling {
            for f in 0..feet.len() {
                if !feet[f].active {
                    continue;
                }
                let lambda = sys.multipliers(sparse.column(0));
                let get = |e: Equation| sys.lambda_of(&lambda, f, e);
                let normal = -get(Equation::Normal);
                let torque = get(Equation::Torsion);
                let tangential =
                    Vector3::new(get(Equation::NoSlipX), 0.0, get(Equation::NoSlipZ)).norm();
                let mu = self.settings.friction_coefficient;
                let mut on = [false; 4];
                if normal > 0.0 {
                    on[0] = true;
                    if tangential <= mu * normal {
                        on[1] = true;
                        on[2] = true;
                        if torque <= self.settings.contact_radius * mu * normal {
                            on[3] = true;
                        }
                    }
                }
                let mut changed = false;
                for (i, e) in feet[f].equations.iter_mut().enumerate() {
                    changed |= e.1 != on[i];
                    e.1 = on[i];
                }
                if changed {
                    sys.build(d, &feet, &self.constraints, &self.vel_acc, minv, time)?;
                }
            }
        }

        // Every contributor at once: its accelerations, reactions and COM acceleration are
        // linear in its (sparse) force column, through the frame's constrained response.
        let (j_com, c_com) = com_jacobian(m, d, &self.vel_acc);
        let response = &mut self.response;
        sys.response(d, &feet, minv, &j_com, &c_com, response);
        let nr = 6 * feet.len();
        let mut acc = DMatrix::zeros(n, nc);
        let mut reactions = DMatrix::zeros(nr, nc);
        let mut com_acc = Vec::with_capacity(nc);
        let (p, q, jp) = (&response.p, &response.q, &response.jp);
        // Reactions of the feet with enforced rows, gathered compactly and then placed.
        let nq = 6 * response.feet_on.len();
        let mut compact = vec![0.0; nq];
        for c in 0..nc {
            let ac = &mut acc.as_mut_slice()[c * n..(c + 1) * n];
            compact.fill(0.0);
            let mut com = [0.0; 3];
            for &(k, v) in sparse.column(c) {
                axpy(ac, &p[k * n..(k + 1) * n], v);
                axpy(&mut compact, &q[k * nq..(k + 1) * nq], v);
                for (i, x) in com.iter_mut().enumerate() {
                    *x += jp[i * n + k] * v;
                }
            }
            if with_velocity[c] {
                axpy(ac, &response.acc_velocity, 1.0);
                axpy(&mut compact, &response.reaction_velocity, 1.0);
                axpy(&mut com, &response.com_velocity, 1.0);
            }
            let rc = &mut reactions.as_mut_slice()[c * nr..(c + 1) * nr];
            for (slot, &f) in response.feet_on.iter().enumerate() {
                rc[6 * f..6 * f + 6].copy_from_slice(&compact[6 * slot..6 * slot + 6]);
            }
            com_acc.push(Vector3::from(com));
        }
        let n_multipliers = feet
            .iter()
            .map(|f| f.equations.iter().filter(|e| e.1).count())
            .sum();
        Ok(IaaFrame {
            acc,
            com_acc,
            reactions,
            feet,
            n_multipliers,
        })
    }
}

/// Whether `state` holds the bit patterns of (q, u).
fn is_state(state: &[u64], q: &[f64], u: &[f64]) -> bool {
    state.len() == q.len() + u.len()
        && state
            .iter()
            .zip(q.iter().chain(u))
            .all(|(&s, x)| s == x.to_bits())
}

/// Jacobian of the whole-body COM and its velocity term: a_com = J·u̇ + c.
fn com_jacobian(
    model: &Model,
    d: &Data,
    vel_acc: &[Motion],
) -> (nalgebra::Matrix3xX<f64>, Vector3<f64>) {
    let n = model.n_coordinates();
    let total = model.total_mass();
    let mut j = nalgebra::Matrix3xX::zeros(n);
    let mut c = Vector3::zeros();
    for (b, body) in model.bodies.iter().enumerate().skip(1) {
        let w = body.mass / total;
        let p = d.body_com[b];
        for &k in &d.body_coordinates[b] {
            let s = &d.motion[k];
            let col = linear(s) + angular(s).cross(&p);
            let mut jc = j.column_mut(k);
            jc += col * w;
        }
        let v = d.body_velocity[b];
        let vp = linear(&v) + angular(&v).cross(&p);
        let a = linear(&vel_acc[b]) + angular(&vel_acc[b]).cross(&p) + angular(&v).cross(&vp);
        c += a * w;
    }
    (j, c)
}

/// The contributors' force columns by their (possibly) nonzero entries, rebuilt each frame in
/// buffers reused across frames.
#[derive(Debug, Clone, Default)]
struct SparseColumns {
    entries: Vec<(usize, f64)>,
    start: Vec<usize>,
}

impl SparseColumns {
    fn clear(&mut self) {
        self.entries.clear();
        self.start.clear();
        self.start.push(0);
    }

    /// Appends a column given by its (coordinate, value) entries.
    fn push_column(&mut self, entries: impl Iterator<Item = (usize, f64)>) {
        self.entries.extend(entries);
        self.start.push(self.entries.len());
    }

    /// Appends a dense column.
    fn push_dense(&mut self, col: &[f64]) {
        self.push_column(col.iter().copied().enumerate());
    }

    fn column(&self, c: usize) -> &[(usize, f64)] {
        &self.entries[self.start[c]..self.start[c + 1]]
    }
}
