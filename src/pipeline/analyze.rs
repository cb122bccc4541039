//! The induced position analysis on inputs in memory: the interval (explicit, from the frame
//! times, or from gait events) and the swing side, the actuator and net-joint-moment
//! decompositions run together, the paper's groups, per-unit-force values, the reconstruction
//! check, the document and a short summary for a person.

use std::collections::BTreeMap;

use nalgebra::DMatrix;
use serde_json::Value;

use crate::analysis::conventions::{flexion_sign, flexion_sign_of, FlexionSign};
use crate::analysis::events::{contact_events, find_swing, EndEvent, Swing};
use crate::analysis::generalized_forces::actuator_columns;
use crate::analysis::groups::{joint_class, muscle_groups, GroupOverrides, MuscleInfo, Side};
use crate::analysis::induced_positions::{induced_positions, AccelerationSeries, InducedPositions};
use crate::analysis::integration::Integration;
use crate::commands::static_optimization::{estimated_forces_with, EstimatedForces};
use crate::dynamics::{self, Data};
use crate::error::{Error, Field, Hint, InputError, Setting};
use crate::geometry::PathScratch;
use crate::io::storage::Storage;
use crate::model::{Force, Model};
use crate::pipeline::iaa::{
    interval_cut_warning, problem_for_rows, problem_sharing_loads, run_problem_parallel,
    run_problems_parallel, select_rows, IaaProblem, IaaRun,
};
use crate::pipeline::inputs::TrialInputs;
use crate::pipeline::options::{IaaOptions, Interval, PositionsOptions};
use crate::report::induced_positions::{
    deg_or_m, ActuatorPart, AnalyzeDocument, Decomposition, DecompositionOptions, Events,
    ForcesBlock, PerNewton, PerUnitForce, Processing, SwingEvents,
};
use crate::trial::LoadSplines;

/// The events and processing used.
struct Chosen {
    rows: Vec<usize>,
    swing: Option<Swing>,
    side: Option<Side>,
    side_inferred: bool,
    /// How the interval was chosen (for `events.rule` when no events were used).
    rule: String,
    /// What a person must know about the interval (cut back to the data, ...).
    warnings: Vec<String>,
}

/// Vertical force series (time, F_y) of the external load applied to `body`.
fn vertical_force(inputs: &TrialInputs, body: usize) -> Option<(Vec<f64>, Vec<f64>)> {
    let i = inputs
        .load_layout
        .targets
        .iter()
        .position(|c| c.body == body)?;
    let cols = inputs.external.columns(i);
    let f = cols.force?;
    Some((
        inputs.external.data.time.clone(),
        inputs.external.data.column_at(f[1]).to_vec(),
    ))
}

fn foot_of(inputs: &TrialInputs, side: Side) -> Option<usize> {
    inputs
        .settings
        .bodies
        .iter()
        .copied()
        .find(|&b| Side::of(&inputs.model.bodies[b].name) == Some(side))
}

fn choose_rows(inputs: &TrialInputs, args: &PositionsOptions) -> Result<Chosen, Error> {
    let kin = &inputs.kinematics;
    let stride = args.stride.max(1);
    // A stride that leaves only the interval's two ends would integrate over nothing between
    // them: refused rather than answered with a reconstruction that cannot hold.
    let strided = |start: usize, end: usize| -> Result<Vec<usize>, Error> {
        let mut r: Vec<usize> = (start..=end).step_by(stride).collect();
        if *r.last().unwrap() != end {
            r.push(end);
        }
        let span = end - start + 1;
        if stride > 1 && r.len() < 3 && span >= 3 {
            return Err(InputError::new(
                "bad-stride",
                format!(
                    "a stride of {stride} rows leaves only the first and the last of the interval's {span} kinematics rows: the induced positions are integrated over the frames in between"
                ),
            )
            .at_field(Field::Stride)
            .with_hint(format!("use a stride of at most {} (or 1: every row)", (span - 1) / 2))
            .into());
        }
        Ok(r)
    };
    match &args.interval {
        Interval::Events { end } => {
            let side = args.side.ok_or_else(|| {
                Error::from(
                    InputError::new("missing-input", "events need a side")
                        .at_field(Field::Side)
                        .with_hint(
                            Hint::new()
                                .text("pass ")
                                .setting(Setting::Side(Side::Right))
                                .text(" or ")
                                .setting(Setting::Side(Side::Left)),
                        ),
                )
            })?;
            let foot = foot_of(inputs, side).ok_or_else(|| {
                Error::from(
                    InputError::new(
                        "event-not-found",
                        format!(
                            "no contact body of side '{}' with an external load",
                            side.letter()
                        ),
                    )
                    .at_field(Field::Side)
                    .with_hint(
                        "events are found from the vertical ground reaction of that side's foot",
                    ),
                )
            })?;
            let (t, fy) = vertical_force(inputs, foot).ok_or_else(|| {
                Error::from(InputError::new(
                    "event-not-found",
                    "the foot's external load has no force columns",
                ))
            })?;
            let events = contact_events(&t, &fy, args.event_threshold, args.event_hysteresis);
            let knee_name = format!("knee_angle_{}", side.letter());
            let knee_col: Option<(Vec<f64>, FlexionSign)> =
                inputs.model.coordinate_index(&knee_name).and_then(|k| {
                    let flexion = flexion_sign(&inputs.model, k)?;
                    Some((kin.q.iter().map(|row| row[k]).collect(), flexion))
                });
            let knee = knee_col.as_ref().map(|(q, f)| (q.as_slice(), f));
            let swing = find_swing(&events, &kin.time, knee, *end, side.letter())?;
            Ok(Chosen {
                rows: strided(swing.start_row, swing.end_row)?,
                warnings: swing.notes.clone(),
                swing: Some(swing),
                side: Some(side),
                side_inferred: false,
                rule: String::new(),
            })
        }
        Interval::Times(times) => {
            let rows = kin.rows_nearest(times)?;
            let (side, inferred) = infer_side(inputs, args, rows[0]);
            let rule = format!(
                "frames given by the caller (--times): the kinematics rows nearest the {} \
                 requested times, {}–{} s",
                times.len(),
                crate::analysis::events::secs(kin.time[rows[0]]),
                crate::analysis::events::secs(kin.time[rows[rows.len() - 1]])
            );
            Ok(Chosen {
                rows,
                swing: None,
                side,
                side_inferred: inferred,
                rule,
                warnings: vec![],
            })
        }
        Interval::Explicit { from, to } => {
            let all = select_rows(kin, *from, *to, &[])?;
            if all.len() < 2 {
                return Err(InputError::new(
                    "bad-interval",
                    "the interval holds fewer than two kinematics rows",
                )
                .at_field(Field::Interval)
                .into());
            }
            let rows = strided(all[0], all[all.len() - 1])?;
            let (side, inferred) = infer_side(inputs, args, rows[0]);
            let fmt = |x: &Option<f64>, what: &str| {
                x.map_or(format!("{what} of the kinematics"), |x| {
                    format!("{} s", crate::analysis::events::secs(x))
                })
            };
            let rule = format!(
                "interval given by the caller (--from/--to): requested {} to {}, analysed {}–{} s \
                 (the kinematics rows inside it)",
                fmt(from, "start"),
                fmt(to, "end"),
                crate::analysis::events::secs(kin.time[rows[0]]),
                crate::analysis::events::secs(kin.time[rows[rows.len() - 1]])
            );
            let warnings = interval_cut_warning(kin, *from, *to, &rows)
                .into_iter()
                .collect();
            Ok(Chosen {
                rows,
                swing: None,
                side,
                side_inferred: inferred,
                rule,
                warnings,
            })
        }
    }
}

/// A warning when the swing side's foot carries a vertical load above the threshold at most
/// frames of the interval (the side analysed as swinging is in stance).
fn loaded_swing_foot_warning(
    inputs: &TrialInputs,
    args: &PositionsOptions,
    side: Side,
    rows: &[usize],
) -> Option<String> {
    let foot = foot_of(inputs, side)?;
    let (t, fy) = vertical_force(inputs, foot)?;
    let loaded = rows
        .iter()
        .filter(|&&r| {
            let time = inputs.kinematics.time[r];
            let i = t.partition_point(|&x| x < time).min(t.len() - 1);
            let j = if i > 0 && (t[i - 1] - time).abs() < (t[i] - time).abs() {
                i - 1
            } else {
                i
            };
            fy[j].abs() > args.event_threshold
        })
        .count();
    if 2 * loaded <= rows.len() {
        return None;
    }
    Some(format!(
        "side '{}' is analysed as the swing limb, but its foot ({}) carries a vertical ground \
         reaction above {} N at {loaded} of the {} frames: this is stance, not swing (the limb \
         groups swing/stance are then the wrong way round); check --side and the interval",
        side.letter(),
        inputs.model.bodies[foot].name,
        args.event_threshold,
        rows.len()
    ))
}

/// The swing side: given, or the only foot whose measured force is below the threshold at t0.
fn infer_side(inputs: &TrialInputs, args: &PositionsOptions, row: usize) -> (Option<Side>, bool) {
    if args.side.is_some() {
        return (args.side, false);
    }
    let t = inputs.kinematics.time[row];
    // The loads at t, from a fit of the samples around t (equal to the whole-file fit there
    // to rounding); a fit that fails here fails again, with its message, in the analysis.
    let Ok(loads) = LoadSplines::fit(&inputs.model, &inputs.external, [t, t]) else {
        return (None, false);
    };
    let off: Vec<Side> = [Side::Right, Side::Left]
        .into_iter()
        .filter(|&s| {
            foot_of(inputs, s)
                .and_then(|b| loads.channels.iter().position(|c| c.target.body == b))
                .map(|i| loads.force_at(i, t).norm() <= args.event_threshold)
                .unwrap_or(false)
        })
        .collect();
    if off.len() == 1 {
        (Some(off[0]), true)
    } else {
        (None, false)
    }
}

/// Induced positions of one IAA run on its grid.
fn positions_of(problem: &IaaProblem, run: &IaaRun, rule: Integration) -> InducedPositions {
    let k = &problem.kinematics;
    let times: Vec<f64> = problem.rows.iter().map(|&r| k.time[r]).collect();
    let q: Vec<&[f64]> = problem.rows.iter().map(|&r| k.q[r].as_slice()).collect();
    let udot = k.udot.as_ref().expect("accelerations");
    let ud: Vec<&[f64]> = problem.rows.iter().map(|&r| udot[r].as_slice()).collect();
    // A frame's accelerations are (coordinate × contributor), column-major: contributor c's
    // column is contiguous.
    let acc = |f: usize, c: usize| -> &[f64] {
        let a = &run.frames[f].acc;
        &a.as_slice()[c * a.nrows()..(c + 1) * a.nrows()]
    };
    induced_positions(
        &AccelerationSeries {
            time: &times,
            contributors: &run.contributors,
            acc: &acc,
            q: &q,
            udot_measured: &ud,
            u0: &k.u[problem.rows[0]],
        },
        rule,
    )
}

/// Joints each muscle crosses (|moment arm| > 1e-5 m at t0).
fn joints_spanned(problem: &IaaProblem) -> BTreeMap<String, Vec<String>> {
    let m = &problem.model;
    let n = m.n_coordinates();
    let mut d = Data::new(m);
    let r0 = problem.rows[0];
    dynamics::update_positions(m, &mut d, &problem.kinematics.q[r0]);
    let muscles: Vec<usize> = problem
        .forces
        .actuators
        .iter()
        .copied()
        .filter(|&a| {
            matches!(
                m.forces[a].force,
                Force::Muscle { .. } | Force::PathActuator { .. }
            )
        })
        .collect();
    let mut cols = DMatrix::zeros(n, muscles.len());
    actuator_columns(
        m,
        &d,
        &problem.kinematics.q[r0],
        &muscles,
        &mut PathScratch::new(),
        &mut cols,
    );
    let mut out = BTreeMap::new();
    for (j, &a) in muscles.iter().enumerate() {
        let mut joints: Vec<String> = (0..n)
            .filter(|&k| cols[(k, j)].abs() > 1e-5)
            .filter_map(|k| joint_class(&m.joints[m.coordinates[k].joint].name).map(str::to_string))
            .collect();
        joints.sort();
        joints.dedup();
        out.insert(m.forces[a].name.clone(), joints);
    }
    out
}

/// Output of `analyze`: the document and a short summary for a person.
pub struct AnalyzeOutput {
    pub document: AnalyzeDocument,
    pub summary: String,
    pub warnings: Vec<String>,
}

impl AnalyzeOutput {
    /// The document as a `serde_json::Value`, for callers that index it by name (tests, tools);
    /// the CLI and the service write the typed document directly.
    pub fn document_value(&self) -> Value {
        serde_json::to_value(&self.document).unwrap_or(Value::Null)
    }
}

impl SeriesKept {
    /// What `args.time_series` asks for.
    pub fn of(args: &PositionsOptions) -> SeriesKept {
        if args.time_series {
            SeriesKept::All
        } else {
            SeriesKept::None
        }
    }
}

pub use crate::report::induced_positions::SeriesKept;

/// The analysis on inputs already in memory. `forces`: actuator forces by name (None: only the
/// joint-moment decomposition, unless `iaa.estimate_forces`); of `iaa` only the forces'
/// options are read (the rows are `args.interval`'s).
pub fn analyze(
    inputs: &TrialInputs,
    forces: Option<&Storage>,
    overrides: &GroupOverrides,
    iaa: &IaaOptions,
    args: &PositionsOptions,
) -> Result<AnalyzeOutput, Error> {
    analyze_keeping(inputs, forces, overrides, iaa, args, SeriesKept::of(args))
}

/// The same with the series `kept` (`args.time_series` is not read).
pub fn analyze_keeping(
    inputs: &TrialInputs,
    forces: Option<&Storage>,
    overrides: &GroupOverrides,
    iaa: &IaaOptions,
    args: &PositionsOptions,
    series: SeriesKept,
) -> Result<AnalyzeOutput, Error> {
    args.check()?;
    let chosen = choose_rows(inputs, args)?;
    if chosen.rows.len() < 2 {
        return Err(
            InputError::new("bad-interval", "the interval holds fewer than two frames").into(),
        );
    }
    let m = &inputs.model;
    let side = chosen.side;
    let focus_names: Vec<String> = match side {
        Some(s) => ["knee_angle", "hip_flexion", "ankle_angle"]
            .iter()
            .map(|c| format!("{c}_{}", s.letter()))
            .collect(),
        None => vec![],
    };
    let focus: Vec<usize> = focus_names
        .iter()
        .filter_map(|c| m.coordinate_index(c))
        .collect();

    let mut warnings = inputs.warnings.clone();
    warnings.extend(chosen.warnings.iter().cloned());
    if let Some(s) = side {
        warnings.extend(loaded_swing_foot_warning(inputs, args, s, &chosen.rows));
    }
    let no_forces_note = "no actuator forces given (--forces; the service's forces): only the \
        decomposition by net joint moment (joint_moment_decomposition) is computed; per-muscle \
        induced positions, muscle groups and per-unit-force values need the actuator forces \
        (give them, or let static optimization estimate them: --forces static-optimization)";
    iaa.check_forces()?;
    if forces.is_some() && iaa.estimate_forces {
        return Err(InputError::new(
            "conflicting-forces",
            "actuator forces were given and also asked to be estimated by static optimization",
        )
        .with_hint("give the forces, or ask for static optimization, not both")
        .into());
    }
    // Forces from static optimization at the analysed rows, when asked for.
    let estimated = if iaa.estimate_forces {
        let e = estimated_forces_with(inputs, &chosen.rows, iaa.passive_fiber_force)?;
        warnings.extend(e.warnings.iter().cloned());
        Some(e)
    } else {
        None
    };
    let forces = forces.or(estimated.as_ref().map(|e| &e.storage));
    if forces.is_none() {
        warnings.push(no_forces_note.to_string());
    }

    // The actuator analysis (with the trial's forces) and the joint-moment one, run together:
    // they solve the same equations of motion at the same frames.
    let mut actuator_problem = forces
        .map(|f| problem_for_rows(inputs, chosen.rows.clone(), Some(f), false))
        .transpose()?;
    let mut jm_problem = problem_sharing_loads(
        inputs,
        chosen.rows.clone(),
        None,
        true,
        actuator_problem.as_ref(),
    )?;
    // (the frames both runs solve together are counted once)
    for p in actuator_problem.iter_mut().chain([&mut jm_problem]) {
        p.progress = iaa.progress.clone();
    }
    let (actuator_run, jm_run) = match &actuator_problem {
        Some(p) => {
            let (run, jm) = run_problems_parallel(p, &jm_problem, args.threads)?;
            (Some(run), jm)
        }
        None => (None, run_problem_parallel(&jm_problem, args.threads)?),
    };
    let options = DecompositionOptions {
        series,
        velocities: args.velocities,
        residual_threshold: args.residual_threshold,
    };
    let mut actuators: Option<ActuatorPart> = None;
    if let (Some(problem), Some(run)) = (actuator_problem, actuator_run) {
        let ip = positions_of(&problem, &run, args.integration);
        warnings.extend(
            problem
                .warnings
                .iter()
                .filter(|w| !warnings.contains(w))
                .cloned()
                .collect::<Vec<_>>(),
        );
        // groups
        let swing = side.unwrap_or(Side::Right);
        let spanned = joints_spanned(&problem);
        let mut muscles = Vec::new();
        let (mut reserves, mut residuals, mut own) = (Vec::new(), Vec::new(), Vec::new());
        for &a in &problem.forces.actuators {
            let fe = &problem.model.forces[a];
            match fe.actuator_kind() {
                Some("muscle") => muscles.push(MuscleInfo {
                    name: fe.name.clone(),
                    joints: spanned.get(&fe.name).cloned().unwrap_or_default(),
                }),
                Some("reserve") => reserves.push(fe.name.clone()),
                Some("residual") => residuals.push(fe.name.clone()),
                _ => own.push(fe.name.clone()),
            }
        }
        for (g, members) in &overrides.custom {
            for mname in members {
                if !run.contributors.contains(mname) {
                    return Err(InputError::new(
                        "invalid-groups",
                        format!("group \"{g}\" names '{mname}', which is not a contributor"),
                    )
                    .with_hint(
                        "custom groups list contributor names (actuators, gravity, velocity)",
                    )
                    .into());
                }
            }
        }
        let groups = if side.is_some() {
            muscle_groups(&muscles, &reserves, &residuals, &own, swing, overrides)
        } else {
            vec![]
        };
        let group_notes = match side {
            Some(s) => format!("swing limb = side \"{}\", stance limb = other side; trunk muscles (ercspn, intobl, extobl) are in neither limb group; uni/biarticular: number of joints (hip / knee / ankle-foot / back) with |moment arm| > 1e-5 m at t0", s.letter()),
            None => "no swing side known: limb groups are left out (pass --side)".to_string(),
        };
        // per unit force (Eq. 11)
        let last = ip.time.len() - 1;
        let span = ip.time[last] - ip.time[0];
        let mut per_unit_force = Vec::new();
        for (j, &a) in problem.forces.actuators.iter().enumerate() {
            let fe = &problem.model.forces[a];
            if fe.actuator_kind() != Some("muscle") {
                continue;
            }
            let mut integral = 0.0;
            for f in 0..last {
                integral += 0.5
                    * (problem.forces.values[f][j] + problem.forces.values[f + 1][j])
                    * (ip.time[f + 1] - ip.time[f]);
            }
            let mean = integral / span;
            // (every actuator is a contributor)
            let Some(c) = run.contributors.iter().position(|c| *c == fe.name) else {
                continue;
            };
            let per_newton = focus
                .iter()
                .map(|&k| {
                    (
                        m.coordinates[k].name.clone(),
                        deg_or_m(m, k, ip.positions[c].frame(last)[k]) / mean,
                    )
                })
                .collect();
            per_unit_force.push((
                fe.name.clone(),
                PerUnitForce {
                    mean_force_n: mean,
                    per_newton: PerNewton(per_newton),
                },
            ));
        }
        actuators = Some(ActuatorPart {
            decomposition: Decomposition::new(problem, run, ip, groups, &focus, options),
            muscle_joints_spanned: spanned,
            group_notes,
            per_unit_force,
        });
    }
    let jm_ip = positions_of(&jm_problem, &jm_run, args.integration);
    // joint-moment decomposition
    let root_coords: Vec<usize> = (0..m.n_coordinates())
        .filter(|&k| m.joints[m.coordinates[k].joint].parent_body == 0)
        .collect();
    let moment = |k: usize| format!("{}_moment", m.coordinates[k].name);
    let mut jm_groups: Vec<(String, Vec<String>)> = vec![
        ("gravity".into(), vec!["gravity".into()]),
        (
            "velocity_coriolis_centripetal".into(),
            vec!["velocity".into()],
        ),
        (
            "all_joint_moments".into(),
            (0..m.n_coordinates()).map(moment).collect(),
        ),
    ];
    if let Some(s) = side {
        jm_groups.push((
            "swing_limb_moments".into(),
            (0..m.n_coordinates())
                .filter(|&k| Side::of(&m.coordinates[k].name) == Some(s))
                .map(moment)
                .collect(),
        ));
        jm_groups.push((
            "stance_limb_moments".into(),
            (0..m.n_coordinates())
                .filter(|&k| Side::of(&m.coordinates[k].name) == Some(s.other()))
                .map(moment)
                .collect(),
        ));
    }
    jm_groups.push((
        "pelvis_residual_moments".into(),
        root_coords.iter().map(|&k| moment(k)).collect(),
    ));
    jm_groups.push((
        "back_moments".into(),
        (0..m.n_coordinates())
            .filter(|&k| joint_class(&m.joints[m.coordinates[k].joint].name) == Some("back"))
            .map(moment)
            .collect(),
    ));
    for k in 0..m.n_coordinates() {
        jm_groups.push((moment(k), vec![moment(k)]));
    }
    jm_groups.retain(|g| !g.1.is_empty());
    let joint_moments = Decomposition::new(jm_problem, jm_run, jm_ip, jm_groups, &focus, options);
    let forces_block = match &estimated {
        Some(e) => ForcesBlock::Estimated(e.report.clone()),
        None => ForcesBlock::NotEstimated {
            given: forces.is_some(),
        },
    };

    // events and processing
    let t0 = inputs.kinematics.time[chosen.rows[0]];
    let t1 = inputs.kinematics.time[chosen.rows[chosen.rows.len() - 1]];
    let rule = match &chosen.swing {
        Some(_) => format!(
            "toe-off: first ground-reaction sample with vertical force <= {} N after stance (stance resumes above {} N); t0 = first kinematics frame at or after it; t1 = {}",
            args.event_threshold,
            args.event_threshold + args.event_hysteresis,
            match args.interval {
                Interval::Events { end: EndEvent::HeelStrike } => "last kinematics frame before the next heel strike".to_string(),
                _ => match focus_names.first().and_then(|k| flexion_sign_of(m, k)) {
                    Some(f) => format!("frame of {} {} (peak knee flexion; in this model {}) before the next heel strike", f.peak_word(), f.coordinate, f.convention()),
                    None => "frame of peak knee flexion before the next heel strike".to_string(),
                },
            }
        ),
        None => chosen.rule.clone(),
    };
    let events = Events {
        side: side.map(|s| s.letter()),
        side_inferred: chosen.side_inferred,
        t0_s: t0,
        t1_s: t1,
        swing: chosen.swing.as_ref().map(|sw| SwingEvents {
            toe_off_s: sw.toe_off_s,
            heel_strike_s: sw.next_heel_strike_s,
            clamped_to_first_frame: sw.clamped_to_first_frame,
            notes: sw.notes.clone(),
        }),
        rule,
    };
    let processing = Processing {
        kinematics: inputs.processing.clone(),
        angle_unit_of_files: inputs.kinematics.angle_unit.unit.as_str(),
        frame_stride_rows: args.stride.max(1),
        frames: chosen.rows.len(),
        contact: inputs.settings.model.as_str(),
        integration: args.integration.as_str(),
    };
    let document = AnalyzeDocument {
        actuators,
        joint_moments,
        no_forces_note,
        forces: forces_block,
        events,
        processing,
        warnings: warnings.clone(),
    };
    let knee_flexion = focus_names.first().and_then(|k| flexion_sign_of(m, k));
    let mut summary = summary_text(
        &document,
        m,
        side,
        &focus_names,
        knee_flexion.as_ref(),
        estimated.as_ref(),
    );
    if let Some(line) = failed_check_line(&document, m, &focus_names) {
        summary = format!("{line}\n{summary}");
    }
    Ok(AnalyzeOutput {
        document,
        summary,
        warnings,
    })
}

/// The summary's first line when the reconstruction check failed.
fn failed_check_line(doc: &AnalyzeDocument, m: &Model, focus: &[String]) -> Option<String> {
    let c = doc.checked();
    if c.valid() {
        return None;
    }
    let threshold = c.threshold_deg();
    let exceeding = c.exceeding();
    // The coordinates the validity is about first (the swing side's), then how many more.
    let shown: Vec<&(&str, f64)> = exceeding
        .iter()
        .filter(|(k, _)| focus.is_empty() || focus.iter().any(|f| f == k))
        .collect();
    let parts: Vec<String> = shown
        .iter()
        .map(|&&(name, v)| {
            let rotational = m
                .coordinate_index(name)
                .is_none_or(|k| m.coordinates[k].is_rotational);
            if rotational {
                format!("{name} {v:+.2} deg")
            } else {
                format!("{name} {v:+.4} m")
            }
        })
        .collect();
    let more = exceeding.len() - shown.len();
    let more = if more > 0 {
        format!(" (and {more} other coordinate(s))")
    } else {
        String::new()
    };
    Some(format!(
        "RECONSTRUCTION CHECK FAILED: residual (observed - sum) at t1 above the threshold \
         ({threshold} deg / {} m): {}{more}; the contributions do not add up to the observed \
         motion, so this decomposition does not explain it (see reconstruction_check)",
        threshold * 0.01,
        parts.join(", ")
    ))
}

/// The paper's Fig. 1 terms for the swing knee, as text: each value in the model's sign with the
/// movement it is in words ("flexion"/"extension", by the model's convention, stated once).
fn summary_text(
    doc: &AnalyzeDocument,
    m: &Model,
    side: Option<Side>,
    focus: &[String],
    flexion: Option<&FlexionSign>,
    estimated: Option<&EstimatedForces>,
) -> String {
    let Some(s) = side else {
        return "no swing side: pass --side r|l for the paper-style summary".to_string();
    };
    let knee = &focus[0];
    let knee_index = m.coordinate_index(knee);
    // by actuator when forces were given, else by net joint moment
    let top = doc.top();
    let g = match (&doc.actuators, knee_index) {
        (Some(a), Some(k)) if a.decomposition.has_grouped(k) => Some((&a.decomposition, k)),
        (_, Some(k)) if doc.joint_moments.has_grouped(k) => Some((&doc.joint_moments, k)),
        _ => None,
    };
    let (Some(flexion), Some((g, k))) = (flexion, g) else {
        return format!("{knee} not in the model: no summary");
    };
    let q0 = top.q0(k);
    let get = |name: &str| g.grouped_value(k, name);
    let line = |label: &str, v: Option<f64>| {
        v.map(|v| {
            // no movement named for what prints as 0.00
            let word = match flexion.movement_of(v) {
                Some(w) if (v * 100.0).round() != 0.0 => format!(" ({w})"),
                _ => String::new(),
            };
            format!("  {label:38} {v:+8.2}°{word}\n")
        })
        .unwrap_or_default()
    };
    let mut out = format!(
        "Induced knee motion, {} side swing, {:.3}–{:.3} s; in this model {}\n",
        s.letter(),
        top.interval().0,
        top.interval().1,
        flexion.convention()
    );
    if let Some(note) = flexion.note() {
        out += &format!("  note: {note}\n");
    }
    out += &line("knee angle at t0", Some(q0));
    out += &line("knee angle at t1", get("observed_change").map(|d| q0 + d));
    out += &line(
        "initial knee velocity term",
        get("velocity_term_initial_speed"),
    );
    let actuators = get("all_muscles").map(|m| {
        m + get("reserves_plus_residuals").unwrap_or(0.0) + get("model_actuators").unwrap_or(0.0)
    });
    let label = if get("model_actuators").is_some() {
        "all actuators (muscles + model's)"
    } else {
        "all actuators (muscles + reserves)"
    };
    out += &line(label, actuators);
    out += &line("all muscles", get("all_muscles"));
    out += &line("all net joint moments", get("all_joint_moments"));
    out += &line(
        "gravity + velocity",
        get("gravity")
            .zip(get("velocity_coriolis_centripetal"))
            .map(|(a, b)| a + b),
    );
    out += &line("stance-limb muscles", get("stance_limb_muscles"));
    out += &line("swing-limb muscles", get("swing_limb_muscles"));
    out += &line("back muscles", get("trunk_muscles"));
    for (label, key) in [
        ("vasti (swing)", "swing_vasti"),
        ("iliopsoas (swing)", "swing_iliopsoas"),
        ("dorsiflexors (swing)", "swing_dorsiflexors"),
        ("soleus (swing)", "swing_soleus"),
        ("other plantarflexors (swing)", "swing_plantarflexors_other"),
        (
            "gluteus medius/minimus (stance)",
            "stance_gluteus_medius_minimus",
        ),
        ("gluteus maximus (stance)", "stance_gluteus_maximus"),
        ("rectus femoris (swing)", "swing_rectus_femoris"),
        ("gastrocnemius (swing)", "swing_gastrocnemius"),
        (
            "hamstrings incl. short head (swing)",
            "hamstrings_incl_bifemsh_swing",
        ),
    ] {
        out += &line(label, get(key));
    }
    let ankle = format!("ankle_angle_{}_moment", s.letter());
    if let Some(v) = doc.joint_moments.grouped_value(k, &ankle) {
        out += &line("net ankle moment (swing)", Some(v));
    }
    out += &line("residual (observed − sum)", get("residual"));
    if let Some(e) = estimated {
        out += &format!(
            "  muscle forces ESTIMATED by static optimization (not measured): {} of {} frames at a verified optimum; reserves and residuals carry up to {:.0} % of the joint moments (forces)\n",
            e.optimal_frames,
            e.frames,
            100.0 * e.reserve_share_max
        );
    }
    out
}
