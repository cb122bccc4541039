//! Bad input to `gaitdecomp iaa`: each a precise message on stderr, nothing on stdout, a
//! non-zero exit, never a panic. Small hand-written files; no shared data needed.

use std::path::PathBuf;
use std::process::Command;

const MODEL: &str = r#"<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000"><Model name="leg"><Ground name="ground"/><gravity>0 -9.80665 0</gravity>
<BodySet><objects><Body name="foot"><mass>2</mass><mass_center>0 -0.5 0</mass_center><inertia>0.1 0.1 0.1 0 0 0</inertia></Body></objects></BodySet>
<JointSet><objects><PinJoint name="hinge"><socket_parent_frame>/ground</socket_parent_frame><socket_child_frame>/bodyset/foot</socket_child_frame>
<coordinates><Coordinate name="theta"><range>-3 3</range></Coordinate></coordinates></PinJoint></objects></JointSet>
<ForceSet><objects><CoordinateActuator name="motor"><coordinate>theta</coordinate><optimal_force>1</optimal_force></CoordinateActuator></objects></ForceSet>
</Model></OpenSimDocument>"#;

fn sto(name: &str, labels: &str, rows: &[&str]) -> String {
    format!(
        "{name}\nversion=1\nnRows={}\nnColumns={}\ninDegrees=yes\nendheader\ntime\t{labels}\n{}\n",
        rows.len(),
        labels.split('\t').count() + 1,
        rows.join("\n")
    )
}

const GRF_XML: &str = r#"<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000"><ExternalLoads name="loads"><objects>
<ExternalForce name="ground_on_foot"><applied_to_body>foot</applied_to_body><force_expressed_in_body>ground</force_expressed_in_body><point_expressed_in_body>ground</point_expressed_in_body>
<force_identifier>f_v</force_identifier><point_identifier>f_p</point_identifier></ExternalForce>
</objects><datafile>grf.mot</datafile></ExternalLoads></OpenSimDocument>"#;

struct Case {
    dir: PathBuf,
}

impl Case {
    fn new(tag: &str) -> Case {
        let dir = std::env::temp_dir().join(format!("gaitdecomp-iaa-{}-{tag}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let w = |n: &str, t: &str| std::fs::write(dir.join(n), t).unwrap();
        w("m.osim", MODEL);
        let rows = ["0.0\t10", "0.1\t20", "0.2\t30"];
        w("q.sto", &sto("q", "theta", &rows));
        w(
            "u.sto",
            &sto("u", "theta", &["0.0\t100", "0.1\t100", "0.2\t100"]),
        );
        w("a.sto", &sto("a", "theta", &["0.0\t0", "0.1\t0", "0.2\t0"]));
        w(
            "f.sto",
            &sto("f", "motor", &["0.0\t1", "0.1\t2", "0.2\t3"])
                .replace("inDegrees=yes", "inDegrees=no"),
        );
        let grf: Vec<String> = (0..=20)
            .map(|i| format!("{}\t0\t0\t0\t0.3\t0.5\t0", i as f64 * 0.01))
            .collect();
        let grf: Vec<&str> = grf.iter().map(String::as_str).collect();
        w(
            "grf.mot",
            &sto("grf", "f_vx\tf_vy\tf_vz\tf_px\tf_py\tf_pz", &grf)
                .replace("inDegrees=yes", "inDegrees=no"),
        );
        w("grf.xml", GRF_XML);
        Case { dir }
    }
    fn write(&self, name: &str, text: &str) {
        std::fs::write(self.dir.join(name), text).unwrap();
    }
    /// Runs `gaitdecomp <command>` on the case's files plus `extra`.
    fn command(&self, command: &str, extra: &[&str]) -> (i32, String, String) {
        let p = |n: &str| self.dir.join(n).display().to_string();
        let out = Command::new(env!("CARGO_BIN_EXE_gaitdecomp"))
            .args([
                command,
                "--model",
                &p("m.osim"),
                "--kinematics",
                &p("q.sto"),
                "--speeds",
                &p("u.sto"),
                "--accelerations",
                &p("a.sto"),
            ])
            .args(["--forces", &p("f.sto"), "--external-loads", &p("grf.xml")])
            .args(extra)
            .output()
            .unwrap();
        (
            out.status.code().unwrap_or(-1),
            String::from_utf8_lossy(&out.stdout).into_owned(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    }
    /// The command must fail cleanly: non-zero exit, no panic, nothing on stdout, the message.
    fn command_refuses(&self, command: &str, extra: &[&str], expect: &[&str]) {
        let (code, stdout, stderr) = self.command(command, extra);
        assert!(code != 0 && code != 101, "exit {code}: {stderr}");
        assert!(stdout.is_empty(), "{stdout}");
        for e in expect {
            assert!(stderr.contains(e), "stderr should mention {e:?}: {stderr}");
        }
    }
    fn run(&self, extra: &[&str]) -> (i32, String, String) {
        self.command("iaa", extra)
    }
    fn refuses(&self, extra: &[&str], expect: &[&str]) {
        self.command_refuses("iaa", extra, expect)
    }
}

impl Drop for Case {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

#[test]
fn a_good_run_succeeds() {
    let c = Case::new("good");
    let (code, stdout, stderr) = c.run(&[]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(
        v["contributors"],
        serde_json::json!(["total", "motor", "gravity", "velocity"])
    );
}

#[test]
fn actuator_names_not_in_the_model() {
    let c = Case::new("ghost");
    c.write(
        "f.sto",
        &sto(
            "f",
            "motor\tghost",
            &["0.0\t1\t0", "0.1\t2\t0", "0.2\t3\t0"],
        )
        .replace("inDegrees=yes", "inDegrees=no"),
    );
    c.refuses(&[], &["ghost", "no actuator of the model", "f.sto"]);
}

#[test]
fn a_model_actuator_without_forces() {
    let c = Case::new("missing");
    c.write(
        "f.sto",
        &sto("f", "other", &["0.0\t1", "0.1\t2", "0.2\t3"])
            .replace("inDegrees=yes", "inDegrees=no"),
    );
    c.refuses(&[], &["motor", "no force column"]);
}

#[test]
fn time_grids_that_do_not_overlap() {
    let c = Case::new("grids");
    c.write(
        "f.sto",
        &sto("f", "motor", &["5.0\t1", "5.1\t2"]).replace("inDegrees=yes", "inDegrees=no"),
    );
    c.refuses(&[], &["outside", "[5, 5.1]", "f.sto"]);
}

#[test]
fn speeds_on_another_grid() {
    let c = Case::new("ugrid");
    c.write(
        "u.sto",
        &sto("u", "theta", &["0.0\t100", "0.15\t100", "0.2\t100"]),
    );
    c.refuses(&[], &["one time grid", "u.sto"]);
}

#[test]
fn a_contact_body_that_does_not_exist() {
    let c = Case::new("body");
    c.refuses(
        &["--contact-bodies", "calcn_r"],
        &["calcn_r", "not a body", "foot"],
    );
}

#[test]
fn an_interval_outside_the_data() {
    let c = Case::new("interval");
    c.refuses(&["--from", "3", "--to", "4"], &["does not overlap"]);
}

#[test]
fn a_singular_contact_names_the_frame() {
    let c = Case::new("singular");
    let grf: Vec<String> = (0..=20)
        .map(|i| format!("{}\t0\t50\t0\t0.3\t0.5\t0", i as f64 * 0.01))
        .collect();
    let grf: Vec<&str> = grf.iter().map(String::as_str).collect();
    c.write(
        "grf.mot",
        &sto("grf", "f_vx\tf_vy\tf_vz\tf_px\tf_py\tf_pz", &grf)
            .replace("inDegrees=yes", "inDegrees=no"),
    );
    c.refuses(
        &["--contact", "point"],
        &["t = 0 s", "linearly dependent", "row 0"],
    );
}

// ---- analyze ------------------------------------------------------------------------------

impl Case {
    fn analyze(&self, extra: &[&str]) -> (i32, String, String) {
        self.command("analyze", extra)
    }
    fn analyze_refuses(&self, extra: &[&str], expect: &[&str]) {
        self.command_refuses("analyze", extra, expect)
    }
}

#[test]
fn analyze_runs_on_an_explicit_interval() {
    let c = Case::new("analyze-good");
    let (code, stdout, stderr) = c.analyze(&["--from", "0", "--to", "0.2"]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["method"]["n_frames"], 3);
    assert!(v["at_t1"]["contributors"]["motor"].is_array());
}

#[test]
fn analyze_stride_that_leaves_only_the_ends_is_refused() {
    let c = Case::new("analyze-stride");
    c.analyze_refuses(
        &["--from", "0", "--to", "0.2", "--stride", "1000"],
        &[
            "--stride",
            "a stride of 1000 rows",
            "3 kinematics rows",
            "at most 1",
        ],
    );
    let (code, _, stderr) = c.analyze(&["--from", "0", "--to", "0.2", "--stride", "1"]);
    assert_eq!(code, 0, "{stderr}");
}

#[test]
fn analyze_interval_outside_the_data() {
    let c = Case::new("analyze-interval");
    c.analyze_refuses(
        &["--from", "1", "--to", "2"],
        &["does not overlap", "[0, 0.2]"],
    );
}

#[test]
fn analyze_events_not_found_says_which_and_why() {
    // the foot's force stays at zero: it never leaves stance, so there is no toe-off
    let c = Case::new("analyze-events");
    c.analyze_refuses(
        &["--side", "r", "--events", "toe-off,peak-knee-flexion"],
        &["no contact body of side 'r'"],
    );
    let c = Case::new("analyze-events2");
    let grf: Vec<String> = (0..=20)
        .map(|i| format!("{}\t0\t50\t0\t0.3\t0.5\t0", i as f64 * 0.01))
        .collect();
    let grf: Vec<&str> = grf.iter().map(String::as_str).collect();
    c.write(
        "grf.mot",
        &sto("grf", "f_vx\tf_vy\tf_vz\tf_px\tf_py\tf_pz", &grf)
            .replace("inDegrees=yes", "inDegrees=no"),
    );
    // rename the body so it reads as a right foot
    let m = MODEL
        .replace("\"foot\"", "\"foot_r\"")
        .replace("/bodyset/foot<", "/bodyset/foot_r<");
    c.write("m.osim", &m);
    c.write("grf.xml", &GRF_XML.replace(">foot<", ">foot_r<"));
    c.analyze_refuses(
        &[
            "--side",
            "r",
            "--events",
            "toe-off,peak-knee-flexion",
            "--contact",
            "none",
        ],
        &["no toe-off", "r foot", "vertical force never falls"],
    );
}

#[test]
fn analyze_a_joint_the_model_lacks() {
    // peak knee flexion needs knee_angle_r; this model has none
    let c = Case::new("analyze-joint");
    let grf: Vec<String> = (0..=20)
        .map(|i| {
            format!(
                "{}\t0\t{}\t0\t0.3\t0.5\t0",
                i as f64 * 0.01,
                if i < 5 { 300.0 } else { 0.0 }
            )
        })
        .collect();
    let grf: Vec<&str> = grf.iter().map(String::as_str).collect();
    c.write(
        "grf.mot",
        &sto("grf", "f_vx\tf_vy\tf_vz\tf_px\tf_py\tf_pz", &grf)
            .replace("inDegrees=yes", "inDegrees=no"),
    );
    let m = MODEL
        .replace("\"foot\"", "\"foot_r\"")
        .replace("/bodyset/foot<", "/bodyset/foot_r<");
    c.write("m.osim", &m);
    c.write("grf.xml", &GRF_XML.replace(">foot<", ">foot_r<"));
    c.analyze_refuses(
        &[
            "--side",
            "r",
            "--events",
            "toe-off,peak-knee-flexion",
            "--contact",
            "none",
        ],
        &["knee_angle_r", "lacks"],
    );
}

#[test]
fn analyze_unknown_event_pair() {
    let c = Case::new("analyze-pair");
    c.analyze_refuses(
        &["--side", "r", "--events", "heel-strike,toe-off"],
        &["--events", "toe-off,peak-knee-flexion"],
    );
}

/// The compact `iaa` document (a file's default) is the pretty one (a terminal's) in compact
/// form, byte for byte: the two layouts of `report::json` write one document. On the fixture
/// swing, forces given and estimated by static optimization (the `forces` block after the
/// frames), and in joint-moment mode.
#[test]
fn compact_iaa_document_is_the_pretty_one_compacted() {
    let d = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/fixtures/trials/default_swing/"
    );
    let model = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/fixtures/models/gaitdecomp_default_23dof.osim"
    );
    let files = |f: &str| format!("{d}{f}");
    let base: Vec<String> = [
        "iaa",
        "--model",
        model,
        "--actuators",
        &files("swing_reserve_actuators.xml"),
        "--kinematics",
        &files("swing_Kinematics_q.sto"),
        "--speeds",
        &files("swing_Kinematics_u.sto"),
        "--accelerations",
        &files("swing_Kinematics_dudt.sto"),
        "--external-loads",
        &files("swing_grf.xml"),
        "--contact",
        "weld",
        "--contact-bodies",
        "calcn_l",
        "--from",
        "0.05",
        "--to",
        "0.0633",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let force_file = files("swing_Actuation_force.sto");
    for extra in [
        vec!["--forces", force_file.as_str()],
        vec!["--forces", "static-optimization"],
        vec!["--joint-moments"],
    ] {
        let run = |layout: &str| {
            let out = Command::new(env!("CARGO_BIN_EXE_gaitdecomp"))
                .args(&base)
                .args(&extra)
                .arg(layout)
                .output()
                .unwrap();
            assert!(
                out.status.success(),
                "{extra:?} {layout}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            String::from_utf8(out.stdout).unwrap()
        };
        let compact = run("--compact");
        let pretty: serde_json::Value = serde_json::from_str(&run("--pretty")).unwrap();
        assert!(pretty["frames"].as_array().unwrap().len() > 2, "{extra:?}");
        assert_eq!(
            compact.trim_end(),
            serde_json::to_string(&pretty).unwrap(),
            "{extra:?}"
        );
    }
}
