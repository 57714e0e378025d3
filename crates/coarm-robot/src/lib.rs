//! Arm models from URDF: forward kinematics, frame Jacobians, bias accelerations J̇q̇,
//! inverse dynamics (RNEA) with a wrench at a frame, gravity torques, mass matrix (CRBA),
//! joint drives (armature, friction), inverse kinematics and collision geometry.
//!
//! Conventions, for every function of the crate:
//! - SI units: m, kg, s, rad, N, N m.
//! - Everything is in world axes, the base placement ([`Model::with_base`]) included.
//! - Jacobians are 6 × n, linear rows first, for the velocity of the frame origin.
//! - A wrench is (force, moment), force first, moment about the frame origin; it is the
//!   wrench the robot applies to its environment, so τ = ID(q, q̇, q̈) + Jᵀ w.
//! - Joint vectors are `&[f64]` of length [`Model::dof`] in the order of [`Model::joints`]
//!   (pass a `DVector` with `.as_slice()`).
//!
//! A [`Model`] is immutable; a [`Data`] from [`Model::new_data`] holds every buffer, so
//! evaluations allocate nothing. Bad input (a malformed URDF, a wrong length, a foreign
//! `Data`) is a [`RobotError`] naming what was wrong, never a panic. ARCHITECTURE.md at the
//! repository root places this crate among the others.
//!
//! Modules: `model` (the public types and the rigid bodies), `urdf` (reading a URDF into
//! a model), `mimic` (coupled joints), `data` (the workspace), `kinematics`, `dynamics`,
//! `drives` (armature and friction of the joints' motors), `ik`, `collision`, `mesh` (mesh
//! files: `package://` resolution, STL/OBJ/COLLADA hulls) and `geometry` (rotation and
//! inertia helpers).

#![warn(missing_docs)]

mod checks;
mod closed_form;
mod collision;
mod data;
mod drives;
mod dynamics;
mod error;
mod geometry;
mod ik;
mod ik_solver;
mod inertia;
mod kinematics;
mod mesh;
mod mimic;
mod model;
mod reduce;
mod subproblems;
mod urdf;
mod xml_filter;

pub use collision::{
    BodySpheres, Collider, CollisionShape, Sphere, UncheckedGeometry, parry_pose, rigid_with,
    shapes_intersect, shapes_overlap,
};
pub use data::Data;
pub use drives::{DRAKE_NAMESPACE, Drive, REST_ACCELERATION, REST_RATE, sliding_direction};
pub use error::RobotError;
pub use geometry::rotation_log;
pub use ik::{IkFailure, IkFailureKind, IkOptions, IkSolution};
pub use ik_solver::{IkReached, IkSolver};
pub use mesh::{
    MeshError, PACKAGE_PATH_ENV, PACKAGE_SEARCH_DEPTH, PackagePath, ROS_PACKAGE_PATH_ENV, file_url,
    mesh_hull, mesh_vertices, resolve_mesh,
};
pub use model::{FrameId, Joint, JointKind, Limits, MimicJoint, Model, ModelWarning};
pub use nalgebra;
pub use parry3d_f64;
pub use reduce::{ChainSpec, LockedJoint};
