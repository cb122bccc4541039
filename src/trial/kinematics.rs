//! Kinematics (q, u, u̇ per frame) mapped by column name onto a model's coordinates, in SI units.

use crate::error::{Field, InputError};
use crate::io::storage::Storage;
use crate::model::{Model, MotionType};
use crate::trial::angle_units::{check_rate_unit, resolve_angle_unit, AngleResolution, AngleUnit};

/// Time series of generalized coordinates, speeds and accelerations, in CoordinateSet order,
/// SI units (rad, m; rad/s, m/s; rad/s², m/s²).
#[derive(Debug, Clone, PartialEq)]
pub struct Kinematics {
    pub time: Vec<f64>,
    /// `q[frame][coordinate]`.
    pub q: Vec<Vec<f64>>,
    /// Speeds; zeros when no speeds were given (see `warnings`).
    pub u: Vec<Vec<f64>>,
    pub udot: Option<Vec<Vec<f64>>>,
    pub has_speeds: bool,
    /// The unit the rotational columns were read in, and why.
    pub angle_unit: AngleResolution,
    /// Columns of the files that are not coordinates of the model (reported, ignored).
    pub ignored_columns: Vec<String>,
    pub warnings: Vec<String>,
}

/// Same-time tolerance between the rows of the q, u and u̇ files (s).
const SAME_TIME: f64 = 1e-9;

impl Kinematics {
    /// Maps storage files onto the model. `declared`: the user's explicit angle unit, if any.
    pub fn from_storages(
        model: &Model,
        mut q: Storage,
        u: Option<Storage>,
        udot: Option<Storage>,
        declared: Option<AngleUnit>,
    ) -> Result<Kinematics, crate::error::Error> {
        // Duplicate labels: refused where a coordinate is read, listed where they are not used.
        let mut warnings: Vec<String> = Vec::new();
        for s in std::iter::once(&q).chain(u.iter()).chain(udot.iter()) {
            for c in &model.coordinates {
                if let Some(d) = s.duplicate(&c.name) {
                    return Err(s.refuse_duplicate(d, "model coordinate").into());
                }
            }
            warnings.extend(s.unused_duplicates_warning(|l| model.coordinate_index(l).is_some()));
        }
        // OpenSim converts only MotionType Rotational columns between degrees and radians
        // (SimbodyEngine::convertDegreesToRadians): a Coupled coordinate such as the Rajagopal
        // patella's knee_angle_r_beta is an angle, but its columns are always in radians.
        let rotational: Vec<&str> = model
            .coordinates
            .iter()
            .filter(|c| c.motion_type == MotionType::Rotational)
            .map(|c| c.name.as_str())
            .collect();
        let angle_unit = resolve_angle_unit(&q, &rotational, declared)?;
        warnings.extend(angle_unit.warning.iter().cloned());
        let mut rates = Vec::new();
        for s in [u, udot].into_iter() {
            match s {
                Some(mut s) => {
                    check_same_grid(&q, &s)?;
                    let r = check_rate_unit(&q, &s, &rotational, &angle_unit)?;
                    warnings.extend(r.warning.clone());
                    if angle_unit.unit == AngleUnit::Degrees {
                        s.convert_to_radians(&rotational);
                    }
                    rates.push(Some(s));
                }
                None => rates.push(None),
            }
        }
        if angle_unit.unit == AngleUnit::Degrees {
            q.convert_to_radians(&rotational);
        }
        let udot_s = rates.pop().flatten();
        let u_s = rates.pop().flatten();

        let n = q.n_rows();
        let nc = model.n_coordinates();
        let mut qv = vec![vec![0.0; nc]; n];
        let mut uv = vec![vec![0.0; nc]; n];
        let mut av = udot_s.as_ref().map(|_| vec![vec![0.0; nc]; n]);
        let mut implied = Vec::new();
        for (k, c) in model.coordinates.iter().enumerate() {
            match q.column(&c.name) {
                Some(col) => {
                    for (r, v) in col.iter().enumerate() {
                        qv[r][k] = *v;
                    }
                }
                None if model.coupler_of(k).is_some() => implied.push((k, 0)),
                None if c.locked => {
                    warnings.push(format!(
                        "locked coordinate '{}' is not in {}: held at its default value {}",
                        c.name, q.source, c.default_value
                    ));
                    for row in qv.iter_mut() {
                        row[k] = c.default_value;
                    }
                }
                None => {
                    return Err(InputError::new(
                        "missing-coordinate",
                        format!("model coordinate '{}' has no column", c.name),
                    )
                    .at(q.source.clone())
                    .with_hint(
                        "kinematics must hold every unlocked coordinate of the model, by name",
                    )
                    .into())
                }
            }
            for (which, (store, out)) in [(&u_s, Some(&mut uv)), (&udot_s, av.as_mut())]
                .into_iter()
                .enumerate()
            {
                if let (Some(s), Some(out)) = (store, out) {
                    match s.column(&c.name) {
                        Some(col) => {
                            for (r, v) in col.iter().enumerate() {
                                out[r][k] = *v;
                            }
                        }
                        None if c.locked => {}
                        None if model.coupler_of(k).is_some() => implied.push((k, which + 1)),
                        None => return Err(InputError::new(
                            "missing-coordinate",
                            format!("model coordinate '{}' has no column", c.name),
                        )
                        .at(s.source.clone())
                        .with_hint(
                            "speeds and accelerations must hold every unlocked coordinate, by name",
                        )
                        .into()),
                    }
                }
            }
        }
        // Coupler-dependent coordinates the files leave out follow their coupler exactly (what
        // OpenSim's assembly gives them).
        // (`implied`: (coordinate, 0 = q / 1 = u / 2 = u̇) per missing column.)
        for &(k, which) in &implied {
            let c = model
                .coupler_of(k)
                .expect("implied coordinates have a coupler");
            let i = c.independent;
            for r in 0..n {
                let udot = av.as_ref().map_or(0.0, |a| a[r][i]);
                let [q, u, a] = c.implied(qv[r][i], uv[r][i], udot);
                match which {
                    0 => qv[r][k] = q,
                    1 => uv[r][k] = u,
                    _ => {
                        if let Some(av) = av.as_mut() {
                            av[r][k] = a;
                        }
                    }
                }
            }
            let file = match which {
                0 => &q.source,
                1 => &u_s.as_ref().expect("speeds given").source,
                _ => &udot_s.as_ref().expect("accelerations given").source,
            };
            warnings.push(format!(
                "coupled coordinate '{}' is not in {file}: computed from '{}' by coupler '{}'",
                model.coordinates[k].name, model.coordinates[i].name, c.name
            ));
        }
        let mut ignored: Vec<String> = q
            .labels
            .iter()
            .filter(|l| model.coordinate_index(l).is_none())
            .cloned()
            .collect();
        ignored.dedup_by(|a, b| a == b);
        {
            let mut seen = std::collections::HashSet::new();
            ignored.retain(|l| seen.insert(l.clone()));
        }
        for s in [&u_s, &udot_s].into_iter().flatten() {
            for l in &s.labels {
                if model.coordinate_index(l).is_none() && !ignored.contains(l) {
                    ignored.push(l.clone());
                }
            }
        }
        if !ignored.is_empty() {
            warnings.push(format!(
                "ignored {} column(s) that are not model coordinates: {}",
                ignored.len(),
                ignored.join(", ")
            ));
        }
        let degrees = angle_unit.unit == AngleUnit::Degrees;
        check_plausible(model, &q.source, &q.time, &qv, 0, degrees)?;
        if let Some(s) = &u_s {
            check_plausible(model, &s.source, &q.time, &uv, 1, degrees)?;
        }
        if let (Some(s), Some(av)) = (&udot_s, &av) {
            check_plausible(model, &s.source, &q.time, av, 2, degrees)?;
        }
        let has_speeds = u_s.is_some();
        if !has_speeds {
            warnings.push(
                "no speeds given: u = 0 (velocity-dependent quantities are zero)".to_string(),
            );
        }
        Ok(Kinematics {
            time: q.time.clone(),
            q: qv,
            u: uv,
            udot: av,
            has_speeds,
            angle_unit,
            ignored_columns: ignored,
            warnings,
        })
    }

    /// Replaces q by its zero-lag low-pass filtered version (`cutoff_hz`, None = no filtering)
    /// and u, u̇ by the exact derivatives of a quintic spline through it — for kinematics that
    /// hold q only (inverse-kinematics output). Needs uniformly sampled frames for filtering.
    /// Returns a description of the processing.
    pub fn derive_rates(&mut self, cutoff_hz: Option<f64>) -> Result<String, InputError> {
        let n = self.n_frames();
        if n < 6 {
            return Err(InputError::new(
                "too-few-frames",
                format!("{n} frames are too few to differentiate (need at least 6)"),
            ));
        }
        let t = self.time.clone();
        let nq = self.q[0].len();
        let mut description = String::new();
        if let Some(fc) = cutoff_hz {
            let dt: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
            let mean = (t[n - 1] - t[0]) / (n - 1) as f64;
            if dt
                .iter()
                .any(|d| (d - mean).abs() > 1e-6 * mean.max(1e-9) + 1e-9)
            {
                return Err(InputError::new(
                    "irregular-sampling",
                    "the kinematics are not uniformly sampled, which the Butterworth filter needs",
                )
                .with_hint("give uniformly sampled IK output, or pass speeds and accelerations"));
            }
            let fs = 1.0 / mean;
            for k in 0..nq {
                let x: Vec<f64> = self.q.iter().map(|r| r[k]).collect();
                let y = crate::signal::lowpass_zero_lag(&x, fs, fc).map_err(|e| {
                    InputError::new("bad-filter", e.0).at_field(Field::FilterCutoff)
                })?;
                for (r, v) in self.q.iter_mut().zip(y) {
                    r[k] = v;
                }
            }
            description += &format!("q low-pass filtered: zero-lag Butterworth (2nd order, forward and backward = 4th order), cutoff {fc} Hz at {fs:.6} Hz sampling; ");
        } else {
            description += "q not filtered; ";
        }
        let mut udot = vec![vec![0.0; nq]; n];
        for k in 0..nq {
            let y: Vec<f64> = self.q.iter().map(|r| r[k]).collect();
            let (_, d1, d2) = crate::signal::spline_derivatives(&t, &y).map_err(|e| {
                InputError::new(
                    "bad-kinematics",
                    format!("cannot fit a spline to the coordinate series: {e}"),
                )
            })?;
            for r in 0..n {
                self.u[r][k] = d1[r];
                udot[r][k] = d2[r];
            }
        }
        self.udot = Some(udot);
        self.has_speeds = true;
        description += "u and udot are the exact first and second derivatives of a quintic interpolating spline (GCVSpline, half order 3) through q";
        self.warnings.retain(|w| !w.starts_with("no speeds given"));
        Ok(description)
    }

    pub fn n_frames(&self) -> usize {
        self.time.len()
    }

    /// The row nearest each requested time; times outside the data are refused.
    pub fn rows_nearest(&self, times: &[f64]) -> Result<Vec<usize>, InputError> {
        let (t0, t1) = (self.time[0], self.time[self.time.len() - 1]);
        times
            .iter()
            .map(|&t| {
                if !t.is_finite() || t < t0 - SAME_TIME || t > t1 + SAME_TIME {
                    return Err(InputError::new(
                        "time-out-of-range",
                        format!("requested time {t} s is outside the data [{t0}, {t1}] s"),
                    )
                    .at_field(Field::Times)
                    .with_hint("ask only for times the kinematics cover"));
                }
                let i = self.time.partition_point(|&x| x < t);
                Ok(if i == 0 {
                    0
                } else if i >= self.time.len() || (t - self.time[i - 1]) <= (self.time[i] - t) {
                    i.min(self.time.len()) - 1
                } else {
                    i
                })
            })
            .collect()
    }
}

/// Bounds beyond which no real gait data go, in SI after unit resolution, per derivative order
/// (q, u, u̇): rotational (rad, rad/s, rad/s²) and translational (m, m/s, m/s²).
pub const PLAUSIBLE_ROTATION: [f64; 3] = [1e3, 1e4, 1e6];
pub const PLAUSIBLE_TRANSLATION: [f64; 3] = [1e3, 1e4, 1e6];

/// Refuses a value beyond [`PLAUSIBLE_ROTATION`]/[`PLAUSIBLE_TRANSLATION`] (the first found:
/// file, column, time, value, the plausible range). `order`: 0 = q, 1 = u, 2 = u̇;
/// `degrees`: the file's rotational columns were in degrees (its value is then said too).
pub fn check_plausible(
    model: &Model,
    source: &str,
    time: &[f64],
    rows: &[Vec<f64>],
    order: usize,
    degrees: bool,
) -> Result<(), InputError> {
    for (k, c) in model.coordinates.iter().enumerate() {
        let translational = c.motion_type == MotionType::Translational;
        let (bound, unit) = if translational {
            (PLAUSIBLE_TRANSLATION[order], ["m", "m/s", "m/s²"][order])
        } else {
            (PLAUSIBLE_ROTATION[order], ["rad", "rad/s", "rad/s²"][order])
        };
        for (r, row) in rows.iter().enumerate() {
            let v = row[k];
            if !v.is_finite() || v.abs() > bound {
                let what = ["coordinate", "speed", "acceleration"][order];
                let in_file = if degrees && c.motion_type == MotionType::Rotational {
                    format!(" (the file's {:e}, read in degrees)", v.to_degrees())
                } else {
                    String::new()
                };
                return Err(InputError::new(
                    "implausible-value",
                    format!(
                        "column '{}' at time {} s: {what} {v:e} {unit}{in_file} is physically \
                         absurd (plausible range |value| <= {bound:e} {unit}, after unit \
                         resolution)",
                        c.name, time[r]
                    ),
                )
                .at(source.to_string())
                .with_hint(
                    "no real gait data reach this: check the file (a corrupted value, a wrong \
                     unit or a column of another quantity)",
                ));
            }
        }
    }
    Ok(())
}

fn check_same_grid(q: &Storage, other: &Storage) -> Result<(), InputError> {
    let same = q.n_rows() == other.n_rows()
        && q.time
            .iter()
            .zip(&other.time)
            .all(|(a, b)| (a - b).abs() <= SAME_TIME);
    if same {
        return Ok(());
    }
    let detail = if q.n_rows() != other.n_rows() {
        format!(
            "{} has {} rows, {} has {}",
            q.source,
            q.n_rows(),
            other.source,
            other.n_rows()
        )
    } else {
        let i = q
            .time
            .iter()
            .zip(&other.time)
            .position(|(a, b)| (a - b).abs() > SAME_TIME)
            .unwrap_or(0);
        format!(
            "row {}: {} s in {} vs {} s in {}",
            i + 1,
            q.time[i],
            q.source,
            other.time[i],
            other.source
        )
    };
    Err(InputError::new(
        "time-grid-mismatch",
        format!("the kinematics files are not on one time grid: {detail}"),
    )
    .at(other.source.clone())
    .with_hint("q, u and u̇ must come from the same run (e.g. the three CMC Kinematics files)"))
}
