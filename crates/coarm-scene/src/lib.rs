//! The coarm scene file: what is carried, by which arms, how they hold it, and how it
//! moves. Parsing validates everything and reports each problem with its file, line,
//! column and key.

#![warn(missing_docs)]

mod build;
mod diagnostic;
mod ft;
pub mod measured;
mod raw;
pub mod trajectory;

pub use diagnostic::{Diagnostic, SceneErrors};

pub use trajectory::{
    Knot, ObjectState, PathLeg, Segment, Timing, Trajectory, TrajectoryError, Waypoint,
};

use coarm_stick::{Grasp, RigidObject};
use diagnostic::Reporter;
use nalgebra::{Isometry3, Matrix3, Rotation3, Unit, Vector3};
use std::path::{Path, PathBuf};

/// Gravity when the scene gives none (m/s², world axes).
pub const DEFAULT_GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];
/// Sample step when the trajectory gives none (s).
pub const DEFAULT_DT: f64 = 0.01;
/// Trapezoidal timing's default ramp fraction.
pub const DEFAULT_RAMP: f64 = 0.25;

/// A validated scene.
#[derive(Debug, Clone)]
pub struct Scene {
    /// The scene's name (the `name` key, or the file stem).
    pub name: String,
    /// Gravity (m/s², world axes).
    pub gravity: Vector3<f64>,
    /// The carried object's mass and inertia about its CoM.
    pub object: RigidObject,
    /// The object's box size (m, object axes) when the scene gives one.
    pub object_box: Option<Vector3<f64>>,
    /// How the load shares ξ_i are chosen.
    pub xi: XiPolicy,
    /// The arms, in file order.
    pub arms: Vec<Arm>,
    /// The object's motion.
    pub trajectory: Trajectory,
    /// Sample step (s).
    pub dt: f64,
}

/// How the load shares ξ_i (Eq. (3)) are chosen.
#[derive(Debug, Clone, PartialEq)]
pub enum XiPolicy {
    /// As written in the scene, in arm order (valid: ≥ 0, summing to 1).
    Given(Vec<f64>),
    /// 1/m each.
    Equal,
    /// Proportional to each arm's load capacity along the trajectory.
    Capacity,
    /// The constant shares that minimise the largest joint-torque utilisation.
    MaxMargin,
}

/// Where something stands in a scene file, for messages about it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// The scene file.
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}:{}", self.file, self.line, self.column)
    }
}

/// One arm of the scene.
#[derive(Debug, Clone)]
pub struct Arm {
    /// The arm's name, unique in the scene.
    pub name: String,
    /// Where its `[[arm]]` table starts.
    pub location: Location,
    /// Its grasp frame on the object (L_i, R_ic).
    pub grasp: Grasp,
    /// `Some` when the grasp is a frictional point contact rather than rigid.
    pub contact: Option<GraspContact>,
    /// The robot that holds the grasp, when the scene names one.
    pub robot: Option<ArmRobot>,
}

/// A grasp that is a frictional point contact at the grasp origin (`grasp.contact`).
///
/// The arm can only push: its force f on the object has f · n ≥ 0 along the normal n
/// and a tangential part |f − (f · n) n| ≤ μ (f · n) (Coulomb's cone); a point contact
/// transmits no moment. Only allocators that honour contacts (coarm-carry's optimal
/// allocator) use it; the closed-form allocators treat every grasp as rigid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GraspContact {
    /// Friction coefficient μ ≥ 0.
    pub mu: f64,
    /// Unit contact normal in grasp axes e_i, pointing into the object.
    pub normal: Unit<Vector3<f64>>,
}

/// Where an arm's robot stands and how it holds its grasp.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmRobot {
    /// The URDF file (resolved against the scene file's folder).
    pub urdf: PathBuf,
    /// Pose of the URDF root link in world.
    pub base: Isometry3<f64>,
    /// The URDF link the grasp frame is fixed to.
    pub tool_link: String,
    /// Pose of the grasp frame e_i in the tool link's frame.
    pub tool_offset: Isometry3<f64>,
    /// Initial guess for inverse kinematics, when given.
    pub q0: Option<Vec<f64>>,
    /// First link of the arm (default: the URDF's root link); `base` places it.
    pub root: Option<String>,
    /// Values of locked joints (default 0); every joint off the path root → tool is locked.
    pub locked: std::collections::BTreeMap<String, f64>,
    /// Joints on the path root → tool that are locked too.
    pub lock: Vec<String>,
    /// Drive data overriding the URDF's, by joint name (`[[arm]].drives`).
    pub drives: std::collections::BTreeMap<String, DriveOverride>,
    /// The wrist force/torque sensor of a recorded carry (`[[arm]].ft`), when given.
    pub ft: Option<ForceTorqueSensor>,
}

/// A joint's drive values given in the scene (`[[arm]].drives.<joint>`); `None` keeps the
/// URDF's value. Each given value is finite and ≥ 0.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DriveOverride {
    /// Reflected rotor inertia I_m·G² (kg·m² or kg).
    pub armature: Option<f64>,
    /// Viscous friction coefficient (N·m·s/rad or N·s/m).
    pub damping: Option<f64>,
    /// Coulomb friction level (N·m or N).
    pub friction: Option<f64>,
}

/// A wrist force/torque sensor (`[[arm]].ft`): where it sits on the tool link, what
/// hangs between it and the grasp, its bias and its sign convention.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceTorqueSensor {
    /// Where the `ft` table stands.
    pub location: Location,
    /// Its `geometry_msgs/msg/WrenchStamped` topic.
    pub topic: String,
    /// The arm's `sensor_msgs/msg/JointState` topic.
    pub joint_states: String,
    /// Pose of the sensor frame in the tool link's frame.
    pub frame: Isometry3<f64>,
    /// Mass between the sensor and the grasp (kg).
    pub mass: f64,
    /// Its centre of mass, sensor axes (m).
    pub com: Vector3<f64>,
    /// Its inertia about that centre of mass, sensor axes (kg·m²).
    pub inertia: Matrix3<f64>,
    /// The bias to remove from each reading.
    pub bias: SensorBias,
    /// What a reading is.
    pub measures: SensorSign,
}

/// A force/torque sensor's bias (sensor axes, torque about the sensor origin).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SensorBias {
    /// As given (zero when the scene gives none).
    Given {
        /// Force, N.
        force: Vector3<f64>,
        /// Torque, N·m.
        torque: Vector3<f64>,
    },
    /// Estimated from a rest interval [from, to] (s of recording time) in which the
    /// gripper holds nothing and stands still.
    RestInterval {
        /// Start, s.
        from: f64,
        /// End, s.
        to: f64,
    },
}

/// What a force/torque sensor's reading is: which side's wrench on which.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SensorSign {
    /// The wrench the gripper side exerts on the arm side: a gripper hanging still
    /// reads its own weight, pointing down (`measures = "gripper-on-arm"`, the default).
    #[default]
    GripperOnArm,
    /// The wrench the arm side exerts on the gripper side (`"arm-on-gripper"`).
    ArmOnGripper,
}

impl Scene {
    /// Reads and validates a scene file: every problem found is reported, located.
    ///
    /// ```
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/wang1997_board.toml");
    /// let scene = coarm_scene::Scene::load(std::path::Path::new(path)).unwrap();
    /// // The paper's example: three arms holding a 4.6 kg board, shares 0.2, 0.5, 0.3.
    /// assert_eq!(scene.arms.len(), 3);
    /// assert_eq!(scene.object.mass(), 4.6);
    /// assert_eq!(scene.fixed_xi(), Some(vec![0.2, 0.5, 0.3]));
    /// ```
    pub fn load(path: &Path) -> Result<Scene, SceneErrors> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| {
            SceneErrors(vec![Diagnostic {
                file: file.clone(),
                line: 0,
                column: 0,
                key: "(file)".into(),
                expected: "a readable TOML scene file".into(),
                found: e.to_string(),
            }])
        })?;
        Scene::from_toml(&text, path)
    }

    /// Validates scene text as if it had been read from `path`: the path names it in
    /// messages, its folder is where relative URDF paths start, and its stem is the
    /// scene's name when the text has no `name` key (the text need not be the file's).
    pub fn from_toml(text: &str, path: &Path) -> Result<Scene, SceneErrors> {
        let stem = path
            .file_stem()
            .map_or_else(|| "scene".into(), |s| s.to_string_lossy().into_owned());
        Scene::parse(text, &path.display().to_string(), &stem)
    }

    /// Validates scene text; `file` names it in messages (and its folder is where URDF
    /// paths start), `default_name` is used when the scene has no `name` key.
    pub fn parse(text: &str, file: &str, default_name: &str) -> Result<Scene, SceneErrors> {
        let mut r = Reporter::new(file, text);
        let raw: raw::RawScene = match toml::from_str(text) {
            Ok(raw) => raw,
            Err(e) => {
                let span = e.span().unwrap_or(0..0);
                let key = diagnostic::key_at(text, span.start);
                r.report(span, key, "", e.message().trim().to_string());
                return Err(r.finish().unwrap_err());
            }
        };
        let folder = Path::new(file).parent().unwrap_or(Path::new(""));
        let scene = build::scene(raw, &mut r, default_name, folder);
        r.finish()?;
        Ok(scene.expect("a scene that failed to build reported why"))
    }

    /// The load shares when the scene fixes them (`Given`, `Equal`); `None` when they
    /// must be derived from the arms' torque limits.
    pub fn fixed_xi(&self) -> Option<Vec<f64>> {
        match &self.xi {
            XiPolicy::Given(xi) => Some(xi.clone()),
            XiPolicy::Equal => Some(vec![1.0 / self.arms.len() as f64; self.arms.len()]),
            XiPolicy::Capacity | XiPolicy::MaxMargin => None,
        }
    }

    /// The grasps, in arm order.
    pub fn grasps(&self) -> Vec<Grasp> {
        self.arms.iter().map(|a| a.grasp).collect()
    }
}

/// The JSON Schema of the scene format, for editors. Draft 7: the newest draft that the
/// TOML language servers (taplo, Even Better TOML) read; definitions under `definitions`.
pub fn json_schema() -> String {
    let schema = schemars::generate::SchemaSettings::draft07()
        .into_generator()
        .into_root_schema_for::<raw::RawScene>();
    serde_json::to_string_pretty(&schema).expect("a schema serialises") + "\n"
}

/// R_ic for a grasp frame whose orientation in the object frame is
/// Rz(yaw)·Ry(pitch)·Rx(roll): R_ic maps object-frame vectors into e_i, so it is the
/// transpose of that orientation: its rows are the e_i axes written in the object frame.
pub fn grasp_rpy_to_r_ic(rpy: Vector3<f64>) -> Matrix3<f64> {
    Rotation3::from_euler_angles(rpy.x, rpy.y, rpy.z)
        .matrix()
        .transpose()
}
