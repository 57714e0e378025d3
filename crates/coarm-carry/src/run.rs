//! The per-sample pipeline: object motion → allocation (coarm-stick) → grasp frame
//! pose, twist and acceleration → IK (warm-started) → q̇, q̈ from J and J̇q̇ →
//! τ = ID + drive + Jᵀw (drive: armature, viscous and Coulomb friction of the joints' motors).

use crate::task::{Residual, Task, TaskStorage, smallest_singular_value};
use crate::{ArmRef, CarryError, Rig};
use coarm_robot::{Data, IkFailureKind};
use coarm_scene::{ObjectState, Scene};
use coarm_stick::{Grasp, Wrench, unit_totals_into};
use nalgebra::{DVector, Isometry3, Matrix6xX, Translation3, Vector3, Vector6};

/// Relative residual of J q̇ = V (and of the acceleration) above which an arm cannot follow.
pub const MOTION_TOLERANCE: f64 = 1e-8;

/// How many times the step before a step may be for the IK seed to be extrapolated over it
/// ([`Work::advance_seed`]).
const SEED_REACH: f64 = 4.0;

/// The largest correction of an IK seed (rad, m; [`Work::correct_seed`]).
const SEED_CORRECTION: f64 = 1e-6;

/// What one arm does at one sample.
#[derive(Debug, Clone)]
pub struct ArmSample {
    /// Joint positions (rad, m).
    pub q: DVector<f64>,
    /// Joint rates.
    pub qd: DVector<f64>,
    /// Joint accelerations.
    pub qdd: DVector<f64>,
    /// Joint torques the motors deliver: τ = τ_own + ξ_i Jᵀ w_unit.
    pub tau: DVector<f64>,
    /// The arm's own torque, the part that does not depend on ξ_i: its inverse dynamics
    /// ID(q, q̇, q̈) under gravity, no load, plus its drive torque `tau_drive`.
    pub tau_own: DVector<f64>,
    /// The drive part of `tau_own`: armature·q̈ + damping·q̇ + friction·s(q̇, q̈)
    /// ([`coarm_robot::Drive`]); zero for a robot without drive data.
    pub tau_drive: DVector<f64>,
    /// Jᵀ w for the full object load on this arm (ξ_i = 1): τ is affine in ξ_i.
    pub tau_unit: DVector<f64>,
    /// The grasp wrench the arm applies to the object (world axes, about the grasp origin).
    pub wrench_world: Wrench,
    /// The grasp frame e_i in world.
    pub grasp_pose: Isometry3<f64>,
    /// The tool link frame in world, from forward kinematics of `q`.
    pub tool_pose: Isometry3<f64>,
    /// The part of the wrench (at the tool origin, world axes) that produces no joint
    /// torque: carried by the arm's structure. Zero for an arm of 6 joints or more.
    pub structural: Wrench,
    /// Smallest singular value of the task Jacobian (when singularity tracking is on).
    pub sigma_min: Option<f64>,
    /// IK iterations used (0 when the arm's closed-form IK solved).
    pub ik_iterations: usize,
    /// An IK failure at this sample.
    pub ik_failure: Option<IkIssue>,
}

/// An IK failure: when, why, and how far from the grasp the best configuration stayed.
#[derive(Debug, Clone, PartialEq)]
pub struct IkIssue {
    /// Time (s).
    pub t: f64,
    /// Why.
    pub kind: IkFailureKind,
    /// Position residual (m).
    pub position_error: f64,
    /// Orientation residual (rad).
    pub orientation_error: f64,
}

/// Every arm at one time.
#[derive(Debug, Clone)]
pub struct Sample {
    /// The object's state.
    pub object: ObjectState,
    /// One per arm, scene order (each with its grasp wrench of Eqs. (4)–(6)).
    pub arms: Vec<ArmSample>,
}

/// Per-arm buffers reused from sample to sample.
struct Work {
    data: Data,
    jac: Matrix6xX<f64>,
    /// The factors of the task J q̇ = V, q̈ from one sample to the next.
    task: TaskStorage,
    /// IK seed: the previous sample's q, advanced by its q̇ and q̈ to this sample's time.
    q_guess: DVector<f64>,
    /// Time of the previous sample.
    t_prev: f64,
    /// q̈ of the sample before the previous one, the step between them and its reciprocal
    /// (divided at the end of the step before, off the next seed's path).
    qdd_before: DVector<f64>,
    dt_before: f64,
    inv_dt_before: f64,
    /// 1 / (h₁ + h₂), the span of the last two steps.
    inv_span_before: f64,
    /// The divided difference of q̈ over the step before that one, (q̈₋₁ − q̈₋₂) / h₂,
    /// and that step h₂.
    dqdd_before: DVector<f64>,
    dt_before2: f64,
    /// The seed was given for the next step ([`Run::start_next_from`]): no prediction.
    seed_given: bool,
    /// The IK took its start with errors near its tolerances: `correction`, J⁻¹ times
    /// the pose error at this sample, is added to the next seed (else a seed predicted
    /// from this q keeps the error, sample after sample).
    off_target: bool,
    correction: DVector<f64>,
}

/// A streaming evaluation of a carry: memory stays constant along the trajectory.
pub struct Run<'c> {
    scene: &'c Scene,
    rigs: &'c [Rig],
    grasps: Vec<Grasp>,
    /// Per arm, the tool link's frame in the object frame when it holds grasp e_i.
    tool_local: Vec<Isometry3<f64>>,
    xi: Vec<f64>,
    /// Per arm, the world-axes grasp wrench for ξ_i = 1.
    unit: Vec<Wrench>,
    work: Vec<Work>,
    sample: Sample,
    /// The sample of [`Run::restep`], apart from `sample` (the last step's, from which
    /// the next step's IK seed is predicted).
    again: Option<Sample>,
    first: bool,
    singularity: bool,
    states: Box<dyn Iterator<Item = ObjectState> + 'c>,
}

impl<'c> Run<'c> {
    /// A run of `rigs` (one per scene arm) with load shares `xi`, sampled every `dt`.
    pub fn new(scene: &'c Scene, rigs: &'c [Rig], xi: &[f64], dt: f64) -> Result<Self, CarryError> {
        coarm_stick::check_xi(xi)?;
        let m = rigs.len();
        let arms = rigs
            .iter()
            .map(|r| {
                let n = r.dof();
                let z = DVector::zeros(n);
                ArmSample {
                    q: r.q0.clone(),
                    qd: z.clone(),
                    qdd: z.clone(),
                    tau: z.clone(),
                    tau_own: z.clone(),
                    tau_drive: z.clone(),
                    tau_unit: z,
                    wrench_world: Wrench::default(),
                    grasp_pose: Isometry3::identity(),
                    tool_pose: Isometry3::identity(),
                    structural: Wrench::default(),
                    sigma_min: None,
                    ik_iterations: 0,
                    ik_failure: None,
                }
            })
            .collect();
        let work = rigs
            .iter()
            .map(|r| Work {
                data: r.model.new_data(),
                jac: Matrix6xX::zeros(r.dof()),
                task: TaskStorage::default(),
                q_guess: r.q0.clone(),
                t_prev: f64::NAN,
                qdd_before: DVector::zeros(r.dof()),
                dt_before: f64::NAN,
                inv_dt_before: f64::NAN,
                inv_span_before: f64::NAN,
                dqdd_before: DVector::zeros(r.dof()),
                dt_before2: f64::NAN,
                seed_given: false,
                off_target: false,
                correction: DVector::zeros(r.dof()),
            })
            .collect();
        Ok(Run {
            scene,
            rigs,
            grasps: scene.grasps(),
            tool_local: (scene.grasps().iter().zip(rigs))
                .map(|(g, r)| grasp_in_object(g) * r.tool_offset.inverse())
                .collect(),
            xi: xi.to_vec(),
            unit: vec![Wrench::default(); m],
            work,
            again: None,
            sample: Sample {
                object: scene
                    .trajectory
                    .state_at(scene.trajectory.start())
                    .expect("start"),
                arms,
            },
            first: true,
            singularity: false,
            states: Box::new(scene.trajectory.states(dt)),
        })
    }

    /// Also compute the smallest singular value of each task Jacobian (costs an SVD).
    pub fn track_singularity(mut self, on: bool) -> Self {
        self.singularity = on;
        self
    }

    /// The next sample along the trajectory, `None` after the last.
    pub fn next_sample(&mut self) -> Result<Option<&Sample>, CarryError> {
        match self.states.next() {
            Some(state) => self.step(&state).map(Some),
            None => Ok(None),
        }
    }

    /// Evaluates every arm at `state`, warm-starting IK from the previous step.
    ///
    /// The paper's board (section 4; 4.6 kg, g = 9.8 m/s²) at t = 0.3 s, when it rises
    /// with ẍ = 0.063 m/s² and does not turn: by Newton and Euler, the arms' grasp wrenches
    /// together are (M (ẍ − g), 0) about the CoM.
    ///
    /// ```
    /// use coarm_carry::Run;
    /// use coarm_scene::Scene;
    /// use nalgebra::Vector3;
    ///
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/wang1997_board.toml");
    /// let scene = Scene::load(path.as_ref())?;
    /// let rigs = coarm_carry::rigs(&scene)?;
    /// let xi = scene.fixed_xi().expect("the paper's shares 0.2, 0.5, 0.3");
    /// let mut run = Run::new(&scene, &rigs, &xi, scene.dt)?;
    /// let state = scene.trajectory.state_at(0.3).expect("inside the trajectory");
    /// let sample = run.step(&state)?;
    ///
    /// let (mut force, mut moment) = (Vector3::zeros(), Vector3::zeros());
    /// for arm in &sample.arms {
    ///     let w = &arm.wrench_world;
    ///     let r = arm.grasp_pose.translation.vector - state.position;
    ///     force += w.force;
    ///     moment += w.moment + r.cross(&w.force);
    /// }
    /// let (accel, gravity) = (Vector3::new(0.0, 0.0, 0.063), Vector3::new(0.0, 0.0, -9.8));
    /// assert!((force - (accel - gravity) * 4.6).norm() < 1e-9);
    /// assert!(moment.norm() < 1e-9);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn step(&mut self, state: &ObjectState) -> Result<&Sample, CarryError> {
        self.allocate(state)?;
        for (i, rig) in self.rigs.iter().enumerate() {
            let out = &mut self.sample.arms[i];
            evaluate_arm(
                rig,
                &mut self.work[i],
                out,
                Inputs {
                    state,
                    tool: &self.tool_local[i],
                    xi: self.xi[i],
                    unit: &self.unit[i],
                    gravity: &self.scene.gravity,
                    first: self.first,
                    singularity: self.singularity,
                },
            )?;
        }
        self.first = false;
        self.sample.object = *state;
        Ok(&self.sample)
    }

    /// Evaluates every arm at `state`, an object at the last step's pose (the same
    /// position and orientation) with other velocities and accelerations: that step's
    /// joint positions, forward kinematics and Jacobians are kept (no IK), q̇, q̈, the
    /// torques and the wrenches are those of `state`. For what is evaluated several times
    /// at one pose (the load held still at a sampled pose, a path's coefficients). The
    /// last step's sample ([`Run::last_sample`]) and the next step's IK seed are left as
    /// they are.
    ///
    /// Errors: [`CarryError::NotAtLastPose`] before the first step or at another pose;
    /// those of [`Run::step`] for the motion.
    pub fn restep(&mut self, state: &ObjectState) -> Result<&Sample, CarryError> {
        let last = &self.sample.object;
        if self.first || state.position != last.position || state.orientation != last.orientation {
            return Err(CarryError::NotAtLastPose { t: state.t });
        }
        self.allocate(state)?;
        let again = self.again.get_or_insert_with(|| self.sample.clone());
        let sample = &self.sample;
        for (i, rig) in self.rigs.iter().enumerate() {
            let (out, at) = (&mut again.arms[i], &sample.arms[i]);
            out.q.copy_from(&at.q);
            (out.tool_pose, out.grasp_pose) = (at.tool_pose, at.grasp_pose);
            out.ik_iterations = at.ik_iterations;
            out.ik_failure.clone_from(&at.ik_failure);
            let w = &mut self.work[i];
            follow_grasp(rig, w, out, state, None)?;
            load_arm(
                rig,
                w,
                out,
                &Inputs {
                    state,
                    tool: &self.tool_local[i],
                    xi: self.xi[i],
                    unit: &self.unit[i],
                    gravity: &self.scene.gravity,
                    first: false,
                    singularity: self.singularity,
                },
            )?;
        }
        again.object = *state;
        Ok(again)
    }

    /// Every arm's wrench of Eqs. (3)–(6) at `state` with a whole share ξ_i = 1 (world
    /// axes, about its grasp origin): arm i's wrench is ξ_i times it (Eq. (3) is linear
    /// in ξ_i), and τ is affine in ξ_i through it.
    fn allocate(&mut self, state: &ObjectState) -> Result<(), CarryError> {
        let scene = self.scene;
        let (object, g) = (&scene.object, &scene.gravity);
        unit_totals_into(object, &self.grasps, &state.motion(), g, &mut self.unit)?;
        Ok(())
    }

    /// Makes the next step's IK start from `q` (one per arm) instead of the prediction
    /// from the last sample: for a run along poses whose joint positions another run has
    /// found, so that IK starts where it already solves (and a redundant arm stays on
    /// the same configuration).
    pub fn start_next_from<'q>(&mut self, q: impl IntoIterator<Item = &'q DVector<f64>>) {
        for (w, q) in self.work.iter_mut().zip(q) {
            w.q_guess.copy_from(q);
            w.seed_given = true;
        }
    }

    /// The last sample [`Run::next_sample`] or [`Run::step`] evaluated.
    pub fn last_sample(&self) -> &Sample {
        &self.sample
    }

    /// Arm `i`'s kinematics at the last sample's q: its workspace (forward kinematics
    /// of every frame) and its tool's frame Jacobian, as the step computed them.
    pub fn kinematics(&self, i: usize) -> (&Data, &Matrix6xX<f64>) {
        let w = &self.work[i];
        (&w.data, &w.jac)
    }
}

struct Inputs<'a> {
    state: &'a ObjectState,
    /// The tool link's frame in the object frame when it holds grasp e_i.
    tool: &'a Isometry3<f64>,
    xi: f64,
    /// Full-load wrench at the grasp origin, world axes.
    unit: &'a Wrench,
    gravity: &'a Vector3<f64>,
    first: bool,
    singularity: bool,
}

/// The pose of grasp frame e_i in world: origin at the CoM plus R_c L_i, axes R_c R_icᵀ
/// (R_ic maps object vectors into e_i, so e_i's orientation in the object is R_icᵀ).
pub fn grasp_pose(object: &Isometry3<f64>, grasp: &Grasp) -> Isometry3<f64> {
    object * grasp_in_object(grasp)
}

/// The pose of grasp frame e_i in the object frame: origin L_i, axes R_icᵀ.
fn grasp_in_object(grasp: &Grasp) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(grasp.offset()),
        nalgebra::UnitQuaternion::from_rotation_matrix(&grasp.rotation().inverse()),
    )
}

/// One arm at one sample: IK, joint rates and accelerations, torques.
fn evaluate_arm(rig: &Rig, w: &mut Work, out: &mut ArmSample, x: Inputs) -> Result<(), CarryError> {
    let s = x.state;
    if !x.first && !w.seed_given {
        w.advance_seed(s.t, out);
    }
    w.seed_given = false;
    w.t_prev = s.t;
    let target = s.pose() * x.tool;
    w.off_target = false;
    reach_grasp(rig, w, out, &target, s.t, x.first)?;
    out.grasp_pose = out.tool_pose * rig.tool_offset;
    // The IK left `data` at `out.q`.
    rig.model
        .placed_frame_jacobian(&w.data, rig.tool, &mut w.jac)
        .map_err(|e| evaluation(rig, e))?;
    follow_grasp(rig, w, out, s, w.off_target.then_some(&target))?;
    load_arm(rig, w, out, &x)
}

/// A robot evaluation that failed: a bug or inconsistent dimensions.
pub(crate) fn evaluation(rig: &Rig, error: coarm_robot::RobotError) -> CarryError {
    CarryError::Evaluation {
        arm: rig.name.clone(),
        error: Box::new(error),
    }
}

impl Work {
    /// The IK seed at time `t`: q advanced from the previous sample by its q̇ and by q̈
    /// extrapolated through the last three samples' q̈ (Newton's divided differences):
    /// q̈(s) ≈ q̈ + d₁ s + d₂ s (s + h₁), integrated twice over the step Δt,
    /// q + q̇ Δt + ½ q̈ Δt² + d₁ Δt³/6 + d₂ (Δt⁴/12 + h₁ Δt³/6), with h₁, h₂ the last two
    /// steps, d₁ = (q̈ − q̈₋₁)/h₁ and d₂ = (d₁ − (q̈₋₁ − q̈₋₂)/h₂)/(h₁ + h₂). A difference
    /// is left out until its samples exist. A step more than [`SEED_REACH`] times as long
    /// as the one before (a run walked again from its start, a jump ahead) starts from q
    /// itself, and the differences start again: extrapolated that far, the seed could lie
    /// anywhere, and the IK end on another branch.
    fn advance_seed(&mut self, t: f64, previous: &ArmSample) {
        let dt = t - self.t_prev;
        let (h1, h2) = (self.dt_before, self.dt_before2);
        if h1.is_finite() && dt.abs() > SEED_REACH * h1.abs() {
            self.q_guess.copy_from(&previous.q);
            (self.dt_before, self.dt_before2) = (f64::NAN, f64::NAN);
            self.correct_seed();
            return;
        }
        let half_dt2 = 0.5 * dt * dt;
        let first = h1 > 0.0;
        let second = first && h2 > 0.0;
        let dt3 = dt * dt * dt;
        let (inv_h1, c1) = if first {
            (self.inv_dt_before, dt3 * (1.0 / 6.0))
        } else {
            (0.0, 0.0)
        };
        let (inv_h12, c2) = if second {
            (
                self.inv_span_before,
                dt3 * (dt * (1.0 / 12.0) + h1 * (1.0 / 6.0)),
            )
        } else {
            (0.0, 0.0)
        };
        // One pass over the joints, on slices: no index checks.
        let history =
            (self.qdd_before.as_mut_slice().iter_mut()).zip(self.dqdd_before.as_mut_slice());
        let guess = self.q_guess.as_mut_slice().iter_mut().zip(history);
        let (q, qd, qdd) = (&previous.q, &previous.qd, &previous.qdd);
        let motion = q.as_slice().iter().zip(qd.as_slice()).zip(qdd.as_slice());
        for ((g, (qdd_before, dqdd_before)), ((&q, &qd), &qdd)) in guess.zip(motion) {
            let mut x = dt * qd + q;
            x += half_dt2 * qdd;
            if first {
                let d1 = (qdd - *qdd_before) * inv_h1;
                x += c1 * d1;
                if second {
                    x += c2 * ((d1 - *dqdd_before) * inv_h12);
                }
                *dqdd_before = d1;
            }
            *g = x;
            *qdd_before = qdd;
        }
        self.dt_before2 = if first { h1 } else { f64::NAN };
        self.dt_before = dt;
        self.inv_dt_before = 1.0 / dt;
        self.inv_span_before = 1.0 / (dt + h1);
        self.correct_seed();
    }

    /// Adds the correction of a start the IK took near its tolerances to the seed, unless
    /// it exceeds [`SEED_CORRECTION`]: an error within the IK's tolerances needs no more
    /// where J is well conditioned, and near a singularity J⁻¹ would move the seed
    /// anywhere.
    fn correct_seed(&mut self) {
        if self.off_target && self.correction.amax() <= SEED_CORRECTION {
            self.q_guess += &self.correction;
        }
    }
}

/// IK to the tool pose `target` that holds the grasp, from the work's seed: `out.q` and
/// `out.tool_pose`. A failure
/// after the first sample is recorded in `out.ik_failure` and the carry goes on from the
/// best configuration found.
fn reach_grasp(
    rig: &Rig,
    w: &mut Work,
    out: &mut ArmSample,
    target: &Isometry3<f64>,
    t: f64,
    first: bool,
) -> Result<(), CarryError> {
    match rig.reach_tool(&mut w.data, target, w.q_guess.as_slice(), t, &mut out.q) {
        Ok(reached) => {
            out.ik_iterations = reached.iterations;
            out.ik_failure = None;
            out.tool_pose = reached.pose;
            w.off_target = reached.start_near_tolerance;
        }
        Err(CarryError::Unreachable { failure, .. })
            if !first && !matches!(failure.kind, IkFailureKind::InvalidInput(_)) =>
        {
            out.ik_iterations = failure.iterations;
            out.ik_failure = Some(IkIssue {
                t,
                kind: failure.kind.clone(),
                position_error: failure.position_error,
                orientation_error: failure.orientation_error,
            });
            out.q.copy_from(&failure.q);
            // `data` at the best configuration (no work where the IK left it there).
            rig.model
                .forward_kinematics(&mut w.data, out.q.as_slice())
                .map_err(|e| evaluation(rig, e))?;
            out.tool_pose = w
                .data
                .frame_pose(rig.tool)
                .map_err(|e| evaluation(rig, e))?;
        }
        Err(e) => return Err(e),
    }
    Ok(())
}

/// q̇ and q̈ that move the tool origin with the object (`w.jac` at `out.q`):
/// v = v_c + ω × r, a = a_c + ω̇ × r + ω × (ω × r), J q̇ = V, J q̈ = A − J̇ q̇. With a
/// `target` the tool missed by its IK's tolerance, also the next seed's correction
/// J δq = (p* − p, log(R* Rᵀ)), the first-order step onto it.
fn follow_grasp(
    rig: &Rig,
    w: &mut Work,
    out: &mut ArmSample,
    s: &ObjectState,
    target: Option<&Isometry3<f64>>,
) -> Result<(), CarryError> {
    let r = out.tool_pose.translation.vector - s.position;
    let (omega, alpha) = (s.angular_velocity, s.angular_acceleration);
    let twist = stack(&(s.velocity + omega.cross(&r)), &omega);
    let cannot = |what, residual: Residual| CarryError::CannotFollow {
        arm: ArmRef::new(&rig.name, &rig.location),
        t: s.t,
        what,
        residual: residual.value(),
    };
    let wrist = rig.wrist_centre.map(|c| out.tool_pose.rotation * c);
    let task = Task::new(&w.jac, &rig.ik.options().mask, wrist.as_ref(), &mut w.task);
    if let Some(target) = target {
        let dp = target.translation.vector - out.tool_pose.translation.vector;
        let turn = (target.rotation * out.tool_pose.rotation.inverse()).scaled_axis();
        // First order: the step leaves an error of the error's size squared.
        task.solve(&stack(&dp, &turn), &mut w.correction);
    }
    let residual = task.solve(&twist, &mut out.qd);
    if residual.exceeds(MOTION_TOLERANCE * (1.0 + twist.norm())) && out.ik_failure.is_none() {
        return Err(cannot(
            "the grasp velocity needs a joint the arm lacks (m/s, rad/s)",
            residual,
        ));
    }
    // J̇q̇ from J's columns; by a pass over the bodies where mimic joints sum them.
    let bias = match rig.model.bias_from_jacobian(&w.jac, out.qd.as_slice()) {
        Some(bias) => bias,
        None => rig
            .model
            .frame_bias_acceleration(&mut w.data, out.q.as_slice(), out.qd.as_slice(), rig.tool)
            .map_err(|e| evaluation(rig, e))?,
    };
    let accel = stack(
        &(s.linear_acceleration + alpha.cross(&r) + omega.cross(&omega.cross(&r))),
        &alpha,
    ) - bias;
    let residual = task.solve(&accel, &mut out.qdd);
    if residual.exceeds(MOTION_TOLERANCE * (1.0 + accel.norm())) && out.ik_failure.is_none() {
        return Err(cannot(
            "the grasp acceleration needs a joint the arm lacks (m/s², rad/s²)",
            residual,
        ));
    }
    Ok(())
}

/// The arm's torques: τ_drive from its joints' drives, τ_own = ID(q, q̇, q̈) + τ_drive,
/// τ_unit = Jᵀ w_unit (moved to the tool origin), τ = τ_own + ξ τ_unit; its grasp wrench, the part its structure carries and
/// (when tracked) the task Jacobian's smallest singular value.
fn load_arm(rig: &Rig, w: &mut Work, out: &mut ArmSample, x: &Inputs) -> Result<(), CarryError> {
    let tau_own = rig
        .model
        .rnea(
            &mut w.data,
            out.q.as_slice(),
            out.qd.as_slice(),
            out.qdd.as_slice(),
            x.gravity,
            None,
        )
        .map_err(|e| evaluation(rig, e))?;
    rig.model
        .drive_torques(out.qd.as_slice(), out.qdd.as_slice(), &mut out.tau_drive)
        .map_err(|e| evaluation(rig, e))?;
    // The wrench the robot applies, moved from the grasp origin to the tool origin.
    let lever = out.grasp_pose.translation.vector - out.tool_pose.translation.vector;
    let unit_at_tool = stack(&x.unit.force, &(x.unit.moment + lever.cross(&x.unit.force)));
    // One pass over the joints: τ_own, τ_unit = column j of J · w_unit, τ.
    let columns = w.jac.as_slice().chunks_exact(6);
    let inputs = columns
        .zip(tau_own.as_slice())
        .zip(out.tau_drive.as_slice());
    let outputs = (out.tau_own.as_mut_slice().iter_mut()).zip(out.tau_unit.as_mut_slice());
    for (((column, &id), &drive), ((own, unit), tau)) in
        inputs.zip(outputs.zip(out.tau.as_mut_slice()))
    {
        *own = id + drive;
        *unit = Vector6::from_column_slice(column).dot(&unit_at_tool);
        *tau = x.xi * *unit + *own;
    }
    out.wrench_world = Wrench::new(x.unit.force * x.xi, x.unit.moment * x.xi);
    out.structural = if rig.dof() < 6 {
        let mask = &rig.ik.options().mask;
        let carried = (w.task).structural_part(&w.jac, mask, &(unit_at_tool * x.xi));
        Wrench::new(
            carried.fixed_rows::<3>(0).into(),
            carried.fixed_rows::<3>(3).into(),
        )
    } else {
        Wrench::default()
    };
    out.sigma_min = x
        .singularity
        .then(|| smallest_singular_value(&w.jac, &rig.ik.options().mask));
    Ok(())
}

fn stack(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector6<f64> {
    Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z)
}
