//! The search: a grid over each arm's reachable annulus (rings × bearings × yaws),
//! every candidate evaluated on all cores, the best few refined by a compass (pattern)
//! search in (x, y, yaw); then, when the arms interact, rounds of coordinate descent —
//! each arm moved in turn with the others fixed — on the whole carry.
//!
//! Why one arm at a time first: at fixed shares ξ an arm's joint motion, torques,
//! singular values, joint positions and contact with the object depend on its own base
//! alone (its grasp wrench is that of its own virtual stick, Eqs. (3)–(6)), so the
//! problem separates and each arm is searched alone, cheaply. Two things couple the
//! arms: collisions between arms, and a policy that derives ξ from every arm's torques
//! (`capacity`, `max-margin`). Only then are the coordinate-descent rounds run, on the
//! whole carry.

use crate::PlaceError;
use crate::assess::Assessment;
use crate::pose::BasePose;
use crate::problem::Problem;
use rayon::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Rings across the annulus.
pub const RINGS: usize = 5;
/// Bearings around the grasp.
pub const BEARINGS: usize = 12;
/// Base yaws per position, relative to facing the grasp: 0, ±90°, 180°.
pub const YAWS: [f64; 4] = [0.0, FRAC_PI_2, PI, -FRAC_PI_2];
/// Grid candidates refined per arm (besides the scene's own pose).
pub const REFINED: usize = 3;
/// Coordinate-descent rounds at most.
pub const ROUNDS: usize = 2;

/// The compass search's first and smallest steps: metres in x and y, radians in yaw.
const FIRST_STEP: (f64, f64) = (0.08, 12.0 * PI / 180.0);
const LAST_STEP: (f64, f64) = (0.005, 0.5 * PI / 180.0);
/// Polls at most per refinement.
const MAX_POLLS: usize = 30;

/// A pose and how good it is.
pub type Scored = (BasePose, Assessment);

/// One arm searched alone: its refined poses, best first.
#[derive(Debug, Clone)]
pub struct ArmSearch {
    /// The arm (index into the scene's arms).
    pub arm: usize,
    /// Refined local optima, best first (distinct poses).
    pub optima: Vec<Scored>,
}

/// The grid of candidate bases of arm i: on rings across the annulus its kinematics reach
/// at the grasp's height, at every bearing around the grasp, each at four yaws.
pub fn grid(problem: &Problem, i: usize) -> Result<Vec<BasePose>, PlaceError> {
    let start = problem.start[i];
    let grasp = problem.grasp_at_start(i);
    let height = grasp.z - start.z;
    let ws = &problem.workspaces[i];
    let (lo, hi) = ws.annulus(height).ok_or_else(|| {
        let (below, above) = ws.heights();
        PlaceError::OutOfReach {
            arm: problem.scene().arms[i].name.clone(),
            why: format!(
                "its grasp is {height:.3} m above its base, and its kinematics reach {below:.3} .. {above:.3} m"
            ),
        }
    })?;
    let mut poses = Vec::with_capacity(RINGS * BEARINGS * YAWS.len());
    for r in 0..RINGS {
        let rho = lo + (hi - lo) * (r as f64 + 0.5) / RINGS as f64;
        for b in 0..BEARINGS {
            let phi = TAU * b as f64 / BEARINGS as f64;
            let (x, y) = (grasp.x - rho * phi.cos(), grasp.y - rho * phi.sin());
            for dyaw in YAWS {
                let pose = BasePose {
                    x,
                    y,
                    yaw: crate::pose::wrap(phi + dyaw),
                    ..start
                };
                if problem.allowed(&pose) {
                    poses.push(pose);
                }
            }
        }
    }
    Ok(poses)
}

/// Arm i searched alone: the grid evaluated in parallel, the best [`REFINED`] distinct
/// candidates and the scene's own pose refined. Fails when no candidate reaches.
pub fn search_arm(problem: &Problem, i: usize) -> Result<ArmSearch, PlaceError> {
    let dt = problem.search_dt;
    let mut scored: Vec<Scored> = grid(problem, i)?
        .into_par_iter()
        .map(|p| (p, problem.assess_arm(i, &p, dt)))
        .collect();
    rank(&mut scored, None);
    let mut starts = distinct(&scored, REFINED, 0.1, 20f64.to_radians());
    let own = problem.start[i];
    if problem.allowed(&own) {
        starts.push((own, problem.assess_arm(i, &own, dt)));
    }
    starts.retain(|s| s.1.shortfall.is_finite());
    if starts.is_empty() {
        return Err(PlaceError::OutOfReach {
            arm: problem.scene().arms[i].name.clone(),
            why: format!(
                "none of {} base poses around its grasp (reach {:.3} m) lets it hold the grasp along the whole trajectory; the closest: {}",
                scored.len(),
                problem.workspaces[i].reach(),
                scored
                    .first()
                    .map_or("(none allowed by --keep-out)".into(), |s| s
                        .1
                        .why
                        .join("; "))
            ),
        });
    }
    let eval = |p: &BasePose| problem.assess_arm(i, p, dt);
    let mut optima: Vec<Scored> = starts
        .into_par_iter()
        .map(|s| refine(&|p| problem.allowed(p), s, &eval, None))
        .collect();
    rank(&mut optima, None);
    let optima = distinct(&optima, optima.len(), 0.03, 5f64.to_radians());
    Ok(ArmSearch { arm: i, optima })
}

/// Best first (see [`Assessment::rank_key`]).
fn rank(scored: &mut [Scored], arm: Option<usize>) {
    scored.sort_by(|a, b| a.1.rank(&b.1, arm));
}

/// The first `n` of a ranked list that are at least `metres` or `radians` apart from
/// every one kept before them.
fn distinct(ranked: &[Scored], n: usize, metres: f64, radians: f64) -> Vec<Scored> {
    let mut kept: Vec<Scored> = Vec::new();
    for s in ranked {
        if kept.len() == n {
            break;
        }
        let far = kept.iter().all(|k| {
            let (d, a) = k.0.distance(&s.0);
            d >= metres || a >= radians
        });
        if far {
            kept.push(s.clone());
        }
    }
    kept
}

/// A compass search from `start`: the six neighbours ±step in x, y and yaw polled in
/// parallel; the best one that improves is taken, else the steps are halved, until they
/// are below 5 mm and 0.5° (or after 30 polls).
pub fn refine(
    allowed: &(dyn Fn(&BasePose) -> bool + Sync),
    start: Scored,
    eval: &(dyn Fn(&BasePose) -> Assessment + Sync),
    arm: Option<usize>,
) -> Scored {
    let (mut step, mut turn) = FIRST_STEP;
    let mut best = start;
    for _ in 0..MAX_POLLS {
        if step < LAST_STEP.0 && turn < LAST_STEP.1 {
            break;
        }
        let moves = [
            (step, 0.0, 0.0),
            (-step, 0.0, 0.0),
            (0.0, step, 0.0),
            (0.0, -step, 0.0),
            (0.0, 0.0, turn),
            (0.0, 0.0, -turn),
        ];
        let mut polled: Vec<Scored> = moves
            .par_iter()
            .map(|&(dx, dy, dyaw)| best.0.moved(dx, dy, dyaw))
            .filter(|p| allowed(p))
            .map(|p| {
                let a = eval(&p);
                (p, a)
            })
            .collect();
        rank(&mut polled, arm);
        match polled.into_iter().next() {
            Some(p) if p.1.better_than(&best.1, arm) => best = p,
            _ => {
                step /= 2.0;
                turn /= 2.0;
            }
        }
    }
    best
}

/// Rounds of coordinate descent on the whole carry: each movable arm in turn tries its
/// alternatives from the separate search, then refines, with the others fixed; stops
/// after a round in which no arm moved, or after [`ROUNDS`].
pub fn descend(
    problem: &Problem,
    poses: &mut [BasePose],
    alone: &[ArmSearch],
) -> (Assessment, usize) {
    let dt = problem.search_dt;
    let mut current = problem.assess_all(poses, dt);
    let mut rounds = 0;
    for _ in 0..ROUNDS {
        rounds += 1;
        let mut moved = false;
        for search in alone {
            let i = search.arm;
            let with = |p: &BasePose| {
                let mut all = poses.to_vec();
                all[i] = *p;
                problem.assess_all(&all, dt)
            };
            let mut tries: Vec<Scored> = search
                .optima
                .par_iter()
                .filter(|o| o.0 != poses[i])
                .map(|o| (o.0, with(&o.0)))
                .collect();
            tries.push((poses[i], current.clone()));
            rank(&mut tries, Some(i));
            let first = tries.swap_remove(0);
            let (pose, found) = refine(&|p| problem.allowed(p), first, &with, Some(i));
            if found.better_than(&current, Some(i)) {
                poses[i] = pose;
                current = found;
                moved = true;
            }
        }
        if !moved {
            break;
        }
    }
    (current, rounds)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A smooth objective with its maximum at (0.3, −0.2, 40°): margin = 1 − 100·distance².
    fn bowl(p: &BasePose) -> Assessment {
        let d2 = (p.x - 0.3).powi(2)
            + (p.y + 0.2).powi(2)
            + crate::pose::wrap(p.yaw - 40f64.to_radians()).powi(2);
        Assessment {
            shortfall: 0.0,
            margin: 1.0 - 100.0 * d2,
            own: vec![1.0 - 100.0 * d2],
            xi: vec![1.0],
            why: Vec::new(),
            collisions: 0,
            clearance: 0.5,
        }
    }

    #[test]
    fn the_compass_search_finds_the_top_of_a_bowl_to_its_last_step() {
        let start = BasePose {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            yaw: 0.0,
            roll: 0.0,
            pitch: 0.0,
        };
        let (p, a) = refine(&|_| true, (start, bowl(&start)), &bowl, None);
        assert!(
            (p.x - 0.3).abs() < LAST_STEP.0 && (p.y + 0.2).abs() < LAST_STEP.0,
            "{p:?}"
        );
        assert!((p.yaw - 40f64.to_radians()).abs() < LAST_STEP.1, "{p:?}");
        assert!(a.margin > 1.0 - 1e-2);
    }

    #[test]
    fn the_compass_search_stays_out_of_forbidden_ground() {
        // The top is at x = 0.3; x > 0.1 is forbidden: the search stops at the border.
        let start = BasePose {
            x: -0.5,
            y: -0.2,
            z: 0.0,
            yaw: 40f64.to_radians(),
            roll: 0.0,
            pitch: 0.0,
        };
        let (p, _) = refine(&|p| p.x <= 0.1, (start, bowl(&start)), &bowl, None);
        assert!(p.x <= 0.1 && p.x > 0.1 - 2.0 * LAST_STEP.0, "{p:?}");
    }

    #[test]
    fn distinct_keeps_poses_apart() {
        let at = |x: f64| {
            (
                BasePose {
                    x,
                    y: 0.0,
                    z: 0.0,
                    yaw: 0.0,
                    roll: 0.0,
                    pitch: 0.0,
                },
                bowl(&BasePose {
                    x,
                    y: 0.0,
                    z: 0.0,
                    yaw: 0.0,
                    roll: 0.0,
                    pitch: 0.0,
                }),
            )
        };
        let kept = distinct(
            &[at(0.0), at(0.05), at(0.2), at(0.25), at(0.5)],
            3,
            0.1,
            1.0,
        );
        let xs: Vec<f64> = kept.iter().map(|k| k.0.x).collect();
        assert_eq!(xs, [0.0, 0.2, 0.5]);
    }
}
