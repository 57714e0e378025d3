//! The carry along its geometric path: every joint torque in the form time-optimal path
//! parameterisation works on.
//!
//! On a leg X(s) ([`coarm_scene::PathLeg`]) the object moving with ṡ, s̈ has velocity
//! X′ṡ and acceleration X′s̈ + X″ṡ². Each arm follows it through the pipeline's own IK
//! and differential kinematics ([`Run::step`]): J q̇ = V gives q̇ = q′ṡ and
//! J q̈ = A − J̇q̇ gives q̈ = q′s̈ + q″ṡ² (J̇q̇ is quadratic in q̇), so q′ is the pipeline's q̈
//! for the state (ṡ = 0, s̈ = 1) and q″ its q̈ for (ṡ = 1, s̈ = 0) — analytic path
//! derivatives, no finite differences (the tests compare them with finite differences of
//! the IK positions). The rigid-body torque ID(q, q̇, q̈) + ξ·Jᵀw is
//! M q̈ + C(q, q̇)q̇ + g + ξ·Jᵀw with w linear in the object's (a, ω̇) and in ω×Iω ∝ ṡ², hence
//!
//! `τ_rigid = a_r(s)·s̈ + b_r(s)·ṡ² + c_r(s)`,
//!
//! and three pipeline steps at the pose of s give the coefficients: (0, 0) → c_r,
//! (ṡ, s̈) = (0, 1) → a_r + c_r, (1, 0) → b_r + c_r. The drives add
//! armature·(q′s̈ + q″ṡ²) (into a and b), friction·s(q′, q″) (the sliding direction for
//! ṡ > 0, into c; at a point where the path is at rest it is that of q′s̈, which braking
//! reverses, so there [`super::topp`] takes friction either way) and damping·q′·ṡ, kept apart as `viscous` (`τ = … + viscous·ṡ`: not of
//! the TOPP form, see [`super::topp`]).

use crate::{CarryError, Rig, Run};
use coarm_robot::sliding_direction;
use coarm_scene::trajectory::REST_SPEED;
use coarm_scene::{PathLeg, Scene};

/// One arm's coefficients along one leg, `points × joints` values each, point by point.
#[derive(Debug, Clone, Default)]
pub struct ArmPath {
    /// Coefficient of s̈ (rigid body and armature).
    pub a: Vec<f64>,
    /// Coefficient of ṡ² (rigid body and armature).
    pub b: Vec<f64>,
    /// The rest: gravity, the object's static load, Coulomb friction.
    pub c: Vec<f64>,
    /// Viscous friction per unit ṡ, damping·q′.
    pub viscous: Vec<f64>,
    /// The Coulomb part of `c`, friction·s(q′, q″).
    pub coulomb: Vec<f64>,
    /// The Coulomb friction level, friction (where the path is at rest the sliding
    /// direction is that of q̈ = q′s̈, either way).
    pub friction: Vec<f64>,
    /// q′ = dq/ds.
    pub dq: Vec<f64>,
    /// q″ = d²q/ds².
    pub ddq: Vec<f64>,
    /// q at each point.
    pub q: Vec<f64>,
}

/// The carry along one leg of its path.
#[derive(Debug, Clone)]
pub struct LegPath {
    /// Grid of s.
    pub s: Vec<f64>,
    /// ṡ at the start and end (the nominal timing's).
    pub end_speeds: (f64, f64),
    /// The leg's nominal duration (s).
    pub nominal: f64,
    /// One per arm.
    pub arms: Vec<ArmPath>,
}

/// Why the path admits no time-optimal timing.
#[derive(thiserror::Error, Debug)]
pub enum PathIssue {
    /// The pipeline failed.
    #[error(transparent)]
    Carry(#[from] CarryError),
    /// IK did not reach a grasp on the path.
    #[error("{arm} cannot reach its grasp at path position s = {s} of leg {leg}")]
    Unreachable {
        /// Arm name.
        arm: String,
        /// Leg index.
        leg: usize,
        /// Path position.
        s: f64,
    },
    /// The object stops inside a leg: its parameter does not advance along the path.
    #[error(
        "the object is at rest at t = {s} s inside the trajectory: a path that stops mid-leg has no time-optimal timing along it (give it as waypoints, one leg per stop)"
    )]
    Stops {
        /// Path position (the nominal time).
        s: f64,
    },
}

/// The rigid-body torques of every arm at `state` (own − drive + ξ·unit), q̇ and q̈.
fn rigid(sample: &crate::Sample, xi: &[f64]) -> Vec<(Vec<f64>, Vec<f64>, Vec<f64>)> {
    sample
        .arms
        .iter()
        .zip(xi)
        .map(|(arm, x)| {
            let tau = (0..arm.tau.len())
                .map(|j| arm.tau_own[j] - arm.tau_drive[j] + x * arm.tau_unit[j])
                .collect();
            (tau, arm.qd.as_slice().to_vec(), arm.qdd.as_slice().to_vec())
        })
        .collect()
}

/// Samples leg `index` of the scene's path on `points` evenly spaced values of s with
/// shares `xi`.
pub fn sample_leg(
    scene: &Scene,
    rigs: &[Rig],
    xi: &[f64],
    leg: &PathLeg,
    index: usize,
    points: usize,
) -> Result<LegPath, PathIssue> {
    let (s0, s1) = leg.range();
    let points = points.max(2);
    let grid: Vec<f64> = (0..points)
        .map(|k| s0 + (s1 - s0) * k as f64 / (points - 1) as f64)
        .collect();
    let mut arms = vec![ArmPath::default(); rigs.len()];
    let mut run = Run::new(scene, rigs, xi, scene.dt)?;
    for (k, &s) in grid.iter().enumerate() {
        let moving = leg.state(s, 1.0, 0.0);
        if k > 0
            && k + 1 < points
            && moving.velocity.norm() <= REST_SPEED
            && moving.angular_velocity.norm() <= REST_SPEED
        {
            return Err(PathIssue::Stops { s });
        }
        let c = rigid(run.step(&leg.state(s, 0.0, 0.0))?, xi);
        let a = rigid(run.step(&leg.state(s, 0.0, 1.0))?, xi);
        // Last: the IK seed of the next point is then q + q′Δs + ½q″Δs².
        let sample = run.step(&moving)?;
        if let Some(arm) = sample
            .arms
            .iter()
            .zip(rigs)
            .find(|(a, _)| a.ik_failure.is_some())
        {
            return Err(PathIssue::Unreachable {
                arm: arm.1.name.clone(),
                leg: index,
                s,
            });
        }
        let q: Vec<Vec<f64>> = sample
            .arms
            .iter()
            .map(|a| a.q.as_slice().to_vec())
            .collect();
        let b = rigid(sample, xi);
        for (i, rig) in rigs.iter().enumerate() {
            let out = &mut arms[i];
            for (j, drive) in rig.model.drives().iter().enumerate() {
                let (dq, ddq) = (a[i].2[j], b[i].2[j]);
                out.a.push(a[i].0[j] - c[i].0[j] + drive.armature * dq);
                out.b.push(b[i].0[j] - c[i].0[j] + drive.armature * ddq);
                let coulomb = drive.friction * sliding_direction(dq, ddq);
                out.c.push(c[i].0[j] + coulomb);
                out.coulomb.push(coulomb);
                out.friction.push(drive.friction);
                out.viscous.push(drive.damping * dq);
                out.dq.push(dq);
                out.ddq.push(ddq);
                out.q.push(q[i][j]);
            }
        }
    }
    Ok(LegPath {
        s: grid,
        end_speeds: leg.end_speeds(),
        nominal: leg.nominal_duration(),
        arms,
    })
}

/// Every leg of the scene's path sampled on a grid as fine as the time step: leg i gets
/// `⌈T_i/dt⌉ + 1` points (T_i its nominal duration); `None` for a hold (a waypoint
/// repeated: the object does not move).
pub fn sample_path(
    scene: &Scene,
    rigs: &[Rig],
    xi: &[f64],
    dt: f64,
) -> Result<Vec<Option<LegPath>>, PathIssue> {
    scene
        .trajectory
        .legs()
        .iter()
        .enumerate()
        .map(|(i, leg)| {
            if !leg.moves() {
                return Ok(None);
            }
            let points = (leg.nominal_duration() / dt).ceil() as usize + 1;
            sample_leg(scene, rigs, xi, leg, i, points).map(Some)
        })
        .collect()
}
