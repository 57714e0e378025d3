//! The per-sample pipeline with the arms' closed-form IK against the same pipeline with
//! the numerical IK alone (the path before the closed form), along every shipped scene
//! whose arms have robots: the same motions and torques, to the numerical solver's
//! tolerance (1e-10 m and rad on the tool pose).

mod common;

use coarm_carry::{Rig, Run};
use coarm_robot::nalgebra::DVector;
use common::shipped;

/// Largest |a − b| relative to 1 + the largest |a|.
fn gap(a: &DVector<f64>, b: &DVector<f64>) -> f64 {
    (a - b).amax() / (1.0 + a.amax())
}

#[test]
fn closed_form_and_numerical_ik_give_the_same_carry() {
    let scenes = shipped();
    let mut compared = 0;
    for scene in &scenes {
        let rigs = coarm_carry::rigs(scene).unwrap();
        // Arms without a closed form (Baxter's 7-joint arms) have nothing to compare.
        if !rigs.iter().all(|r| r.ik.is_closed_form()) {
            continue;
        }
        compared += 1;
        let numerical: Vec<Rig> = rigs
            .iter()
            .map(|r| Rig {
                ik: r.ik.clone().numerical_only(),
                ..r.clone()
            })
            .collect();
        // The scene's shares, or equal ones: the motion does not depend on them.
        let m = rigs.len();
        let xi = scene.fixed_xi().unwrap_or_else(|| vec![1.0 / m as f64; m]);
        let mut fast = Run::new(scene, &rigs, &xi, scene.dt).unwrap();
        let mut oracle = Run::new(scene, &numerical, &xi, scene.dt).unwrap();
        let (mut samples, mut closed, mut worst) = (0, 0, [0.0f64; 4]);
        while let Some(a) = fast.next_sample().unwrap() {
            let b = oracle.next_sample().unwrap().expect("as many samples");
            for (x, y) in a.arms.iter().zip(&b.arms) {
                assert_eq!(x.ik_failure, y.ik_failure);
                closed += usize::from(x.ik_iterations == 0);
                for (w, g) in worst.iter_mut().zip([
                    gap(&y.q, &x.q),
                    gap(&y.qd, &x.qd),
                    gap(&y.qdd, &x.qdd),
                    gap(&y.tau, &x.tau),
                ]) {
                    *w = w.max(g);
                }
            }
            samples += a.arms.len();
        }
        eprintln!(
            "{}: {closed} of {samples} arm samples without the numerical search; largest gaps q {:.1e}, q̇ {:.1e}, q̈ {:.1e}, τ {:.1e}",
            scene.name, worst[0], worst[1], worst[2], worst[3]
        );
        assert!(oracle.next_sample().unwrap().is_none());
        // All but the first sample of each arm (started from q0, far from the grasp).
        assert!(
            closed * 10 >= samples * 9,
            "{}: {closed} of {samples}",
            scene.name
        );
        let [q, qd, qdd, tau] = worst;
        assert!(
            q < 1e-8 && qd < 1e-7 && qdd < 1e-6 && tau < 1e-6,
            "{}: {worst:?}",
            scene.name
        );
    }
    // The paper's three arms all have one: wang1997_board, the heavy box, the tilt-and-turn.
    assert!(compared >= 3, "{compared} scenes compared");
}
