//! Along every shipped scene whose arms have robots: forward kinematics of q(t) puts the
//! grasp frame where the object carries it, J q̇ is the grasp frame's twist, the arms'
//! wrenches satisfy the object's Newton–Euler equation, and τ equals the robot crate's
//! own RNEA with the grasp wrench applied at the tool plus each joint's drive torque
//! (armature·q̈ + damping·q̇ + friction in the direction of q̇), written out here.

mod common;

use coarm_carry::xi::{gather, resolve};
use coarm_carry::{Rig, Run};
use coarm_robot::nalgebra::{Matrix6xX, Vector3};
use coarm_scene::Scene;
use common::shipped;

fn shares(scene: &Scene, rigs: &[Rig]) -> Vec<f64> {
    scene.fixed_xi().unwrap_or_else(|| {
        resolve(scene, &gather(scene, rigs).unwrap()).unwrap_or_else(|e| match e {
            coarm_carry::xi::XiChoice::Infeasible { best_xi, .. } => best_xi,
            coarm_carry::xi::XiChoice::Feasible { xi, .. } => xi,
        })
    })
}

#[test]
fn kinematics_and_dynamics_close_along_every_shipped_scene() {
    let scenes = shipped();
    assert!(scenes.len() >= 3, "expected the shipped robot scenes");
    for scene in &scenes {
        let rigs = coarm_carry::rigs(scene).unwrap();
        let xi = shares(scene, &rigs);
        let mut data: Vec<_> = rigs.iter().map(|r| r.model.new_data()).collect();
        let mut jac: Vec<_> = rigs.iter().map(|r| Matrix6xX::zeros(r.dof())).collect();
        let mut run = Run::new(scene, &rigs, &xi, scene.dt).unwrap();
        let (mass, inertia) = (scene.object.mass(), scene.object.inertia());
        let mut n = 0;
        while let Some(s) = run.next_sample().unwrap() {
            let o = &s.object;
            let rc = o.orientation.to_rotation_matrix();
            let (mut force, mut moment) = (Vector3::zeros(), Vector3::zeros());
            for (i, (rig, arm)) in rigs.iter().zip(&s.arms).enumerate() {
                let at = format!("{} {} t = {}", scene.name, rig.name, o.t);
                let grasp = &scene.arms[i].grasp;
                // Where the object carries e_i: origin p_c + R_c L_i, axes R_c R_icᵀ.
                let p_g = o.position + rc * grasp.offset();
                let r_g = rc * grasp.rotation().inverse();
                // Where the arm's forward kinematics puts it.
                let model = &rig.model;
                model
                    .forward_kinematics(&mut data[i], arm.q.as_slice())
                    .unwrap();
                let tool = data[i].frame_pose(rig.tool).unwrap();
                let fk = tool * rig.tool_offset;
                assert!(
                    (fk.translation.vector - p_g).norm() < 1e-9,
                    "{at}: position"
                );
                // |ΔR| (Frobenius) ≈ √2 × the angle, without acos' loss near zero.
                let dr = (fk.rotation.to_rotation_matrix().matrix() - r_g.matrix()).norm();
                assert!(dr < 1e-9, "{at}: rotation {dr:e}");
                // J q̇ moved to the grasp origin equals the rigid-body twist of e_i.
                model
                    .frame_jacobian(&mut data[i], arm.q.as_slice(), rig.tool, &mut jac[i])
                    .unwrap();
                let twist = &jac[i] * &arm.qd;
                let v_tool = Vector3::new(twist[0], twist[1], twist[2]);
                let w = Vector3::new(twist[3], twist[4], twist[5]);
                let v_grasp = v_tool + w.cross(&(p_g - tool.translation.vector));
                let expected = o.velocity + o.angular_velocity.cross(&(p_g - o.position));
                assert!(
                    (v_grasp - expected).norm() < 1e-9,
                    "{at}: velocity {v_grasp} vs {expected}"
                );
                assert!(
                    (w - o.angular_velocity).norm() < 1e-9,
                    "{at}: angular velocity"
                );
                // τ from the robot crate's RNEA with the wrench at the tool origin.
                let f = arm.wrench_world.force;
                let m_tool = arm.wrench_world.moment + (p_g - tool.translation.vector).cross(&f);
                let wrench = coarm_robot::nalgebra::Vector6::new(
                    f.x, f.y, f.z, m_tool.x, m_tool.y, m_tool.z,
                );
                let tau = model
                    .rnea(
                        &mut data[i],
                        arm.q.as_slice(),
                        arm.qd.as_slice(),
                        arm.qdd.as_slice(),
                        &scene.gravity,
                        Some((rig.tool, &wrench)),
                    )
                    .unwrap()
                    .clone();
                let mut motor = tau;
                for (j, d) in model.drives().iter().enumerate() {
                    let (v, a) = (arm.qd[j], arm.qdd[j]);
                    let slide = if v.abs() > coarm_robot::REST_RATE {
                        v.signum()
                    } else if a.abs() > coarm_robot::REST_ACCELERATION {
                        a.signum()
                    } else {
                        0.0
                    };
                    let drive = d.armature * a + d.damping * v + d.friction * slide;
                    assert_eq!(drive, arm.tau_drive[j], "{at}: drive torque of joint {j}");
                    motor[j] += drive;
                }
                let scale = 1.0 + motor.amax();
                assert!((motor - &arm.tau).amax() < 1e-9 * scale, "{at}: τ");
                force += f;
                moment += arm.wrench_world.moment + (p_g - o.position).cross(&f);
            }
            // Newton–Euler (1) in world axes about the CoM.
            let i_w = rc.matrix() * inertia * rc.matrix().transpose();
            let w = o.angular_velocity;
            let f_needed = mass * (o.linear_acceleration - scene.gravity);
            let n_needed = i_w * o.angular_acceleration + w.cross(&(i_w * w));
            assert!(
                (force - f_needed).norm() < 1e-10 * (1.0 + f_needed.norm()),
                "{}: ΣF",
                scene.name
            );
            assert!(
                (moment - n_needed).norm() < 1e-10 * (1.0 + n_needed.norm()),
                "{}: ΣN",
                scene.name
            );
            n += 1;
        }
        assert_eq!(n, scene.trajectory.sample_times(scene.dt).count());
    }
}
