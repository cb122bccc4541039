//! Reads the real OpenSim files in ../shared/opensim/trials (see its README.md) with the storage
//! and ExternalLoads readers and checks them against the README's figures.

mod common;

use std::path::{Path, PathBuf};

use gaitdecomp::io::external_loads::ExternalLoads;
use gaitdecomp::io::storage::{ParseOptions, Storage};
use gaitdecomp::trial::angle_units::{
    check_rate_unit, resolve_angle_unit, AngleUnit, AngleUnitSource,
};

/// The 23 coordinates of gait2354/gait2392 (CoordinateSet order).
const COORDS_23: &[&str] = &[
    "pelvis_tilt",
    "pelvis_list",
    "pelvis_rotation",
    "pelvis_tx",
    "pelvis_ty",
    "pelvis_tz",
    "hip_flexion_r",
    "hip_adduction_r",
    "hip_rotation_r",
    "knee_angle_r",
    "ankle_angle_r",
    "subtalar_angle_r",
    "mtp_angle_r",
    "hip_flexion_l",
    "hip_adduction_l",
    "hip_rotation_l",
    "knee_angle_l",
    "ankle_angle_l",
    "subtalar_angle_l",
    "mtp_angle_l",
    "lumbar_extension",
    "lumbar_bending",
    "lumbar_rotation",
];

/// The 10 coordinates of gait10dof18musc.
const COORDS_10: &[&str] = &[
    "pelvis_tilt",
    "pelvis_tx",
    "pelvis_ty",
    "hip_flexion_r",
    "knee_angle_r",
    "ankle_angle_r",
    "hip_flexion_l",
    "knee_angle_l",
    "ankle_angle_l",
    "lumbar_extension",
];

fn rotational(coords: &[&'static str]) -> Vec<&'static str> {
    coords
        .iter()
        .copied()
        .filter(|c| !c.starts_with("pelvis_t") || *c == "pelvis_tilt")
        .collect()
}

fn trials() -> Option<PathBuf> {
    Some(common::shared_dir()?.join("opensim/trials"))
}

fn read(path: &Path) -> Storage {
    Storage::read(path).unwrap_or_else(|e| panic!("{e}"))
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

/// (file, rows, labels after time, first time, last time)
const EXPECTED: &[(&str, usize, usize, f64, f64)] = &[
    (
        "gait2354_walk1/subject01_walk1_Kinematics_q.sto",
        54,
        23,
        0.83,
        1.19,
    ),
    (
        "gait2354_walk1/subject01_walk1_Kinematics_u.sto",
        54,
        23,
        0.83,
        1.19,
    ),
    (
        "gait2354_walk1/subject01_walk1_Kinematics_dudt.sto",
        54,
        23,
        0.83,
        1.19,
    ),
    (
        "gait2354_walk1/subject01_walk1_Actuation_force.sto",
        54,
        77,
        0.83,
        1.19,
    ),
    (
        "gait2354_walk1/subject01_walk1_states.sto",
        522,
        154,
        0.83,
        1.19,
    ),
    ("gait2354_walk1/subject01_walk1_grf.mot", 1501, 18, 0.0, 2.5),
    ("gait2354_walk1/subject01_walk1_ik.mot", 73, 23, 0.4, 1.6),
    (
        "gait2392_walk1/subject01_walk1_Kinematics_q.sto",
        1460,
        23,
        0.53,
        1.989,
    ),
    (
        "gait2392_walk1/subject01_walk1_Kinematics_u.sto",
        1460,
        23,
        0.53,
        1.989,
    ),
    (
        "gait2392_walk1/subject01_walk1_Kinematics_dudt.sto",
        1460,
        23,
        0.53,
        1.989,
    ),
    (
        "gait2392_walk1/subject01_walk1_Actuation_force.sto",
        1460,
        115,
        0.53,
        1.989,
    ),
    ("gait2392_walk1/subject01_walk1_grf.mot", 1501, 18, 0.0, 2.5),
    (
        "gait10dof_walk/walk_subject_Kinematics_q.sto",
        4416,
        10,
        0.03,
        2.494,
    ),
    (
        "gait10dof_walk/walk_subject_Kinematics_u.sto",
        4416,
        10,
        0.03,
        2.494,
    ),
    (
        "gait10dof_walk/walk_subject_Kinematics_dudt.sto",
        4416,
        10,
        0.03,
        2.494,
    ),
    (
        "gait10dof_walk/walk_subject_Actuation_force.sto",
        4416,
        28,
        0.03,
        2.494,
    ),
    ("gait10dof_walk/subject01_walk_grf.mot", 1501, 18, 0.0, 2.5),
    ("gait10dof_walk/subject01_walk_IK.mot", 151, 10, 0.0, 2.5),
    ("gait2354_sim/sim_Kinematics_q.sto", 25, 23, 0.83, 0.95),
    ("gait2354_sim/sim_Kinematics_u.sto", 25, 23, 0.83, 0.95),
    ("gait2354_sim/sim_Kinematics_dudt.sto", 25, 23, 0.83, 0.95),
    ("gait2354_sim/sim_Actuation_force.sto", 25, 77, 0.83, 0.95),
    ("gait2354_sim/subject01_walk1_grf.mot", 1501, 18, 0.0, 2.5),
];

/// The SIMM-format IK file with duplicate labels (GRF columns of both plates named alike).
const IK_2392: &str = "gait2392_walk1/subject01_walk1_ik.mot";

#[test]
fn every_storage_file_reads_with_the_readme_counts() {
    let Some(trials) = trials() else { return };
    // Every .sto/.mot present reads (the SIMM IK with renamed duplicate labels).
    let mut found = Vec::new();
    for trial in std::fs::read_dir(&trials).unwrap() {
        for file in std::fs::read_dir(trial.unwrap().path()).unwrap() {
            let path = file.unwrap().path();
            let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
            if ext != "sto" && ext != "mot" {
                continue;
            }
            let rel = path
                .strip_prefix(&trials)
                .unwrap()
                .to_string_lossy()
                .replace('\\', "/");
            let options = ParseOptions {
                rename_duplicate_labels: rel == IK_2392,
            };
            let s = Storage::read_with(&path, &options).unwrap_or_else(|e| panic!("{e}"));
            assert!(s.n_rows() > 0, "{rel}");
            found.push(rel);
        }
    }
    for &(rel, rows, labels, t0, t1) in EXPECTED {
        assert!(found.iter().any(|f| f == rel), "{rel} not found");
        let s = read(&trials.join(rel));
        assert_eq!(s.n_rows(), rows, "{rel} rows");
        assert_eq!(s.labels.len(), labels, "{rel} labels");
        assert!(close(s.time[0], t0, 1e-9), "{rel} first time {}", s.time[0]);
        assert!(close(*s.time.last().unwrap(), t1, 1e-9), "{rel} last time");
        if rel.contains("Kinematics") || rel.contains("_ik.mot") || rel.contains("_IK.mot") {
            let coords = if rel.starts_with("gait10dof") {
                COORDS_10
            } else {
                COORDS_23
            };
            for c in coords {
                assert!(s.column(c).is_some(), "{rel}: no column {c}");
            }
        }
    }
    assert!(found.iter().any(|f| f == IK_2392));
}

#[test]
fn grf_values_and_header() {
    let Some(trials) = trials() else { return };
    let s = read(&trials.join("gait2354_walk1/subject01_walk1_grf.mot"));
    assert_eq!(s.name, "subject01_walk1_grf.mot");
    assert_eq!(s.in_degrees, Some(true));
    assert_eq!(s.header_value("nColumns"), Some("19"));
    assert_eq!(s.labels[0], "ground_force_vx");
    assert_eq!(s.labels[17], "1_ground_torque_z");
    assert_eq!(s.column("ground_force_vy").unwrap()[0], 745.4661142);
    assert_eq!(s.column("ground_force_vx").unwrap()[1], 103.2043876);
    assert!(s
        .column("ground_force_py")
        .unwrap()
        .iter()
        .all(|&y| y == -0.0075));
    assert!(s
        .column("1_ground_force_py")
        .unwrap()
        .iter()
        .all(|&y| y == -0.0075));
    // 600 Hz: rows at 0.0017 s and 1.24 s.
    assert_eq!(s.nearest_row(0.0017).unwrap(), 1);
    assert_eq!(s.nearest_row(1.24).unwrap(), 744);
    assert!(s
        .nearest_row(2.6)
        .unwrap_err()
        .to_string()
        .contains("0 to 2.5 s"));
    // The identical copies are identical after parsing too.
    for other in [
        "gait2392_walk1/subject01_walk1_grf.mot",
        "gait10dof_walk/subject01_walk_grf.mot",
        "gait2354_sim/subject01_walk1_grf.mot",
    ] {
        let o = read(&trials.join(other));
        assert_eq!((&o.labels, &o.time), (&s.labels, &s.time));
        assert_eq!(o.column_at(17), s.column_at(17));
    }
}

#[test]
fn cmc_kinematics_values() {
    let Some(trials) = trials() else { return };
    let q = read(&trials.join("gait2354_walk1/subject01_walk1_Kinematics_q.sto"));
    assert_eq!(q.name, "Coordinates");
    assert_eq!(q.labels, COORDS_23);
    assert_eq!(q.column("pelvis_tilt").unwrap()[0], 4.1661023574808);
    let q = read(&trials.join("gait2392_walk1/subject01_walk1_Kinematics_q.sto"));
    assert_eq!(q.in_degrees, Some(false));
    // gait2392's column order is not the CoordinateSet order.
    assert_eq!(
        &q.labels[..4],
        ["pelvis_tx", "pelvis_ty", "pelvis_tz", "pelvis_tilt"]
    );
    assert_eq!(q.column("pelvis_tx").unwrap()[0], 0.58746651);
    assert_eq!(q.column("hip_flexion_r").unwrap()[1], 18.13987789);
}

#[test]
fn angle_units_of_the_cmc_files() {
    let Some(trials) = trials() else { return };
    let cases = [
        (
            "gait2354_walk1/subject01_walk1_Kinematics",
            COORDS_23,
            AngleUnitSource::Header,
        ),
        (
            "gait2392_walk1/subject01_walk1_Kinematics",
            COORDS_23,
            AngleUnitSource::Data,
        ),
        (
            "gait10dof_walk/walk_subject_Kinematics",
            COORDS_10,
            AngleUnitSource::Header,
        ),
        (
            "gait2354_sim/sim_Kinematics",
            COORDS_23,
            AngleUnitSource::Header,
        ),
    ];
    for (stem, coords, source) in cases {
        let rot = rotational(coords);
        let q = read(&trials.join(format!("{stem}_q.sto")));
        let u = read(&trials.join(format!("{stem}_u.sto")));
        let udot = read(&trials.join(format!("{stem}_dudt.sto")));
        let r = resolve_angle_unit(&q, &rot, None).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!((r.unit, r.source), (AngleUnit::Degrees, source), "{stem}");
        if source == AngleUnitSource::Data {
            // gait2392: inDegrees=no over degrees.
            let w = r.warning.clone().unwrap();
            assert!(w.contains("header says inDegrees=no"), "{w}");
            assert!(w.contains("quirk of OpenSim CMC output"), "{w}");
        } else {
            assert_eq!(r.warning, None);
        }
        // |q| reaches 68-70 degrees in every CMC q file (the sim trial's right foot goes far).
        let m = rot
            .iter()
            .flat_map(|c| q.column(c).unwrap().iter())
            .fold(0.0f64, |m, v| m.max(v.abs()));
        if !stem.starts_with("gait2354_sim") {
            assert!((68.0..=70.5).contains(&m), "{stem}: max |q| {m}");
        }
        // u and udot follow q; the slope check passes.
        let ur = check_rate_unit(&q, &u, &rot, &r).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(ur.unit, AngleUnit::Degrees);
        assert_eq!(
            ur.warning.is_some(),
            source == AngleUnitSource::Data,
            "{stem}"
        );
        let ar = check_rate_unit(&u, &udot, &rot, &ur).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(ar.unit, AngleUnit::Degrees);
        // udot checked against q directly (second derivative) works too.
        let ar = check_rate_unit(&q, &udot, &rot, &r).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            ar.warning.is_some(),
            source == AngleUnitSource::Data,
            "{stem}"
        );
        // Declaring radians is refused with the column that proves degrees.
        let e = resolve_angle_unit(&q, &rot, Some(AngleUnit::Radians)).unwrap_err();
        assert!(e.hint.unwrap().to_string().contains("--angles deg"));
        // Mixing units is caught: udot in rad/s² against u in deg/s.
        let mut udot_rad = udot.clone();
        udot_rad.convert_to_radians(&rot);
        let e = check_rate_unit(&u, &udot_rad, &rot, &ur).unwrap_err();
        assert!(e.message.contains("π/180"), "{e}");
        let e = check_rate_unit(&q, &udot_rad, &rot, &r).unwrap_err();
        assert!(e.message.contains("second time derivative"), "{e}");
        let mut u_rad = u.clone();
        u_rad.convert_to_radians(&rot);
        let e = check_rate_unit(&q, &u_rad, &rot, &r).unwrap_err();
        assert!(e.message.contains("π/180"), "{e}");
    }
}

#[test]
fn states_file_is_radians_and_matches_q() {
    let Some(trials) = trials() else { return };
    let rot = rotational(COORDS_23);
    let states = read(&trials.join("gait2354_walk1/subject01_walk1_states.sto"));
    assert_eq!(states.name, "subject01_walk1_states");
    let r = resolve_angle_unit(&states, &rot, None).unwrap();
    assert_eq!(
        (r.unit, r.source),
        (AngleUnit::Radians, AngleUnitSource::Header)
    );
    assert!(states.column("knee_angle_r_u").is_some());
    let mut q = read(&trials.join("gait2354_walk1/subject01_walk1_Kinematics_q.sto"));
    q.convert_to_radians(&rot);
    assert_eq!(q.in_degrees, Some(false));
    for c in COORDS_23 {
        let a = q.column(c).unwrap()[0];
        let b = states.column(c).unwrap()[0];
        assert!(close(a, b, 1e-12), "{c}: {a} vs {b}");
    }
    // Translations untouched by the conversion.
    assert_eq!(q.column("pelvis_ty").unwrap()[0], 1.0238919922671896);
}

#[test]
fn simm_ik_file() {
    let Some(trials) = trials() else { return };
    let path = trials.join(IK_2392);
    // Duplicate labels (the GRF columns of the two feet, which no coordinate uses) are kept and
    // listed, not refused: only a duplicate of a column that is read is refused, where it is.
    let plain = Storage::read(&path).unwrap();
    let d = plain
        .duplicate("ground_force_vx")
        .expect("ground_force_vx is listed as duplicated");
    assert!(d.columns.len() >= 2, "{:?}", d.columns);
    let e = plain.refuse_duplicate(d, "model coordinate");
    assert!(!e.to_string().contains("rename_duplicate_labels"), "{e}");
    assert!(!e
        .hint
        .as_ref()
        .map(|h| h.to_string())
        .unwrap_or_default()
        .contains("rename_duplicate_labels"));
    let options = ParseOptions {
        rename_duplicate_labels: true,
    };
    let s = Storage::read_with(&path, &options).unwrap();
    assert_eq!(s.name, "first trial");
    assert_eq!(s.header_value("name"), Some("first trial"));
    assert_eq!(s.header_value("datacolumns"), Some("165"));
    assert_eq!(s.header_value("range"), Some("0.500000 4.000000"));
    assert_eq!(s.in_degrees, None);
    assert_eq!((s.n_rows(), s.labels.len()), (211, 164));
    assert_eq!(s.labels[0], "pelvis_tx");
    assert_eq!(s.labels[23], "R.ASIS_tx");
    assert!(s.column("1_ground_force_vx").is_some());
    assert!(s.column("1_ground_torque_z").is_some());
    assert_eq!(s.column("pelvis_tilt").unwrap()[0], 4.832279985521375);
    // No inDegrees: the data prove degrees.
    let r = resolve_angle_unit(&s, &rotational(COORDS_23), None).unwrap();
    assert_eq!(
        (r.unit, r.source),
        (AngleUnit::Degrees, AngleUnitSource::Data)
    );
    assert!(r.warning.unwrap().contains("no inDegrees"));
}

#[test]
fn external_loads_files() {
    let Some(trials) = trials() else { return };
    let cases = [
        (
            "gait2354_walk1/subject01_walk1_grf.xml",
            ["right", "left"],
            "subject01_walk1_grf.mot",
        ),
        (
            "gait2392_walk1/subject01_walk1_grf.xml",
            ["ExternalForce_1", "ExternalForce_2"],
            "subject01_walk1_grf.mot",
        ),
        (
            "gait10dof_walk/subject01_walk_grf.xml",
            ["right", "left"],
            "subject01_walk_grf.mot",
        ),
        (
            "gait2354_sim/subject01_walk1_grf.xml",
            ["right", "left"],
            "subject01_walk1_grf.mot",
        ),
    ];
    for (rel, names, datafile) in cases {
        let path = trials.join(rel);
        let loads = ExternalLoads::read(&path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            loads.datafile.as_deref(),
            Some(path.parent().unwrap().join(datafile).as_path())
        );
        assert_eq!(loads.data.n_rows(), 1501);
        assert_eq!(loads.forces.len(), 2, "{rel}");
        for (k, (side, body)) in [("", "calcn_r"), ("1_", "calcn_l")].into_iter().enumerate() {
            let f = &loads.forces[k];
            assert_eq!(f.name, names[k]);
            assert_eq!(f.applied_to_body, body);
            assert_eq!(f.force_expressed_in_body, "ground");
            assert_eq!(f.point_expressed_in_body, "ground");
            assert_eq!(
                f.force_identifier.as_deref(),
                Some(format!("{side}ground_force_v").as_str())
            );
            assert_eq!(
                f.point_identifier.as_deref(),
                Some(format!("{side}ground_force_p").as_str())
            );
            assert_eq!(
                f.torque_identifier.as_deref(),
                Some(format!("{side}ground_torque_").as_str())
            );
            assert_eq!(f.data_source_name, None);
            let c = loads.columns(k);
            let names_of = |ix: [usize; 3]| ix.map(|i| loads.data.labels[i].clone());
            assert_eq!(
                names_of(c.force.unwrap()),
                ["x", "y", "z"].map(|a| format!("{side}ground_force_v{a}"))
            );
            assert_eq!(
                names_of(c.point.unwrap()),
                ["x", "y", "z"].map(|a| format!("{side}ground_force_p{a}"))
            );
            assert_eq!(
                names_of(c.torque.unwrap()),
                ["x", "y", "z"].map(|a| format!("{side}ground_torque_{a}"))
            );
        }
        // The point of the right force: its y column is the floor height.
        let c = loads.columns(0);
        assert!(loads
            .data
            .column_at(c.point.unwrap()[1])
            .iter()
            .all(|&y| y == -0.0075));
    }
    // parse_xml alone gives the datafile as written.
    let text = std::fs::read_to_string(trials.join(cases[1].0)).unwrap();
    let (forces, datafile) = ExternalLoads::parse_xml(&text, cases[1].0).unwrap();
    assert_eq!(forces[0].line, 5);
    assert_eq!(datafile.as_deref(), Some("subject01_walk1_grf.mot"));
}
