//! `coarm internal RUN.mcap`: the internal force of a recorded carry, per tick, by every
//! definition chosen — Eq. (9) of the paper, the virtual linkage's (Williams & Khatib),
//! Erhart–Hirche's — and each arm's deviation from the virtual-stick allocation of
//! Eqs. (4)–(6) for the recorded motion; streaming summaries.

use crate::carry::{CarryTick, MotionSource, RecordedCarry};
use crate::error::RecordError;
use crate::pipeline::{PassOptions, PassReport, run_pass};
use crate::sensor::reading_at_rest;
use coarm_scene::{Scene, SensorBias};
use coarm_stick::{
    ArmInternal, ArmWrench, ErhartHirche, Grasp, GraspPair, InternalNorms, ObjectMotion,
    RigidObject, StickError, Wrench, allocate_into, grasp_pairs, internal_force_into,
    virtual_linkage_internal_into,
};
use nalgebra::Vector3;
use serde::Serialize;
use std::path::Path;

/// The name of Eq. (9)'s definition in reports and channels.
pub const EQ9: &str = "eq9";

/// What a definition of the internal force sees at one tick.
pub struct InternalInputs<'a> {
    /// The object.
    pub object: &'a RigidObject,
    /// Its grasps, arm order.
    pub grasps: &'a [Grasp],
    /// The load shares ξ.
    pub xi: &'a [f64],
    /// The object's motion.
    pub motion: &'a ObjectMotion,
    /// Gravity, world axes.
    pub gravity: &'a Vector3<f64>,
    /// The wrench each arm applies to the object, grasp axes, about the grasp origin.
    pub measured: &'a [Wrench],
    /// The same in world axes.
    pub measured_world: &'a [Wrench],
}

/// One definition of the internal (squeeze) wrench, evaluated tick by tick.
pub trait InternalDefinition {
    /// Its name in reports and channels.
    fn name(&self) -> &'static str;
    /// Its force and moment magnitudes at one tick.
    fn evaluate(&mut self, x: &InternalInputs) -> Result<InternalValue, StickError>;
    /// Each arm's internal wrench at the last tick (world axes, moment about its grasp
    /// origin), for the definitions that keep one; Eq. (8)'s are [`InternalSample::deviations`].
    fn arm_wrenches(&self) -> &[Wrench] {
        &[]
    }
}

/// An internal force and moment magnitude.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct InternalValue {
    /// N.
    pub force: f64,
    /// N·m.
    pub moment: f64,
    /// The virtual linkage's largest squeeze max |s_ij| between two grasps, N (> 0
    /// compresses); `None` for the definitions without one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub largest_squeeze: Option<f64>,
}

impl From<InternalNorms> for InternalValue {
    fn from(n: InternalNorms) -> Self {
        InternalValue {
            force: n.force,
            moment: n.moment,
            largest_squeeze: None,
        }
    }
}

/// The definitions of the internal force `coarm internal` offers.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum Definition {
    /// Eqs. (8)–(9): the measured wrench less the virtual stick's plan.
    Eq9,
    /// The virtual linkage of Williams & Khatib: squeeze along the lines between grasps.
    VirtualLinkage,
    /// Erhart & Hirche's (I − G*G) h.
    ErhartHirche,
}

impl Definition {
    /// All of them, in report order.
    pub const ALL: [Definition; 3] = [
        Definition::Eq9,
        Definition::VirtualLinkage,
        Definition::ErhartHirche,
    ];

    /// Its evaluator for a carry by `arms` arms.
    pub fn build(self, arms: usize) -> Box<dyn InternalDefinition> {
        match self {
            Definition::Eq9 => Box::new(VirtualStickInternal::default()),
            Definition::VirtualLinkage => Box::new(VirtualLinkageDefinition::default()),
            Definition::ErhartHirche => Box::new(ErhartHircheDefinition::new(arms)),
        }
    }
}

/// Eq. (9) of the paper: |F_c^in| = ½ Σ |F_i^in|, |N_c^in| = ½ Σ |N_i^in + L_i × F_i^in|.
#[derive(Debug, Clone, Default)]
pub struct VirtualStickInternal {
    /// Eq. (8) per arm at the last tick, object axes.
    pub arms: Vec<ArmInternal>,
}

impl InternalDefinition for VirtualStickInternal {
    fn name(&self) -> &'static str {
        EQ9
    }
    fn evaluate(&mut self, x: &InternalInputs) -> Result<InternalValue, StickError> {
        self.arms.resize(x.grasps.len(), ArmInternal::default());
        let n = internal_force_into(
            x.object,
            x.grasps,
            x.xi,
            x.motion,
            x.gravity,
            x.measured,
            &mut self.arms,
        )?;
        Ok(n.into())
    }
}

/// The virtual linkage of Williams & Khatib ([`coarm_stick::virtual_linkage_internal_into`]):
/// ½ Σ |f_i^int|, ½ Σ |n_i^int| and the largest squeeze s_ij along the line of two grasps.
/// Depends on the grasp positions and the object's orientation only.
#[derive(Debug, Clone, Default)]
pub struct VirtualLinkageDefinition {
    /// h_int,i per arm at the last tick: world axes, moment about grasp origin i.
    pub arms: Vec<Wrench>,
    /// The squeeze of every pair of grasps at the last tick.
    pub pairs: Vec<GraspPair>,
}

impl InternalDefinition for VirtualLinkageDefinition {
    fn name(&self) -> &'static str {
        "virtual_linkage"
    }
    fn evaluate(&mut self, x: &InternalInputs) -> Result<InternalValue, StickError> {
        let m = x.grasps.len();
        self.arms.resize(m, Wrench::default());
        self.pairs.resize(grasp_pairs(m), GraspPair::default());
        let n = virtual_linkage_internal_into(
            x.grasps,
            &x.motion.orientation,
            x.measured_world,
            &mut self.arms,
            &mut self.pairs,
        )?;
        Ok(InternalValue {
            force: n.force,
            moment: n.moment,
            largest_squeeze: Some(n.largest_squeeze),
        })
    }
    fn arm_wrenches(&self) -> &[Wrench] {
        &self.arms
    }
}

/// Erhart & Hirche's internal wrench (I − G*G) h ([`coarm_stick::ErhartHirche::internal_into`]):
/// ½ Σ |f_i^int| and ½ Σ |n_i^int + r_i × f_i^int|. Depends on the grasps, the object's
/// mass, inertia and orientation and ξ, not on the motion.
#[derive(Debug, Clone)]
pub struct ErhartHircheDefinition {
    allocator: ErhartHirche,
    /// h_int,i per arm at the last tick: world axes, moment about grasp origin i.
    pub arms: Vec<Wrench>,
}

impl ErhartHircheDefinition {
    /// For a carry by `arms` arms.
    pub fn new(arms: usize) -> Self {
        ErhartHircheDefinition {
            allocator: ErhartHirche::new(arms),
            arms: vec![Wrench::default(); arms],
        }
    }
}

impl InternalDefinition for ErhartHircheDefinition {
    fn name(&self) -> &'static str {
        "erhart_hirche"
    }
    fn evaluate(&mut self, x: &InternalInputs) -> Result<InternalValue, StickError> {
        let n = self.allocator.internal_into(
            x.object,
            x.grasps,
            x.xi,
            &x.motion.orientation,
            x.measured_world,
            &mut self.arms,
        )?;
        Ok(n.into())
    }
    fn arm_wrenches(&self) -> &[Wrench] {
        &self.arms
    }
}

/// Largest value, its time, and the root mean square of a series, kept as it streams.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Stat {
    /// Largest value.
    pub max: f64,
    /// Recording time of the largest value, s.
    pub t_max: f64,
    /// Root mean square.
    pub rms: f64,
    #[serde(skip)]
    sum_sq: f64,
    #[serde(skip)]
    n: u64,
}

impl Stat {
    /// Adds the value `v` at time `t`.
    pub fn add(&mut self, t: f64, v: f64) {
        if self.n == 0 || v > self.max {
            self.max = v;
            self.t_max = t;
        }
        self.n += 1;
        self.sum_sq += v * v;
        self.rms = (self.sum_sq / self.n as f64).sqrt();
    }
}

/// One arm's departure from the virtual-stick allocation at one tick: the measured
/// wrench on the object less the allocation of Eqs. (4)–(6) for the recorded motion.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Deviation {
    /// Force difference, world axes, N.
    pub force: [f64; 3],
    /// Moment difference about the grasp origin, world axes, N·m.
    pub moment: [f64; 3],
}

/// The analysis at one tick.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct InternalSample {
    /// One per definition, in the order given.
    pub values: Vec<InternalValue>,
    /// Per definition, its [`InternalDefinition::arm_wrenches`].
    pub arm_wrenches: Vec<Vec<Wrench>>,
    /// One per arm.
    pub deviations: Vec<Deviation>,
    /// The allocation of Eqs. (4)–(6), one per arm.
    pub allocation: Vec<ArmWrench>,
}

/// Summaries of one definition.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DefinitionSummary {
    /// The definition.
    pub name: &'static str,
    /// Of the force magnitude.
    pub force: Stat,
    /// Of the moment magnitude.
    pub moment: Stat,
    /// Of the largest squeeze, for the virtual linkage.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub largest_squeeze: Option<Stat>,
}

/// Summaries of one arm.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ArmSummary {
    /// The arm.
    pub name: String,
    /// Its sensor bias (sensor axes): force, torque.
    pub bias: [[f64; 3]; 2],
    /// Of |Δf| from the allocation.
    pub deviation_force: Stat,
    /// Of |Δn| from the allocation.
    pub deviation_moment: Stat,
}

/// What `coarm internal` reports on a recording.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InternalReport {
    /// The scene.
    pub scene: String,
    /// The load shares used.
    pub xi: Vec<f64>,
    /// Per definition.
    pub definitions: Vec<DefinitionSummary>,
    /// Per arm.
    pub arms: Vec<ArmSummary>,
    /// With the motion from kinematics: of the distance (m) and angle (rad) between the
    /// arms' implied object poses.
    pub spread: Option<(Stat, Stat)>,
    /// Ticks evaluated.
    pub samples: u64,
    /// Ticks outside the scene's trajectory (with the motion from the trajectory).
    pub outside_trajectory: u64,
    /// What the reading found.
    pub pass: PassReport,
}

/// The load shares: the scene's, or those its policy derives from the arms' limits.
pub fn scene_xi(scene: &Scene) -> Result<Vec<f64>, RecordError> {
    match scene.fixed_xi() {
        Some(xi) => Ok(xi),
        None => Ok(coarm_carry::xi::shares(scene, &coarm_carry::rigs(scene)?)?.xi),
    }
}

/// Each arm's bias: as given, or the mean over its rest interval of the reading less
/// what the still gripper's weight makes it read (one pass over the rest intervals).
pub fn estimate_biases(
    path: &Path,
    carry: &mut RecordedCarry,
    options: &PassOptions,
) -> Result<(), RecordError> {
    let intervals: Vec<Option<(f64, f64)>> = carry
        .arms
        .iter()
        .map(|a| match a.sensor.bias {
            SensorBias::Given { .. } => None,
            SensorBias::RestInterval { from, to } => Some((from, to)),
        })
        .collect();
    for (arm, interval) in carry.arms.iter_mut().zip(&intervals) {
        arm.bias = match (arm.sensor.bias, interval) {
            (SensorBias::Given { force, torque }, _) => Wrench::new(force, torque),
            _ => Wrench::default(),
        };
    }
    let Some(until) = intervals.iter().flatten().map(|i| i.1).reduce(f64::max) else {
        return Ok(());
    };
    let mut sums = vec![(Wrench::default(), 0u64); carry.arms.len()];
    let pass = PassOptions {
        until: Some(until),
        ..*options
    };
    let inputs = carry.inputs.clone();
    let gravity = carry.scene.gravity;
    run_pass(path, &inputs, &pass, |tick, values| {
        if !intervals
            .iter()
            .flatten()
            .any(|(a, b)| (*a..=*b).contains(&tick.t))
            || !carry.evaluate(tick, values)?
        {
            return Ok(());
        }
        for (k, (arm, interval)) in carry.arms.iter().zip(&intervals).enumerate() {
            let Some((a, b)) = interval else { continue };
            if !(*a..=*b).contains(&tick.t) {
                continue;
            }
            let r = values.value(arm.wrench_lane);
            let rest = reading_at_rest(&arm.sensor, &carry.current.arms[k].sensor, &gravity);
            let (sum, n) = &mut sums[k];
            sum.force += Vector3::new(r[0], r[1], r[2]) - rest.force;
            sum.moment += Vector3::new(r[3], r[4], r[5]) - rest.moment;
            *n += 1;
        }
        Ok(())
    })?;
    for ((arm, interval), (sum, n)) in carry.arms.iter_mut().zip(&intervals).zip(sums) {
        let Some((a, b)) = interval else { continue };
        if n == 0 {
            return Err(RecordError::Empty {
                path: path.to_path_buf(),
                reason: format!(
                    "arm {}: bias_from = [{a}, {b}]: no tick of the recording lies in it",
                    arm.name
                ),
            });
        }
        let k = 1.0 / n as f64;
        arm.bias = Wrench::new(sum.force * k, sum.moment * k);
    }
    Ok(())
}

/// How `internal` reads a recording.
#[derive(Debug, Clone, PartialEq)]
pub struct InternalOptions {
    /// The reading and the clock.
    pub pass: PassOptions,
    /// Where the object's motion comes from.
    pub motion: MotionSource,
}

/// Analyses the recording at `path` of a carry of `scene`: biases first (a pass over
/// the rest intervals, if any), then every tick, handed to `each` with its analysis.
pub fn analyse_internal(
    path: &Path,
    scene: &Scene,
    options: &InternalOptions,
    definitions: &mut [Box<dyn InternalDefinition>],
    mut each: impl FnMut(&CarryTick, &InternalSample) -> Result<(), RecordError>,
) -> Result<InternalReport, RecordError> {
    let xi = scene_xi(scene)?;
    let mut carry = RecordedCarry::new(scene, options.motion.clone(), false)?;
    estimate_biases(path, &mut carry, &options.pass)?;
    let grasps = scene.grasps();
    let m = grasps.len();
    let mut sample = InternalSample {
        values: vec![InternalValue::default(); definitions.len()],
        arm_wrenches: vec![Vec::with_capacity(m); definitions.len()],
        deviations: vec![Deviation::default(); m],
        allocation: vec![ArmWrench::default(); m],
    };
    let mut measured = vec![Wrench::default(); m];
    let mut measured_world = vec![Wrench::default(); m];
    let mut value_stats = vec![(Stat::default(), Stat::default(), None); definitions.len()];
    let mut arm_stats = vec![(Stat::default(), Stat::default()); m];
    let mut spread: Option<(Stat, Stat)> = None;
    let (mut samples, mut outside) = (0u64, 0u64);
    let inputs = carry.inputs.clone();
    let pass = run_pass(path, &inputs, &options.pass, |tick, values| {
        if !carry.evaluate(tick, values)? {
            outside += 1;
            return Ok(());
        }
        let c = &carry.current;
        let stick = |error| RecordError::Stick { t: tick.t, error };
        for ((slot, world), arm) in measured.iter_mut().zip(&mut measured_world).zip(&c.arms) {
            *slot = arm.on_object_grasp;
            *world = arm.on_object;
        }
        let motion = c.object.motion();
        let inputs = InternalInputs {
            object: &scene.object,
            grasps: &grasps,
            xi: &xi,
            motion: &motion,
            gravity: &scene.gravity,
            measured: &measured,
            measured_world: &measured_world,
        };
        for (((d, slot), arms), (fs, ms, ss)) in definitions
            .iter_mut()
            .zip(&mut sample.values)
            .zip(&mut sample.arm_wrenches)
            .zip(&mut value_stats)
        {
            *slot = d.evaluate(&inputs).map_err(stick)?;
            arms.clear();
            arms.extend_from_slice(d.arm_wrenches());
            fs.add(tick.t, slot.force);
            ms.add(tick.t, slot.moment);
            if let Some(s) = slot.largest_squeeze {
                ss.get_or_insert_with(Stat::default).add(tick.t, s);
            }
        }
        allocate_into(
            &scene.object,
            &grasps,
            &xi,
            &motion,
            &scene.gravity,
            &mut sample.allocation,
        )
        .map_err(stick)?;
        for (k, arm) in c.arms.iter().enumerate() {
            let alloc = &sample.allocation[k].world.total;
            let df = arm.on_object.force - alloc.force;
            let dn = arm.on_object.moment - alloc.moment;
            sample.deviations[k] = Deviation {
                force: df.into(),
                moment: dn.into(),
            };
            arm_stats[k].0.add(tick.t, df.norm());
            arm_stats[k].1.add(tick.t, dn.norm());
        }
        if let Some((d, a)) = c.spread {
            let s = spread.get_or_insert_with(Default::default);
            s.0.add(tick.t, d);
            s.1.add(tick.t, a);
        }
        samples += 1;
        each(c, &sample)
    })?;
    if samples == 0 {
        return Err(RecordError::Empty {
            path: path.to_path_buf(),
            reason: format!(
                "no tick is covered by every topic{}: {:?}",
                if outside > 0 {
                    " and the trajectory"
                } else {
                    ""
                },
                pass.topics
            ),
        });
    }
    Ok(InternalReport {
        scene: scene.name.clone(),
        xi,
        definitions: definitions
            .iter()
            .zip(value_stats)
            .map(|(d, (force, moment, largest_squeeze))| DefinitionSummary {
                name: d.name(),
                force,
                moment,
                largest_squeeze,
            })
            .collect(),
        arms: carry
            .arms
            .iter()
            .zip(arm_stats)
            .map(|(a, (f, n))| ArmSummary {
                name: a.name.clone(),
                bias: [a.bias.force.into(), a.bias.moment.into()],
                deviation_force: f,
                deviation_moment: n,
            })
            .collect(),
        spread,
        samples,
        outside_trajectory: outside,
        pass,
    })
}
