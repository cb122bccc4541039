//! The options of each analysis, with their one `Default` (the CLI's flag defaults and the
//! service's field defaults both read it), and the checks of their values, shared by both
//! surfaces: a value that passes is a valid option of the analysis.

use crate::analysis::events::EndEvent;
use crate::analysis::groups::Side;
use crate::analysis::integration::Integration;
use crate::analysis::{ContactModel, SwitchRule};
use crate::error::{Field, InputError, Setting};
use crate::pipeline::progress::Progress;
use crate::trial::angle_units::AngleUnit;

/// The low-pass cutoff (Hz) on q when u and u̇ are derived from it, unless a caller chooses
/// another or none.
pub const DEFAULT_FILTER_HZ: f64 = 6.0;

/// The options of an induced acceleration analysis (and of the trial inputs every analysis
/// builds: filter, angle unit, contact).
#[derive(Debug, Clone, PartialEq)]
pub struct IaaOptions {
    /// Cutoff (Hz) of the zero-lag Butterworth filter applied to q when u and u̇ are derived
    /// from it; None = no filtering.
    pub filter_hz: Option<f64>,
    /// Compute the actuator forces by static optimization at the analysed rows instead of
    /// reading them.
    pub estimate_forces: bool,
    /// With `estimate_forces`: include the muscles' passive fiber forces in the static
    /// optimization (beyond OpenSim).
    pub passive_fiber_force: bool,
    pub contact: ContactModel,
    /// Default: every body an external load is applied to.
    pub contact_bodies: Vec<String>,
    /// A foot is constrained while its measured force exceeds this (N).
    pub force_threshold: f64,
    pub rule: SwitchRule,
    /// The rows analysed: `times` (the rows nearest them), else those in `from`..`to` (each end
    /// defaulting to the kinematics').
    pub from: Option<f64>,
    pub to: Option<f64>,
    pub times: Vec<f64>,
    /// Decompose by net joint moment instead of by actuator.
    pub joint_moments: bool,
    /// The unit of the rotational columns, overriding the files' headers (checked against the
    /// data).
    pub angles: Option<AngleUnit>,
    /// Where the runs count the frames they solve (default: nowhere).
    pub progress: Progress,
}

impl Default for IaaOptions {
    fn default() -> Self {
        IaaOptions {
            filter_hz: Some(DEFAULT_FILTER_HZ),
            estimate_forces: false,
            passive_fiber_force: false,
            contact: ContactModel::Rolling,
            contact_bodies: vec![],
            force_threshold: 10.0,
            rule: SwitchRule::ForceNorm,
            from: None,
            to: None,
            times: vec![],
            joint_moments: false,
            angles: None,
            progress: Progress::default(),
        }
    }
}

impl IaaOptions {
    /// Passive fiber forces are an option of the static optimization that estimates the
    /// forces: refused without it.
    pub fn check_forces(&self) -> Result<(), InputError> {
        if self.passive_fiber_force && !self.estimate_forces {
            return Err(InputError::new(
                "passive-fiber-force-without-static-optimization",
                "passive fiber forces apply to the forces static optimization estimates, and they were not asked for",
            )
            .at_field(Field::PassiveFiberForce)
            .with_hint(
                crate::error::Hint::new()
                    .text("add ")
                    .setting(Setting::StaticOptimization)
                    .text(", or leave ")
                    .field(Field::PassiveFiberForce)
                    .text(" out (given forces are used as they are)"),
            ));
        }
        Ok(())
    }
}

/// How the interval of an induced position analysis is chosen.
#[derive(Debug, Clone, PartialEq)]
pub enum Interval {
    /// From/to (or the whole kinematics when both are absent).
    Explicit { from: Option<f64>, to: Option<f64> },
    /// The frame grid itself: the rows nearest these times.
    Times(Vec<f64>),
    /// From the data: toe-off of the side's foot to peak knee flexion or heel strike.
    Events { end: EndEvent },
}

impl Interval {
    /// The interval between two gait events, by name (`toe-off` then `peak-knee-flexion` or
    /// `heel-strike`).
    pub fn events(pair: &[&str]) -> Result<Interval, InputError> {
        match pair {
            ["toe-off", "peak-knee-flexion"] => Ok(Interval::Events {
                end: EndEvent::PeakKneeFlexion,
            }),
            ["toe-off", "heel-strike"] => Ok(Interval::Events {
                end: EndEvent::HeelStrike,
            }),
            _ => Err(
                InputError::new("bad-option", format!("unknown event pair {pair:?}"))
                    .at_field(Field::Events)
                    .with_hint("use toe-off,peak-knee-flexion or toe-off,heel-strike"),
            ),
        }
    }
}

/// The options of an induced position analysis (beside the [`IaaOptions`] of its inputs and
/// forces; their rows are this `interval`'s).
#[derive(Debug, Clone, PartialEq)]
pub struct PositionsOptions {
    pub interval: Interval,
    /// The swing side (groups, events, summary). Inferred for explicit intervals when exactly
    /// one foot is off the ground at the start.
    pub side: Option<Side>,
    /// Use every `stride`-th kinematics row from the first, the last row always included
    /// (at least 1: see [`stride`]).
    pub stride: usize,
    pub integration: Integration,
    /// Vertical-force threshold (N) and hysteresis (N) for events.
    pub event_threshold: f64,
    pub event_hysteresis: f64,
    /// Add induced velocities to the output.
    pub velocities: bool,
    /// Include the per-frame series (positions, and velocities when asked) besides the values
    /// at t1; they are nearly all of the document's size.
    pub time_series: bool,
    pub threads: usize,
    /// Residual (deg or m/100) above which the reconstruction is flagged.
    pub residual_threshold: f64,
}

impl Default for PositionsOptions {
    /// The whole trial, trapezoidal integration, events at 10 N, the time series, one thread,
    /// the residual flagged above 1°.
    fn default() -> Self {
        PositionsOptions {
            interval: Interval::Explicit {
                from: None,
                to: None,
            },
            side: None,
            stride: 1,
            integration: Integration::Trapezoid,
            event_threshold: 10.0,
            event_hysteresis: 0.0,
            velocities: false,
            time_series: true,
            threads: 1,
            residual_threshold: 1.0,
        }
    }
}

impl PositionsOptions {
    /// Checks the values a caller chose (the stride and the thresholds).
    pub fn check(&self) -> Result<(), InputError> {
        stride(self.stride)?;
        let events = [
            (
                Field::EventThreshold,
                "events' force threshold",
                self.event_threshold,
            ),
            (
                Field::EventHysteresis,
                "events' hysteresis",
                self.event_hysteresis,
            ),
        ];
        for (field, what, v) in events {
            non_negative(field, what, v, " N")?;
        }
        non_negative(
            Field::ResidualThreshold,
            "residual threshold",
            self.residual_threshold,
            "",
        )?;
        Ok(())
    }
}

/// A stride of rows: at least 1.
pub fn stride(n: usize) -> Result<usize, InputError> {
    if n == 0 {
        return Err(
            InputError::new("bad-option", "the stride must be at least 1 (1: every row)")
                .at_field(Field::Stride),
        );
    }
    Ok(n)
}

/// A threshold: finite and non-negative. `what` and `unit` (e.g. `" N"`) name it in the
/// message.
pub fn non_negative(field: Field, what: &str, v: f64, unit: &str) -> Result<f64, InputError> {
    if !(v.is_finite() && v >= 0.0) {
        return Err(InputError::new(
            "bad-option",
            format!("{what} {v}{unit} must be a finite, non-negative number"),
        )
        .at_field(field));
    }
    Ok(v)
}
