//! The scene file as written: serde structures that keep every value's span. The JSON
//! Schema of `coarm schema` is derived from these same structures.

#![allow(non_snake_case)] // `L` and `R` are the paper's names for the grasp offset and rotation.

use schemars::JsonSchema;
use serde::Deserialize;
use toml::Spanned;

pub(crate) type Vec3 = Spanned<[f64; 3]>;
pub(crate) type Mat3 = Spanned<[[f64; 3]; 3]>;
pub(crate) type Quat = Spanned<[f64; 4]>;

/// A coarm scene: an object carried by several arms along a trajectory. SI units.
#[derive(Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(title = "coarm scene")]
pub(crate) struct RawScene {
    /// The scene's name (default: the file name).
    #[schemars(with = "Option<String>")]
    pub name: Option<Spanned<String>>,
    /// Gravity, m/s², world axes (default [0, 0, -9.81]).
    #[schemars(with = "Option<[f64; 3]>")]
    pub gravity: Option<Vec3>,
    /// Load shares: "equal", "capacity", "max-margin", or one number per arm (or `xi` in each [[arm]]).
    #[schemars(with = "Option<XiSchema>")]
    pub xi: Option<Spanned<toml::Value>>,
    /// The carried rigid object.
    #[schemars(with = "RawObject")]
    pub object: Spanned<RawObject>,
    /// The arms, one table each.
    #[serde(rename = "arm")]
    #[schemars(with = "Vec<RawArm>")]
    pub arms: Spanned<Vec<Spanned<RawArm>>>,
    /// How the object moves.
    #[schemars(with = "RawTrajectory")]
    pub trajectory: Spanned<RawTrajectory>,
}

/// A load-share policy or explicit shares.
#[derive(JsonSchema)]
#[serde(untagged)]
#[allow(dead_code)] // schema only
pub(crate) enum XiSchema {
    /// A policy.
    Policy(XiPolicyName),
    /// ξ_i per arm, in arm order, ≥ 0, summing to 1.
    Values(Vec<f64>),
}

/// The ξ policies.
#[derive(JsonSchema)]
#[serde(rename_all = "kebab-case")]
#[allow(dead_code)] // schema only
pub(crate) enum XiPolicyName {
    /// 1/m each.
    Equal,
    /// Proportional to each arm's load capacity along the trajectory.
    Capacity,
    /// The constant shares that minimise the largest joint-torque utilisation.
    MaxMargin,
}

/// The carried object.
#[derive(Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawObject {
    /// Mass, kg.
    #[schemars(with = "f64")]
    pub mass: Spanned<f64>,
    /// Inertia about the CoM, object axes, kg·m² (rows); default: that of `box`.
    #[schemars(with = "Option<[[f64; 3]; 3]>")]
    pub inertia: Option<Mat3>,
    /// Box size, m, object axes (drawing, collisions, and the inertia when none is given).
    #[serde(rename = "box")]
    #[schemars(with = "Option<[f64; 3]>")]
    pub box_size: Option<Vec3>,
    /// Pose of the object frame (at the CoM) in world at the start (segment trajectories).
    pub pose: Option<RawPose>,
}

/// A pose: position, and one of rpy (rad), rpy_deg or quat (x, y, z, w); Rz·Ry·Rx.
#[derive(Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawPose {
    /// Position, m.
    #[schemars(with = "Option<[f64; 3]>")]
    pub xyz: Option<Vec3>,
    /// Roll, pitch, yaw, rad.
    #[schemars(with = "Option<[f64; 3]>")]
    pub rpy: Option<Vec3>,
    /// Roll, pitch, yaw, degrees.
    #[schemars(with = "Option<[f64; 3]>")]
    pub rpy_deg: Option<Vec3>,
    /// Unit quaternion (x, y, z, w).
    #[schemars(with = "Option<[f64; 4]>")]
    pub quat: Option<Quat>,
}

/// One arm.
#[derive(Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawArm {
    /// Unique name.
    #[schemars(with = "String")]
    pub name: Spanned<String>,
    /// Load share ξ_i (when the top-level `xi` is not set).
    #[schemars(with = "Option<f64>")]
    pub xi: Option<Spanned<f64>>,
    /// The grasp frame e_i on the object.
    #[schemars(with = "RawGrasp")]
    pub grasp: Spanned<RawGrasp>,
    /// The arm's URDF, relative to the scene file.
    #[schemars(with = "Option<String>")]
    pub urdf: Option<Spanned<String>>,
    /// Pose of the URDF root link in world.
    pub base: Option<RawPose>,
    /// The URDF link the grasp frame is fixed to, and the grasp frame's pose in it.
    #[schemars(with = "Option<RawTool>")]
    pub tool: Option<Spanned<RawTool>>,
    /// Initial guess of the joint positions for inverse kinematics (rad, m).
    #[schemars(with = "Option<Vec<f64>>")]
    pub q0: Option<Spanned<Vec<f64>>>,
    /// First link of the arm (default: the URDF's root link); `base` places it.
    #[schemars(with = "Option<String>")]
    pub root: Option<Spanned<String>>,
    /// Values of locked joints (rad, m; default 0, clamped into limits): every joint off
    /// the path root → tool is locked.
    #[schemars(with = "Option<std::collections::BTreeMap<String, f64>>")]
    pub locked: Option<Spanned<std::collections::BTreeMap<String, f64>>>,
    /// Joints on the path root → tool that are locked too.
    #[schemars(with = "Option<Vec<String>>")]
    pub lock: Option<Spanned<Vec<String>>>,
    /// The wrist force/torque sensor of a recorded carry (needs `urdf` and `tool`).
    #[schemars(with = "Option<RawFt>")]
    pub ft: Option<Spanned<RawFt>>,
    /// Drive data per joint name, overriding the URDF's (each field given replaces the
    /// URDF's value; the others stay).
    #[schemars(with = "Option<std::collections::BTreeMap<String, RawDrive>>")]
    pub drives: Option<Spanned<std::collections::BTreeMap<String, RawDrive>>>,
}

/// One joint's drive, joint side, SI units (rotational: kg·m², N·m·s/rad, N·m; prismatic:
/// kg, N·s/m, N), in the names MuJoCo and Pinocchio use.
#[derive(Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawDrive {
    /// Reflected rotor inertia I_m·G².
    pub armature: Option<f64>,
    /// Viscous friction coefficient (torque damping·q̇).
    pub damping: Option<f64>,
    /// Coulomb friction level (torque opposing the sliding).
    pub friction: Option<f64>,
}

/// A wrist force/torque sensor: its topic, where it sits on the tool link, what hangs
/// between it and the grasp, and its bias.
#[derive(Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawFt {
    /// The `geometry_msgs/msg/WrenchStamped` topic of the sensor.
    #[schemars(with = "String")]
    pub topic: Spanned<String>,
    /// The arm's `sensor_msgs/msg/JointState` topic (default `/<arm>/joint_states`).
    #[schemars(with = "Option<String>")]
    pub joint_states: Option<Spanned<String>>,
    /// Pose of the sensor frame in the tool link's frame (default: the link frame).
    pub frame: Option<RawPose>,
    /// Mass of what hangs between the sensor and the grasp (gripper, flange), kg (default 0).
    #[schemars(with = "Option<f64>")]
    pub mass: Option<Spanned<f64>>,
    /// Its centre of mass, sensor axes, m (default the sensor origin).
    #[schemars(with = "Option<[f64; 3]>")]
    pub com: Option<Vec3>,
    /// Its inertia about that centre of mass, sensor axes, kg·m² (default zero: a point mass).
    #[schemars(with = "Option<[[f64; 3]; 3]>")]
    pub inertia: Option<Mat3>,
    /// The sensor's bias, sensor axes: subtracted from every reading.
    #[schemars(with = "Option<RawBias>")]
    pub bias: Option<Spanned<RawBias>>,
    /// Or a rest interval [t0, t1] (s of recording time) in which the gripper holds
    /// nothing and stands still: the bias is the mean reading less the gripper's weight.
    #[schemars(with = "Option<[f64; 2]>")]
    pub bias_from: Option<Spanned<[f64; 2]>>,
    /// What the reading is: "gripper-on-arm" (default; the wrench the gripper side
    /// exerts on the arm side) or "arm-on-gripper" (the reverse).
    #[schemars(with = "Option<SensorSignName>")]
    pub measures: Option<Spanned<String>>,
}

/// A sensor bias, sensor axes.
#[derive(Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawBias {
    /// Force, N (default zero).
    #[schemars(with = "Option<[f64; 3]>")]
    pub force: Option<Vec3>,
    /// Torque about the sensor origin, N·m (default zero).
    #[schemars(with = "Option<[f64; 3]>")]
    pub torque: Option<Vec3>,
}

/// What a force/torque reading is.
#[derive(JsonSchema)]
#[serde(rename_all = "kebab-case")]
#[allow(dead_code)] // schema only
pub(crate) enum SensorSignName {
    /// The wrench the gripper side exerts on the arm side (a hanging gripper reads its weight, downwards).
    GripperOnArm,
    /// The wrench the arm side exerts on the gripper side.
    ArmOnGripper,
}

/// The grasp frame e_i on the object: L_i and one of R (R_ic), rpy or rpy_deg.
#[derive(Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawGrasp {
    /// L_i: from the CoM to the grasp origin, object axes, m.
    #[schemars(with = "[f64; 3]")]
    pub L: Vec3,
    /// R_ic: maps object-frame vectors into e_i; its rows are the e_i axes.
    #[schemars(with = "Option<[[f64; 3]; 3]>")]
    pub R: Option<Mat3>,
    /// Orientation of e_i in the object frame (Rz·Ry·Rx), rad.
    #[schemars(with = "Option<[f64; 3]>")]
    pub rpy: Option<Vec3>,
    /// The same in degrees.
    #[schemars(with = "Option<[f64; 3]>")]
    pub rpy_deg: Option<Vec3>,
    /// A frictional point contact at the grasp origin instead of a rigid grasp (default: rigid).
    #[schemars(with = "Option<RawContact>")]
    pub contact: Option<Spanned<RawContact>>,
}

/// A frictional point contact: the arm only pushes along `normal`, within the friction cone, and applies no moment.
#[derive(Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawContact {
    /// Coulomb friction coefficient μ ≥ 0: tangential force ≤ μ · normal force.
    #[schemars(with = "f64")]
    pub mu: Spanned<f64>,
    /// Contact normal, grasp axes, pointing into the object (need not be unit length).
    #[schemars(with = "[f64; 3]")]
    pub normal: Vec3,
}

/// The tool link and the grasp frame's pose in it (default: the link frame itself).
#[derive(Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawTool {
    /// A link of the arm's URDF.
    #[schemars(with = "String")]
    pub link: Spanned<String>,
    /// Grasp-frame origin in the link frame, m.
    #[schemars(with = "Option<[f64; 3]>")]
    pub xyz: Option<Vec3>,
    /// Grasp-frame orientation in the link frame, rad.
    #[schemars(with = "Option<[f64; 3]>")]
    pub rpy: Option<Vec3>,
    /// The same in degrees.
    #[schemars(with = "Option<[f64; 3]>")]
    pub rpy_deg: Option<Vec3>,
    /// The same as a unit quaternion (x, y, z, w).
    #[schemars(with = "Option<[f64; 4]>")]
    pub quat: Option<Quat>,
}

/// The object's motion: acceleration `segments` or pose `waypoints`.
#[derive(Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawTrajectory {
    /// Sample step, s (default 0.01).
    #[schemars(with = "Option<f64>")]
    pub dt: Option<Spanned<f64>>,
    /// CoM velocity at the start, m/s, world (segments only).
    #[schemars(with = "Option<[f64; 3]>")]
    pub initial_velocity: Option<Vec3>,
    /// Angular velocity at the start, rad/s, world (segments only).
    #[schemars(with = "Option<[f64; 3]>")]
    pub initial_angular_velocity: Option<Vec3>,
    /// Contiguous intervals of constant acceleration (the paper's form).
    #[schemars(with = "Option<Vec<RawSegment>>")]
    pub segments: Option<Spanned<Vec<Spanned<RawSegment>>>>,
    /// Object poses at increasing times; the object rests at each.
    #[schemars(with = "Option<Vec<RawWaypoint>>")]
    pub waypoints: Option<Spanned<Vec<Spanned<RawWaypoint>>>>,
    /// Timing between waypoints: "quintic" (default) or "trapezoidal".
    #[schemars(with = "Option<TimingName>")]
    pub timing: Option<Spanned<String>>,
    /// Trapezoidal timing: fraction of each leg spent accelerating (and braking), (0, 0.5].
    #[schemars(with = "Option<f64>")]
    pub ramp: Option<Spanned<f64>>,
    /// A new timing of the same path (written by `coarm retime`): one table per moving
    /// leg of the path that `segments` or `waypoints` describe, in order (a repeated
    /// waypoint is a hold and takes no time). The path keeps its geometry: waypoint leg k
    /// is the straight line and fixed-axis turn X(s), s ∈ [0, 1] the fraction of the way;
    /// a segment trajectory is one leg, s its own time. The times of `waypoints` and
    /// `segments` then only parameterise the path.
    #[schemars(with = "Option<Vec<RawTimingTable>>")]
    pub retimed: Option<Spanned<Vec<Spanned<RawTimingTable>>>>,
}

/// One leg's timing s(t): knots `[t, s, ṡ]` at increasing t, s̈ constant between two
/// knots (so s_{k+1} = s_k + ½(ṡ_k + ṡ_{k+1})·(t_{k+1} − t_k), checked to 1e-9), s from
/// the leg's start to its end, ṡ ≥ 0 and 0 where the leg starts or ends at rest; each
/// table starts when the previous one ends.
#[derive(Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawTimingTable {
    /// `[t (s), s, ṡ (1/s)]` per knot.
    #[schemars(with = "Vec<[f64; 3]>")]
    pub knots: Spanned<Vec<[f64; 3]>>,
}

/// Waypoint timing laws.
#[derive(JsonSchema)]
#[serde(rename_all = "lowercase")]
#[allow(dead_code)] // schema only
pub(crate) enum TimingName {
    /// s(u) = 10u³ − 15u⁴ + 6u⁵: zero velocity and acceleration at each waypoint.
    Quintic,
    /// Constant acceleration, cruise, constant braking.
    Trapezoidal,
}

/// An interval [from, to) of constant accelerations, world axes.
#[derive(Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSegment {
    /// Start, s.
    #[schemars(with = "f64")]
    pub from: Spanned<f64>,
    /// End, s.
    #[schemars(with = "f64")]
    pub to: Spanned<f64>,
    /// CoM acceleration, m/s².
    #[schemars(with = "Option<[f64; 3]>")]
    pub linear: Option<Vec3>,
    /// Angular acceleration, rad/s².
    #[schemars(with = "Option<[f64; 3]>")]
    pub angular: Option<Vec3>,
}

/// The object's pose (CoM frame in world) at time t.
#[derive(Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawWaypoint {
    /// Time, s.
    #[schemars(with = "f64")]
    pub t: Spanned<f64>,
    /// Position, m.
    #[schemars(with = "Option<[f64; 3]>")]
    pub xyz: Option<Vec3>,
    /// Roll, pitch, yaw, rad.
    #[schemars(with = "Option<[f64; 3]>")]
    pub rpy: Option<Vec3>,
    /// Roll, pitch, yaw, degrees.
    #[schemars(with = "Option<[f64; 3]>")]
    pub rpy_deg: Option<Vec3>,
    /// Unit quaternion (x, y, z, w).
    #[schemars(with = "Option<[f64; 4]>")]
    pub quat: Option<Quat>,
}
