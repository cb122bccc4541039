//! The ConstraintSet: CoordinateCouplerConstraints, the one class supported.

use roxmltree::Node;

use super::Loader;
use crate::model::constraint::CoordinateCoupler;
use crate::model::error::ModelError;
use crate::model::function::Function;
use crate::model::types::Coordinate;
use crate::model::xml;

use crate::model::error::ModelErrorKind::{Invalid, MissingReference, Unsupported};

impl Loader {
    /// One element of the ConstraintSet: a CoordinateCouplerConstraint, or a precise refusal.
    pub(super) fn constraint(
        &self,
        c: Node,
        coordinates: &[Coordinate],
    ) -> Result<CoordinateCoupler, ModelError> {
        let tag = c.tag_name().name();
        if tag != "CoordinateCouplerConstraint" {
            return Err(ModelError::at(
                Unsupported,
                c,
                format!("constraint type {tag} is not supported (only CoordinateCouplerConstraint is)"),
            )
            .with_hint("remove the constraint, or replace it by a CoordinateCouplerConstraint if it couples coordinates"));
        }
        let enforced = match xml::child(c, "isEnforced") {
            Some(n) => xml::bool_value(n)?,
            None => !xml::child_bool_or(c, "isDisabled", false)?,
        };
        let coordinate = |tag: &str| -> Result<usize, ModelError> {
            let n = xml::require_child(c, tag)?;
            let names: Vec<&str> = xml::text(n).split_whitespace().collect();
            match names.as_slice() {
                [one] => self.coordinate_index.get(*one).copied().ok_or_else(|| {
                    ModelError::at(
                        MissingReference,
                        n,
                        format!("coordinate '{one}' is not in the model"),
                    )
                }),
                [] => Err(ModelError::at(Invalid, n, "no coordinate named")),
                _ => Err(ModelError::at(
                    Unsupported,
                    n,
                    format!(
                        "a coupler with {} independent coordinates is not supported yet (one is)",
                        names.len()
                    ),
                )),
            }
        };
        let independent = coordinate("independent_coordinate_names")?;
        let dependent = coordinate("dependent_coordinate_name")?;
        if independent == dependent {
            return Err(ModelError::at(
                Invalid,
                c,
                "the dependent coordinate is also the independent one",
            ));
        }
        let holder = xml::require_child(c, "coupled_coordinates_function")?;
        let function = Function::from_parent_xml(holder)?
            .ok_or_else(|| ModelError::at(Invalid, holder, "no function given for the coupler"))?;
        let scale_factor = xml::child_f64_or(c, "scale_factor", 1.0)?;
        if !scale_factor.is_finite() {
            return Err(ModelError::at(Invalid, c, "scale_factor is not finite"));
        }
        if enforced && (coordinates[dependent].locked || coordinates[dependent].prescribed) {
            return Err(ModelError::at(
                Unsupported,
                c,
                format!(
                    "the dependent coordinate '{}' is also locked: the two constraints conflict",
                    coordinates[dependent].name
                ),
            ));
        }
        Ok(CoordinateCoupler {
            name: xml::name(c).to_string(),
            enforced,
            dependent,
            independent,
            function,
            scale_factor,
        })
    }
}
