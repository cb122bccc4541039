//! Algorithms cross-checked against each other on the real gait models (states from the
//! OpenSim reference frames): CRBA vs RNEA, inverse dynamics identity, SPD mass matrix, kinetic
//! energy, tree-sparse M⁻¹ vs the dense Cholesky inverse, gravity as −∂V/∂q, velocity force as the Lagrangian term, moment arms as −∂l/∂q.

mod common;

use gaitdecomp::dynamics::{self, spatial, Data, Terms};
use gaitdecomp::geometry::{path_geometry, PathScratch};
use gaitdecomp::model::Model;
use nalgebra::DVector;
use serde_json::Value;

struct Case {
    trial: &'static str,
    model: Model,
    states: Vec<(Vec<f64>, Vec<f64>, Vec<f64>)>,
}

fn cases() -> Option<Vec<Case>> {
    let shared = common::shared_dir()?;
    let mut out = Vec::new();
    for (file, trial) in [
        ("gait2354_subject01.osim", "gait2354_walk1"),
        ("gait10dof18musc_subject01.osim", "gait10dof_walk"),
        ("Rajagopal2016.osim", "rajagopal2016_walk"),
    ] {
        let model = Model::from_osim_file(&shared.join("opensim/models").join(file)).unwrap();
        let r: Value = serde_json::from_str(
            &std::fs::read_to_string(shared.join("reference").join(trial).join("primitives.json"))
                .unwrap(),
        )
        .unwrap();
        let states = r["frames"]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| {
                let get = |k: &str| -> Vec<f64> {
                    model
                        .coordinates
                        .iter()
                        .map(|c| f[k][&c.name].as_f64().unwrap())
                        .collect()
                };
                (get("q"), get("u"), get("udot"))
            })
            .collect();
        out.push(Case {
            trial,
            model,
            states,
        });
    }
    Some(out)
}

fn rel(a: &DVector<f64>, b: &DVector<f64>) -> f64 {
    (a - b).amax() / b.amax().max(1.0)
}

#[test]
fn mass_matrix_is_symmetric_positive_definite_and_equals_rnea_columns() {
    let Some(cases) = cases() else { return };
    for c in cases {
        let m = &c.model;
        let n = m.n_coordinates();
        let mut d = Data::new(m);
        for (q, u, _) in &c.states {
            dynamics::update_positions(m, &mut d, q);
            dynamics::update_velocities(m, &mut d, u);
            dynamics::compute_mass_matrix(m, &mut d);
            let mm = d.mass_matrix.clone();
            assert!((&mm - mm.transpose()).amax() <= 1e-15 * mm.amax());
            let eig = mm.clone().symmetric_eigen().eigenvalues;
            assert!(
                eig.min() > 0.0,
                "M not positive definite: min eigenvalue {}",
                eig.min()
            );
            let mut col = DVector::zeros(n);
            for k in 0..n {
                let mut e = vec![0.0; n];
                e[k] = 1.0;
                dynamics::rnea(
                    m,
                    &mut d,
                    Some(&e),
                    Terms {
                        gravity: false,
                        velocity: false,
                    },
                    &mut col,
                );
                assert!(
                    (mm.column(k) - &col).amax() <= 1e-12 * mm.amax(),
                    "column {k}"
                );
            }
        }
    }
}

#[test]
fn tree_sparse_inverse_equals_dense_cholesky_inverse() {
    let Some(cases) = cases() else { return };
    for c in cases {
        let m = &c.model;
        let n = m.n_coordinates();
        let mut d = Data::new(m);
        let (mut tree, mut dense, mut work) = (
            nalgebra::DMatrix::zeros(n, n),
            nalgebra::DMatrix::zeros(n, n),
            nalgebra::DMatrix::zeros(n, n),
        );
        let mut worst = 0.0f64;
        for (q, _, _) in &c.states {
            dynamics::update_positions(m, &mut d, q);
            dynamics::compute_mass_matrix(m, &mut d);
            dynamics::mass_matrix_inverse(&mut d, &mut tree, 1e-14).unwrap();
            dynamics::spd::spd_inverse(
                d.mass_matrix.as_slice(),
                n,
                dense.as_mut_slice(),
                work.as_mut_slice(),
                1e-14,
            )
            .unwrap();
            worst = worst.max((&tree - &dense).amax() / dense.amax());
            let identity = &d.mass_matrix * &tree;
            assert!((identity - nalgebra::DMatrix::identity(n, n)).amax() < 1e-10);
        }
        println!("{}: tree vs dense M⁻¹ {worst:.1e} rel", m.name);
        assert!(worst < 1e-12, "{}: {worst:e}", m.name);
    }
}

#[test]
fn inverse_dynamics_is_m_udot_minus_gravity_minus_velocity_and_kinetic_energy_agrees() {
    let Some(cases) = cases() else { return };
    for c in cases {
        let m = &c.model;
        let n = m.n_coordinates();
        let mut d = Data::new(m);
        let (mut g, mut v, mut tau) = (DVector::zeros(n), DVector::zeros(n), DVector::zeros(n));
        for (q, u, udot) in &c.states {
            dynamics::update_positions(m, &mut d, q);
            dynamics::update_velocities(m, &mut d, u);
            dynamics::compute_mass_matrix(m, &mut d);
            dynamics::gravity_force(m, &mut d, &mut g);
            dynamics::velocity_force(m, &mut d, &mut v);
            dynamics::inverse_dynamics(m, &mut d, udot, &mut tau);
            let ud = DVector::from_column_slice(udot);
            let lhs = &d.mass_matrix * &ud - &g - &v;
            assert!(
                rel(&lhs, &tau) < 1e-13,
                "M·u̇ − G − V vs RNEA: {}",
                rel(&lhs, &tau)
            );
            // forward dynamics inverts inverse dynamics
            let mut back = vec![0.0; n];
            dynamics::forward_dynamics(m, &mut d, q, u, tau.as_slice(), &mut back).unwrap();
            let back = DVector::from_vec(back);
            assert!((back - &ud).amax() < 1e-8 * ud.amax().max(1.0));
            // kinetic energy: ½uᵀMu = Σ ½ m v_c² + ½ ωᵀ I_c ω
            let uv = DVector::from_column_slice(u);
            let ke_m = 0.5 * (uv.transpose() * &d.mass_matrix * &uv)[0];
            let mut ke_b = 0.0;
            for (b, body) in m.bodies.iter().enumerate() {
                let vb = &d.body_velocity[b];
                let w = spatial::angular(vb);
                let vc = spatial::point_velocity(vb, &d.body_com[b]);
                let r = d.body_rotation[b];
                ke_b += 0.5 * body.mass * vc.norm_squared()
                    + 0.5 * w.dot(&(r * body.inertia * r.transpose() * w));
            }
            assert!((ke_m - ke_b).abs() < 1e-13 * ke_b.max(1.0));
        }
    }
}

#[test]
fn gravity_is_minus_potential_gradient_and_velocity_force_is_lagrangian() {
    let Some(cases) = cases() else { return };
    let mut worst_walker_knee: f64 = 0.0;
    for c in cases {
        let m = &c.model;
        let n = m.n_coordinates();
        let mut d = Data::new(m);
        let (mut g, mut v) = (DVector::zeros(n), DVector::zeros(n));
        let h = 1e-6;
        for (q, u, _) in c.states.iter().take(4) {
            dynamics::update_positions(m, &mut d, q);
            dynamics::update_velocities(m, &mut d, u);
            dynamics::gravity_force(m, &mut d, &mut g);
            dynamics::velocity_force(m, &mut d, &mut v);
            let uv = DVector::from_column_slice(u);
            let potential_and_ke =
                |d: &mut Data, q: &[f64]| -> (f64, f64, nalgebra::DMatrix<f64>) {
                    dynamics::update_positions(m, d, q);
                    dynamics::compute_mass_matrix(m, d);
                    let pe: f64 = m
                        .bodies
                        .iter()
                        .enumerate()
                        .map(|(b, body)| -body.mass * m.gravity.dot(&d.body_com[b]))
                        .sum();
                    let ke = 0.5 * (uv.transpose() * &d.mass_matrix * &uv)[0];
                    (pe, ke, d.mass_matrix.clone())
                };
            // Ṁu by central differences along u, ∂(½uᵀMu)/∂q and ∂V/∂q by central differences.
            let mut mdot = nalgebra::DMatrix::zeros(n, n);
            let mut g_fd = DVector::zeros(n);
            let mut dke = DVector::zeros(n);
            for k in 0..n {
                let mut qp = q.clone();
                let mut qm = q.clone();
                qp[k] += h;
                qm[k] -= h;
                let (pp, kp, mp) = potential_and_ke(&mut d, &qp);
                let (pm, km, mmn) = potential_and_ke(&mut d, &qm);
                g_fd[k] = -(pp - pm) / (2.0 * h);
                dke[k] = (kp - km) / (2.0 * h);
                mdot += (mp - mmn) / (2.0 * h) * u[k];
            }
            let v_lagrange = -(mdot * &uv - dke);
            assert!(
                rel(&g_fd, &g) < 1e-8,
                "gravity vs −∂V/∂q: {}",
                rel(&g_fd, &g)
            );
            if c.trial == "rajagopal2016_walk" {
                // Simbody's FunctionBased bias term of the walker knee is not the derivative of
                // its velocity kinematics (../shared/reference/README.md, "Velocity forces of the
                // walker knee"): OpenSim's velocity force differs from the Lagrangian of its own
                // M(q) by up to 0.82 N; ours reproduces OpenSim's (evaluate_reference), so it
                // differs by as much, and not more.
                worst_walker_knee = worst_walker_knee.max((&v_lagrange - &v).amax());
                continue;
            }
            assert!(
                rel(&v_lagrange, &v) < 1e-7,
                "velocity force vs Lagrangian: {}",
                rel(&v_lagrange, &v)
            );
        }
    }
    println!(
        "walker knee: velocity force − Lagrangian up to {worst_walker_knee:.3} N (OpenSim: 0.82 N)"
    );
    assert!(
        worst_walker_knee > 0.5 && worst_walker_knee < 1.0,
        "{worst_walker_knee}"
    );
}

#[test]
fn moment_arms_are_minus_length_gradient_and_speed_is_minus_r_dot_u() {
    let Some(cases) = cases() else { return };
    for c in cases {
        let m = &c.model;
        let n = m.n_coordinates();
        let mut d = Data::new(m);
        let mut s = PathScratch::new();
        let mut gf = vec![0.0; n];
        let h = 1e-6;
        let mut worst: f64 = 0.0;
        for (q, u, _) in &c.states {
            for (_, _, path) in m.paths() {
                dynamics::update_positions(m, &mut d, q);
                dynamics::update_velocities(m, &mut d, u);
                let geo = path_geometry(m, &d, path, q, Some(u), &mut s, Some(&mut gf));
                let r_dot_u: f64 = gf.iter().zip(u).map(|(a, b)| a * b).sum();
                assert!((geo.lengthening_speed + r_dot_u).abs() < 1e-12);
                // An active wrap: OpenSim's WrapCylinder is not length-stationary (checked in
                // rajagopal2016_moment_arms_differ_from_the_length_gradient_as_opensims_do).
                if s.wraps().iter().any(|w| w.active) {
                    continue;
                }
                for k in 0..n {
                    let mut qp = q.clone();
                    let mut qm = q.clone();
                    qp[k] += h;
                    qm[k] -= h;
                    dynamics::update_positions(m, &mut d, &qp);
                    let lp = path_geometry(m, &d, path, &qp, None, &mut s, None).length;
                    dynamics::update_positions(m, &mut d, &qm);
                    let lm = path_geometry(m, &d, path, &qm, None, &mut s, None).length;
                    let fd = -(lp - lm) / (2.0 * h);
                    worst = worst.max((fd - gf[k]).abs());
                }
            }
        }
        assert!(worst < 1e-9, "moment arm vs −∂l/∂q: {worst} m");
    }
}

/// On the Rajagopal model, moment arm (OpenSim's definition: the coupling vector · the
/// generalized force of a unit tension) against −dl/dq along the same direction (the knee
/// moving its patella), by central differences of 1e-5 as the reference's own check
/// (../shared/reference/README.md, "Path wrapping"): paths with no active wrap agree to 1e-9 m;
/// paths with one active wrap differ, because OpenSim's tangent-point construction is not
/// length-stationary, by up to 7.6e-4 m at glmax1_r, hip_rotation_r, 1.34 s (2.10e-3 vs
/// 2.86e-3 m). Our lengths and moment arms equal OpenSim's there (evaluate_reference), and this
/// shows the same difference at the same place. The analyses use the generalized force (the
/// force OpenSim applies, hence its IAA), not −dl/dq; the moment arm is reported as OpenSim does.
#[test]
fn rajagopal2016_moment_arms_differ_from_the_length_gradient_as_opensims_do() {
    use gaitdecomp::geometry::CouplingVectors;
    let Some(cases) = cases() else { return };
    let c = cases
        .into_iter()
        .find(|c| c.trial == "rajagopal2016_walk")
        .unwrap();
    let m = &c.model;
    let n = m.n_coordinates();
    let mut d = Data::new(m);
    let mut s = PathScratch::new();
    let (mut g, mut r) = (vec![0.0; n], vec![0.0; n]);
    let h = 1e-5;
    let (mut worst_none, mut worst_one) = (0.0f64, (0.0f64, String::new(), 0.0, 0.0));
    for (q, _, _) in &c.states {
        let coupling = CouplingVectors::new(m, q);
        for (_, fe, path) in m.paths() {
            dynamics::update_positions(m, &mut d, q);
            path_geometry(m, &d, path, q, None, &mut s, Some(&mut g));
            let active = s.wraps().iter().filter(|w| w.active).count();
            if active > 1 {
                continue; // two active wraps: rajagopal2016_two_wrap_paths
            }
            let wraps_here: Vec<bool> = s.wraps().iter().map(|w| w.active).collect();
            coupling.moment_arms(&g, &mut r);
            for k in 0..n {
                if m.coupler_of(k).is_some() || r[k].abs() < 1e-9 && g[k] == 0.0 {
                    continue;
                }
                let dir: Vec<(usize, f64)> = coupling.of(k).map_or(vec![(k, 1.0)], <[_]>::to_vec);
                let at = |sign: f64, d: &mut Data, s: &mut PathScratch| {
                    let mut x = q.clone();
                    for &(j, w) in &dir {
                        x[j] += sign * h * w;
                    }
                    dynamics::update_positions(m, d, &x);
                    let l = path_geometry(m, d, path, &x, None, s, None).length;
                    (l, s.wraps().iter().map(|w| w.active).collect::<Vec<_>>())
                };
                let (lp, ap) = at(1.0, &mut d, &mut s);
                let (lm, am) = at(-1.0, &mut d, &mut s);
                if ap != wraps_here || am != wraps_here {
                    continue; // a wrap switches within the step
                }
                let fd = -(lp - lm) / (2.0 * h);
                let dev = (fd - r[k]).abs();
                if active == 0 {
                    worst_none = worst_none.max(dev);
                } else if dev > worst_one.0 {
                    worst_one = (
                        dev,
                        format!("{} about {}", fe.name, m.coordinates[k].name),
                        r[k],
                        fd,
                    );
                }
            }
        }
    }
    println!(
        "moment arm vs −dl/dq: no active wrap {worst_none:.1e} m; one active wrap {:.2e} m ({}: {:.3e} vs {:.3e})",
        worst_one.0, worst_one.1, worst_one.2, worst_one.3
    );
    assert!(worst_none < 1e-9, "{worst_none}");
    assert!((worst_one.0 - 7.6e-4).abs() < 0.05e-4, "{worst_one:?}");
    assert_eq!(worst_one.1, "glmax1_r about hip_rotation_r");
}
