//! Helpers of the service tests (the `support` module of `tests/service/main.rs`): a real
//! server on an ephemeral loopback port, a real HTTP client, and requests built from the
//! built-in model (no shared data needed) or from the ../shared trial files.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::time::Duration;

use gaitdecomp::io::external_loads::ExternalLoads;
use gaitdecomp::io::storage::Storage;
use gaitdecomp::model::{parse_osim, Force, Model};
use gaitdecomp::service::models::DEFAULT_MODEL_OSIM;
use gaitdecomp::service::{Config, Server};
use serde_json::{json, Map, Value};

/// Runs the CLI binary (the library's file-reading path, which the service's answers are
/// compared with) and parses its stdout; fails the test on a non-zero exit.
pub fn cli(args: &[&str]) -> Value {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_gaitdecomp"))
        .args(args)
        .output()
        .expect("run the CLI");
    assert!(
        out.status.success(),
        "CLI failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("CLI JSON")
}

/// A path as a CLI argument.
pub fn p(x: &Path) -> &str {
    x.to_str().unwrap()
}

/// A server on 127.0.0.1:0 with test hooks on.
pub fn start(f: impl FnOnce(&mut Config)) -> Server {
    let mut c = Config {
        listen: "127.0.0.1:0".parse().unwrap(),
        workers: 2,
        queue: 8,
        enable_test_hooks: true,
        ..Config::default()
    };
    f(&mut c);
    Server::start(c).expect("server starts")
}

pub fn client() -> reqwest::blocking::Client {
    reqwest::blocking::Client::builder()
        .timeout(Duration::from_secs(120))
        .no_proxy()
        .build()
        .unwrap()
}

/// POSTs JSON; returns (status, content-type, body as JSON).
pub fn post_json(url: &str, body: &Value) -> (u16, String, Value) {
    let r = client()
        .post(url)
        .header("content-type", "application/json")
        .body(serde_json::to_vec(body).unwrap())
        .send()
        .expect("request");
    answer(r)
}

pub fn post_raw(url: &str, content_type: &str, body: Vec<u8>) -> (u16, String, Value) {
    let r = client()
        .post(url)
        .header("content-type", content_type)
        .body(body)
        .send()
        .expect("request");
    answer(r)
}

pub fn get(url: &str) -> (u16, String, Value) {
    answer(client().get(url).send().expect("request"))
}

pub fn answer(r: reqwest::blocking::Response) -> (u16, String, Value) {
    let status = r.status().as_u16();
    let ct = r
        .headers()
        .get("content-type")
        .and_then(|v| v.to_str().ok())
        .unwrap_or("")
        .to_string();
    let text = r.text().unwrap_or_default();
    let v = serde_json::from_str(&text).unwrap_or(Value::String(text));
    (status, ct, v)
}

pub fn default_model() -> Model {
    parse_osim(DEFAULT_MODEL_OSIM).unwrap()
}

/// The OpenAPI document.
pub fn spec() -> Value {
    serde_norway::from_str(include_str!("../../openapi/openapi.yaml")).unwrap()
}

/// A spec example's value.
pub fn example(name: &str) -> Value {
    spec()["components"]["examples"][name]["value"].clone()
}

/// Whole-body weight (N) of the built-in model.
pub fn body_weight(m: &Model) -> f64 {
    m.total_mass() * -m.gravity.y
}

/// A standing trial on the built-in model: `n` frames at 100 Hz, the default pose with a small
/// sway, half the body weight under each foot, every muscle at `muscle_force` N.
pub fn standing_request(n: usize, muscle_force: Option<f64>) -> Value {
    let m = default_model();
    let time: Vec<f64> = (0..n).map(|i| i as f64 * 0.01).collect();
    let mut q = Map::new();
    let mut u = Map::new();
    let mut a = Map::new();
    for (k, c) in m.coordinates.iter().enumerate() {
        // a gentle sway of the angles (rad): q = A sin(w t), u = A w cos, a = -A w^2 sin
        let amp = if c.is_rotational {
            0.002 * (1 + k % 3) as f64
        } else {
            0.0
        };
        let w = 2.0;
        q.insert(
            c.name.clone(),
            json!(time
                .iter()
                .map(|t| c.default_value + amp * (w * t).sin())
                .collect::<Vec<_>>()),
        );
        u.insert(
            c.name.clone(),
            json!(time
                .iter()
                .map(|t| amp * w * (w * t).cos())
                .collect::<Vec<_>>()),
        );
        a.insert(
            c.name.clone(),
            json!(time
                .iter()
                .map(|t| -amp * w * w * (w * t).sin())
                .collect::<Vec<_>>()),
        );
    }
    let ng = n + 4;
    let tg: Vec<f64> = (0..ng).map(|i| i as f64 * 0.01 - 0.02).collect();
    let half = body_weight(&m) / 2.0;
    let foot = |name: &str, body: &str, z: f64| {
        json!({
            "name": name, "applied_to_body": body,
            "force_expressed_in_body": "ground", "point_expressed_in_body": "ground",
            "force_N": {"x": vec![0.0; ng], "y": vec![half; ng], "z": vec![0.0; ng]},
            "point_m": {"x": vec![-0.0467; ng], "y": vec![0.0; ng], "z": vec![z; ng]},
            "torque_Nm": {"x": vec![0.0; ng], "y": vec![0.0; ng], "z": vec![0.0; ng]},
        })
    };
    let mut req = json!({
        "model": {"id": "gaitdecomp-default-23dof"},
        "kinematics": {"time_s": time, "angle_unit": "rad", "coordinates": q, "speeds": u, "accelerations": a},
        "external_loads": {"time_s": tg, "forces": [foot("right", "calcn_r", 0.0865), foot("left", "calcn_l", -0.0865)]},
        "contact": {"model": "rolling"},
        "side": "r",
    });
    if let Some(f) = muscle_force {
        let mut forces = Map::new();
        for fe in &m.forces {
            if fe.applies_force && fe.force.is_actuator() {
                let v = match fe.force {
                    Force::Muscle { .. } => f,
                    _ => 0.0,
                };
                forces.insert(fe.name.clone(), json!(vec![v; n]));
            }
        }
        req["actuator_forces"] =
            json!({"time_s": req["kinematics"]["time_s"].clone(), "forces_N": forces});
    }
    req
}

fn f64s(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// Writes a storage file (`{}` prints the shortest text that reads back to the same f64).
pub fn write_sto(
    path: &Path,
    name: &str,
    in_degrees: bool,
    time: &[f64],
    cols: &[(String, Vec<f64>)],
) {
    let mut s = format!(
        "{name}\nversion=1\nnRows={}\nnColumns={}\ninDegrees={}\nendheader\ntime",
        time.len(),
        cols.len() + 1,
        if in_degrees { "yes" } else { "no" }
    );
    for (l, _) in cols {
        s.push('\t');
        s.push_str(l);
    }
    s.push('\n');
    for (r, t) in time.iter().enumerate() {
        s.push_str(&format!("{t}"));
        for (_, c) in cols {
            s.push_str(&format!("\t{}", c[r]));
        }
        s.push('\n');
    }
    std::fs::write(path, s).unwrap();
}

/// The files of a JSON request (as a lab would have them), in `dir`.
#[derive(Debug, Clone)]
pub struct TrialFiles {
    pub dir: PathBuf,
    pub model: PathBuf,
    pub q: PathBuf,
    pub u: PathBuf,
    pub udot: PathBuf,
    pub forces: Option<PathBuf>,
    pub grf_xml: PathBuf,
    pub grf_mot: PathBuf,
}

impl TrialFiles {
    /// A trial of `../shared/opensim` by its CMC-style file names: `<prefix>_Kinematics_{q,u,dudt}.sto`,
    /// `<prefix>_Actuation_force.sto`, `<grf>.xml` and `<grf>.mot` in `trials/<trial>`, the model in
    /// `models/<model>`.
    pub fn shared(shared: &Path, trial: &str, model: &str, prefix: &str, grf: &str) -> TrialFiles {
        let t = shared.join("opensim/trials").join(trial);
        TrialFiles {
            dir: t.clone(),
            model: shared.join("opensim/models").join(model),
            q: t.join(format!("{prefix}_Kinematics_q.sto")),
            u: t.join(format!("{prefix}_Kinematics_u.sto")),
            udot: t.join(format!("{prefix}_Kinematics_dudt.sto")),
            forces: Some(t.join(format!("{prefix}_Actuation_force.sto"))),
            grf_xml: t.join(format!("{grf}.xml")),
            grf_mot: t.join(format!("{grf}.mot")),
        }
    }

    /// The same without speeds and accelerations (empty paths): derived from q.
    pub fn without_rates(&self) -> TrialFiles {
        TrialFiles {
            u: PathBuf::new(),
            udot: PathBuf::new(),
            ..self.clone()
        }
    }

    /// The same without actuator forces.
    pub fn without_forces(&self) -> TrialFiles {
        TrialFiles {
            forces: None,
            ..self.clone()
        }
    }
}

pub fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gaitdecomp-service-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Writes the data of a JSON request (built-in model) as .sto/.mot/.xml files.
pub fn write_trial_files(req: &Value, dir: &Path) -> TrialFiles {
    let k = &req["kinematics"];
    let time = f64s(&k["time_s"]);
    let deg = k["angle_unit"] == "deg";
    let table = |m: &Value| -> Vec<(String, Vec<f64>)> {
        m.as_object()
            .unwrap()
            .iter()
            .map(|(n, v)| (n.clone(), f64s(v)))
            .collect()
    };
    let model = dir.join("model.osim");
    std::fs::write(&model, DEFAULT_MODEL_OSIM).unwrap();
    let q = dir.join("q.sto");
    let u = dir.join("u.sto");
    let udot = dir.join("dudt.sto");
    write_sto(&q, "q", deg, &time, &table(&k["coordinates"]));
    write_sto(&u, "u", deg, &time, &table(&k["speeds"]));
    write_sto(&udot, "dudt", deg, &time, &table(&k["accelerations"]));
    let forces = req.get("actuator_forces").map(|f| {
        let p = dir.join("forces.sto");
        write_sto(
            &p,
            "forces",
            false,
            &f64s(&f["time_s"]),
            &table(&f["forces_N"]),
        );
        p
    });
    let e = &req["external_loads"];
    let mut cols = Vec::new();
    let mut xml = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n<OpenSimDocument Version=\"40000\"><ExternalLoads name=\"loads\"><objects>\n");
    for (i, f) in e["forces"].as_array().unwrap().iter().enumerate() {
        xml.push_str(&format!(
            "<ExternalForce name=\"{}\"><applied_to_body>{}</applied_to_body><force_expressed_in_body>{}</force_expressed_in_body><point_expressed_in_body>{}</point_expressed_in_body>",
            f["name"].as_str().unwrap(),
            f["applied_to_body"].as_str().unwrap(),
            f["force_expressed_in_body"].as_str().unwrap_or("ground"),
            f["point_expressed_in_body"].as_str().unwrap_or("ground")
        ));
        for (field, id, tag) in [
            ("force_N", format!("f{i}_v"), "force_identifier"),
            ("point_m", format!("f{i}_p"), "point_identifier"),
            ("torque_Nm", format!("f{i}_t"), "torque_identifier"),
        ] {
            if let Some(xyz) = f.get(field) {
                for c in ["x", "y", "z"] {
                    cols.push((format!("{id}{c}"), f64s(&xyz[c])));
                }
                xml.push_str(&format!("<{tag}>{id}</{tag}>"));
            }
        }
        xml.push_str("</ExternalForce>\n");
    }
    xml.push_str("</objects><datafile>grf.mot</datafile></ExternalLoads></OpenSimDocument>\n");
    let grf_xml = dir.join("grf.xml");
    let grf_mot = dir.join("grf.mot");
    std::fs::write(&grf_xml, xml).unwrap();
    write_sto(&grf_mot, "grf", false, &f64s(&e["time_s"]), &cols);
    TrialFiles {
        dir: dir.to_path_buf(),
        model,
        q,
        u,
        udot,
        forces,
        grf_xml,
        grf_mot,
    }
}

/// A result without the parts that say who/how it was called (computed_by, warnings).
pub fn numbers(v: &Value) -> Value {
    let mut v = v.clone();
    if let Value::Object(m) = &mut v {
        m.remove("computed_by");
        m.remove("warnings");
    }
    v
}

/// The JSON request of a ../shared trial, converted from its files (rotational columns in
/// degrees, as the CMC files hold them whatever their header says).
pub fn shared_trial_request(
    model: &Path,
    actuators: Option<&Path>,
    q: &Path,
    u: &Path,
    udot: &Path,
    forces: &Path,
    grf: &Path,
) -> (Value, Model) {
    let osim = std::fs::read_to_string(model).unwrap();
    let mut m = parse_osim(&osim).unwrap();
    let act = actuators.map(|a| std::fs::read_to_string(a).unwrap());
    if let Some(a) = &act {
        gaitdecomp::model::add_actuator_file(&mut m, a).unwrap();
    }
    let series = |p: &Path| -> (Vec<f64>, Map<String, Value>) {
        let s = Storage::read(p).unwrap();
        let mut map = Map::new();
        for (i, l) in s.labels.iter().enumerate() {
            if m.coordinate_index(l).is_some() {
                map.insert(l.clone(), json!(s.column_at(i)));
            }
        }
        (s.time.clone(), map)
    };
    let (time, qm) = series(q);
    let (_, um) = series(u);
    let (_, am) = series(udot);
    let fs = Storage::read(forces).unwrap();
    let mut fm = Map::new();
    for (i, l) in fs.labels.iter().enumerate() {
        fm.insert(l.clone(), json!(fs.column_at(i)));
    }
    let loads = ExternalLoads::read(grf).unwrap();
    let mut forces_json = Vec::new();
    for (i, spec) in loads.forces.iter().enumerate() {
        let c = loads.columns(i);
        let xyz = |cols: Option<[usize; 3]>| {
            cols.map(|c| json!({"x": loads.data.column_at(c[0]), "y": loads.data.column_at(c[1]), "z": loads.data.column_at(c[2])}))
        };
        let mut f = json!({
            "name": spec.name, "applied_to_body": spec.applied_to_body,
            "force_expressed_in_body": spec.force_expressed_in_body,
            "point_expressed_in_body": spec.point_expressed_in_body,
        });
        if let Some(v) = xyz(c.force) {
            f["force_N"] = v;
        }
        if let Some(v) = xyz(c.point) {
            f["point_m"] = v;
        }
        if let Some(v) = xyz(c.torque) {
            f["torque_Nm"] = v;
        }
        forces_json.push(f);
    }
    let mut model_ref = json!({"osim": osim});
    if let Some(a) = act {
        model_ref["actuators_xml"] = json!(a);
    }
    let req = json!({
        "model": model_ref,
        "kinematics": {"time_s": time, "angle_unit": "deg", "coordinates": qm, "speeds": um, "accelerations": am},
        "actuator_forces": {"time_s": fs.time, "forces_N": fm},
        "external_loads": {"time_s": loads.data.time, "forces": forces_json},
    });
    (req, m)
}

/// Resident set size of this process (kB), from /proc/self/status.
pub fn rss_kb() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    s.lines()
        .find(|l| l.starts_with("VmRSS:"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|v| v.parse().ok())
}
