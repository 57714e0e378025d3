//! Why a placement or a new scene cannot be made (exit code 2 of `coarm place` and
//! `coarm new`).

use coarm_carry::CarryError;
use coarm_scene::SceneErrors;

/// Bad input to `place` or `new`, each naming what is wrong.
#[derive(Debug, thiserror::Error)]
pub enum PlaceError {
    /// The scene file is not a valid scene.
    #[error("{0}")]
    Scene(#[from] SceneErrors),
    /// An arm's robot cannot be loaded (URDF, tool link, `q0`).
    #[error("{0}")]
    Carry(#[from] CarryError),
    /// `--arm NAME` names no arm of the scene.
    #[error("--arm {name}: expected an arm of the scene ({arms}), found \"{name}\"")]
    UnknownArm {
        /// The name given.
        name: String,
        /// The scene's arms.
        arms: String,
    },
    /// An option with a value it cannot take.
    #[error("{option}: expected {expected}, found {found}")]
    Option {
        /// The option.
        option: &'static str,
        /// What it should hold.
        expected: String,
        /// What it holds.
        found: String,
    },
    /// No base pose lets the arm hold its grasp along the whole trajectory.
    #[error("arm \"{arm}\" cannot reach its grasp from anywhere: {why}")]
    OutOfReach {
        /// The arm.
        arm: String,
        /// Why.
        why: String,
    },
    /// The scene text cannot be edited (not TOML, or no such arm table).
    #[error("{file}: {message}")]
    Edit {
        /// The scene file.
        file: String,
        /// What is wrong.
        message: String,
    },
    /// A `coarm new` argument that is not what it must be.
    #[error("{option} {value}: expected {expected}")]
    Argument {
        /// The option (`--object`, `--arm`, `--grasp`, …).
        option: &'static str,
        /// The value given.
        value: String,
        /// What it should be.
        expected: String,
    },
    /// A URDF named by `--arm` that cannot be loaded, or has no such tool link.
    #[error("--arm {arm}: {urdf}: {message}")]
    Robot {
        /// The arm.
        arm: String,
        /// The URDF path.
        urdf: String,
        /// What is wrong.
        message: String,
    },
}
