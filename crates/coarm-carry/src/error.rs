//! Why a carry cannot be evaluated.

use coarm_robot::{IkFailure, RobotError};
use coarm_scene::Location;
use coarm_stick::StickError;
use std::fmt;

/// Which arm a problem is about, and where its table stands in the scene.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmRef {
    /// Arm name.
    pub arm: String,
    /// Its `[[arm]]` table.
    pub at: Location,
}

impl ArmRef {
    /// A boxed reference to an arm (errors stay small).
    pub fn new(arm: &str, at: &Location) -> Box<ArmRef> {
        Box::new(ArmRef {
            arm: arm.to_string(),
            at: at.clone(),
        })
    }
}

impl fmt::Display for ArmRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: arm \"{}\"", self.at, self.arm)
    }
}

/// A problem with the scene's arms, or a grasp motion an arm cannot follow.
#[derive(Debug, thiserror::Error)]
pub enum CarryError {
    /// The arm names no URDF.
    #[error("{0}: expected `urdf` and `tool` (the robot that holds this grasp), found none")]
    NoRobot(Box<ArmRef>),
    /// The URDF could not be loaded.
    #[error("{arm}: {urdf}: {error}")]
    Robot {
        /// The arm.
        arm: Box<ArmRef>,
        /// The URDF path.
        urdf: String,
        /// What the robot loader said.
        #[source]
        error: Box<RobotError>,
    },
    /// A `drives` entry names a joint the arm does not move.
    #[error("{arm}: drives: {error}")]
    Drives {
        /// The arm.
        arm: Box<ArmRef>,
        /// What the robot said.
        #[source]
        error: Box<RobotError>,
    },
    /// The tool link is not a link of the URDF.
    #[error("{arm}: tool.link: expected a link of {urdf} ({links}), found \"{link}\"")]
    ToolLink {
        /// The arm.
        arm: Box<ArmRef>,
        /// The URDF path.
        urdf: String,
        /// The link asked for.
        link: String,
        /// The links there are.
        links: String,
    },
    /// `q0` has the wrong length.
    #[error("{arm}: q0: expected {expected} joint positions, found {found}")]
    Q0Length {
        /// The arm.
        arm: Box<ArmRef>,
        /// The arm's number of joints.
        expected: usize,
        /// Entries in `q0`.
        found: usize,
    },
    /// The arm cannot reach its grasp.
    #[error("{arm} cannot reach its grasp at t = {t} s: {failure}")]
    Unreachable {
        /// The arm.
        arm: Box<ArmRef>,
        /// Time (s).
        t: f64,
        /// What the IK solver found.
        #[source]
        failure: Box<IkFailure>,
    },
    /// The arm's joints cannot produce the grasp frame's pose or motion (too few joints).
    #[error("{arm} cannot follow its grasp at t = {t} s: {what} (residual {residual:.3e})")]
    CannotFollow {
        /// The arm.
        arm: Box<ArmRef>,
        /// Time (s).
        t: f64,
        /// Which part: orientation, velocity or acceleration.
        what: &'static str,
        /// Size of the part it cannot produce (rad, m/s and rad/s, m/s² and rad/s²).
        residual: f64,
    },
    /// The allocation rejected its inputs.
    #[error("{0}")]
    Stick(#[from] StickError),
    /// A sample step that is not a positive, finite number of seconds.
    #[error("--dt {dt}: expected a positive step (s)")]
    SampleStep {
        /// The step asked for (s).
        dt: f64,
    },
    /// [`crate::Run::restep`] asked for a pose other than the last step's (a bug in the
    /// caller).
    #[error("t = {t} s: a re-evaluation at the last step's pose was asked for another pose")]
    NotAtLastPose {
        /// Time of the state asked for (s).
        t: f64,
    },
    /// A robot evaluation failed (a bug or inconsistent dimensions).
    #[error("arm \"{arm}\": {error}")]
    Evaluation {
        /// Arm name.
        arm: String,
        /// What the robot crate said.
        #[source]
        error: Box<RobotError>,
    },
}
