//! Feasibility of a carry: every joint's torque, rate and position against its limits,
//! IK failures, nearness to singularity, along the whole trajectory.

use crate::collide::{ColliderCache, Collisions, Contact};
use crate::held::{HeldJoint, HeldLoads};
pub use crate::run::IkIssue;
use crate::singular::SingularityWatch;
use crate::xi::ArmEvidence;
use crate::{ArmSample, CarryError, Rig, Run};
use coarm_robot::{Joint, PackagePath};
use coarm_scene::Scene;

/// Joint rates below this (rad/s or m/s) are rounding noise of a joint that does not
/// move: the task's solve is exact to ~1e-16 relative, and the slowest joint motion that
/// matters is many orders above.
pub const RATE_NOISE: f64 = 1e-12;

/// Joint torques below this (N·m or N) are rounding noise of a joint that carries
/// nothing (a vertical axis under vertical loads, a wrist roll whose axis the load's line
/// of action crosses): 4e-11 at most in the shipped scenes, and the weakest drive that
/// matters is many orders above.
pub const TORQUE_NOISE: f64 = 1e-9;

/// A peak value and when it happened.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// The value.
    pub value: f64,
    /// Its time (s).
    pub t: f64,
}

impl Peak {
    /// No value yet: −∞ at no time (NaN).
    pub fn none() -> Self {
        Peak {
            value: f64::NEG_INFINITY,
            t: f64::NAN,
        }
    }

    /// Keeps the larger value; on a plateau (equal within 1e-9, relative) the first time,
    /// so that rounding noise along a plateau does not move the peak. Returns whether
    /// `value` was kept.
    pub fn keep_max(&mut self, value: f64, t: f64) -> bool {
        let larger = self.value == f64::NEG_INFINITY || value > self.value * (1.0 + 1e-9);
        if larger {
            *self = Peak { value, t };
        }
        larger
    }

    /// The value, when there is one (finite).
    pub fn finite(&self) -> Option<f64> {
        self.value.is_finite().then_some(self.value)
    }
}

/// The largest force and moment of a wrench along the trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WrenchPeaks {
    /// Largest force (N).
    pub force: Peak,
    /// Largest moment (N·m).
    pub moment: Peak,
}

impl WrenchPeaks {
    /// No values yet.
    pub fn none() -> Self {
        WrenchPeaks {
            force: Peak::none(),
            moment: Peak::none(),
        }
    }

    /// Keeps the larger force and the larger moment ([`Peak::keep_max`]).
    pub fn keep_max(&mut self, force: f64, moment: f64, t: f64) {
        self.force.keep_max(force, t);
        self.moment.keep_max(moment, t);
    }
}

/// Samples where a limit did not hold: how many, and the first one's time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Violations {
    /// Samples.
    pub count: usize,
    /// Time of the first (s), `None` when there is none.
    pub first: Option<f64>,
}

impl Violations {
    /// None yet.
    pub fn none() -> Self {
        Violations {
            count: 0,
            first: None,
        }
    }

    /// Counts a sample at time `t`.
    pub fn add(&mut self, t: f64) {
        self.count += 1;
        self.first.get_or_insert(t);
    }
}

/// One joint over the trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct JointReport {
    /// URDF joint name.
    pub name: String,
    /// Largest |τ| (N·m or N).
    pub torque: Peak,
    /// Effort limit, `None` when the URDF gives none (the joint cannot be checked).
    pub effort_limit: Option<f64>,
    /// Largest |q̇|.
    pub rate: Peak,
    /// Velocity limit, when known.
    pub velocity_limit: Option<f64>,
    /// Lowest and highest position reached.
    pub position_range: (f64, f64),
    /// Position limits.
    pub position_limits: (f64, f64),
    /// Samples where |q̇| exceeded its limit.
    pub velocity_violations: Violations,
    /// Samples where q left its limits.
    pub position_violations: Violations,
}

impl JointReport {
    /// Nothing seen yet.
    fn new(joint: &Joint) -> Self {
        JointReport {
            name: joint.name.clone(),
            torque: Peak::none(),
            effort_limit: joint.limits.effort,
            rate: Peak::none(),
            velocity_limit: joint.limits.velocity,
            position_range: (f64::INFINITY, f64::NEG_INFINITY),
            position_limits: (joint.limits.lower, joint.limits.upper),
            velocity_violations: Violations::none(),
            position_violations: Violations::none(),
        }
    }

    /// Adds the joint's position, rate and torque at time `t`.
    fn add(&mut self, q: f64, qd: f64, tau: f64, t: f64) {
        // A joint that carries nothing, or does not move, has torques or rates of rounding
        // noise: its peak is 0 at the first sample, not at whichever sample the noise was
        // largest.
        let above = |x: f64, noise: f64| if x.abs() < noise { 0.0 } else { x.abs() };
        self.torque.keep_max(above(tau, TORQUE_NOISE), t);
        let rate = above(qd, RATE_NOISE);
        self.rate.keep_max(rate, t);
        self.position_range = (self.position_range.0.min(q), self.position_range.1.max(q));
        if self.velocity_limit.is_some_and(|v| qd.abs() > v) {
            self.velocity_violations.add(t);
        }
        if q < self.position_limits.0 - 1e-9 || q > self.position_limits.1 + 1e-9 {
            self.position_violations.add(t);
        }
    }

    /// Peak |τ| / τmax, when the limit is known.
    pub fn utilisation(&self) -> Option<f64> {
        self.effort_limit.map(|l| self.torque.value / l)
    }
}

/// IK failures along the trajectory: the first ones and how many there were.
#[derive(Debug, Clone, PartialEq)]
pub struct IkFailures {
    /// The first failures, at most [`MAX_LISTED`].
    pub listed: Vec<IkIssue>,
    /// All failures.
    pub count: usize,
}

/// One arm over the trajectory.
#[derive(Debug, Clone)]
pub struct ArmReport {
    /// Arm name.
    pub name: String,
    /// Its load share.
    pub xi: f64,
    /// One per joint.
    pub joints: Vec<JointReport>,
    /// The IK failures.
    pub ik_failures: IkFailures,
    /// Smallest singular value of the task Jacobian, and when.
    pub sigma_min: Peak,
    /// Largest structural (joint-free) force and moment carried by the arm's bearings.
    pub structural: WrenchPeaks,
}

impl ArmReport {
    /// Nothing seen yet.
    fn new(rig: &Rig, xi: f64) -> Self {
        ArmReport {
            name: rig.name.clone(),
            xi,
            joints: rig.model.joints().iter().map(JointReport::new).collect(),
            ik_failures: IkFailures {
                listed: Vec::new(),
                count: 0,
            },
            sigma_min: Peak {
                value: f64::INFINITY,
                t: f64::NAN,
            },
            structural: WrenchPeaks::none(),
        }
    }

    /// Adds the arm's sample at time `t`.
    fn add(&mut self, arm: &ArmSample, t: f64) {
        for (k, j) in self.joints.iter_mut().enumerate() {
            j.add(arm.q[k], arm.qd[k], arm.tau[k], t);
        }
        if let Some(issue) = &arm.ik_failure {
            let failures = &mut self.ik_failures;
            failures.count += 1;
            if failures.listed.len() < MAX_LISTED {
                failures.listed.push(issue.clone());
            }
        }
        let carried = &arm.structural;
        self.structural
            .keep_max(carried.force.norm(), carried.moment.norm(), t);
    }
}

/// IK failures listed per arm (the rest are counted).
pub const MAX_LISTED: usize = 5;

/// The feasibility of a carry.
#[derive(Debug, Clone)]
pub struct Report {
    /// Scene name.
    pub scene: String,
    /// Samples evaluated.
    pub samples: usize,
    /// Sample step (s).
    pub dt: f64,
    /// One per arm.
    pub arms: Vec<ArmReport>,
    /// What the ξ policies can use: per arm, its torques as affine functions of ξ_i.
    pub evidence: Vec<ArmEvidence>,
    /// Overlapping bodies: links of different arms, or an arm's link and the object.
    pub collisions: Vec<Contact>,
    /// Collision geometry that is not checked (missing or unreadable meshes), as
    /// `arm link: file (why)`.
    pub unchecked_geometry: Vec<String>,
    /// Locked joints that carry an arm (not checked against their limits: the verdict is
    /// the arms' own joints), with the torque they hold.
    pub held: Vec<HeldJoint>,
    /// Why some robot's held torques are not computed.
    pub held_notes: Vec<String>,
}

impl Report {
    /// Why the carry is infeasible (empty when it is feasible).
    pub fn violations(&self) -> Vec<String> {
        let mut why = Vec::new();
        for arm in &self.arms {
            for j in &arm.joints {
                if let Some(u) = j.utilisation().filter(|u| *u > 1.0) {
                    why.push(format!(
                        "{} {}: |τ| = {:.4} exceeds its limit {:.4} ({:.0} %) at t = {} s",
                        arm.name,
                        j.name,
                        j.torque.value,
                        j.effort_limit.unwrap_or(f64::NAN),
                        100.0 * u,
                        j.torque.t
                    ));
                }
                let rates = &j.velocity_violations;
                if let Some(first) = rates.first {
                    why.push(format!(
                        "{} {}: |q̇| = {:.4} exceeds its limit {:.4} ({} samples, first at t = {first} s)",
                        arm.name, j.name, j.rate.value, j.velocity_limit.unwrap_or(f64::NAN), rates.count
                    ));
                }
                let positions = &j.position_violations;
                if let Some(first) = positions.first {
                    why.push(format!(
                        "{} {}: q leaves [{:.4}, {:.4}] ({} samples, first at t = {first} s)",
                        arm.name, j.name, j.position_limits.0, j.position_limits.1, positions.count,
                    ));
                }
            }
            let IkFailures { listed, count } = &arm.ik_failures;
            if let Some(first) = listed.first() {
                why.push(format!(
                    "{}: IK failed at {count} samples, first at t = {} s ({}, residual {:.3e} m, {:.3e} rad)",
                    arm.name, first.t, first.kind, first.position_error, first.orientation_error
                ));
            }
        }
        for c in &self.collisions {
            why.push(format!(
                "collision: {} and {} overlap at {} samples, first at t = {} s",
                c.a, c.b, c.samples, c.first
            ));
        }
        why
    }

    /// True when every checked limit holds at every sample.
    pub fn feasible(&self) -> bool {
        self.violations().is_empty()
    }

    /// Joints whose effort limit is unknown, as `arm joint`.
    pub fn unchecked(&self) -> Vec<String> {
        self.arms
            .iter()
            .flat_map(|a| {
                a.joints
                    .iter()
                    .filter(|j| j.effort_limit.is_none())
                    .map(move |j| format!("{} {}", a.name, j.name))
            })
            .collect()
    }
}

/// Evaluates the carry with shares `xi` at every `dt` and gathers the report (collision
/// meshes found through `packages`); `progress(done, total)` is called as samples complete.
///
/// The smallest singular value of each task Jacobian is watched by
/// [`SingularityWatch`], which evaluates it only at the samples that can lower the
/// minimum; collisions are tested by [`Collisions`]' broad phase first.
pub fn check(
    scene: &Scene,
    rigs: &[Rig],
    xi: &[f64],
    dt: f64,
    packages: &PackagePath,
    progress: impl FnMut(usize, usize),
) -> Result<Report, CarryError> {
    check_with(
        scene,
        rigs,
        xi,
        dt,
        packages,
        &ColliderCache::default(),
        progress,
    )
}

/// [`check`] with collision geometry taken from `colliders` when it holds it (read and
/// kept there otherwise): for many checks of the same robots, as a sweep's rows.
pub fn check_with(
    scene: &Scene,
    rigs: &[Rig],
    xi: &[f64],
    dt: f64,
    packages: &PackagePath,
    colliders: &ColliderCache,
    mut progress: impl FnMut(usize, usize),
) -> Result<Report, CarryError> {
    let total = scene.trajectory.sample_times(dt).count();
    let mut arms: Vec<ArmReport> = rigs
        .iter()
        .zip(xi)
        .map(|(rig, &xi)| ArmReport::new(rig, xi))
        .collect();
    let mut evidence: Vec<ArmEvidence> = rigs.iter().map(ArmEvidence::new).collect();
    let mut collisions = Collisions::new(scene, rigs, packages, colliders)?;
    let mut held = HeldLoads::new(scene, rigs)?;
    let mut watches = vec![SingularityWatch::default(); rigs.len()];
    let mut run = Run::new(scene, rigs, xi, dt)?;
    let mut samples = 0;
    while run.next_sample()?.is_some() {
        // The step's own kinematics: its workspaces hold every frame at the sample's q.
        let sample = run.last_sample();
        let t = sample.object.t;
        for (k, ((report, arm), rig)) in arms.iter_mut().zip(&sample.arms).zip(rigs).enumerate() {
            evidence[k].add(rig, arm);
            report.add(arm, t);
            watches[k].add(run.kinematics(k).1, &rig.ik.options().mask, t);
        }
        collisions.add(rigs, |i| run.kinematics(i).0, sample)?;
        held.add(rigs, sample, &scene.gravity)?;
        samples += 1;
        progress(samples, total);
    }
    for (report, watch) in arms.iter_mut().zip(&watches) {
        report.sigma_min = watch.min;
    }
    Ok(Report {
        scene: scene.name.clone(),
        samples,
        dt,
        arms,
        evidence,
        collisions: collisions.contacts(),
        unchecked_geometry: collisions.unchecked,
        held: held.joints,
        held_notes: held.notes,
    })
}
