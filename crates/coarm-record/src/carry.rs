//! The recorded carry at one tick: the object's motion (from the scene's trajectory,
//! the arms' forward kinematics of their recorded joint states, or a pose topic), each
//! arm's sensor, tool and grasp poses, and the wrench each arm applies to the object.

use crate::clock::Resampler;
use crate::error::RecordError;
use crate::pipeline::{Input, InputKind, Tick};
use crate::sensor::{BodyMotion, arm_on_gripper, wrench_on_object};
use coarm_carry::{Rig, grasp_pose};
use coarm_robot::Data;
use coarm_scene::{ForceTorqueSensor, ObjectState, Scene};
use coarm_stick::{Grasp, Wrench};
use nalgebra::{DVector, Isometry3, Matrix6xX, Quaternion, UnitQuaternion, Vector3, Vector6};

/// Where the object's motion comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum MotionSource {
    /// The scene's trajectory at the recording time.
    Trajectory,
    /// Each arm's forward kinematics of its recorded joint states, through its grasp;
    /// the object follows their mean, the spread between arms is reported.
    Kinematics,
    /// A `geometry_msgs/msg/PoseStamped` topic of the object frame in world.
    PoseTopic(String),
    /// The transform of frame `child` (the object frame, in world) in a `tf2_msgs/msg/TFMessage` topic.
    TfTopic {
        /// The topic.
        topic: String,
        /// The object's frame.
        child: String,
    },
}

/// One arm of the recording.
pub struct RecordedArm {
    /// Its name.
    pub name: String,
    /// Its sensor.
    pub sensor: ForceTorqueSensor,
    /// Its robot.
    pub rig: Rig,
    /// Its grasp on the object.
    pub grasp: Grasp,
    /// Its bias (sensor axes), set before the analysis.
    pub bias: Wrench,
    /// Lane of its wrench topic.
    pub wrench_lane: usize,
    /// Lane of its joint states, when read.
    pub joint_lane: Option<usize>,
    data: Data,
    jac: Matrix6xX<f64>,
}

/// What one arm does at one tick.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmTick {
    /// Joint positions, rates, accelerations and recorded efforts (NaN where not
    /// recorded); empty when the joint states are not read.
    pub q: DVector<f64>,
    /// q̇.
    pub qd: DVector<f64>,
    /// q̈ (recorded q̇ or q differentiated, Savitzky–Golay).
    pub qdd: DVector<f64>,
    /// Recorded effort.
    pub effort: DVector<f64>,
    /// The tool link frame in world.
    pub tool: Isometry3<f64>,
    /// The sensor frame in world.
    pub sensor: Isometry3<f64>,
    /// The grasp frame e_i in world.
    pub grasp: Isometry3<f64>,
    /// The wrench the arm side exerts on the gripper at the sensor origin, world axes, bias removed.
    pub at_sensor: Wrench,
    /// The wrench the arm applies to the object, world axes, about the grasp origin.
    pub on_object: Wrench,
    /// The same in the grasp axes e_i.
    pub on_object_grasp: Wrench,
}

/// The carry at one tick.
#[derive(Debug, Clone, PartialEq)]
pub struct CarryTick {
    /// The tick.
    pub tick: Tick,
    /// The object's state (its `t` is the recording time).
    pub object: ObjectState,
    /// One per arm, scene order.
    pub arms: Vec<ArmTick>,
    /// With [`MotionSource::Kinematics`]: the largest distance (m) and angle (rad) of an
    /// arm's implied object pose from their mean (grasp slip or calibration error).
    pub spread: Option<(f64, f64)>,
}

/// The arms and topics of a recorded carry, and the state of the last tick.
pub struct RecordedCarry<'s> {
    /// The scene.
    pub scene: &'s Scene,
    /// The arms, scene order.
    pub arms: Vec<RecordedArm>,
    /// The topics to read.
    pub inputs: Vec<Input>,
    /// The motion source.
    pub motion: MotionSource,
    pose_lane: Option<usize>,
    /// Per arm, its tool pose and motion from its joint states at this tick (scratch).
    tool_motion: Vec<Option<(Isometry3<f64>, BodyMotion)>>,
    /// Per arm, the object pose and tool motion it implies (scratch).
    implied: Vec<(Isometry3<f64>, BodyMotion)>,
    /// The last tick evaluated.
    pub current: CarryTick,
}

impl<'s> RecordedCarry<'s> {
    /// Every arm of `scene` must have a robot and an `ft` table. Joint states are read
    /// when the motion comes from kinematics or `joints` is set.
    pub fn new(scene: &'s Scene, motion: MotionSource, joints: bool) -> Result<Self, RecordError> {
        let joints = joints || motion == MotionSource::Kinematics;
        let mut inputs = Vec::new();
        let mut arms = Vec::new();
        for arm in &scene.arms {
            let robot = arm.robot.as_ref();
            let Some(sensor) = robot.and_then(|r| r.ft.clone()) else {
                return Err(RecordError::Scene(format!(
                    "{}: arm {:?}: a recording needs each arm's `urdf`, `tool` and `ft` table (`ft.topic` at least)",
                    arm.location, arm.name
                )));
            };
            let rig = Rig::load(arm)?;
            let wrench_lane = inputs.len();
            inputs.push(Input {
                topic: sensor.topic.clone(),
                kind: InputKind::Wrench,
                clock: true,
            });
            let joint_lane = joints.then(|| {
                inputs.push(Input {
                    topic: sensor.joint_states.clone(),
                    kind: InputKind::Joints {
                        joints: rig.model.joints().iter().map(|j| j.name.clone()).collect(),
                        urdf: robot.map_or(String::new(), |r| r.urdf.display().to_string()),
                    },
                    clock: false,
                });
                inputs.len() - 1
            });
            arms.push(RecordedArm {
                name: arm.name.clone(),
                data: rig.model.new_data(),
                jac: Matrix6xX::zeros(rig.dof()),
                sensor,
                grasp: arm.grasp,
                bias: Wrench::default(),
                wrench_lane,
                joint_lane,
                rig,
            });
        }
        let pose_lane = match &motion {
            MotionSource::PoseTopic(topic) => Some((topic.clone(), None)),
            MotionSource::TfTopic { topic, child } => Some((topic.clone(), Some(child.clone()))),
            _ => None,
        }
        .map(|(topic, child)| {
            inputs.push(Input {
                topic,
                kind: InputKind::Pose { child },
                clock: false,
            });
            inputs.len() - 1
        });
        let start = scene
            .trajectory
            .state_at(scene.trajectory.start())
            .expect("the start is on the trajectory");
        let current = CarryTick {
            tick: Tick { stamp: 0, t: 0.0 },
            object: start,
            arms: arms
                .iter()
                .map(|a| {
                    let n = a.rig.dof();
                    ArmTick {
                        q: DVector::zeros(n),
                        qd: DVector::zeros(n),
                        qdd: DVector::zeros(n),
                        effort: DVector::from_element(n, f64::NAN),
                        tool: Isometry3::identity(),
                        sensor: Isometry3::identity(),
                        grasp: Isometry3::identity(),
                        at_sensor: Wrench::default(),
                        on_object: Wrench::default(),
                        on_object_grasp: Wrench::default(),
                    }
                })
                .collect(),
            spread: None,
        };
        Ok(RecordedCarry {
            scene,
            tool_motion: Vec::with_capacity(arms.len()),
            implied: Vec::with_capacity(arms.len()),
            arms,
            inputs,
            motion,
            pose_lane,
            current,
        })
    }

    /// Evaluates the tick; `Ok(false)` when the object's motion is not known there (a
    /// time outside the scene's trajectory).
    pub fn evaluate(&mut self, tick: Tick, values: &Resampler) -> Result<bool, RecordError> {
        let c = &mut self.current;
        c.tick = tick;
        // Joint states and the tool kinematics they give.
        let tool_motion = &mut self.tool_motion;
        tool_motion.clear();
        for (arm, out) in self.arms.iter_mut().zip(&mut c.arms) {
            let Some(lane) = arm.joint_lane else {
                tool_motion.push(None);
                continue;
            };
            let v = values.value(lane);
            let n = arm.rig.dof();
            out.q.copy_from_slice(&v[..n]);
            out.qd.copy_from_slice(&v[n..2 * n]);
            out.qdd.copy_from_slice(&v[2 * n..3 * n]);
            out.effort.copy_from_slice(&v[3 * n..4 * n]);
            tool_motion.push(Some(tool_kinematics(arm, out, tick.t)?));
        }
        // The object's motion.
        c.spread = None;
        c.object = match &self.motion {
            MotionSource::Trajectory => match self.scene.trajectory.state_at(tick.t) {
                Some(s) => s,
                None => return Ok(false),
            },
            MotionSource::Kinematics => {
                self.implied.clear();
                self.implied
                    .extend(self.arms.iter().zip(tool_motion.iter()).map(|(arm, m)| {
                        let (tool, motion) = m.expect("kinematics reads every arm's joints");
                        let object = tool * arm.rig.tool_offset * grasp_local(&arm.grasp).inverse();
                        (object, motion)
                    }));
                let (state, spread) = mean_object(tick.t, &self.implied);
                c.spread = Some(spread);
                state
            }
            MotionSource::PoseTopic(_) | MotionSource::TfTopic { .. } => {
                pose_state(tick.t, values.value(self.pose_lane.expect("a pose lane")))
            }
        };
        // Each arm's wrench on the object.
        let object_pose = c.object.pose();
        let object_motion = BodyMotion {
            point: c.object.position,
            velocity: c.object.velocity,
            acceleration: c.object.linear_acceleration,
            angular_velocity: c.object.angular_velocity,
            angular_acceleration: c.object.angular_acceleration,
        };
        for ((arm, out), own) in self.arms.iter().zip(&mut c.arms).zip(tool_motion.iter()) {
            let (tool, body) = match (&self.motion, own) {
                (MotionSource::Kinematics, Some((tool, motion))) => (*tool, *motion),
                _ => (
                    grasp_pose(&object_pose, &arm.grasp) * arm.rig.tool_offset.inverse(),
                    object_motion,
                ),
            };
            out.tool = tool;
            out.sensor = tool * arm.sensor.frame;
            out.grasp = tool * arm.rig.tool_offset;
            let reading = values.value(arm.wrench_lane);
            let local = arm_on_gripper(&arm.sensor, reading, &arm.bias);
            let rot = out.sensor.rotation.to_rotation_matrix();
            out.at_sensor = local.rotated(&rot);
            let origin = out.grasp.translation.vector;
            out.on_object = wrench_on_object(
                &arm.sensor,
                &out.sensor,
                &origin,
                &local,
                &body,
                &self.scene.gravity,
            );
            out.on_object_grasp = out
                .on_object
                .rotated(&out.grasp.rotation.to_rotation_matrix().inverse());
        }
        Ok(true)
    }
}

/// Grasp frame e_i in the object frame: origin L_i, axes R_icᵀ.
fn grasp_local(grasp: &Grasp) -> Isometry3<f64> {
    grasp_pose(&Isometry3::identity(), grasp)
}

/// The tool pose and motion from q, q̇, q̈: twist J q̇, acceleration J q̈ + J̇q̇.
fn tool_kinematics(
    arm: &mut RecordedArm,
    out: &ArmTick,
    t: f64,
) -> Result<(Isometry3<f64>, BodyMotion), RecordError> {
    let model = &arm.rig.model;
    let eval = |error| {
        RecordError::Carry(coarm_carry::CarryError::Evaluation {
            arm: arm.name.clone(),
            error: Box::new(error),
        })
    };
    let (q, qd) = (out.q.as_slice(), out.qd.as_slice());
    model
        .frame_jacobian(&mut arm.data, q, arm.rig.tool, &mut arm.jac)
        .map_err(eval)?;
    let tool = arm.data.frame_pose(arm.rig.tool).map_err(eval)?;
    let bias = model
        .frame_bias_acceleration(&mut arm.data, q, qd, arm.rig.tool)
        .map_err(eval)?;
    // J q̇ and J q̈ + J̇q̇, column by column on the fixed 6-row columns.
    let (mut twist, mut accel) = (Vector6::zeros(), bias);
    for ((column, qd_j), qdd_j) in arm.jac.column_iter().zip(qd).zip(out.qdd.iter()) {
        twist += column * *qd_j;
        accel += column * *qdd_j;
    }
    let motion = BodyMotion {
        point: tool.translation.vector,
        velocity: twist.fixed_rows::<3>(0).into(),
        acceleration: accel.fixed_rows::<3>(0).into(),
        angular_velocity: twist.fixed_rows::<3>(3).into(),
        angular_acceleration: accel.fixed_rows::<3>(3).into(),
    };
    if !(twist.iter().chain(accel.iter()).all(|x| x.is_finite())) {
        return Err(RecordError::Stick {
            t,
            error: coarm_stick::StickError::NonFinite {
                what: format!("arm {}: tool motion", arm.name),
            },
        });
    }
    Ok((tool, motion))
}

/// The object's state from the arms' implied poses and motions (each given at its tool
/// point): the mean, and the largest distance and angle of an arm from it.
fn mean_object(t: f64, implied: &[(Isometry3<f64>, BodyMotion)]) -> (ObjectState, (f64, f64)) {
    let m = implied.len() as f64;
    let position = implied
        .iter()
        .map(|(p, _)| p.translation.vector)
        .sum::<Vector3<f64>>()
        / m;
    let reference = implied[0].0.rotation;
    let sum = implied
        .iter()
        .fold(Quaternion::new(0.0, 0.0, 0.0, 0.0), |acc, (p, _)| {
            let q = p.rotation.into_inner();
            if q.dot(&reference) < 0.0 {
                acc - q
            } else {
                acc + q
            }
        });
    let orientation = UnitQuaternion::from_quaternion(sum);
    let at_com = |b: &BodyMotion| {
        let r = position - b.point;
        (
            b.velocity + b.angular_velocity.cross(&r),
            b.acceleration_at(&position),
        )
    };
    let mean = |f: &dyn Fn(&BodyMotion) -> Vector3<f64>| {
        implied.iter().map(|(_, b)| f(b)).sum::<Vector3<f64>>() / m
    };
    let state = ObjectState {
        t,
        position,
        orientation,
        velocity: mean(&|b| at_com(b).0),
        angular_velocity: mean(&|b| b.angular_velocity),
        linear_acceleration: mean(&|b| at_com(b).1),
        angular_acceleration: mean(&|b| b.angular_acceleration),
    };
    let spread = implied.iter().fold((0.0f64, 0.0f64), |(d, a), (p, _)| {
        (
            d.max((p.translation.vector - position).norm()),
            a.max(p.rotation.angle_to(&orientation)),
        )
    });
    (state, spread)
}

/// The object's state from a pose lane: position, quaternion (x y z w), their first
/// and second derivatives. ω = 2 vec(q̇ q*), ω̇ = 2 vec(q̈ q*) (q̇ q̇* is real).
fn pose_state(t: f64, v: &[f64]) -> ObjectState {
    let v3 = |k: usize| Vector3::new(v[k], v[k + 1], v[k + 2]);
    let quat = |k: usize| Quaternion::new(v[k + 3], v[k], v[k + 1], v[k + 2]);
    let q = quat(3);
    let orientation = UnitQuaternion::from_quaternion(q);
    let conj = orientation.into_inner().conjugate();
    let omega = (quat(10) * conj).imag() * 2.0;
    let alpha = (quat(17) * conj).imag() * 2.0;
    ObjectState {
        t,
        position: v3(0),
        orientation,
        velocity: v3(7),
        angular_velocity: omega,
        linear_acceleration: v3(14),
        angular_acceleration: alpha,
    }
}
