//! The report's five figures (the 2004 paper's Figs. 1–5) for the swing knee, from the typed
//! view. Each returns the figure's `<svg>` and its caption; where the document lacks what a
//! figure needs, the `<svg>` says so in the figure's place.

use super::svg::{
    self, bar_panel, colour, line_panel, message_svg, seg, Axis, Bar, BarRow, Line, Printed, Sub,
};
use super::view::{Num, ResultView, SeriesView};
use super::Convention;

/// What the figures are about: the swing knee.
pub struct Focus<'a> {
    pub coordinate: &'a str,
    /// Its index in the document's `coordinates`.
    pub index: usize,
    pub convention: Option<&'a Convention>,
    pub swing: &'a str,
    pub stance: &'a str,
}

impl Focus<'_> {
    /// The bar axis of a change of this coordinate at t1.
    fn axis(&self, what: &str) -> Axis {
        let (neg, pos) = self.words();
        Axis {
            title: format!("{what}: change of {} at t1 (deg)", self.coordinate),
            negative: format!("{neg} (negative {})", self.coordinate),
            positive: format!("{pos} (positive {})", self.coordinate),
        }
    }

    /// The movement of negative and of positive values, by the model's convention.
    pub fn words(&self) -> (String, String) {
        match self.convention {
            Some(c) => (c.negative.clone(), c.positive.clone()),
            None => ("negative".into(), "positive".into()),
        }
    }
}

pub struct Figure {
    pub svg: String,
    pub caption: String,
}

const DEG: &str = "\u{b0}";

fn val(x: &Num) -> f64 {
    x.unwrap_or(f64::NAN)
}

/// The value at t1 of `key` in a grouped map, printed with 2 decimals (its pointer `base/key`).
fn grouped(
    map: &std::collections::BTreeMap<String, Num>,
    base: &str,
    key: &str,
) -> Option<Printed> {
    let v = map.get(key)?.as_ref().copied()?;
    Some(Printed::one(v, format!("{base}/{}", seg(key)), 2).unit(DEG))
}

/// The rows that close a totals panel: observed change, sum of all terms and residual (black,
/// under a rule; the residual printed to its first significant digits).
fn check_rows(map: &std::collections::BTreeMap<String, Num>, base: &str) -> Vec<BarRow> {
    let mut rows = Vec::new();
    for (key, label) in [
        ("observed_change", "observed change"),
        ("sum_all_terms", "sum of all terms"),
        ("residual", "residual"),
    ] {
        if let Some(mut p) = grouped(map, base, key) {
            if key == "residual" {
                p.precision = svg::decimals_for(p.value, 2);
            }
            let mut r = row(label, vec![bar(colour::BLACK, p)]);
            r.rule_above = rows.is_empty();
            rows.push(r);
        }
    }
    rows
}

fn row(label: &str, bars: Vec<Bar>) -> BarRow {
    BarRow {
        label: label.into(),
        sublabel: None,
        bars,
        rule_above: false,
    }
}

fn bar(colour: &'static str, printed: Printed) -> Bar {
    Bar {
        colour,
        printed,
        note: None,
    }
}

/// A group key in words: "swing_gluteus_medius_minimus" → "gluteus medius minimus".
pub fn words_of(key: &str) -> String {
    key.replace('_', " ")
}

/// Fig. 1: the knee angle over the interval — observed, reconstructed (q0 + initial velocity
/// term + Σ contributions) and the initial-velocity line — and the residual.
pub fn fig1(v: &ResultView, f: &Focus) -> Figure {
    let (series, base, which): (Option<&SeriesView>, &str, &str) = match &v.time_series {
        Some(s) => (Some(s), "/time_series", "actuators"),
        None => (
            v.joint_moment_decomposition.time_series.as_ref(),
            "/joint_moment_decomposition/time_series",
            "net joint moments",
        ),
    };
    let Some(s) = series else {
        return Figure {
            svg: message_svg(
                "fig1-svg",
                "The result has no time series (asked without them): the joint angle over time cannot be drawn.",
            ),
            caption: "Fig. 1 needs the per-frame series of the analysis.".into(),
        };
    };
    let k = f.index;
    let q0 = v.q0.get(k).map(val).unwrap_or(f64::NAN);
    let n = v.method.grid_s.len().min(s.observed.len());
    if n < 2 {
        return Figure {
            svg: message_svg("fig1-svg", "Fewer than two frames: nothing to draw."),
            caption: String::new(),
        };
    }
    let last = n - 1;
    let at =
        |m: &Vec<Vec<Num>>, i: usize| m.get(i).and_then(|r| r.get(k)).map(val).unwrap_or(f64::NAN);
    let t = |i: usize| val(&v.method.grid_s[i]);
    let abs_line =
        |m: &Vec<Vec<Num>>| -> Vec<(f64, f64)> { (0..n).map(|i| (t(i), q0 + at(m, i))).collect() };
    let end = |name: &str, m: &Vec<Vec<Num>>| {
        Printed::sum(
            &[q0, at(m, last)],
            vec![format!("/q0/{k}"), format!("{base}/{name}/{last}/{k}")],
            1.0,
            2,
        )
        .unit(DEG)
        .unsigned()
    };
    let lines = vec![
        Line {
            label: "observed".into(),
            colour: colour::BLACK,
            dash: "",
            width: 2.2,
            points: abs_line(&s.observed),
            end: Some(end("observed", &s.observed)),
        },
        Line {
            label: "reconstructed".into(),
            colour: colour::ORANGE,
            dash: "6 4",
            width: 2.2,
            points: abs_line(&s.sum),
            end: Some(end("sum", &s.sum)),
        },
        Line {
            label: "initial velocity only".into(),
            colour: colour::BLUE,
            dash: "2 3",
            width: 1.6,
            points: abs_line(&s.initial_velocity_term),
            end: Some(end("initial_velocity_term", &s.initial_velocity_term)),
        },
    ];
    let (neg, pos) = f.words();
    let upward = (format!("{pos} (positive)"), format!("{neg} (negative)"));
    let start = Printed::one(q0, format!("/q0/{k}"), 2).unit(DEG).unsigned();
    let (a, h1) = line_panel(
        &format!("{} over the interval", f.coordinate),
        &lines,
        "time (s)",
        &format!("{} (deg)", f.coordinate),
        (&upward.0, &upward.1),
        Some(start),
        0.0,
        250.0,
    );
    let res: Vec<(f64, f64)> = (0..n).map(|i| (t(i), at(&s.residual, i))).collect();
    let r1 = at(&s.residual, last);
    let residual_line = Line {
        label: "residual".into(),
        colour: colour::VERMILLION,
        dash: "",
        width: 1.6,
        points: res,
        end: Some(
            Printed::one(
                r1,
                format!("{base}/residual/{last}/{k}"),
                svg::decimals_for(r1, 2),
            )
            .unit(DEG),
        ),
    };
    let (b, h2) = line_panel(
        "residual = observed − reconstructed",
        &[residual_line],
        "time (s)",
        "residual (deg)",
        (&upward.0, &upward.1),
        None,
        h1 + 6.0,
        90.0,
    );
    let svg = svg::svg(
        "fig1-svg",
        &format!(
            "{} observed, reconstructed and initial-velocity line",
            f.coordinate
        ),
        &format!("{a}{b}"),
        h1 + 6.0 + h2,
    );
    let conv = f
        .convention
        .map(|c| format!(" In this model {}.", c.statement))
        .unwrap_or_default();
    Figure {
        svg,
        caption: format!(
            "The {} angle from t0 to t1 (deg, the model's sign: up is {pos}, down is {neg}).{conv} Black: observed; orange dashed: reconstructed, q0 + initial-velocity term + the sum of every contribution ({which}); blue dotted: where the initial velocity alone would have taken the joint (q0 + q̇0·(t − t0)). Lower panel: the residual, observed − reconstructed. The numbers at the right are the values at t1.",
            f.coordinate
        ),
    }
}

/// The group keys of the limb groups, paired swing/stance by their common suffix.
fn paired_groups(map: &std::collections::BTreeMap<String, Num>) -> Vec<String> {
    let skip = ["limb_muscles", "uniarticular", "biarticular"];
    let mut out: Vec<String> = Vec::new();
    for key in map.keys() {
        let suffix = key
            .strip_prefix("swing_")
            .or_else(|| key.strip_prefix("stance_"));
        if let Some(sfx) = suffix {
            if !skip.contains(&sfx) && !out.iter().any(|o| o == sfx) {
                out.push(sfx.to_string());
            }
        }
    }
    out
}

/// Fig. 2: contributions at t1 by anatomical group, swing and stance limb and trunk.
pub fn fig2(v: &ResultView, f: &Focus) -> Figure {
    let Some(map) = v.grouped_at_t1.as_ref().and_then(|g| g.get(f.coordinate)) else {
        return missing("fig2-svg", "No muscle decomposition: the actuator forces were not given (or no swing side is known), so there are no muscle groups.");
    };
    let base = format!("/grouped_at_t1/{}", seg(f.coordinate));
    let mut totals = Vec::new();
    // the terms of the sum first, then the parts of "all muscles"
    for (key, label, c, rule) in [
        (
            "velocity_term_initial_speed",
            "initial velocity (q̇0·Δt)",
            colour::SKY_BLUE,
            false,
        ),
        ("gravity", "gravity", colour::GREY, false),
        (
            "velocity_coriolis_centripetal",
            "velocity (Coriolis, centripetal)",
            colour::GREY,
            false,
        ),
        ("all_muscles", "all muscles", colour::ORANGE, false),
        (
            "reserves_plus_residuals",
            "reserves + residuals",
            colour::PURPLE,
            false,
        ),
        (
            "model_actuators",
            "the model's other actuators",
            colour::PURPLE,
            false,
        ),
        (
            "swing_limb_muscles",
            "of all muscles: swing limb",
            colour::BLUE,
            true,
        ),
        (
            "stance_limb_muscles",
            "of all muscles: stance limb",
            colour::VERMILLION,
            false,
        ),
        (
            "trunk_muscles",
            "of all muscles: trunk",
            colour::GREEN,
            false,
        ),
    ] {
        if let Some(p) = grouped(map, &base, key) {
            let mut r = row(label, vec![bar(c, p)]);
            r.rule_above = rule;
            totals.push(r);
        }
    }
    totals.extend(check_rows(map, &base));
    let mut groups: Vec<(String, Vec<Bar>, f64)> = paired_groups(map)
        .into_iter()
        .map(|sfx| {
            let mut bars = Vec::new();
            let mut size: f64 = 0.0;
            for (side, c) in [("swing", colour::BLUE), ("stance", colour::VERMILLION)] {
                if let Some(p) = grouped(map, &base, &format!("{side}_{sfx}")) {
                    size = size.max(p.value.abs());
                    bars.push(Bar {
                        colour: c,
                        printed: p,
                        note: Some(side.to_string()),
                    });
                }
            }
            (sfx, bars, size)
        })
        .collect();
    groups.sort_by(|a, b| b.2.total_cmp(&a.2));
    let group_rows: Vec<BarRow> = groups
        .into_iter()
        .map(|(sfx, bars, _)| row(&words_of(&sfx), bars))
        .collect();
    let (a, h1) = bar_panel("Totals", &totals, &f.axis("contribution"), &[], 0.0);
    let (b, h2) = bar_panel(
        "By anatomical group (largest first)",
        &group_rows,
        &f.axis("contribution"),
        &[
            (colour::BLUE, &format!("swing limb ({})", f.swing)),
            (colour::VERMILLION, &format!("stance limb ({})", f.stance)),
        ],
        h1 + 8.0,
    );
    let (neg, pos) = f.words();
    Figure {
        svg: svg::svg("fig2-svg", "contributions at t1 by group", &format!("{a}{b}"), h1 + 8.0 + h2),
        caption: format!(
            "Contributions to the change of {} from t0 to t1 (deg). Above: the terms of the sum — initial velocity (what the joint's speed at t0 alone would have done), gravity, velocity-dependent forces, all muscles, reserves — then the muscles' part by limb, swing ({}, blue) and stance ({}, vermillion), and trunk (green); the residual is observed − sum of all terms. Below: each anatomical group of either limb. Bars to the left are {neg}, to the right {pos}. Large contributions of opposite sign (often the stance limb's, whose muscles act on the knee through the foot's contact with the ground) are each what that group's force did, but only their sum is what happened.",
            f.coordinate, f.swing, f.stance
        ),
    }
}

fn missing(id: &str, text: &str) -> Figure {
    Figure {
        svg: message_svg(id, text),
        caption: text.to_string(),
    }
}

/// Fig. 3: uni- vs biarticular muscles, and the individual muscles that matter most.
pub fn fig3(v: &ResultView, f: &Focus) -> Figure {
    let (Some(map), Some(at)) = (
        v.grouped_at_t1.as_ref().and_then(|g| g.get(f.coordinate)),
        v.at_t1.as_ref(),
    ) else {
        return missing("fig3-svg", "No muscle decomposition: the actuator forces were not given (or no swing side is known).");
    };
    let base = format!("/grouped_at_t1/{}", seg(f.coordinate));
    let mut rows = Vec::new();
    for (side, word) in [("swing", f.swing), ("stance", f.stance)] {
        let mut bars = Vec::new();
        for (kind, c) in [
            ("uniarticular", colour::GREEN),
            ("biarticular", colour::PURPLE),
        ] {
            if let Some(p) = grouped(map, &base, &format!("{side}_{kind}")) {
                bars.push(Bar {
                    colour: c,
                    printed: p,
                    note: Some(kind.into()),
                });
            }
        }
        if !bars.is_empty() {
            rows.push(row(&format!("{side} limb ({word})"), bars));
        }
    }
    let k = f.index;
    let mut muscles: Vec<(&String, f64)> = v
        .muscle_joints_spanned
        .keys()
        .filter_map(|m| {
            let x = at.contributors.get(m)?.get(k)?.as_ref().copied()?;
            Some((m, x))
        })
        .collect();
    muscles.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
    let shown = muscles.len().min(12);
    let top: Vec<BarRow> = muscles[..shown]
        .iter()
        .map(|(m, x)| {
            let joints = &v.muscle_joints_spanned[*m];
            let c = if joints.len() > 1 {
                colour::PURPLE
            } else {
                colour::GREEN
            };
            let mut r = row(
                m,
                vec![bar(
                    c,
                    Printed::one(*x, format!("/at_t1/contributors/{}/{k}", seg(m)), 2).unit(DEG),
                )],
            );
            r.sublabel = Some(Sub::Text(format!(
                "crosses {}",
                joints.join(", ").replace('_', "/")
            )));
            r
        })
        .collect();
    let (a, h1) = bar_panel(
        "Uniarticular and biarticular muscles",
        &rows,
        &f.axis("contribution"),
        &[],
        0.0,
    );
    let (b, h2) = bar_panel(
        &format!("The {shown} individual muscles with the largest contributions"),
        &top,
        &f.axis("contribution"),
        &[
            (colour::GREEN, "crosses one joint"),
            (colour::PURPLE, "crosses two or more"),
        ],
        h1 + 8.0,
    );
    Figure {
        svg: svg::svg("fig3-svg", "uni- and biarticular muscles", &format!("{a}{b}"), h1 + 8.0 + h2),
        caption: format!(
            "Contributions to the change of {} at t1 (deg) of the muscles that cross one joint (green) and two or more (purple; a muscle's joints are those where its moment arm exceeds 0.01 mm at t0), per limb; below, the {shown} muscles (of {}) whose contributions are largest in magnitude, either limb.",
            f.coordinate,
            muscles.len()
        ),
    }
}

/// Fig. 4: the net-joint-moment decomposition.
pub fn fig4(v: &ResultView, f: &Focus) -> Figure {
    let Some(map) = v.joint_moment_decomposition.grouped_at_t1.get(f.coordinate) else {
        return missing(
            "fig4-svg",
            "The joint-moment decomposition has no values for this coordinate.",
        );
    };
    let base = format!(
        "/joint_moment_decomposition/grouped_at_t1/{}",
        seg(f.coordinate)
    );
    let mut totals = Vec::new();
    for (key, label, c) in [
        (
            "velocity_term_initial_speed",
            "initial velocity (q̇0·Δt)",
            colour::SKY_BLUE,
        ),
        ("gravity", "gravity", colour::GREY),
        (
            "velocity_coriolis_centripetal",
            "velocity (Coriolis, centripetal)",
            colour::GREY,
        ),
        (
            "swing_limb_moments",
            "swing-limb joint moments",
            colour::BLUE,
        ),
        (
            "stance_limb_moments",
            "stance-limb joint moments",
            colour::VERMILLION,
        ),
        ("back_moments", "back joint moments", colour::GREEN),
        (
            "pelvis_residual_moments",
            "pelvis residual moments",
            colour::PURPLE,
        ),
        ("all_joint_moments", "all net joint moments", colour::ORANGE),
    ] {
        if let Some(p) = grouped(map, &base, key) {
            totals.push(row(label, vec![bar(c, p)]));
        }
    }
    totals.extend(check_rows(map, &base));
    let mut each: Vec<(&String, f64)> = map
        .iter()
        .filter(|(k, _)| k.ends_with("_moment"))
        .filter_map(|(k, x)| Some((k, x.as_ref().copied()?)))
        .collect();
    each.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
    let shown = each.len().min(10);
    let rows: Vec<BarRow> = each[..shown]
        .iter()
        .map(|(key, x)| {
            let name = key.trim_end_matches("_moment");
            let c = if name.ends_with(&format!("_{}", f.swing)) {
                colour::BLUE
            } else if name.ends_with(&format!("_{}", f.stance)) {
                colour::VERMILLION
            } else {
                colour::GREEN
            };
            row(
                &format!("{name} moment"),
                vec![bar(
                    c,
                    Printed::one(*x, format!("{base}/{}", seg(key)), 2).unit(DEG),
                )],
            )
        })
        .collect();
    let (a, h1) = bar_panel("By limb", &totals, &f.axis("contribution"), &[], 0.0);
    let (b, h2) = bar_panel(
        &format!("The {shown} net joint moments with the largest contributions"),
        &rows,
        &f.axis("contribution"),
        &[
            (colour::BLUE, "swing limb"),
            (colour::VERMILLION, "stance limb"),
            (colour::GREEN, "back, pelvis"),
        ],
        h1 + 8.0,
    );
    Figure {
        svg: svg::svg("fig4-svg", "net joint moment decomposition", &format!("{a}{b}"), h1 + 8.0 + h2),
        caption: format!(
            "The same change of {} (deg) decomposed by net joint moment instead of by muscle (inverse-dynamics moments of every coordinate, each applied alone). This decomposition needs no muscle forces; its residual is its own reconstruction check.",
            f.coordinate
        ),
    }
}

/// A muscle's colour by where it is: trunk (it crosses the back only), swing or stance limb.
fn limb_colour(v: &ResultView, muscle: &str, f: &Focus) -> &'static str {
    let trunk = v
        .muscle_joints_spanned
        .get(muscle)
        .is_some_and(|j| !j.is_empty() && j.iter().all(|x| x == "back"));
    if trunk {
        colour::GREEN
    } else if muscle.ends_with(&format!("_{}", f.swing)) {
        colour::BLUE
    } else if muscle.ends_with(&format!("_{}", f.stance)) {
        colour::VERMILLION
    } else {
        colour::GREEN
    }
}

/// Fig. 5: induced positions per unit force.
pub fn fig5(v: &ResultView, f: &Focus) -> Figure {
    let Some(per) = v.per_unit_force_at_t1.as_ref() else {
        return missing(
            "fig5-svg",
            "No per-unit-force values: the actuator forces were not given.",
        );
    };
    const MIN_MEAN_FORCE_N: f64 = 1.0;
    let mut list: Vec<(&String, f64, f64)> = per
        .muscles
        .iter()
        .filter_map(|(m, p)| {
            let x = p.per_newton.get(f.coordinate)?.as_ref().copied()?;
            let mean = p.mean_force_n?;
            (x.is_finite() && mean >= MIN_MEAN_FORCE_N).then_some((m, x, mean))
        })
        .collect();
    let left_out = per.muscles.len() - list.len();
    list.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
    let shown = list.len().min(12);
    let scale = 100.0;
    let rows: Vec<BarRow> = list[..shown]
        .iter()
        .map(|(m, x, mean)| {
            let c = limb_colour(v, m, f);
            let src = format!("/per_unit_force_at_t1/muscles/{}", seg(m));
            let p = Printed::sum(
                &[*x],
                vec![format!("{src}/per_newton/{}", seg(f.coordinate))],
                scale,
                2,
            )
            .unit(DEG);
            let mean_p = Printed::one(*mean, format!("{src}/mean_force_N"), 0)
                .unsigned()
                .unit(" N")
                .prefix("mean force ");
            let mut r = row(m, vec![bar(c, p)]);
            r.sublabel = Some(Sub::Number(mean_p));
            r
        })
        .collect();
    let mut axis = f.axis("per 100 N of mean force");
    axis.title = format!(
        "change of {} at t1 per 100 N of the muscle's mean force (deg / 100 N)",
        f.coordinate
    );
    let (a, h) = bar_panel(
        "Induced position per unit force",
        &rows,
        &axis,
        &[
            (colour::BLUE, "swing limb"),
            (colour::VERMILLION, "stance limb"),
            (colour::GREEN, "trunk"),
        ],
        0.0,
    );
    Figure {
        svg: svg::svg("fig5-svg", "induced positions per unit force", &a, h),
        caption: format!(
            "What each muscle does to {} per unit of force (Eq. 11 of the paper: its contribution at t1 divided by its mean force over the interval, shown per 100 N): its potential, independent of how hard it worked. The {shown} largest in magnitude.{}",
            f.coordinate,
            if left_out > 0 {
                format!(" Left out: {left_out} muscle(s) whose mean force is below {MIN_MEAN_FORCE_N} N (their ratio is dominated by noise) or not finite.")
            } else {
                String::new()
            }
        ),
    }
}
