//! Where to put the arms: each arm's base pose (x, y and yaw, on the floor or at its
//! mounting height) that maximises the carry's torque margin along the whole trajectory
//! while every joint stays inside its position limits with a margin, no body collides
//! and every task Jacobian keeps a stated smallest singular value — searched over the
//! annulus each arm's kinematics reach, on all cores, refined locally ([`search`]); and
//! new scenes written from URDFs with every base placed ([`author`]).
//!
//! Every evaluation is coarm-carry's `check` (the pipeline and report of `coarm check`).

#![warn(missing_docs)]

pub mod assess;
pub mod author;
mod edit;
mod error;
pub mod pose;
pub mod problem;
pub mod reach;
pub mod search;

pub use assess::{Assessment, Requirements};
pub use edit::{move_urdfs, write_bases};
pub use error::PlaceError;
pub use pose::BasePose;
pub use problem::Problem;

use rayon::prelude::*;

/// A placement found.
#[derive(Debug, Clone)]
pub struct Placement {
    /// Every arm's base, scene order (rounded as the file writes it).
    pub poses: Vec<BasePose>,
    /// The carry at those bases, checked at the scene's sample step.
    pub result: Assessment,
    /// The carry at the bases the search started from (the scene's, on the floor when
    /// one is given), checked the same way.
    pub start: Assessment,
    /// The search found nothing better than the starting bases, which are kept.
    pub kept_start: bool,
    /// Per arm placed: the runner-up.
    pub runners_up: Vec<RunnerUp>,
    /// Base poses evaluated (each a `check` of one arm or of the whole carry).
    pub evaluated: usize,
    /// Coordinate-descent rounds run on the whole carry (0 when the arms did not interact).
    pub rounds: usize,
}

/// The second-best distinct pose found for an arm, with the others at their best.
#[derive(Debug, Clone)]
pub struct RunnerUp {
    /// The arm (index into the scene's arms).
    pub arm: usize,
    /// Its pose and the carry with it, checked at the scene's step; `None` when the
    /// search found a single local optimum.
    pub pose: Option<(BasePose, Assessment)>,
}

/// Places the problem's movable arms (see the crate's documentation and [`search`]).
pub fn place(problem: &Problem) -> Result<Placement, PlaceError> {
    let alone: Vec<search::ArmSearch> = problem
        .movable
        .par_iter()
        .map(|&i| search::search_arm(problem, i))
        .collect::<Result<_, _>>()?;
    let mut poses = problem.start.clone();
    for s in &alone {
        poses[s.arm] = s.optima[0].0;
    }
    let interacting = problem.shares_couple() || {
        let together = problem.assess_all(&poses, problem.search_dt);
        together.collisions > 0 || !together.shortfall.is_finite()
    };
    let rounds = if interacting {
        search::descend(problem, &mut poses, &alone).1
    } else {
        0
    };
    let dt = problem.scene().dt;
    let poses: Vec<BasePose> = poses.iter().map(BasePose::rounded).collect();
    let (result, start) = rayon::join(
        || problem.assess_all(&poses, dt),
        || problem.assess_all(&problem.start, dt),
    );
    let kept_start = start.better_than(&result, None);
    let (poses, result) = if kept_start {
        (problem.start.clone(), start.clone())
    } else {
        (poses, result)
    };
    let runners_up = alone
        .par_iter()
        .map(|s| RunnerUp {
            arm: s.arm,
            pose: s
                .optima
                .iter()
                .find(|o| o.0.rounded() != poses[s.arm])
                .map(|o| {
                    let mut other = poses.clone();
                    other[s.arm] = o.0.rounded();
                    (other[s.arm], problem.assess_all(&other, dt))
                }),
        })
        .collect();
    Ok(Placement {
        poses,
        result,
        start,
        kept_start,
        runners_up,
        evaluated: problem.evaluated(),
        rounds,
    })
}
