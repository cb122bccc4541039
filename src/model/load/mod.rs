//! Reading an OpenSim 4.x `.osim` document (and CMC/RRA actuator ForceSet files) into a [`Model`].
//!
//! The reader is strict: every mechanical element is either understood exactly or refused with
//! an error naming the element, its name and line. Non-mechanical parts (markers, geometry,
//! controllers, probes) are ignored and listed in `Model::warnings`.

use std::collections::HashMap;

use nalgebra::{Matrix3, Vector3};
use roxmltree::{Document, Node};

use crate::model::error::{ModelError, ModelErrorKind};
use crate::model::types::{Body, ForceElement, Model, Transform};
use crate::model::wrap::WrapObject;
use crate::model::xml;
use frames::{FrameInfo, PendingFrame, BODY_ELEMENTS};

use ModelErrorKind::{Invalid, Unsupported};

mod constraints;
mod forces;
mod frames;
mod joints;
mod paths;

/// Oldest document version whose layout this reader understands (OpenSim 4.0).
const MIN_VERSION: u32 = 40000;

/// Parses an `.osim` document.
pub fn parse_osim(text: &str) -> Result<Model, ModelError> {
    let doc = parse_document(text)?;
    let root = doc.root_element();
    check_root(root)?;
    let model_node = xml::child(root, "Model").ok_or_else(|| {
        ModelError::at(
            ModelErrorKind::Xml,
            root,
            "no <Model> element in the document",
        )
        .with_hint("an .osim file holds <OpenSimDocument><Model>…</Model></OpenSimDocument>")
    })?;
    Loader::default().load(model_node)
}

/// Adds the actuators of a CMC/RRA actuator file (an OpenSim `<ForceSet>` document) to a model,
/// as OpenSim's tools do (`<force_set_files>` with `replace_force_set = false`).
pub fn add_actuator_file(model: &mut Model, text: &str) -> Result<(), ModelError> {
    let doc = parse_document(text)?;
    let root = doc.root_element();
    if root.tag_name().name() != "OpenSimDocument" {
        return Err(ModelError::at(
            ModelErrorKind::Xml,
            root,
            "not an OpenSim document",
        ));
    }
    let set = xml::child(root, "ForceSet").ok_or_else(|| {
        ModelError::at(
            ModelErrorKind::Xml,
            root,
            "no <ForceSet> element in the actuator file",
        )
    })?;
    let defaults = read_defaults(set);
    let loader = Loader::for_existing(model);
    let mut added = Vec::new();
    if let Some(objects) = xml::child(set, "objects") {
        for node in xml::elements(objects) {
            if let Some(f) = loader.force(node, &defaults)? {
                if model.force_index(&f.name).is_some()
                    || added.iter().any(|a: &ForceElement| a.name == f.name)
                {
                    return Err(ModelError::at(
                        Invalid,
                        node,
                        format!("a force named '{}' is already in the model", f.name),
                    ));
                }
                added.push(ForceElement {
                    from_actuator_file: true,
                    ..f
                });
            }
        }
    }
    model.forces.extend(added);
    Ok(())
}

fn parse_document(text: &str) -> Result<Document<'_>, ModelError> {
    let opts = roxmltree::ParsingOptions {
        allow_dtd: false,
        nodes_limit: 10_000_000,
        ..Default::default()
    };
    Document::parse_with_options(text, opts).map_err(|e| {
        let pos = e.pos();
        ModelError {
            kind: ModelErrorKind::Xml,
            message: format!("malformed XML: {e}"),
            element: None,
            name: None,
            line: Some(pos.row),
            hint: None,
        }
    })
}

fn check_root(root: Node) -> Result<(), ModelError> {
    if root.tag_name().name() != "OpenSimDocument" {
        return Err(ModelError::at(
            ModelErrorKind::Xml,
            root,
            format!(
                "root element is <{}>, not <OpenSimDocument>",
                root.tag_name().name()
            ),
        ));
    }
    let version = root.attribute("Version").unwrap_or("");
    match version.trim().parse::<u32>() {
        Ok(v) if v >= MIN_VERSION => Ok(()),
        Ok(v) => Err(ModelError::at(
            Unsupported,
            root,
            format!("document Version=\"{v}\" is older than OpenSim 4.0 ({MIN_VERSION})"),
        )
        .with_hint("open and save the model once in OpenSim 4.x to upgrade it")),
        Err(_) => Err(ModelError::at(
            ModelErrorKind::Xml,
            root,
            format!("Version attribute '{version}' is not a number"),
        )),
    }
}

/// `<defaults>` of a set: class name → default object element.
fn read_defaults<'a, 'i>(set: Node<'a, 'i>) -> HashMap<String, Node<'a, 'i>> {
    let mut map = HashMap::new();
    if let Some(d) = xml::child(set, "defaults") {
        for n in xml::elements(d) {
            map.insert(n.tag_name().name().to_string(), n);
        }
    }
    map
}

/// Elements of `<Model>` that are read (or refused when they hold what is not supported).
const MODEL_ELEMENTS: &[&str] = &[
    "Ground",
    "BodySet",
    "JointSet",
    "ConstraintSet",
    "ForceSet",
    "ComponentSet",
    "ContactGeometrySet",
    "MarkerSet",
    "ProbeSet",
    "ControllerSet",
    "gravity",
    "credits",
    "publications",
    "length_units",
    "force_units",
];

/// Elements of `<Model>` known not to change the mechanics: ignored, with a warning.
const MODEL_IGNORED: &[(&str, &str)] = &[
    (
        "defaults",
        "default objects for OpenSim's tools, e.g. ControlLinear; not part of the mechanics",
    ),
    ("ModelVisualPreferences", "display settings"),
    (
        "assembly_accuracy",
        "assembly setting; kinematics are taken as given",
    ),
    ("validateForceSet", "OpenSim 3.x setting"),
];

/// Elements of an OpenSim `Set` (`<BodySet>`).
const SET_ELEMENTS: &[&str] = &["objects", "groups"];

#[derive(Default)]
struct Loader {
    bodies: Vec<Body>,
    /// Full component path (e.g. "/bodyset/femur_r", "/jointset/knee_r/femur_r_offset") → frame.
    frames: HashMap<String, FrameInfo>,
    /// Coordinate name → global index (CoordinateSet order).
    coordinate_index: HashMap<String, usize>,
    wrap_objects: Vec<WrapObject>,
    warnings: Vec<String>,
}

impl Loader {
    fn for_existing(model: &Model) -> Loader {
        let mut l = Loader {
            bodies: model.bodies.clone(),
            ..Loader::default()
        };
        for (i, b) in model.bodies.iter().enumerate() {
            let path = if i == 0 {
                "/ground".to_string()
            } else {
                format!("/bodyset/{}", b.name)
            };
            l.frames.insert(
                path,
                FrameInfo {
                    body: i,
                    in_body: Transform::identity(),
                },
            );
        }
        for (i, c) in model.coordinates.iter().enumerate() {
            l.coordinate_index.insert(c.name.clone(), i);
        }
        l
    }

    fn load(mut self, m: Node) -> Result<Model, ModelError> {
        self.check_model_elements(m)?;
        let name = xml::name(m).to_string();
        let gravity = xml::child_vec3_or(m, "gravity", Vector3::new(0.0, -9.80665, 0.0))?;

        // Ground and bodies.
        let ground_name = xml::child(m, "Ground").map(|g| xml::name(g).to_string());
        self.bodies.push(Body {
            name: ground_name.unwrap_or_else(|| "ground".to_string()),
            mass: 0.0,
            mass_center: Vector3::zeros(),
            inertia: Matrix3::zeros(),
            joint: None,
        });
        self.frames.insert(
            "/ground".into(),
            FrameInfo {
                body: 0,
                in_body: Transform::identity(),
            },
        );
        let mut pending: Vec<PendingFrame> = Vec::new();
        if let Some(g) = xml::child(m, "Ground") {
            self.collect_component_frames(g, "/ground", &mut pending)?;
            self.wrap_object_set(g, 0)?;
        }
        if let Some(set) = xml::child(m, "BodySet") {
            for b in set_objects(set) {
                self.body(b, &mut pending)?;
            }
        }

        // Joints: their offset frames first (joints reference them), then the joints.
        let joint_nodes: Vec<Node> = xml::child(m, "JointSet")
            .map(set_objects)
            .unwrap_or_default();
        for (i, j) in joint_nodes.iter().enumerate() {
            let name = xml::name(*j);
            if let Some(first) = joint_nodes[..i].iter().find(|o| xml::name(**o) == name) {
                return Err(ModelError::at(
                    Invalid,
                    *j,
                    format!(
                        "joint name '{name}' is used twice (also at line {})",
                        first.document().text_pos_at(first.range().start).row
                    ),
                )
                .with_hint("joints need distinct names: frames and paths name them"));
            }
        }
        for j in &joint_nodes {
            let jpath = format!("/jointset/{}", xml::name(*j));
            if let Some(frames) = xml::child(*j, "frames") {
                for f in xml::elements(frames) {
                    self.push_offset_frame(f, &jpath, &mut pending)?;
                }
            }
        }
        if let Some(cs) = xml::child(m, "ComponentSet") {
            for c in set_objects(cs) {
                if c.tag_name().name() == "PhysicalOffsetFrame" {
                    self.push_offset_frame(c, "/componentset", &mut pending)?;
                } else {
                    return Err(ModelError::at(
                        Unsupported,
                        c,
                        format!(
                            "component <{}> in the ComponentSet is not supported",
                            c.tag_name().name()
                        ),
                    ));
                }
            }
        }
        self.resolve_frames(pending)?;

        let mut joints = Vec::new();
        let mut coordinates = Vec::new();
        for (file_index, j) in joint_nodes.iter().enumerate() {
            let (joint, coords) = self.joint(*j, file_index, coordinates.len())?;
            for c in &coords {
                if self.coordinate_index.contains_key(&c.name) {
                    return Err(ModelError::at(
                        Invalid,
                        *j,
                        format!("coordinate '{}' is defined twice", c.name),
                    ));
                }
                self.coordinate_index
                    .insert(c.name.clone(), coordinates.len());
                coordinates.push(c.clone());
            }
            joints.push(joint);
        }
        let joints = self.order_joints(m, joints, &mut coordinates)?;

        // Sets that must be empty for the model to be the one we compute.
        let couplers = match xml::child(m, "ConstraintSet") {
            Some(set) => set_objects(set)
                .into_iter()
                .map(|c| self.constraint(c, &coordinates))
                .collect::<Result<Vec<_>, _>>()?,
            None => Vec::new(),
        };
        refuse_nonempty(
            m,
            "ContactGeometrySet",
            "contact geometry is not supported yet",
        )?;
        self.ignore_nonempty(m, "MarkerSet", "markers");
        self.ignore_nonempty(m, "ProbeSet", "probes");
        self.ignore_nonempty(
            m,
            "ControllerSet",
            "controllers (the analyses take actuator forces as given)",
        );

        let mut forces = Vec::new();
        if let Some(fs) = xml::child(m, "ForceSet") {
            let defaults = read_defaults(fs);
            for f in set_objects(fs) {
                if let Some(fe) = self.force(f, &defaults)? {
                    if forces.iter().any(|e: &ForceElement| e.name == fe.name) {
                        return Err(ModelError::at(
                            Invalid,
                            f,
                            format!("force name '{}' is used twice", fe.name),
                        ));
                    }
                    forces.push(fe);
                }
            }
        }

        Ok(Model {
            name,
            gravity,
            bodies: self.bodies,
            joints,
            coordinates,
            forces,
            couplers,
            wrap_objects: self.wrap_objects,
            warnings: self.warnings,
        })
    }

    /// Refuses the elements of `<Model>`, `<BodySet>` and each `<Body>` that are not known (an
    /// unknown element may change the mechanics); known elements that do not are accepted
    /// (display and bibliographic ones with a warning).
    fn check_model_elements(&mut self, m: Node) -> Result<(), ModelError> {
        let unknown = |n: Node, owner: &str, known: &[&str]| {
            ModelError::at(
                Unsupported,
                n,
                format!(
                    "unknown element <{}> in <{owner}>: it may change the mechanics, so it is not \
                     ignored",
                    n.tag_name().name()
                ),
            )
            .with_hint(format!(
                "remove it, or check its spelling; known elements of <{owner}>: {}",
                known.join(", ")
            ))
        };
        for c in xml::elements(m) {
            let tag = c.tag_name().name();
            if MODEL_ELEMENTS.contains(&tag) {
                let allowed: &[&str] = match tag {
                    "length_units" => &["meters", "meter", "m"],
                    "force_units" => &["N", "newtons", "newton"],
                    _ => &[],
                };
                let v = xml::text(c);
                if !allowed.is_empty() && !v.is_empty() && !allowed.contains(&v) {
                    return Err(ModelError::at(
                        Unsupported,
                        c,
                        format!("<{tag}> is '{v}': only SI units are supported"),
                    )
                    .with_hint(format!("the model must be in SI ({})", allowed[0])));
                }
                continue;
            }
            if let Some((_, what)) = MODEL_IGNORED.iter().find(|(t, _)| *t == tag) {
                self.warnings.push(format!("ignored <{tag}> ({what})"));
                continue;
            }
            let known: Vec<&str> = MODEL_ELEMENTS
                .iter()
                .copied()
                .chain(MODEL_IGNORED.iter().map(|(t, _)| *t))
                .collect();
            return Err(unknown(c, "Model", &known));
        }
        if let Some(set) = xml::child(m, "BodySet") {
            for c in xml::elements(set) {
                if !SET_ELEMENTS.contains(&c.tag_name().name()) {
                    return Err(unknown(c, "BodySet", SET_ELEMENTS));
                }
            }
            for b in set_objects(set) {
                if b.tag_name().name() != "Body" {
                    continue; // refused by `body`, with its own message
                }
                for c in xml::elements(b) {
                    if !BODY_ELEMENTS.contains(&c.tag_name().name()) {
                        return Err(unknown(c, "Body", BODY_ELEMENTS));
                    }
                }
            }
        }
        Ok(())
    }

    fn ignore_nonempty(&mut self, m: Node, set: &str, what: &str) {
        if let Some(s) = xml::child(m, set) {
            let n = set_objects(s).len();
            if n > 0 {
                self.warnings.push(format!("ignored {n} {what} ({set})"));
            }
        }
    }
}

fn refuse_nonempty(m: Node, set: &str, why: &str) -> Result<(), ModelError> {
    if let Some(s) = xml::child(m, set) {
        if let Some(first) = set_objects(s).first() {
            return Err(ModelError::at(
                Unsupported,
                *first,
                format!("<{}>: {why}", first.tag_name().name()),
            ));
        }
    }
    Ok(())
}

/// The elements of a set's `<objects>`.
fn set_objects<'a, 'i>(set: Node<'a, 'i>) -> Vec<Node<'a, 'i>> {
    xml::child(set, "objects")
        .map(|o| xml::elements(o).collect())
        .unwrap_or_default()
}
