//! Reading an OpenSim 4.x `.osim` document (and CMC/RRA actuator ForceSet files) into a [`Model`].
//!
//! The reader is strict: every mechanical element is either understood exactly or refused with
//! an error naming the element, its name and line. Non-mechanical parts (markers, geometry,
//! controllers, probes) are ignored and listed in `Model::warnings`.

use std::collections::HashMap;

use nalgebra::{Matrix3, Vector3};
use roxmltree::{Document, Node};

use crate::model::constraint::CoordinateCoupler;
use crate::model::error::{ModelError, ModelErrorKind};
use crate::model::force::{DeGrooteCurves, Force, MillardCurves, MuscleParameters, ThelenCurves};
use crate::model::function::Function;
use crate::model::multivariate::PathFunction;
use crate::model::path::{FunctionBasedPath, GeometryPath, PathPoint, PathPointKind};
use crate::model::types::{
    Body, Coordinate, ForceElement, Joint, Mobilizer, MobilizerAxis, Model, MotionType, Transform,
};
use crate::model::wrap::{wrap_object_from_xml, PathWrap, WrapMethod, WrapObject};
use crate::model::xml;

use ModelErrorKind::{Invalid, MissingReference, Unsupported};

/// Oldest document version whose layout this reader understands (OpenSim 4.0).
const MIN_VERSION: u32 = 40000;

/// Muscle classes of OpenSim 4.x (all are PathActuators with a GeometryPath).
const MUSCLE_CLASSES: &[&str] = &[
    "Thelen2003Muscle",
    "Millard2012EquilibriumMuscle",
    "Millard2012AccelerationMuscle",
    "DeGrooteFregly2016Muscle",
    "RigidTendonMuscle",
    "Schutte1993Muscle_Deprecated",
    "Delp1990Muscle_Deprecated",
    "McKibbenActuator",
    "Thelen2003Muscle_Deprecated",
];

/// Joint classes refused (for now) with a reason.
const UNSUPPORTED_JOINTS: &[(&str, &str)] = &[
    (
        "BallJoint",
        "its generalized speeds are angular velocities (u ≠ q̇), not supported yet",
    ),
    (
        "FreeJoint",
        "its generalized speeds are angular velocities (u ≠ q̇), not supported yet",
    ),
    ("EllipsoidJoint", "not supported yet"),
    ("ScapulothoracicJoint", "not supported yet"),
    ("ConstantCurvatureJoint", "not supported yet"),
];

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

/// A frame that path points, joints and actuators can attach to.
#[derive(Debug, Clone)]
struct FrameInfo {
    body: usize,
    /// The frame in its body's frame.
    in_body: Transform,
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

/// Elements of a `<Body>`: mass properties and frames read, display ones accepted.
const BODY_ELEMENTS: &[&str] = &[
    "mass",
    "mass_center",
    "inertia",
    "inertia_xx",
    "inertia_yy",
    "inertia_zz",
    "inertia_xy",
    "inertia_xz",
    "inertia_yz",
    "WrapObjectSet",
    "components",
    "FrameGeometry",
    "frame_geometry",
    "attached_geometry",
    "Appearance",
];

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

/// An offset frame waiting for its parent to be resolved.
struct PendingFrame<'a, 'i> {
    path: String,
    owner: String,
    node: Node<'a, 'i>,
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

    /// One element of the ConstraintSet: a CoordinateCouplerConstraint, or a precise refusal.
    fn constraint(
        &self,
        c: Node,
        coordinates: &[Coordinate],
    ) -> Result<CoordinateCoupler, ModelError> {
        let tag = c.tag_name().name();
        if tag != "CoordinateCouplerConstraint" {
            return Err(ModelError::at(
                Unsupported,
                c,
                format!("constraint type {tag} is not supported (only CoordinateCouplerConstraint is)"),
            )
            .with_hint("remove the constraint, or replace it by a CoordinateCouplerConstraint if it couples coordinates"));
        }
        let enforced = match xml::child(c, "isEnforced") {
            Some(n) => xml::bool_value(n)?,
            None => !xml::child_bool_or(c, "isDisabled", false)?,
        };
        let coordinate = |tag: &str| -> Result<usize, ModelError> {
            let n = xml::require_child(c, tag)?;
            let names: Vec<&str> = xml::text(n).split_whitespace().collect();
            match names.as_slice() {
                [one] => self.coordinate_index.get(*one).copied().ok_or_else(|| {
                    ModelError::at(
                        MissingReference,
                        n,
                        format!("coordinate '{one}' is not in the model"),
                    )
                }),
                [] => Err(ModelError::at(Invalid, n, "no coordinate named")),
                _ => Err(ModelError::at(
                    Unsupported,
                    n,
                    format!(
                        "a coupler with {} independent coordinates is not supported yet (one is)",
                        names.len()
                    ),
                )),
            }
        };
        let independent = coordinate("independent_coordinate_names")?;
        let dependent = coordinate("dependent_coordinate_name")?;
        if independent == dependent {
            return Err(ModelError::at(
                Invalid,
                c,
                "the dependent coordinate is also the independent one",
            ));
        }
        let holder = xml::require_child(c, "coupled_coordinates_function")?;
        let function = Function::from_parent_xml(holder)?
            .ok_or_else(|| ModelError::at(Invalid, holder, "no function given for the coupler"))?;
        let scale_factor = xml::child_f64_or(c, "scale_factor", 1.0)?;
        if !scale_factor.is_finite() {
            return Err(ModelError::at(Invalid, c, "scale_factor is not finite"));
        }
        if enforced && (coordinates[dependent].locked || coordinates[dependent].prescribed) {
            return Err(ModelError::at(
                Unsupported,
                c,
                format!(
                    "the dependent coordinate '{}' is also locked: the two constraints conflict",
                    coordinates[dependent].name
                ),
            ));
        }
        Ok(CoordinateCoupler {
            name: xml::name(c).to_string(),
            enforced,
            dependent,
            independent,
            function,
            scale_factor,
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

    fn body<'a, 'i>(
        &mut self,
        b: Node<'a, 'i>,
        pending: &mut Vec<PendingFrame<'a, 'i>>,
    ) -> Result<(), ModelError> {
        if b.tag_name().name() != "Body" {
            return Err(ModelError::at(
                Unsupported,
                b,
                format!("<{}> in the BodySet is not supported", b.tag_name().name()),
            ));
        }
        let name = xml::name(b).to_string();
        if name.is_empty() {
            return Err(ModelError::at(Invalid, b, "a Body needs a name"));
        }
        if self.bodies.iter().any(|x| x.name == name) {
            return Err(ModelError::at(
                Invalid,
                b,
                format!("body name '{name}' is used twice"),
            ));
        }
        let mass = xml::child_f64_or(b, "mass", 0.0)?;
        if mass < 0.0 {
            return Err(ModelError::at(
                Invalid,
                b,
                format!("negative mass {mass} kg"),
            ));
        }
        let mass_center = xml::child_vec3_or(b, "mass_center", Vector3::zeros())?;
        let inertia = match xml::child(b, "inertia") {
            Some(n) => {
                let v = xml::f64_array(n, 6)?;
                inertia_matrix(&v)
            }
            None => {
                // OpenSim 3.x style separate components.
                let get = |t: &str| xml::child_f64_or(b, t, 0.0);
                inertia_matrix(&[
                    get("inertia_xx")?,
                    get("inertia_yy")?,
                    get("inertia_zz")?,
                    get("inertia_xy")?,
                    get("inertia_xz")?,
                    get("inertia_yz")?,
                ])
            }
        };
        if inertia.iter().any(|x| !x.is_finite())
            || mass_center.iter().any(|x| !x.is_finite())
            || !mass.is_finite()
        {
            return Err(ModelError::at(Invalid, b, "mass properties must be finite"));
        }
        let idx = self.bodies.len();
        self.bodies.push(Body {
            name: name.clone(),
            mass,
            mass_center,
            inertia,
            joint: None,
        });
        let path = format!("/bodyset/{name}");
        self.frames.insert(
            path.clone(),
            FrameInfo {
                body: idx,
                in_body: Transform::identity(),
            },
        );
        self.collect_component_frames(b, &path, pending)?;
        self.wrap_object_set(b, idx)?;
        Ok(())
    }

    /// The wrap objects of a body (or of ground).
    fn wrap_object_set(&mut self, b: Node, body: usize) -> Result<(), ModelError> {
        let Some(set) = xml::child(b, "WrapObjectSet") else {
            return Ok(());
        };
        for w in set_objects(set) {
            let object = wrap_object_from_xml(w, body)?;
            if self.wrap_objects.iter().any(|o| o.name == object.name) {
                return Err(ModelError::at(
                    Invalid,
                    w,
                    format!("wrap object name '{}' is used twice", object.name),
                ));
            }
            self.wrap_objects.push(object);
        }
        Ok(())
    }

    /// Offset frames listed under a component's `<components>` (OpenSim 4 allows them on bodies).
    fn collect_component_frames<'a, 'i>(
        &mut self,
        owner: Node<'a, 'i>,
        owner_path: &str,
        pending: &mut Vec<PendingFrame<'a, 'i>>,
    ) -> Result<(), ModelError> {
        if let Some(c) = xml::child(owner, "components") {
            for f in xml::elements(c) {
                if f.tag_name().name() == "PhysicalOffsetFrame" {
                    self.push_offset_frame(f, owner_path, pending)?;
                } else {
                    self.warnings.push(format!(
                        "ignored component <{}> of {owner_path}",
                        f.tag_name().name()
                    ));
                }
            }
        }
        Ok(())
    }

    fn push_offset_frame<'a, 'i>(
        &mut self,
        f: Node<'a, 'i>,
        owner_path: &str,
        pending: &mut Vec<PendingFrame<'a, 'i>>,
    ) -> Result<(), ModelError> {
        if f.tag_name().name() != "PhysicalOffsetFrame" {
            return Err(ModelError::at(
                Unsupported,
                f,
                format!("frame type <{}> is not supported", f.tag_name().name()),
            ));
        }
        let name = xml::name(f);
        let path = format!("{owner_path}/{name}");
        if pending.iter().any(|p| p.path == path) || self.frames.contains_key(&path) {
            return Err(ModelError::at(
                Invalid,
                f,
                format!("frame name '{name}' is used twice in {owner_path}"),
            )
            .with_hint("frames of one component need distinct names: sockets name them by path"));
        }
        pending.push(PendingFrame {
            path: format!("{owner_path}/{name}"),
            owner: owner_path.to_string(),
            node: f,
        });
        Ok(())
    }

    /// Resolves offset frames, which may be chained, in as many passes as needed.
    fn resolve_frames(&mut self, mut pending: Vec<PendingFrame>) -> Result<(), ModelError> {
        while !pending.is_empty() {
            let before = pending.len();
            let mut rest = Vec::new();
            for p in pending {
                let parent_path = xml::child_text(p.node, "socket_parent").unwrap_or("");
                match self.find_frame(parent_path, &p.owner) {
                    Some(parent) => {
                        let t = xml::child_vec3_or(p.node, "translation", Vector3::zeros())?;
                        let o = xml::child_vec3_or(p.node, "orientation", Vector3::zeros())?;
                        let local = Transform::from_translation_xyz(t, o);
                        let info = FrameInfo {
                            body: parent.body,
                            in_body: parent.in_body.compose(&local),
                        };
                        self.frames.insert(p.path, info);
                    }
                    None => rest.push(p),
                }
            }
            if rest.len() == before {
                let p = &rest[0];
                let parent_path = xml::child_text(p.node, "socket_parent").unwrap_or("");
                return Err(ModelError::at(
                    MissingReference,
                    p.node,
                    format!("socket_parent '{parent_path}' names no frame of the model"),
                ));
            }
            pending = rest;
        }
        Ok(())
    }

    /// Finds a frame by a socket path written in the component `owner` (an OpenSim component
    /// path: absolute, or relative to the owner, with `..`). Older 4.0 files name frames by bare
    /// name; those are accepted when the name is unique.
    fn find_frame(&self, path: &str, owner: &str) -> Option<FrameInfo> {
        let path = path.trim();
        if path.is_empty() {
            return None;
        }
        let candidates: Vec<String> = if path.starts_with('/') {
            vec![normalize(path)]
        } else {
            vec![
                normalize(&format!("{owner}/{path}")),
                normalize(&format!("{owner}/../{path}")),
            ]
        };
        for c in &candidates {
            if let Some(f) = self.frames.get(c) {
                return Some(f.clone());
            }
        }
        if !path.contains('/') {
            let by_name: Vec<&FrameInfo> = self
                .frames
                .iter()
                .filter(|(k, _)| k.rsplit('/').next() == Some(path))
                .map(|(_, v)| v)
                .collect();
            if by_name.len() == 1 {
                return Some(by_name[0].clone());
            }
        }
        None
    }

    fn frame_from_socket(
        &self,
        node: Node,
        socket: &str,
        owner: &str,
    ) -> Result<FrameInfo, ModelError> {
        let s = xml::child(node, socket)
            .ok_or_else(|| ModelError::at(Invalid, node, format!("missing <{socket}>")))?;
        let path = xml::text(s);
        self.find_frame(path, owner).ok_or_else(|| {
            ModelError::at(
                MissingReference,
                s,
                format!("{socket} '{path}' names no body or frame of the model"),
            )
        })
    }

    fn coordinate_by_path(&self, node: Node, path: &str) -> Result<usize, ModelError> {
        let name = path.trim().rsplit('/').next().unwrap_or("");
        self.coordinate_index.get(name).copied().ok_or_else(|| {
            ModelError::at(
                MissingReference,
                node,
                format!("coordinate '{}' is not in the model", path.trim()),
            )
        })
    }

    /// One joint: its frames, mobilizer and coordinates (not yet given Simbody indices).
    fn joint(
        &mut self,
        j: Node,
        file_index: usize,
        first_coord: usize,
    ) -> Result<(Joint, Vec<Coordinate>), ModelError> {
        let kind = j.tag_name().name().to_string();
        let name = xml::name(j).to_string();
        if let Some((_, why)) = UNSUPPORTED_JOINTS.iter().find(|(k, _)| *k == kind) {
            return Err(ModelError::at(Unsupported, j, format!("{kind}: {why}"))
                .with_hint("express the joint as a CustomJoint (body-fixed rotations) if the analysis allows it"));
        }
        let jpath = format!("/jointset/{name}");
        if xml::child_bool_or(j, "reverse", false)? {
            return Err(ModelError::at(
                Unsupported,
                j,
                "reversed joints are not supported",
            ));
        }
        let parent = self.frame_from_socket(j, "socket_parent_frame", &jpath)?;
        let child = self.frame_from_socket(j, "socket_child_frame", &jpath)?;
        if child.body == 0 {
            return Err(ModelError::at(
                Unsupported,
                j,
                "a joint whose child is ground (a reversed tree) is not supported",
            ));
        }
        if parent.body == child.body {
            return Err(ModelError::at(
                Invalid,
                j,
                "parent and child frames are on the same body",
            ));
        }
        if let Some(prev) = self.bodies[child.body].joint {
            let _ = prev;
            return Err(ModelError::at(
                Unsupported,
                j,
                format!(
                    "body '{}' is the child of two joints (a closed loop)",
                    self.bodies[child.body].name
                ),
            ));
        }

        // Coordinates as written in <coordinates>.
        let mut written: Vec<(Node, String)> = Vec::new();
        if let Some(cs) = xml::child(j, "coordinates") {
            for c in xml::elements(cs) {
                if c.tag_name().name() != "Coordinate" {
                    return Err(ModelError::at(Invalid, c, "expected <Coordinate>"));
                }
                written.push((c, xml::name(c).to_string()));
            }
        }

        let (mobilizer, order) = match kind.as_str() {
            "CustomJoint" => custom_mobilizer(j, &written)?,
            "PinJoint" => simple_mobilizer(j, &written, &[(0, Vector3::z(), true)])?,
            "SliderJoint" => simple_mobilizer(j, &written, &[(0, Vector3::x(), false)])?,
            "UniversalJoint" => simple_mobilizer(j, &written, &[(0, Vector3::x(), true), (1, Vector3::y(), true)])?,
            "GimbalJoint" => simple_mobilizer(j, &written, &[(0, Vector3::x(), true), (1, Vector3::y(), true), (2, Vector3::z(), true)])?,
            "PlanarJoint" => simple_mobilizer(j, &written, &[(0, Vector3::z(), true), (1, Vector3::x(), false), (2, Vector3::y(), false)])?,
            "WeldJoint" => simple_mobilizer(j, &written, &[])?,
            other => {
                return Err(ModelError::at(Unsupported, j, format!("joint type {other} is not supported"))
                    .with_hint("supported: CustomJoint, PinJoint, SliderJoint, UniversalJoint, GimbalJoint, PlanarJoint, WeldJoint"))
            }
        };

        let joint_index_placeholder = file_index; // replaced after ordering
        let mut coords = Vec::new();
        for (local, cname) in order.iter().enumerate() {
            let node = written.iter().find(|(_, n)| n == cname).map(|(n, _)| *n);
            coords.push(coordinate(
                node,
                j,
                cname,
                joint_index_placeholder,
                local,
                &mobilizer,
            )?);
        }
        let coordinates = (first_coord..first_coord + coords.len()).collect();
        self.bodies[child.body].joint = Some(file_index);
        Ok((
            Joint {
                name,
                kind,
                parent_body: parent.body,
                child_body: child.body,
                parent_offset: parent.in_body,
                child_offset: child.in_body,
                mobilizer,
                coordinates,
                file_index,
            },
            coords,
        ))
    }

    /// Sorts joints into mobility order (tree level, then JointSet order), checks the tree, and
    /// fixes up coordinate → joint links and Simbody indices.
    fn order_joints(
        &mut self,
        m: Node,
        joints: Vec<Joint>,
        coordinates: &mut [Coordinate],
    ) -> Result<Vec<Joint>, ModelError> {
        let nb = self.bodies.len();
        for (i, b) in self.bodies.iter().enumerate().skip(1) {
            if b.joint.is_none() {
                return Err(ModelError::at(
                    MissingReference,
                    m,
                    format!("body '{}' is not connected by any joint", b.name),
                )
                .with_hint("every body needs exactly one joint that connects it towards ground"));
            }
            let _ = i;
        }
        // level of each body
        let mut level = vec![usize::MAX; nb];
        level[0] = 0;
        let by_child: HashMap<usize, &Joint> = joints.iter().map(|j| (j.child_body, j)).collect();
        for b in 1..nb {
            let mut chain = vec![b];
            let mut cur = b;
            while level[cur] == usize::MAX {
                let j = by_child[&cur];
                cur = j.parent_body;
                if chain.contains(&cur) {
                    return Err(ModelError::at(
                        Invalid,
                        m,
                        format!(
                            "joints form a loop through body '{}'",
                            self.bodies[cur].name
                        ),
                    ));
                }
                chain.push(cur);
            }
            let mut l = level[cur];
            for &c in chain.iter().rev().skip(1) {
                l += 1;
                level[c] = l;
            }
        }
        let mut order: Vec<usize> = (0..joints.len()).collect();
        order.sort_by_key(|&i| (level[joints[i].child_body], joints[i].file_index));
        let mut sorted = Vec::with_capacity(joints.len());
        let mut simbody = 0;
        for (new_idx, &old) in order.iter().enumerate() {
            let j = joints[old].clone();
            for &c in &j.coordinates {
                coordinates[c].joint = new_idx;
                coordinates[c].simbody_index = simbody;
                simbody += 1;
            }
            self.bodies[j.child_body].joint = Some(new_idx);
            sorted.push(j);
        }
        Ok(sorted)
    }

    /// One ForceSet element; Ok(None) for elements that are ignored (disabled).
    fn force(
        &self,
        f: Node,
        defaults: &HashMap<String, Node>,
    ) -> Result<Option<ForceElement>, ModelError> {
        let class = f.tag_name().name().to_string();
        let name = xml::name(f).to_string();
        let default = defaults.get(&class).copied();
        // A property of the object, or of its class's <defaults> entry (OpenSim 3 actuator files).
        let prop = |tag: &str| -> Option<Node> {
            xml::child(f, tag).or_else(|| default.and_then(|d| xml::child(d, tag)))
        };
        let num = |tag: &str, dflt: f64| -> Result<f64, ModelError> {
            match prop(tag) {
                Some(n) if !xml::text(n).is_empty() => xml::f64_value(n),
                _ => Ok(dflt),
            }
        };
        let boolean = |tag: &str, dflt: bool| -> Result<bool, ModelError> {
            match prop(tag) {
                Some(n) if !xml::text(n).is_empty() => xml::bool_value(n),
                _ => Ok(dflt),
            }
        };
        let applies_force = boolean("appliesForce", true)? && !boolean("isDisabled", false)?;
        let owner = format!("/forceset/{name}");

        let force = if MUSCLE_CLASSES.contains(&class.as_str()) || class.ends_with("Muscle") {
            let path = self.geometry_path(f, &owner)?;
            let thelen = if class == "Thelen2003Muscle" {
                Some(ThelenCurves {
                    kshape_active: num("KshapeActive", 0.45)?,
                    af: num("Af", 0.25)?,
                    flen: num("Flen", 1.4)?,
                    fv_linear_extrap_threshold: num("fv_linear_extrap_threshold", 0.95)?,
                    maximum_pennation_angle: num("maximum_pennation_angle", 0.1f64.acos())?,
                    minimum_activation: num("minimum_activation", 0.01)?,
                    fmax_muscle_strain: num("FmaxMuscleStrain", 0.6)?,
                    kshape_passive: num("KshapePassive", 5.0)?,
                })
            } else {
                None
            };
            let millard = if class == "Millard2012EquilibriumMuscle" {
                Some(Box::new(millard_curves(&prop, &num, &boolean)?))
            } else {
                None
            };
            let degroote = if class == "DeGrooteFregly2016Muscle" {
                Some(DeGrooteCurves {
                    active_force_width_scale: num("active_force_width_scale", 1.0)?,
                    passive_fiber_strain_at_one_norm_force: num(
                        "passive_fiber_strain_at_one_norm_force",
                        0.6,
                    )?,
                    ignore_passive_fiber_force: boolean("ignore_passive_fiber_force", false)?,
                })
            } else {
                None
            };
            Force::Muscle {
                path,
                optimal_force: num("optimal_force", 1.0)?,
                parameters: MuscleParameters {
                    max_isometric_force: num("max_isometric_force", f64::NAN)?,
                    optimal_fiber_length: num("optimal_fiber_length", f64::NAN)?,
                    tendon_slack_length: num("tendon_slack_length", f64::NAN)?,
                    pennation_angle_at_optimal: num("pennation_angle_at_optimal", 0.0)?,
                    max_contraction_velocity: num("max_contraction_velocity", 10.0)?,
                    thelen,
                    millard,
                    degroote,
                },
            }
        } else {
            match class.as_str() {
                "PathActuator" => Force::PathActuator { path: self.geometry_path(f, &owner)?, optimal_force: num("optimal_force", 1.0)? },
                "CoordinateActuator" => {
                    let c = prop("coordinate").map(xml::text).unwrap_or("");
                    Force::CoordinateActuator { coordinate: self.coordinate_by_path(f, c)?, optimal_force: num("optimal_force", 1.0)? }
                }
                "PointActuator" => {
                    let body = match prop("body") {
                        Some(n) => self.body_named(n)?,
                        None => return Err(ModelError::at(Invalid, f, "PointActuator needs <body>")),
                    };
                    Force::PointActuator {
                        body,
                        point: vec3_prop(prop("point"), Vector3::zeros())?,
                        point_is_global: boolean("point_is_global", false)?,
                        direction: vec3_prop(prop("direction"), Vector3::x())?,
                        force_is_global: boolean("force_is_global", false)?,
                        optimal_force: num("optimal_force", 1.0)?,
                    }
                }
                "TorqueActuator" => {
                    let body_a = match prop("bodyA").or_else(|| prop("socket_bodyA")) {
                        Some(n) => self.body_named(n)?,
                        None => return Err(ModelError::at(Invalid, f, "TorqueActuator needs <bodyA>")),
                    };
                    let body_b = match prop("bodyB").or_else(|| prop("socket_bodyB")) {
                        Some(n) => self.body_named(n)?,
                        None => 0,
                    };
                    Force::TorqueActuator {
                        body_a,
                        body_b,
                        axis: vec3_prop(prop("axis"), Vector3::z())?,
                        torque_is_global: boolean("torque_is_global", true)?,
                        optimal_force: num("optimal_force", 1.0)?,
                    }
                }
                "CoordinateLimitForce" => {
                    let c = prop("coordinate").map(xml::text).unwrap_or("");
                    Force::CoordinateLimitForce {
                        coordinate: self.coordinate_by_path(f, c)?,
                        upper_stiffness: num("upper_stiffness", 1.0)?,
                        upper_limit: num("upper_limit", 0.0)?,
                        lower_stiffness: num("lower_stiffness", 1.0)?,
                        lower_limit: num("lower_limit", 0.0)?,
                        damping: num("damping", 0.001)?,
                        transition: num("transition", 0.1)?,
                        compute_dissipation_energy: boolean("compute_dissipation_energy", false)?,
                    }
                }
                "SpringGeneralizedForce" => {
                    let c = prop("coordinate").map(xml::text).unwrap_or("");
                    Force::SpringGeneralizedForce {
                        coordinate: self.coordinate_by_path(f, c)?,
                        stiffness: num("stiffness", 0.0)?,
                        rest_length: num("rest_length", 0.0)?,
                        viscosity: num("viscosity", 0.0)?,
                    }
                }
                "ExpressionBasedCoordinateForce" => {
                    let c = prop("coordinate").map(xml::text).unwrap_or("");
                    Force::ExpressionBasedCoordinateForce {
                        coordinate: self.coordinate_by_path(f, c)?,
                        expression: prop("expression").map(xml::text).unwrap_or("0").to_string(),
                    }
                }
                other => {
                    return Err(ModelError::at(Unsupported, f, format!("force element {other} is not supported"))
                        .with_hint("supported: muscles, PathActuator, CoordinateActuator, PointActuator, TorqueActuator, CoordinateLimitForce, SpringGeneralizedForce, ExpressionBasedCoordinateForce"))
                }
            }
        };
        if let Some(of) = force.optimal_force() {
            if !of.is_finite() || of == 0.0 {
                return Err(ModelError::at(
                    Invalid,
                    f,
                    format!("optimal_force {of} must be finite and non-zero"),
                ));
            }
        }
        // OpenSim's control bounds: Actuator −∞..∞, Muscle 0..1, a Thelen2003Muscle from its
        // minimum activation, a Millard2012EquilibriumMuscle from 0.01 (its constructor sets
        // min_control to the default minimum_activation before the file is read, so a file's
        // own minimum_activation does not move it).
        let default_range = match &force {
            Force::Muscle { parameters, .. } => {
                let lower = match (&parameters.thelen, &parameters.millard) {
                    (Some(t), _) => t.minimum_activation,
                    (None, Some(_)) => 0.01,
                    (None, None) => 0.0,
                };
                [lower, 1.0]
            }
            _ => [f64::NEG_INFINITY, f64::INFINITY],
        };
        let bound = |tag: &str, dflt: f64| -> Result<f64, ModelError> {
            match prop(tag) {
                Some(n) if !xml::text(n).is_empty() => xml::bound_value(n),
                _ => Ok(dflt),
            }
        };
        let control_range = if force.is_actuator() {
            [
                bound("min_control", default_range[0])?,
                bound("max_control", default_range[1])?,
            ]
        } else {
            [f64::NEG_INFINITY, f64::INFINITY]
        };
        if control_range[0].is_nan()
            || control_range[1].is_nan()
            || control_range[0] > control_range[1]
        {
            return Err(ModelError::at(
                Invalid,
                f,
                format!(
                    "min_control {} and max_control {} are not a range",
                    control_range[0], control_range[1]
                ),
            )
            .with_hint("min_control must not exceed max_control"));
        }
        Ok(Some(ForceElement {
            name,
            class,
            applies_force,
            force,
            from_actuator_file: false,
            control_range,
        }))
    }

    fn body_named(&self, n: Node) -> Result<usize, ModelError> {
        let name = xml::text(n);
        let name = name.rsplit('/').next().unwrap_or(name);
        self.bodies
            .iter()
            .position(|b| b.name == name)
            .ok_or_else(|| {
                ModelError::at(
                    MissingReference,
                    n,
                    format!("body '{name}' is not in the model"),
                )
            })
    }

    fn geometry_path(&self, f: Node, owner: &str) -> Result<GeometryPath, ModelError> {
        const NO_PATH: &str =
            "no <GeometryPath> or <FunctionBasedPath> (other path types are not supported)";
        const TWO_PATHS: &str =
            "the force has both a <GeometryPath> and a <FunctionBasedPath> (one path only)";
        let gp = match (
            xml::child(f, "GeometryPath"),
            xml::child(f, "FunctionBasedPath"),
        ) {
            (Some(gp), None) => gp,
            (None, Some(fbp)) => {
                return Ok(GeometryPath {
                    points: Vec::new(),
                    wraps: Vec::new(),
                    function_based: Some(self.function_based_path(fbp)?),
                })
            }
            (Some(_), Some(fbp)) => {
                return Err(ModelError::at(Invalid, fbp, TWO_PATHS));
            }
            (None, None) => {
                let other = xml::elements(f).find(|c| {
                    let t = c.tag_name().name();
                    t.ends_with("Path") && t.starts_with(|ch: char| ch.is_ascii_uppercase())
                });
                return Err(match other {
                    Some(o) => ModelError::at(
                        Unsupported,
                        o,
                        format!("path type <{}> is not supported", o.tag_name().name()),
                    )
                    .with_hint("supported: GeometryPath, FunctionBasedPath"),
                    None => ModelError::at(Unsupported, f, NO_PATH),
                });
            }
        };
        let mut wraps = Vec::new();
        if let Some(set) = xml::child(gp, "PathWrapSet") {
            for w in set_objects(set) {
                wraps.push(self.path_wrap(w)?);
            }
        }
        let pps = xml::require_child(gp, "PathPointSet")?;
        let objects = xml::child(pps, "objects")
            .map(|o| xml::elements(o).collect::<Vec<_>>())
            .unwrap_or_default();
        let gp_owner = format!("{owner}/{}", xml::name(gp));
        let mut points = Vec::new();
        for p in objects {
            let tag = p.tag_name().name();
            let frame = self.frame_from_socket(
                p,
                "socket_parent_frame",
                &format!("{gp_owner}/{}", xml::name(p)),
            )?;
            let kind = match tag {
                "PathPoint" => PathPointKind::Fixed,
                "ConditionalPathPoint" => {
                    let c = xml::require_child(p, "socket_coordinate")?;
                    let coordinate = self.coordinate_by_path(c, xml::text(c))?;
                    let r = xml::f64_array(xml::require_child(p, "range")?, 2)?;
                    PathPointKind::Conditional {
                        coordinate,
                        range: [r[0], r[1]],
                    }
                }
                "MovingPathPoint" => {
                    let mut coordinates = [None; 3];
                    let mut functions = Vec::new();
                    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
                        if let Some(c) = xml::child(p, &format!("socket_{axis}_coordinate")) {
                            if !xml::text(c).is_empty() {
                                coordinates[k] = Some(self.coordinate_by_path(c, xml::text(c))?);
                            }
                        }
                        let holder = xml::require_child(p, &format!("{axis}_location"))?;
                        let func = Function::from_parent_xml(holder)?.ok_or_else(|| {
                            ModelError::at(
                                Invalid,
                                holder,
                                "no function given for the location component",
                            )
                        })?;
                        if coordinates[k].is_none() && !func.is_constant() {
                            return Err(ModelError::at(
                                Invalid,
                                holder,
                                "location function needs a coordinate (socket_*_coordinate)",
                            ));
                        }
                        functions.push(func);
                    }
                    let set: Vec<usize> = coordinates.iter().flatten().copied().collect();
                    if set.windows(2).any(|w| w[0] != w[1]) {
                        return Err(ModelError::at(Unsupported, p, "MovingPathPoint components depend on different coordinates (OpenSim requires one)"));
                    }
                    let [fx, fy, fz]: [Function; 3] =
                        functions.try_into().expect("three components");
                    PathPointKind::Moving {
                        coordinates,
                        functions: Box::new([fx, fy, fz]),
                    }
                }
                other => {
                    return Err(ModelError::at(
                        Unsupported,
                        p,
                        format!("path point type {other} is not supported"),
                    ))
                }
            };
            let local = match kind {
                PathPointKind::Moving { .. } => Vector3::zeros(),
                _ => xml::child_vec3_or(p, "location", Vector3::zeros())?,
            };
            points.push(PathPoint {
                name: xml::name(p).to_string(),
                body: frame.body,
                location: frame.in_body.apply(&local),
                frame_rotation: frame.in_body.rotation,
                kind,
            });
        }
        if points.len() < 2 {
            return Err(ModelError::at(
                Invalid,
                gp,
                format!("a path needs at least 2 points, found {}", points.len()),
            ));
        }
        for (w, node) in wraps.iter().zip(
            xml::child(gp, "PathWrapSet")
                .map(set_objects)
                .unwrap_or_default(),
        ) {
            for r in w.range {
                if r > points.len() as i32 {
                    return Err(ModelError::at(
                        Invalid,
                        node,
                        format!(
                            "range {} {} names a path point past the last of {}",
                            w.range[0],
                            w.range[1],
                            points.len()
                        ),
                    )
                    .with_hint("range is 1-based; -1 -1 wraps over the whole path"));
                }
            }
        }
        Ok(GeometryPath {
            points,
            wraps,
            function_based: None,
        })
    }

    /// A `<FunctionBasedPath>` (OpenSim ≥ 4.5), with OpenSim's checks
    /// (`FunctionBasedPath::extendFinalizeFromProperties` / `extendConnectToModel`).
    fn function_based_path(&self, p: Node) -> Result<FunctionBasedPath, ModelError> {
        let cp = xml::child(p, "coordinate_paths");
        let paths: Vec<&str> = cp
            .map(|c| xml::text(c).split_whitespace().collect())
            .unwrap_or_default();
        let Some(cp) = cp.filter(|_| !paths.is_empty()) else {
            return Err(ModelError::at(
                Invalid,
                p,
                "no <coordinate_paths>: the path must depend on at least one coordinate",
            ));
        };
        let mut coordinates = Vec::with_capacity(paths.len());
        for (i, path) in paths.iter().enumerate() {
            let k = self.coordinate_by_path(cp, path)?;
            if let Some(j) = coordinates.iter().position(|&c| c == k) {
                return Err(ModelError::at(
                    Invalid,
                    cp,
                    format!("coordinate '{path}' is listed more than once (entries {j} and {i})"),
                ));
            }
            coordinates.push(k);
        }
        let n = coordinates.len();
        if let Some(c) = xml::child(p, "components") {
            if let Some(first) = xml::elements(c).next() {
                return Err(ModelError::at(
                    Unsupported,
                    first,
                    "components inside a FunctionBasedPath are not supported",
                ));
            }
        }
        let length = match xml::child(p, "length_function") {
            Some(h) => path_function_in(h, n, "coordinates")?,
            None => None,
        }
        .ok_or_else(|| {
            ModelError::at(
                Invalid,
                p,
                "no <length_function> (a FunctionBasedPath requires one)",
            )
        })?;
        let moment_arms = match xml::child(p, "moment_arm_functions") {
            Some(h) if xml::elements(h).next().is_some() => {
                let count = xml::elements(h).count();
                if count != n {
                    return Err(ModelError::at(
                        Invalid,
                        h,
                        format!(
                            "{count} moment arm functions for {n} coordinates (one per \
                             coordinate_paths entry, in that order)"
                        ),
                    ));
                }
                let mut functions = Vec::with_capacity(n);
                for e in xml::elements(h) {
                    functions.push(path_function(e, n, "coordinates")?);
                }
                Some(functions)
            }
            _ => None,
        };
        let lengthening_speed = match xml::child(p, "lengthening_speed_function") {
            Some(h) => path_function_in(h, 2 * n, "coordinate values and speeds")?,
            None => None,
        };
        Ok(FunctionBasedPath {
            coordinates,
            length,
            moment_arms,
            lengthening_speed,
        })
    }

    /// A `<PathWrap>`: its wrap object (by name, on any body), method and point range.
    fn path_wrap(&self, w: Node) -> Result<PathWrap, ModelError> {
        if w.tag_name().name() != "PathWrap" {
            return Err(ModelError::at(
                Unsupported,
                w,
                format!(
                    "<{}> in a PathWrapSet is not supported",
                    w.tag_name().name()
                ),
            ));
        }
        let name = xml::child_text(w, "wrap_object").unwrap_or("").trim();
        let object = self
            .wrap_objects
            .iter()
            .position(|o| o.name == name)
            .ok_or_else(|| {
                ModelError::at(
                    MissingReference,
                    w,
                    format!("wrap object '{name}' is not on any body of the model"),
                )
            })?;
        let method = match xml::child(w, "method") {
            Some(n) if !xml::text(n).is_empty() => {
                WrapMethod::parse(xml::text(n)).map_err(|e| ModelError::at(Invalid, n, e))?
            }
            _ => WrapMethod::Hybrid,
        };
        let range = match xml::child(w, "range") {
            Some(r) => {
                let v = xml::f64_array(r, 2)?;
                if v.iter().any(|x| x.fract() != 0.0) {
                    return Err(ModelError::at(Invalid, r, "range must be two integers"));
                }
                [v[0] as i32, v[1] as i32]
            }
            None => [-1, -1],
        };
        Ok(PathWrap {
            name: xml::name(w).to_string(),
            object,
            method,
            range,
        })
    }
}

/// The one function inside a FunctionBasedPath property (`<length_function>`,
/// `<lengthening_speed_function>`): None when empty; it must take `arguments` arguments.
fn path_function_in(
    holder: Node,
    arguments: usize,
    what: &str,
) -> Result<Option<PathFunction>, ModelError> {
    let mut elements = xml::elements(holder);
    let Some(first) = elements.next() else {
        return Ok(None);
    };
    if let Some(second) = elements.next() {
        return Err(ModelError::at(
            Invalid,
            holder,
            format!(
                "expected one function, found <{}> and <{}>",
                first.tag_name().name(),
                second.tag_name().name()
            ),
        ));
    }
    path_function(first, arguments, what).map(Some)
}

/// A function element of a FunctionBasedPath that must take `arguments` arguments (`what`
/// they are, for the message).
fn path_function(e: Node, arguments: usize, what: &str) -> Result<PathFunction, ModelError> {
    let f = PathFunction::from_xml(e)?;
    let size = f.argument_size();
    if size != arguments {
        let mut err = ModelError::at(
            Invalid,
            e,
            format!(
                "{} takes {size} arguments, expected {arguments} (the path's {what})",
                f.type_name()
            ),
        );
        if size == 0 {
            err = err.with_hint(
                "OpenSim's Constant takes no arguments; a constant of the coordinates is a \
                 MultivariatePolynomialFunction of order 0",
            );
        } else {
            err = err.with_hint("arguments follow the order of <coordinate_paths>");
        }
        return Err(err);
    }
    Ok(f)
}

fn vec3_prop(n: Option<Node>, dflt: Vector3<f64>) -> Result<Vector3<f64>, ModelError> {
    match n {
        Some(n) if !xml::text(n).is_empty() => xml::vec3(n),
        _ => Ok(dflt),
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

/// Normalizes a component path: resolves `.` and `..`.
fn normalize(path: &str) -> String {
    let mut parts: Vec<&str> = Vec::new();
    for seg in path.split('/') {
        match seg {
            "" | "." => {}
            ".." => {
                parts.pop();
            }
            s => parts.push(s),
        }
    }
    format!("/{}", parts.join("/"))
}

fn inertia_matrix(v: &[f64]) -> Matrix3<f64> {
    Matrix3::new(v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2])
}

/// A CustomJoint's SpatialTransform → mobilizer, and its coordinates in transform order.
fn custom_mobilizer(
    j: Node,
    written: &[(Node, String)],
) -> Result<(Mobilizer, Vec<String>), ModelError> {
    let st = xml::require_child(j, "SpatialTransform")?;
    let names = [
        "rotation1",
        "rotation2",
        "rotation3",
        "translation1",
        "translation2",
        "translation3",
    ];
    let mut order: Vec<String> = Vec::new();
    let mut raw: Vec<(Vector3<f64>, Option<String>, Function, Node)> = Vec::new();
    for (i, axis_name) in names.iter().enumerate() {
        let ta = xml::elements(st)
            .find(|n| n.tag_name().name() == "TransformAxis" && xml::name(*n) == *axis_name)
            .or_else(|| {
                xml::elements(st)
                    .filter(|n| n.tag_name().name() == "TransformAxis")
                    .nth(i)
            })
            .ok_or_else(|| {
                ModelError::at(Invalid, st, format!("missing TransformAxis '{axis_name}'"))
            })?;
        let axis = xml::vec3(xml::require_child(ta, "axis")?)?;
        let norm = axis.norm();
        if norm.is_nan() || norm <= 0.0 {
            return Err(ModelError::at(Invalid, ta, "axis has zero length"));
        }
        let coords: Vec<&str> = xml::child_text(ta, "coordinates")
            .unwrap_or("")
            .split_whitespace()
            .collect();
        if coords.len() > 1 {
            return Err(ModelError::at(
                Unsupported,
                ta,
                format!(
                    "a TransformAxis driven by {} coordinates is not supported",
                    coords.len()
                ),
            ));
        }
        let coord = coords.first().map(|s| s.to_string());
        let func = match Function::from_parent_xml(ta)? {
            Some(f) => f,
            // OpenSim's defaults: a coordinate → LinearFunction(1, 0); none → Constant(0).
            None if coord.is_some() => Function::linear(1.0, 0.0),
            None => Function::constant(0.0),
        };
        if coord.is_none() && !func.is_constant() {
            return Err(ModelError::at(
                Invalid,
                ta,
                format!("{} without coordinates must be constant", func.type_name()),
            ));
        }
        if let Some(c) = &coord {
            if !order.contains(c) {
                order.push(c.clone());
            }
        }
        raw.push((axis / norm, coord, func, ta));
    }
    // OpenSim refuses collinear axes (CustomJoint::extendFinalizeFromProperties).
    for start in [0, 3] {
        for (a, b) in [(0, 1), (0, 2), (1, 2)] {
            if raw[start + a].0.cross(&raw[start + b].0).norm() < 1e-5 {
                return Err(ModelError::at(
                    Invalid,
                    raw[start + b].3,
                    "collinear TransformAxis axes",
                ));
            }
        }
    }
    for (_, n) in written {
        if !order.contains(n) {
            return Err(ModelError::at(
                Invalid,
                j,
                format!("coordinate '{n}' is listed but drives no TransformAxis"),
            ));
        }
    }
    let axes: Vec<MobilizerAxis> = raw
        .into_iter()
        .map(|(axis, coord, function, _)| MobilizerAxis {
            axis,
            coordinate: coord.map(|c| order.iter().position(|o| *o == c).expect("collected")),
            function,
        })
        .collect();
    Ok((
        Mobilizer {
            axes: axes.try_into().expect("six axes"),
        },
        order,
    ))
}

/// A joint with fixed axes: each entry (local coordinate, axis, is_rotation).
fn simple_mobilizer(
    j: Node,
    written: &[(Node, String)],
    dofs: &[(usize, Vector3<f64>, bool)],
) -> Result<(Mobilizer, Vec<String>), ModelError> {
    if written.len() != dofs.len() {
        return Err(ModelError::at(
            Invalid,
            j,
            format!(
                "{} needs {} coordinate(s), found {}",
                j.tag_name().name(),
                dofs.len(),
                written.len()
            ),
        ));
    }
    let zero = |axis: Vector3<f64>| MobilizerAxis {
        axis,
        coordinate: None,
        function: Function::constant(0.0),
    };
    let mut rot = vec![zero(Vector3::x()), zero(Vector3::y()), zero(Vector3::z())];
    let mut trans = vec![zero(Vector3::x()), zero(Vector3::y()), zero(Vector3::z())];
    let (mut nr, mut nt) = (0, 0);
    for &(local, axis, is_rot) in dofs {
        let a = MobilizerAxis {
            axis,
            coordinate: Some(local),
            function: Function::linear(1.0, 0.0),
        };
        if is_rot {
            rot[nr] = a;
            nr += 1;
        } else {
            trans[nt] = a;
            nt += 1;
        }
    }
    // Give constant rotation axes independent directions (their angle is zero anyway).
    if nr == 1 {
        let a0 = rot[0].axis;
        let other: Vec<Vector3<f64>> = [Vector3::x(), Vector3::y(), Vector3::z()]
            .into_iter()
            .filter(|v| v.dot(&a0).abs() < 0.5)
            .collect();
        rot[1].axis = other[0];
        rot[2].axis = other[1];
    }
    let axes: Vec<MobilizerAxis> = rot.into_iter().chain(trans).collect();
    Ok((
        Mobilizer {
            axes: axes.try_into().expect("six axes"),
        },
        written.iter().map(|(_, n)| n.clone()).collect(),
    ))
}

fn coordinate(
    node: Option<Node>,
    joint: Node,
    name: &str,
    joint_index: usize,
    local: usize,
    mob: &Mobilizer,
) -> Result<Coordinate, ModelError> {
    let drives = |range: std::ops::Range<usize>| {
        range.clone().any(|i| mob.axes[i].coordinate == Some(local))
    };
    let is_rotational = drives(0..3);
    // OpenSim's MotionType: pure (unit-slope linear) rotation/translation, else Coupled.
    let mut mt: Option<MotionType> = None;
    for (i, a) in mob.axes.iter().enumerate() {
        if a.coordinate == Some(local) {
            if a.function.is_unit_linear() {
                mt = Some(if i < 3 {
                    MotionType::Rotational
                } else {
                    MotionType::Translational
                });
            } else if mt.is_none() {
                mt = Some(MotionType::Coupled);
            }
        }
    }
    let motion_type = mt.unwrap_or(if is_rotational {
        MotionType::Rotational
    } else {
        MotionType::Translational
    });
    let (default_value, default_speed, range, clamped, locked, prescribed) = match node {
        Some(c) => {
            let range = match xml::child(c, "range") {
                Some(r) if !xml::text(r).is_empty() => {
                    let v = xml::f64_array(r, 2)?;
                    if v[0] > v[1] {
                        return Err(ModelError::at(
                            Invalid,
                            r,
                            format!("range minimum {} exceeds maximum {}", v[0], v[1]),
                        ));
                    }
                    [v[0], v[1]]
                }
                _ => [-std::f64::consts::PI / 2.0, std::f64::consts::PI / 2.0],
            };
            let prescribed = xml::child_bool_or(c, "prescribed", false)?;
            let has_function = xml::child(c, "prescribed_function")
                .map(|p| xml::elements(p).next().is_some())
                .unwrap_or(false);
            if prescribed && has_function {
                return Err(ModelError::at(
                    Unsupported,
                    c,
                    "prescribed coordinates (prescribed_function) are not supported yet",
                ));
            }
            (
                xml::child_f64_or(c, "default_value", 0.0)?,
                xml::child_f64_or(c, "default_speed_value", 0.0)?,
                range,
                xml::child_bool_or(c, "clamped", false)?,
                xml::child_bool_or(c, "locked", false)?,
                prescribed && has_function,
            )
        }
        None => {
            let _ = joint;
            (
                0.0,
                0.0,
                [-std::f64::consts::PI / 2.0, std::f64::consts::PI / 2.0],
                false,
                false,
                false,
            )
        }
    };
    Ok(Coordinate {
        name: name.to_string(),
        joint: joint_index,
        local_index: local,
        is_rotational,
        motion_type,
        default_value,
        default_speed,
        range,
        clamped,
        locked,
        prescribed,
        simbody_index: 0,
    })
}

/// A Millard2012EquilibriumMuscle's curve properties: the muscle's own (`prop`, `num` and
/// `boolean` read the element or its class's `<defaults>` entry) and those of its
/// `<ActiveForceLengthCurve>` and `<ForceVelocityCurve>` children; absent elements take
/// OpenSim's defaults, unreadable ones are located errors.
fn millard_curves<'a, 'i>(
    prop: &dyn Fn(&str) -> Option<Node<'a, 'i>>,
    num: &dyn Fn(&str, f64) -> Result<f64, ModelError>,
    boolean: &dyn Fn(&str, bool) -> Result<bool, ModelError>,
) -> Result<MillardCurves, ModelError> {
    let d = MillardCurves::default();
    let curve_num = |curve: &str, tag: &str, dflt: f64| -> Result<f64, ModelError> {
        match prop(curve).and_then(|c| xml::child(c, tag)) {
            Some(n) if !xml::text(n).is_empty() => xml::f64_value(n),
            _ => Ok(dflt),
        }
    };
    let curve_opt = |curve: &str, tag: &str| -> Result<Option<f64>, ModelError> {
        match prop(curve).and_then(|c| xml::child(c, tag)) {
            Some(n) if !xml::text(n).is_empty() => xml::f64_value(n).map(Some),
            _ => Ok(None),
        }
    };
    let fal = "ActiveForceLengthCurve";
    let fv = "ForceVelocityCurve";
    let fpe = "FiberForceLengthCurve";
    Ok(MillardCurves {
        fiber_damping: num("fiber_damping", d.fiber_damping)?,
        ignore_tendon_compliance: boolean("ignore_tendon_compliance", d.ignore_tendon_compliance)?,
        ignore_activation_dynamics: boolean(
            "ignore_activation_dynamics",
            d.ignore_activation_dynamics,
        )?,
        minimum_activation: num("minimum_activation", d.minimum_activation)?,
        maximum_pennation_angle: num("maximum_pennation_angle", d.maximum_pennation_angle)?,
        min_norm_active_fiber_length: curve_num(
            fal,
            "min_norm_active_fiber_length",
            d.min_norm_active_fiber_length,
        )?,
        transition_norm_fiber_length: curve_num(
            fal,
            "transition_norm_fiber_length",
            d.transition_norm_fiber_length,
        )?,
        max_norm_active_fiber_length: curve_num(
            fal,
            "max_norm_active_fiber_length",
            d.max_norm_active_fiber_length,
        )?,
        shallow_ascending_slope: curve_num(
            fal,
            "shallow_ascending_slope",
            d.shallow_ascending_slope,
        )?,
        minimum_value: curve_num(fal, "minimum_value", d.minimum_value)?,
        concentric_slope_at_vmax: curve_num(
            fv,
            "concentric_slope_at_vmax",
            d.concentric_slope_at_vmax,
        )?,
        concentric_slope_near_vmax: curve_num(
            fv,
            "concentric_slope_near_vmax",
            d.concentric_slope_near_vmax,
        )?,
        isometric_slope: curve_num(fv, "isometric_slope", d.isometric_slope)?,
        eccentric_slope_at_vmax: curve_num(
            fv,
            "eccentric_slope_at_vmax",
            d.eccentric_slope_at_vmax,
        )?,
        eccentric_slope_near_vmax: curve_num(
            fv,
            "eccentric_slope_near_vmax",
            d.eccentric_slope_near_vmax,
        )?,
        max_eccentric_velocity_force_multiplier: curve_num(
            fv,
            "max_eccentric_velocity_force_multiplier",
            d.max_eccentric_velocity_force_multiplier,
        )?,
        concentric_curviness: curve_num(fv, "concentric_curviness", d.concentric_curviness)?,
        eccentric_curviness: curve_num(fv, "eccentric_curviness", d.eccentric_curviness)?,
        passive_strain_at_zero_force: curve_num(
            fpe,
            "strain_at_zero_force",
            d.passive_strain_at_zero_force,
        )?,
        passive_strain_at_one_norm_force: curve_num(
            fpe,
            "strain_at_one_norm_force",
            d.passive_strain_at_one_norm_force,
        )?,
        passive_stiffness_at_low_force: curve_opt(fpe, "stiffness_at_low_force")?,
        passive_stiffness_at_one_norm_force: curve_opt(fpe, "stiffness_at_one_norm_force")?,
        passive_curviness: curve_opt(fpe, "curviness")?,
    })
}

#[cfg(test)]
mod tests {
    use super::normalize;

    #[test]
    fn component_paths_normalize() {
        assert_eq!(
            normalize("/jointset/knee_r/../hip_r/x"),
            "/jointset/hip_r/x"
        );
        assert_eq!(normalize("/bodyset/femur_r"), "/bodyset/femur_r");
        assert_eq!(
            normalize("/jointset/knee_r/./femur_r_offset"),
            "/jointset/knee_r/femur_r_offset"
        );
    }
}
