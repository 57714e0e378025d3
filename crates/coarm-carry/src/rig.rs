//! An arm of the scene with its robot model loaded and its grasp frame located.

use crate::{ArmRef, CarryError};
use coarm_robot::{
    ChainSpec, Data, Drive, FrameId, IkOptions, IkReached, IkSolver, Model, RobotError,
};
use coarm_scene::{Arm, ArmRobot, Location};
use nalgebra::{DVector, Isometry3, UnitQuaternion, Vector3};

/// Largest orientation error (rad) of a tool that is said to hold its grasp.
pub const ORIENTATION_TOLERANCE: f64 = 1e-6;

/// One arm ready to evaluate: its URDF model placed at its base, the tool frame, and
/// the grasp frame's pose in the tool link.
#[derive(Debug, Clone)]
pub struct Rig {
    /// The arm's name.
    pub name: String,
    /// Its `[[arm]]` table in the scene.
    pub location: Location,
    /// The robot, base placement included.
    pub model: Model,
    /// The tool link's frame.
    pub tool: FrameId,
    /// Grasp frame e_i in the tool link's frame.
    pub tool_offset: Isometry3<f64>,
    /// The IK of the tool frame: the full pose for 6 joints or more; position and yaw (the
    /// four task rows of a SCARA) for fewer. Closed form where the chain has one.
    pub ik: IkSolver,
    /// Where the last three joint axes meet, in the tool link's frame, for a six-joint arm
    /// with a spherical wrist ([`Model::wrist_centre`]): its task is solved there.
    pub wrist_centre: Option<Vector3<f64>>,
    /// IK starting point of the first sample: the scene's `q0`, or each joint at the
    /// middle of its range (0 where a joint has no range).
    pub q0: DVector<f64>,
}

impl Rig {
    /// Loads the arm's URDF and checks its tool link and `q0`.
    pub fn load(arm: &Arm) -> Result<Rig, CarryError> {
        let Some(robot) = &arm.robot else {
            return Err(CarryError::NoRobot(ArmRef::new(&arm.name, &arm.location)));
        };
        let urdf = robot.urdf.display().to_string();
        let robot_error = |error| CarryError::Robot {
            arm: ArmRef::new(&arm.name, &arm.location),
            urdf: urdf.clone(),
            error: Box::new(error),
        };
        // The arm: the chain root → tool, every other joint locked (built once, here).
        let spec = ChainSpec {
            root: robot.root.clone(),
            tool: robot.tool_link.clone(),
            locked: robot.locked.iter().map(|(j, v)| (j.clone(), *v)).collect(),
            lock: robot.lock.clone(),
        };
        let model = match Model::chain_from_urdf_file(&robot.urdf, &spec) {
            Ok(model) => model.with_base(robot.base),
            // A missing tool link: the whole robot's links go into the message.
            Err(e) if is_missing_tool(&e) => {
                let whole = Model::from_urdf_file(&robot.urdf).map_err(robot_error)?;
                return Err(CarryError::ToolLink {
                    arm: ArmRef::new(&arm.name, &arm.location),
                    urdf: urdf.clone(),
                    link: robot.tool_link.clone(),
                    links: whole.frame_names().collect::<Vec<_>>().join(", "),
                });
            }
            Err(e) => return Err(robot_error(e)),
        };
        let model = with_scene_drives(model, robot).map_err(|error| CarryError::Drives {
            arm: ArmRef::new(&arm.name, &arm.location),
            error: Box::new(error),
        })?;
        let tool = model
            .frame(&robot.tool_link)
            .expect("the chain ends at its tool link");
        let n = model.dof();
        let q0 = match &robot.q0 {
            Some(q) if q.len() != n => {
                return Err(CarryError::Q0Length {
                    arm: ArmRef::new(&arm.name, &arm.location),
                    expected: n,
                    found: q.len(),
                });
            }
            Some(q) => DVector::from_column_slice(q),
            None => DVector::from_iterator(
                n,
                model.joints().iter().map(|j| {
                    let l = &j.limits;
                    if l.has_position_limits() {
                        0.5 * (l.lower + l.upper)
                    } else {
                        0.0
                    }
                }),
            ),
        };
        let options = if n >= 6 {
            IkOptions::full_pose()
        } else {
            IkOptions::position_and_yaw()
        };
        let ik = model.ik_solver(tool, &options).map_err(robot_error)?;
        let wrist_centre = model.wrist_centre(tool);
        Ok(Rig {
            name: arm.name.clone(),
            location: arm.location.clone(),
            model,
            tool,
            tool_offset: robot.tool_offset,
            ik,
            wrist_centre,
            q0,
        })
    }

    /// Joint positions that put grasp frame e_i at `grasp` (world), by IK from `q_start`,
    /// into `q`; returns what the IK found: its iterations (0 for the closed form) and the
    /// tool pose they give (`data` holds their kinematics). Allocates nothing when the closed form solves.
    /// A masked IK (fewer than 6 joints) leaves rows free: the orientation they leave is
    /// checked too, so a SCARA asked to tilt its tool is told it cannot follow.
    pub fn reach(
        &self,
        data: &mut Data,
        grasp: &Isometry3<f64>,
        q_start: &[f64],
        t: f64,
        q: &mut DVector<f64>,
    ) -> Result<IkReached, CarryError> {
        let target = grasp * self.tool_offset.inverse();
        self.reach_tool(data, &target, q_start, t, q)
    }

    /// [`Rig::reach`] given the tool link's target pose (world) instead of the grasp's.
    pub fn reach_tool(
        &self,
        data: &mut Data,
        target: &Isometry3<f64>,
        q_start: &[f64],
        t: f64,
        q: &mut DVector<f64>,
    ) -> Result<IkReached, CarryError> {
        let arm = || ArmRef::new(&self.name, &self.location);
        let reached = self
            .ik
            .solve_into(&self.model, data, target, q_start, q.as_mut_slice())
            .map_err(|failure| CarryError::Unreachable {
                arm: arm(),
                t,
                failure: Box::new(failure),
            })?;
        if self.orientation_checked_by_ik() {
            return Ok(reached);
        }
        let rotation = &reached.pose.rotation;
        if clearly_within_angle(rotation, &target.rotation, ORIENTATION_TOLERANCE) {
            return Ok(reached);
        }
        let tilt = rotation.angle_to(&target.rotation);
        if tilt > ORIENTATION_TOLERANCE {
            return Err(CarryError::CannotFollow {
                arm: arm(),
                t,
                what: "the grasp orientation is out of the tool's reach (rad)",
                residual: tilt,
            });
        }
        Ok(reached)
    }

    /// Whether a solution of the IK already holds the orientation within
    /// [`ORIENTATION_TOLERANCE`]: its task has every rotation row and a tolerance at
    /// least as tight (its orientation error is the angle of R* Rᵀ, as the tilt is).
    fn orientation_checked_by_ik(&self) -> bool {
        let options = self.ik.options();
        options.mask[3..].iter().all(|&row| row)
            && options.orientation_tolerance <= ORIENTATION_TOLERANCE
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.model.dof()
    }
}

/// True only where `a` and `b` are less than `tolerance` apart (rad), by a factor of two,
/// with no arctangent: the angle of e = a⁻¹ b is 2 atan(|e_v| / |e_w|) ≤ 2 |e_v| / |e_w|.
fn clearly_within_angle(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>, tolerance: f64) -> bool {
    let e = a.inverse() * b;
    e.imag().norm_squared() * 16.0 <= e.w * e.w * tolerance * tolerance
}

/// The model with the scene's `drives` values in place of the URDF's (field by field).
fn with_scene_drives(mut model: Model, robot: &ArmRobot) -> Result<Model, RobotError> {
    for (joint, o) in &robot.drives {
        let urdf = model
            .joint_index(joint)
            .map(|j| model.drives()[j])
            .unwrap_or_default();
        let drive = Drive {
            armature: o.armature.unwrap_or(urdf.armature),
            damping: o.damping.unwrap_or(urdf.damping),
            friction: o.friction.unwrap_or(urdf.friction),
        };
        model = model.with_drive(joint, drive)?;
    }
    Ok(model)
}

/// Whether a chain failed because its tool link is not in the URDF.
fn is_missing_tool(e: &RobotError) -> bool {
    match e {
        RobotError::InFile { source, .. } => is_missing_tool(source),
        RobotError::UnknownChainLink { role, .. } => *role == "tool",
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_clear_angle_is_within_the_tolerance_and_a_quarter_of_it_is_clear() {
        let a = UnitQuaternion::from_euler_angles(0.3, -1.2, 2.0);
        let tol = ORIENTATION_TOLERANCE;
        let (mut clear, mut within) = (0, 0);
        for k in 0..400 {
            let f = |m: f64| (f64::from(k) * m).fract() - 0.5;
            let axis = Vector3::new(f(0.618), f(0.414), f(0.732)).normalize();
            let angle = 2.0 * tol * (f(0.303) + 0.5);
            let b = UnitQuaternion::from_scaled_axis(axis * angle) * a;
            let quick = clearly_within_angle(&b, &a, tol);
            assert!(!quick || a.angle_to(&b) <= tol, "{angle}");
            assert!(quick || angle > 0.25 * tol, "{angle} is clear");
            clear += usize::from(quick);
            within += usize::from(angle <= tol);
        }
        assert!(
            clear > 0 && clear < within && within < 400,
            "{clear} {within}"
        );
    }
}
