//! Bodies and frames: a `<Body>`'s mass properties and wrap objects, the offset frames of
//! bodies, joints and the ComponentSet (resolved once their parents are known), and a socket's
//! or a name's frame.

use nalgebra::{Matrix3, Vector3};
use roxmltree::Node;

use super::{set_objects, Loader};
use crate::model::error::ModelError;
use crate::model::types::{Body, Transform};
use crate::model::wrap::wrap_object_from_xml;
use crate::model::xml;

use crate::model::error::ModelErrorKind::{Invalid, MissingReference, Unsupported};

/// A frame that path points, joints and actuators can attach to.
#[derive(Debug, Clone)]
pub(super) struct FrameInfo {
    pub(super) body: usize,
    /// The frame in its body's frame.
    pub(super) in_body: Transform,
}

/// Elements of a `<Body>`: mass properties and frames read, display ones accepted.
pub(super) const BODY_ELEMENTS: &[&str] = &[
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

/// An offset frame waiting for its parent to be resolved.
pub(super) struct PendingFrame<'a, 'i> {
    path: String,
    owner: String,
    node: Node<'a, 'i>,
}

impl Loader {
    pub(super) fn body<'a, 'i>(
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
    pub(super) fn wrap_object_set(&mut self, b: Node, body: usize) -> Result<(), ModelError> {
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
    pub(super) fn collect_component_frames<'a, 'i>(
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

    pub(super) fn push_offset_frame<'a, 'i>(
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
    pub(super) fn resolve_frames(
        &mut self,
        mut pending: Vec<PendingFrame>,
    ) -> Result<(), ModelError> {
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

    pub(super) fn frame_from_socket(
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

    pub(super) fn body_named(&self, n: Node) -> Result<usize, ModelError> {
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
