//! Fitting the ground-reaction splines on a window of the data, at the interpolating limit of
//! OpenSim's smoothing-parameter search, gives the same values inside the window as OpenSim's
//! whole-file fit with the search, to rounding (the windowed fit is what keeps a request fast).

mod common;

use gaitdecomp::io::external_loads::ExternalLoads;
use gaitdecomp::model::Model;
use gaitdecomp::trial::LoadSplines;

#[test]
fn windowed_fit_equals_the_whole_file_fit_inside_the_window() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let o = shared.join("opensim");
    // (The four trials' GRF files hold the same data.)
    let grf = "gait2354_walk1/subject01_walk1_grf.xml";
    let model = Model::from_osim_file(&o.join("models/gait2354_subject01.osim")).unwrap();
    let loads = ExternalLoads::read(&o.join("trials").join(grf)).unwrap();
    let full = LoadSplines::new(&model, &loads).unwrap();
    let time = &loads.data.time;
    let (first, last) = (time[0], time[time.len() - 1]);
    let mid = 0.5 * (first + last);
    // The start of the file, the swing analysed in the tests, a window in the middle, the
    // end, one instant.
    for window in [
        [first, first + 0.3],
        [0.83, 1.19],
        [mid - 0.18, mid + 0.18],
        [last - 0.3, last],
        [mid, mid],
    ] {
        let win = LoadSplines::fit(&model, &loads, window).unwrap();
        let mut worst: f64 = 0.0;
        for i in 0..=360 {
            let t = window[0] + (window[1] - window[0]) * i as f64 / 360.0;
            for c in 0..full.channels.len() {
                let (a, b) = (full.force_at(c, t), win.force_at(c, t));
                worst = worst.max((a - b).norm() / a.norm().max(1.0));
            }
        }
        println!(
                "{grf} [{:.3}, {:.3}] s: windowed vs whole-file GRF spline, largest relative difference {worst:.2e}",
                window[0], window[1]
            );
        // Measured: at most 1.1e-13 (a windowed fit with the full search gives up to 9.6e-14
        // on the same windows: both are rounding).
        assert!(worst < 1e-12, "{grf} {window:?}: {worst}");
    }
}
