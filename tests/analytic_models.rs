//! The engine on models whose dynamics are known in closed form.

use gaitdecomp::dynamics::{self, Data};
use gaitdecomp::model::{parse_osim, Model};
use nalgebra::DVector;

const G: f64 = 9.80665;

fn body(name: &str, mass: f64, com: [f64; 3], izz: f64) -> String {
    format!(
        r#"<Body name="{name}"><mass>{mass}</mass><mass_center>{} {} {}</mass_center><inertia>{izz} {izz} {izz} 0 0 0</inertia></Body>"#,
        com[0], com[1], com[2]
    )
}

fn pin(name: &str, parent: &str, child: &str, at: [f64; 3], coord: &str) -> String {
    format!(
        r#"<PinJoint name="{name}">
  <socket_parent_frame>{parent}_offset</socket_parent_frame>
  <socket_child_frame>{child}_offset</socket_child_frame>
  <coordinates><Coordinate name="{coord}"><range>-10 10</range></Coordinate></coordinates>
  <frames>
    <PhysicalOffsetFrame name="{parent}_offset"><socket_parent>{ppath}</socket_parent><translation>{} {} {}</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame>
    <PhysicalOffsetFrame name="{child}_offset"><socket_parent>/bodyset/{child}</socket_parent><translation>0 0 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame>
  </frames>
</PinJoint>"#,
        at[0],
        at[1],
        at[2],
        ppath = if parent == "ground" {
            "/ground".to_string()
        } else {
            format!("/bodyset/{parent}")
        }
    )
}

fn osim(bodies: &str, joints: &str, forces: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000"><Model name="test">
<Ground name="ground"/>
<gravity>0 -{G} 0</gravity>
<BodySet><objects>{bodies}</objects></BodySet>
<JointSet><objects>{joints}</objects></JointSet>
<ForceSet><objects>{forces}</objects></ForceSet>
</Model></OpenSimDocument>"#
    )
}

struct Eval {
    m: Model,
    d: Data,
}

impl Eval {
    fn new(text: &str) -> Eval {
        let m = parse_osim(text).unwrap();
        let d = Data::new(&m);
        Eval { m, d }
    }
    fn state(&mut self, q: &[f64], u: &[f64]) {
        dynamics::update_positions(&self.m, &mut self.d, q);
        dynamics::update_velocities(&self.m, &mut self.d, u);
        dynamics::compute_mass_matrix(&self.m, &mut self.d);
    }
    fn gravity(&mut self) -> DVector<f64> {
        let mut g = DVector::zeros(self.m.n_coordinates());
        dynamics::gravity_force(&self.m, &mut self.d, &mut g);
        g
    }
    fn velocity(&mut self) -> DVector<f64> {
        let mut v = DVector::zeros(self.m.n_coordinates());
        dynamics::velocity_force(&self.m, &mut self.d, &mut v);
        v
    }
}

#[test]
fn pendulum_mass_matrix_gravity_and_no_velocity_force() {
    let (m, l, i) = (2.5, 0.7, 0.03);
    let text = osim(
        &body("link", m, [0.0, -l, 0.0], i),
        &pin("hinge", "ground", "link", [0.0, 1.0, 0.0], "theta"),
        "",
    );
    let mut e = Eval::new(&text);
    for &th in &[0.0, 0.4, -1.3, 2.9] {
        e.state(&[th], &[1.7]);
        assert!((e.d.mass_matrix[(0, 0)] - (i + m * l * l)).abs() < 1e-14);
        assert!((e.gravity()[0] - (-m * G * l * f64::sin(th))).abs() < 1e-12);
        assert!(
            e.velocity()[0].abs() < 1e-13,
            "one rotating body about a fixed axis has no velocity force"
        );
        // the link's mass centre
        let c = e.d.body_com[1];
        assert!((c.x - l * th.sin()).abs() < 1e-14 && (c.y - (1.0 - l * th.cos())).abs() < 1e-14);
    }
}

#[test]
fn double_pendulum_matches_closed_form() {
    let (m1, a1, l1, i1) = (3.0, 0.25, 0.5, 0.04);
    let (m2, a2, i2) = (1.5, 0.2, 0.02);
    let bodies = body("upper", m1, [0.0, -a1, 0.0], i1) + &body("lower", m2, [0.0, -a2, 0.0], i2);
    let joints = pin("j1", "ground", "upper", [0.0, 0.0, 0.0], "t1")
        + &pin("j2", "upper", "lower", [0.0, -l1, 0.0], "t2");
    let mut e = Eval::new(&osim(&bodies, &joints, ""));
    for &(t1, t2, w1, w2) in &[
        (0.3, -0.8, 1.1, -2.0),
        (1.2, 0.5, -0.4, 0.9),
        (0.0, 0.0, 2.0, 3.0),
    ] {
        e.state(&[t1, t2], &[w1, w2]);
        let c2 = f64::cos(t2);
        let m11 = i1 + m1 * a1 * a1 + i2 + m2 * (l1 * l1 + a2 * a2 + 2.0 * l1 * a2 * c2);
        let m12 = i2 + m2 * (a2 * a2 + l1 * a2 * c2);
        let m22 = i2 + m2 * a2 * a2;
        let mm = &e.d.mass_matrix;
        assert!(
            (mm[(0, 0)] - m11).abs() < 1e-13
                && (mm[(0, 1)] - m12).abs() < 1e-13
                && (mm[(1, 0)] - m12).abs() < 1e-13
                && (mm[(1, 1)] - m22).abs() < 1e-13
        );
        let h = m2 * l1 * a2 * f64::sin(t2);
        // M q̈ + c = τ with c1 = −h(2 w1 w2 + w2²), c2 = h w1²; our velocity force is −c.
        let v = e.velocity();
        assert!(
            (v[0] - h * (2.0 * w1 * w2 + w2 * w2)).abs() < 1e-12,
            "{} vs {}",
            v[0],
            h * (2.0 * w1 * w2 + w2 * w2)
        );
        assert!((v[1] - (-h * w1 * w1)).abs() < 1e-12);
        let g = e.gravity();
        let g1 = -m1 * G * a1 * t1.sin() - m2 * G * (l1 * t1.sin() + a2 * (t1 + t2).sin());
        let g2 = -m2 * G * a2 * (t1 + t2).sin();
        assert!((g[0] - g1).abs() < 1e-12 && (g[1] - g2).abs() < 1e-12);
    }
}

#[test]
fn custom_joint_with_spline_translation() {
    // A slider body on a CustomJoint whose vertical translation is a spline of its coordinate:
    // y = f(q). Then M = m f'², V = −m f' f'' q̇², G = −m g f'.
    let spline_x = "-1 -0.5 0 0.4 1";
    let spline_y = "0.1 -0.05 0.02 0.3 0.25";
    let joint = format!(
        r#"<CustomJoint name="slide">
  <socket_parent_frame>/ground</socket_parent_frame><socket_child_frame>/bodyset/block</socket_child_frame>
  <coordinates><Coordinate name="s"><range>-1 1</range></Coordinate></coordinates>
  <SpatialTransform>
    <TransformAxis name="rotation1"><coordinates></coordinates><axis>1 0 0</axis><Constant name="function"><value>0</value></Constant></TransformAxis>
    <TransformAxis name="rotation2"><coordinates></coordinates><axis>0 1 0</axis><Constant name="function"><value>0</value></Constant></TransformAxis>
    <TransformAxis name="rotation3"><coordinates></coordinates><axis>0 0 1</axis><Constant name="function"><value>0</value></Constant></TransformAxis>
    <TransformAxis name="translation1"><coordinates>s</coordinates><axis>1 0 0</axis><LinearFunction name="function"><coefficients>1 0</coefficients></LinearFunction></TransformAxis>
    <TransformAxis name="translation2"><coordinates>s</coordinates><axis>0 1 0</axis><SimmSpline name="function"><x>{spline_x}</x><y>{spline_y}</y></SimmSpline></TransformAxis>
    <TransformAxis name="translation3"><coordinates></coordinates><axis>0 0 1</axis><Constant name="function"><value>0</value></Constant></TransformAxis>
  </SpatialTransform>
</CustomJoint>"#
    );
    let m = 4.0;
    let text = osim(&body("block", m, [0.0, 0.0, 0.0], 0.01), &joint, "");
    let mut e = Eval::new(&text);
    let f = e.m.joints[0].mobilizer.axes[4].function.clone();
    for &(s, w) in &[(-0.7, 1.3), (0.1, -2.0), (0.6, 0.5)] {
        e.state(&[s], &[w]);
        let [_, d1, d2] = f.derivs(s);
        // x = s, y = f(s): M = m (1 + f'²), V = −m f' f'' w², G = −m g f'
        assert!((e.d.mass_matrix[(0, 0)] - m * (1.0 + d1 * d1)).abs() < 1e-12);
        assert!((e.velocity()[0] - (-m * d1 * d2 * w * w)).abs() < 1e-11);
        assert!((e.gravity()[0] - (-m * G * d1)).abs() < 1e-11);
    }
}

#[test]
fn energy_is_conserved_in_an_unforced_double_pendulum() {
    let bodies =
        body("upper", 3.0, [0.05, -0.25, 0.0], 0.04) + &body("lower", 1.5, [0.0, -0.2, 0.01], 0.02);
    let joints = pin("j1", "ground", "upper", [0.0, 0.0, 0.0], "t1")
        + &pin("j2", "upper", "lower", [0.0, -0.5, 0.0], "t2");
    let m = parse_osim(&osim(&bodies, &joints, "")).unwrap();
    let mut d = Data::new(&m);
    let energy = |d: &mut Data, q: &[f64], u: &[f64]| -> f64 {
        dynamics::update_positions(&m, d, q);
        dynamics::compute_mass_matrix(&m, d);
        let uv = DVector::from_column_slice(u);
        let ke = 0.5 * (uv.transpose() * &d.mass_matrix * &uv)[0];
        let pe: f64 = m
            .bodies
            .iter()
            .enumerate()
            .map(|(b, body)| -body.mass * m.gravity.dot(&d.body_com[b]))
            .sum();
        ke + pe
    };
    let accel = |d: &mut Data, q: &[f64], u: &[f64]| -> Vec<f64> {
        dynamics::update_positions(&m, d, q);
        dynamics::update_velocities(&m, d, u);
        let mut a = vec![0.0; 2];
        dynamics::forward_dynamics(&m, d, q, u, &[0.0, 0.0], &mut a).unwrap();
        a
    };
    let (mut q, mut u) = (vec![1.2, -0.4], vec![0.0, 2.0]);
    let e0 = energy(&mut d, &q, &u);
    let h = 1e-3;
    for _ in 0..2000 {
        // classical RK4 on (q, u)
        let add = |x: &[f64], k: &[f64], s: f64| -> Vec<f64> {
            x.iter().zip(k).map(|(a, b)| a + s * b).collect()
        };
        let a1 = accel(&mut d, &q, &u);
        let (q2, u2) = (add(&q, &u, h / 2.0), add(&u, &a1, h / 2.0));
        let a2 = accel(&mut d, &q2, &u2);
        let (q3, u3) = (add(&q, &u2, h / 2.0), add(&u, &a2, h / 2.0));
        let a3 = accel(&mut d, &q3, &u3);
        let (q4, u4) = (add(&q, &u3, h), add(&u, &a3, h));
        let a4 = accel(&mut d, &q4, &u4);
        for k in 0..2 {
            q[k] += h / 6.0 * (u[k] + 2.0 * u2[k] + 2.0 * u3[k] + u4[k]);
            u[k] += h / 6.0 * (a1[k] + 2.0 * a2[k] + 2.0 * a3[k] + a4[k]);
        }
    }
    let e1 = energy(&mut d, &q, &u);
    assert!(
        (e1 - e0).abs() < 1e-8 * e0.abs().max(1.0),
        "energy drift {} J over 2 s",
        e1 - e0
    );
}
