//! The service's names of the analyses' options: where each is in a request (a JSON pointer
//! into the body, or into the multipart `options` part) and how a hint writes it (the JSON a
//! caller sends).

use crate::analysis::groups::Side;
use crate::error::{Field, Names, Setting};
use crate::trial::angle_units::AngleUnit;

/// Where the options are in a multipart request (`Prepared::options_at`).
pub const OPTIONS_PART: &str = "options#";

/// The pointer of an option in the request, under `options_at` (`""`: the JSON body;
/// [`OPTIONS_PART`]: the multipart options). None: the service has no such option (the CLI's
/// output folders), so the error has no place in the request.
pub fn pointer(f: Field, options_at: &str) -> Option<String> {
    let multipart = options_at == OPTIONS_PART;
    let p = match f {
        Field::Interval | Field::Times | Field::Events => "/interval",
        Field::Side => "/side",
        Field::Stride => "/stride",
        Field::Forces | Field::PassiveFiberForce | Field::ActivationExponent => "/actuator_forces",
        Field::Contact => "/contact/model",
        Field::ContactBodies => "/contact/bodies",
        Field::ForceThreshold => "/contact/force_threshold_N",
        Field::FilterCutoff => "/filter/cutoff_Hz",
        Field::AngleUnit if multipart => "/angle_unit",
        Field::AngleUnit => "/kinematics/angle_unit",
        // (multipart: parts of their own, named by the library's sources)
        Field::Speeds | Field::SpeedsAndAccelerations => "/kinematics/speeds",
        Field::Actuators => "/model/actuators_xml",
        Field::EventThreshold => "/events/threshold_N",
        Field::EventHysteresis => "/events/hysteresis_N",
        Field::ResidualThreshold => "/residual_threshold_deg",
        Field::JointMoments => "/joint_moments",
        Field::StoFolder | Field::Output => return None,
    };
    Some(format!("{options_at}{p}"))
}

/// Options named as a request writes them.
pub struct WireNames;

/// An option's field as a person reads it in a hint: the pointer's path, dotted.
fn field_name(f: Field) -> String {
    match f {
        Field::Interval => "interval (from_s/to_s)".into(),
        Field::Times => "interval.times_s".into(),
        Field::Events => "interval (start_event/end_event)".into(),
        Field::Speeds | Field::SpeedsAndAccelerations => "kinematics.speeds/accelerations".into(),
        Field::AngleUnit => "angle_unit".into(),
        Field::PassiveFiberForce => "passive fiber forces".into(),
        Field::ActivationExponent => "activation exponent".into(),
        other => match pointer(other, "") {
            Some(p) => p.trim_start_matches('/').replace('/', "."),
            None => "this option".into(),
        },
    }
}

impl Names for WireNames {
    fn field(&self, f: Field) -> String {
        field_name(f)
    }

    fn setting(&self, s: Setting) -> String {
        match s {
            Setting::Field(f) => field_name(f),
            Setting::Side(Side::Right) => r#""side": "r""#.into(),
            Setting::Side(Side::Left) => r#""side": "l""#.into(),
            Setting::StaticOptimization => {
                r#""actuator_forces": {"from": "static_optimization"}"#.into()
            }
            Setting::JointMoments => r#""joint_moments": true"#.into(),
            Setting::Angles(AngleUnit::Degrees) => r#""angle_unit": "deg""#.into(),
            Setting::Angles(AngleUnit::Radians) => r#""angle_unit": "rad""#.into(),
            Setting::Contact(m) => format!(r#""contact": {{"model": "{}"}}"#, m.as_str()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every option the service has is named without a CLI flag.
    #[test]
    fn no_field_is_named_by_a_flag() {
        for &f in Field::ALL {
            assert!(!WireNames.field(f).contains("--"), "{f:?}");
            if let Some(p) = pointer(f, "") {
                assert!(p.starts_with('/'), "{f:?}: {p}");
            }
        }
    }
}
