//! A trial's inputs mapped onto the model, before frames are chosen: what the CLI reads from
//! files and the service parses from a request, the same type for both.

use crate::analysis::{ContactModel, ContactSettings};
use crate::error::{Error, Field, InputError};
use crate::io::external_loads::ExternalLoads;
use crate::io::storage::Storage;
use crate::model::Model;
use crate::pipeline::options::{non_negative, IaaOptions};
use crate::trial::{Kinematics, LoadLayout};

/// Holds locked coordinates at their default value with zero speed, as OpenSim's AnalyzeTool does.
fn apply_locks(model: &Model, kin: &mut Kinematics) {
    for (k, c) in model.coordinates.iter().enumerate() {
        if c.locked {
            for r in 0..kin.n_frames() {
                kin.q[r][k] = c.default_value;
                kin.u[r][k] = 0.0;
                if let Some(a) = kin.udot.as_mut() {
                    a[r][k] = 0.0;
                }
            }
        }
    }
}

/// The inputs of a trial read from files and mapped onto the model, before choosing frames.
#[derive(Clone)]
pub struct TrialInputs {
    pub model: Model,
    pub kinematics: Kinematics,
    /// Where the external loads act (bodies, frames), checked against the model. Their data
    /// are fitted by each analysis on its own span ([`problem_for_rows`]): a lab that sends a
    /// whole trial and asks for part of it pays for that part only.
    pub load_layout: LoadLayout,
    /// The measured loads as read (for events).
    pub external: ExternalLoads,
    pub settings: ContactSettings,
    pub warnings: Vec<String>,
    /// How the kinematics were processed (said in the output).
    pub processing: String,
}

impl TrialInputs {
    /// Maps already-read inputs (files, or the same parsed from a request) onto the model.
    /// Of `options` only the contact settings and the angle unit are used.
    pub fn new(
        model: Model,
        q: Storage,
        u: Storage,
        udot: Storage,
        external: ExternalLoads,
        options: &IaaOptions,
    ) -> Result<TrialInputs, Error> {
        let kinematics = Kinematics::from_storages(&model, q, Some(u), Some(udot), options.angles)?;
        Self::assemble(
            model,
            kinematics,
            external,
            options,
            "q, u, udot as given (no filtering)".into(),
        )
    }

    /// Inputs from coordinates and speeds (e.g. the states of a CMC or RRA run): u̇ is the
    /// derivative of the natural quintic interpolating spline through u at the rows (OpenSim's
    /// GCVSpline of half order 3, error variance 0), which is what OpenSim's StaticOptimization
    /// computes from the same states.
    pub fn from_speeds(
        model: Model,
        q: Storage,
        u: Storage,
        external: ExternalLoads,
        options: &IaaOptions,
    ) -> Result<TrialInputs, Error> {
        let source = u.source.clone();
        let mut kinematics = Kinematics::from_storages(&model, q, Some(u), None, options.angles)?;
        let n = kinematics.n_frames();
        if n < 6 {
            return Err(InputError::new(
                "too-few-frames",
                format!("{n} frames are too few to differentiate the speeds (need at least 6)"),
            )
            .at(source)
            .into());
        }
        let nq = kinematics.u[0].len();
        let mut udot = vec![vec![0.0; nq]; n];
        for k in 0..nq {
            let y: Vec<f64> = kinematics.u.iter().map(|r| r[k]).collect();
            let (_, d1, _) = crate::signal::spline_derivatives(&kinematics.time, &y)
                .map_err(|e| InputError::new("bad-speeds", e).at(source.clone()))?;
            for (row, v) in udot.iter_mut().zip(d1) {
                row[k] = v;
            }
        }
        kinematics.udot = Some(udot);
        Self::assemble(
            model,
            kinematics,
            external,
            options,
            "q and u as given; u̇ the derivative of the natural quintic interpolating spline through u at the rows (as OpenSim's StaticOptimization)".into(),
        )
    }

    /// Inputs from coordinates only (e.g. inverse-kinematics output in degrees): q filtered at
    /// `options.filter_hz`, u and u̇ from a spline through it.
    pub fn from_positions(
        model: Model,
        q: Storage,
        external: ExternalLoads,
        options: &IaaOptions,
    ) -> Result<TrialInputs, Error> {
        let source = q.source.clone();
        let mut kinematics = Kinematics::from_storages(&model, q, None, None, options.angles)?;
        // (too few frames, irregular sampling: a property of the coordinates' table)
        let processing = kinematics.derive_rates(options.filter_hz).map_err(|e| {
            match (&e.location, e.field) {
                (None, None) => e.at(source),
                _ => e,
            }
        })?;
        Self::assemble(model, kinematics, external, options, processing)
    }

    /// Locks, load splines on the kinematics' span, contact settings, warnings.
    fn assemble(
        model: Model,
        mut kinematics: Kinematics,
        external: ExternalLoads,
        options: &IaaOptions,
        processing: String,
    ) -> Result<TrialInputs, Error> {
        apply_locks(&model, &mut kinematics);
        let load_layout = LoadLayout::new(&model, &external)?;
        let settings = contact_settings(&model, &load_layout, options)?;
        let mut warnings: Vec<String> = model.warnings.clone();
        warnings.extend(kinematics.warnings.iter().cloned());
        Ok(TrialInputs {
            model,
            kinematics,
            load_layout,
            external,
            settings,
            warnings,
            processing,
        })
    }
}

fn contact_settings(
    model: &Model,
    loads: &LoadLayout,
    args: &IaaOptions,
) -> Result<ContactSettings, Error> {
    let bodies: Vec<usize> = if args.contact_bodies.is_empty() {
        let mut b: Vec<usize> = Vec::new();
        for ch in &loads.targets {
            if !b.contains(&ch.body) {
                b.push(ch.body);
            }
        }
        b
    } else {
        args.contact_bodies
            .iter()
            .map(|name| {
                let body = model.body_index(name).ok_or_else(|| {
                    Error::from(InputError::new("unknown-contact-body", format!("contact body '{name}' is not a body of the model")).at_field(Field::ContactBodies).with_hint(format!("bodies: {}", model.body_list())))
                })?;
                if !loads.targets.iter().any(|c| c.body == body) && args.contact != ContactModel::None {
                    return Err(InputError::new("unknown-contact-body", format!("contact body '{name}' has no external load applied to it"))
                        .at_field(Field::ContactBodies)
                        .with_hint("each contact body needs an ExternalForce (its measured force decides when it is constrained and where)")
                        .into());
                }
                Ok(body)
            })
            .collect::<Result<_, Error>>()?
    };
    non_negative(
        Field::ForceThreshold,
        "force threshold",
        args.force_threshold,
        " N",
    )?;
    Ok(ContactSettings {
        model: args.contact,
        bodies,
        rule: args.rule,
        force_threshold: args.force_threshold,
        friction_coefficient: 0.75,
        contact_radius: 0.01,
    })
}
