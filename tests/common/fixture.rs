//! The built-in model's swing fixture (`fixtures/trials/default_swing`) as the tests analyse it.

use std::path::PathBuf;

use gaitdecomp::analysis::groups::Side;
use gaitdecomp::analysis::integration::Integration;
use gaitdecomp::analysis::ContactModel;
use gaitdecomp::commands::analyze::AnalyzeArgs;
use gaitdecomp::commands::iaa::IaaArgs;
use gaitdecomp::pipeline::{IaaOptions, PositionsOptions};

/// The fixture trial's folder.
pub fn dir() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/fixtures/trials/default_swing"
    ))
}

/// Its files analysed as `request.json` asks: weld on the stance foot (calcn_l), the right
/// swing, cubic spline, the whole trial, two threads.
pub fn analysis() -> AnalyzeArgs {
    let d = dir();
    AnalyzeArgs {
        iaa: IaaArgs {
            model: PathBuf::from(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/fixtures/models/gaitdecomp_default_23dof.osim"
            )),
            actuators: Some(d.join("swing_reserve_actuators.xml")),
            kinematics: d.join("swing_Kinematics_q.sto"),
            speeds: Some(d.join("swing_Kinematics_u.sto")),
            accelerations: Some(d.join("swing_Kinematics_dudt.sto")),
            forces: Some(d.join("swing_Actuation_force.sto")),
            external_loads: d.join("swing_grf.xml"),
            options: IaaOptions {
                contact: ContactModel::Weld,
                contact_bodies: vec!["calcn_l".into()],
                ..IaaOptions::default()
            },
        },
        groups: None,
        options: PositionsOptions {
            side: Some(Side::Right),
            integration: Integration::CubicSpline,
            threads: 2,
            ..PositionsOptions::default()
        },
    }
}
