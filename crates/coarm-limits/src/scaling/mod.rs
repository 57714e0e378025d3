//! Closed forms on sampled trajectories: the heaviest object of the same shape
//! ([`heaviest_fixed`], [`heaviest_best`]) and the fastest uniform time scaling
//! ([`fastest_scaling`]; with the shares chosen too, [`fastest_scaling_best_shares`] by
//! a bracketing search with an exact test of the shares). All rest on one fact: the sampled joint torques are affine in
//! one scalar, so each joint and sample admits an interval of it and the answer is the
//! intersection ([`AffineTorques::range`]).

mod affine;
mod best_shares;
mod duration;
mod error;
mod payload;
mod speed;

pub use affine::{AffineTorques, ScaleRange, TorqueBinding};
pub use best_shares::{BestScaling, SharedTorques, fastest_scaling_best_shares};
pub use duration::{JointRates, ScalingLimit, TimeScaling, fastest_scaling};
pub use error::ScalingError;
pub use payload::{BestShares, FixedShares, heaviest_best, heaviest_fixed};
pub use speed::{SpeedInterval, SpeedSet, SpeedTorques, below};
