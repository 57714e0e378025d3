//! A run walked again from its start: the trajectory's states in order, twice, through one
//! `Run`. The step back in time starts the IK from the last joint positions, and the seed's
//! differences start again, so along every shipped scene the second walk repeats the
//! first, as a fresh run gives it: the same joint positions, rates, accelerations and
//! torques at every sample (an arm of 6 joints or fewer has one configuration per pose on
//! its branch), with no IK failure; a redundant arm holds the same tool poses.

mod common;

use coarm_carry::Run;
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
