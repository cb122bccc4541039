//! Foot–ground contact as constraint equations at the acceleration level.
//!
//! Rolling contact reproduces OpenSim's RollingOnSurfaceConstraint (Simbody PointInPlane,
//! ConstantAngle and two NoSlip1D constraints on a ground plane with normal +Y): the point of
//! the foot at the centre of pressure does not leave the plane (`normal`), does not slide along
//! ground X and Z (`no_slip_x`, `no_slip_z`), and the foot does not spin about the normal
//! (`torsion`). A welded foot holds all six; a point contact holds the three point equations.
//!
//! Each equation is `G·u̇ = −b` with `b` the velocity-dependent part (Simbody's `paerr` with
//! u̇ = 0), and its multiplier λ enters `M·u̇ = F − Gᵀλ`, as in Simbody: the force the ground
//! applies is −Gᵀλ.

use nalgebra::Vector3;

use crate::dynamics::spatial::{angular, linear, Motion};
use crate::dynamics::Data;

/// Which contact model replaces the measured ground reaction.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactModel {
    /// OpenSim's RollingOnSurfaceConstraint (the default).
    Rolling,
    /// The foot welded to the ground (all 6 relative motions held).
    Weld,
    /// The foot point at the COP held fixed (3 translations), rotation free.
    Point,
    /// No contact constraint: the measured loads are applied as a known external force and
    /// reported as their own contributor.
    None,
}

impl ContactModel {
    pub fn as_str(self) -> &'static str {
        match self {
            ContactModel::Rolling => "rolling",
            ContactModel::Weld => "weld",
            ContactModel::Point => "point",
            ContactModel::None => "none",
        }
    }
}

/// When a foot is constrained.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SwitchRule {
    /// OpenSim's rule: |F| (3-D norm of the foot's measured force) > threshold.
    ForceNorm,
    /// Vertical component of the measured force > threshold.
    VerticalForce,
}

/// One scalar constraint equation of a foot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Equation {
    Normal,
    NoSlipX,
    NoSlipZ,
    Torsion,
    /// Weld: rotations about ground X, Y, Z held.
    AngularX,
    AngularY,
    AngularZ,
}

impl Equation {
    pub fn name(self) -> &'static str {
        match self {
            Equation::Normal => "normal",
            Equation::NoSlipX => "no_slip_x",
            Equation::NoSlipZ => "no_slip_z",
            Equation::Torsion => "torsion",
            Equation::AngularX => "angular_x",
            Equation::AngularY => "angular_y",
            Equation::AngularZ => "angular_z",
        }
    }

    /// The equations a contact model imposes on a foot, in reporting order.
    pub fn set_for(model: ContactModel) -> &'static [Equation] {
        match model {
            ContactModel::Rolling => &[
                Equation::Normal,
                Equation::NoSlipX,
                Equation::NoSlipZ,
                Equation::Torsion,
            ],
            ContactModel::Weld => &[
                Equation::Normal,
                Equation::NoSlipX,
                Equation::NoSlipZ,
                Equation::AngularX,
                Equation::AngularY,
                Equation::AngularZ,
            ],
            ContactModel::Point => &[Equation::Normal, Equation::NoSlipX, Equation::NoSlipZ],
            ContactModel::None => &[],
        }
    }
}

/// What one equation contributes besides its Jacobian row: the velocity term, and the spatial
/// force (ground Plücker) that a unit multiplier applies to the body as Gᵀλ.
#[derive(Debug, Clone, Copy)]
pub struct ConstraintTerms {
    pub bias: f64,
    pub unit_force: Motion,
}

/// Writes the Jacobian row of one equation for contact point `p` (ground) on `body` into `row`
/// (length n_coordinates, overwritten) and returns its other terms. `a_vel`: the body's
/// velocity-only spatial acceleration (u̇ = 0, no gravity).
pub fn constraint_row(
    data: &Data,
    body: usize,
    p: &Vector3<f64>,
    eq: Equation,
    a_vel: &Motion,
    row: &mut [f64],
) -> ConstraintTerms {
    let v = data.body_velocity[body];
    let w = angular(&v);
    row.fill(0.0);
    let point_eq = |d: Vector3<f64>, row: &mut [f64]| -> (f64, Motion) {
        // d·(J_p u̇ + J̇_p u): J_p columns are lin(S) + ang(S) × p.
        let pd = p.cross(&d);
        for &k in &data.body_coordinates[body] {
            let s = &data.motion[k];
            row[k] = d.dot(&linear(s)) + pd.dot(&angular(s));
        }
        let vp = linear(&v) + w.cross(p);
        let a_bias = linear(a_vel) + angular(a_vel).cross(p) + w.cross(&vp);
        (
            d.dot(&a_bias),
            crate::dynamics::spatial::force_at_point(d, p),
        )
    };
    let angular_eq = |e: Vector3<f64>, row: &mut [f64]| -> (f64, Motion) {
        for &k in &data.body_coordinates[body] {
            row[k] = e.dot(&angular(&data.motion[k]));
        }
        (
            e.dot(&angular(a_vel)),
            crate::dynamics::spatial::spatial(e, Vector3::zeros()),
        )
    };
    let (bias, unit_force) = match eq {
        Equation::Normal => point_eq(Vector3::y(), row),
        Equation::NoSlipX => point_eq(Vector3::x(), row),
        Equation::NoSlipZ => point_eq(Vector3::z(), row),
        Equation::Torsion => {
            // Simbody ConstantAngle with base axis X (ground) and follower axis Z (foot, as it
            // stands now): ŷ·α + ω·((ω × ẑ) × x̂) = α_y + ω_x ω_z.
            let (b, f) = angular_eq(Vector3::y(), row);
            (b + w.x * w.z, f)
        }
        Equation::AngularX => angular_eq(Vector3::x(), row),
        Equation::AngularY => angular_eq(Vector3::y(), row),
        Equation::AngularZ => angular_eq(Vector3::z(), row),
    };
    ConstraintTerms { bias, unit_force }
}
