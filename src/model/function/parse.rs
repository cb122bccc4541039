//! Reading OpenSim's Function elements from an `.osim` (the supported tags, their properties,
//! the checks OpenSim makes and a few it does not), into [`Function`].

use roxmltree::Node;

use super::*;
use crate::model::error::{ModelError, ModelErrorKind};
use crate::model::xml;

/// Reads a list-of-numbers property (absent or empty: no numbers), rejecting non-finite values.
fn finite_list(node: Node, tag: &str, type_name: &str) -> Result<Vec<f64>, ModelError> {
    let Some(c) = xml::child(node, tag) else {
        return Ok(Vec::new());
    };
    let v = xml::f64s(c)?;
    if let Some(i) = v.iter().position(|t| !t.is_finite()) {
        return Err(ModelError::at(
            ModelErrorKind::Invalid,
            c,
            format!("{type_name}: {tag}[{i}] = {} is not finite", v[i]),
        ));
    }
    Ok(v)
}

fn xy(node: Node, type_name: &str) -> Result<(Vec<f64>, Vec<f64>), ModelError> {
    Ok((
        finite_list(node, "x", type_name)?,
        finite_list(node, "y", type_name)?,
    ))
}

/// A tag that names an object (OpenSim objects are CamelCase, properties snake_case).
fn looks_like_object(tag: &str) -> bool {
    tag.chars().next().is_some_and(|c| c.is_ascii_uppercase())
        || SUPPORTED_TAGS.contains(&tag)
        || KNOWN_UNSUPPORTED_TAGS.contains(&tag)
}

impl Function {
    /// Parses the function element itself, e.g. `<SimmSpline name="function">…</SimmSpline>` or
    /// `<MultiplierFunction><function><SimmSpline>…</SimmSpline></function><scale>1.14</scale></MultiplierFunction>`.
    pub fn from_xml(node: Node) -> Result<Function, ModelError> {
        let tag = node.tag_name().name();
        let f = match tag {
            "Constant" => Function::Constant(xml::child_f64_or(node, "value", 0.0)?),
            "LinearFunction" => {
                let c = match xml::child(node, "coefficients") {
                    Some(c) if !xml::text(c).is_empty() => xml::f64s(c)?,
                    _ => vec![1.0, 0.0],
                };
                if c.len() != 2 {
                    return Err(ModelError::at(
                        ModelErrorKind::Invalid,
                        node,
                        format!(
                            "LinearFunction needs 2 coefficients (slope, intercept), found {}",
                            c.len()
                        ),
                    ));
                }
                if c.iter().any(|v| !v.is_finite()) {
                    return Err(ModelError::at(
                        ModelErrorKind::Invalid,
                        node,
                        "LinearFunction coefficients must be finite",
                    ));
                }
                Function::Linear {
                    slope: c[0],
                    intercept: c[1],
                }
            }
            "PolynomialFunction" => {
                let c = match xml::child(node, "coefficients") {
                    Some(_) => finite_list(node, "coefficients", "PolynomialFunction")?,
                    None => vec![1.0],
                };
                if c.is_empty() {
                    return Err(ModelError::at(
                        ModelErrorKind::Invalid,
                        node,
                        "PolynomialFunction needs at least 1 coefficient, found 0",
                    )
                    .with_hint(
                        "coefficients run from the highest order down to the constant term",
                    ));
                }
                Function::Polynomial(c)
            }
            "SimmSpline" | "NaturalCubicSpline" | "natCubicSpline" => {
                let (x, y) = xy(node, "SimmSpline")?;
                Function::SimmSpline(SimmSpline::new(x, y).map_err(|e| e.located(node))?)
            }
            "PiecewiseLinearFunction" => {
                let (x, y) = xy(node, tag)?;
                Function::PiecewiseLinear(PiecewiseLinear::new(x, y).map_err(|e| e.located(node))?)
            }
            "PiecewiseConstantFunction" => {
                let (x, y) = xy(node, tag)?;
                Function::PiecewiseConstant(
                    PiecewiseConstant::new(x, y).map_err(|e| e.located(node))?,
                )
            }
            "GCVSpline" => {
                let half_order = match xml::child(node, "half_order") {
                    Some(c) if !xml::text(c).is_empty() => {
                        let t = xml::text(c);
                        t.parse::<i64>().map_err(|_| {
                            ModelError::at(
                                ModelErrorKind::Invalid,
                                c,
                                format!("half_order '{t}' is not an integer"),
                            )
                        })?
                    }
                    _ => 0,
                };
                if half_order < 1 {
                    return Err(ModelError::at(
                        ModelErrorKind::Invalid,
                        node,
                        format!("GCVSpline: half_order must be at least 1, found {half_order}"),
                    )
                    .with_hint("degree = 2*half_order - 1; half_order 2 is a cubic spline"));
                }
                let error_variance = xml::child_f64_or(node, "error_variance", 0.0)?;
                let (x, y) = xy(node, tag)?;
                // OpenSim reads <weights> (and <coefficients>) but SplineFitter uses unit weights
                // and recomputes the coefficients; only check they are numbers.
                if let Some(wn) = xml::child(node, "weights") {
                    xml::f64s(wn)?;
                }
                if let Some(cn) = xml::child(node, "coefficients") {
                    xml::f64s(cn)?;
                }
                let half_order = usize::try_from(half_order).unwrap_or(usize::MAX);
                Function::GcvSpline(
                    GcvSpline::new(half_order, error_variance, x, y)
                        .map_err(|e| e.located(node))?,
                )
            }
            "MultiplierFunction" => {
                let inner = match xml::child(node, "function") {
                    Some(wrapper) => Function::from_parent_xml(wrapper)?,
                    None => None,
                };
                let Some(inner) = inner else {
                    return Err(ModelError::at(
                        ModelErrorKind::Invalid,
                        node,
                        "MultiplierFunction has no inner function",
                    )
                    .with_hint("expected <function><SomeFunction>…</SomeFunction></function>"));
                };
                let scale = xml::child_f64_or(node, "scale", 1.0)?;
                Function::Multiplier {
                    inner: Box::new(inner),
                    scale,
                }
            }
            "Sine" => Function::Sine {
                amplitude: xml::child_f64_or(node, "amplitude", 1.0)?,
                omega: xml::child_f64_or(node, "omega", 1.0)?,
                phase: xml::child_f64_or(node, "phase", 0.0)?,
                offset: xml::child_f64_or(node, "offset", 0.0)?,
            },
            "StepFunction" => Function::Step(
                Step::new(
                    xml::child_f64_or(node, "transition_start_time", 0.99)?,
                    xml::child_f64_or(node, "transition_end_time", 1.01)?,
                    xml::child_f64_or(node, "start_value", 0.0)?,
                    xml::child_f64_or(node, "end_value", 1.0)?,
                )
                .map_err(|e| e.located(node))?,
            ),
            other => {
                let what = if KNOWN_UNSUPPORTED_TAGS.contains(&other) {
                    format!("the OpenSim function type <{other}> is not supported")
                } else {
                    format!("<{other}> is not a supported function type")
                };
                return Err(ModelError::at(ModelErrorKind::Unsupported, node, what)
                    .with_hint(SUPPORTED_HINT));
            }
        };
        Ok(f)
    }

    /// Parses the single function element found among the element children of `node` (e.g. the
    /// `<TransformAxis>` or `<function>` wrapper, or a MovingPathPoint's `<x_location>`);
    /// Ok(None) if there is none. Children that are properties (lower-case tags such as
    /// `<coordinates>`, `<axis>`) are skipped; any object element (CamelCase tag) is taken
    /// as the function, so an unknown one is reported as unsupported rather than ignored.
    /// Without one, a `<function>` property child (OpenSim 3.x layout) is looked into.
    pub fn from_parent_xml(node: Node) -> Result<Option<Function>, ModelError> {
        let mut found: Option<Node> = None;
        for c in xml::elements(node) {
            if looks_like_object(c.tag_name().name()) {
                if let Some(first) = found {
                    return Err(ModelError::at(
                        ModelErrorKind::Invalid,
                        node,
                        format!(
                            "expected one function, found <{}> and <{}>",
                            first.tag_name().name(),
                            c.tag_name().name()
                        ),
                    ));
                }
                found = Some(c);
            }
        }
        match found {
            Some(f) => Function::from_xml(f).map(Some),
            // OpenSim 3.x files wrap the function of e.g. a TransformAxis in a <function> property.
            None => match xml::child(node, "function") {
                Some(wrapper) => Function::from_parent_xml(wrapper),
                None => Ok(None),
            },
        }
    }

    /// `Constant(value)`.
    pub fn constant(value: f64) -> Function {
        Function::Constant(value)
    }

    /// `LinearFunction(slope, intercept)`.
    pub fn linear(slope: f64, intercept: f64) -> Function {
        Function::Linear { slope, intercept }
    }

    /// A `SimmSpline` through the points (no XML location on errors).
    pub fn simm_spline(x: Vec<f64>, y: Vec<f64>) -> Result<Function, ModelError> {
        SimmSpline::new(x, y).map(Function::SimmSpline)
    }

    /// A `GCVSpline` (degree `2*half_order - 1`) through the points.
    pub fn gcv_spline(
        half_order: usize,
        error_variance: f64,
        x: Vec<f64>,
        y: Vec<f64>,
    ) -> Result<Function, ModelError> {
        GcvSpline::new(half_order, error_variance, x, y).map(Function::GcvSpline)
    }

    /// A `PiecewiseLinearFunction` through the points.
    pub fn piecewise_linear(x: Vec<f64>, y: Vec<f64>) -> Result<Function, ModelError> {
        PiecewiseLinear::new(x, y).map(Function::PiecewiseLinear)
    }

    /// A `PiecewiseConstantFunction` with the points.
    pub fn piecewise_constant(x: Vec<f64>, y: Vec<f64>) -> Result<Function, ModelError> {
        PiecewiseConstant::new(x, y).map(Function::PiecewiseConstant)
    }
}
