//! Jacobians and bias accelerations against finite differences of forward kinematics.

mod common;

use coarm_robot::nalgebra::{Matrix3, Matrix6xX, Rotation3, UnitQuaternion, Vector3, Vector6};
use coarm_robot::{Data, FrameId, Model, rotation_log};
use common::*;
use proptest::prelude::*;

/// Central difference of the frame pose along joint direction `dir`: (linear, angular) rates.
fn pose_rate(m: &Model, d: &mut Data, q: &[f64], dir: &[f64], f: FrameId, h: f64) -> Vector6<f64> {
    let step = |s: f64| -> Vec<f64> { q.iter().zip(dir).map(|(a, b)| a + s * b).collect() };
    let p1 = pose(m, d, &step(h), f);
    let p0 = pose(m, d, &step(-h), f);
    let v = (p1.translation.vector - p0.translation.vector) / (2.0 * h);
    let w = rot_diff(&p0.rotation, &p1.rotation) / (2.0 * h);
    Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)
}

fn jacobian(m: &Model, d: &mut Data, q: &[f64], f: FrameId) -> Matrix6xX<f64> {
    let mut j = Matrix6xX::zeros(m.dof());
    m.frame_jacobian(d, q, f, &mut j).unwrap();
    j
}

/// Random joint state: q inside limits, q̇ up to 2 (rad or m)/s.
fn states(seed: u64) -> impl Iterator<Item = (Case, Vec<f64>, Vec<f64>)> {
    let mut rng = Rng(seed);
    cases().into_iter().map(move |c| {
        let q = rng.q_in_limits(&c.model, 0.01);
        let qd = rng.vec(c.model.dof(), 2.0);
        (c, q, qd)
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn jacobian_columns_match_finite_differences(seed in any::<u64>()) {
        for (c, q, _) in states(seed) {
            let mut d = c.model.new_data();
            let n = c.model.dof();
            for &f in &c.frames {
                let j = jacobian(&c.model, &mut d, &q, f);
                for k in 0..n {
                    let mut e = vec![0.0; n];
                    e[k] = 1.0;
                    let fd = pose_rate(&c.model, &mut d, &q, &e, f, 1e-6);
                    let col = j.column(k).into_owned();
                    prop_assert!((col - fd).amax() < 1e-8, "{} frame {:?} column {}:\n{}\nvs\n{}", c.name, f, k, j.column(k), fd);
                }
            }
        }
    }

    #[test]
    fn bias_acceleration_matches_finite_difference_of_jacobian(seed in any::<u64>()) {
        for (c, q, qd) in states(seed) {
            let mut d = c.model.new_data();
            let qdv = coarm_robot::nalgebra::DVector::from_column_slice(&qd);
            for &f in &c.frames {
                let h = 1e-6;
                let at = |s: f64| -> Vec<f64> { q.iter().zip(&qd).map(|(a, b)| a + s * b).collect() };
                let (qp, qm) = (at(h), at(-h));
                let jp = jacobian(&c.model, &mut d, &qp, f) * &qdv;
                let jm = jacobian(&c.model, &mut d, &qm, f) * &qdv;
                let fd = (jp - jm) / (2.0 * h);
                let bias = c.model.frame_bias_acceleration(&mut d, &q, &qd, f).unwrap();
                prop_assert!((fd - bias).amax() < 1e-6 * (1.0 + fd.amax()), "{} {:?}: {} vs {}", c.name, f, bias, fd);
                // From the Jacobian's columns alone: the same, to rounding.
                let from_j = c.model.bias_from_jacobian(&jacobian(&c.model, &mut d, &q, f), &qd).unwrap();
                prop_assert!((fd - from_j).amax() < 1e-6 * (1.0 + fd.amax()), "{} {:?}: {} vs {}", c.name, f, from_j, fd);
                prop_assert!((bias - from_j).amax() < 1e-12 * (1.0 + bias.amax()), "{} {:?}: {} vs {}", c.name, f, from_j, bias);
            }
        }
    }

    /// The frame twist is J q̇, and is also the rate of the pose along q̇.
    #[test]
    fn frame_velocity_is_pose_rate(seed in any::<u64>()) {
        for (c, q, qd) in states(seed) {
            let mut d = c.model.new_data();
            for &f in &c.frames {
                let v = c.model.frame_velocity(&mut d, &q, &qd, f).unwrap();
                let fd = pose_rate(&c.model, &mut d, &q, &qd, f, 1e-6);
                prop_assert!((v - fd).amax() < 1e-8 * (1.0 + fd.amax()), "{}: {} vs {}", c.name, v, fd);
            }
        }
    }

    /// The origin's acceleration along q(t) = q + q̇ t + ½ q̈ t² is J q̈ + J̇q̇ (second difference of FK).
    #[test]
    fn origin_acceleration_is_j_qdd_plus_bias(seed in any::<u64>()) {
        let mut rng = Rng(seed ^ 0xA5A5);
        for (c, q, qd) in states(seed) {
            let mut d = c.model.new_data();
            let qdd = rng.vec(c.model.dof(), 3.0);
            for &f in &c.frames {
                let h = 1e-4;
                let at = |t: f64| -> Vec<f64> {
                    q.iter().zip(&qd).zip(&qdd).map(|((a, b), e)| a + b * t + 0.5 * e * t * t).collect()
                };
                let p = |t: f64, d: &mut Data| pose(&c.model, d, &at(t), f).translation.vector;
                let fd = (p(h, &mut d) - p(0.0, &mut d) * 2.0 + p(-h, &mut d)) / (h * h);
                let j = jacobian(&c.model, &mut d, &q, f);
                let bias = c.model.frame_bias_acceleration(&mut d, &q, &qd, f).unwrap();
                let a = j * coarm_robot::nalgebra::DVector::from_column_slice(&qdd) + bias;
                let lin = Vector3::new(a[0], a[1], a[2]);
                prop_assert!((lin - fd).amax() < 1e-5 * (1.0 + fd.amax()), "{}: {} vs {}", c.name, lin, fd);
            }
        }
    }

    #[test]
    fn rotation_log_inverts_exp(x in -1.0..1.0f64, y in -1.0..1.0f64, z in -1.0..1.0f64, angle in 0.0..std::f64::consts::PI) {
        let axis = Vector3::new(x, y, z);
        prop_assume!(axis.norm() > 1e-3);
        let v = axis.normalize() * angle;
        let r: Matrix3<f64> = Rotation3::new(v).into_inner();
        let log = rotation_log(&r);
        prop_assert!((log - v).norm() < 1e-9 * (1.0 + 1.0 / (std::f64::consts::PI - angle).max(1e-3)), "{} vs {}", log, v);
    }
}

#[test]
fn rotation_log_small_and_half_turn() {
    for v in [
        Vector3::new(1e-12, -2e-12, 3e-13),
        Vector3::new(3e-7, 1e-7, -2e-7),
        Vector3::new(0.0, 0.0, std::f64::consts::PI),
        Vector3::new(1.0, -1.0, 0.5).normalize() * (std::f64::consts::PI - 1e-9),
    ] {
        let r = Rotation3::new(v).into_inner();
        let log = rotation_log(&r);
        let rel = (log - v).norm() / v.norm();
        // At exactly π the sign of the axis is arbitrary.
        let rel_flip = (log + v).norm() / v.norm();
        assert!(
            rel < 1e-7 || (v.norm() > 3.0 && rel_flip < 1e-7),
            "{log} vs {v}"
        );
        let back = UnitQuaternion::from_scaled_axis(log);
        assert!(back.angle_to(&UnitQuaternion::from_scaled_axis(v)) < 1e-9);
    }
    assert_eq!(rotation_log(&Matrix3::identity()), Vector3::zeros());
}

/// The Jacobian of a frame on the base, or columns of joints not between it and the root, are zero.
#[test]
fn jacobian_columns_of_other_branches_are_zero() {
    let m = load(TREE);
    let mut d = m.new_data();
    let q = [0.3, 0.1, -0.4, 1.0, 0.7];
    let j = jacobian(&m, &mut d, &q, m.frame("l_tool").unwrap());
    assert!(j.column(3).amax() == 0.0 && j.column(4).amax() == 0.0);
    assert!(j.column(0).amax() > 0.1 && j.column(2).amax() > 0.1);
    let j = jacobian(&m, &mut d, &q, m.frame("r_tool").unwrap());
    assert!(j.columns(0, 3).amax() == 0.0);
    let j = jacobian(&m, &mut d, &q, m.frame("torso").unwrap());
    assert_eq!(j.amax(), 0.0);
}

/// Planar 2R: J of the tip is the textbook [[-l1 s1 - l2 s12, -l2 s12], [l1 c1 + l2 c12, l2 c12]].
#[test]
fn planar_jacobian_is_textbook() {
    let m = load(PLANAR_2R);
    let mut d = m.new_data();
    let (a, b) = (0.6, -1.1);
    let j = jacobian(&m, &mut d, &[a, b], m.frame("tip").unwrap());
    let (s1, c1, s12, c12) = (a.sin(), a.cos(), (a + b).sin(), (a + b).cos());
    let expect = [
        [-L1 * s1 - L2 * s12, -L2 * s12],
        [L1 * c1 + L2 * c12, L2 * c12],
        [0.0, 0.0],
        [0.0, 0.0],
        [0.0, 0.0],
        [1.0, 1.0],
    ];
    for (r, row) in expect.iter().enumerate() {
        for (c, v) in row.iter().enumerate() {
            assert!(
                (j[(r, c)] - v).abs() < 1e-15,
                "J[{r},{c}] = {} vs {v}",
                j[(r, c)]
            );
        }
    }
}
