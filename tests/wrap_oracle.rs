//! `geometry::wrap::wrap_segment` against OpenSim 4.6 itself: tests/data/wrap_oracle.json is
//! written by tools/oracle/wraps.py (see its header to regenerate) from the single-actuator
//! models of tests/data/wrap_models/, evaluated by OpenSim at configurations that cross wrap
//! on/off, quadrant sides, the cylinder's ends and points inside the objects.
//!
//! For every configuration and PathWrap the test wraps each segment of the PathWrap's range
//! (end points as OpenSim computed them in the wrap object's frame), picks the segment as
//! OpenSim does (`best_segment`), and compares with what OpenSim put in its path: whether and
//! where it wrapped, the tangent points (PathWrapPoint locations in the wrap frame), the arc
//! (PathWrapPoint::getWrapLength), the number of surface points, and the path's total length
//! rebuilt as the sum of straight segments with the wrapped ones replaced by
//! |p1 − r1| + arc + |r2 − p2|, against GeometryPath::getLength. The wrap objects are read from
//! the models' .osim text by `model::wrap::wrap_object_from_xml`.
//!
//! `cargo test --test wrap_oracle -- --nocapture` prints the worst deviations per shape.

use std::collections::BTreeMap;

use gaitdecomp::geometry::wrap::{best_segment, wrap_segment_with, SegmentWrap};
use gaitdecomp::model::wrap::{wrap_object_from_xml, WrapMethod, WrapObject};
use nalgebra::Vector3;
use serde_json::Value;

/// Tangent points (m).
const POINT_TOL: f64 = 1e-9;
/// Arc and total length (m).
const LENGTH_TOL: f64 = 1e-9;

/// A number; null is OpenSim's NaN (JSON has none).
fn f(v: &Value) -> f64 {
    if v.is_null() {
        f64::NAN
    } else {
        v.as_f64().expect("number")
    }
}

fn v3(v: &Value) -> Vector3<f64> {
    let a = v.as_array().expect("3-vector");
    Vector3::new(f(&a[0]), f(&a[1]), f(&a[2]))
}

/// |a − b|, 0 when both are NaN (OpenSim's NaN reproduced), NaN when only one is.
fn dev(a: f64, b: f64) -> f64 {
    if a.is_nan() && b.is_nan() {
        0.0
    } else {
        (a - b).abs()
    }
}

fn dev3(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let d = [dev(a.x, b.x), dev(a.y, b.y), dev(a.z, b.z)];
    if d.iter().any(|x| x.is_nan()) {
        f64::NAN
    } else {
        (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
    }
}

/// `x <= tol`, false for NaN.
fn within(x: f64, tol: f64) -> bool {
    x <= tol
}

/// The wrap objects of a model's .osim, by name.
fn wrap_objects(osim: &str) -> BTreeMap<String, WrapObject> {
    let doc = roxmltree::Document::parse(osim).expect("parse .osim");
    let mut out = BTreeMap::new();
    for set in doc
        .descendants()
        .filter(|n| n.has_tag_name("WrapObjectSet"))
    {
        let objects = set
            .children()
            .find(|n| n.has_tag_name("objects"))
            .expect("<objects>");
        for w in objects.children().filter(|n| n.is_element()) {
            let o = wrap_object_from_xml(w, 0).expect("wrap object");
            out.insert(o.name.clone(), o);
        }
    }
    out
}

#[derive(Default)]
struct Stats {
    configurations: usize,
    wraps: usize,
    point: f64,
    arc: f64,
    length: f64,
    length_no_wrap: f64,
    /// Wraps on paths with several PathWraps whose result differs (> 1e-9 m) from the
    /// single-PathWrap computation (OpenSim's tangent-point adjustment at work).
    adjusted: usize,
    /// Our actions over every segment wrapped: NoWrap, InsideRadius, Wrapped, MandatoryWrap.
    actions: [usize; 4],
    /// Wraps with a negative arc (OpenSim's far-side sphere wraps).
    negative_arcs: usize,
    /// Wraps whose arc is NaN in OpenSim and here.
    nan_wraps: usize,
}

#[test]
fn wraps_agree_with_opensim() {
    let root = env!("CARGO_MANIFEST_DIR");
    let text = std::fs::read_to_string(format!("{root}/tests/data/wrap_oracle.json"))
        .expect("read wrap_oracle.json");
    let doc: Value = serde_json::from_str(&text).expect("parse wrap_oracle.json");
    let models = doc["models"].as_array().expect("models");
    assert!(models.len() >= 20, "too few models: {}", models.len());

    let mut stats: BTreeMap<String, Stats> = BTreeMap::new();
    let mut failures: Vec<String> = Vec::new();
    let mut fail = |msg: String| {
        if failures.len() < 60 {
            failures.push(msg);
        }
    };
    for model in models {
        let name = model["name"].as_str().unwrap();
        let shape = model["shape"].as_str().unwrap().to_string();
        let osim = std::fs::read_to_string(format!("{root}/{}", model["file"].as_str().unwrap()))
            .expect("read model");
        let objects = wrap_objects(&osim);
        let path_wraps = model["path_wraps"].as_array().unwrap();
        let single_wrap = path_wraps.len() == 1;
        let st = stats.entry(shape.clone()).or_default();

        for (ci, config) in model["configurations"]
            .as_array()
            .unwrap()
            .iter()
            .enumerate()
        {
            st.configurations += 1;
            let ground: Vec<Vector3<f64>> = config["points_ground"]
                .as_array()
                .unwrap()
                .iter()
                .map(v3)
                .collect();
            // Straight length of each segment; replaced below for the wrapped ones.
            let mut segment_lengths: Vec<f64> =
                ground.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
            let mut any_wrap = false;
            for (k, (pw, w)) in path_wraps
                .iter()
                .zip(config["wraps"].as_array().unwrap())
                .enumerate()
            {
                let at = format!("{name} configuration {ci} PathWrap {k}");
                let object = &objects[pw["object"].as_str().unwrap()];
                assert_eq!(object.active, pw["active"].as_bool().unwrap(), "{at}");
                let method = WrapMethod::parse(pw["method"].as_str().unwrap()).unwrap();
                let segments: Vec<(Vector3<f64>, Vector3<f64>)> = w["segments"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|s| {
                        let s: Vec<f64> = s.as_array().unwrap().iter().map(f).collect();
                        (
                            Vector3::new(s[0], s[1], s[2]),
                            Vector3::new(s[3], s[4], s[5]),
                        )
                    })
                    .collect();
                let ours: Vec<SegmentWrap> = segments
                    .iter()
                    .map(|(p1, p2)| wrap_segment_with(object, method, p1, p2, single_wrap))
                    .collect();
                for w in &ours {
                    st.actions[w.action as usize] += 1;
                }
                let chosen = best_segment(ours.iter().zip(&segments).map(|(w, s)| (w, s.0, s.1)));
                let expected = w["chosen"].as_u64().map(|c| c as usize);
                if chosen != expected {
                    let actions: Vec<_> = ours.iter().map(|w| w.action).collect();
                    fail(format!(
                        "{at}: OpenSim wrapped segment {expected:?}, we chose {chosen:?} ({actions:?})"
                    ));
                    continue;
                }
                let Some(c) = chosen else { continue };
                any_wrap = true;
                st.wraps += 1;
                let ours = &ours[c];
                let (p1, p2) = segments[c];
                let dr = dev3(&ours.r1, &v3(&w["r1"])).max(dev3(&ours.r2, &v3(&w["r2"])));
                let dr = if dev3(&ours.r1, &v3(&w["r1"])).is_nan()
                    || dev3(&ours.r2, &v3(&w["r2"])).is_nan()
                {
                    f64::NAN
                } else {
                    dr
                };
                let darc = dev(ours.wrap_path_length, f(&w["arc"]));
                if darc == 0.0 && ours.wrap_path_length.is_nan() {
                    st.nan_wraps += 1;
                }
                st.point = st.point.max(dr);
                st.arc = st.arc.max(darc);
                if !within(dr, POINT_TOL) {
                    fail(format!(
                        "{at}: tangent points off by {dr:.3e}: ours {:?} {:?}, OpenSim {} {}",
                        ours.r1, ours.r2, w["r1"], w["r2"]
                    ));
                }
                if !within(darc, LENGTH_TOL) {
                    fail(format!(
                        "{at}: arc {} vs OpenSim {} ({darc:.3e})",
                        ours.wrap_path_length, w["arc"]
                    ));
                }
                if !single_wrap {
                    let alone = wrap_segment_with(object, method, &p1, &p2, true);
                    if (alone.wrap_path_length - ours.wrap_path_length).abs() > 1e-9 {
                        st.adjusted += 1;
                    }
                }
                if ours.wrap_path_length < 0.0 {
                    st.negative_arcs += 1;
                }
                let n_surface = w["n_surface"].as_u64().unwrap() as usize;
                if ours.surface_points.len() != n_surface {
                    fail(format!(
                        "{at}: {} surface points, OpenSim {n_surface}",
                        ours.surface_points.len()
                    ));
                }
                // The range's first point: OpenSim's 1-based range, < 1 = the first point.
                let r0 = pw["range"][0].as_i64().unwrap();
                let first = if r0 < 1 { 0 } else { (r0 - 1) as usize };
                segment_lengths[first + c] = ours.wrapped_length(&p1, &p2);
            }
            let total: f64 = segment_lengths.iter().sum();
            let dl = dev(total, f(&config["length"]));
            if any_wrap {
                st.length = st.length.max(dl);
            } else {
                st.length_no_wrap = st.length_no_wrap.max(dl);
            }
            if !within(dl, LENGTH_TOL) {
                fail(format!(
                    "{name} configuration {ci}: length {total} vs OpenSim {} ({dl:.3e})",
                    config["length"]
                ));
            }
        }
    }

    println!(
        "worst deviations from OpenSim 4.6 (m); adjusted: wraps of multi-PathWrap paths that \
         differ from the single-PathWrap computation"
    );
    println!(
        "{:10} {:>7} {:>6} {:>9} {:>11} {:>11} {:>11} {:>15}",
        "shape",
        "configs",
        "wraps",
        "adjusted",
        "|Δr1,r2|",
        "|Δarc|",
        "|Δlength|",
        "|Δlength| nowrap"
    );
    for (shape, s) in &stats {
        println!(
            "{shape:10} {:>7} {:>6} {:>9} {:>11.3e} {:>11.3e} {:>11.3e} {:>15.3e}",
            s.configurations, s.wraps, s.adjusted, s.point, s.arc, s.length, s.length_no_wrap
        );
    }
    println!("segments wrapped, by action (NoWrap, InsideRadius, Wrapped, MandatoryWrap):");
    for (shape, s) in &stats {
        println!(
            "{shape:10} {:?}, {} wraps with a negative arc, {} with a NaN arc (as OpenSim)",
            s.actions, s.negative_arcs, s.nan_wraps
        );
    }
    for shape in ["cylinder", "sphere", "ellipsoid", "torus"] {
        let s = stats
            .get(shape)
            .unwrap_or_else(|| panic!("no {shape} cases"));
        assert!(s.wraps >= 20, "{shape}: only {} wraps", s.wraps);
    }
    assert!(
        failures.is_empty(),
        "{} disagreement(s) with OpenSim:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// End to end: each oracle model loaded by the model reader, its path computed by
/// `geometry::path_geometry` (PathWraps, the choice of segment, the passes over several wraps),
/// against OpenSim 4.6's `getLength` and `computeMomentArm` at every configuration. On a path
/// with two or more PathWraps OpenSim's length sums stale tangent positions (see
/// `geometry::muscle_path::apply_wraps`): there the reported `opensim_length` is compared with
/// OpenSim's, and its moment arms (from the same stale positions) are not.
#[test]
fn paths_agree_with_opensim_end_to_end() {
    use gaitdecomp::dynamics::{update_positions, Data};
    use gaitdecomp::geometry::{path_geometry, PathScratch};
    use gaitdecomp::model::Model;
    let oracle: Value = serde_json::from_str(
        &std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/data/wrap_oracle.json"
        ))
        .unwrap(),
    )
    .unwrap();
    let (mut worst_len, mut worst_ma, mut n_cfg, mut n_nan) = (0.0f64, 0.0f64, 0usize, 0usize);
    for m in oracle["models"].as_array().unwrap() {
        let file =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(m["file"].as_str().unwrap());
        let model = Model::from_osim_file(&file).unwrap();
        let (_, _, path) = model.paths().next().expect("one path");
        let several = path.wraps.len() > 1;
        let names: Vec<&str> = m["coordinates"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c.as_str().unwrap())
            .collect();
        let mut data = Data::new(&model);
        let mut scratch = PathScratch::new();
        let mut g = vec![0.0; model.n_coordinates()];
        for cfg in m["configurations"].as_array().unwrap() {
            let mut q = vec![0.0; model.n_coordinates()];
            for (name, v) in names.iter().zip(cfg["q"].as_array().unwrap()) {
                q[model.coordinate_index(name).unwrap()] = f(v);
            }
            update_positions(&model, &mut data, &q);
            let geo = path_geometry(&model, &data, path, &q, None, &mut scratch, Some(&mut g));
            let label = format!("{} at q = {:?}", m["name"], cfg["q"]);
            if cfg["length"].is_null() {
                // OpenSim's own NaN (far-side ellipsoid wraps): ours is NaN too.
                assert!(
                    geo.opensim_length.is_nan(),
                    "{label}: {}",
                    geo.opensim_length
                );
                n_nan += 1;
                continue;
            }
            let d = (geo.opensim_length - f(&cfg["length"])).abs();
            assert!(
                d <= 1e-9,
                "{label}: length {} vs {}",
                geo.opensim_length,
                cfg["length"]
            );
            worst_len = worst_len.max(d);
            let active = scratch.wraps().iter().filter(|w| w.active).count();
            if !(several && active > 1) {
                for (name, r) in names.iter().zip(cfg["moment_arms"].as_array().unwrap()) {
                    let k = model.coordinate_index(name).unwrap();
                    let d = (g[k] - f(r)).abs();
                    assert!(
                        d <= 1e-8,
                        "{label}: moment arm about {name} {} vs {r}",
                        g[k]
                    );
                    worst_ma = worst_ma.max(d);
                }
            }
            n_cfg += 1;
        }
    }
    println!(
        "end to end, {n_cfg} configurations (+{n_nan} NaN in both): worst length {worst_len:.1e} m, moment arm {worst_ma:.1e} m"
    );
}
