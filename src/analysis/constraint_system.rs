//! One frame's constraint algebra: the enforced contact (and lock) rows G with their velocity
//! terms b, Y = M⁻¹Gᵀ, A⁻¹ = (G M⁻¹ Gᵀ)⁻¹, and from them the constrained response that every
//! contributor is read from. The solver owns one system and one response and refills them
//! frame after frame, so the buffers are allocated once.
//!
//! With M·u̇ = F − Gᵀλ and G·u̇ = −b: λ = A⁻¹(Yᵀ F + b) and u̇ = M⁻¹F − Yλ, i.e.
//! u̇ = P·F − K·b with K = Y A⁻¹ and P = M⁻¹ − K Yᵀ (the contributor's ground reaction is
//! R·λ, R holding each row's unit force on its foot). P, Q = R A⁻¹ Yᵀ and J_com·P are formed
//! once per frame; each contributor is then one sparse product with its force column.

use nalgebra::{DMatrix, Matrix3xX, Vector3};

use crate::analysis::contact::{constraint_row, Equation};
use crate::analysis::iaa::FootContact;
use crate::analysis::ContactModel;
use crate::dynamics::dense::{axpy, dot};
use crate::dynamics::spatial::{angular, linear, Motion};
use crate::dynamics::spd::spd_inverse;
use crate::dynamics::Data;
use crate::error::{Hint, InputError, Setting};
use crate::model::constraint::CouplerRow;

/// Multipliers of rows with a Jacobian norm below this (relative to the largest) are redundant
/// (e.g. out-of-plane equations of a planar model) and set to zero.
const REDUNDANT_ROW: f64 = 1e-12;

/// The `foot` of a coordinate coupler's row: no reaction on any foot.
const COUPLER: usize = usize::MAX;

/// The model's own constraints at a frame state, which hold in every contributor's solve beside
/// the feet's: locked coordinates and enforced couplers.
#[derive(Debug, Clone, Default)]
pub(crate) struct ModelConstraints {
    /// Locked coordinates (u̇_k = 0). They have no rows: the system is solved with the inverse
    /// mass matrix of the free coordinates (zero on the locked ones, see
    /// [`inverse_over_free_coordinates`](crate::dynamics::inverse_over_free_coordinates)),
    /// which is the response with the locks enforced, and the other rows' entries on locked
    /// coordinates are zeroed (they multiply u̇_k = 0).
    pub locked: Vec<usize>,
    /// The enforced couplers' rows at the frame state.
    pub couplers: Vec<CouplerRow>,
}

/// The enforced constraint rows of a frame, factored for repeated solves.
#[derive(Debug, Clone, Default)]
pub(crate) struct ConstraintSystem {
    n: usize,
    /// (foot, equation, unit force of Gᵀλ on the foot) per kept row; coupler rows have foot
    /// = `COUPLER`. Rows whose Jacobian vanishes on the free coordinates are left out: their
    /// multipliers are 0.
    rows: Vec<(usize, Equation, Motion)>,
    /// G, row-major (rows × n).
    g: Vec<f64>,
    bias: Vec<f64>,
    /// Y = M⁻¹Gᵀ, column-major (n × rows).
    y: Vec<f64>,
    /// A = G Y and its inverse (rows × rows), with scratch.
    a: Vec<f64>,
    a_inv: Vec<f64>,
    work: Vec<f64>,
}

/// A frame's constrained response: for a force column F, u̇ = P·F, the reactions (6 per foot
/// with enforced rows, in `feet_on` order: force, moment about the foot's origin, ground) are
/// Q·F and the COM acceleration J_com·P·F; a column that carries the velocity terms adds the
/// `*_velocity` vectors. Column-major, except `jp` (3 rows of n). Feet without enforced rows
/// have zero reactions.
#[derive(Debug, Clone, Default)]
pub(crate) struct Response {
    pub p: Vec<f64>,
    pub feet_on: Vec<usize>,
    pub q: Vec<f64>,
    pub jp: Vec<f64>,
    pub acc_velocity: Vec<f64>,
    pub reaction_velocity: Vec<f64>,
    pub com_velocity: [f64; 3],
    /// Scratch: K = Y A⁻¹ (n × rows), R (6·feet × rows), R A⁻¹.
    k: Vec<f64>,
    r: Vec<f64>,
    ra: Vec<f64>,
}

impl ConstraintSystem {
    /// Refills the system with the enforced equations of `feet` and the model's own constraints
    /// at the state of `d`. `vel_acc`: each body's velocity-only spatial acceleration; `minv`:
    /// the inverse mass matrix of the coordinates not in `model.locked` (zero on those).
    pub fn build(
        &mut self,
        d: &Data,
        feet: &[FootContact],
        model: &ModelConstraints,
        vel_acc: &[Motion],
        minv: &DMatrix<f64>,
        time: f64,
    ) -> Result<(), InputError> {
        let n = minv.nrows();
        self.n = n;
        self.rows.clear();
        self.g.clear();
        self.bias.clear();
        for (f, foot) in feet.iter().enumerate() {
            for &(e, on) in &foot.equations {
                if on {
                    let start = self.g.len();
                    self.g.resize(start + n, 0.0);
                    let t = constraint_row(
                        d,
                        foot.body,
                        &foot.point_ground,
                        e,
                        &vel_acc[foot.body],
                        &mut self.g[start..],
                    );
                    self.rows.push((f, e, t.unit_force));
                    self.bias.push(t.bias);
                }
            }
        }
        // u̇_dep − a·u̇_ind = s·f″·u_ind², i.e. G·u̇ = −b with b = −s·f″·u_ind².
        for c in &model.couplers {
            let start = self.g.len();
            self.g.resize(start + n, 0.0);
            self.g[start + c.dependent] = 1.0;
            self.g[start + c.independent] -= c.slope;
            self.rows.push((COUPLER, Equation::Normal, Motion::zeros()));
            self.bias.push(-c.curvature_term);
        }

        // The locked coordinates do not move: their entries multiply zero.
        for row in self.g.chunks_exact_mut(n.max(1)) {
            for &k in &model.locked {
                row[k] = 0.0;
            }
        }

        // Leave out redundant rows (compacting in place).
        let norms: Vec<f64> = self
            .g
            .chunks_exact(n.max(1))
            .map(|row| dot(row, row).sqrt())
            .collect();
        let scale = norms.iter().copied().fold(0.0, f64::max);
        let mut kept = 0;
        for (i, &norm) in norms.iter().enumerate() {
            if norm > REDUNDANT_ROW * scale {
                if kept != i {
                    self.g.copy_within(i * n..(i + 1) * n, kept * n);
                    self.rows[kept] = self.rows[i];
                    self.bias[kept] = self.bias[i];
                }
                kept += 1;
            }
        }
        self.rows.truncate(kept);
        self.bias.truncate(kept);
        self.g.truncate(kept * n);
        let m = kept;

        // Y = M⁻¹Gᵀ column by column from the few nonzeros of each row (a foot's chain).
        let mv = minv.as_slice();
        reset(&mut self.y, n * m);
        for i in 0..m {
            let yi = &mut self.y[i * n..(i + 1) * n];
            for (k, &gik) in self.g[i * n..(i + 1) * n].iter().enumerate() {
                if gik != 0.0 {
                    axpy(yi, &mv[k * n..(k + 1) * n], gik);
                }
            }
        }
        // A = G Y, symmetrized against round-off.
        reset(&mut self.a, m * m);
        for j in 0..m {
            for i in 0..m {
                self.a[j * m + i] = dot(&self.g[i * n..(i + 1) * n], &self.y[j * n..(j + 1) * n]);
            }
        }
        for j in 0..m {
            for i in 0..j {
                let v = (self.a[j * m + i] + self.a[i * m + j]) * 0.5;
                self.a[j * m + i] = v;
                self.a[i * m + j] = v;
            }
        }
        reset(&mut self.a_inv, m * m);
        reset(&mut self.work, m * m);
        if m > 0 && spd_inverse(&self.a, m, &mut self.a_inv, &mut self.work, 1e-12).is_err() {
            let which: Vec<String> = self
                .rows
                .iter()
                .map(|r| match r.0 {
                    COUPLER => "a coordinate coupler".to_string(),
                    f => format!("{} of contact {}", r.1.name(), f),
                })
                .collect();
            return Err(InputError::new(
                "singular-contact-constraint",
                format!("at t = {time} s the contact constraints are linearly dependent ({}): the ground reaction cannot be decomposed", which.join(", ")),
            )
            .with_hint(Hint::new().text("use fewer constraint equations (e.g. ").setting(Setting::Contact(ContactModel::Rolling)).text(" or ").setting(Setting::Contact(ContactModel::Point)).text(" instead of weld), or check that the contact bodies can move")));
        }
        Ok(())
    }

    /// λ = A⁻¹(Yᵀ F + b) for one force column given by its nonzeros (k, F_k), with the
    /// velocity terms b.
    pub fn multipliers(&self, force: &[(usize, f64)]) -> Vec<f64> {
        let (n, m) = (self.n, self.rows.len());
        let rhs: Vec<f64> = (0..m)
            .map(|i| {
                let yi = &self.y[i * n..(i + 1) * n];
                force.iter().map(|&(k, v)| yi[k] * v).sum::<f64>() + self.bias[i]
            })
            .collect();
        (0..m)
            .map(|i| (0..m).map(|j| self.a_inv[j * m + i] * rhs[j]).sum())
            .collect()
    }

    /// The multiplier of `foot`'s equation `e` in `lambda` (0 when not enforced or redundant).
    pub fn lambda_of(&self, lambda: &[f64], foot: usize, e: Equation) -> f64 {
        self.rows
            .iter()
            .position(|r| r.0 == foot && r.1 == e)
            .map(|i| lambda[i])
            .unwrap_or(0.0)
    }

    /// Fills `out` with this system's response (see [`Response`]); `j_com`, `c_com`: the COM
    /// acceleration is J_com·u̇ + c_com.
    pub fn response(
        &self,
        d: &Data,
        feet: &[FootContact],
        minv: &DMatrix<f64>,
        j_com: &Matrix3xX<f64>,
        c_com: &Vector3<f64>,
        out: &mut Response,
    ) {
        let n = self.n;
        let m = self.rows.len();
        out.feet_on.clear();
        out.feet_on
            .extend((0..feet.len()).filter(|&f| self.rows.iter().any(|r| r.0 == f)));
        let nr = 6 * out.feet_on.len();
        out.p.clear();
        out.p.extend_from_slice(minv.as_slice());
        reset(&mut out.q, nr * n);
        reset(&mut out.acc_velocity, n);
        reset(&mut out.reaction_velocity, nr);
        if m > 0 {
            // R: each row's unit spatial force moved to its foot's origin.
            reset(&mut out.r, nr * m);
            for (i, (f, _, unit)) in self.rows.iter().enumerate() {
                if *f == COUPLER {
                    continue;
                }
                let slot = out
                    .feet_on
                    .iter()
                    .position(|x| x == f)
                    .expect("foot has rows");
                let o = d.body_origin[feet[*f].body];
                let force = linear(unit);
                let moment = angular(unit) - o.cross(&force);
                for k in 0..3 {
                    out.r[i * nr + 6 * slot + k] = force[k];
                    out.r[i * nr + 6 * slot + 3 + k] = moment[k];
                }
            }
            // K = Y A⁻¹ and R A⁻¹, column j = Σ_i (column i) A⁻¹(i, j).
            reset(&mut out.k, n * m);
            reset(&mut out.ra, nr * m);
            for j in 0..m {
                for i in 0..m {
                    let aij = self.a_inv[j * m + i];
                    axpy(
                        &mut out.k[j * n..(j + 1) * n],
                        &self.y[i * n..(i + 1) * n],
                        aij,
                    );
                    axpy(
                        &mut out.ra[j * nr..(j + 1) * nr],
                        &out.r[i * nr..(i + 1) * nr],
                        aij,
                    );
                }
            }
            // P = M⁻¹ − K Yᵀ (symmetric: its lower triangle, then mirrored) and
            // Q = R A⁻¹ Yᵀ, column c from row c of Y.
            for c in 0..n {
                let pc = &mut out.p[c * n + c..(c + 1) * n];
                let qc = &mut out.q[c * nr..(c + 1) * nr];
                for i in 0..m {
                    let y = self.y[i * n + c];
                    axpy(pc, &out.k[i * n + c..(i + 1) * n], -y);
                    axpy(qc, &out.ra[i * nr..(i + 1) * nr], y);
                }
            }
            for c in 0..n {
                for r in c + 1..n {
                    out.p[r * n + c] = out.p[c * n + r];
                }
            }
            // Velocity terms: −K b and R A⁻¹ b.
            for (i, &b) in self.bias.iter().enumerate() {
                axpy(&mut out.acc_velocity, &out.k[i * n..(i + 1) * n], -b);
                axpy(&mut out.reaction_velocity, &out.ra[i * nr..(i + 1) * nr], b);
            }
        }
        // J_com·P by rows: row i = Σ_r J_com(i, r)·(row r of P), and P is symmetric, so row r
        // is its contiguous column r.
        reset(&mut out.jp, 3 * n);
        let js = j_com.as_slice();
        for r in 0..n {
            let pr = &out.p[r * n..(r + 1) * n];
            for i in 0..3 {
                axpy(&mut out.jp[i * n..(i + 1) * n], pr, js[3 * r + i]);
            }
        }
        let mut com = [c_com.x, c_com.y, c_com.z];
        for (r, &a) in out.acc_velocity.iter().enumerate() {
            axpy(&mut com, &js[3 * r..3 * r + 3], a);
        }
        out.com_velocity = com;
    }
}

/// Resizes `v` to `len` zeros (keeping its allocation).
fn reset(v: &mut Vec<f64>, len: usize) {
    v.clear();
    v.resize(len, 0.0);
}
