//! The HTML gait report (issue #14): one self-contained file a clinician reads — inline SVG
//! and CSS, no script needed to see it, no network, A4 print — drawn from the result document
//! of an induced position analysis, which it embeds (`<script type="application/json"
//! id="gaitdecomp-result">`) so that every printed number can be traced to it: each carries
//! `data-value`, `data-source` (JSON pointers into the embedded document), `data-scale` and
//! `data-precision` ([`svg::Printed`]).
//!
//! Pure: a document and a [`Context`] in, a string out; no I/O.
//!
//! # Why hand-written SVG, not plotters
//!
//! plotters (0.3.7, well kept) has an SVG backend, and it was considered. It was not used
//! because what this report needs of its figures is what plotters does not give: (1) every
//! printed number must carry `data-*` attributes tracing it to the document — plotters' SVG
//! backend writes its own `<text>` elements and has no way to add attributes to them; (2) the
//! figures are horizontal bars with a value at each bar's end, paired swing/stance bars, and a
//! few lines with end labels — the geometry is ~20 lines per chart kind, less than configuring
//! plotters' mesh, label areas and styles to look the same; (3) plotters' text layout
//! measures fonts (font-kit / ab_glyph features, system fonts) while the SVG here leaves text
//! to the browser, which prints it crisply at any size. The hand-written path (`svg.rs`) is
//! ~450 lines, has no dependency, and its output is stable byte for byte (the CLI and the
//! service give the same file).

pub mod figures;
pub mod svg;
pub mod view;

use std::fmt::Write;

use serde::Deserialize;
use serde_json::{Map, Value};

use crate::analysis::conventions::flexion_sign;
use crate::model::Model;
use figures::{Figure, Focus};
use svg::{esc, Printed};
use view::ResultView;

/// What a coordinate's sign means in the model, in words.
#[derive(Debug, Clone)]
pub struct Convention {
    pub coordinate: String,
    /// The movement of negative values ("flexion") and of positive ones ("extension").
    pub negative: String,
    pub positive: String,
    /// E.g. "knee flexion is negative knee_angle_r".
    pub statement: String,
    /// When the sign was assumed, not read from the model's range: why.
    pub note: Option<String>,
}

/// What the report says besides the document: the model and the trial it came from.
#[derive(Debug, Clone)]
pub struct Context {
    /// The model's own name (`<Model name=...>`).
    pub model_name: String,
    /// Where the model came from (its file name, or the service's model id).
    pub model_source: String,
    /// The trial (the kinematics file's name), or how it was sent.
    pub trial: String,
    pub coordinates: usize,
    pub muscles: usize,
    /// The knee, hip and ankle coordinates' conventions.
    pub conventions: Vec<Convention>,
}

impl Context {
    /// The context of a model: its name, size and the flexion conventions of its knee, hip and
    /// ankle coordinates (read from the model, `analysis/conventions.rs`).
    pub fn for_model(
        model: &Model,
        model_source: impl Into<String>,
        trial: impl Into<String>,
    ) -> Context {
        let conventions = (0..model.n_coordinates())
            .filter_map(|k| flexion_sign(model, k))
            .map(|f| {
                let (toward, away) = f.joint.movements();
                let (negative, positive) = if f.sign.signum() < 0.0 {
                    (toward, away)
                } else {
                    (away, toward)
                };
                Convention {
                    coordinate: f.coordinate.clone(),
                    negative: negative.into(),
                    positive: positive.into(),
                    statement: f.convention(),
                    note: f.note(),
                }
            })
            .collect();
        Context {
            model_name: model.name.clone(),
            model_source: model_source.into(),
            trial: trial.into(),
            coordinates: model.n_coordinates(),
            muscles: model
                .forces
                .iter()
                .filter(|f| f.actuator_kind() == Some("muscle"))
                .count(),
            conventions,
        }
    }
}

/// The document could not be read as an induced-positions result.
#[derive(Debug, Clone)]
pub struct ReportError(pub String);

impl std::fmt::Display for ReportError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "the result document cannot be reported: {}", self.0)
    }
}

impl std::error::Error for ReportError {}

/// The document without the per-frame series (what `--no-time-series` and the service's
/// default leave out): `analyze --no-time-series --report` runs with the reconstruction's
/// series (Fig. 1 needs them) and gives the JSON back as it was asked for.
pub fn without_time_series(doc: &mut Value) {
    let Value::Object(m) = doc else { return };
    m.shift_remove("time_series");
    for key in ["joint_moment_decomposition"] {
        if let Some(Value::Object(d)) = m.get_mut(key) {
            d.shift_remove("time_series");
        }
    }
    if let Some(Value::Object(v)) = m.get_mut("induced_velocities") {
        v.shift_remove("time_series");
        v.shift_remove("layout");
    }
    if let Some(Value::Object(d)) = m.get_mut("joint_moment_decomposition") {
        if let Some(Value::Object(v)) = d.get_mut("induced_velocities") {
            v.shift_remove("time_series");
            v.shift_remove("layout");
        }
    }
}

/// The document embedded in the report: all of it but the per-contributor series (nearly all
/// of its size: 10 MB for the fixture's 144 frames), which no figure draws. The observed,
/// reconstructed, initial-velocity and residual series that Fig. 1 draws stay.
fn embedded(doc: &Value) -> Value {
    fn series_without_contributors(v: &Value) -> Value {
        match v {
            Value::Object(m) => Value::Object(
                m.iter()
                    .filter(|(k, _)| k.as_str() != "contributors")
                    .map(|(k, v)| (k.clone(), v.clone()))
                    .collect(),
            ),
            other => other.clone(),
        }
    }
    fn decomposition(m: &Map<String, Value>) -> Map<String, Value> {
        m.iter()
            .map(|(k, v)| {
                let v = match k.as_str() {
                    "time_series" => series_without_contributors(v),
                    "induced_velocities" => series_without_time_series(v),
                    "joint_moment_decomposition" => match v {
                        Value::Object(d) => Value::Object(decomposition(d)),
                        other => other.clone(),
                    },
                    _ => v.clone(),
                };
                (k.clone(), v)
            })
            .collect()
    }
    fn series_without_time_series(v: &Value) -> Value {
        match v {
            Value::Object(m) => Value::Object(
                m.iter()
                    .filter(|(k, _)| k.as_str() != "time_series" && k.as_str() != "layout")
                    .map(|(k, v)| (k.clone(), v.clone()))
                    .collect(),
            ),
            other => other.clone(),
        }
    }
    match doc {
        Value::Object(m) => Value::Object(decomposition(m)),
        other => other.clone(),
    }
}

/// JSON inside `<script>`: every `<` written as `\u003c` (valid JSON), so that no `</script>`
/// or `<!--` in a string (a warning, a name) can end or change the script element.
fn script_json(v: &Value) -> String {
    serde_json::to_string(v)
        .unwrap_or_else(|_| "null".into())
        .replace('<', "\\u003c")
}

const CSS: &str = r#"
@page { size: A4; margin: 12mm 12mm 14mm 12mm; }
* { box-sizing: border-box; }
body { font-family: Helvetica, Arial, sans-serif; color: #000; background: #fff; margin: 0 auto; max-width: 190mm; padding: 6mm 0; font-size: 10.5pt; line-height: 1.35; }
h1 { font-size: 16pt; margin: 0 0 2mm 0; }
h2 { font-size: 12pt; margin: 5mm 0 2mm 0; border-bottom: 1px solid #999; }
p.check { font-size: 11pt; padding: 2.5mm 3mm; margin: 0 0 3mm 0; border-left: 2.5mm solid; }
p.check.valid { border-color: #009E73; background: #eef8f4; }
p.check.invalid { border-color: #D55E00; background: #fdf0e8; font-weight: bold; }
table.header { border-collapse: collapse; width: 100%; font-size: 9.5pt; }
table.header th { text-align: left; vertical-align: top; width: 34mm; padding: 0.8mm 2mm 0.8mm 0; }
table.header td { padding: 0.8mm 0; }
ul.warnings { font-size: 9.5pt; margin: 1mm 0; padding-left: 5mm; }
figure { margin: 4mm 0; break-inside: avoid; page-break-inside: avoid; }
figure svg { display: block; width: 100%; height: auto; }
figcaption { font-size: 9pt; margin-top: 1.5mm; }
svg text { fill: #000; }
svg .panel-title { font-weight: bold; font-size: 12px; }
svg .label { font-size: 11px; }
svg .sublabel { font-size: 9.5px; fill: #444; }
svg .tick { font-size: 9.5px; fill: #444; }
svg .note { font-size: 9px; fill: #444; }
svg .direction { font-size: 10px; font-style: italic; }
svg .axis-title { font-size: 10.5px; }
svg .missing { font-size: 12px; font-style: italic; }
footer { font-size: 8.5pt; color: #444; margin-top: 6mm; border-top: 1px solid #999; padding-top: 2mm; }
@media print { body { padding: 0; } h2 { break-after: avoid; } }
"#;

/// The swing knee (its name, index and convention) and the limb letters.
fn focus<'a>(v: &'a ResultView, ctx: &'a Context) -> Option<Focus<'a>> {
    let side = v.events.side.as_deref()?;
    let (swing, stance) = match side {
        "r" => ("r", "l"),
        "l" => ("l", "r"),
        _ => return None,
    };
    let name = format!("knee_angle_{swing}");
    let index = v.coordinates.iter().position(|c| *c == name)?;
    Some(Focus {
        coordinate: v.coordinates[index].as_str(),
        index,
        convention: ctx.conventions.iter().find(|c| c.coordinate == name),
        swing,
        stance,
    })
}

/// The report's first paragraph: the reconstruction check, in words.
fn check_paragraph(v: &ResultView, ctx: &Context) -> String {
    let c = &v.reconstruction_check;
    let threshold = c.threshold.rotational_deg.unwrap_or(f64::NAN);
    let tm = c.threshold.translational_m.unwrap_or(f64::NAN);
    let grouped = v
        .grouped_at_t1
        .as_ref()
        .unwrap_or(&v.joint_moment_decomposition.grouped_at_t1);
    let base = if v.grouped_at_t1.is_some() {
        "/grouped_at_t1"
    } else {
        "/joint_moment_decomposition/grouped_at_t1"
    };
    let unit_of = |name: &str| {
        if name.starts_with("pelvis_t") {
            " m"
        } else {
            "\u{b0}"
        }
    };
    // the knee first, then the hip and the ankle (the swing side's: what validity is about)
    let rank = |k: &str| {
        ["knee", "hip", "ankle"]
            .iter()
            .position(|j| k.starts_with(j))
            .unwrap_or(3)
    };
    let mut ordered: Vec<(&String, &std::collections::BTreeMap<String, view::Num>)> =
        grouped.iter().collect();
    ordered.sort_by_key(|(k, _)| rank(k));
    if c.valid {
        let parts: Vec<String> = ordered
            .into_iter()
            .filter_map(|(coord, g)| {
                let r = g.get("residual")?.as_ref().copied()?;
                let p = Printed::one(
                    r,
                    format!("{base}/{}/residual", svg::seg(coord)),
                    svg::decimals_for(r, 2),
                )
                .unit(unit_of(coord));
                Some(format!("{} {}", esc(coord), p.html()))
            })
            .collect();
        let residuals = if parts.is_empty() {
            String::new()
        } else {
            format!(
                " Residual at t1 (observed − sum of all terms): {}.",
                parts.join(", ")
            )
        };
        return format!(
            r#"<p class="check valid" id="reconstruction-check"><b>Reconstruction check: valid.</b> The contributions add up to the observed motion ({}: {}; threshold {threshold}° / {tm} m).{residuals}</p>"#,
            esc(&c.analysis),
            esc(&c.valid_means)
        );
    }
    let mut exceeding: Vec<(&String, f64)> = c
        .residuals_exceeding_at_t1
        .iter()
        .filter_map(|(k, x)| Some((k, x.as_ref().copied()?)))
        .collect();
    // the swing knee, hip and ankle first: the validity is about them
    let focus_names: Vec<&str> = grouped.keys().map(String::as_str).collect();
    exceeding.sort_by_key(|(k, _)| (!focus_names.contains(&k.as_str()), rank(k)));
    let listed: Vec<String> = exceeding
        .iter()
        .take(6)
        .map(|(k, x)| {
            let p = Printed::one(
                *x,
                format!(
                    "/reconstruction_check/residuals_exceeding_at_t1/{}",
                    svg::seg(k)
                ),
                2,
            )
            .unit(unit_of(k));
            format!("{} {}", esc(k), p.html())
        })
        .collect();
    let more = exceeding.len().saturating_sub(6);
    let more = if more > 0 {
        format!(" and {more} other coordinate(s)")
    } else {
        String::new()
    };
    let _ = ctx;
    // why, for the first coordinate listed: the three parts of its residual
    let (breakdown, bbase) = match (&v.residual_breakdown_at_t1, v.grouped_at_t1.is_some()) {
        (Some(b), true) => (Some(b), "/residual_breakdown_at_t1"),
        _ => (
            v.joint_moment_decomposition
                .residual_breakdown_at_t1
                .as_ref(),
            "/joint_moment_decomposition/residual_breakdown_at_t1",
        ),
    };
    let why = exceeding
        .first()
        .and_then(|(name, _)| {
            let k = v.coordinates.iter().position(|c| c == *name)?;
            let b = breakdown?;
            let part = |xs: &[view::Num], key: &str, sign: f64| {
                let x = xs.get(k).copied().flatten().unwrap_or(f64::NAN);
                Printed::sum(&[x], vec![format!("{bbase}/{key}/{k}")], sign, 2).unit(unit_of(name))
            };
            let model_vs_measured = part(&b.total_vs_measured_udot, "total_vs_measured_udot", -1.0);
            let integration = part(
                &b.integration_of_measured_udot_vs_observed,
                "integration_of_measured_udot_vs_observed",
                1.0,
            );
            let superposition = part(&b.superposition, "superposition", -1.0);
            if let Some(split) = &b.total_vs_measured_udot_split {
                // the model-vs-measured part in two: the forces against the inverse-dynamics
                // moments, and what the contact model leaves with those moments
                let forces = part(
                    &split.actuators_vs_joint_moments,
                    "total_vs_measured_udot_split/actuators_vs_joint_moments",
                    -1.0,
                );
                let contact = part(
                    &split.joint_moments_vs_measured_udot,
                    "total_vs_measured_udot_split/joint_moments_vs_measured_udot",
                    -1.0,
                );
                let caveat = if split.same_contact_sets {
                    ""
                } else {
                    " (the two analyses did not enforce the same contact equations at every frame, so this split is only indicative)"
                };
                return Some(format!(
                    " Why, for {}: {} of its residual is the accelerations the model computes differing from the measured accelerations (the inputs are not dynamically consistent): {} because the actuator forces do not produce the net joint moments of the measured motion (inverse dynamics with the measured ground reaction), and {} because the measured motion and ground reaction do not satisfy the contact model's equations (e.g. a foot that slides or turns on the ground; the net-joint-moment decomposition's own part){caveat}; {} is the measured accelerations integrated twice differing from the observed angle (the kinematics' own consistency, and the integration), {} the sum of the contributions differing from their total (superposition).",
                    esc(name),
                    model_vs_measured.html(),
                    forces.html(),
                    contact.html(),
                    integration.html(),
                    superposition.html()
                ));
            }
            Some(format!(
                " Why, for {}: {} of its residual is the accelerations the model computes from the forces and the ground reaction differing from the measured accelerations (the inputs are not dynamically consistent), {} the measured accelerations integrated twice differing from the observed angle (the kinematics' own consistency, and the integration), {} the sum of the contributions differing from their total (superposition).",
                esc(name),
                model_vs_measured.html(),
                integration.html(),
                superposition.html()
            ))
        })
        .unwrap_or_default();
    format!(
        r#"<p class="check invalid" id="reconstruction-check">Reconstruction check: NOT valid. The contributions do not add up to the observed motion: the residual at t1 (observed − sum of all terms) is above the threshold of {threshold}° ({tm} m) for {}{more}.{why} This decomposition does not explain the observed movement: read the figures below as a diagnosis of the inputs, not as the causes of the motion.</p>"#,
        listed.join(", ")
    )
}

fn header_table(v: &ResultView, ctx: &Context) -> String {
    let mut rows: Vec<(&str, String)> = Vec::new();
    rows.push((
        "Model",
        format!(
            "{} ({}; {} coordinates, {} muscles)",
            esc(&ctx.model_name),
            esc(&ctx.model_source),
            ctx.coordinates,
            ctx.muscles
        ),
    ));
    rows.push(("Trial", esc(&ctx.trial)));
    let t0 = v.events.t0_s.unwrap_or(f64::NAN);
    let t1 = v.events.t1_s.unwrap_or(f64::NAN);
    let side = match v.events.side.as_deref() {
        Some("r") => "right",
        Some("l") => "left",
        _ => "not known",
    };
    let inferred = if v.events.side_inferred_from_ground_reaction {
        " (inferred from the ground reaction)"
    } else {
        ""
    };
    rows.push(("Swing limb", format!("{side}{inferred}")));
    let mut how = esc(&v.events.rule);
    if let Some(t) = v.events.t_toe_off_grf_s {
        how += &format!("; toe-off in the ground reaction at {t:.3} s");
    }
    for n in &v.events.notes {
        how += &format!("; {}", esc(n));
    }
    rows.push((
        "Interval",
        format!(
            "{t0:.3}–{t1:.3} s ({:.0} ms, {} frames: {}). {how}",
            (t1 - t0) * 1e3,
            v.processing.frames,
            match v.processing.frame_stride_rows {
                0 | 1 => "every kinematics row".to_string(),
                n => format!("one kinematics row in {n} (stride)"),
            }
        ),
    ));
    rows.push(("Contact model", esc(&v.processing.contact)));
    rows.push((
        "Integration",
        format!(
            "{} — {}",
            esc(&v.processing.integration),
            esc(&v.method.integration)
        ),
    ));
    rows.push(("Kinematics", esc(&v.processing.kinematics)));
    let forces = if v.forces.estimated {
        let share = v
            .forces
            .reserve_share
            .as_ref()
            .and_then(|r| r.max)
            .map(|m| {
                format!(
                    "; reserves and residuals carry up to {:.0} % of the joint moments",
                    100.0 * m
                )
            })
            .unwrap_or_default();
        format!(
            "<b>ESTIMATED by static optimization</b>, not measured ({} of {} frames at a verified optimum{share}). {}",
            v.forces.optimal_frames.map_or("?".into(), |n| n.to_string()),
            v.forces.frames.map_or("?".into(), |n| n.to_string()),
            esc(v.forces.method.as_deref().unwrap_or(""))
        )
    } else if v.forces.given == Some(true) {
        "given (the trial's actuator force file)".into()
    } else {
        "none given: only the decomposition by net joint moment (Fig. 4)".into()
    };
    rows.push(("Muscle forces", forces));
    let shown: Vec<&Convention> = ctx
        .conventions
        .iter()
        .filter(|c| {
            v.grouped_at_t1
                .as_ref()
                .unwrap_or(&v.joint_moment_decomposition.grouped_at_t1)
                .contains_key(&c.coordinate)
        })
        .collect();
    if !shown.is_empty() {
        let mut ordered = shown.clone();
        ordered.sort_by_key(|c| {
            ["knee", "hip", "ankle"]
                .iter()
                .position(|j| c.coordinate.starts_with(j))
                .unwrap_or(3)
        });
        let statements: Vec<String> = ordered.iter().map(|c| esc(&c.statement)).collect();
        let notes: Vec<String> = ordered
            .iter()
            .filter_map(|c| c.note.as_ref())
            .map(|n| esc(n))
            .collect();
        let notes = if notes.is_empty() {
            String::new()
        } else {
            format!(r#"<br><small>{}</small>"#, notes.join("; "))
        };
        rows.push((
            "Sign convention",
            format!("<b>in this model {}</b>. Angles in degrees; every axis says which direction is which movement.{notes}", statements.join("; ")),
        ));
    }
    rows.push((
        "Software",
        format!(
            "{} {} — {}",
            esc(&v.generator.software),
            esc(&v.generator.version),
            esc(&v.generator.analysis)
        ),
    ));
    let mut s = String::from(r#"<table class="header">"#);
    for (k, val) in rows {
        let _ = write!(s, "<tr><th>{k}</th><td>{val}</td></tr>");
    }
    s.push_str("</table>");
    s
}

fn figure(n: usize, title: &str, f: Figure) -> String {
    format!(
        r#"<figure id="fig{n}">{}<figcaption><b>Fig. {n}. {}</b> {}</figcaption></figure>"#,
        f.svg,
        esc(title),
        esc(&f.caption)
    )
}

/// The report of an induced-positions document (the `analyze` document, with its time series
/// for Fig. 1).
pub fn render(doc: &Value, ctx: &Context) -> Result<String, ReportError> {
    let v = ResultView::deserialize(doc).map_err(|e| ReportError(e.to_string()))?;
    let mut h = String::with_capacity(1 << 20);
    let f = focus(&v, ctx);
    let title = match &f {
        Some(f) => format!(
            "Induced position analysis: {} swing, {}",
            if f.swing == "r" { "right" } else { "left" },
            f.coordinate
        ),
        None => "Induced position analysis".to_string(),
    };
    let _ = write!(
        h,
        r#"<!DOCTYPE html><html lang="en"><head><meta charset="utf-8"><meta name="viewport" content="width=device-width, initial-scale=1"><meta name="generator" content="{} {}"><title>{}</title><style>{CSS}</style></head><body>"#,
        esc(&v.generator.software),
        esc(&v.generator.version),
        esc(&format!("{title} — {}", ctx.trial))
    );
    let _ = write!(h, "<h1>{}</h1>", esc(&title));
    h.push_str(&check_paragraph(&v, ctx));
    h.push_str(&header_table(&v, ctx));
    h.push_str("<h2>Warnings</h2>");
    if v.warnings.is_empty() {
        h.push_str("<p>None.</p>");
    } else {
        h.push_str(r#"<ul class="warnings">"#);
        for w in &v.warnings {
            let _ = write!(h, "<li>{}</li>", esc(w));
        }
        h.push_str("</ul>");
    }
    h.push_str("<h2>Figures</h2>");
    match &f {
        Some(f) => {
            h.push_str(&figure(
                1,
                "The joint angle and its reconstruction",
                figures::fig1(&v, f),
            ));
            h.push_str(&figure(
                2,
                "Contributions by anatomical group",
                figures::fig2(&v, f),
            ));
            h.push_str(&figure(
                3,
                "Uniarticular and biarticular muscles",
                figures::fig3(&v, f),
            ));
            h.push_str(&figure(
                4,
                "Decomposition by net joint moment",
                figures::fig4(&v, f),
            ));
            h.push_str(&figure(
                5,
                "Induced position per unit force",
                figures::fig5(&v, f),
            ));
        }
        None => {
            let text = "No swing side (or no knee of that side in the model): the figures are about the swing knee; run the analysis with a side.";
            for (n, t) in [
                (1, "The joint angle"),
                (2, "Groups"),
                (3, "Uni/biarticular"),
                (4, "Net joint moments"),
                (5, "Per unit force"),
            ] {
                h.push_str(&figure(
                    n,
                    t,
                    Figure {
                        svg: svg::message_svg(&format!("fig{n}-svg"), text),
                        caption: text.into(),
                    },
                ));
            }
        }
    }
    let _ = write!(
        h,
        r#"<footer>Induced position analysis after Anderson, Goldberg, Pandy &amp; Delp (2004), J Biomech 37:731–737. Every number printed in the figures carries data-source, the JSON pointer(s) of the number(s) it is in the result document embedded below (script id "gaitdecomp-result": the analysis's document without its per-contributor time series, which no figure draws; ask the service or the CLI for the JSON to get them). Values are changes over the interval in degrees unless stated.</footer><script type="application/json" id="gaitdecomp-result">{}</script></body></html>"#,
        script_json(&embedded(doc))
    );
    h.push('\n');
    Ok(h)
}
