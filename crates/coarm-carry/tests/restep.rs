//! `Run::restep`: the pipeline re-evaluated at the last step's pose with another motion.
//! Along every shipped scene, each sample is re-evaluated held still and with its
//! velocities doubled and accelerations quadrupled (the motion twice as fast): the results
//! equal those of a second run that steps through those states with its IK started at the
//! main run's joint positions (a redundant arm's IK could otherwise settle elsewhere in
//! its null space), and the main run's samples are exactly those of a run that never
//! re-evaluates.

mod common;

use coarm_carry::{CarryError, Run, Sample};
use coarm_robot::nalgebra::DVector;
use coarm_scene::ObjectState;
use common::shipped;

/// Largest |a − b| relative to 1 + the largest |a|.
fn gap(a: &DVector<f64>, b: &DVector<f64>) -> f64 {
    (a - b).amax() / (1.0 + a.amax())
}

/// The state held still (`k` = 0) or run `k` times faster along the same path.
fn faster(s: &ObjectState, k: f64) -> ObjectState {
    ObjectState {
        velocity: s.velocity * k,
        angular_velocity: s.angular_velocity * k,
        linear_acceleration: s.linear_acceleration * (k * k),
        angular_acceleration: s.angular_acceleration * (k * k),
        ..*s
    }
}

fn same_motion(a: &Sample, b: &Sample, what: &str) {
    for (x, y) in a.arms.iter().zip(&b.arms) {
        assert_eq!(x.q, y.q, "{what}: q");
        assert!(gap(&x.qd, &y.qd) < 1e-12, "{what}: q̇");
        assert!(gap(&x.qdd, &y.qdd) < 1e-12, "{what}: q̈");
        assert!(
            gap(&x.tau, &y.tau) < 1e-12,
            "{what}: τ {} vs {}",
            x.tau,
            y.tau
        );
        assert!(gap(&x.tau_unit, &y.tau_unit) < 1e-12, "{what}: Jᵀw_unit");
    }
}

#[test]
fn a_restep_equals_a_step_at_that_state_and_leaves_the_run_as_it_was() {
    for scene in &shipped() {
        let rigs = coarm_carry::rigs(scene).unwrap();
        let m = rigs.len();
        let xi = scene.fixed_xi().unwrap_or_else(|| vec![1.0 / m as f64; m]);
        let mut run = Run::new(scene, &rigs, &xi, scene.dt).unwrap();
        let mut plain = Run::new(scene, &rigs, &xi, scene.dt).unwrap();
        let mut held = Run::new(scene, &rigs, &xi, scene.dt).unwrap();
        let mut fast = Run::new(scene, &rigs, &xi, scene.dt).unwrap();
        let mut samples = 0;
        loop {
            let Some(sample) = run.next_sample().unwrap() else {
                assert!(plain.next_sample().unwrap().is_none());
                break;
            };
            let state = sample.object;
            let expect = plain.next_sample().unwrap().unwrap();
            for (a, b) in sample.arms.iter().zip(&expect.arms) {
                assert_eq!(
                    (&a.q, &a.qd, &a.tau),
                    (&b.q, &b.qd, &b.tau),
                    "{}",
                    scene.name
                );
            }
            let what = format!("{} at t = {}", scene.name, state.t);
            let still = run.restep(&faster(&state, 0.0)).unwrap().clone();
            for a in &still.arms {
                assert!(a.qd.amax() < 1e-12 && a.qdd.amax() < 1e-9, "{what}");
            }
            held.start_next_from(still.arms.iter().map(|a| &a.q));
            same_motion(&still, held.step(&faster(&state, 0.0)).unwrap(), &what);
            let twice = run.restep(&faster(&state, 2.0)).unwrap().clone();
            fast.start_next_from(twice.arms.iter().map(|a| &a.q));
            same_motion(&twice, fast.step(&faster(&state, 2.0)).unwrap(), &what);
            // The last step's sample is still the one stepped.
            for (a, b) in run.last_sample().arms.iter().zip(&expect.arms) {
                assert_eq!((&a.qd, &a.tau), (&b.qd, &b.tau), "{what}");
            }
            samples += 1;
        }
        assert!(samples > 1, "{}", scene.name);
    }
}

#[test]
fn a_restep_at_another_pose_or_before_any_step_is_refused() {
    let scene = &shipped()[0];
    let rigs = coarm_carry::rigs(scene).unwrap();
    let m = rigs.len();
    let xi = scene.fixed_xi().unwrap_or_else(|| vec![1.0 / m as f64; m]);
    let mut run = Run::new(scene, &rigs, &xi, scene.dt).unwrap();
    let start = scene.trajectory.state_at(scene.trajectory.start()).unwrap();
    assert!(matches!(
        run.restep(&start),
        Err(CarryError::NotAtLastPose { .. })
    ));
    run.step(&start).unwrap();
    let mut moved = start;
    moved.position.x += 1e-3;
    assert!(matches!(
        run.restep(&moved),
        Err(CarryError::NotAtLastPose { .. })
    ));
    assert!(run.restep(&start).is_ok());
}
