//! How heavy, how fast: the carry pipeline's samples fed to `coarm-limits`.
//!
//! [`Sampled::gather`] runs the carry once at the nominal motion and once with the object
//! held still at every sampled pose. For arm i at every sample it keeps
//! * `own` = ID(q, q̇, q̈) and `unit` = Jᵀ w_unit (the whole object's load, ξ_i = 1): the
//!   torques `own + ξ_i·k·unit` of an object of mass k·M and inertia k·I
//!   ([`Sampled::heaviest_fixed`], [`Sampled::heaviest_best`]);
//! * `own_static` = ID(q, 0, 0) and `unit_static` = Jᵀ w_unit of the object at rest (gravity
//!   only): what stays when the motion is slowed.
//!
//! Running the motion κ times slower multiplies q̇ by v = 1/κ; q̈ = J⁺(A_grasp − J̇q̇) has
//! A_grasp ∝ v² and J̇q̇ ∝ q̇² ∝ v², the Coriolis terms of ID are ∝ q̇² and the object's
//! dynamic wrench (M·a, Iω̇ + ω×Iω) ∝ v². The drives add armature·q̈ (∝ v²),
//! damping·q̇ (∝ v) and friction·s(q̇, q̈) (s = sign q̇, or sign q̈ at rest: unchanged by
//! a positive factor). So every torque is exactly
//!
//! `τ(v) = (A + C) + D·v + B·v²`,
//!
//! `A = own_static + ξ·unit_static` (the object held still at the same pose), `C` the
//! Coulomb part and `D` the viscous part of the drive torque at the nominal speed, and
//! `B = τ − A − C − D` ([`Sampled::speed_torques`]; `coarm_limits::scaling::SpeedTorques`
//! solves `|τ(v)| ≤ τmax` as two quadratics in v). The tests compare this with the
//! pipeline run on [`coarm_scene::Trajectory::slowed`], drives included. The payload
//! limits are exact with drives too: drive torques do not depend on the object, so they
//! sit in `own` and the torques stay affine in the mass factor.

use crate::{CarryError, Rig, Run};
use coarm_limits::Bound;
use coarm_limits::scaling::{
    AffineTorques, BestScaling, BestShares, FixedShares, JointRates, ScalingError, ScalingLimit,
    SharedTorques, SpeedTorques, TimeScaling, TorqueBinding, fastest_scaling,
    fastest_scaling_best_shares, heaviest_best, heaviest_fixed,
};
use coarm_robot::sliding_direction;
use coarm_scene::{ObjectState, Scene};
use nalgebra::Vector3;

/// Relative tolerance of the search for the fastest scaling with the best shares.
pub const BEST_SCALING_TOLERANCE: f64 = 1e-10;

/// One arm's torques and rates along the trajectory, `samples × joints` each, sample by
/// sample. Joints without an effort (velocity) limit have limit 0 and zero torques
/// (rates) here: they bound nothing.
#[derive(Debug, Clone)]
pub struct ArmSeries {
    /// Arm name.
    pub name: String,
    /// Joint names.
    pub joints: Vec<String>,
    /// Effort limit per joint (0: unknown, unchecked).
    pub effort: Vec<f64>,
    /// Velocity limit per joint (0: unknown, unchecked).
    pub velocity: Vec<f64>,
    /// ID(q, q̇, q̈) at the nominal motion.
    pub own: Vec<f64>,
    /// Jᵀ w_unit at the nominal motion.
    pub unit: Vec<f64>,
    /// ID(q, 0, 0).
    pub own_static: Vec<f64>,
    /// Jᵀ w_unit of the object at rest.
    pub unit_static: Vec<f64>,
    /// q̇ at the nominal motion.
    pub rate: Vec<f64>,
    /// The drives' Coulomb friction, friction·s(q̇, q̈), at the nominal motion (part of
    /// `own`; it does not change with a uniform time scaling).
    pub coulomb: Vec<f64>,
    /// The drives' viscous friction, damping·q̇, at the nominal motion (part of `own`;
    /// ∝ 1/κ under a time scaling by κ).
    pub viscous: Vec<f64>,
}

/// The carry sampled for its limits.
#[derive(Debug, Clone)]
pub struct Sampled {
    /// Sample times (s).
    pub times: Vec<f64>,
    /// The shares the samples were taken with.
    pub xi: Vec<f64>,
    /// One per arm.
    pub arms: Vec<ArmSeries>,
}

/// Where a limit binds, by name.
#[derive(Debug, Clone, PartialEq)]
pub struct Binding {
    /// Arm name.
    pub arm: String,
    /// Joint name.
    pub joint: String,
    /// Time (s) on the nominal trajectory.
    pub t: f64,
    /// What reaches its limit.
    pub kind: BindingKind,
}

/// The quantity at its limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BindingKind {
    /// The joint torque at +τmax (`Upper`) or −τmax (`Lower`).
    Torque(Bound),
    /// The joint rate at its limit.
    Rate,
}

/// The object at the pose of `s`, at rest.
fn at_rest(s: &ObjectState) -> ObjectState {
    ObjectState {
        velocity: Vector3::zeros(),
        angular_velocity: Vector3::zeros(),
        linear_acceleration: Vector3::zeros(),
        angular_acceleration: Vector3::zeros(),
        ..*s
    }
}

impl Sampled {
    /// Runs the carry with shares `xi` every `dt`, and again with the object at rest at
    /// each sampled pose.
    pub fn gather(scene: &Scene, rigs: &[Rig], xi: &[f64], dt: f64) -> Result<Self, CarryError> {
        let mut arms: Vec<ArmSeries> = rigs
            .iter()
            .map(|r| {
                let joints = r.model.joints();
                ArmSeries {
                    name: r.name.clone(),
                    joints: joints.iter().map(|j| j.name.clone()).collect(),
                    effort: joints
                        .iter()
                        .map(|j| j.limits.effort.unwrap_or(0.0))
                        .collect(),
                    velocity: joints
                        .iter()
                        .map(|j| j.limits.velocity.unwrap_or(0.0))
                        .collect(),
                    own: Vec::new(),
                    unit: Vec::new(),
                    own_static: Vec::new(),
                    unit_static: Vec::new(),
                    rate: Vec::new(),
                    coulomb: Vec::new(),
                    viscous: Vec::new(),
                }
            })
            .collect();
        let mut times = Vec::new();
        let mut run = Run::new(scene, rigs, xi, dt)?;
        while let Some(sample) = run.next_sample()? {
            times.push(sample.object.t);
            let rest = at_rest(&sample.object);
            for ((series, arm), rig) in arms.iter_mut().zip(&sample.arms).zip(rigs) {
                let checked =
                    |limit: &[f64], k: usize, v: f64| if limit[k] > 0.0 { v } else { 0.0 };
                for (k, drive) in rig.model.drives().iter().enumerate() {
                    let (qd, qdd) = (arm.qd[k], arm.qdd[k]);
                    let coulomb = drive.friction * sliding_direction(qd, qdd);
                    series.coulomb.push(checked(&series.effort, k, coulomb));
                    series
                        .viscous
                        .push(checked(&series.effort, k, drive.damping * qd));
                }
                for k in 0..series.joints.len() {
                    series.own.push(checked(&series.effort, k, arm.tau_own[k]));
                    series
                        .unit
                        .push(checked(&series.effort, k, arm.tau_unit[k]));
                    series.rate.push(checked(&series.velocity, k, arm.qd[k]));
                }
            }
            // The same pose at rest: the joint positions and Jacobians are kept.
            let held = run.restep(&rest)?;
            for (series, arm) in arms.iter_mut().zip(&held.arms) {
                for k in 0..series.joints.len() {
                    let on = series.effort[k] > 0.0;
                    series
                        .own_static
                        .push(if on { arm.tau_own[k] } else { 0.0 });
                    series
                        .unit_static
                        .push(if on { arm.tau_unit[k] } else { 0.0 });
                }
            }
        }
        Ok(Sampled {
            times,
            xi: xi.to_vec(),
            arms,
        })
    }

    /// The static part A = own_static + ξ_i·unit_static of arm i's torques.
    fn static_part(&self, arm: usize, xi: f64) -> Vec<f64> {
        let a = &self.arms[arm];
        a.own_static
            .iter()
            .zip(&a.unit_static)
            .map(|(o, u)| o + xi * u)
            .collect()
    }

    /// The torques at share ξ_i at the nominal motion, `own + ξ_i·unit`.
    fn nominal(&self, arm: usize, xi: f64) -> Vec<f64> {
        let a = &self.arms[arm];
        a.own.iter().zip(&a.unit).map(|(o, u)| o + xi * u).collect()
    }

    /// Per arm, the torques `own + λ·unit` (λ = ξ_i·k).
    fn payload_torques(&self) -> Result<Vec<AffineTorques>, ScalingError> {
        self.arms
            .iter()
            .map(|a| {
                AffineTorques::new(
                    a.joints.len(),
                    a.own.clone(),
                    a.unit.clone(),
                    a.effort.clone(),
                )
            })
            .collect()
    }

    /// The part of arm i's torques that a time scaling leaves: `A + C` at share ξ_i
    /// (static load and Coulomb friction).
    fn fixed_part(&self, arm: usize, xi: f64) -> Vec<f64> {
        let a = &self.arms[arm];
        self.static_part(arm, xi)
            .iter()
            .zip(&a.coulomb)
            .map(|(s, c)| s + c)
            .collect()
    }

    /// The part of arm i's torques ∝ v² at share ξ_i: `B = τ − (A + C) − D`.
    fn dynamic_part(&self, arm: usize, xi: f64) -> Vec<f64> {
        let a = &self.arms[arm];
        let fixed = self.fixed_part(arm, xi);
        let nominal = self.nominal(arm, xi);
        (0..fixed.len())
            .map(|k| nominal[k] - fixed[k] - a.viscous[k])
            .collect()
    }

    /// Per arm, the torques `(A + C) + D·v + B·v²` at the sampled shares (v = 1/κ).
    pub fn speed_torques(&self) -> Result<Vec<SpeedTorques>, ScalingError> {
        (0..self.arms.len())
            .map(|i| {
                let a = &self.arms[i];
                SpeedTorques::new(
                    a.joints.len(),
                    self.fixed_part(i, self.xi[i]),
                    a.viscous.clone(),
                    self.dynamic_part(i, self.xi[i]),
                    a.effort.clone(),
                )
            })
            .collect()
    }

    fn rates(&self) -> Result<Vec<JointRates>, ScalingError> {
        self.arms
            .iter()
            .map(|a| JointRates::new(a.joints.len(), a.rate.clone(), a.velocity.clone()))
            .collect()
    }

    /// The heaviest object of the same shape under the sampled shares.
    pub fn heaviest_fixed(&self) -> Result<FixedShares, ScalingError> {
        heaviest_fixed(&self.payload_torques()?, &self.xi)
    }

    /// The heaviest object of the same shape under the best constant shares.
    pub fn heaviest_best(&self) -> Result<BestShares, ScalingError> {
        heaviest_best(&self.payload_torques()?)
    }

    /// The fastest uniform time scaling under the sampled shares.
    pub fn fastest_fixed(&self) -> Result<TimeScaling, ScalingError> {
        fastest_scaling(&self.speed_torques()?, &self.rates()?)
    }

    /// The fastest uniform time scaling with the best constant shares.
    pub fn fastest_best(&self) -> Result<BestScaling, ScalingError> {
        let arms: Result<Vec<SharedTorques>, ScalingError> = self
            .arms
            .iter()
            .map(|a| {
                let minus = |x: &[f64], y: &[f64]| -> Vec<f64> {
                    x.iter().zip(y).map(|(x, y)| x - y).collect()
                };
                let fixed: Vec<f64> = a
                    .own_static
                    .iter()
                    .zip(&a.coulomb)
                    .map(|(s, c)| s + c)
                    .collect();
                let dynamic = minus(&minus(&a.own, &fixed), &a.viscous);
                SharedTorques::new(
                    a.effort.clone(),
                    fixed,
                    dynamic,
                    a.unit_static.clone(),
                    minus(&a.unit, &a.unit_static),
                )?
                .with_viscous(a.viscous.clone())
            })
            .collect();
        fastest_scaling_best_shares(&arms?, &self.rates()?, BEST_SCALING_TOLERANCE)
    }

    /// The joint closest to its torque limit with shares `xi` at scale u, as a binding
    /// (`None` when no joint is checked).
    pub fn tightest(&self, xi: &[f64], u: f64) -> Option<Binding> {
        let mut best: Option<(f64, Binding)> = None;
        for (i, a) in self.arms.iter().enumerate() {
            let fixed = self.fixed_part(i, xi[i]);
            let dynamic = self.dynamic_part(i, xi[i]);
            let n = a.joints.len();
            for (k, (f, b)) in fixed.iter().zip(&dynamic).enumerate() {
                let limit = a.effort[k % n];
                if limit <= 0.0 {
                    continue;
                }
                let value = f + u.sqrt() * a.viscous[k] + u * b;
                let use_ = value.abs() / limit;
                if best.as_ref().is_none_or(|(b, _)| use_ > *b) {
                    let bound = if value >= 0.0 {
                        Bound::Upper
                    } else {
                        Bound::Lower
                    };
                    best = Some((
                        use_,
                        self.binding_at(i, k / n, k % n, BindingKind::Torque(bound)),
                    ));
                }
            }
        }
        best.map(|(_, b)| b)
    }

    /// The joint rate closest to its limit at the nominal motion (`None`: none checked
    /// moves): what binds a rate-limited speed-up.
    pub fn fastest_rate(&self) -> Option<Binding> {
        let mut best: Option<(f64, Binding)> = None;
        for (i, a) in self.arms.iter().enumerate() {
            let n = a.joints.len();
            for (k, r) in a.rate.iter().enumerate() {
                let limit = a.velocity[k % n];
                if limit > 0.0 && best.as_ref().is_none_or(|(b, _)| r.abs() / limit > *b) {
                    let at = self.binding_at(i, k / n, k % n, BindingKind::Rate);
                    best = Some((r.abs() / limit, at));
                }
            }
        }
        best.filter(|(u, _)| *u > 0.0).map(|(_, b)| b)
    }

    fn binding_at(&self, arm: usize, sample: usize, joint: usize, kind: BindingKind) -> Binding {
        Binding {
            arm: self.arms[arm].name.clone(),
            joint: self.arms[arm].joints[joint].clone(),
            t: self.times[sample],
            kind,
        }
    }

    /// A torque binding by name.
    pub fn torque_binding(&self, b: &TorqueBinding) -> Binding {
        self.binding_at(b.arm, b.sample, b.joint, BindingKind::Torque(b.bound))
    }

    /// What stops a uniform speed-up, by name.
    pub fn scaling_binding(&self, limit: &ScalingLimit) -> Binding {
        match *limit {
            ScalingLimit::Torque(b) => self.torque_binding(&b),
            ScalingLimit::Rate { arm, sample, joint } => {
                self.binding_at(arm, sample, joint, BindingKind::Rate)
            }
        }
    }

    /// The trajectory's duration (s).
    pub fn duration(&self) -> f64 {
        self.times.last().copied().unwrap_or(0.0) - self.times.first().copied().unwrap_or(0.0)
    }
}

pub mod best;
pub mod path;
pub mod topp;

#[cfg(test)]
mod tests;
