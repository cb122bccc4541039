//! Measured external loads (GRF, COP, free torque) mapped onto the model and evaluated at any
//! time the way OpenSim's ExternalForce does: each column through a GCVSpline of degree 3
//! (interpolating) of the whole data file (piecewise linear for 2–3 rows, constant for 1), or
//! of the analysed span only. [`LoadLayout`] is the mapping alone, without the data.

use nalgebra::Vector3;

use crate::dynamics::Data;
use crate::error::{Error, InputError};
use crate::io::external_loads::ExternalLoads;
use crate::model::function::GcvSpline;
use crate::model::{Function, Model};

/// Where one external force acts on the model.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LoadTarget {
    pub name: String,
    /// Body the load is applied to.
    pub body: usize,
    /// Bodies (0 = ground) the force/torque and the point are expressed in.
    pub force_frame: usize,
    pub point_frame: usize,
}

/// The external forces of a loads file mapped onto a model (each body name checked), without
/// fitting any of the data: what a request needs to know before the analysed span is known.
#[derive(Debug, Clone)]
pub struct LoadLayout {
    pub targets: Vec<LoadTarget>,
}

impl LoadLayout {
    pub fn new(model: &Model, loads: &ExternalLoads) -> Result<LoadLayout, Error> {
        let body = |name: &str, what: &str, force: &str| -> Result<usize, Error> {
            let n = name.rsplit('/').next().unwrap_or(name);
            model.body_index(n).ok_or_else(|| {
                InputError::new(
                    "unknown-body",
                    format!("ExternalForce '{force}': {what} '{n}' is not a body of the model"),
                )
                .at(format!("ExternalLoads {force}"))
                .with_hint(format!("bodies: {}", model.body_list()))
                .into()
            })
        };
        let targets = loads
            .forces
            .iter()
            .map(|spec| {
                Ok(LoadTarget {
                    name: spec.name.clone(),
                    body: body(&spec.applied_to_body, "applied_to_body", &spec.name)?,
                    force_frame: body(
                        &spec.force_expressed_in_body,
                        "force_expressed_in_body",
                        &spec.name,
                    )?,
                    point_frame: body(
                        &spec.point_expressed_in_body,
                        "point_expressed_in_body",
                        &spec.name,
                    )?,
                })
            })
            .collect::<Result<_, Error>>()?;
        Ok(LoadLayout { targets })
    }
}

/// One external force, resolved against the model, with its data as functions of time.
#[derive(Debug, Clone)]
pub struct LoadChannel {
    pub target: LoadTarget,
    pub force: Option<[Function; 3]>,
    pub point: Option<[Function; 3]>,
    pub torque: Option<[Function; 3]>,
}

/// External loads ready to evaluate.
#[derive(Debug, Clone)]
pub struct LoadSplines {
    pub channels: Vec<LoadChannel>,
}

/// One load at one instant, in ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AppliedLoad {
    pub body: usize,
    /// Force on the body (N), ground frame.
    pub force: Vector3<f64>,
    /// Point of application (m), ground frame.
    pub point: Vector3<f64>,
    /// Free torque (N·m), ground frame.
    pub torque: Vector3<f64>,
}

/// Rows kept on each side of a fitting window: the interpolating spline's dependence on a
/// sample decays by a factor of about 0.27 per sample, so beyond this many samples the data
/// outside the window no longer change the values inside it at double precision.
const WINDOW_MARGIN_SAMPLES: usize = 60;

impl LoadSplines {
    /// Splines of the whole data file, by OpenSim's own search (what OpenSim's ExternalForce
    /// fits, bit for bit).
    pub fn new(model: &Model, loads: &ExternalLoads) -> Result<LoadSplines, Error> {
        Self::fit_rows(
            model,
            loads,
            0,
            loads.data.time.len() - 1,
            Fit::OpenSimSearch,
        )
    }

    /// Splines of the samples in `window` (s) plus a margin of samples on each side, each
    /// at the interpolating limit of OpenSim's search (see
    /// [`GcvSpline::interpolating_columns`]): for long files this is much cheaper than
    /// fitting all of them with the search, and inside the window the values agree with
    /// the whole-file fit to rounding (tests/external_loads_window.rs).
    pub fn fit(
        model: &Model,
        loads: &ExternalLoads,
        [a, b]: [f64; 2],
    ) -> Result<LoadSplines, Error> {
        let all = &loads.data.time;
        let lo = all
            .partition_point(|&t| t < a)
            .saturating_sub(WINDOW_MARGIN_SAMPLES);
        let hi = (all.partition_point(|&t| t <= b) + WINDOW_MARGIN_SAMPLES).min(all.len() - 1);
        Self::fit_rows(model, loads, lo, hi.max(lo), Fit::InterpolatingLimit)
    }

    /// Splines of the data rows `i0..=i1`.
    fn fit_rows(
        model: &Model,
        loads: &ExternalLoads,
        i0: usize,
        i1: usize,
        how: Fit,
    ) -> Result<LoadSplines, Error> {
        let all = &loads.data.time;
        let time = &all[i0..=i1];
        let layout = LoadLayout::new(model, loads)?;
        // Every data column of every force, fitted together (they share the time knots).
        let columns: Vec<[Option<[usize; 3]>; 3]> = (0..loads.forces.len())
            .map(|i| {
                let c = loads.columns(i);
                [c.force, c.point, c.torque]
            })
            .collect();
        let wanted: Vec<usize> = columns
            .iter()
            .flatten()
            .flatten()
            .flatten()
            .copied()
            .collect();
        let data: Vec<&[f64]> = wanted
            .iter()
            .map(|&k| &loads.data.column_at(k)[i0..=i1])
            .collect();
        let mut fitted = column_functions(time, &data, how).into_iter().zip(&wanted);
        let mut next = |c: Option<[usize; 3]>| -> Result<Option<[Function; 3]>, Error> {
            let Some(_) = c else { return Ok(None) };
            let mut f = Vec::with_capacity(3);
            for _ in 0..3 {
                let (function, &k) = fitted.next().expect("one function per wanted column");
                f.push(function.map_err(|e| {
                    Error::from(
                        InputError::new(
                            "external-loads-data",
                            format!("cannot interpolate column '{}': {e}", loads.data.labels[k]),
                        )
                        .at(loads.data.source.clone()),
                    )
                })?);
            }
            Ok(Some(f.try_into().expect("three")))
        };
        let mut channels = Vec::new();
        for (target, [force, point, torque]) in layout.targets.into_iter().zip(columns) {
            let (force, point, torque) = (next(force)?, next(point)?, next(torque)?);
            channels.push(LoadChannel {
                target,
                force,
                point,
                torque,
            });
        }
        Ok(LoadSplines { channels })
    }

    /// The force of channel `i` at time `t` in its own frame (norm is frame-independent).
    pub fn force_at(&self, i: usize, t: f64) -> Vector3<f64> {
        eval3(&self.channels[i].force, t)
    }

    /// All loads at time `t`, in ground, and the norm of each force as given (in its own frame,
    /// which is what OpenSim thresholds). Needs the position stage of `data` (for loads
    /// expressed in a body frame).
    pub fn evaluate(
        &self,
        t: f64,
        data: &Data,
        out: &mut Vec<AppliedLoad>,
        force_norms: &mut Vec<f64>,
    ) {
        out.clear();
        force_norms.clear();
        for ch in &self.channels {
            let at = &ch.target;
            let rot = |b: usize, v: Vector3<f64>| data.body_rotation[b] * v;
            let own = eval3(&ch.force, t);
            force_norms.push(own.norm());
            let force = rot(at.force_frame, own);
            let torque = rot(at.force_frame, eval3(&ch.torque, t));
            let point = match &ch.point {
                Some(_) => {
                    data.body_origin[at.point_frame] + rot(at.point_frame, eval3(&ch.point, t))
                }
                None => data.body_origin[at.body],
            };
            out.push(AppliedLoad {
                body: at.body,
                force,
                point,
                torque,
            });
        }
    }
}

fn eval3(f: &Option<[Function; 3]>, t: f64) -> Vector3<f64> {
    match f {
        Some(f) => Vector3::new(f[0].value(t), f[1].value(t), f[2].value(t)),
        None => Vector3::zeros(),
    }
}

/// How the data columns' GCVSplines are fitted.
#[derive(Debug, Clone, Copy)]
enum Fit {
    /// Woltring's smoothing-parameter search, as OpenSim runs it.
    OpenSimSearch,
    /// The limit that search tends to for error variance 0, directly.
    InterpolatingLimit,
}

/// OpenSim's choice of interpolant for data columns of `n` rows each: a constant, a
/// piecewise-linear function, or (from 4 rows) an interpolating cubic GCVSpline.
fn column_functions(
    time: &[f64],
    ys: &[&[f64]],
    how: Fit,
) -> Vec<Result<Function, crate::model::ModelError>> {
    match time.len() {
        1 => ys.iter().map(|y| Ok(Function::constant(y[0]))).collect(),
        2 | 3 => ys
            .iter()
            .map(|y| Function::piecewise_linear(time.to_vec(), y.to_vec()))
            .collect(),
        _ => match how {
            Fit::OpenSimSearch => GcvSpline::fit_columns(2, 0.0, time, ys),
            Fit::InterpolatingLimit => GcvSpline::interpolating_columns(2, time, ys),
        }
        .into_iter()
        .map(|f| f.map(Function::GcvSpline))
        .collect(),
    }
}
