//! Where an error is among an analysis' options, and hints that name options: typed, so that
//! each surface names them its own way (the CLI by its flags, `commands/names.rs`; the service
//! by its JSON fields, `service/names.rs`) instead of one surface's strings being matched by
//! the other.

use crate::analysis::groups::Side;
use crate::analysis::ContactModel;
use crate::trial::angle_units::AngleUnit;

/// An option of an analysis (the CLI's flag, the request's field).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    /// The interval's ends (`from`/`to`).
    Interval,
    /// Explicit frame times.
    Times,
    /// Gait events bounding the interval.
    Events,
    /// The swing side.
    Side,
    /// Every n-th kinematics row.
    Stride,
    /// The actuator forces (given, or how to compute them).
    Forces,
    /// Passive fiber forces in the static optimization.
    PassiveFiberForce,
    /// The contact model.
    Contact,
    /// The contact bodies.
    ContactBodies,
    /// The contact switching threshold (N).
    ForceThreshold,
    /// The low-pass cutoff on q (Hz).
    FilterCutoff,
    /// The unit of the rotational coordinates.
    AngleUnit,
    /// Static optimization's activation exponent.
    ActivationExponent,
    /// The speeds table.
    Speeds,
    /// The speeds and accelerations tables (both or neither).
    SpeedsAndAccelerations,
    /// The actuator file (reserves, residuals).
    Actuators,
    /// The events' vertical-force threshold (N).
    EventThreshold,
    /// The events' hysteresis (N).
    EventHysteresis,
    /// The reconstruction residual threshold (deg).
    ResidualThreshold,
    /// Joint-moment mode.
    JointMoments,
    /// The folder static optimization's `.sto` files are written to.
    StoFolder,
    /// The folder the fixture is written to.
    Output,
}

impl Field {
    /// Every field, for surfaces' tests (each is named by every surface).
    pub const ALL: &'static [Field] = &[
        Field::Interval,
        Field::Times,
        Field::Events,
        Field::Side,
        Field::Stride,
        Field::Forces,
        Field::PassiveFiberForce,
        Field::Contact,
        Field::ContactBodies,
        Field::ForceThreshold,
        Field::FilterCutoff,
        Field::AngleUnit,
        Field::ActivationExponent,
        Field::Speeds,
        Field::SpeedsAndAccelerations,
        Field::Actuators,
        Field::EventThreshold,
        Field::EventHysteresis,
        Field::ResidualThreshold,
        Field::JointMoments,
        Field::StoFolder,
        Field::Output,
    ];
}

/// An option with a value, as a hint suggests it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Setting {
    /// The option itself, without a value.
    Field(Field),
    /// The swing side.
    Side(Side),
    /// Forces computed by static optimization.
    StaticOptimization,
    /// Decompose by net joint moment.
    JointMoments,
    /// The unit of the rotational coordinates.
    Angles(AngleUnit),
    /// A contact model.
    Contact(ContactModel),
}

/// How a surface names options.
pub trait Names {
    /// The option (a flag, a JSON field).
    fn field(&self, f: Field) -> String;
    /// The option with its value, as a caller writes it.
    fn setting(&self, s: Setting) -> String;
}

/// One piece of a hint.
#[derive(Debug, Clone, PartialEq)]
enum Piece {
    Text(String),
    Setting(Setting),
}

/// A hint: text, with the options it names typed ([`Setting`]), rendered per surface by
/// [`Hint::render`]; plain text converts with `From`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Hint(Vec<Piece>);

impl Hint {
    pub fn new() -> Hint {
        Hint(Vec::new())
    }

    /// Appends text.
    pub fn text(mut self, t: impl Into<String>) -> Hint {
        self.0.push(Piece::Text(t.into()));
        self
    }

    /// Appends an option (with its value), named by the surface.
    pub fn setting(mut self, s: Setting) -> Hint {
        self.0.push(Piece::Setting(s));
        self
    }

    /// Appends an option, named by the surface.
    pub fn field(self, f: Field) -> Hint {
        self.setting(Setting::Field(f))
    }

    pub fn render(&self, names: &dyn Names) -> String {
        self.0
            .iter()
            .map(|p| match p {
                Piece::Text(t) => t.clone(),
                Piece::Setting(s) => names.setting(*s),
            })
            .collect()
    }
}

impl From<String> for Hint {
    fn from(t: String) -> Hint {
        Hint::new().text(t)
    }
}

impl From<&str> for Hint {
    fn from(t: &str) -> Hint {
        Hint::new().text(t)
    }
}

/// The command line's wording (the library's errors' `Display`).
impl std::fmt::Display for Hint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.render(&crate::commands::names::CliNames))
    }
}
