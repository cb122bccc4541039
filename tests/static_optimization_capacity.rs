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
//! Tolerances: capacities 1e-10 relative to max(1 N, F_iso), curves 1e-12 absolute; observed:
//! identical bit for bit, curves and capacities (the printed line, `cargo test --release --test
//! static_optimization_capacity -- --nocapture`). Through our own path geometry the capacities
//! are within 1e-9 of F_iso (observed ~1e-13).

use std::path::PathBuf;

use gaitdecomp::analysis::static_optimization::{DeGrooteMuscle, MillardMuscle};
use gaitdecomp::dynamics::{update_positions, update_velocities, Data};
use gaitdecomp::geometry::{path_geometry, PathScratch};
use gaitdecomp::model::{Force, Model};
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
    Millard(MillardMuscle),
    DeGroote(DeGrooteMuscle),
}

impl Built {
    fn new(model: &Model, name: &str) -> (Built, f64) {
        let e = &model.forces[model.force_index(name).unwrap()];
        let Force::Muscle { parameters, .. } = &e.force else {
            panic!("{name} is not a muscle")
        };
        let built = match (&parameters.millard, &parameters.degroote) {
            (Some(c), _) => {
                Built::Millard(MillardMuscle::new(parameters, c, e.control_range[0]).unwrap())
            }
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
