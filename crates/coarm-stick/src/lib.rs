//! The virtual-stick load distribution of Wang, Han, Qin and Shao: the wrench each arm
//! must apply to a commonly carried rigid object, in closed form (Eqs. (3)–(6)), and the
//! internal (squeeze) force read from measured grasp wrenches (Eqs. (7)–(9)).
//!
//! # Conventions
//! - SI units: m, kg, s, rad, N, N·m.
//! - The world frame is inertial; gravity is a vector in world axes, e.g. (0, 0, −9.81).
//! - The object frame e_c sits at the object's centre of mass (CoM); its orientation maps
//!   object axes into world axes (v_world = q v_c). [`ObjectMotion`] is in world axes.
//! - Grasp frame e_i is fixed to the object with its origin at L_i (object axes, from the
//!   CoM); `R_ic` maps object-axes vectors into grasp axes (v_i = R_ic v_c, so its rows are
//!   the e_i axes written in object axes).
//! - A [`Wrench`] is force first, then moment: the wrench the arm applies **to** the
//!   object, its moment about the grasp-frame origin (not about the CoM), in the axes each
//!   function names (object, grasp or world).
//! - ξ_i are load shares: ξ_i ≥ 0, Σ ξ_i = 1 ([`check_xi`]).
//!
//! # Beside the paper
//! [`allocators`] puts the virtual stick and distributions from the literature
//! (Moore–Penrose, Erhart–Hirche, Walker–Freeman–Marcus) behind one [`Allocator`]
//! interface, and the internal force of any grasp wrenches can be measured by three
//! definitions: Eqs. (8)–(9) of the paper ([`internal_force`]), the virtual linkage of
//! Williams and Khatib ([`virtual_linkage_internal`]) and Erhart and Hirche's projection
//! ([`erhart_hirche_internal`]).
//!
//! Pure math: no I/O, no robots.

#![warn(missing_docs)]

mod allocate;
pub mod allocators;
mod error;
mod internal;
mod linkage;
mod motion;
mod object;
mod wrench;

pub use allocate::{ArmWrench, WrenchParts, allocate, allocate_into, unit_totals_into};
pub use allocators::{
    Allocator, ErhartHirche, ErhartHircheInternal, MoorePenrose, StickAsGeneralisedInverse,
    VirtualStick, WalkerNonSqueezing, erhart_hirche_internal, standard_allocators,
};
pub use error::{StickError, check_xi};
pub use internal::{
    ArmInternal, InternalForce, InternalNorms, internal_force, internal_force_into,
};
pub use linkage::{
    GraspPair, LinkageInternal, LinkageNorms, grasp_pairs, virtual_linkage_internal,
    virtual_linkage_internal_into,
};
pub use motion::ObjectMotion;
pub use object::{Grasp, RigidObject};
pub use wrench::Wrench;
