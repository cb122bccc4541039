//! A one-link pendulum model and its kinematics as text, a scratch folder, and the CLI binary
//! run as a process: what the CLI tests write their bad inputs from.

use std::path::PathBuf;
use std::process::Command;

/// A pendulum: one body on a pin, one PathActuator.
pub const MODEL: &str = r#"<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000"><Model name="pendulum">
<Ground name="ground"/>
<gravity>0 -9.80665 0</gravity>
<BodySet><objects>
  <Body name="link"><mass>2</mass><mass_center>0 -0.5 0</mass_center><inertia>0.1 0.1 0.1 0 0 0</inertia></Body>
</objects></BodySet>
<JointSet><objects>
  <PinJoint name="hinge">
    <socket_parent_frame>/ground</socket_parent_frame>
    <socket_child_frame>/bodyset/link</socket_child_frame>
    <coordinates><Coordinate name="theta"><range>-3 3</range></Coordinate></coordinates>
  </PinJoint>
</objects></JointSet>
<ForceSet><objects>
  <PathActuator name="strap">
    <GeometryPath name="path"><PathPointSet><objects>
      <PathPoint name="p1"><socket_parent_frame>/ground</socket_parent_frame><location>0.2 0 0</location></PathPoint>
      <PathPoint name="p2"><socket_parent_frame>/bodyset/link</socket_parent_frame><location>0 -0.3 0</location></PathPoint>
    </objects></PathPointSet></GeometryPath>
    <optimal_force>1</optimal_force>
  </PathActuator>
</objects></ForceSet>
</Model></OpenSimDocument>"#;

/// Its kinematics: three rows, degrees, and a column no coordinate uses.
pub const KINEMATICS: &str = "pendulum_q\nversion=1\nnRows=3\nnColumns=3\ninDegrees=yes\nendheader\ntime\ttheta\tmarker_x\n0.0\t10\t1\n0.1\t20\t1\n0.2\t30\t1\n";

/// A scratch folder, removed when dropped.
pub struct Scratch(pub PathBuf);

impl Scratch {
    pub fn new(name: &str) -> Scratch {
        let d = std::env::temp_dir().join(format!("gaitdecomp-test-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        Scratch(d)
    }
    pub fn file(&self, name: &str, text: &str) -> PathBuf {
        let p = self.0.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Runs the `gaitdecomp` binary: (exit code, stdout, stderr).
pub fn cli<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_gaitdecomp"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}
