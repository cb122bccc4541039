//! The model registry: the built-in default model and the models of `--models-dir`, loaded
//! once at start, read-only; and the description of a model (`inspect`).

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

use serde_json::{json, Value};

use crate::analysis::groups::{anatomical_group, base_name, GroupOverrides, Side};
use crate::model::{parse_osim, Force, Model};
use crate::Error;

/// Id of the built-in model.
pub const DEFAULT_MODEL_ID: &str = "gaitdecomp-default-23dof";
/// The built-in model's text.
pub const DEFAULT_MODEL_OSIM: &str =
    include_str!("../../fixtures/models/gaitdecomp_default_23dof.osim");

/// A model ready to use.
#[derive(Debug, Clone)]
pub struct ModelEntry {
    pub id: String,
    /// `built-in` or the file it was read from.
    pub source: String,
    pub model: Arc<Model>,
    /// Bytes of the .osim text (+ actuator file).
    pub size_bytes: usize,
}

/// Every model the service offers, by id.
#[derive(Debug, Clone, Default)]
pub struct Registry {
    pub models: BTreeMap<String, ModelEntry>,
}

impl Registry {
    /// The built-in model and, if given, every `<id>.osim` of `dir` (with `<id>.actuators.xml`
    /// added when present). A model that does not load stops the start with its error.
    pub fn load(dir: Option<&Path>) -> Result<Registry, String> {
        let mut r = Registry::default();
        let m = parse_osim(DEFAULT_MODEL_OSIM).map_err(|e| format!("built-in model: {e}"))?;
        r.models.insert(
            DEFAULT_MODEL_ID.into(),
            ModelEntry {
                id: DEFAULT_MODEL_ID.into(),
                source: "built-in".into(),
                model: Arc::new(m),
                size_bytes: DEFAULT_MODEL_OSIM.len(),
            },
        );
        let Some(dir) = dir else { return Ok(r) };
        let entries =
            std::fs::read_dir(dir).map_err(|e| format!("--models-dir {}: {e}", dir.display()))?;
        let mut paths: Vec<_> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "osim"))
            .collect();
        paths.sort();
        for p in paths {
            let id = p
                .file_stem()
                .and_then(|s| s.to_str())
                .unwrap_or_default()
                .to_string();
            if !valid_id(&id) {
                return Err(format!(
                    "{}: model ids are letters, digits, '-', '_' and '.' (rename the file)",
                    p.display()
                ));
            }
            if r.models.contains_key(&id) {
                return Err(format!("{}: id '{id}' is taken", p.display()));
            }
            let text = std::fs::read_to_string(&p).map_err(|e| format!("{}: {e}", p.display()))?;
            let mut size = text.len();
            let mut m = parse_osim(&text).map_err(|e| format!("{}: {e}", p.display()))?;
            let act = p.with_extension("actuators.xml");
            if act.is_file() {
                let a =
                    std::fs::read_to_string(&act).map_err(|e| format!("{}: {e}", act.display()))?;
                size += a.len();
                let source = act.display().to_string();
                crate::commands::add_actuators(&mut m, &a, &id, &source)
                    .map_err(|e| e.to_string())?;
            }
            r.models.insert(
                id.clone(),
                ModelEntry {
                    id,
                    source: p.display().to_string(),
                    model: Arc::new(m),
                    size_bytes: size,
                },
            );
        }
        Ok(r)
    }

    pub fn get(&self, id: &str) -> Option<&ModelEntry> {
        self.models.get(id)
    }

    pub fn ids(&self) -> Vec<String> {
        self.models.keys().cloned().collect()
    }
}

fn valid_id(id: &str) -> bool {
    !id.is_empty()
        && id.len() <= 128
        && id
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_' || c == '.')
}

/// Parses an inline model (and actuator file) sent in a request.
pub fn parse_inline(osim: &str, actuators: Option<&str>) -> Result<Model, Error> {
    let mut m = parse_osim(osim).map_err(|e| Error::model("model", e))?;
    if let Some(a) = actuators {
        crate::commands::add_actuators(&mut m, a, "model", "actuators")?;
    }
    Ok(m)
}

/// A short summary of a model (the list of `GET /v1/models`).
pub fn summary(entry: &ModelEntry) -> Value {
    let m = &entry.model;
    json!({
        "id": entry.id,
        "name": m.name,
        "source": entry.source,
        "n_coordinates": m.n_coordinates(),
        "n_bodies": m.bodies.len() - 1,
        "n_muscles": m.forces.iter().filter(|f| matches!(f.force, Force::Muscle { .. })).count(),
        "total_mass_kg": m.total_mass(),
    })
}

/// What the service understands of a model: coordinates, bodies, muscles with their groups
/// and sides, other forces, and what was ignored.
pub fn describe(m: &Model, id: Option<&str>) -> Value {
    let overrides = GroupOverrides::default();
    let coordinates: Vec<Value> = m
        .coordinates
        .iter()
        .map(|c| {
            let rot = c.is_rotational;
            let conv = |x: f64| if rot { x.to_degrees() } else { x };
            json!({
                "name": c.name,
                "joint": m.joints[c.joint].name,
                "type": if rot { "rotational" } else { "translational" },
                "unit": if rot { "rad" } else { "m" },
                "range": c.range,
                "range_deg_or_m": [conv(c.range[0]), conv(c.range[1])],
                "default_value": c.default_value,
                "locked": c.locked,
                "clamped": c.clamped,
            })
        })
        .collect();
    let bodies: Vec<Value> = m
        .bodies
        .iter()
        .skip(1)
        .map(|b| {
            json!({
                "name": b.name,
                "mass_kg": b.mass,
                "mass_center_m": [b.mass_center.x, b.mass_center.y, b.mass_center.z],
                "joint": b.joint.map(|j| m.joints[j].name.clone()),
            })
        })
        .collect();
    let joints: Vec<Value> = m
        .joints
        .iter()
        .map(|j| {
            json!({
                "name": j.name, "class": j.kind,
                "parent": m.bodies[j.parent_body].name, "child": m.bodies[j.child_body].name,
                "coordinates": j.coordinates.iter().map(|&k| m.coordinates[k].name.clone()).collect::<Vec<_>>(),
            })
        })
        .collect();
    let mut muscles = Vec::new();
    let mut others = Vec::new();
    for f in &m.forces {
        match &f.force {
            Force::Muscle { optimal_force, .. } | Force::PathActuator { optimal_force, .. } => {
                let base = base_name(&f.name);
                muscles.push(json!({
                    "name": f.name,
                    "class": f.class,
                    "max_isometric_force_N": optimal_force,
                    "side": Side::of(&f.name).map(|s| s.letter()),
                    "base_name": base,
                    "anatomical_group": anatomical_group(base, &overrides),
                    "applies_force": f.applies_force,
                }));
            }
            other => others.push(json!({
                "name": f.name,
                "class": f.class,
                "actuator": other.is_actuator(),
                "optimal_force": other.optimal_force(),
                "applies_force": f.applies_force,
            })),
        }
    }
    json!({
        "id": id,
        "name": m.name,
        "gravity_m_per_s2": [m.gravity.x, m.gravity.y, m.gravity.z],
        "total_mass_kg": m.total_mass(),
        "coordinates": coordinates,
        "bodies": bodies,
        "joints": joints,
        "muscles": muscles,
        "other_forces": others,
        "ignored": m.warnings,
        "supported": true,
    })
}
