//! Small helpers over `roxmltree` that read OpenSim's XML idioms (space-separated numbers,
//! `true`/`false`, one-element property lists) and report errors with the element's line.

use nalgebra::Vector3;
use roxmltree::Node;

use crate::model::error::{ModelError, ModelErrorKind};

/// 1-based line number of a node in its document.
pub fn line(node: Node) -> u32 {
    node.document().text_pos_at(node.range().start).row
}

/// Element children of a node.
pub fn elements<'a, 'i>(node: Node<'a, 'i>) -> impl Iterator<Item = Node<'a, 'i>> {
    node.children().filter(|n| n.is_element())
}

/// The first element child with this tag.
pub fn child<'a, 'i>(node: Node<'a, 'i>, tag: &str) -> Option<Node<'a, 'i>> {
    elements(node).find(|n| n.tag_name().name() == tag)
}

/// The first element child with this tag, or an error naming the missing property.
pub fn require_child<'a, 'i>(node: Node<'a, 'i>, tag: &str) -> Result<Node<'a, 'i>, ModelError> {
    child(node, tag).ok_or_else(|| {
        ModelError::at(
            ModelErrorKind::Invalid,
            node,
            format!("missing property <{tag}>"),
        )
    })
}

/// Trimmed text content of an element ("" when empty).
pub fn text<'a>(node: Node<'a, '_>) -> &'a str {
    node.text().map(str::trim).unwrap_or("")
}

/// Text of a child property, if present.
pub fn child_text<'a>(node: Node<'a, '_>, tag: &str) -> Option<&'a str> {
    child(node, tag).map(text)
}

fn parse_number(node: Node, token: &str) -> Result<f64, ModelError> {
    // OpenSim writes infinities as "inf"/"-inf" or "Inf"; accept the common spellings.
    let v = match token {
        "inf" | "Inf" | "INF" | "+inf" | "Infinity" | "infinity" | "+infinity" => f64::INFINITY,
        "-inf" | "-Inf" | "-INF" | "-Infinity" | "-infinity" => f64::NEG_INFINITY,
        t => t.parse::<f64>().map_err(|_| {
            ModelError::at(
                ModelErrorKind::Invalid,
                node,
                format!("'{t}' is not a number"),
            )
        })?,
    };
    if v.is_nan() {
        return Err(ModelError::at(
            ModelErrorKind::Invalid,
            node,
            "NaN is not a valid value",
        ));
    }
    Ok(v)
}

/// All numbers of an element's text (space/tab/newline separated).
pub fn f64s(node: Node) -> Result<Vec<f64>, ModelError> {
    text(node)
        .split_whitespace()
        .map(|t| parse_number(node, t))
        .collect()
}

/// Exactly one finite number.
pub fn f64_value(node: Node) -> Result<f64, ModelError> {
    let v = f64s(node)?;
    match v.as_slice() {
        [x] if x.is_finite() => Ok(*x),
        [_] => Err(ModelError::at(
            ModelErrorKind::Invalid,
            node,
            "value must be finite",
        )),
        _ => Err(ModelError::at(
            ModelErrorKind::Invalid,
            node,
            format!("expected one number, found {}", v.len()),
        )),
    }
}

/// Exactly one number, ±infinity allowed (bounds such as `min_control`; never NaN).
pub fn bound_value(node: Node) -> Result<f64, ModelError> {
    let v = f64s(node)?;
    match v.as_slice() {
        [x] => Ok(*x),
        _ => Err(ModelError::at(
            ModelErrorKind::Invalid,
            node,
            format!("expected one number, found {}", v.len()),
        )),
    }
}

/// Exactly `n` numbers.
pub fn f64_array(node: Node, n: usize) -> Result<Vec<f64>, ModelError> {
    let v = f64s(node)?;
    if v.len() != n {
        return Err(ModelError::at(
            ModelErrorKind::Invalid,
            node,
            format!("expected {n} numbers, found {}", v.len()),
        ));
    }
    Ok(v)
}

/// Three finite numbers.
pub fn vec3(node: Node) -> Result<Vector3<f64>, ModelError> {
    let v = f64_array(node, 3)?;
    if v.iter().any(|x| !x.is_finite()) {
        return Err(ModelError::at(
            ModelErrorKind::Invalid,
            node,
            "values must be finite",
        ));
    }
    Ok(Vector3::new(v[0], v[1], v[2]))
}

/// A child property holding one number, with a default when absent.
pub fn child_f64_or(node: Node, tag: &str, default: f64) -> Result<f64, ModelError> {
    match child(node, tag) {
        Some(c) if !text(c).is_empty() => f64_value(c),
        _ => Ok(default),
    }
}

/// A child property holding a Vec3, with a default when absent.
pub fn child_vec3_or(
    node: Node,
    tag: &str,
    default: Vector3<f64>,
) -> Result<Vector3<f64>, ModelError> {
    match child(node, tag) {
        Some(c) if !text(c).is_empty() => vec3(c),
        _ => Ok(default),
    }
}

/// `true` / `false` (OpenSim also accepts 1/0).
pub fn bool_value(node: Node) -> Result<bool, ModelError> {
    match text(node).to_ascii_lowercase().as_str() {
        "true" | "1" => Ok(true),
        "false" | "0" => Ok(false),
        other => Err(ModelError::at(
            ModelErrorKind::Invalid,
            node,
            format!("'{other}' is not a boolean (true/false)"),
        )),
    }
}

/// A child boolean property with a default when absent or empty.
pub fn child_bool_or(node: Node, tag: &str, default: bool) -> Result<bool, ModelError> {
    match child(node, tag) {
        Some(c) if !text(c).is_empty() => bool_value(c),
        _ => Ok(default),
    }
}

/// The `name` attribute ("" when absent, as OpenSim treats it).
pub fn name<'a>(node: Node<'a, '_>) -> &'a str {
    node.attribute("name").unwrap_or("")
}
