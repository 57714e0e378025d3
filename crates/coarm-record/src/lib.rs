//! A recorded carry: a ROS 2 bag in MCAP (rosbag2's default storage) with each wrist
//! force/torque sensor's `geometry_msgs/msg/WrenchStamped`, each arm's
//! `sensor_msgs/msg/JointState` and perhaps the object's pose, read in one streaming
//! pass on one common clock; the readings moved from the sensors to the grasps with the
//! grippers' weight, inertia and bias removed; the internal force of Eqs. (8)–(9) and
//! each arm's deviation from the virtual-stick allocation of Eqs. (4)–(6); the joint
//! torques the recorded motion and wrenches needed, against the joints' limits.
//!
//! Conventions:
//! - **Sensor sign** (`[[arm]].ft.measures`): `"gripper-on-arm"` (default) reads the
//!   wrench the gripper side exerts on the arm side — a gripper hanging still reads its
//!   weight, pointing down; `"arm-on-gripper"` reads the reverse. Torque about the
//!   sensor origin, sensor axes, bias included (removed here).
//! - **Rigid grasps**: sensor, gripper and grasp move with the object, so the gripper's
//!   inertial wrench uses the object's motion; with the motion from the arms' kinematics
//!   each arm's own tool pose and motion are used instead.
//! - **Time**: every topic is placed by its `header.stamp` (or the MCAP log time); the
//!   clock ticks at the union of the wrench topics' stamps or at a fixed rate; recording
//!   time 0 (the scene trajectory's t = 0, the `bias_from` interval's origin) is the
//!   stamp of the first message read unless given.
//! - **Derivatives**: q̇ as recorded (else differentiated), q̈ and pose derivatives by a
//!   Savitzky–Golay fit on the recorded stamps ([`smooth`]; 15 samples, order 3 by default).

#![warn(missing_docs)]

pub mod carry;
pub mod cdr_read;
pub mod cli;
pub mod clock;
mod error;
pub mod internal;
pub mod output;
pub mod pipeline;
pub mod replay;
pub mod ros;
pub mod sensor;
pub mod smooth;
pub mod source;

pub use error::{LogTime, RecordError};
