//! Paths: a GeometryPath's points (fixed, conditional, moving) and PathWraps, or a
//! FunctionBasedPath's functions of the coordinates.

use nalgebra::Vector3;
use roxmltree::Node;

use super::{set_objects, Loader};
use crate::model::error::ModelError;
use crate::model::function::Function;
use crate::model::multivariate::PathFunction;
use crate::model::path::{FunctionBasedPath, GeometryPath, PathPoint, PathPointKind};
use crate::model::wrap::{PathWrap, WrapMethod};
use crate::model::xml;

use crate::model::error::ModelErrorKind::{Invalid, MissingReference, Unsupported};

impl Loader {
    pub(super) fn geometry_path(&self, f: Node, owner: &str) -> Result<GeometryPath, ModelError> {
        const NO_PATH: &str =
            "no <GeometryPath> or <FunctionBasedPath> (other path types are not supported)";
        const TWO_PATHS: &str =
            "the force has both a <GeometryPath> and a <FunctionBasedPath> (one path only)";
        let gp = match (
            xml::child(f, "GeometryPath"),
            xml::child(f, "FunctionBasedPath"),
        ) {
            (Some(gp), None) => gp,
            (None, Some(fbp)) => {
                return Ok(GeometryPath {
                    points: Vec::new(),
                    wraps: Vec::new(),
                    function_based: Some(self.function_based_path(fbp)?),
                })
            }
            (Some(_), Some(fbp)) => {
                return Err(ModelError::at(Invalid, fbp, TWO_PATHS));
            }
            (None, None) => {
                let other = xml::elements(f).find(|c| {
                    let t = c.tag_name().name();
                    t.ends_with("Path") && t.starts_with(|ch: char| ch.is_ascii_uppercase())
                });
                return Err(match other {
                    Some(o) => ModelError::at(
                        Unsupported,
                        o,
                        format!("path type <{}> is not supported", o.tag_name().name()),
                    )
                    .with_hint("supported: GeometryPath, FunctionBasedPath"),
                    None => ModelError::at(Unsupported, f, NO_PATH),
                });
            }
        };
        let mut wraps = Vec::new();
        if let Some(set) = xml::child(gp, "PathWrapSet") {
            for w in set_objects(set) {
                wraps.push(self.path_wrap(w)?);
            }
        }
        let pps = xml::require_child(gp, "PathPointSet")?;
        let objects = xml::child(pps, "objects")
            .map(|o| xml::elements(o).collect::<Vec<_>>())
            .unwrap_or_default();
        let gp_owner = format!("{owner}/{}", xml::name(gp));
        let mut points = Vec::new();
        for p in objects {
            let tag = p.tag_name().name();
            let frame = self.frame_from_socket(
                p,
                "socket_parent_frame",
                &format!("{gp_owner}/{}", xml::name(p)),
            )?;
            let kind = match tag {
                "PathPoint" => PathPointKind::Fixed,
                "ConditionalPathPoint" => {
                    let c = xml::require_child(p, "socket_coordinate")?;
                    let coordinate = self.coordinate_by_path(c, xml::text(c))?;
                    let r = xml::f64_array(xml::require_child(p, "range")?, 2)?;
                    PathPointKind::Conditional {
                        coordinate,
                        range: [r[0], r[1]],
                    }
                }
                "MovingPathPoint" => {
                    let mut coordinates = [None; 3];
                    let mut functions = Vec::new();
                    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
                        if let Some(c) = xml::child(p, &format!("socket_{axis}_coordinate")) {
                            if !xml::text(c).is_empty() {
                                coordinates[k] = Some(self.coordinate_by_path(c, xml::text(c))?);
                            }
                        }
                        let holder = xml::require_child(p, &format!("{axis}_location"))?;
                        let func = Function::from_parent_xml(holder)?.ok_or_else(|| {
                            ModelError::at(
                                Invalid,
                                holder,
                                "no function given for the location component",
                            )
                        })?;
                        if coordinates[k].is_none() && !func.is_constant() {
                            return Err(ModelError::at(
                                Invalid,
                                holder,
                                "location function needs a coordinate (socket_*_coordinate)",
                            ));
                        }
                        functions.push(func);
                    }
                    let set: Vec<usize> = coordinates.iter().flatten().copied().collect();
                    if set.windows(2).any(|w| w[0] != w[1]) {
                        return Err(ModelError::at(Unsupported, p, "MovingPathPoint components depend on different coordinates (OpenSim requires one)"));
                    }
                    let [fx, fy, fz]: [Function; 3] =
                        functions.try_into().expect("three components");
                    PathPointKind::Moving {
                        coordinates,
                        functions: Box::new([fx, fy, fz]),
                    }
                }
                other => {
                    return Err(ModelError::at(
                        Unsupported,
                        p,
                        format!("path point type {other} is not supported"),
                    ))
                }
            };
            let local = match kind {
                PathPointKind::Moving { .. } => Vector3::zeros(),
                _ => xml::child_vec3_or(p, "location", Vector3::zeros())?,
            };
            points.push(PathPoint {
                name: xml::name(p).to_string(),
                body: frame.body,
                location: frame.in_body.apply(&local),
                frame_rotation: frame.in_body.rotation,
                kind,
            });
        }
        if points.len() < 2 {
            return Err(ModelError::at(
                Invalid,
                gp,
                format!("a path needs at least 2 points, found {}", points.len()),
            ));
        }
        for (w, node) in wraps.iter().zip(
            xml::child(gp, "PathWrapSet")
                .map(set_objects)
                .unwrap_or_default(),
        ) {
            for r in w.range {
                if r > points.len() as i32 {
                    return Err(ModelError::at(
                        Invalid,
                        node,
                        format!(
                            "range {} {} names a path point past the last of {}",
                            w.range[0],
                            w.range[1],
                            points.len()
                        ),
                    )
                    .with_hint("range is 1-based; -1 -1 wraps over the whole path"));
                }
            }
        }
        Ok(GeometryPath {
            points,
            wraps,
            function_based: None,
        })
    }

    /// A `<FunctionBasedPath>` (OpenSim ≥ 4.5), with OpenSim's checks
    /// (`FunctionBasedPath::extendFinalizeFromProperties` / `extendConnectToModel`).
    fn function_based_path(&self, p: Node) -> Result<FunctionBasedPath, ModelError> {
        let cp = xml::child(p, "coordinate_paths");
        let paths: Vec<&str> = cp
            .map(|c| xml::text(c).split_whitespace().collect())
            .unwrap_or_default();
        let Some(cp) = cp.filter(|_| !paths.is_empty()) else {
            return Err(ModelError::at(
                Invalid,
                p,
                "no <coordinate_paths>: the path must depend on at least one coordinate",
            ));
        };
        let mut coordinates = Vec::with_capacity(paths.len());
        for (i, path) in paths.iter().enumerate() {
            let k = self.coordinate_by_path(cp, path)?;
            if let Some(j) = coordinates.iter().position(|&c| c == k) {
                return Err(ModelError::at(
                    Invalid,
                    cp,
                    format!("coordinate '{path}' is listed more than once (entries {j} and {i})"),
                ));
            }
            coordinates.push(k);
        }
        let n = coordinates.len();
        if let Some(c) = xml::child(p, "components") {
            if let Some(first) = xml::elements(c).next() {
                return Err(ModelError::at(
                    Unsupported,
                    first,
                    "components inside a FunctionBasedPath are not supported",
                ));
            }
        }
        let length = match xml::child(p, "length_function") {
            Some(h) => path_function_in(h, n, "coordinates")?,
            None => None,
        }
        .ok_or_else(|| {
            ModelError::at(
                Invalid,
                p,
                "no <length_function> (a FunctionBasedPath requires one)",
            )
        })?;
        let moment_arms = match xml::child(p, "moment_arm_functions") {
            Some(h) if xml::elements(h).next().is_some() => {
                let count = xml::elements(h).count();
                if count != n {
                    return Err(ModelError::at(
                        Invalid,
                        h,
                        format!(
                            "{count} moment arm functions for {n} coordinates (one per \
                             coordinate_paths entry, in that order)"
                        ),
                    ));
                }
                let mut functions = Vec::with_capacity(n);
                for e in xml::elements(h) {
                    functions.push(path_function(e, n, "coordinates")?);
                }
                Some(functions)
            }
            _ => None,
        };
        let lengthening_speed = match xml::child(p, "lengthening_speed_function") {
            Some(h) => path_function_in(h, 2 * n, "coordinate values and speeds")?,
            None => None,
        };
        Ok(FunctionBasedPath {
            coordinates,
            length,
            moment_arms,
            lengthening_speed,
        })
    }

    /// A `<PathWrap>`: its wrap object (by name, on any body), method and point range.
    fn path_wrap(&self, w: Node) -> Result<PathWrap, ModelError> {
        if w.tag_name().name() != "PathWrap" {
            return Err(ModelError::at(
                Unsupported,
                w,
                format!(
                    "<{}> in a PathWrapSet is not supported",
                    w.tag_name().name()
                ),
            ));
        }
        let name = xml::child_text(w, "wrap_object").unwrap_or("").trim();
        let object = self
            .wrap_objects
            .iter()
            .position(|o| o.name == name)
            .ok_or_else(|| {
                ModelError::at(
                    MissingReference,
                    w,
                    format!("wrap object '{name}' is not on any body of the model"),
                )
            })?;
        let method = match xml::child(w, "method") {
            Some(n) if !xml::text(n).is_empty() => {
                WrapMethod::parse(xml::text(n)).map_err(|e| ModelError::at(Invalid, n, e))?
            }
            _ => WrapMethod::Hybrid,
        };
        let range = match xml::child(w, "range") {
            Some(r) => {
                let v = xml::f64_array(r, 2)?;
                if v.iter().any(|x| x.fract() != 0.0) {
                    return Err(ModelError::at(Invalid, r, "range must be two integers"));
                }
                [v[0] as i32, v[1] as i32]
            }
            None => [-1, -1],
        };
        Ok(PathWrap {
            name: xml::name(w).to_string(),
            object,
            method,
            range,
        })
    }
}

/// The one function inside a FunctionBasedPath property (`<length_function>`,
/// `<lengthening_speed_function>`): None when empty; it must take `arguments` arguments.
fn path_function_in(
    holder: Node,
    arguments: usize,
    what: &str,
) -> Result<Option<PathFunction>, ModelError> {
    let mut elements = xml::elements(holder);
    let Some(first) = elements.next() else {
        return Ok(None);
    };
    if let Some(second) = elements.next() {
        return Err(ModelError::at(
            Invalid,
            holder,
            format!(
                "expected one function, found <{}> and <{}>",
                first.tag_name().name(),
                second.tag_name().name()
            ),
        ));
    }
    path_function(first, arguments, what).map(Some)
}

/// A function element of a FunctionBasedPath that must take `arguments` arguments (`what`
/// they are, for the message).
fn path_function(e: Node, arguments: usize, what: &str) -> Result<PathFunction, ModelError> {
    let f = PathFunction::from_xml(e)?;
    let size = f.argument_size();
    if size != arguments {
        let mut err = ModelError::at(
            Invalid,
            e,
            format!(
                "{} takes {size} arguments, expected {arguments} (the path's {what})",
                f.type_name()
            ),
        );
        if size == 0 {
            err = err.with_hint(
                "OpenSim's Constant takes no arguments; a constant of the coordinates is a \
                 MultivariatePolynomialFunction of order 0",
            );
        } else {
            err = err.with_hint("arguments follow the order of <coordinate_paths>");
        }
        return Err(err);
    }
    Ok(f)
}
