//! Sign conventions of a model's flexion coordinates, read from the model instead of assumed.
//!
//! OpenSim models do not agree on the sign of knee flexion: in the legacy gait models
//! (gait2354, gait2392, gait10dof18musc and the built-in model derived from them)
//! `knee_angle_*` is **negative** in flexion (range about −120°…+10°); in the models current
//! pipelines hand out (Rajagopal2015/2016, LaiUhlrich2022) it is **positive** (0…120° or
//! 0…140°). `hip_flexion_*` is positive in flexion and `ankle_angle_*` positive in
//! dorsiflexion in all of them, but nothing downstream should rely on that either.
//!
//! # The rule
//!
//! The sign is decided from the coordinate's range `[lo, hi]`, using one anatomical fact per
//! joint: the knee and the hip flex much further than they extend, and the ankle plantarflexes
//! further than it dorsiflexes. So
//!
//! * knee (`knee_angle`) and hip (`hip_flexion`): **flexion** is toward the end of the range of
//!   larger magnitude (gait2354 knee −120°…10°: flexion negative; Rajagopal knee 0…120°: flexion
//!   positive; Rajagopal hip −30°…120°: flexion positive);
//! * ankle (`ankle_angle`): **dorsiflexion** is toward the end of smaller magnitude, i.e. away
//!   from the larger one (Rajagopal ankle −40°…30°: dorsiflexion positive).
//!
//! The range decides only when its two ends differ clearly in magnitude: by more than
//! [`AMBIGUITY_RATIO`] (10 %) of the larger one, both ends finite. Otherwise the range is
//! *ambiguous* (gait2354's hip −120°…120°, ankle −90°…90°; LaiUhlrich's ankle −50°…50°) and the
//! legacy models' sign is assumed — knee flexion negative, hip flexion positive, ankle
//! dorsiflexion positive — with [`FlexionSign::note`] saying so, for the caller to report.
//!
//! Coordinates are recognised by their name without the side suffix (`knee_angle`,
//! `hip_flexion`, `ankle_angle`, with or without `_r`/`_l`); any other coordinate (including the
//! patella coupler's `knee_angle_r_beta`) has no flexion sign here.

use crate::analysis::groups::base_name;
use crate::model::Model;

/// The two ends of a range are "clearly different" when their magnitudes differ by more than
/// this fraction of the larger one.
pub const AMBIGUITY_RATIO: f64 = 0.1;

/// The sign of a coordinate's value in a movement.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sign {
    Positive,
    Negative,
}

impl Sign {
    /// +1 or −1.
    pub fn signum(self) -> f64 {
        match self {
            Sign::Positive => 1.0,
            Sign::Negative => -1.0,
        }
    }

    pub fn opposite(self) -> Sign {
        match self {
            Sign::Positive => Sign::Negative,
            Sign::Negative => Sign::Positive,
        }
    }

    /// "positive" or "negative".
    pub fn word(self) -> &'static str {
        match self {
            Sign::Positive => "positive",
            Sign::Negative => "negative",
        }
    }

    fn of(x: f64) -> Sign {
        if x < 0.0 {
            Sign::Negative
        } else {
            Sign::Positive
        }
    }
}

/// The flexion coordinates this module knows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Joint {
    /// `knee_angle`: flexion / extension.
    Knee,
    /// `hip_flexion`: flexion / extension.
    Hip,
    /// `ankle_angle`: dorsiflexion / plantarflexion.
    Ankle,
}

impl Joint {
    /// The joint of a coordinate name (side suffix ignored), if it is one of the three.
    pub fn of(coordinate_name: &str) -> Option<Joint> {
        match base_name(coordinate_name) {
            "knee_angle" => Some(Joint::Knee),
            "hip_flexion" => Some(Joint::Hip),
            "ankle_angle" => Some(Joint::Ankle),
            _ => None,
        }
    }

    /// "knee", "hip", "ankle".
    pub fn name(self) -> &'static str {
        match self {
            Joint::Knee => "knee",
            Joint::Hip => "hip",
            Joint::Ankle => "ankle",
        }
    }

    /// The movement whose sign is reported and its opposite: ("flexion", "extension"), or
    /// ("dorsiflexion", "plantarflexion") for the ankle.
    pub fn movements(self) -> (&'static str, &'static str) {
        match self {
            Joint::Knee | Joint::Hip => ("flexion", "extension"),
            Joint::Ankle => ("dorsiflexion", "plantarflexion"),
        }
    }

    /// The sign of the legacy gait models (gait2354, gait2392, gait10dof18musc): knee flexion
    /// negative, hip flexion positive, ankle dorsiflexion positive.
    pub fn legacy_sign(self) -> Sign {
        match self {
            Joint::Knee => Sign::Negative,
            Joint::Hip | Joint::Ankle => Sign::Positive,
        }
    }
}

/// How the sign was decided.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Basis {
    /// From the coordinate's range (rad or m, as in the model).
    Range([f64; 2]),
    /// The range `[lo, hi]` does not tell: the legacy models' sign is assumed.
    LegacyFallback([f64; 2]),
}

/// The sign of flexion (dorsiflexion for the ankle) of one coordinate of a model.
#[derive(Debug, Clone, PartialEq)]
pub struct FlexionSign {
    /// The coordinate's name.
    pub coordinate: String,
    pub joint: Joint,
    /// The sign of the coordinate's value in flexion (dorsiflexion for the ankle).
    pub sign: Sign,
    pub basis: Basis,
    /// The coordinate is an angle (the range is then written in degrees).
    rotational: bool,
}

impl FlexionSign {
    /// The flexion (dorsiflexion) of a coordinate value or change: positive in flexion.
    pub fn flexion_of(&self, value: f64) -> f64 {
        self.sign.signum() * value
    }

    /// `a` is further in flexion (dorsiflexion) than `b` (strictly; false if either is NaN).
    pub fn more_flexed(&self, a: f64, b: f64) -> bool {
        match self.sign {
            Sign::Positive => a > b,
            Sign::Negative => a < b,
        }
    }

    /// "maximum" when flexion is positive, "minimum" when negative: which extreme of the
    /// coordinate is peak flexion.
    pub fn peak_word(&self) -> &'static str {
        match self.sign {
            Sign::Positive => "maximum",
            Sign::Negative => "minimum",
        }
    }

    /// The movement a value or change of the coordinate is, in words: "flexion"/"extension"
    /// ("dorsiflexion"/"plantarflexion" for the ankle); None for 0 or NaN.
    pub fn movement_of(&self, value: f64) -> Option<&'static str> {
        let f = self.flexion_of(value);
        let (toward, away) = self.joint.movements();
        if f > 0.0 {
            Some(toward)
        } else if f < 0.0 {
            Some(away)
        } else {
            None
        }
    }

    /// The convention in words, e.g. "knee flexion is positive knee_angle_r" (with "taken to
    /// be" when the legacy sign was assumed).
    pub fn convention(&self) -> String {
        let verb = match self.basis {
            Basis::Range(_) => "is",
            Basis::LegacyFallback(_) => "is taken to be",
        };
        format!(
            "{} {} {verb} {} {}",
            self.joint.name(),
            self.joint.movements().0,
            self.sign.word(),
            self.coordinate
        )
    }

    /// When the legacy sign was assumed: why, in words (None when the range decided).
    pub fn note(&self) -> Option<String> {
        let Basis::LegacyFallback(r) = self.basis else {
            return None;
        };
        let range = if self.rotational {
            format!("[{:.1}°, {:.1}°]", r[0].to_degrees(), r[1].to_degrees())
        } else {
            format!("[{}, {}]", r[0], r[1])
        };
        Some(format!(
            "the range of {} {range} does not tell the sign of {} {} (its ends do not differ clearly in magnitude): the legacy gait models' sign is assumed, {} {} {}",
            self.coordinate,
            self.joint.name(),
            self.joint.movements().0,
            self.joint.movements().0,
            self.sign.word(),
            self.coordinate
        ))
    }
}

/// The sign of flexion of a model's coordinate (dorsiflexion for `ankle_angle`), by the rule
/// of this module; None when the coordinate is not a knee, hip or ankle flexion coordinate.
pub fn flexion_sign(model: &Model, coordinate: usize) -> Option<FlexionSign> {
    let c = model.coordinates.get(coordinate)?;
    let joint = Joint::of(&c.name)?;
    let [lo, hi] = c.range;
    let (a, b) = (lo.abs(), hi.abs());
    let clear = lo.is_finite() && hi.is_finite() && (a - b).abs() > AMBIGUITY_RATIO * a.max(b);
    let (sign, basis) = if clear {
        let larger_end = Sign::of(if a > b { lo } else { hi });
        let sign = match joint {
            Joint::Knee | Joint::Hip => larger_end,
            Joint::Ankle => larger_end.opposite(),
        };
        (sign, Basis::Range(c.range))
    } else {
        (joint.legacy_sign(), Basis::LegacyFallback(c.range))
    };
    Some(FlexionSign {
        coordinate: c.name.clone(),
        joint,
        sign,
        basis,
        rotational: c.is_rotational,
    })
}

/// [`flexion_sign`] by coordinate name.
pub fn flexion_sign_of(model: &Model, coordinate_name: &str) -> Option<FlexionSign> {
    flexion_sign(model, model.coordinate_index(coordinate_name)?)
}
