//! One carry evaluated: the scene's object motion turned, sample by sample, into grasp
//! wrenches (the paper's Eqs. (4)–(6)), joint positions, rates, accelerations and
//! torques for every arm; load shares ξ derived from joint-torque limits; feasibility.

#![warn(missing_docs)]

pub mod check;
pub mod collide;
pub mod compare;
mod error;
pub mod held;
pub mod limits;
pub mod optimal;
mod rig;
mod run;
pub mod singular;
mod task;
pub mod xi;

pub use error::{ArmRef, CarryError};
pub use rig::{ORIENTATION_TOLERANCE, Rig};
pub use run::{ArmSample, IkIssue, MOTION_TOLERANCE, Run, Sample, grasp_pose};

use coarm_scene::Scene;

/// The sample step of a run: `dt` when given (`--dt`), else the scene's `trajectory.dt`;
/// it must be positive and finite.
pub fn sample_step(dt: Option<f64>, scene: &Scene) -> Result<f64, CarryError> {
    let dt = dt.unwrap_or(scene.dt);
    if dt.is_finite() && dt > 0.0 {
        Ok(dt)
    } else {
        Err(CarryError::SampleStep { dt })
    }
}

/// Loads every arm's robot.
pub fn rigs(scene: &Scene) -> Result<Vec<Rig>, CarryError> {
    scene.arms.iter().map(Rig::load).collect()
}

/// Whether each arm that names a robot can hold its grasp at the trajectory's start:
/// every problem found (URDF, tool link, `q0`, reach), one per arm at most.
pub fn check_reach_at_start(scene: &Scene) -> Vec<CarryError> {
    let t = scene.trajectory.start();
    let object = scene
        .trajectory
        .state_at(t)
        .expect("the start is on the trajectory")
        .pose();
    scene
        .arms
        .iter()
        .filter(|a| a.robot.is_some())
        .filter_map(|arm| {
            let rig = match Rig::load(arm) {
                Ok(rig) => rig,
                Err(e) => return Some(e),
            };
            let mut data = rig.model.new_data();
            let mut q = rig.q0.clone();
            rig.reach(
                &mut data,
                &grasp_pose(&object, &arm.grasp),
                rig.q0.as_slice(),
                t,
                &mut q,
            )
            .err()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sample_step_is_the_scene_s_unless_a_positive_one_is_given() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/wang1997_board.toml"
        );
        let scene = Scene::load(std::path::Path::new(path)).unwrap();
        assert_eq!(sample_step(None, &scene).unwrap(), scene.dt);
        assert_eq!(sample_step(Some(0.002), &scene).unwrap(), 0.002);
        for bad in [0.0, -0.01, f64::NAN, f64::INFINITY] {
            let e = sample_step(Some(bad), &scene).unwrap_err();
            assert_eq!(
                e.to_string(),
                format!("--dt {bad}: expected a positive step (s)")
            );
        }
    }
}
