//! Reader for OpenSim ExternalLoads `.xml` files (which data columns apply which force to which
//! body) and their datafile (a `.mot`/`.sto` storage, e.g. the GRF).
//!
//! Rules, following OpenSim's `ExternalForce` and `ExternalLoads` (OpenSim/Simulation/Model/):
//!
//! * The document is `<OpenSimDocument Version="..."><ExternalLoads>` (a bare `<ExternalLoads>`
//!   root is accepted too). Files older than Version 20301 (OpenSim 2.3.1, `PrescribedForce`
//!   based) are refused.
//! * `<ExternalLoads>` holds `<objects>` (only `<ExternalForce>` elements), `<groups>`,
//!   `<datafile>`, and optionally `<defaults>` (ignored, as OpenSim does; gait2392's file has
//!   CMC junk there), `<external_loads_model_kinematics_file>` and
//!   `<lowpass_cutoff_frequency_for_load_kinematics>` (ignored: OpenSim 4 dropped them). Any
//!   other element is an error: a misspelled property would otherwise be silently dropped.
//! * An identifier selects columns **by prefix**, not by appending `x`, `y`, `z`: OpenSim's
//!   `Storage::getColumnIndicesForIdentifier` takes every column whose label starts with the
//!   identifier, requires exactly 3 of them, and uses them as x, y, z **in file order**.
//!   `ground_force_v` thus matches `ground_force_vx, vy, vz` but not `1_ground_force_vx`. We
//!   do the same, and additionally refuse three columns whose suffixes are x, y, z (any case,
//!   after `.`/`_`) in another order, which OpenSim would silently misassign.
//! * An identifier that is absent, blank or `Unassigned` means "none". A force identifier is
//!   optional (a torque-only ExternalForce is valid); at least a force or a torque is required,
//!   and a point requires a force. Without a point the force acts at the origin of
//!   `applied_to_body`.
//! * `force_expressed_in_body` and `point_expressed_in_body` default to `ground` when absent or
//!   empty. (OpenSim also falls back to ground, with only a warning, when the named body does
//!   not exist: callers must check the names against the model.) The torque is expressed in
//!   `force_expressed_in_body` too. Body names written as paths `/bodyset/calcn_r` or
//!   `/ground` are reduced to the body name.
//! * A disabled force (`<isDisabled>true` before OpenSim 4, `<appliesForce>false` after) applies
//!   nothing and is left out.
//! * `datafile` is resolved against the XML's folder when relative. (OpenSim first tries the
//!   working directory, then the XML's folder; we use only the XML's folder.)

use std::fmt;
use std::path::{Path, PathBuf};

use super::storage::{read_text, Storage, StorageError};

/// One `<ExternalForce>`.
#[derive(Debug, Clone, PartialEq)]
pub struct ExternalForceSpec {
    /// The `name` attribute (may be empty).
    pub name: String,
    /// Body the force and torque are applied to.
    pub applied_to_body: String,
    /// Body (frame) the force and torque vectors are expressed in; default `ground`.
    pub force_expressed_in_body: String,
    /// Body (frame) the point is expressed in; default `ground`.
    pub point_expressed_in_body: String,
    /// Prefix of the 3 force columns; `None` for a torque-only force.
    pub force_identifier: Option<String>,
    /// Prefix of the 3 point columns; `None`: the force acts at the body origin.
    pub point_identifier: Option<String>,
    /// Prefix of the 3 torque columns; `None`: no torque.
    pub torque_identifier: Option<String>,
    /// `data_source_name` if set (not `Unassigned`); informational.
    pub data_source_name: Option<String>,
    /// 1-based line of the `<ExternalForce>` element (0 if not from a file).
    pub line: u32,
}

/// Column indices (into [`Storage::labels`], i.e. for [`Storage::column_at`]) of the x, y, z
/// components of one force's force, point and torque.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ExternalForceColumns {
    pub force: Option<[usize; 3]>,
    pub point: Option<[usize; 3]>,
    pub torque: Option<[usize; 3]>,
}

/// An ExternalLoads file with its data, validated: every identifier matches exactly 3 columns.
#[derive(Debug, Clone, PartialEq)]
pub struct ExternalLoads {
    /// The enabled forces, in file order.
    pub forces: Vec<ExternalForceSpec>,
    /// The datafile as resolved (XML folder + `<datafile>`), if read from a file.
    pub datafile: Option<PathBuf>,
    /// The force data.
    pub data: Storage,
    /// Per force, its columns in `data` (built by `from_parts`).
    columns: Vec<ExternalForceColumns>,
}

/// An identifier that does not select exactly 3 usable columns.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnProblem {
    /// Name of the ExternalForce.
    pub force: String,
    /// Line of the ExternalForce in the XML (0 if unknown).
    pub line: u32,
    /// `"force_identifier"`, `"point_identifier"` or `"torque_identifier"`.
    pub property: String,
    pub identifier: String,
    /// The columns expected, identifier + `x`, `y`, `z` (what OpenSim writes).
    pub expected: Vec<String>,
    /// The columns whose label starts with the identifier.
    pub found: Vec<String>,
    /// What is wrong.
    pub message: String,
}

/// Largest plausible ground reaction force (N) and torque (N·m): no real gait data reach it.
pub const PLAUSIBLE_GRF_FORCE: f64 = 1e5;
/// Largest plausible point of application (m from the ground origin).
pub const PLAUSIBLE_GRF_POINT: f64 = 1e3;

/// An error reading an ExternalLoads file or matching it with its data.
#[derive(Debug, Clone, PartialEq)]

pub enum ExternalLoadsError {
    /// The XML cannot be read, is malformed, or has unknown or invalid content.
    Xml {
        source: String,
        line: Option<usize>,
        /// The element concerned.
        element: Option<String>,
        message: String,
        hint: Option<String>,
    },
    /// The datafile is missing or not a valid storage file.
    Data(StorageError),
    /// Identifiers that do not match exactly 3 columns of the data (all of them listed).
    Columns {
        /// The XML file (empty when built with `from_parts`).
        source: String,
        /// The data (its `Storage::source`).
        data_source: String,
        problems: Vec<ColumnProblem>,
    },
}

impl From<StorageError> for ExternalLoadsError {
    fn from(e: StorageError) -> Self {
        ExternalLoadsError::Data(e)
    }
}

impl fmt::Display for ExternalLoadsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ExternalLoadsError::Xml {
                source,
                line,
                element,
                message,
                hint,
            } => {
                write!(f, "{source}")?;
                if let Some(line) = line {
                    write!(f, ":{line}")?;
                }
                write!(f, ": ")?;
                if let Some(element) = element {
                    write!(f, "<{element}>: ")?;
                }
                write!(f, "{message}")?;
                if let Some(hint) = hint {
                    write!(f, " ({hint})")?;
                }
                Ok(())
            }
            ExternalLoadsError::Data(e) => write!(f, "{e}"),
            ExternalLoadsError::Columns {
                source,
                data_source,
                problems,
            } => {
                write!(
                    f,
                    "{} identifier(s) do not match the columns of {data_source}:",
                    problems.len()
                )?;
                for p in problems {
                    write!(f, "\n  ")?;
                    if !source.is_empty() {
                        write!(f, "{source}:{}: ", p.line)?;
                    }
                    if p.force.is_empty() {
                        write!(f, "ExternalForce at line {}", p.line)?;
                    } else {
                        write!(f, "ExternalForce '{}'", p.force)?;
                    }
                    write!(f, ": {} '{}': {}", p.property, p.identifier, p.message)?;
                }
                Ok(())
            }
        }
    }
}

impl std::error::Error for ExternalLoadsError {}

/// What `parse_xml` finds, with the line of `<datafile>` for messages.
struct ParsedXml {
    forces: Vec<ExternalForceSpec>,
    datafile: Option<String>,
    loads_line: usize,
}

const FORCE_PROPERTIES: &[&str] = &[
    "applied_to_body",
    "force_expressed_in_body",
    "point_expressed_in_body",
    "force_identifier",
    "point_identifier",
    "torque_identifier",
    "data_source_name",
    "isDisabled",
    "appliesForce",
    "components",
];

const LOADS_CHILDREN: &[&str] = &[
    "objects",
    "groups",
    "datafile",
    "defaults",
    "external_loads_model_kinematics_file",
    "lowpass_cutoff_frequency_for_load_kinematics",
];

/// Identifier value: blank or `Unassigned` is none.
fn optional(value: Option<String>) -> Option<String> {
    value.filter(|v| !v.is_empty() && v != "Unassigned")
}

/// `/bodyset/calcn_r` → `calcn_r`, `/ground` → `ground`.
fn body_name(value: &str) -> String {
    let v = value.trim();
    let v = v.strip_prefix("./").unwrap_or(v);
    let v = v.strip_prefix('/').unwrap_or(v);
    v.strip_prefix("bodyset/").unwrap_or(v).to_string()
}

fn parse_bool(text: &str) -> Option<bool> {
    match text.to_ascii_lowercase().as_str() {
        "true" | "1" => Some(true),
        "false" | "0" => Some(false),
        _ => None,
    }
}

fn xml_error(
    source: &str,
    line: Option<usize>,
    element: Option<&str>,
    message: String,
) -> ExternalLoadsError {
    ExternalLoadsError::Xml {
        source: source.to_string(),
        line,
        element: element.map(str::to_string),
        message,
        hint: None,
    }
}

impl ExternalLoadsError {
    /// The same error with a hint (only `Xml` errors carry one directly).
    fn hinted(self, h: impl Into<String>) -> ExternalLoadsError {
        match self {
            ExternalLoadsError::Xml {
                source,
                line,
                element,
                message,
                ..
            } => ExternalLoadsError::Xml {
                source,
                line,
                element,
                message,
                hint: Some(h.into()),
            },
            other => other,
        }
    }
}

/// 1-based line where `node` starts.
fn line_of(node: roxmltree::Node) -> usize {
    node.document().text_pos_at(node.range().start).row as usize
}

/// Text of a property element: its text nodes, trimmed; a child element is an error.
fn text_of(el: roxmltree::Node, source: &str) -> Result<String, ExternalLoadsError> {
    if let Some(child) = el.children().find(|n| n.is_element()) {
        return Err(xml_error(
            source,
            Some(line_of(child)),
            Some(child.tag_name().name()),
            format!(
                "unexpected element inside <{}>: it holds a value",
                el.tag_name().name()
            ),
        ));
    }
    Ok(el
        .children()
        .filter(|n| n.is_text())
        .filter_map(|n| n.text())
        .collect::<String>()
        .trim()
        .to_string())
}

/// A `.sto`/`.mot` text: no markup before an `endheader` line (OpenSim's storage header).
fn looks_like_storage(text: &str) -> bool {
    let body = text.trim_start_matches('\u{feff}').trim_start();
    if body.starts_with('<') {
        return false;
    }
    body.lines()
        .take(200)
        .any(|l| l.trim().eq_ignore_ascii_case("endheader"))
}

fn parse_document(text: &str, source: &str) -> Result<ParsedXml, ExternalLoadsError> {
    let not_loads = "is this an ExternalLoads file (not a model or setup file)?";
    if looks_like_storage(text) {
        return Err(xml_error(
            source,
            Some(1),
            None,
            "this is a motion/storage file (.mot/.sto: a header ending in 'endheader', then \
             columns), not an ExternalLoads .xml"
                .to_string(),
        )
        .hinted(
            "the external loads are the ExternalLoads .xml that names this file in its \
             <datafile> and says which columns act on which body",
        ));
    }
    let doc = roxmltree::Document::parse(text).map_err(|e| {
        xml_error(
            source,
            Some(e.pos().row as usize),
            None,
            format!("malformed XML: {e}"),
        )
    })?;
    let root = doc.root_element();
    let loads = match root.tag_name().name() {
        "OpenSimDocument" => {
            if let Some(v) = root.attribute("Version") {
                let version: i64 = v.trim().parse().map_err(|_| {
                    xml_error(
                        source,
                        Some(line_of(root)),
                        Some("OpenSimDocument"),
                        format!("Version must be an integer, found '{v}'"),
                    )
                })?;
                if version < 20301 {
                    return Err(xml_error(
                        source,
                        Some(line_of(root)),
                        Some("OpenSimDocument"),
                        format!(
                            "ExternalLoads files older than OpenSim 2.3.1 (Version {version} < \
                             20301, PrescribedForce based) are not supported"
                        ),
                    )
                    .hinted("open the file in OpenSim 4 and save it again"));
                }
            }
            let children: Vec<_> = root.children().filter(|n| n.is_element()).collect();
            match children.as_slice() {
                [one] if one.tag_name().name() == "ExternalLoads" => *one,
                [] => {
                    return Err(xml_error(
                        source,
                        Some(line_of(root)),
                        Some("OpenSimDocument"),
                        "empty document: no <ExternalLoads>".to_string(),
                    ))
                }
                [first, ..] => {
                    let other = children
                        .iter()
                        .find(|n| n.tag_name().name() != "ExternalLoads")
                        .unwrap_or(first);
                    let tag = other.tag_name().name();
                    return Err(xml_error(
                        source,
                        Some(line_of(*other)),
                        Some(tag),
                        format!(
                            "expected a single <ExternalLoads> in <OpenSimDocument>, found <{tag}>"
                        ),
                    )
                    .hinted(not_loads));
                }
            }
        }
        "ExternalLoads" => root,
        other => {
            return Err(xml_error(
                source,
                Some(line_of(root)),
                Some(other),
                format!("root element is <{other}>, expected <OpenSimDocument>"),
            )
            .hinted(not_loads))
        }
    };

    let mut forces: Vec<ExternalForceSpec> = Vec::new();
    let mut datafile: Option<String> = None;
    let mut seen_children: Vec<&str> = Vec::new();
    for child in loads.children().filter(|n| n.is_element()) {
        let tag = child.tag_name().name();
        if !LOADS_CHILDREN.contains(&tag) {
            return Err(xml_error(
                source,
                Some(line_of(child)),
                Some(tag),
                format!("unknown element <{tag}> in <ExternalLoads>"),
            )
            .hinted(format!("known elements: {}", LOADS_CHILDREN.join(", "))));
        }
        if seen_children.contains(&tag) {
            return Err(xml_error(
                source,
                Some(line_of(child)),
                Some(tag),
                format!("<{tag}> appears twice in <ExternalLoads>"),
            ));
        }
        seen_children.push(tag);
        match tag {
            "datafile" => datafile = Some(text_of(child, source)?).filter(|d| !d.is_empty()),
            "objects" => {
                for obj in child.children().filter(|n| n.is_element()) {
                    let otag = obj.tag_name().name();
                    if otag != "ExternalForce" {
                        return Err(xml_error(
                            source,
                            Some(line_of(obj)),
                            Some(otag),
                            format!("unknown element <{otag}> in <objects>"),
                        )
                        .hinted("only <ExternalForce> is supported in ExternalLoads"));
                    }
                    let Some(spec) = parse_force(obj, source)? else {
                        continue;
                    };
                    if !spec.name.is_empty() {
                        if let Some(prev) = forces.iter().find(|f| f.name == spec.name) {
                            return Err(xml_error(
                                source,
                                Some(spec.line as usize),
                                Some("ExternalForce"),
                                format!(
                                    "two ExternalForce elements named '{}' (lines {} and {})",
                                    spec.name, prev.line, spec.line
                                ),
                            ));
                        }
                    }
                    forces.push(spec);
                }
            }
            _ => {} // groups, defaults, obsolete kinematics options: ignored like OpenSim
        }
    }
    Ok(ParsedXml {
        forces,
        datafile,
        loads_line: line_of(loads),
    })
}

/// One `<ExternalForce>`; `None` if it is disabled.
fn parse_force(
    obj: roxmltree::Node,
    source: &str,
) -> Result<Option<ExternalForceSpec>, ExternalLoadsError> {
    let line = line_of(obj);
    let name = obj.attribute("name").unwrap_or("").to_string();
    let label = if name.is_empty() {
        format!("ExternalForce at line {line}")
    } else {
        format!("ExternalForce '{name}'")
    };
    let mut values: Vec<(&str, String)> = Vec::new();
    for prop in obj.children().filter(|n| n.is_element()) {
        let ptag = prop.tag_name().name();
        if !FORCE_PROPERTIES.contains(&ptag) {
            return Err(xml_error(
                source,
                Some(line_of(prop)),
                Some(ptag),
                format!("unknown element <{ptag}> in {label}"),
            )
            .hinted(format!(
                "known elements: {}",
                FORCE_PROPERTIES[..FORCE_PROPERTIES.len() - 1].join(", ")
            )));
        }
        if values.iter().any(|(k, _)| *k == ptag) {
            return Err(xml_error(
                source,
                Some(line_of(prop)),
                Some(ptag),
                format!("<{ptag}> appears twice in {label}"),
            ));
        }
        let value = if ptag == "components" {
            String::new() // owned subcomponents: none expected, ignored
        } else {
            text_of(prop, source)?
        };
        if (ptag == "isDisabled" || ptag == "appliesForce") && parse_bool(&value).is_none() {
            return Err(xml_error(
                source,
                Some(line_of(prop)),
                Some(ptag),
                format!("<{ptag}> must be true or false, found '{value}'"),
            ));
        }
        values.push((ptag, value));
    }
    let get = |key: &str| {
        values
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, v)| v.clone())
    };
    let disabled = get("isDisabled").and_then(|v| parse_bool(&v)) == Some(true)
        || get("appliesForce").and_then(|v| parse_bool(&v)) == Some(false);
    if disabled {
        return Ok(None);
    }
    let err = |message: String| xml_error(source, Some(line), Some("ExternalForce"), message);
    let applied_to_body = get("applied_to_body")
        .map(|b| body_name(&b))
        .unwrap_or_default();
    if applied_to_body.is_empty() {
        return Err(err(format!("{label} has no <applied_to_body>")));
    }
    let expressed = |key: &str| {
        get(key)
            .map(|b| body_name(&b))
            .filter(|b| !b.is_empty())
            .unwrap_or_else(|| "ground".to_string())
    };
    let spec = ExternalForceSpec {
        name,
        applied_to_body,
        force_expressed_in_body: expressed("force_expressed_in_body"),
        point_expressed_in_body: expressed("point_expressed_in_body"),
        force_identifier: optional(get("force_identifier")),
        point_identifier: optional(get("point_identifier")),
        torque_identifier: optional(get("torque_identifier")),
        data_source_name: optional(get("data_source_name")),
        line: line as u32,
    };
    if spec.force_identifier.is_none() && spec.torque_identifier.is_none() {
        return Err(err(format!(
            "{label} applies neither a force nor a torque (no force_identifier or \
             torque_identifier)"
        )));
    }
    if spec.force_identifier.is_none() && spec.point_identifier.is_some() {
        return Err(err(format!(
            "{label} has a point_identifier but no force_identifier"
        )));
    }
    Ok(Some(spec))
}

/// Match one identifier against the labels the way OpenSim does (prefix, exactly 3, file order).
fn match_identifier(
    labels: &[String],
    identifier: &str,
) -> Result<[usize; 3], (Vec<String>, String)> {
    let found: Vec<usize> = labels
        .iter()
        .enumerate()
        .filter(|(_, l)| l.starts_with(identifier))
        .map(|(i, _)| i)
        .collect();
    let names: Vec<String> = found.iter().map(|&i| labels[i].clone()).collect();
    let expected: Vec<String> = ["x", "y", "z"]
        .iter()
        .map(|c| format!("{identifier}{c}"))
        .collect();
    let list = |v: &[String]| v.join(", ");
    match found.len() {
        3 => {
            let suffixes: Vec<String> = names
                .iter()
                .map(|n| {
                    n[identifier.len()..]
                        .trim_start_matches(['.', '_'])
                        .to_ascii_lowercase()
                })
                .collect();
            let mut sorted = suffixes.clone();
            sorted.sort();
            if sorted == ["x", "y", "z"] && suffixes != ["x", "y", "z"] {
                return Err((
                    names.clone(),
                    format!(
                        "the columns {} are not in x, y, z order; OpenSim takes them in file \
                         order as x, y, z: reorder the columns",
                        list(&names)
                    ),
                ));
            }
            Ok([found[0], found[1], found[2]])
        }
        0 => Err((
            names,
            format!(
                "no column starts with '{identifier}' (expected {})",
                list(&expected)
            ),
        )),
        n if n < 3 => {
            let missing: Vec<String> = expected
                .iter()
                .filter(|e| !names.contains(e))
                .cloned()
                .collect();
            Err((
                names.clone(),
                format!(
                    "only {n} column(s) start with '{identifier}' ({}); missing: {}",
                    list(&names),
                    list(&missing)
                ),
            ))
        }
        n => Err((
            names.clone(),
            format!(
                "{n} columns start with '{identifier}' ({}); OpenSim matches identifiers by \
                 prefix and needs exactly 3",
                list(&names)
            ),
        )),
    }
}

impl ExternalLoads {
    /// Parse the XML: the enabled forces and the `<datafile>` text (as written, if not empty).
    /// [`ExternalLoads::read`] also loads the datafile.
    pub fn parse_xml(
        text: &str,
        source: &str,
    ) -> Result<(Vec<ExternalForceSpec>, Option<String>), ExternalLoadsError> {
        let parsed = parse_document(text, source)?;
        Ok((parsed.forces, parsed.datafile))
    }

    /// Read the XML and its datafile (relative paths are relative to the XML's folder), and
    /// validate them with [`ExternalLoads::from_parts`].
    pub fn read(xml_path: &Path) -> Result<ExternalLoads, ExternalLoadsError> {
        let source = xml_path.display().to_string();
        let text = read_text(xml_path).map_err(|e| ExternalLoadsError::Xml {
            source: source.clone(),
            line: None,
            element: None,
            message: e.message,
            hint: e.hint.map(|h| h.to_string()),
        })?;
        let parsed = parse_document(&text, &source)?;
        let Some(datafile) = parsed.datafile else {
            return Err(ExternalLoadsError::Xml {
                source,
                line: Some(parsed.loads_line),
                element: Some("ExternalLoads".to_string()),
                message: "no <datafile>: the file with the force columns is not named".to_string(),
                hint: Some("add <datafile>your_grf.mot</datafile> to <ExternalLoads>".to_string()),
            });
        };
        let path = match xml_path.parent() {
            Some(dir) if Path::new(&datafile).is_relative() => dir.join(&datafile),
            _ => PathBuf::from(&datafile),
        };
        let data_text = read_text(&path).map_err(|mut e| {
            e.hint = Some(
                format!(
                    "<datafile> '{datafile}' in {source}; relative paths are resolved against \
                     the XML's folder"
                )
                .into(),
            );
            ExternalLoadsError::Data(e)
        })?;
        let data = Storage::parse(&data_text, &path.display().to_string())?;
        let mut loads = ExternalLoads::from_parts(parsed.forces, data).map_err(|e| match e {
            ExternalLoadsError::Columns {
                data_source,
                problems,
                ..
            } => ExternalLoadsError::Columns {
                source: source.clone(),
                data_source,
                problems,
            },
            other => other,
        })?;
        loads.datafile = Some(path);
        Ok(loads)
    }

    /// Assemble and validate: every identifier of every force must select exactly 3 columns of
    /// `data` (see the module doc); all problems are reported together. `datafile` is `None`.
    pub fn from_parts(
        forces: Vec<ExternalForceSpec>,
        data: Storage,
    ) -> Result<ExternalLoads, ExternalLoadsError> {
        let mut problems = Vec::new();
        let mut columns = Vec::new();
        for spec in &forces {
            let mut pick = |property: &str, identifier: &Option<String>| -> Option<[usize; 3]> {
                let id = identifier.as_deref()?;
                match match_identifier(&data.labels, id) {
                    Ok(c) => Some(c),
                    Err((found, message)) => {
                        problems.push(ColumnProblem {
                            force: spec.name.clone(),
                            line: spec.line,
                            property: property.to_string(),
                            identifier: id.to_string(),
                            expected: ["x", "y", "z"].iter().map(|c| format!("{id}{c}")).collect(),
                            found,
                            message,
                        });
                        None
                    }
                }
            };
            let c = ExternalForceColumns {
                force: pick("force_identifier", &spec.force_identifier),
                point: pick("point_identifier", &spec.point_identifier),
                torque: pick("torque_identifier", &spec.torque_identifier),
            };
            columns.push(c);
        }
        if !problems.is_empty() {
            return Err(ExternalLoadsError::Columns {
                source: String::new(),
                data_source: data.source.clone(),
                problems,
            });
        }
        for c in &columns {
            for (cols, bound, what) in [
                (c.force, PLAUSIBLE_GRF_FORCE, "N (force)"),
                (c.point, PLAUSIBLE_GRF_POINT, "m (point)"),
                (c.torque, PLAUSIBLE_GRF_FORCE, "N·m (torque)"),
            ] {
                for k in cols.into_iter().flatten() {
                    let col = data.column_at(k);
                    if let Some(r) = col.iter().position(|v| !v.is_finite() || v.abs() > bound) {
                        return Err(ExternalLoadsError::Data(
                            StorageError::new(
                                data.source.clone(),
                                format!(
                                    "at time {} s the value {:e} is physically absurd (plausible \
                                     range |value| <= {bound:e} {what})",
                                    data.time[r], col[r]
                                ),
                            )
                            .in_column(data.labels[k].clone())
                            .with_hint(
                                "no real ground reaction reaches this: check the file (a \
                                 corrupted value, a wrong unit or a column of another quantity)",
                            ),
                        ));
                    }
                }
            }
        }
        Ok(ExternalLoads {
            forces,
            datafile: None,
            data,
            columns,
        })
    }

    /// Column indices (for `self.data.column_at`) of force `i`'s force, point and torque x, y, z.
    /// Panics if `i >= forces.len()`. Built by `from_parts`: after changing `forces` or `data`,
    /// rebuild with `from_parts`.
    pub fn columns(&self, i: usize) -> ExternalForceColumns {
        self.columns[i]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<OpenSimDocument Version="20302">
	<ExternalLoads name="Ex2">
		<objects>
			<ExternalForce name="right">
				<isDisabled> false </isDisabled>
				<applied_to_body> calcn_r </applied_to_body>
				<force_expressed_in_body> ground </force_expressed_in_body>
				<point_expressed_in_body> ground </point_expressed_in_body>
				<!--a comment-->
				<force_identifier> ground_force_v </force_identifier>
				<point_identifier> ground_force_p </point_identifier>
				<torque_identifier> ground_torque_ </torque_identifier>
				<data_source_name> Unassigned </data_source_name>
			</ExternalForce>
			<ExternalForce name="left">
				<appliesForce>true</appliesForce>
				<applied_to_body>/bodyset/calcn_l</applied_to_body>
				<force_identifier>1_ground_force_v</force_identifier>
				<point_identifier/>
				<torque_identifier>Unassigned</torque_identifier>
			</ExternalForce>
		</objects>
		<groups/>
		<datafile> grf.mot </datafile>
		<defaults><Junk><a>1</a></Junk></defaults>
	</ExternalLoads>
</OpenSimDocument>
"#;

    const GRF: &str = "grf\nversion=1\nnRows=2\nnColumns=13\ninDegrees=yes\nendheader\n\
        time\tground_force_vx\tground_force_vy\tground_force_vz\tground_force_px\tground_force_py\tground_force_pz\t\
        1_ground_force_vx\t1_ground_force_vy\t1_ground_force_vz\tground_torque_x\tground_torque_y\tground_torque_z\n\
        0\t1\t2\t3\t4\t5\t6\t7\t8\t9\t10\t11\t12\n0.1\t1\t2\t3\t4\t5\t6\t7\t8\t9\t10\t11\t12\n";

    fn xml_err(text: &str) -> ExternalLoadsError {
        ExternalLoads::parse_xml(text, "l.xml").expect_err("should fail")
    }

    fn xml_line(e: &ExternalLoadsError) -> Option<usize> {
        match e {
            ExternalLoadsError::Xml { line, .. } => *line,
            _ => panic!("not an Xml error: {e}"),
        }
    }

    #[test]
    fn parses_opensim_file() {
        let (forces, datafile) = ExternalLoads::parse_xml(XML, "l.xml").unwrap();
        assert_eq!(datafile.as_deref(), Some("grf.mot"));
        assert_eq!(forces.len(), 2);
        let r = &forces[0];
        assert_eq!(r.name, "right");
        assert_eq!(r.applied_to_body, "calcn_r");
        assert_eq!(r.force_identifier.as_deref(), Some("ground_force_v"));
        assert_eq!(r.point_identifier.as_deref(), Some("ground_force_p"));
        assert_eq!(r.torque_identifier.as_deref(), Some("ground_torque_"));
        assert_eq!(r.data_source_name, None);
        assert_eq!(r.line, 5);
        let l = &forces[1];
        assert_eq!(l.applied_to_body, "calcn_l");
        assert_eq!(l.force_expressed_in_body, "ground");
        assert_eq!(l.point_expressed_in_body, "ground");
        assert_eq!(
            (l.point_identifier.clone(), l.torque_identifier.clone()),
            (None, None)
        );
        assert_eq!(l.line, 16);
    }

    #[test]
    fn columns_by_prefix() {
        let (forces, _) = ExternalLoads::parse_xml(XML, "l.xml").unwrap();
        let data = Storage::parse(GRF, "grf.mot").unwrap();
        let loads = ExternalLoads::from_parts(forces, data).unwrap();
        let c = loads.columns(0);
        assert_eq!(c.force, Some([0, 1, 2]));
        assert_eq!(c.point, Some([3, 4, 5]));
        assert_eq!(c.torque, Some([9, 10, 11]));
        assert_eq!(loads.data.labels[c.torque.unwrap()[2]], "ground_torque_z");
        let c = loads.columns(1);
        assert_eq!((c.force, c.point, c.torque), (Some([6, 7, 8]), None, None));
    }

    #[test]
    fn missing_columns_are_all_listed() {
        let (forces, _) = ExternalLoads::parse_xml(XML, "l.xml").unwrap();
        let text = GRF.replace("\tground_torque_z", "\tother");
        let data = Storage::parse(
            &text.replace("1_ground_force_v", "2_ground_force_v"),
            "grf.mot",
        )
        .unwrap();
        let e = ExternalLoads::from_parts(forces, data).unwrap_err();
        let ExternalLoadsError::Columns {
            problems,
            data_source,
            ..
        } = &e
        else {
            panic!("{e}");
        };
        assert_eq!(data_source, "grf.mot");
        assert_eq!(problems.len(), 2);
        assert_eq!(problems[0].property, "torque_identifier");
        assert!(
            problems[0].message.contains("missing: ground_torque_z"),
            "{e}"
        );
        assert_eq!(problems[1].force, "left");
        assert!(problems[1]
            .message
            .contains("no column starts with '1_ground_force_v'"));
        assert!(problems[1]
            .message
            .contains("1_ground_force_vx, 1_ground_force_vy"));
        let shown = e.to_string();
        assert!(
            shown.contains("ExternalForce 'right': torque_identifier 'ground_torque_'"),
            "{shown}"
        );
    }

    #[test]
    fn too_many_and_misordered_columns() {
        let labels: Vec<String> = ["F_x", "F_y", "F_z", "Fp_x"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let (_, m) = match_identifier(&labels, "F").unwrap_err();
        assert!(m.contains("4 columns start with 'F'"), "{m}");
        let labels: Vec<String> = ["F.Z", "F.Y", "F.X"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let (_, m) = match_identifier(&labels, "F").unwrap_err();
        assert!(m.contains("not in x, y, z order"), "{m}");
        let labels: Vec<String> = ["F.X", "F.Y", "F.Z"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        assert_eq!(match_identifier(&labels, "F").unwrap(), [0, 1, 2]);
        let labels: Vec<String> = ["F1", "F2", "F3"].iter().map(|s| s.to_string()).collect();
        assert_eq!(match_identifier(&labels, "F").unwrap(), [0, 1, 2]);
    }

    #[test]
    fn disabled_forces_are_left_out() {
        let text = XML.replace(
            "<isDisabled> false </isDisabled>",
            "<isDisabled>true</isDisabled>",
        );
        let (forces, _) = ExternalLoads::parse_xml(&text, "l.xml").unwrap();
        assert_eq!(forces.len(), 1);
        assert_eq!(forces[0].name, "left");
        let text = XML.replace(
            "<appliesForce>true</appliesForce>",
            "<appliesForce>false</appliesForce>",
        );
        assert_eq!(ExternalLoads::parse_xml(&text, "l.xml").unwrap().0.len(), 1);
        let text = XML.replace(
            "<appliesForce>true</appliesForce>",
            "<appliesForce>maybe</appliesForce>",
        );
        assert_eq!(xml_line(&xml_err(&text)), Some(17));
    }

    #[test]
    fn malformed_xml_has_line() {
        let text = XML.replace(
            "</force_identifier>\n\t\t\t\t<point",
            "</force_identifer>\n\t\t\t\t<point",
        );
        let e = xml_err(&text);
        assert_eq!(xml_line(&e), Some(11));
        assert!(e.to_string().starts_with("l.xml:11: malformed XML"), "{e}");
    }

    #[test]
    fn unknown_elements() {
        let text = XML.replace(
            "<point_identifier/>",
            "<point_identifer>p</point_identifer>",
        );
        let e = xml_err(&text);
        assert_eq!(xml_line(&e), Some(20));
        assert!(
            e.to_string()
                .contains("unknown element <point_identifer> in ExternalForce 'left'"),
            "{e}"
        );
        let text = XML.replace("<groups/>", "<grups/>");
        assert!(xml_err(&text)
            .to_string()
            .contains("unknown element <grups> in <ExternalLoads>"));
        let text = XML
            .replace(
                "<ExternalForce name=\"left\">",
                "<PrescribedForce name=\"left\">",
            )
            .replace(
                "</ExternalForce>\n\t\t</objects>",
                "</PrescribedForce>\n\t\t</objects>",
            );
        let e = xml_err(&text);
        assert!(
            e.to_string()
                .contains("unknown element <PrescribedForce> in <objects>"),
            "{e}"
        );
        let text = XML.replace(
            "<applied_to_body> calcn_r </applied_to_body>",
            "<applied_to_body> <b/> </applied_to_body>",
        );
        assert!(xml_err(&text)
            .to_string()
            .contains("unexpected element inside <applied_to_body>"));
        let text = XML.replace("<groups/>", "<groups/><groups/>");
        assert!(xml_err(&text).to_string().contains("appears twice"));
    }

    #[test]
    fn invalid_forces() {
        let text = XML.replace("<applied_to_body>/bodyset/calcn_l</applied_to_body>", "");
        let e = xml_err(&text);
        assert_eq!(xml_line(&e), Some(16));
        assert!(e.to_string().contains("'left' has no <applied_to_body>"));
        let text = XML.replace("<force_identifier>1_ground_force_v</force_identifier>", "");
        assert!(xml_err(&text)
            .to_string()
            .contains("neither a force nor a torque"));
        let text = XML
            .replace(
                "<force_identifier>1_ground_force_v</force_identifier>",
                "<torque_identifier>t</torque_identifier>",
            )
            .replace("<torque_identifier>Unassigned</torque_identifier>", "");
        let (forces, _) = ExternalLoads::parse_xml(&text, "l.xml").unwrap();
        assert_eq!(forces[1].force_identifier, None);
        assert_eq!(forces[1].torque_identifier.as_deref(), Some("t"));
        let text = XML.replace(
            "<force_identifier> ground_force_v </force_identifier>",
            "<force_identifier> </force_identifier>",
        );
        assert!(xml_err(&text)
            .to_string()
            .contains("point_identifier but no force_identifier"));
        let text = XML.replace("name=\"left\"", "name=\"right\"");
        assert!(xml_err(&text)
            .to_string()
            .contains("two ExternalForce elements named 'right'"));
    }

    #[test]
    fn document_level_errors() {
        let e = xml_err(&XML.replace("Version=\"20302\"", "Version=\"20200\""));
        assert!(e.to_string().contains("older than OpenSim 2.3.1"), "{e}");
        let e = xml_err("<OpenSimDocument Version=\"40000\"><Model name=\"m\"/></OpenSimDocument>");
        assert!(e.to_string().contains("found <Model>"), "{e}");
        let e = xml_err("<Model/>");
        assert!(e.to_string().contains("root element is <Model>"), "{e}");
        // A bare ExternalLoads root is accepted; no datafile is None.
        let (forces, datafile) =
            ExternalLoads::parse_xml("<ExternalLoads><objects/><datafile/></ExternalLoads>", "x")
                .unwrap();
        assert!(forces.is_empty());
        assert_eq!(datafile, None);
    }

    #[test]
    fn read_reports_missing_datafile() {
        let dir = std::env::temp_dir().join(format!("gaitdecomp_el_test_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let xml = dir.join("loads.xml");
        std::fs::write(&xml, XML).unwrap();
        let e = ExternalLoads::read(&xml).unwrap_err();
        let ExternalLoadsError::Data(se) = &e else {
            panic!("{e}")
        };
        assert!(se.source.ends_with("grf.mot"));
        assert!(se.message.contains("cannot read"));
        assert!(se
            .hint
            .as_ref()
            .unwrap()
            .to_string()
            .contains("XML's folder"));
        std::fs::write(dir.join("grf.mot"), GRF).unwrap();
        let loads = ExternalLoads::read(&xml).unwrap();
        assert_eq!(
            loads.datafile.as_deref(),
            Some(dir.join("grf.mot").as_path())
        );
        assert_eq!(loads.data.n_rows(), 2);
        std::fs::write(&xml, XML.replace("<datafile> grf.mot </datafile>", "")).unwrap();
        let e = ExternalLoads::read(&xml).unwrap_err();
        assert!(e.to_string().contains("no <datafile>"), "{e}");
        let e = ExternalLoads::read(&dir.join("absent.xml")).unwrap_err();
        assert!(e.to_string().contains("cannot read"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
