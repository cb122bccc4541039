//! The command line's names of the analyses' options: its flags (what `main.rs` declares).

use crate::error::{Field, Names, Setting};
use crate::trial::angle_units::AngleUnit;

/// Options named by their flags.
pub struct CliNames;

/// The flag of an option.
pub fn flag(f: Field) -> &'static str {
    match f {
        Field::Interval => "--from/--to",
        Field::Times => "--times",
        Field::Events => "--events",
        Field::Side => "--side",
        Field::Stride => "--stride",
        Field::Forces => "--forces",
        Field::PassiveFiberForce => "--passive-fiber-force",
        Field::Contact => "--contact",
        Field::ContactBodies => "--contact-bodies",
        Field::ForceThreshold => "--force-threshold",
        Field::FilterCutoff => "--filter-hz",
        Field::AngleUnit => "--angles",
        Field::ActivationExponent => "--activation-exponent",
        Field::Speeds => "--speeds",
        Field::SpeedsAndAccelerations => "--speeds/--accelerations",
        Field::Actuators => "--actuators",
        Field::EventThreshold => "--event-threshold",
        Field::EventHysteresis => "--event-hysteresis",
        Field::ResidualThreshold => "--residual-threshold",
        Field::JointMoments => "--joint-moments",
        Field::StoFolder => "--sto",
        Field::Output => "--out",
    }
}

impl Names for CliNames {
    fn field(&self, f: Field) -> String {
        flag(f).to_string()
    }

    fn setting(&self, s: Setting) -> String {
        match s {
            Setting::Field(f) => flag(f).to_string(),
            Setting::Side(side) => format!("--side {}", side.letter()),
            Setting::StaticOptimization => "--forces static-optimization".into(),
            Setting::JointMoments => "--joint-moments".into(),
            Setting::Angles(AngleUnit::Degrees) => "--angles deg".into(),
            Setting::Angles(AngleUnit::Radians) => "--angles rad".into(),
            Setting::Contact(m) => format!("--contact {}", m.as_str()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::groups::Side;

    /// Every option has a flag that `gaitdecomp` declares (or a pair of them).
    #[test]
    fn every_field_is_a_flag() {
        for &f in Field::ALL {
            for part in flag(f).split('/') {
                assert!(part.starts_with("--"), "{f:?}: {part}");
            }
        }
        assert_eq!(CliNames.setting(Setting::Side(Side::Left)), "--side l");
    }
}
