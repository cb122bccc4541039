//! Nothing downstream assumes the legacy models' conventions: the sign of flexion is read from
//! each model (`analysis::conventions`), peak knee flexion follows it, and the paper's groups
//! know the Rajagopal/LaiUhlrich muscle names as well as the gait23xx ones.

use std::path::PathBuf;

use gaitdecomp::analysis::conventions::{flexion_sign_of, Basis, FlexionSign, Joint, Sign};
use gaitdecomp::analysis::events::{find_swing, ContactEvents, EndEvent};
use gaitdecomp::analysis::groups::{muscle_groups, GroupOverrides, MuscleInfo, Side};
use gaitdecomp::model::{parse_osim, Model};
use serde_json::Value;

mod common;

/// `../shared` beside the crate root, read in place: [`common::shared_dir`] (when it is absent:
/// `skipped: <test>: …` on stderr, the test recorded for the end-of-run count, and None, unless
/// `GAITDECOMP_REQUIRE_SHARED=1`, which fails the test).
fn shared() -> Option<PathBuf> {
    common::shared_dir()
}

/// A leg of pin joints (pelvis → femur → tibia → talus, and a patella on the femur), with the
/// given coordinate ranges in degrees.
fn leg_model(side: &str, hip: [f64; 2], knee: [f64; 2], ankle: [f64; 2]) -> String {
    let body = |name: &str| {
        format!(
            r#"<Body name="{name}_{side}"><mass>1</mass><mass_center>0 -0.2 0</mass_center><inertia>0.01 0.01 0.01 0 0 0</inertia></Body>"#
        )
    };
    let pin = |name: &str, parent: &str, child: &str, coord: &str, range: [f64; 2]| {
        let ppath = if parent == "ground" {
            "/ground".to_string()
        } else {
            format!("/bodyset/{parent}_{side}")
        };
        format!(
            r#"<PinJoint name="{name}_{side}">
  <socket_parent_frame>{parent}_offset</socket_parent_frame>
  <socket_child_frame>{child}_offset</socket_child_frame>
  <coordinates><Coordinate name="{coord}"><range>{} {}</range></Coordinate></coordinates>
  <frames>
    <PhysicalOffsetFrame name="{parent}_offset"><socket_parent>{ppath}</socket_parent><translation>0 -0.4 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame>
    <PhysicalOffsetFrame name="{child}_offset"><socket_parent>/bodyset/{child}_{side}</socket_parent><translation>0 0 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame>
  </frames>
</PinJoint>"#,
            range[0].to_radians(),
            range[1].to_radians()
        )
    };
    let bodies: String = ["femur", "tibia", "talus", "patella"]
        .iter()
        .map(|b| body(b))
        .collect();
    let joints = [
        pin(
            "hip",
            "ground",
            "femur",
            &format!("hip_flexion_{side}"),
            hip,
        ),
        pin(
            "knee",
            "femur",
            "tibia",
            &format!("knee_angle_{side}"),
            knee,
        ),
        pin(
            "ankle",
            "tibia",
            "talus",
            &format!("ankle_angle_{side}"),
            ankle,
        ),
        pin(
            "patellofemoral",
            "femur",
            "patella",
            &format!("knee_angle_{side}_beta"),
            [-1e8, 1e8],
        ),
    ]
    .concat();
    format!(
        r#"<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000"><Model name="leg">
<Ground name="ground"/>
<gravity>0 -9.80665 0</gravity>
<BodySet><objects>{bodies}</objects></BodySet>
<JointSet><objects>{joints}</objects></JointSet>
</Model></OpenSimDocument>"#
    )
}

fn sign(m: &Model, coordinate: &str) -> FlexionSign {
    flexion_sign_of(m, coordinate).unwrap_or_else(|| panic!("no flexion sign for {coordinate}"))
}

fn from_range(f: &FlexionSign) -> bool {
    matches!(f.basis, Basis::Range(_))
}

#[test]
fn flexion_sign_of_a_positive_knee_model() {
    // Rajagopal2016's ranges: hip −30…120°, knee 0…120°, ankle −40…30°
    let m = parse_osim(&leg_model("r", [-30.0, 120.0], [0.0, 120.0], [-40.0, 30.0])).unwrap();
    let knee = sign(&m, "knee_angle_r");
    assert_eq!((knee.joint, knee.sign), (Joint::Knee, Sign::Positive));
    assert!(from_range(&knee) && knee.note().is_none());
    assert_eq!(knee.convention(), "knee flexion is positive knee_angle_r");
    assert_eq!(knee.peak_word(), "maximum");
    assert_eq!(knee.movement_of(9.7), Some("flexion"));
    assert_eq!(knee.movement_of(-3.0), Some("extension"));
    assert_eq!(knee.movement_of(0.0), None);
    assert!(knee.more_flexed(1.0, 0.5) && !knee.more_flexed(0.5, 1.0));
    assert_eq!(knee.flexion_of(0.3), 0.3);
    let hip = sign(&m, "hip_flexion_r");
    assert_eq!(hip.sign, Sign::Positive);
    assert!(from_range(&hip));
    // the ankle plantarflexes further than it dorsiflexes: dorsiflexion toward the short end
    let ankle = sign(&m, "ankle_angle_r");
    assert_eq!((ankle.joint, ankle.sign), (Joint::Ankle, Sign::Positive));
    assert!(from_range(&ankle));
    assert_eq!(ankle.movement_of(5.0), Some("dorsiflexion"));
    assert_eq!(ankle.movement_of(-5.0), Some("plantarflexion"));
    assert_eq!(
        ankle.convention(),
        "ankle dorsiflexion is positive ankle_angle_r"
    );
    // the patella coupler's coordinate is not a flexion coordinate
    assert!(flexion_sign_of(&m, "knee_angle_r_beta").is_none());
    assert!(flexion_sign_of(&m, "no_such_coordinate").is_none());

    // LaiUhlrich2022's: knee 0…140°, ankle −50…50° (symmetric: the legacy sign, with a note)
    let m = parse_osim(&leg_model("l", [-30.0, 120.0], [0.0, 140.0], [-50.0, 50.0])).unwrap();
    assert_eq!(sign(&m, "knee_angle_l").sign, Sign::Positive);
    let ankle = sign(&m, "ankle_angle_l");
    assert_eq!(ankle.sign, Sign::Positive);
    assert!(matches!(ankle.basis, Basis::LegacyFallback(_)));
    let note = ankle.note().expect("a note for an assumed sign");
    assert!(
        note.contains("[-50.0°, 50.0°]") && note.contains("legacy"),
        "{note}"
    );
    assert!(ankle.convention().contains("is taken to be positive"));

    // a mirrored legacy knee (flexion toward −120°) and an ambiguous one
    let m = parse_osim(&leg_model(
        "r",
        [-120.0, 120.0],
        [-10.0, 120.0],
        [-30.0, 40.0],
    ))
    .unwrap();
    assert_eq!(sign(&m, "knee_angle_r").sign, Sign::Positive);
    assert_eq!(sign(&m, "ankle_angle_r").sign, Sign::Negative);
    let m = parse_osim(&leg_model(
        "r",
        [-30.0, 120.0],
        [-100.0, 95.0],
        [-40.0, 30.0],
    ))
    .unwrap();
    let knee = sign(&m, "knee_angle_r");
    assert_eq!(knee.sign, Sign::Negative, "the legacy knee sign is assumed");
    assert!(knee.note().is_some());
}

#[test]
fn flexion_sign_of_the_built_in_model() {
    // gait2354-like: knee −120…10°, hip −40…120°, ankle −40…30°: all decided by the range
    let m = parse_osim(gaitdecomp::fixture::DEFAULT_MODEL).unwrap();
    for s in ["r", "l"] {
        let knee = sign(&m, &format!("knee_angle_{s}"));
        assert_eq!(knee.sign, Sign::Negative);
        assert!(from_range(&knee));
        assert_eq!(
            knee.convention(),
            format!("knee flexion is negative knee_angle_{s}")
        );
        assert_eq!(knee.peak_word(), "minimum");
        assert_eq!(knee.movement_of(-9.7), Some("flexion"));
        assert_eq!(sign(&m, &format!("hip_flexion_{s}")).sign, Sign::Positive);
        assert_eq!(sign(&m, &format!("ankle_angle_{s}")).sign, Sign::Positive);
    }
}

#[test]
fn flexion_sign_of_the_legacy_models() {
    let Some(shared) = shared() else {
        return;
    };
    for model in [
        "gait2354_subject01.osim",
        "gait2392_subject01.osim",
        "gait10dof18musc_subject01.osim",
    ] {
        let m = Model::from_osim_file(&shared.join("opensim/models").join(model)).unwrap();
        for s in ["r", "l"] {
            // knee −120…10°: flexion negative, from the range
            let knee = sign(&m, &format!("knee_angle_{s}"));
            assert_eq!(knee.sign, Sign::Negative, "{model}");
            assert!(from_range(&knee), "{model}");
            // hip −120…120°, ankle ±90° (r) / ±60° (l): symmetric, the legacy (positive) sign
            for c in ["hip_flexion", "ankle_angle"] {
                let f = sign(&m, &format!("{c}_{s}"));
                assert_eq!(f.sign, Sign::Positive, "{model} {c}_{s}");
                assert!(
                    matches!(f.basis, Basis::LegacyFallback(_)),
                    "{model} {c}_{s}"
                );
                assert!(f.note().is_some());
            }
        }
    }
}

/// Kinematics every 10 ms over 0–0.8 s; toe-off at 0.1 s, heel strike at 0.6 s.
fn swing_of(knee: &[f64], flexion: &FlexionSign) -> gaitdecomp::analysis::events::Swing {
    let time: Vec<f64> = (0..=80).map(|i| i as f64 * 0.01).collect();
    let events = ContactEvents {
        toe_off: vec![0.1],
        heel_strike: vec![0.6],
    };
    find_swing(
        &events,
        &time,
        Some((knee, flexion)),
        EndEvent::PeakKneeFlexion,
        "r",
    )
    .unwrap()
}

#[test]
fn peak_knee_flexion_is_the_maximum_for_a_positive_knee() {
    let time: Vec<f64> = (0..=80).map(|i| i as f64 * 0.01).collect();
    // knee flexion (rad) through the swing: 0.6 rad at toe-off (0.1 s), peak 1.1 rad at 0.3 s,
    // back to 0.1 rad at heel strike, then a larger flexion after heel strike (ignored)
    let flexion: Vec<f64> = time
        .iter()
        .map(|&t| {
            if t < 0.6 {
                0.6 + 0.5 * (std::f64::consts::PI * (t - 0.1) / 0.4).sin()
                    - if t > 0.3 { 2.0 * (t - 0.3) } else { 0.0 }
            } else {
                2.0
            }
        })
        .collect();
    let peak = (10..60)
        .max_by(|&a, &b| flexion[a].total_cmp(&flexion[b]))
        .unwrap();
    assert_eq!(peak, 30);

    // Rajagopal-like: knee_angle = +flexion; the interval ends at its maximum
    let m = parse_osim(&leg_model("r", [-30.0, 120.0], [0.0, 120.0], [-40.0, 30.0])).unwrap();
    let positive = sign(&m, "knee_angle_r");
    let sw = swing_of(&flexion, &positive);
    assert_eq!((sw.start_row, sw.end_row), (10, peak));
    assert!(sw.notes.is_empty(), "{:?}", sw.notes);

    // gait2354-like: knee_angle = −flexion; the interval ends at its minimum, the same row
    let legacy = parse_osim(gaitdecomp::fixture::DEFAULT_MODEL).unwrap();
    let negative = sign(&legacy, "knee_angle_r");
    let mirrored: Vec<f64> = flexion.iter().map(|x| -x).collect();
    let sw = swing_of(&mirrored, &negative);
    assert_eq!((sw.start_row, sw.end_row), (10, peak));

    // taking the positive knee for a legacy one would end at its minimum instead (the last row
    // before heel strike), which is what the model's own sign avoids
    let sw = swing_of(&flexion, &negative);
    assert_eq!(sw.end_row, 59);

    // an assumed sign (ambiguous range) is said in the swing's notes
    let m = parse_osim(&leg_model(
        "r",
        [-30.0, 120.0],
        [-100.0, 95.0],
        [-40.0, 30.0],
    ))
    .unwrap();
    let assumed = sign(&m, "knee_angle_r");
    let sw = swing_of(&mirrored, &assumed);
    assert_eq!(sw.end_row, peak);
    assert!(
        sw.notes.iter().any(|n| n.contains("legacy")),
        "{:?}",
        sw.notes
    );
}

fn strings(v: &Value) -> Vec<String> {
    v.as_array()
        .unwrap_or_else(|| panic!("not an array: {v}"))
        .iter()
        .map(|s| s.as_str().unwrap().to_string())
        .collect()
}

#[test]
fn rajagopal_groups_equal_the_reference() {
    let Some(shared) = shared() else {
        return;
    };
    let path = shared.join("reference/rajagopal2016_walk/induced_positions.json");
    let r: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let groups = r["groups"].as_object().unwrap();
    let all = strings(&groups["all_muscles"]);
    assert_eq!(all.len(), 80);

    // the reference's muscle list is the model's
    let text = std::fs::read_to_string(shared.join("opensim/models/Rajagopal2016.osim")).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let in_model: Vec<String> = doc
        .descendants()
        .filter(|n| n.has_tag_name("ForceSet"))
        .flat_map(|f| f.descendants())
        .filter(|n| n.is_element() && n.tag_name().name().ends_with("Muscle"))
        .filter_map(|n| n.attribute("name").map(str::to_string))
        .collect();
    assert_eq!(in_model, all);

    let muscles: Vec<MuscleInfo> = all
        .iter()
        .map(|name| MuscleInfo {
            name: name.clone(),
            joints: strings(&r["muscle_joints_spanned"][name]),
        })
        .collect();
    assert!(r["group_notes"]
        .as_str()
        .unwrap()
        .starts_with("swing limb = side \"r\""));
    let ours = muscle_groups(
        &muscles,
        &[],
        &[],
        &[],
        Side::Right,
        &GroupOverrides::default(),
    );
    let ours_map: std::collections::BTreeMap<&str, &Vec<String>> =
        ours.iter().map(|(g, m)| (g.as_str(), m)).collect();
    let mut compared = 0;
    for (g, members) in groups {
        if g == "velocity_term_initial_speed" {
            continue; // a definition, not a group (analyze adds it)
        }
        let expected = strings(members);
        match ours_map.get(g.as_str()) {
            Some(m) => assert_eq!(*m, &expected, "group {g}"),
            // analyze leaves empty groups out (this trial has no reserves or residuals)
            None => assert!(expected.is_empty(), "group {g} missing: {expected:?}"),
        }
        compared += 1;
    }
    for (g, _) in &ours {
        assert!(groups.contains_key(g), "group {g} is not in the reference");
    }
    assert!(compared > 40, "{compared} groups compared");
    // every muscle is in exactly one anatomical group of its side
    for m in &all {
        let n = ours
            .iter()
            .filter(|(g, members)| {
                let (limb, kind) = g.split_once('_').unwrap_or_default();
                matches!(limb, "swing" | "stance")
                    && !matches!(kind, "limb_muscles" | "uniarticular" | "biarticular")
                    && members.contains(m)
            })
            .count();
        assert_eq!(n, 1, "{m} is in {n} anatomical groups");
    }

    // the other side swings: the same groups, mirrored
    let left = muscle_groups(
        &muscles,
        &[],
        &[],
        &[],
        Side::Left,
        &GroupOverrides::default(),
    );
    let get = |gs: &[(String, Vec<String>)], g: &str| {
        gs.iter()
            .find(|(n, _)| n == g)
            .map(|(_, m)| m.clone())
            .unwrap()
    };
    assert_eq!(
        get(&left, "swing_vasti"),
        ["vasint_l", "vaslat_l", "vasmed_l"]
    );
    assert_eq!(
        get(&left, "hamstrings_incl_bifemsh_swing"),
        ["bflh_l", "semimem_l", "semiten_l", "bfsh_l"]
    );
    assert_eq!(get(&left, "stance_soleus"), ["soleus_r"]);
}
