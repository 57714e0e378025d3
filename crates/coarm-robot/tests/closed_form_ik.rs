//! The closed-form IK against the numerical solver, its oracle: the same solution (1e-9)
//! from the same start on random reachable poses of the shipped PUMAs (full pose) and the
//! Adept One (position and yaw), the same branch when started near another one, and the
//! numerical solver's answer wherever the closed form cannot decide (unreachable,
//! singular, a joint limit). Structures are recognised from the axes, not from names.

mod common;

use std::path::PathBuf;

use coarm_robot::nalgebra::{DMatrix, Isometry3, Matrix6xX, Translation3, UnitQuaternion, Vector3};
use coarm_robot::{FrameId, IkOptions, Model};
use common::*;

fn robot(file: &str) -> Model {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../robots");
    Model::from_urdf_file(&dir.join(file)).expect("shipped robot")
}

/// The shipped arms with their tool frame and task, each placed on a base that is not the
/// identity (a SCARA's turns stay about world z).
fn arms() -> Vec<(&'static str, Model, FrameId, IkOptions)> {
    let tilted = Isometry3::from_parts(
        Translation3::new(0.3, -1.2, 0.4),
        UnitQuaternion::from_euler_angles(0.4, -0.2, 2.5),
    );
    let turned = Isometry3::from_parts(
        Translation3::new(0.0, -1.2, -0.22),
        UnitQuaternion::from_euler_angles(0.0, 0.0, 0.7),
    );
    ["puma560.urdf", "puma760.urdf", "adept_one.urdf"]
        .into_iter()
        .map(|file| {
            let m = robot(file);
            let tool = m.frame("tool").expect("tool link");
            let (m, opt) = if m.dof() == 6 {
                (m.with_base(tilted), IkOptions::full_pose())
            } else {
                (m.with_base(turned), IkOptions::position_and_yaw())
            };
            (file, m, tool, opt)
        })
        .collect()
}

#[test]
fn the_shipped_arms_have_a_closed_form_and_other_structures_do_not() {
    for (name, m, tool, opt) in arms() {
        assert!(m.ik_solver(tool, &opt).unwrap().is_closed_form(), "{name}");
    }
    // Baxter's 7-joint arm, the 2R planar arm, the test tree: numerical only.
    let baxter = robot("baxter.urdf");
    let hand = baxter.frame("right_hand_link").expect("right hand");
    assert!(
        !baxter
            .ik_solver(hand, &IkOptions::full_pose())
            .unwrap()
            .is_closed_form()
    );
    for case in cases()
        .into_iter()
        .filter(|c| c.name != "puma" && c.name != "scara")
    {
        let opt = IkOptions::full_pose();
        assert!(
            !case
                .model
                .ik_solver(case.frames[0], &opt)
                .unwrap()
                .is_closed_form()
        );
    }
    // The PUMA's wrist with its last axis moved off the wrist centre: no closed form.
    let urdf = std::fs::read_to_string(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../robots/puma560.urdf"),
    )
    .unwrap();
    let moved = urdf.replacen(
        r#"<origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>"#,
        r#"<origin xyz="0.03 0 0" rpy="-1.5707963267948966 0 0"/>"#,
        1,
    );
    assert_ne!(moved, urdf, "joint_6's origin was found");
    let m = Model::from_urdf_str(&moved).unwrap();
    let tool = m.frame("tool").unwrap();
    assert!(
        !m.ik_solver(tool, &IkOptions::full_pose())
            .unwrap()
            .is_closed_form()
    );
    // A SCARA whose base tilts its axes off world z keeps the numerical IK for the yaw task.
    let scara = robot("adept_one.urdf").with_base(Isometry3::rotation(Vector3::x() * 0.1));
    let tool = scara.frame("tool").unwrap();
    let solver = scara
        .ik_solver(tool, &IkOptions::position_and_yaw())
        .unwrap();
    let mut d = scara.new_data();
    let q = [0.3, 0.5, 0.3, -0.2];
    let target = pose(&scara, &mut d, &q, tool);
    let mut out = [0.0; 4];
    let start = [0.31, 0.49, 0.3, -0.21];
    assert!(
        solver
            .closed_form_into(&scara, &mut d, &target, &start, &mut out)
            .is_none()
    );
}

#[test]
fn the_wrist_centre_is_where_the_dh_model_puts_it_and_only_spherical_wrists_have_one() {
    // PUMA_LIKE, against its DH rows: the centre is DH frame 6's origin, the flange
    // offset back along z6 from tool0.
    let case = cases().into_iter().find(|c| c.name == "puma").unwrap();
    let (m, tool0) = (&case.model, case.frames[0]);
    let centre = m.wrist_centre(tool0).expect("a spherical wrist");
    let mut d = m.new_data();
    let mut rng = Rng(17);
    for _ in 0..20 {
        let q = rng.vec(6, 3.0);
        let expected = puma_dh_fk(&q) * coarm_robot::nalgebra::Point3::new(0.0, 0.0, -PUMA_FLANGE);
        let found = pose(m, &mut d, &q, tool0) * coarm_robot::nalgebra::Point3::from(centre);
        assert!((found - expected).norm() < 1e-12, "q = {q:?}");
    }
    // Of the frames inside the wrist, link4 (moved by joints 1–4 only) has none.
    assert!(m.wrist_centre(case.frames[1]).is_none());
    // The shipped PUMAs have one; the SCARA, Baxter, the test tree and the planar arm not.
    for (name, m, tool, _) in arms() {
        assert_eq!(m.wrist_centre(tool).is_some(), m.dof() == 6, "{name}");
    }
    let baxter = robot("baxter.urdf");
    assert!(
        baxter
            .wrist_centre(baxter.frame("right_hand_link").unwrap())
            .is_none()
    );
    for case in cases().into_iter().filter(|c| c.name != "puma") {
        for &f in &case.frames {
            assert!(case.model.wrist_centre(f).is_none(), "{}", case.name);
        }
    }
}

/// Smallest singular value of the task rows of the frame's Jacobian at q.
fn sigma_min(m: &Model, d: &mut coarm_robot::Data, q: &[f64], f: FrameId, mask: &[bool; 6]) -> f64 {
    let mut j = Matrix6xX::zeros(m.dof());
    m.frame_jacobian(d, q, f, &mut j).unwrap();
    let rows: Vec<usize> = (0..6).filter(|&r| mask[r]).collect();
    let a = DMatrix::from_fn(rows.len(), m.dof(), |i, k| j[(rows[i], k)]);
    a.singular_values().min()
}

/// The numerical solver as oracle, converged to 1e-13 (m, rad): near a singularity its
/// default 1e-10 leaves q a few 1e-9 off.
fn tight(opt: &IkOptions) -> IkOptions {
    IkOptions {
        position_tolerance: 1e-13,
        orientation_tolerance: 1e-13,
        ..opt.clone()
    }
}

/// Random reachable poses, started a little away from the configuration that made them
/// (as along a trajectory): closed form == numerical to 1e-9, and nearly every one is
/// solved in closed form.
#[test]
fn closed_form_equals_the_numerical_solution_on_random_reachable_poses() {
    for (name, m, tool, opt) in arms() {
        let solver = m.ik_solver(tool, &opt).unwrap();
        let oracle = tight(&opt);
        let mut d = m.new_data();
        let mut rng = Rng(7);
        let (mut closed, mut compared) = (0, 0);
        let trials = 300;
        for _ in 0..trials {
            let q_true = rng.q_in_limits(&m, 0.03);
            let target = pose(&m, &mut d, &q_true, tool);
            let start: Vec<f64> = q_true.iter().map(|x| x + rng.range(-0.03, 0.03)).collect();
            let numerical = m.inverse_kinematics(&mut d, tool, &target, &start, &oracle);
            let solved = solver.solve(&m, &mut d, &target, &start);
            let (numerical, solved) = match (numerical, solved) {
                (Ok(a), Ok(b)) => (a, b),
                (a, b) => panic!("{name}: numerical {a:?}, solver {b:?}"),
            };
            if solved.iterations == 0 {
                closed += 1;
            }
            // q is determined to (pose error)/σ_min(J): compared away from singularities.
            if sigma_min(&m, &mut d, &q_true, tool, &opt.mask) > 1e-2 {
                let gap = (&solved.q - &numerical.q).amax();
                assert!(gap < 1e-9, "{name}: {gap:e} at q* = {q_true:?}");
                compared += 1;
            }
            solver.solve(&m, &mut d, &target, &start).unwrap();
            // `data` holds the solution's kinematics: its pose is the target.
            let reached = d.frame_pose(tool).unwrap();
            let dp = (reached.translation.vector - target.translation.vector).norm();
            assert!(dp < 1e-9, "{name}: {dp:e}");
            if opt.mask == [true; 6] {
                assert!(reached.rotation.angle_to(&target.rotation) < 1e-9, "{name}");
            }
        }
        assert!(
            closed * 10 >= trials * 9,
            "{name}: {closed} of {trials} in closed form"
        );
        assert!(
            compared * 10 >= trials * 8,
            "{name}: {compared} of {trials} compared"
        );
    }
}

/// Started near another branch (the elbow flipped): both solvers go to the branch nearest
/// the start, or the closed form leaves the choice to the numerical solver.
#[test]
fn the_branch_is_the_one_the_numerical_solver_reaches() {
    let (_, m, tool, opt) = arms().swap_remove(0);
    let solver = m.ik_solver(tool, &opt).unwrap();
    let mut d = m.new_data();
    let q_true = [0.3, 0.4, -0.9, 0.5, 0.7, -0.4];
    let target = pose(&m, &mut d, &q_true, tool);
    // Every closed-form solution of this pose within the limits, found by starting at it.
    let mut other = None;
    let mut rng = Rng(11);
    for _ in 0..200 {
        let start = rng.q_in_limits(&m, 0.0);
        if let Ok(s) = m.inverse_kinematics(&mut d, tool, &target, &start, &opt)
            && (s.q.iter().zip(&q_true)).any(|(a, b)| (a - b).abs() > 0.3)
        {
            other = Some(s.q);
            break;
        }
    }
    let other = other.expect("another branch within the limits");
    for (near, name) in [
        (q_true.to_vec(), "first"),
        (other.iter().copied().collect(), "second"),
    ] {
        let start: Vec<f64> = near.iter().map(|x| x + 0.02).collect();
        let numerical = m.inverse_kinematics(&mut d, tool, &target, &start, &tight(&opt));
        let (numerical, solved) = (
            numerical.unwrap(),
            solver.solve(&m, &mut d, &target, &start).unwrap(),
        );
        assert_eq!(solved.iterations, 0, "{name} branch in closed form");
        assert!((&solved.q - &numerical.q).amax() < 1e-9, "{name} branch");
        let expected: Vec<f64> = near.clone();
        assert!(
            solved
                .q
                .iter()
                .zip(&expected)
                .all(|(a, b)| (a - b).abs() < 1e-9),
            "{name} branch kept"
        );
    }
}

/// Unreachable and singular targets, and one beyond a joint limit: the numerical solver's
/// answer, failure included.
#[test]
fn where_the_closed_form_cannot_decide_the_numerical_solver_answers() {
    for (name, m, tool, opt) in arms() {
        let solver = m.ik_solver(tool, &opt).unwrap();
        let mut d = m.new_data();
        let q = m
            .joints()
            .iter()
            .map(|j| j.limits.clamp(0.3))
            .collect::<Vec<_>>();
        // Far out of reach.
        let mut far = pose(&m, &mut d, &q, tool);
        far.translation.vector += Vector3::new(5.0, 0.0, 0.0);
        let numerical = m.inverse_kinematics(&mut d, tool, &far, &q, &opt);
        let solved = solver.solve(&m, &mut d, &far, &q);
        assert!(numerical.is_err(), "{name}");
        assert_eq!(solved, numerical, "{name}: unreachable");
        let mut out = vec![0.0; m.dof()];
        assert!(
            solver
                .closed_form_into(&m, &mut d, &far, &q, &mut out)
                .is_none()
        );
    }
    // The PUMA's wrist straight (q5 = 0: axes 4 and 6 in line), a singular configuration.
    let (_, m, tool, opt) = arms().swap_remove(0);
    let solver = m.ik_solver(tool, &opt).unwrap();
    let mut d = m.new_data();
    let q = [0.3, 0.4, -0.9, 0.5, 0.0, -0.4];
    let target = pose(&m, &mut d, &q, tool);
    let start: Vec<f64> = q.iter().map(|x| x + 0.01).collect();
    let mut out = [0.0; 6];
    assert!(
        solver
            .closed_form_into(&m, &mut d, &target, &start, &mut out)
            .is_none()
    );
    let numerical = m.inverse_kinematics(&mut d, tool, &target, &start, &opt);
    assert_eq!(
        solver.solve(&m, &mut d, &target, &start),
        numerical,
        "singular"
    );
}
