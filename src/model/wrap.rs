//! Wrap objects (a body's WrapObjectSet) and a path's PathWraps, as read from an `.osim`.
//!
//! The geometry of wrapping (tangent points, arc lengths) is in `geometry/wrap/`; this file only
//! holds what the model says.

use nalgebra::Vector3;

use crate::model::error::{ModelError, ModelErrorKind};
use crate::model::types::Transform;
use crate::model::xml;

/// The surface of a wrap object, in the wrap object's own frame (OpenSim's conventions: a
/// cylinder's axis is its frame's z axis, centred on the origin; a torus lies in the xy plane).
#[derive(Debug, Clone, PartialEq)]
pub enum WrapShape {
    Cylinder {
        radius: f64,
        length: f64,
    },
    Sphere {
        radius: f64,
    },
    /// Semi-axes along the frame's x, y, z (OpenSim's `dimensions`).
    Ellipsoid {
        dimensions: Vector3<f64>,
    },
    Torus {
        inner_radius: f64,
        outer_radius: f64,
    },
}

/// OpenSim's `quadrant` property: the side of the object a path may wrap over.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quadrant {
    All,
    /// Only the half-space where coordinate `axis` (0 = x, 1 = y, 2 = z) of the wrap frame has
    /// this sign.
    Half {
        axis: usize,
        positive: bool,
    },
}

impl Quadrant {
    /// OpenSim's `quadrant` property (`WrapObject::extendFinalizeFromProperties`): `all`/`ALL`/`All`
    /// or `Unassigned` (the default), `x`/`+x`/`X`/`+X`, `-x`/`-X`, and the same for y and z.
    pub fn parse(text: &str) -> Result<Quadrant, String> {
        let half = |axis, positive| Ok(Quadrant::Half { axis, positive });
        match text.trim() {
            "all" | "ALL" | "All" | "Unassigned" => Ok(Quadrant::All),
            "x" | "+x" | "X" | "+X" => half(0, true),
            "-x" | "-X" => half(0, false),
            "y" | "+y" | "Y" | "+Y" => half(1, true),
            "-y" | "-Y" => half(1, false),
            "z" | "+z" | "Z" | "+Z" => half(2, true),
            "-z" | "-Z" => half(2, false),
            other => Err(format!(
                "quadrant '{other}' is not one of all, +x, -x, +y, -y, +z, -z"
            )),
        }
    }
}

/// A wrap object fixed to a body.
#[derive(Debug, Clone, PartialEq)]
pub struct WrapObject {
    pub name: String,
    /// Model body index the object is attached to.
    pub body: usize,
    /// OpenSim's `active`: an inactive object never wraps.
    pub active: bool,
    /// The wrap frame in the body frame (`translation`, then the body-fixed X-Y-Z
    /// `xyz_body_rotation`): `p_body = translation + rotation · p_wrap`.
    pub transform: Transform,
    pub quadrant: Quadrant,
    pub shape: WrapShape,
}

/// OpenSim's PathWrap `method` (used by ellipsoids; other shapes ignore it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WrapMethod {
    Hybrid,
    Midpoint,
    Axial,
}

impl WrapMethod {
    /// OpenSim's spellings (`PathWrap::extendConnectToModel`): `hybrid`/`Hybrid`/`HYBRID`,
    /// the same for midpoint and axial, and `Unassigned` (= hybrid).
    pub fn parse(text: &str) -> Result<WrapMethod, String> {
        match text.trim() {
            "hybrid" | "Hybrid" | "HYBRID" | "Unassigned" => Ok(WrapMethod::Hybrid),
            "midpoint" | "Midpoint" | "MIDPOINT" => Ok(WrapMethod::Midpoint),
            "axial" | "Axial" | "AXIAL" => Ok(WrapMethod::Axial),
            other => Err(format!(
                "wrap method '{other}' is not one of hybrid, midpoint, axial"
            )),
        }
    }
}

/// Reads a `<WrapCylinder>`, `<WrapSphere>`, `<WrapEllipsoid>` or `<WrapTorus>` element of a
/// body's WrapObjectSet, with OpenSim 4.6's defaults for absent properties (`active` true,
/// `xyz_body_rotation` and `translation` zero, `quadrant` all; cylinder radius 1 and length 1,
/// sphere radius 0.05, ellipsoid dimensions 0.05 0.05 0.05, torus inner radius 0.01 and outer
/// radius 0.05) and its checks (a cylinder's radius and length and a sphere's radius may not be
/// negative; ellipsoid dimensions and torus radii must be positive, the outer radius larger than
/// the inner).
pub fn wrap_object_from_xml(node: roxmltree::Node, body: usize) -> Result<WrapObject, ModelError> {
    use ModelErrorKind::{Invalid, Unsupported};
    let invalid = |n: roxmltree::Node, msg: String| ModelError::at(Invalid, n, msg);
    let prop = |tag: &str| xml::child(node, tag).unwrap_or(node);
    let number = |tag: &str, default: f64| xml::child_f64_or(node, tag, default);
    let shape = match node.tag_name().name() {
        "WrapCylinder" => {
            let radius = number("radius", 1.0)?;
            let length = number("length", 1.0)?;
            if radius < 0.0 {
                return Err(invalid(
                    prop("radius"),
                    "radius cannot be less than zero".into(),
                ));
            }
            if length < 0.0 {
                return Err(invalid(
                    prop("length"),
                    "length cannot be less than zero".into(),
                ));
            }
            WrapShape::Cylinder { radius, length }
        }
        "WrapSphere" => {
            let radius = number("radius", 0.05)?;
            if radius < 0.0 {
                return Err(invalid(
                    prop("radius"),
                    "radius cannot be less than zero".into(),
                ));
            }
            WrapShape::Sphere { radius }
        }
        "WrapEllipsoid" => {
            let dimensions = xml::child_vec3_or(node, "dimensions", Vector3::repeat(0.05))?;
            if dimensions.iter().any(|d| *d <= 0.0) {
                return Err(invalid(
                    prop("dimensions"),
                    "the ellipsoid's dimensions must be positive".into(),
                ));
            }
            WrapShape::Ellipsoid { dimensions }
        }
        "WrapTorus" => {
            let inner_radius = number("inner_radius", 0.01)?;
            let outer_radius = number("outer_radius", 0.05)?;
            if inner_radius <= 0.0 {
                return Err(invalid(
                    prop("inner_radius"),
                    "inner radius must be positive".into(),
                ));
            }
            if outer_radius <= 0.0 {
                return Err(invalid(
                    prop("outer_radius"),
                    "outer radius must be positive".into(),
                ));
            }
            if outer_radius <= inner_radius {
                return Err(invalid(
                    prop("outer_radius"),
                    "outer radius must be larger than the inner radius".into(),
                ));
            }
            WrapShape::Torus {
                inner_radius,
                outer_radius,
            }
        }
        other => {
            return Err(ModelError::at(
                Unsupported,
                node,
                format!("wrap object type <{other}> is not supported"),
            ))
        }
    };
    let quadrant = match xml::child(node, "quadrant") {
        Some(q) if !xml::text(q).is_empty() => {
            Quadrant::parse(xml::text(q)).map_err(|e| invalid(q, e))?
        }
        _ => Quadrant::All,
    };
    Ok(WrapObject {
        name: xml::name(node).to_string(),
        body,
        active: xml::child_bool_or(node, "active", true)?,
        transform: Transform::from_translation_xyz(
            xml::child_vec3_or(node, "translation", Vector3::zeros())?,
            xml::child_vec3_or(node, "xyz_body_rotation", Vector3::zeros())?,
        ),
        quadrant,
        shape,
    })
}

/// One PathWrap of a GeometryPath: wrap over `object` between path points `range` (OpenSim's
/// 1-based `range`, where a value below 1 means the first / last point).
#[derive(Debug, Clone, PartialEq)]
pub struct PathWrap {
    pub name: String,
    /// Index into `Model::wrap_objects`.
    pub object: usize,
    pub method: WrapMethod,
    pub range: [i32; 2],
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(xml: &str) -> Result<WrapObject, ModelError> {
        let doc = roxmltree::Document::parse(xml).unwrap();
        wrap_object_from_xml(doc.root_element(), 3)
    }

    #[test]
    fn defaults_are_opensims() {
        let c = parse(r#"<WrapCylinder name="c"/>"#).unwrap();
        assert_eq!(c.name, "c");
        assert_eq!(c.body, 3);
        assert!(c.active);
        assert_eq!(c.quadrant, Quadrant::All);
        assert_eq!(c.transform, Transform::identity());
        assert_eq!(
            c.shape,
            WrapShape::Cylinder {
                radius: 1.0,
                length: 1.0
            }
        );
        let t =
            parse(r#"<WrapTorus name="t"><quadrant>Unassigned</quadrant></WrapTorus>"#).unwrap();
        assert_eq!(
            t.shape,
            WrapShape::Torus {
                inner_radius: 0.01,
                outer_radius: 0.05
            }
        );
        let e = parse(r#"<WrapEllipsoid name="e"/>"#).unwrap();
        assert_eq!(
            e.shape,
            WrapShape::Ellipsoid {
                dimensions: Vector3::repeat(0.05)
            }
        );
        assert_eq!(
            parse(r#"<WrapSphere name="s"/>"#).unwrap().shape,
            WrapShape::Sphere { radius: 0.05 }
        );
    }

    #[test]
    fn properties_are_read() {
        let s = parse(
            r#"<WrapSphere name="s">
                <active>false</active>
                <xyz_body_rotation>0.1 0.2 0.3</xyz_body_rotation>
                <translation>1 2 3</translation>
                <quadrant>-y</quadrant>
                <radius>0.07</radius>
            </WrapSphere>"#,
        )
        .unwrap();
        assert!(!s.active);
        assert_eq!(
            s.quadrant,
            Quadrant::Half {
                axis: 1,
                positive: false
            }
        );
        assert_eq!(s.shape, WrapShape::Sphere { radius: 0.07 });
        let expected = Transform::from_translation_xyz(
            Vector3::new(1.0, 2.0, 3.0),
            Vector3::new(0.1, 0.2, 0.3),
        );
        assert_eq!(s.transform, expected);
    }

    #[test]
    fn bad_values_are_refused() {
        assert!(parse(r#"<WrapCylinder name="c"><radius>-1</radius></WrapCylinder>"#).is_err());
        assert!(parse(r#"<WrapCylinder name="c"><radius>0</radius></WrapCylinder>"#).is_ok());
        assert!(
            parse(r#"<WrapEllipsoid name="e"><dimensions>1 0 1</dimensions></WrapEllipsoid>"#)
                .is_err()
        );
        let t = r#"<WrapTorus name="t"><inner_radius>0.05</inner_radius><outer_radius>0.05</outer_radius></WrapTorus>"#;
        assert!(parse(t).is_err());
        let q = parse(r#"<WrapSphere name="s"><quadrant>up</quadrant></WrapSphere>"#).unwrap_err();
        assert_eq!(q.kind, ModelErrorKind::Invalid);
        assert_eq!(q.element.as_deref(), Some("quadrant"));
        assert_eq!(
            parse(r#"<WrapCone name="k"/>"#).unwrap_err().kind,
            ModelErrorKind::Unsupported
        );
        assert_eq!(WrapMethod::parse("MIDPOINT"), Ok(WrapMethod::Midpoint));
        assert!(WrapMethod::parse("fast").is_err());
    }
}
