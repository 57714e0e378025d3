//! The IK seed a run predicts from sample to sample.
//!
//! A run walked again from its start: the trajectory's states in order, twice, through one
//! `Run`. The step back in time starts the IK from the last joint positions, and the seed's
//! differences start again, so along every shipped scene the second walk repeats the
//! first, as a fresh run gives it: the same joint positions, rates, accelerations and
//! torques at every sample (an arm of 6 joints or fewer has one configuration per pose on
//! its branch), with no IK failure; a redundant arm holds the same tool poses.

mod common;

use coarm_carry::{Run, grasp_pose};
use coarm_robot::nalgebra::DVector;
use common::shipped;

/// Largest |a − b| relative to 1 + the largest |a|.
fn gap(a: &DVector<f64>, b: &DVector<f64>) -> f64 {
    (a - b).amax() / (1.0 + a.amax())
}

#[test]
fn a_run_walked_again_from_its_start_repeats_its_first_walk() {
    let mut compared = 0;
    for scene in &shipped() {
        let rigs = coarm_carry::rigs(scene).unwrap();
        let m = rigs.len();
        let xi = scene.fixed_xi().unwrap_or_else(|| vec![1.0 / m as f64; m]);
        let states: Vec<_> = scene.trajectory.states(scene.dt).collect();
        let mut run = Run::new(scene, &rigs, &xi, scene.dt).unwrap();
        let mut first = Vec::new();
        for s in &states {
            first.push(run.step(s).unwrap().clone());
        }
        let mut worst = [0.0f64; 4];
        for (s, a) in states.iter().zip(&first) {
            let b = run.step(s).unwrap();
            for ((x, y), rig) in a.arms.iter().zip(&b.arms).zip(&rigs) {
                assert!(
                    y.ik_failure.is_none(),
                    "{} {} at {}",
                    scene.name,
                    rig.name,
                    s.t
                );
                // A redundant arm may hold the pose elsewhere in its null space.
                let pose = (x.tool_pose.translation.vector - y.tool_pose.translation.vector).amax();
                let turn = x.tool_pose.rotation.angle_to(&y.tool_pose.rotation);
                assert!(
                    pose < 1e-9 && turn < 1e-9,
                    "{} {} at {}",
                    scene.name,
                    rig.name,
                    s.t
                );
                if rig.dof() > 6 {
                    continue;
                }
                for (w, g) in worst.iter_mut().zip([
                    gap(&x.q, &y.q),
                    gap(&x.qd, &y.qd),
                    gap(&x.qdd, &y.qdd),
                    gap(&x.tau, &y.tau),
                ]) {
                    *w = w.max(g);
                }
            }
        }
        if rigs.iter().any(|r| r.dof() > 6) {
            continue;
        }
        let [q, qd, qdd, tau] = worst;
        eprintln!(
            "{}: largest gaps q {q:.1e}, q̇ {qd:.1e}, q̈ {qdd:.1e}, τ {tau:.1e}",
            scene.name
        );
        assert!(
            q < 1e-8 && qd < 1e-7 && qdd < 1e-6 && tau < 1e-6,
            "{}: {worst:?}",
            scene.name
        );
        compared += 1;
    }
    assert!(compared >= 3, "{compared} scenes compared");
}

/// A start the IK takes with an error near its tolerance leaves that error in the seeds
/// predicted from it; the run corrects the next seed by J⁻¹ times the error. On the paper's
/// board at dt = 0.1 ms, where the jumps of the acceleration at 0.64 s and 2.56 s leave
/// such an error (7.9e-11 m, the tolerance 1e-10 m), the tool then sits on its target to
/// within a quarter of the tolerance at all but a few samples (measured here from the
/// tool pose and the grasp, not from the IK's own errors).
#[test]
fn an_error_left_by_an_accepted_start_does_not_stay() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenes/wang1997_board.toml"
    );
    let scene = coarm_scene::Scene::load(path.as_ref()).unwrap();
    let rigs = coarm_carry::rigs(&scene).unwrap();
    let xi = scene.fixed_xi().unwrap();
    let mut run = Run::new(&scene, &rigs, &xi, 1e-4).unwrap();
    let (mut samples, mut off) = (0, 0);
    while let Some(s) = run.next_sample().unwrap() {
        for ((a, rig), arm) in s.arms.iter().zip(&rigs).zip(&scene.arms) {
            let target = grasp_pose(&s.object.pose(), &arm.grasp) * rig.tool_offset.inverse();
            let options = rig.ik.options();
            let dp = (target.translation.vector - a.tool_pose.translation.vector).norm();
            let turn = a.tool_pose.rotation.angle_to(&target.rotation);
            let turn = if options.mask[3] { turn } else { 0.0 };
            assert!(
                dp <= options.position_tolerance,
                "{} at {}",
                rig.name,
                s.object.t
            );
            off += usize::from(
                dp > 0.25 * options.position_tolerance
                    || turn > 0.25 * options.orientation_tolerance,
            );
            samples += 1;
        }
    }
    assert_eq!(samples, 3 * 32001);
    assert!(
        off <= 12,
        "{off} of {samples} arm samples off by over a quarter of the tolerance"
    );
}
