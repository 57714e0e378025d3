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
//! and three pipeline evaluations at the pose of s give the coefficients: (ṡ, s̈) = (1, 0)
//! → b_r + c_r (a [`Run::step`]: IK there), then at the same joint positions
//! ([`Run::restep`]) (0, 0) → c_r and (0, 1) → a_r + c_r. The drives add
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
    /// The object's part of `a`, `b` and `c` per unit share: they hold
    /// `own + ξ_i·unit` (Eq. (3) is linear in ξ_i), so the coefficients of other shares
    /// follow without sampling again ([`LegPath::reshared`]).
    pub a_unit: Vec<f64>,
    /// See `a_unit`.
    pub b_unit: Vec<f64>,
    /// See `a_unit`.
    pub c_unit: Vec<f64>,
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
    /// The shares the coefficients hold.
    pub xi: Vec<f64>,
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

/// One arm's rigid-body torques at a state: the object's part per unit share, and the
/// whole with the sampled share.
struct Rigid {
    unit: Vec<f64>,
    tau: Vec<f64>,
    qdd: Vec<f64>,
}

/// The rigid-body torques of every arm at `state` (own − drive + ξ·unit) and q̈.
fn rigid(sample: &crate::Sample, xi: &[f64]) -> Vec<Rigid> {
    sample
        .arms
        .iter()
        .zip(xi)
        .map(|(arm, x)| Rigid {
            unit: arm.tau_unit.as_slice().to_vec(),
            tau: (0..arm.tau.len())
                .map(|j| arm.tau_own[j] - arm.tau_drive[j] + x * arm.tau_unit[j])
                .collect(),
            qdd: arm.qdd.as_slice().to_vec(),
        })
        .collect()
}

impl LegPath {
    /// The same leg with shares `xi`: only the object's part of the coefficients changes
    /// (the joint path does not depend on ξ).
    pub fn reshared(&self, xi: &[f64]) -> LegPath {
        let mut leg = self.clone();
        for ((arm, f), t) in leg.arms.iter_mut().zip(&self.xi).zip(xi) {
            let d = t - f;
            for (v, u) in [
                (&mut arm.a, &arm.a_unit),
                (&mut arm.b, &arm.b_unit),
                (&mut arm.c, &arm.c_unit),
            ] {
                v.iter_mut().zip(u).for_each(|(v, u)| *v += d * u);
            }
        }
        leg.xi = xi.to_vec();
        leg
    }

    /// The leg on every `stride`-th grid point (its last point always kept).
    pub fn coarse(&self, stride: usize) -> LegPath {
        let points = self.s.len();
        let stride = stride.max(1);
        let mut keep: Vec<usize> = (0..points).step_by(stride).collect();
        if keep.last() != Some(&(points - 1)) {
            keep.push(points - 1);
        }
        let pick = |v: &[f64]| -> Vec<f64> {
            let n = v.len() / points;
            keep.iter()
                .flat_map(|&k| v[k * n..(k + 1) * n].iter().copied())
                .collect()
        };
        LegPath {
            s: keep.iter().map(|&k| self.s[k]).collect(),
            end_speeds: self.end_speeds,
            nominal: self.nominal,
            xi: self.xi.clone(),
            arms: self
                .arms
                .iter()
                .map(|a| ArmPath {
                    a: pick(&a.a),
                    b: pick(&a.b),
                    c: pick(&a.c),
                    a_unit: pick(&a.a_unit),
                    b_unit: pick(&a.b_unit),
                    c_unit: pick(&a.c_unit),
                    viscous: pick(&a.viscous),
                    coulomb: pick(&a.coulomb),
                    friction: pick(&a.friction),
                    dq: pick(&a.dq),
                    ddq: pick(&a.ddq),
                    q: pick(&a.q),
                })
                .collect(),
        }
    }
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
        // The IK seed of the next point is then predicted from this step's q, q′ and q″
        // (q̇ and q̈ at ṡ = 1); the two states at rest on the path re-use its pose.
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
        let b = rigid(sample, xi);
        let c = rigid(run.restep(&leg.state(s, 0.0, 0.0))?, xi);
        let a = rigid(run.restep(&leg.state(s, 0.0, 1.0))?, xi);
        // The step's own sample stays the run's last one through the re-evaluations.
        let moved = run.last_sample();
        for (i, rig) in rigs.iter().enumerate() {
            let (out, q) = (&mut arms[i], &moved.arms[i].q);
            for (j, drive) in rig.model.drives().iter().enumerate() {
                let (dq, ddq) = (a[i].qdd[j], b[i].qdd[j]);
                out.a.push(a[i].tau[j] - c[i].tau[j] + drive.armature * dq);
                out.b.push(b[i].tau[j] - c[i].tau[j] + drive.armature * ddq);
                out.a_unit.push(a[i].unit[j] - c[i].unit[j]);
                out.b_unit.push(b[i].unit[j] - c[i].unit[j]);
                out.c_unit.push(c[i].unit[j]);
                let coulomb = drive.friction * sliding_direction(dq, ddq);
                out.c.push(c[i].tau[j] + coulomb);
                out.coulomb.push(coulomb);
                out.friction.push(drive.friction);
                out.viscous.push(drive.damping * dq);
                out.dq.push(dq);
                out.ddq.push(ddq);
                out.q.push(q[j]);
            }
        }
    }
    Ok(LegPath {
        s: grid,
        end_speeds: leg.end_speeds(),
        nominal: leg.nominal_duration(),
        xi: xi.to_vec(),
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
