//! The model's kinematic constraints (its ConstraintSet) other than foot contact.
//!
//! Only OpenSim's CoordinateCouplerConstraint is read: `q_dependent = scale · f(q_independent)`,
//! a holonomic constraint enforced at the position, velocity and acceleration level (the patella
//! of the Rajagopal and LaiUhlrich knees: `knee_angle_r_beta = knee_angle_r`). Other constraint
//! classes are refused at load time, by name.

use crate::model::function::Function;

/// A CoordinateCouplerConstraint with one independent coordinate.
#[derive(Debug, Clone, PartialEq)]
pub struct CoordinateCoupler {
    pub name: String,
    /// OpenSim's `isEnforced`: a coupler that is not enforced does nothing.
    pub enforced: bool,
    /// Coordinate indices.
    pub dependent: usize,
    pub independent: usize,
    pub function: Function,
    pub scale_factor: f64,
}

/// One row of a coupler's velocity/acceleration equation at a state:
/// `u̇_dep − slope·u̇_ind = curvature_term`, i.e. the row `G = e_dep − slope·e_ind` with
/// `G·u̇ = curvature_term`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CouplerRow {
    pub dependent: usize,
    pub independent: usize,
    /// `s·f′(q_ind)`.
    pub slope: f64,
    /// `s·f″(q_ind)·u_ind²`.
    pub curvature_term: f64,
}

impl CoordinateCoupler {
    /// The dependent coordinate's value, speed and acceleration implied by the independent one.
    pub fn implied(&self, q: f64, u: f64, udot: f64) -> [f64; 3] {
        let [f, df, d2f] = self.function.derivs(q);
        let s = self.scale_factor;
        [s * f, s * df * u, s * (df * udot + d2f * u * u)]
    }

    /// The acceleration-level row at (q, u).
    pub fn row(&self, q: &[f64], u: &[f64]) -> CouplerRow {
        let [_, df, d2f] = self.function.derivs(q[self.independent]);
        let s = self.scale_factor;
        let ui = u[self.independent];
        CouplerRow {
            dependent: self.dependent,
            independent: self.independent,
            slope: s * df,
            curvature_term: s * d2f * ui * ui,
        }
    }
}
