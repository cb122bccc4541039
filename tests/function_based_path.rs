//! FunctionBasedPath and MultivariatePolynomialFunction against OpenSim 4.6
//! (tests/data/function_based_path/oracle.json, made by tools/oracle/function_based_path.py):
//! polynomial values, gradients and generated functions; path lengths, lengthening speeds,
//! moment arms and generalized forces of a unit tension on the oracle's models, loaded from
//! the .osim files OpenSim wrote; the Rajagopal model with the FunctionBasedPaths of OpenSim's
//! example3DWalking (a PolynomialPathFitter result) against OpenSim, and through `iaa`; and the
//! loader's refusals.
//!
//! `cargo test --test function_based_path -- --nocapture` prints the worst deviations.

mod common;

use std::path::{Path, PathBuf};

use gaitdecomp::dynamics::{update_positions, update_velocities, Data};
use gaitdecomp::geometry::{path_geometry, CouplingVectors, PathScratch};
use gaitdecomp::model::multivariate::MultivariatePolynomial;
use gaitdecomp::model::{parse_osim, Model, ModelErrorKind};
use gaitdecomp::pipeline::IaaOptions;
use serde_json::Value;

const TOLERANCE: f64 = 1e-12;

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/function_based_path")
}

fn oracle() -> Value {
    serde_json::from_str(&std::fs::read_to_string(data_dir().join("oracle.json")).unwrap()).unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(f).collect()
}

#[derive(Default)]
struct Worst {
    value: f64,
    label: String,
}

impl Worst {
    fn update(&mut self, d: f64, label: impl FnOnce() -> String) {
        if d > self.value || (d.is_nan() && !self.value.is_nan()) {
            self.value = d;
            self.label = label();
        }
    }
}

impl std::fmt::Display for Worst {
    fn fmt(&self, fm: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.label.is_empty() {
            write!(fm, "{:.1e}", self.value)
        } else {
            write!(fm, "{:.1e} ({})", self.value, self.label)
        }
    }
}

#[test]
fn polynomials_agree_with_opensim() {
    let o = oracle();
    let (mut worst_value, mut worst_gradient) = (Worst::default(), Worst::default());
    let (mut n_points, mut n_exact, mut n_generated) = (0, 0, 0);
    for case in o["polynomials"].as_array().unwrap() {
        let d = case["dimension"].as_u64().unwrap() as usize;
        let order = case["order"].as_u64().unwrap() as usize;
        let c = floats(&case["coefficients"]);
        let p = MultivariatePolynomial::new(d, order, c.clone()).unwrap();
        for pt in case["points"].as_array().unwrap() {
            let x = floats(&pt["x"]);
            let v = p.value(&x);
            let r = f(&pt["value"]);
            let dv = (v - r).abs() / r.abs().max(1.0);
            let mut exact = v == r;
            worst_value.update(dv, || format!("d {d} order {order}"));
            let mut g = vec![0.0; d];
            p.gradient(&x, &mut g);
            for (i, (gi, ri)) in g.iter().zip(floats(&pt["gradient"])).enumerate() {
                let dg = (gi - ri).abs() / ri.abs().max(1.0);
                exact &= *gi == ri;
                worst_gradient.update(dg, || format!("d {d} order {order}, ∂/∂x{i}"));
            }
            n_points += 1;
            n_exact += exact as usize;
        }
        if let Some(fs) = case.get("negated_derivative_functions") {
            for (i, fc) in fs.as_array().unwrap().iter().enumerate() {
                let df = p.derivative_function(i, true).unwrap();
                assert_eq!(
                    df.coefficients(),
                    floats(fc).as_slice(),
                    "d {d} order {order}: −∂/∂x{i}"
                );
                n_generated += 1;
            }
        }
        if let Some(pv) = case.get("partial_velocity_function") {
            let ours = p.partial_velocity_function().unwrap();
            assert_eq!(ours.dimension(), 2 * d);
            assert_eq!(ours.order(), order);
            assert_eq!(
                ours.coefficients(),
                floats(pv).as_slice(),
                "d {d} order {order}: partial velocity function"
            );
            n_generated += 1;
        }
    }
    println!(
        "MultivariatePolynomialFunction, {n_points} points ({n_exact} bit-identical in value and \
         gradient), {n_generated} generated functions identical: worst relative value \
         {worst_value}, gradient {worst_gradient}"
    );
    assert!(worst_value.value <= TOLERANCE, "value {worst_value}");
    assert!(
        worst_gradient.value <= TOLERANCE,
        "gradient {worst_gradient}"
    );
}

/// Deviations of one comparison run.
#[derive(Default)]
struct PathWorst {
    length: Worst,
    speed: Worst,
    moment_arm: Worst,
    gen_force: Worst,
    states: usize,
    paths: usize,
}

impl PathWorst {
    fn print(&self, what: &str) {
        println!(
            "{what}: {} paths × {} states: worst length {} m, speed {} m/s, moment arm {} m, \
             generalized force per unit tension {}",
            self.paths, self.states, self.length, self.speed, self.moment_arm, self.gen_force
        );
    }

    fn assert_within(&self, tol: f64) {
        for (name, w) in [
            ("length", &self.length),
            ("speed", &self.speed),
            ("moment arm", &self.moment_arm),
            ("generalized force", &self.gen_force),
        ] {
            assert!(w.value <= tol, "{name}: {w}");
        }
    }
}

#[test]
fn paths_agree_with_opensim() {
    let o = oracle();
    let mut all = PathWorst::default();
    for m in o["models"].as_array().unwrap() {
        let file = Path::new(env!("CARGO_MANIFEST_DIR")).join(m["file"].as_str().unwrap());
        let model = Model::from_osim_file(&file).unwrap();
        let names: Vec<&str> = m["coordinates"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c.as_str().unwrap())
            .collect();
        let index: Vec<usize> = names
            .iter()
            .map(|n| model.coordinate_index(n).unwrap())
            .collect();
        let n = model.n_coordinates();
        let mut data = Data::new(&model);
        let mut scratch = PathScratch::new();
        let (mut g, mut coupled_arms) = (vec![0.0; n], vec![0.0; n]);
        let mut worst = PathWorst::default();
        let mut evaluate_vs_opensim = Worst::default();
        for (s, st) in m["states"].as_array().unwrap().iter().enumerate() {
            let (mut q, mut u) = (vec![0.0; n], vec![0.0; n]);
            for (k, (qv, uv)) in floats(&st["q"]).iter().zip(floats(&st["u"])).enumerate() {
                q[index[k]] = *qv;
                u[index[k]] = uv;
            }
            update_positions(&model, &mut data, &q);
            update_velocities(&model, &mut data, &u);
            let coupling = CouplingVectors::new(&model, &q);
            let paths = st["paths"].as_object().unwrap();
            assert_eq!(paths.len(), model.paths().count());
            for (_, fe, path) in model.paths() {
                let r = &paths[&fe.name];
                let geo = path_geometry(
                    &model,
                    &data,
                    path,
                    &q,
                    Some(&u),
                    &mut scratch,
                    Some(&mut g),
                );
                let label = |what: &str| format!("{} {}, state {s}", fe.name, what);
                worst
                    .length
                    .update((geo.length - f(&r["length"])).abs(), || label("length"));
                worst
                    .speed
                    .update((geo.lengthening_speed - f(&r["speed"])).abs(), || {
                        label("speed")
                    });
                coupling.moment_arms(&g, &mut coupled_arms);
                let ma = floats(&r["moment_arms"]);
                let gf = floats(&r["gen_forces"]);
                for (k, name) in names.iter().enumerate() {
                    let c = index[k];
                    worst
                        .gen_force
                        .update((g[c] - gf[k]).abs(), || label(&format!("on {name}")));
                    if let Some(fb) = &path.function_based {
                        // OpenSim's FunctionBasedPath::computeMomentArm: the function (or
                        // −∂l/∂q) on the listed coordinates, 0 elsewhere; = the unit force.
                        worst
                            .moment_arm
                            .update((g[c] - ma[k]).abs(), || label(&format!("about {name}")));
                        assert!(
                            fb.coordinates.contains(&c) || g[c] == 0.0,
                            "{}: nonzero force on unlisted {name}",
                            fe.name
                        );
                    } else {
                        worst
                            .moment_arm
                            .update((coupled_arms[c] - ma[k]).abs(), || {
                                label(&format!("about {name}"))
                            });
                    }
                    // What `evaluate` reports (the coupling vector applied to the force).
                    evaluate_vs_opensim.update((coupled_arms[c] - ma[k]).abs(), || {
                        label(&format!("about {name}"))
                    });
                }
                worst.paths += (s == 0) as usize;
            }
            worst.states += 1;
        }
        worst.print(m["file"].as_str().unwrap());
        if !model.couplers.is_empty() {
            println!(
                "  with its coupler, `evaluate`'s coupling-vector moment arm differs from \
                 OpenSim's FunctionBasedPath::computeMomentArm by up to {evaluate_vs_opensim}"
            );
        }
        worst.assert_within(TOLERANCE);
        for (a, b) in [
            (&mut all.length, worst.length),
            (&mut all.speed, worst.speed),
            (&mut all.moment_arm, worst.moment_arm),
            (&mut all.gen_force, worst.gen_force),
        ] {
            if b.value > a.value {
                *a = b;
            }
        }
        all.paths += worst.paths;
        all.states += worst.states;
    }
    all.print("all oracle models");
}

/// The shared Rajagopal2016.osim with each muscle's GeometryPath replaced by the
/// FunctionBasedPath of the same name in subject_walk_scaled_FunctionBasedPathSet.xml (what
/// OpenSim's ModOpReplacePathsWithFunctionBasedPaths does), as .osim text.
fn moco_walk_model_text(shared: &Path) -> String {
    let model = std::fs::read_to_string(shared.join("opensim/models/Rajagopal2016.osim")).unwrap();
    let set =
        std::fs::read_to_string(data_dir().join("subject_walk_scaled_FunctionBasedPathSet.xml"))
            .unwrap();
    let set_doc = roxmltree::Document::parse(&set).unwrap();
    let doc = roxmltree::Document::parse(&model).unwrap();
    let force_set = doc
        .descendants()
        .find(|n| n.has_tag_name("ForceSet"))
        .unwrap();
    let mut replacements: Vec<(std::ops::Range<usize>, String)> = Vec::new();
    for p in set_doc
        .descendants()
        .filter(|n| n.has_tag_name("FunctionBasedPath"))
    {
        let name = p.attribute("name").unwrap().rsplit('/').next().unwrap();
        let muscle = force_set
            .descendants()
            .find(|n| n.is_element() && n.attribute("name") == Some(name))
            .unwrap_or_else(|| panic!("no force {name}"));
        let gp = muscle
            .children()
            .find(|n| n.has_tag_name("GeometryPath"))
            .unwrap();
        let text = &set[p.range()];
        let text = text.replacen(
            &format!("name=\"{}\"", p.attribute("name").unwrap()),
            "name=\"path\"",
            1,
        );
        replacements.push((gp.range(), text));
    }
    replacements.sort_by_key(|(r, _)| std::cmp::Reverse(r.start));
    let mut out = model.clone();
    for (range, text) in replacements {
        out.replace_range(range, &text);
    }
    out
}

#[test]
fn moco_walk_paths_agree_with_opensim() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let o = oracle();
    let Some(walk) = o.get("moco_walk") else {
        use std::io::Write;
        let _ = writeln!(
            std::io::stderr().lock(),
            "skipped: moco_walk_paths_agree_with_opensim: the oracle was made without ../shared"
        );
        common::record_skip(
            "moco_walk_paths_agree_with_opensim",
            "tests/data/function_based_path/oracle.json was made without ../shared",
        );
        return;
    };
    let model = parse_osim(&moco_walk_model_text(&shared)).unwrap();
    let function_based = model
        .paths()
        .filter(|(_, _, p)| p.function_based.is_some())
        .count();
    assert_eq!(function_based, 80, "every muscle has its FunctionBasedPath");
    let n = model.n_coordinates();
    let mut data = Data::new(&model);
    let mut scratch = PathScratch::new();
    let mut g = vec![0.0; n];
    let mut worst = PathWorst::default();
    for (s, st) in walk["states"].as_array().unwrap().iter().enumerate() {
        let (mut q, mut u) = (vec![0.0; n], vec![0.0; n]);
        for (name, v) in st["q"].as_object().unwrap() {
            q[model.coordinate_index(name).unwrap()] = f(v);
        }
        for (name, v) in st["u"].as_object().unwrap() {
            u[model.coordinate_index(name).unwrap()] = f(v);
        }
        update_positions(&model, &mut data, &q);
        update_velocities(&model, &mut data, &u);
        let paths = st["paths"].as_object().unwrap();
        assert_eq!(paths.len(), function_based);
        for (_, fe, path) in model.paths() {
            let r = &paths[&fe.name];
            let geo = path_geometry(
                &model,
                &data,
                path,
                &q,
                Some(&u),
                &mut scratch,
                Some(&mut g),
            );
            let label = |what: &str| format!("{} {}, state {s}", fe.name, what);
            worst
                .length
                .update((geo.length - f(&r["length"])).abs(), || label("length"));
            worst
                .speed
                .update((geo.lengthening_speed - f(&r["speed"])).abs(), || {
                    label("speed")
                });
            let ma = r["moment_arms"].as_object().unwrap();
            let gf = r["gen_forces"].as_object().unwrap();
            for (c, coordinate) in model.coordinates.iter().enumerate() {
                match (ma.get(&coordinate.name), gf.get(&coordinate.name)) {
                    (Some(m), Some(gv)) => {
                        worst.moment_arm.update((g[c] - f(m)).abs(), || {
                            label(&format!("about {}", coordinate.name))
                        });
                        worst.gen_force.update((g[c] - f(gv)).abs(), || {
                            label(&format!("on {}", coordinate.name))
                        });
                    }
                    _ => assert_eq!(g[c], 0.0, "{} on unlisted {}", fe.name, coordinate.name),
                }
            }
            worst.paths += (s == 0) as usize;
        }
        worst.states += 1;
    }
    worst.print("Rajagopal2016 + example3DWalking FunctionBasedPaths (order 5, 1–4 coordinates)");
    worst.assert_within(TOLERANCE);
}

#[test]
fn moco_walk_runs_through_iaa() {
    use gaitdecomp::commands::iaa::{run, IaaArgs};
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let dir = std::env::temp_dir().join(format!("gaitdecomp_fbp_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let model_file = dir.join("rajagopal2016_function_based.osim");
    let text = moco_walk_model_text(&shared);
    let muscles: Vec<String> = parse_osim(&text)
        .unwrap()
        .forces
        .iter()
        .filter(|f| f.force.is_muscle())
        .map(|f| f.name.clone())
        .collect();
    assert_eq!(muscles.len(), 80);
    std::fs::write(&model_file, text).unwrap();
    let d = shared.join("opensim/trials/rajagopal2016_walk");
    let args = IaaArgs {
        model: model_file,
        kinematics: d.join("rajagopal2016_walk_Kinematics_q.sto"),
        speeds: Some(d.join("rajagopal2016_walk_Kinematics_u.sto")),
        accelerations: Some(d.join("rajagopal2016_walk_Kinematics_dudt.sto")),
        forces: Some(d.join("rajagopal2016_walk_Actuation_force.sto")),
        external_loads: d.join("grf_walk.xml"),
        options: IaaOptions {
            times: vec![0.9, 1.2],
            ..IaaOptions::default()
        },
        ..IaaArgs::default()
    };
    let result = run(&args, 1);
    std::fs::remove_dir_all(&dir).ok();
    let (out, _warnings) = result.unwrap();
    let out = serde_json::to_value(out.document().unwrap()).unwrap();
    // The same frames with the model's own GeometryPaths (wrapping, unscaled): the paths were
    // fitted to another (scaled, modified) model, so only the direction of each muscle's
    // induced accelerations is compared.
    let geometry = IaaArgs {
        model: shared.join("opensim/models/Rajagopal2016.osim"),
        ..args.clone()
    };
    let (reference, _) = run(&geometry, 1).unwrap();
    let reference = serde_json::to_value(reference.document().unwrap()).unwrap();
    let contributors: Vec<&str> = out["contributors"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_str().unwrap())
        .collect();
    for m in ["glmax1_r", "recfem_r", "soleus_l"] {
        assert!(contributors.contains(&m), "{m} is a contributor");
    }
    let frames = out["frames"].as_array().unwrap();
    assert_eq!(frames.len(), 2);
    let mut n = 0;
    for fr in frames {
        for (name, acc) in fr["acc"].as_object().unwrap() {
            for v in floats(acc) {
                assert!(v.is_finite(), "{name}: {v}");
                n += 1;
            }
        }
    }
    let mut cosines = Vec::new();
    for (fr, rf) in frames.iter().zip(reference["frames"].as_array().unwrap()) {
        for name in &muscles {
            let (a, b) = (floats(&fr["acc"][name]), floats(&rf["acc"][name]));
            let dot: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
            let na = a.iter().map(|x| x * x).sum::<f64>().sqrt();
            let nb = b.iter().map(|x| x * x).sum::<f64>().sqrt();
            if na > 0.0 && nb > 0.0 {
                cosines.push(dot / (na * nb));
            }
        }
    }
    cosines.sort_by(f64::total_cmp);
    let median = cosines[cosines.len() / 2];
    let above = cosines.iter().filter(|&&c| c > 0.9).count();
    println!(
        "iaa on Rajagopal2016 with 80 FunctionBasedPaths: 2 frames, {n} accelerations, all \
         finite; against the GeometryPath model, cosine of each muscle's acceleration vector: \
         median {median:.3}, {above} of {} above 0.9, lowest {:.3}",
        cosines.len(),
        cosines[0]
    );
    assert!(median > 0.95 && cosines[0] > 0.5, "{cosines:?}");
}

// --- refusals -----------------------------------------------------------------------------------

/// A one-body model whose ForceSet holds `path` (a FunctionBasedPath element, or anything)
/// inside a PathActuator.
fn doc_with_path(path: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40600"><Model name="t"><Ground name="ground"/>
<BodySet><objects><Body name="b"><mass>1</mass><mass_center>0 0 0</mass_center><inertia>1 1 1 0 0 0</inertia></Body>
<Body name="c"><mass>1</mass><mass_center>0 0 0</mass_center><inertia>1 1 1 0 0 0</inertia></Body></objects></BodySet>
<JointSet><objects><PinJoint name="pin"><socket_parent_frame>/ground</socket_parent_frame><socket_child_frame>/bodyset/b</socket_child_frame>
<coordinates><Coordinate name="q0"><range>-1 1</range></Coordinate></coordinates></PinJoint>
<SliderJoint name="slide"><socket_parent_frame>/ground</socket_parent_frame><socket_child_frame>/bodyset/c</socket_child_frame>
<coordinates><Coordinate name="q1"><range>-1 1</range></Coordinate></coordinates></SliderJoint></objects></JointSet>
<ForceSet><objects><PathActuator name="act">
{path}
</PathActuator></objects></ForceSet></Model></OpenSimDocument>"#
    )
}

fn mvp(dimension: usize, order: usize, coefficients: &str) -> String {
    format!(
        "<MultivariatePolynomialFunction><coefficients>{coefficients}</coefficients>\
         <dimension>{dimension}</dimension><order>{order}</order></MultivariatePolynomialFunction>"
    )
}

fn fbp(coordinates: &str, inner: &str) -> String {
    format!(
        "<FunctionBasedPath name=\"path\">\n<coordinate_paths>{coordinates}</coordinate_paths>\n{inner}\n</FunctionBasedPath>"
    )
}

/// Parses and expects a refusal: (kind, element, line, message part).
fn refused(path: &str) -> gaitdecomp::model::ModelError {
    match parse_osim(&doc_with_path(path)) {
        Ok(_) => panic!("accepted: {path}"),
        Err(e) => e,
    }
}

#[test]
fn a_minimal_function_based_path_loads() {
    let m = parse_osim(&doc_with_path(&fbp(
        "/jointset/pin/q0 /jointset/slide/q1",
        &format!(
            "<length_function>{}</length_function>",
            mvp(2, 1, "0.3 0.1 -0.2")
        ),
    )))
    .unwrap();
    let (_, _, path) = m.paths().next().unwrap();
    let fb = path.function_based.as_ref().unwrap();
    assert_eq!(fb.coordinates, vec![0, 1]);
    assert!(path.points.is_empty() && fb.moment_arms.is_none() && fb.lengthening_speed.is_none());
    // l = 0.3 + 0.1 q1 − 0.2 q0
    let q = [0.5, -0.25];
    assert!((fb.length(&q) - (0.3 + 0.1 * -0.25 - 0.2 * 0.5)).abs() < 1e-15);
    assert_eq!(fb.moment_arm(0, &q), 0.2);
    assert_eq!(fb.moment_arm(1, &q), -0.1);
    assert!((fb.lengthening_speed(&q, &[1.0, 2.0]) - (-0.2 + 0.2)).abs() < 1e-15);
}

#[test]
fn unsupported_or_invalid_function_based_paths_are_refused() {
    let length = |f: &str| format!("<length_function>{f}</length_function>");
    let one = |inner: &str| fbp("/jointset/pin/q0", inner);
    let cases: Vec<(String, ModelErrorKind, &str, &str)> = vec![
        (
            one(&length(&mvp(1, 2, "0.3 0.1"))),
            ModelErrorKind::Invalid,
            "MultivariatePolynomialFunction",
            "need 3 coefficients, found 2",
        ),
        (
            one(&length(&mvp(2, 1, "0.3 0.1 0.2"))),
            ModelErrorKind::Invalid,
            "MultivariatePolynomialFunction",
            "takes 2 arguments, expected 1",
        ),
        (
            one(&length("<Constant><value>0.3</value></Constant>")),
            ModelErrorKind::Invalid,
            "Constant",
            "Constant takes 0 arguments, expected 1",
        ),
        (
            one(""),
            ModelErrorKind::Invalid,
            "FunctionBasedPath",
            "no <length_function>",
        ),
        (
            one("<length_function></length_function>"),
            ModelErrorKind::Invalid,
            "FunctionBasedPath",
            "no <length_function>",
        ),
        (
            fbp("", &length(&mvp(1, 1, "0.3 0.1"))),
            ModelErrorKind::Invalid,
            "FunctionBasedPath",
            "at least one coordinate",
        ),
        (
            fbp("/jointset/pin/q0 /jointset/pin/q0", &length(&mvp(2, 1, "0.3 0.1 0.2"))),
            ModelErrorKind::Invalid,
            "coordinate_paths",
            "listed more than once",
        ),
        (
            fbp("/jointset/pin/nope", &length(&mvp(1, 1, "0.3 0.1"))),
            ModelErrorKind::MissingReference,
            "coordinate_paths",
            "'/jointset/pin/nope' is not in the model",
        ),
        (
            fbp(
                "/jointset/pin/q0 /jointset/slide/q1",
                &format!(
                    "{}<moment_arm_functions>{}</moment_arm_functions>",
                    length(&mvp(2, 1, "0.3 0.1 0.2")),
                    mvp(2, 0, "0.1")
                ),
            ),
            ModelErrorKind::Invalid,
            "moment_arm_functions",
            "1 moment arm functions for 2 coordinates",
        ),
        (
            one(&format!(
                "{}<moment_arm_functions>{}</moment_arm_functions>",
                length(&mvp(1, 1, "0.3 0.1")),
                mvp(2, 0, "0.1")
            )),
            ModelErrorKind::Invalid,
            "MultivariatePolynomialFunction",
            "takes 2 arguments, expected 1 (the path's coordinates)",
        ),
        (
            one(&format!(
                "{}<lengthening_speed_function>{}</lengthening_speed_function>",
                length(&mvp(1, 1, "0.3 0.1")),
                mvp(1, 1, "0 0.1")
            )),
            ModelErrorKind::Invalid,
            "MultivariatePolynomialFunction",
            "takes 1 arguments, expected 2 (the path's coordinate values and speeds)",
        ),
        (
            one(&length(
                "<ExpressionBasedFunction><expression>x</expression></ExpressionBasedFunction>",
            )),
            ModelErrorKind::Unsupported,
            "ExpressionBasedFunction",
            "not supported in a FunctionBasedPath",
        ),
        (
            one(&format!(
                "<length_function>{}{}</length_function>",
                mvp(1, 1, "0.3 0.1"),
                mvp(1, 1, "0.3 0.1")
            )),
            ModelErrorKind::Invalid,
            "length_function",
            "expected one function",
        ),
        (
            one(&length(&mvp(1, 1, "0.3 inf"))),
            ModelErrorKind::Invalid,
            "MultivariatePolynomialFunction",
            "coefficients[1] = inf is not finite",
        ),
        (
            one(&length("<MultivariatePolynomialFunction><coefficients>1</coefficients><dimension>-1</dimension></MultivariatePolynomialFunction>")),
            ModelErrorKind::Invalid,
            "dimension",
            "dimension -1 is negative",
        ),
        (
            format!(
                "<GeometryPath name=\"gp\"/>{}",
                one(&length(&mvp(1, 1, "0.3 0.1")))
            ),
            ModelErrorKind::Invalid,
            "FunctionBasedPath",
            "both a <GeometryPath> and a <FunctionBasedPath>",
        ),
        (
            "<Scholz2015GeometryPath name=\"path\"/>".to_string(),
            ModelErrorKind::Unsupported,
            "Scholz2015GeometryPath",
            "path type <Scholz2015GeometryPath> is not supported",
        ),
        (
            String::new(),
            ModelErrorKind::Unsupported,
            "PathActuator",
            "no <GeometryPath> or <FunctionBasedPath>",
        ),
        (
            one(&format!(
                "{}<components><PathPoint name=\"p\"/></components>",
                length(&mvp(1, 1, "0.3 0.1"))
            )),
            ModelErrorKind::Unsupported,
            "PathPoint",
            "components inside a FunctionBasedPath",
        ),
    ];
    for (path, kind, element, message) in &cases {
        let e = refused(path);
        assert_eq!(e.kind, *kind, "{e}");
        assert_eq!(e.element.as_deref(), Some(*element), "{e}");
        assert!(e.message.contains(message), "{e}\n  expected: {message}");
        assert!(e.line.is_some_and(|l| l >= 8), "{e}: line");
    }
    // What is accepted besides polynomials: one-argument functions, LinearFunction of any
    // size, MultiplierFunction around a polynomial.
    for ok in [
        one(&length("<SimmSpline><x>-1 0 1</x><y>0.2 0.3 0.35</y></SimmSpline>")),
        one(&format!(
            "{}<lengthening_speed_function><LinearFunction><coefficients>0.1 0.2 0</coefficients></LinearFunction></lengthening_speed_function>",
            length("<LinearFunction><coefficients>0.1 0.3</coefficients></LinearFunction>")
        )),
        one(&length(&format!(
            "<MultiplierFunction><function>{}</function><scale>2</scale></MultiplierFunction>",
            mvp(1, 1, "0.3 0.1")
        ))),
    ] {
        parse_osim(&doc_with_path(&ok)).unwrap_or_else(|e| panic!("{e}\n{ok}"));
    }
    println!("{} refusals checked", cases.len());
}

/// `evaluate` reports a FunctionBasedPath's moment arms as OpenSim's `computeMomentArm` does:
/// the path's own functions, couplers ignored (0 on a coupled coordinate the path does not
/// list; a GeometryPath's moment arm would follow the coupling vector instead).
#[test]
fn evaluate_reports_function_based_moment_arms_as_opensim() {
    use gaitdecomp::commands::evaluate::{run, EvaluateArgs};
    use gaitdecomp::trial::angle_units::AngleUnit;
    let o = oracle();
    let model = o["models"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["file"].as_str().unwrap().ends_with("coupled.osim"))
        .unwrap();
    let names: Vec<&str> = model["coordinates"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_str().unwrap())
        .collect();
    let states = model["states"].as_array().unwrap();
    let mut sto = format!(
        "states\nversion=1\nnRows={}\nnColumns={}\ninDegrees=no\nendheader\ntime\t{}\n",
        states.len(),
        names.len() + 1,
        names.join("\t")
    );
    for (i, s) in states.iter().enumerate() {
        let q: Vec<String> = floats(&s["q"]).iter().map(|x| format!("{x:e}")).collect();
        sto += &format!("{}\t{}\n", i as f64 * 0.01, q.join("\t"));
    }
    let file = std::env::temp_dir().join(format!("gaitdecomp_fbp_{}.sto", std::process::id()));
    std::fs::write(&file, sto).unwrap();
    let (doc, _) = run(&EvaluateArgs {
        model: Path::new(env!("CARGO_MANIFEST_DIR")).join(model["file"].as_str().unwrap()),
        kinematics: file.clone(),
        speeds: None,
        accelerations: None,
        actuators: None,
        times: vec![],
        angles: Some(AngleUnit::Radians),
    })
    .unwrap();
    let doc = serde_json::to_value(&doc).unwrap();
    let _ = std::fs::remove_file(&file);
    let mut worst: f64 = 0.0;
    for (frame, state) in doc["frames"].as_array().unwrap().iter().zip(states) {
        for (path, reference) in state["paths"].as_object().unwrap() {
            for (k, name) in names.iter().enumerate() {
                let ours = frame["muscles"][path]["moment_arm_m"][*name]
                    .as_f64()
                    .unwrap_or(0.0);
                let theirs = floats(&reference["moment_arms"])[k];
                worst = worst.max((ours - theirs).abs());
            }
        }
    }
    println!("evaluate, function-based moment arms on a coupled model: worst {worst:.1e} m");
    assert!(worst < 1e-15, "{worst}");
}
