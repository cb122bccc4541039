//! Actuator forces per frame (N for path, point actuators; N·m for torque and coordinate
//! actuators), mapped by name onto the model's actuators and onto the kinematics time grid.

use crate::error::{Error, Field, Hint, InputError};
use crate::io::storage::Storage;
use crate::model::Model;

/// Forces of every actuator of the model, per kinematics frame.
#[derive(Debug, Clone, PartialEq)]
pub struct ActuatorForces {
    /// Indices into `Model::forces` of the actuators, in model order.
    pub actuators: Vec<usize>,
    /// `values[frame][actuator]`.
    pub values: Vec<Vec<f64>>,
    pub warnings: Vec<String>,
}

/// Largest plausible actuator force (N) or torque (N·m): no real gait data reach it.
pub const PLAUSIBLE_FORCE: f64 = 1e5;

/// Time tolerance for "same time stamp" (s).
const SAME_TIME: f64 = 1e-9;

impl ActuatorForces {
    /// The model's actuators (those that apply force), in ForceSet order.
    pub fn model_actuators(model: &Model) -> Vec<usize> {
        model
            .forces
            .iter()
            .enumerate()
            .filter(|(_, f)| f.applies_force && f.force.is_actuator())
            .map(|(i, _)| i)
            .collect()
    }

    /// Maps a storage (e.g. CMC `Actuation_force.sto`) onto the model and the kinematics times:
    /// rows at the same times are taken as they are, other times are interpolated linearly
    /// between the two neighbouring rows; times outside the file are refused.
    pub fn from_storage(
        model: &Model,
        s: &Storage,
        times: &[f64],
    ) -> Result<ActuatorForces, Error> {
        let actuators = Self::model_actuators(model);
        // Every column must name an actuator, so every duplicate is one that is used.
        if let Some(d) = s.duplicate_labels.first() {
            return Err(s.refuse_duplicate(d, "actuator force").into());
        }
        let mut missing = Vec::new();
        let mut cols = Vec::new();
        for &a in &actuators {
            match s.column_index(&model.forces[a].name) {
                Some(c) => cols.push(c),
                None => missing.push(model.forces[a].name.clone()),
            }
        }
        if !missing.is_empty() {
            return Err(InputError::new(
                "missing-actuator",
                format!(
                    "{} model actuator(s) have no force column: {}",
                    missing.len(),
                    missing.join(", ")
                ),
            )
            .at(s.source.clone())
            .with_hint(
                Hint::new()
                    .text("give a force for every actuator of the model (and of the ")
                    .field(Field::Actuators)
                    .text(" file), by name"),
            )
            .into());
        }
        let extra: Vec<&str> = s
            .labels
            .iter()
            .filter(|l| !actuators.iter().any(|&a| model.forces[a].name == **l))
            .map(String::as_str)
            .collect();
        if !extra.is_empty() {
            let hint = if extra.iter().any(|e| {
                ["FX", "FY", "FZ", "MX", "MY", "MZ"].contains(e) || e.ends_with("_reserve")
            }) {
                Hint::new()
                    .text("these look like CMC reserve/residual actuators: pass the CMC actuator file with ")
                    .field(Field::Actuators)
            } else {
                Hint::from("every force column must name an actuator of the model")
            };
            return Err(InputError::new(
                "unknown-actuator",
                format!(
                    "{} force column(s) name no actuator of the model: {}",
                    extra.len(),
                    extra.join(", ")
                ),
            )
            .at(s.source.clone())
            .with_hint(hint)
            .into());
        }
        for (j, &c) in cols.iter().enumerate() {
            let col = s.column_at(c);
            if let Some(r) = col
                .iter()
                .position(|v| !v.is_finite() || v.abs() > PLAUSIBLE_FORCE)
            {
                return Err(InputError::new(
                    "implausible-value",
                    format!(
                        "column '{}' at time {} s: actuator force {:e} is physically absurd \
                         (plausible range |value| <= {PLAUSIBLE_FORCE:e} N or N·m)",
                        model.forces[actuators[j]].name, s.time[r], col[r]
                    ),
                )
                .at(s.source.clone())
                .with_hint("no real gait data reach this: check the file (a corrupted value or a column of another quantity)")
                .into());
            }
        }
        let (t0, t1) = (s.time[0], s.time[s.time.len() - 1]);
        let mut values = Vec::with_capacity(times.len());
        let mut interpolated = 0;
        for &t in times {
            if t < t0 - SAME_TIME || t > t1 + SAME_TIME {
                return Err(InputError::new(
                    "time-grids-do-not-overlap",
                    format!("kinematics time {t} s is outside the forces' time range [{t0}, {t1}] s"),
                )
                .at(s.source.clone())
                .with_hint("forces and kinematics must cover the same interval (e.g. both from one CMC run)")
                .into());
            }
            let i = s.time.partition_point(|&x| x < t - SAME_TIME);
            let row: Vec<f64> = if i < s.time.len() && (s.time[i] - t).abs() <= SAME_TIME {
                cols.iter().map(|&c| s.column_at(c)[i]).collect()
            } else {
                interpolated += 1;
                let (a, b) = (i - 1, i);
                let w = (t - s.time[a]) / (s.time[b] - s.time[a]);
                cols.iter()
                    .map(|&c| (1.0 - w) * s.column_at(c)[a] + w * s.column_at(c)[b])
                    .collect()
            };
            values.push(row);
        }
        let mut warnings = Vec::new();
        if interpolated > 0 {
            warnings.push(format!(
                "{interpolated} frame(s) between the rows of {}: forces interpolated linearly",
                s.source
            ));
        }
        Ok(ActuatorForces {
            actuators,
            values,
            warnings,
        })
    }
}
