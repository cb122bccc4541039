//! Kinematics straight from a lab: an inverse-kinematics `.mot` (q only, degrees, 60 Hz) is
//! filtered and differentiated, and the joint-moment decomposition of its swing still adds up.

mod common;

use gaitdecomp::analysis::events::EndEvent;
use gaitdecomp::analysis::groups::Side;
use gaitdecomp::analysis::integration::Integration;
use gaitdecomp::commands::analyze::{run, AnalyzeArgs, Interval};
use gaitdecomp::commands::iaa::IaaArgs;
use gaitdecomp::pipeline::{IaaOptions, PositionsOptions};

#[test]
fn ik_motion_file_is_filtered_differentiated_and_decomposed() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let t = shared.join("opensim/trials/gait2354_walk1");
    let args = AnalyzeArgs {
        iaa: IaaArgs {
            model: shared.join("opensim/models/gait2354_subject01.osim"),
            kinematics: t.join("subject01_walk1_ik.mot"),
            external_loads: t.join("subject01_walk1_grf.xml"),
            options: IaaOptions {
                filter_hz: Some(6.0),
                ..IaaOptions::default()
            },
            ..IaaArgs::default()
        },
        groups: None,
        options: PositionsOptions {
            interval: Interval::Events {
                end: EndEvent::PeakKneeFlexion,
            },
            side: Some(Side::Left),
            stride: 1,
            integration: Integration::CubicSpline,
            event_threshold: 10.0,
            event_hysteresis: 0.0,
            velocities: false,
            time_series: true,
            threads: 1,
            residual_threshold: 1.0,
        },
    };
    let doc = run(&args).unwrap().document_value();
    let processing = doc["processing"]["kinematics"].as_str().unwrap();
    assert!(
        processing.contains("Butterworth")
            && processing.contains("6 Hz")
            && processing.contains("quintic"),
        "{processing}"
    );
    assert_eq!(doc["processing"]["angle_unit_of_files"], "degrees");
    // the left swing found in the IK data: toe-off 0.7983 s in the GRF, first IK frame after it
    assert!((doc["events"]["t0_s"].as_f64().unwrap() - 0.8).abs() < 1e-9);
    let knee = &doc["joint_moment_decomposition"]["grouped_at_t1"]["knee_angle_l"];
    let observed = knee["observed_change"].as_f64().unwrap();
    let residual = knee["residual"].as_f64().unwrap();
    assert!(
        observed < -10.0,
        "the knee flexes in early swing: {observed}"
    );
    // inverse dynamics of the same (filtered) motion drive the joint-moment model: it closes up
    // to the contact model's and integration's errors
    assert!(
        residual.abs() < 1.0,
        "knee residual {residual} deg of {observed}"
    );
}
