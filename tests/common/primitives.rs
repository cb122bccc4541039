//! Comparing documents in the layout of the references' `primitives.json` (what `evaluate`
//! writes): numeric differences, and the muscle-frames where OpenSim's own path is stale.

use serde_json::Value;

/// Every number of a value (a number or nested arrays), in order.
pub fn nums(v: &Value) -> Vec<f64> {
    match v {
        Value::Number(n) => vec![n.as_f64().unwrap()],
        Value::Array(a) => a.iter().flat_map(nums).collect(),
        _ => panic!("not numeric: {v}"),
    }
}

/// Max |a − b| over two equally shaped numeric values (a missing side fails).
pub fn max_abs_diff(a: &Value, b: &Value) -> f64 {
    let (x, y) = (nums(a), nums(b));
    assert_eq!(x.len(), y.len(), "shapes differ: {a} vs {b}");
    x.iter()
        .zip(&y)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max)
}

/// Max |a − b| over dicts keyed by name; a key missing on one side counts as 0 (moment arms and
/// generalized forces per unit tension are listed only above 1e-9 m on both sides).
pub fn dict_diff(a: &Value, b: &Value) -> f64 {
    let (a, b) = (a.as_object().unwrap(), b.as_object().unwrap());
    a.keys()
        .chain(b.keys())
        .map(|k| {
            let x = a.get(k).and_then(Value::as_f64).unwrap_or(0.0);
            let y = b.get(k).and_then(Value::as_f64).unwrap_or(0.0);
            (x - y).abs()
        })
        .fold(0.0, f64::max)
}

/// Muscles whose path has two or more active wraps at a reference frame: there OpenSim's own
/// length and moment arms are not self-consistent (../shared/reference/README.md, "Path
/// wrapping"), so they are checked apart (tangent points here, consistency in
/// `rajagopal2016_two_wrap_paths`).
pub fn multi_wrap_muscles(frame: &Value) -> Vec<String> {
    let Some(wraps) = frame["wraps"].as_object() else {
        return Vec::new();
    };
    wraps
        .iter()
        .filter(|(_, w)| {
            w["path_wraps"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|p| p["active"].as_bool().unwrap())
                .count()
                > 1
        })
        .map(|(m, _)| m.clone())
        .collect()
}
