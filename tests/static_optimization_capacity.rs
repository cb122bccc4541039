//! The muscles' force capacity in static optimization (OpenSim's
//! `calcInextensibleTendonActiveFiberForce(s, 1.0)`) against an OpenSim 4.6 oracle of our own,
//! `tests/data/so_capacity_oracle.json` (made by `tools/oracle/so_capacity.py`; nothing from
//! ../shared):
//!
//! * the synthetic slider model `tests/data/so_capacity_models/sliders.osim`: Millard2012
//!   EquilibriumMuscles under each of OpenSim's finalize rules and DeGrooteFregly2016Muscles, on
//!   a grid of fiber lengths (below, at and above the minimum fiber length) and velocities (to
//!   1.5 vmax either way); their curves sampled over and beyond their domains; the muscles'
//!   control bounds;
//! * LaiUhlrich2022's 80 Millard muscles at its synthetic gait frames, and with the speeds ×±8:
//!   the capacity from OpenSim's path length and speed (the capacity alone), and from our own
//!   path geometry at the frame's q, u (the whole chain).
//!
//! * gait10dof18musc (../shared, read in place; skipped when absent): `gaitdecomp
//!   static-optimization` over the CMC window, every frame feasible and verified optimal, the
//!   equations of motion to 1e-9 of their scale, and the exact KKT conditions of each frame's
//!   solution checked here on their own (the comparison with OpenSim's StaticOptimization at a
//!   few frames is `tools/oracle/so_gait10dof.py`, which needs OpenSim).
//!
//! Tolerances: capacities 1e-10 relative to max(1 N, F_iso), curves 1e-12 absolute; observed:
//! identical bit for bit, curves and capacities (the printed line, `cargo test --release --test
//! static_optimization_capacity -- --nocapture`). Through our own path geometry the capacities
//! are within 1e-9 of F_iso (observed ~1e-13).

mod common;

use std::path::PathBuf;
use std::process::Command;

use gaitdecomp::analysis::generalized_forces::actuator_columns;
use gaitdecomp::analysis::static_optimization::{Bound, DeGrooteMuscle, MillardMuscle};
use gaitdecomp::commands::static_optimization::{
    read, solve, solve_with_exponent, StaticOptimizationArgs,
};
use gaitdecomp::dynamics::{update_positions, update_velocities, Data};
use gaitdecomp::geometry::{path_geometry, PathScratch};
use gaitdecomp::model::{Force, Model};
use nalgebra::{DMatrix, DVector};
use serde_json::Value;

fn data(file: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data")).join(file)
}

fn oracle() -> Value {
    serde_json::from_str(&std::fs::read_to_string(data("so_capacity_oracle.json")).unwrap())
        .unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

fn nums(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(f).collect()
}

enum Built {
    Millard(Box<MillardMuscle>),
    DeGroote(DeGrooteMuscle),
}

impl Built {
    fn new(model: &Model, name: &str) -> (Built, f64) {
        let e = &model.forces[model.force_index(name).unwrap()];
        let Force::Muscle { parameters, .. } = &e.force else {
            panic!("{name} is not a muscle")
        };
        let built = match (&parameters.millard, &parameters.degroote) {
            (Some(c), _) => Built::Millard(Box::new(
                MillardMuscle::new(parameters, c, e.control_range[0]).unwrap(),
            )),
            (_, Some(c)) => Built::DeGroote(DeGrooteMuscle::new(parameters, c).unwrap()),
            _ => panic!("{name}: {}", e.class),
        };
        (built, parameters.max_isometric_force)
    }

    fn capacity(&self, length: f64, speed: f64) -> f64 {
        match self {
            Built::Millard(m) => m.max_active_force(length, speed).unwrap().max_force,
            Built::DeGroote(m) => m.max_active_force(length, speed).max_force,
        }
    }
}

#[test]
fn slider_muscles_match_opensim() {
    let o = oracle();
    let model = Model::from_osim_file(&data("so_capacity_models/sliders.osim")).unwrap();
    let (mut worst_capacity, mut worst_curve, mut n) = (0.0f64, 0.0f64, 0usize);
    let mut worst_at = String::new();
    for m in o["sliders"]["muscles"].as_array().unwrap() {
        let name = m["name"].as_str().unwrap();
        let (built, fiso) = Built::new(&model, name);
        let e = &model.forces[model.force_index(name).unwrap()];
        assert_eq!(
            e.control_range,
            [f(&m["min_control"]), f(&m["max_control"])],
            "{name}: control bounds"
        );
        if let (Built::Millard(mm), Some(lmin)) = (&built, m["minimum_fiber_length"].as_f64()) {
            assert!(
                (mm.min_fiber_length() - lmin).abs() <= 1e-15 * lmin,
                "{name}: minimum fiber length {} vs {lmin}",
                mm.min_fiber_length()
            );
        }
        for s in m["states"].as_array().unwrap() {
            let (l, v, expected) = (f(&s["mtu_length"]), f(&s["mtu_speed"]), f(&s["capacity"]));
            let ours = built.capacity(l, v);
            let err = (ours - expected).abs() / fiso.max(1.0);
            if err > worst_capacity {
                worst_capacity = err;
                worst_at = format!("{name} at l_MT {l} m, v_MT {v} m/s: {ours} vs {expected}");
            }
            n += 1;
        }
        let curves = &m["curves"];
        for (which, c) in [
            ("active_force_length", &curves["active_force_length"]),
            ("force_velocity", &curves["force_velocity"]),
        ] {
            for (x, y) in nums(&c["x"]).into_iter().zip(nums(&c["y"])) {
                let ours = match (&built, which) {
                    (Built::Millard(mm), "active_force_length") => {
                        mm.active_force_length(x).unwrap()
                    }
                    (Built::Millard(mm), _) => mm.force_velocity(x).unwrap(),
                    (Built::DeGroote(dm), "active_force_length") => dm.active_force_length(x),
                    (Built::DeGroote(_), _) => DeGrooteMuscle::force_velocity(x),
                };
                let err = (ours - y).abs();
                assert!(err <= 1e-12, "{name} {which}({x}) = {ours}, OpenSim {y}");
                worst_curve = worst_curve.max(err);
            }
        }
    }
    println!(
        "sliders: {n} muscle-states, capacity worst {worst_capacity:.1e} of F_iso ({worst_at}); curves worst {worst_curve:.1e}"
    );
    assert!(worst_capacity <= 1e-10, "{worst_at}");
}

#[test]
fn laiuhlrich2022_millard_capacities_match_opensim() {
    let o = oracle();
    let lai = &o["laiuhlrich2022"];
    let model = Model::from_osim_file(&data("laiuhlrich2022/LaiUhlrich2022.osim")).unwrap();
    let names: Vec<&str> = lai["muscles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    let built: Vec<(Built, f64)> = names.iter().map(|n| Built::new(&model, n)).collect();
    let coords: Vec<&str> = lai["coordinates"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    let order: Vec<usize> = model
        .coordinates
        .iter()
        .map(|c| coords.iter().position(|n| *n == c.name).unwrap())
        .collect();
    let mut d = Data::new(&model);
    let mut scratch = PathScratch::new();
    let (mut worst_given, mut worst_chain, mut n, mut stale) = (0.0f64, 0.0f64, 0usize, 0usize);
    let (mut at_given, mut at_chain) = (String::new(), String::new());
    for fr in lai["frames"].as_array().unwrap() {
        let (qo, uo) = (nums(&fr["q"]), nums(&fr["u"]));
        let q: Vec<f64> = order.iter().map(|&k| qo[k]).collect();
        let u: Vec<f64> = order.iter().map(|&k| uo[k]).collect();
        update_positions(&model, &mut d, &q);
        update_velocities(&model, &mut d, &u);
        let (ls, vs, cs) = (
            nums(&fr["mtu_length"]),
            nums(&fr["mtu_speed"]),
            nums(&fr["capacity"]),
        );
        for (j, name) in names.iter().enumerate() {
            let (b, fiso) = &built[j];
            let scale = fiso.max(1.0);
            let ours = b.capacity(ls[j], vs[j]);
            let err = (ours - cs[j]).abs() / scale;
            if err > worst_given {
                worst_given = err;
                at_given = format!(
                    "{name} t = {} ×{}: {ours} vs {}",
                    fr["time"], fr["speed_scale"], cs[j]
                );
            }
            // The whole chain: our path length and speed at the frame's q, u.
            let path = model.forces[model.force_index(name).unwrap()]
                .force
                .path()
                .unwrap();
            let g = path_geometry(&model, &d, path, &q, Some(&u), &mut scratch, None);
            if (g.opensim_length - g.length).abs() > 1e-12 {
                // OpenSim's own length is stale on this two-wrap path (see muscle_path.rs):
                // its capacity is of another length than ours.
                stale += 1;
                continue;
            }
            let chain = b.capacity(g.length, g.lengthening_speed);
            let err = (chain - cs[j]).abs() / scale;
            if err > worst_chain {
                worst_chain = err;
                at_chain = format!(
                    "{name} t = {} ×{}: {chain} vs {}",
                    fr["time"], fr["speed_scale"], cs[j]
                );
            }
            n += 1;
        }
    }
    println!(
        "LaiUhlrich2022: capacity from OpenSim's l_MT, v_MT worst {worst_given:.1e} of F_iso ({at_given}); \
         from our path geometry worst {worst_chain:.1e} of F_iso over {n} muscle-states ({at_chain}; {stale} on stale two-wrap paths left out)"
    );
    assert!(worst_given <= 1e-10, "{at_given}");
    assert!(worst_chain <= 1e-9, "{at_chain}");
}

#[test]
fn gait10dof18musc_static_optimization_is_feasible_and_optimal() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let t = shared.join("opensim/trials/gait10dof_walk");
    let args = StaticOptimizationArgs {
        model: shared.join("opensim/models/gait10dof18musc_subject01.osim"),
        actuators: Some(t.join("gait10dof_Reserve_Actuators.xml")),
        kinematics: t.join("walk_subject_Kinematics_q.sto"),
        speeds: Some(t.join("walk_subject_Kinematics_u.sto")),
        external_loads: t.join("subject01_walk_grf.xml"),
        from: Some(0.6),
        to: Some(1.9),
        ..StaticOptimizationArgs::default()
    };

    // The command as a user runs it.
    let path = |p: &PathBuf| p.to_str().unwrap().to_string();
    let out = Command::new(env!("CARGO_BIN_EXE_gaitdecomp"))
        .args(["static-optimization", "--model", &path(&args.model)])
        .args(["--actuators", &path(args.actuators.as_ref().unwrap())])
        .args(["--kinematics", &path(&args.kinematics)])
        .args(["--speeds", &path(args.speeds.as_ref().unwrap())])
        .args(["--external-loads", &path(&args.external_loads)])
        .args(["--from", "0.6", "--to", "1.9"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: Value = serde_json::from_slice(&out.stdout).unwrap();
    let frames = json["frames"].as_array().unwrap().len();
    assert!(frames > 1000, "{frames} frames");
    assert_eq!(
        json["checks"]["optimal_frames"].as_u64(),
        Some(frames as u64)
    );
    assert!(f(&json["checks"]["eom_residual_max_relative"]) <= 1e-9);
    let classes: Vec<&str> = json["actuators"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|a| a["kind"] == "muscle")
        .map(|a| a["class"].as_str().unwrap())
        .collect();
    assert_eq!(classes, ["Millard2012EquilibriumMuscle"; 18]);

    // The same run through the library, and each frame's KKT conditions checked here: with
    // A = R·diag(Fmax), x solves min Σx² s.t. A·x = τ, lo ≤ x ≤ hi exactly when A·x = τ, x
    // within its bounds, and some y gives x_j = (Aᵀy)_j on the free variables, (Aᵀy)_j ≤ lo_j
    // at the lower bounds and ≥ hi_j at the upper ones (multipliers 2·(lo − Aᵀy), 2·(Aᵀy − hi)
    // not negative).
    let run = solve(read(&args).unwrap(), args.from, args.to, &[]).unwrap();
    assert_eq!(run.frames.len(), frames);
    let model = &run.inputs.model;
    let n = model.n_coordinates();
    let mut d = Data::new(model);
    let mut scratch = PathScratch::new();
    let mut column = DMatrix::zeros(n, 1);
    let (mut w_primal, mut w_stationarity, mut min_multiplier) = (0.0f64, 0.0f64, f64::INFINITY);
    let mut at_bounds = 0usize;
    for sf in &run.frames {
        let fr = &sf.frame;
        assert!(
            fr.solution.optimal,
            "row {}: {:?}",
            sf.row, fr.solution.note
        );
        let q = &run.inputs.kinematics.q[sf.row];
        update_positions(model, &mut d, q);
        let mut a = DMatrix::zeros(n, run.actuators.len());
        for (j, &act) in run.actuators.iter().enumerate() {
            actuator_columns(model, &d, q, &[act], &mut scratch, &mut column);
            a.set_column(j, &(column.column(0) * fr.max_force[j]));
        }
        let x = DVector::from_column_slice(&fr.activation);
        let tau = DVector::from_column_slice(&fr.tau_required);
        let scale = tau.amax().max(1.0);
        w_primal = w_primal.max((&a * &x - &tau).amax() / scale);
        for (j, &act) in run.actuators.iter().enumerate() {
            let [lo, hi] = model.forces[act].control_range;
            assert!(
                lo <= x[j] && x[j] <= hi,
                "row {}: {} outside its bounds",
                sf.row,
                x[j]
            );
        }
        let free: Vec<usize> = (0..x.len())
            .filter(|&j| fr.solution.bound[j] == Bound::Free)
            .collect();
        at_bounds += x.len() - free.len();
        let a_free_t = a.select_columns(free.iter()).transpose();
        let x_free = DVector::from_iterator(free.len(), free.iter().map(|&j| x[j]));
        let y = a_free_t
            .clone()
            .svd(true, true)
            .solve(&x_free, 1e-14)
            .unwrap();
        w_stationarity = w_stationarity.max((&a_free_t * &y - &x_free).amax());
        let v = a.transpose() * &y;
        for (j, &act) in run.actuators.iter().enumerate() {
            let [lo, hi] = model.forces[act].control_range;
            match fr.solution.bound[j] {
                Bound::Lower => min_multiplier = min_multiplier.min(2.0 * (lo - v[j])),
                Bound::Upper => min_multiplier = min_multiplier.min(2.0 * (v[j] - hi)),
                Bound::Free => {}
            }
        }
    }
    println!(
        "gait10dof18musc, {frames} frames: A·x − τ {w_primal:.1e} of scale, stationarity {w_stationarity:.1e}, \
         smallest bound multiplier {min_multiplier:.1e} over {at_bounds} actuator-frames at a bound"
    );
    assert!(w_primal <= 1e-9, "{w_primal:e}");
    assert!(w_stationarity <= 1e-9, "{w_stationarity:e}");
    assert!(min_multiplier >= -1e-9, "{min_multiplier:e}");

    // Beyond OpenSim's default: the activation exponent 3 (Σ|x|³, power cones and the
    // verified Newton finish), every frame verified, its equations of motion met, and each
    // solution optimal for its own objective against the other (both are feasible).
    let cubed = solve_with_exponent(read(&args).unwrap(), args.from, args.to, &[], 3.0).unwrap();
    let verified = cubed
        .frames
        .iter()
        .filter(|f| f.frame.solution.optimal)
        .count();
    let eom = cubed
        .frames
        .iter()
        .map(|f| f.frame.eom_residual_relative())
        .fold(0.0, f64::max);
    println!("gait10dof18musc, activation exponent 3: {verified} of {frames} frames verified, EoM {eom:.1e} of scale");
    assert_eq!(verified, frames);
    assert!(eom <= 1e-9, "{eom:e}");
    for (sq, cu) in run.frames.iter().zip(&cubed.frames) {
        let sum = |x: &[f64], p: f64| x.iter().map(|v| v.abs().powf(p)).sum::<f64>();
        let (xs, xc) = (&sq.frame.activation, &cu.frame.activation);
        assert!(
            sum(xc, 3.0) <= sum(xs, 3.0) * (1.0 + 1e-12),
            "row {}",
            sq.row
        );
        assert!(
            sum(xs, 2.0) <= sum(xc, 2.0) * (1.0 + 1e-12),
            "row {}",
            sq.row
        );
        assert!((cu.frame.objective - sum(xc, 3.0)).abs() <= 1e-12 * cu.frame.objective);
    }
}

/// What cannot be computed is refused with what, where and how to proceed, never a panic:
/// another muscle class, a curve property OpenSim would refuse, an unreadable property.
#[test]
fn refusals_name_the_muscle_and_the_property() {
    use gaitdecomp::analysis::static_optimization::StaticOptimizer;
    use gaitdecomp::model::parse_osim;
    let text = std::fs::read_to_string(data("so_capacity_models/sliders.osim")).unwrap();

    let other = text
        .replacen(
            "<Millard2012EquilibriumMuscle name=\"millard_defaults\">",
            "<RigidTendonMuscle name=\"millard_defaults\">",
            1,
        )
        .replacen("</Millard2012EquilibriumMuscle>", "</RigidTendonMuscle>", 1);
    let model = parse_osim(&other).unwrap();
    let e = StaticOptimizer::new(&model).err().unwrap();
    assert_eq!(e.kind, "unsupported-muscle-class");
    assert!(
        e.message.contains("millard_defaults (RigidTendonMuscle)")
            && e.message.contains(
                "Thelen2003Muscle, Millard2012EquilibriumMuscle, DeGrooteFregly2016Muscle"
            ),
        "{}",
        e.message
    );
    assert!(e.hint.unwrap().to_string().contains("--forces"));

    let bad = text.replacen(
        "<max_eccentric_velocity_force_multiplier>1.6</max_eccentric_velocity_force_multiplier>",
        "<max_eccentric_velocity_force_multiplier>0.9</max_eccentric_velocity_force_multiplier>",
        1,
    );
    assert_ne!(bad, text);
    let model = parse_osim(&bad).unwrap();
    let e = StaticOptimizer::new(&model).err().unwrap();
    assert_eq!(e.kind, "invalid-muscle");
    assert!(
        e.message.contains("millard_undamped_rigid_custom")
            && e.message
                .contains("max_eccentric_velocity_force_multiplier must be > 1"),
        "{}",
        e.message
    );
    assert_eq!(
        e.location.as_deref(),
        Some("/forceset/millard_undamped_rigid_custom")
    );

    let unreadable = text.replacen(
        "<isometric_slope>4.0</isometric_slope>",
        "<isometric_slope>steep</isometric_slope>",
        1,
    );
    assert_ne!(unreadable, text);
    let e = parse_osim(&unreadable).err().unwrap();
    let line = text
        .lines()
        .position(|l| l.contains("<isometric_slope>4.0"))
        .unwrap() as u32
        + 1;
    assert_eq!(e.line, Some(line), "{e}");
    assert!(e.to_string().contains("isometric_slope"), "{e}");

    // A DeGroote muscle OpenSim refuses (active_force_width_scale below 1).
    let narrow = text.replacen(
        "<active_force_width_scale>1.5</active_force_width_scale>",
        "<active_force_width_scale>0.5</active_force_width_scale>",
        1,
    );
    assert_ne!(narrow, text);
    let e = StaticOptimizer::new(&parse_osim(&narrow).unwrap())
        .err()
        .unwrap();
    assert_eq!(e.kind, "invalid-muscle");
    assert!(
        e.message.contains("degroote_pennated_wide"),
        "{}",
        e.message
    );
}

/// Through the optimizer: on the slider model each coordinate has one muscle, so the solution
/// is x = τ / (R·Fmax) with R = −1 (the muscle pulls its block towards the ground origin), and
/// Fmax is the capacity of the muscle's class.
#[test]
fn slider_model_static_optimization_uses_each_class() {
    use gaitdecomp::analysis::static_optimization::StaticOptimizer;
    let model = Model::from_osim_file(&data("so_capacity_models/sliders.osim")).unwrap();
    let n = model.n_coordinates();
    let mut so = StaticOptimizer::new(&model).unwrap();
    let muscles: Vec<usize> = so.actuators().to_vec();
    assert_eq!(muscles.len(), n);
    let (mut q, u, udot) = (vec![0.0; n], vec![0.05; n], vec![-40.0; n]);
    for &i in &muscles {
        let Force::Muscle {
            parameters: p,
            path,
            ..
        } = &model.forces[i].force
        else {
            panic!()
        };
        let k = model
            .coordinates
            .iter()
            .position(|c| c.name == format!("length_{}", model.forces[i].name))
            .unwrap();
        assert!(path.function_based.is_none());
        q[k] = p.tendon_slack_length + 0.95 * p.optimal_fiber_length;
    }
    let fr = so.solve(&q, &u, &udot, &[], 0.0).unwrap();
    assert!(fr.solution.optimal, "{:?}", fr.solution.note);
    for (j, &i) in muscles.iter().enumerate() {
        let name = &model.forces[i].name;
        let (built, _) = Built::new(&model, name);
        let k = model
            .coordinates
            .iter()
            .position(|c| c.name == format!("length_{name}"))
            .unwrap();
        // The path length is |q| through the points' positions: q to rounding.
        let expected = built.capacity(q[k], u[k]);
        assert!(
            (fr.max_force[j] - expected).abs() <= 1e-12 * expected.abs(),
            "{name}: {} vs {expected}",
            fr.max_force[j]
        );
        let x = 40.0 / fr.max_force[j];
        assert!(
            (fr.activation[j] - x).abs() <= 1e-12,
            "{name}: {} vs {x}",
            fr.activation[j]
        );
    }
    assert!(fr.eom_residual_relative() <= 1e-12);

    // A DeGroote fiber of zero width at its tendon's slack length has no length: OpenSim's
    // formulas give NaN there; the frame is refused, naming the muscle.
    let k = model
        .coordinates
        .iter()
        .position(|c| c.name == "length_degroote_defaults")
        .unwrap();
    let i = model.force_index("degroote_defaults").unwrap();
    let Force::Muscle { parameters, .. } = &model.forces[i].force else {
        panic!()
    };
    q[k] = parameters.tendon_slack_length;
    let e = so.solve(&q, &u, &udot, &[], 0.25).err().unwrap();
    assert_eq!(e.kind, "muscle-capacity-undefined");
    assert!(
        e.message.contains("degroote_defaults") && e.message.contains("t = 0.25 s"),
        "{}",
        e.message
    );
}
