//! Inverse kinematics: damped least squares (Levenberg–Marquardt) with joint limits and a task mask.

use std::fmt;

use nalgebra::{DVector, Isometry3, Matrix3, Matrix6, Matrix6xX, Vector3, Vector6};

use crate::data::{Data, IkWork, Kin};
use crate::geometry::rotation_log;
use crate::model::{FrameId, Joint, Model};

/// Options of [`Model::inverse_kinematics`].
#[derive(Debug, Clone, PartialEq)]
pub struct IkOptions {
    /// Task rows to solve, world axes: [x, y, z, rotation about x, about y, about z].
    pub mask: [bool; 6],
    /// Iterations per attempt.
    pub max_iterations: usize,
    /// Further attempts from other starting points (seeded, reproducible) if the warm start fails.
    pub restarts: usize,
    /// Tolerance on the norm of the masked position error (m).
    pub position_tolerance: f64,
    /// Tolerance on the norm of the masked orientation error (rad).
    pub orientation_tolerance: f64,
    /// Initial damping λ of (J Jᵀ + λ² I) y = e; adapted as the solver goes.
    pub initial_damping: f64,
    /// Largest change of any joint in one iteration (rad or m).
    pub max_step: f64,
}

impl Default for IkOptions {
    fn default() -> Self {
        IkOptions {
            mask: [true; 6],
            max_iterations: 40,
            restarts: 15,
            position_tolerance: 1e-10,
            orientation_tolerance: 1e-10,
            initial_damping: 1e-2,
            max_step: 0.5,
        }
    }
}

impl IkOptions {
    /// Full pose: position and orientation.
    pub fn full_pose() -> Self {
        IkOptions::default()
    }

    /// Position and yaw (rotation about world z): the four task rows of a SCARA.
    pub fn position_and_yaw() -> Self {
        IkOptions {
            mask: [true, true, true, false, false, true],
            ..IkOptions::default()
        }
    }

    /// Position only.
    pub fn position_only() -> Self {
        IkOptions {
            mask: [true, true, true, false, false, false],
            ..IkOptions::default()
        }
    }
}

/// A configuration whose frame pose matches the target on the masked rows.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSolution {
    /// Joint positions (within limits).
    pub q: DVector<f64>,
    /// Iterations used, over all attempts.
    pub iterations: usize,
    /// Norm of the masked position error (m).
    pub position_error: f64,
    /// Norm of the masked orientation error (rad, world-axis rotation vector).
    pub orientation_error: f64,
}

/// Why no solution was found.
#[derive(Debug, Clone, PartialEq)]
pub enum IkFailureKind {
    /// The error stopped falling (a nonzero minimum or plateau) away from joint limits: out of reach.
    Unreachable,
    /// Joints (indices in q) held at a limit that the target lies beyond.
    JointLimit {
        /// Joints at a limit that block progress.
        joints: Vec<usize>,
    },
    /// Iterations ran out near a singular configuration.
    Singular,
    /// Iterations ran out while the error was still decreasing.
    MaxIterations,
    /// Bad arguments (wrong length, unknown frame, foreign Data, non-finite numbers).
    InvalidInput(String),
}

impl fmt::Display for IkFailureKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IkFailureKind::Unreachable => write!(f, "target unreachable"),
            IkFailureKind::JointLimit { joints } => {
                write!(f, "blocked by limits of joints {joints:?}")
            }
            IkFailureKind::Singular => write!(f, "stuck near a singular configuration"),
            IkFailureKind::MaxIterations => write!(f, "no convergence within the iteration limit"),
            IkFailureKind::InvalidInput(m) => write!(f, "invalid input: {m}"),
        }
    }
}

/// A failed IK solve: why, the best configuration found, and its residual.
#[derive(Debug, Clone, PartialEq)]
pub struct IkFailure {
    /// Why.
    pub kind: IkFailureKind,
    /// Best configuration found (smallest error).
    pub q: DVector<f64>,
    /// Iterations used, over all attempts.
    pub iterations: usize,
    /// Norm of the masked position error at `q` (m).
    pub position_error: f64,
    /// Norm of the masked orientation error at `q` (rad).
    pub orientation_error: f64,
}

impl fmt::Display for IkFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "IK failed: {} after {} iterations (position error {:.3e} m, orientation error {:.3e} rad)",
            self.kind, self.iterations, self.position_error, self.orientation_error
        )
    }
}

impl std::error::Error for IkFailure {}

/// λ² bounds of the adaptive damping.
const LAMBDA2_MIN: f64 = 1e-16;
const LAMBDA2_MAX: f64 = 1e10;
/// Iterations over which the cost must fall by more than `PLATEAU_DECREASE` (relative).
const PLATEAU_WINDOW: usize = 8;
const PLATEAU_DECREASE: f64 = 1e-4;

enum Outcome {
    Converged,
    Failed(IkFailureKind),
}

struct Attempt {
    outcome: Outcome,
    iterations: usize,
    cost: f64,
    position_error: f64,
    orientation_error: f64,
}

/// The IK target with the frame and options.
struct Task<'a> {
    frame: usize,
    rot: Matrix3<f64>,
    pos: Vector3<f64>,
    opt: &'a IkOptions,
}

/// Norms of the position and orientation parts of a task error.
pub(crate) fn norms(e: &Vector6<f64>) -> (f64, f64) {
    (e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm())
}

/// The task error e = (p* − p, log(R* Rᵀ)) of a frame at (r, o) against the target
/// (rot, pos), zero on the rows `mask` leaves out.
pub(crate) fn masked_error(
    mask: &[bool; 6],
    rot: &Matrix3<f64>,
    pos: &Vector3<f64>,
    r: &Matrix3<f64>,
    o: &Vector3<f64>,
) -> Vector6<f64> {
    let dp = pos - o;
    let dr = rotation_log(&(rot * r.transpose()));
    let mut e = Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z);
    for (k, &on) in mask.iter().enumerate() {
        if !on {
            e[k] = 0.0;
        }
    }
    e
}

/// True if a rotational joint's range spans a full turn, so q ± 2π stays inside it.
fn wraps(j: &Joint) -> bool {
    j.kind.is_rotational() && j.limits.upper - j.limits.lower >= std::f64::consts::TAU
}

/// `x` brought into the limits: by a full turn where that lands inside (same pose), else clamped.
fn wrap_or_clamp(j: &Joint, x: f64) -> f64 {
    let l = &j.limits;
    if wraps(j) {
        if x > l.upper && x - std::f64::consts::TAU >= l.lower {
            return x - std::f64::consts::TAU;
        }
        if x < l.lower && x + std::f64::consts::TAU <= l.upper {
            return x + std::f64::consts::TAU;
        }
    }
    l.clamp(x)
}

/// At a limit and pushed outwards by `d`, with no full turn to escape by.
fn held(j: &Joint, q: f64, d: f64) -> bool {
    !wraps(j) && ((d > 0.0 && at_upper(j, q)) || (d < 0.0 && at_lower(j, q)))
}

fn at_upper(j: &Joint, q: f64) -> bool {
    q >= j.limits.upper - 1e-12 * (1.0 + j.limits.upper.abs())
}

fn at_lower(j: &Joint, q: f64) -> bool {
    q <= j.limits.lower + 1e-12 * (1.0 + j.limits.lower.abs())
}

/// Minimal seeded generator (SplitMix64) for reproducible restarts.
struct SplitMix(u64);

impl SplitMix {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

impl Model {
    /// Joint positions that put `frame` at `target` (world) on the rows of `options.mask`.
    ///
    /// Levenberg–Marquardt on e = (p* − p, log(R* Rᵀ)) from `q_start` (clamped into the limits),
    /// joints at a limit are held there when the step would push them out; if the warm start
    /// fails, `options.restarts` more attempts start from seeded random configurations. The
    /// search allocates nothing; the returned `q` is the one allocation. On return, `data`
    /// holds the kinematics of the returned configuration.
    ///
    /// The damping follows Nielsen's gain-ratio update (Madsen, Nielsen & Tingleff, *Methods
    /// for non-linear least squares problems*, 2004, §3.2).
    ///
    /// ```
    /// use std::path::Path;
    /// use coarm_robot::{IkOptions, Model, rotation_log};
    ///
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/puma560.urdf");
    /// let puma = Model::from_urdf_file(Path::new(path))?;
    /// let tool = puma.frame("tool").expect("tool link");
    /// let mut data = puma.new_data();
    /// // A reachable target: the tool pose at a known configuration.
    /// let q_goal = [0.3, -0.4, -0.8, 0.2, -0.6, 1.1];
    /// puma.forward_kinematics(&mut data, &q_goal)?;
    /// let target = data.frame_pose(tool)?;
    ///
    /// let start = [0.4, -0.3, -0.9, 0.3, -0.5, 1.0];
    /// let sol = puma
    ///     .inverse_kinematics(&mut data, tool, &target, &start, &IkOptions::full_pose())
    ///     .expect("reachable");
    /// // The solution's own forward kinematics puts the tool on the target.
    /// puma.forward_kinematics(&mut data, sol.q.as_slice())?;
    /// let reached = data.frame_pose(tool)?;
    /// assert!((reached.translation.vector - target.translation.vector).norm() < 1e-9);
    /// let turn = reached.rotation.to_rotation_matrix() * target.rotation.to_rotation_matrix().inverse();
    /// assert!(rotation_log(turn.matrix()).norm() < 1e-9);
    /// # Ok::<(), coarm_robot::RobotError>(())
    /// ```
    pub fn inverse_kinematics(
        &self,
        data: &mut Data,
        frame: FrameId,
        target: &Isometry3<f64>,
        q_start: &[f64],
        options: &IkOptions,
    ) -> Result<IkSolution, IkFailure> {
        let invalid = |m: String| IkFailure {
            kind: IkFailureKind::InvalidInput(m),
            q: DVector::from_column_slice(q_start),
            iterations: 0,
            position_error: f64::NAN,
            orientation_error: f64::NAN,
        };
        let task = self
            .ik_task(data, frame, target, q_start, options)
            .map_err(invalid)?;
        let mut rng = SplitMix(0x00C0_A2A0_1234_5678);
        let mut iterations = 0;
        let mut best: Option<Attempt> = None;
        for attempt in 0..=options.restarts {
            self.ik_seed(&mut data.ik.q, attempt, q_start, &mut rng);
            let a = self.ik_attempt(&mut data.kin, &mut data.ik, &task);
            iterations += a.iterations;
            if let Outcome::Converged = a.outcome {
                return Ok(IkSolution {
                    q: data.ik.q.clone(),
                    iterations,
                    position_error: a.position_error,
                    orientation_error: a.orientation_error,
                });
            }
            if best.as_ref().is_none_or(|b| a.cost < b.cost) {
                data.ik.best.copy_from(&data.ik.q);
                best = Some(a);
            }
        }
        self.fk_bodies(&mut data.kin, data.ik.best.as_slice());
        let Some(best) = best else {
            return Err(invalid("no attempt was made".into()));
        };
        let kind = match best.outcome {
            Outcome::Failed(k) => k,
            Outcome::Converged => IkFailureKind::MaxIterations,
        };
        Err(IkFailure {
            kind,
            q: data.ik.best.clone(),
            iterations,
            position_error: best.position_error,
            orientation_error: best.orientation_error,
        })
    }

    /// The checked task: `data` ours, `q_start` of length dof and finite, `frame` ours, `target` finite.
    fn ik_task<'a>(
        &self,
        data: &Data,
        frame: FrameId,
        target: &Isometry3<f64>,
        q_start: &[f64],
        options: &'a IkOptions,
    ) -> Result<Task<'a>, String> {
        self.check_q(data, q_start).map_err(|e| e.to_string())?;
        let f = self.frame_index(frame).map_err(|e| e.to_string())?;
        if q_start.iter().any(|x| !x.is_finite()) {
            return Err("q_start has a non-finite entry".into());
        }
        let rot = target.rotation.to_rotation_matrix().into_inner();
        let pos = target.translation.vector;
        if rot.iter().chain(pos.iter()).any(|x| !x.is_finite()) {
            return Err("target pose has a non-finite entry".into());
        }
        Ok(Task {
            frame: f,
            rot,
            pos,
            opt: options,
        })
    }

    /// Start of attempt `attempt` into `q`: the warm start clamped into the limits first,
    /// then seeded random points (uniform in the limits; ±π or ±0.5 m around the warm start
    /// for a joint without them).
    fn ik_seed(&self, q: &mut DVector<f64>, attempt: usize, q_start: &[f64], rng: &mut SplitMix) {
        for (j, joint) in self.joints().iter().enumerate() {
            let l = &joint.limits;
            q[j] = if attempt == 0 {
                l.clamp(q_start[j])
            } else if l.has_position_limits() {
                l.lower + rng.uniform() * (l.upper - l.lower)
            } else {
                let span = if joint.kind.is_rotational() {
                    std::f64::consts::PI
                } else {
                    0.5
                };
                l.clamp(q_start[j] + (2.0 * rng.uniform() - 1.0) * span)
            };
        }
    }

    /// Masked task error at q (runs forward kinematics).
    fn ik_error(&self, kin: &mut Kin, q: &[f64], task: &Task<'_>) -> Vector6<f64> {
        self.fk_bodies(kin, q);
        let (r, o) = self.frame_world(kin, task.frame);
        masked_error(&task.opt.mask, &task.rot, &task.pos, &r, &o)
    }

    /// Masked Jacobian at the current kinematics.
    fn ik_jacobian(&self, kin: &Kin, jac: &mut Matrix6xX<f64>, task: &Task<'_>) {
        self.jacobian_into(kin, task.frame, jac);
        for (k, &on) in task.opt.mask.iter().enumerate() {
            if !on {
                jac.row_mut(k).fill(0.0);
            }
        }
    }

    /// Damped step into `ik.dq`, holding joints at a limit that the step would push out.
    fn ik_step(&self, ik: &mut IkWork, e: &Vector6<f64>, lambda2: f64, task: &Task<'_>) -> bool {
        let n = self.dof();
        ik.blocked.fill(false);
        for _ in 0..=n {
            let mut a = Matrix6::identity() * lambda2;
            for j in 0..n {
                if !ik.blocked[j] {
                    let c = ik.jac.fixed_view::<6, 1>(0, j);
                    a += c * c.transpose();
                }
            }
            for (k, &on) in task.opt.mask.iter().enumerate() {
                if !on {
                    a[(k, k)] = 1.0;
                }
            }
            let Some(ch) = a.cholesky() else {
                return false;
            };
            let y = ch.solve(e);
            let mut changed = false;
            for (j, joint) in self.joints().iter().enumerate() {
                if ik.blocked[j] {
                    ik.dq[j] = 0.0;
                    continue;
                }
                let d = ik.jac.column(j).dot(&y);
                ik.dq[j] = d;
                if held(joint, ik.q[j], d) {
                    ik.blocked[j] = true;
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
        let m = ik.dq.amax();
        if !m.is_finite() {
            return false;
        }
        if m > task.opt.max_step {
            ik.dq *= task.opt.max_step / m;
        }
        true
    }

    /// Gradient Jᵀe into `ik.dq`; returns (norm over joints free to move, scale |J| |e|).
    fn ik_gradient(&self, ik: &mut IkWork, e: &Vector6<f64>) -> (f64, f64) {
        let mut free = 0.0;
        for (j, joint) in self.joints().iter().enumerate() {
            let g = ik.jac.column(j).dot(e);
            ik.dq[j] = g;
            if !held(joint, ik.q[j], g) {
                free += g * g;
            }
        }
        (free.sqrt(), ik.jac.norm() * e.norm())
    }

    /// One Levenberg–Marquardt run from `ik.q`; leaves its final configuration in `ik.q`.
    fn ik_attempt(&self, kin: &mut Kin, ik: &mut IkWork, task: &Task<'_>) -> Attempt {
        let opt = task.opt;
        let mut lm = Lm::new(self.ik_error(kin, ik.q.as_slice(), task), opt);
        loop {
            let (pe, oe) = norms(&lm.e);
            if pe <= opt.position_tolerance && oe <= opt.orientation_tolerance {
                return Attempt {
                    outcome: Outcome::Converged,
                    iterations: lm.it,
                    cost: lm.cost,
                    position_error: pe,
                    orientation_error: oe,
                };
            }
            if lm.it >= opt.max_iterations || lm.stalled {
                break;
            }
            if lm.on_plateau() {
                lm.stalled = true;
                continue;
            }
            lm.it += 1;
            self.ik_iteration(kin, ik, task, &mut lm);
        }
        let kind = self.ik_diagnose(kin, ik, task, &lm);
        let (pe, oe) = norms(&lm.e);
        Attempt {
            outcome: Outcome::Failed(kind),
            iterations: lm.it,
            cost: lm.cost,
            position_error: pe,
            orientation_error: oe,
        }
    }

    /// One damped step from `ik.q`: taken if it lowers the cost, else the damping grows.
    fn ik_iteration(&self, kin: &mut Kin, ik: &mut IkWork, task: &Task<'_>, lm: &mut Lm) {
        if !lm.jac_current {
            // The kinematics in `kin` are those of ik.q here.
            self.ik_jacobian(kin, &mut ik.jac, task);
            lm.jac_current = true;
            let (g_free, scale) = self.ik_gradient(ik, &lm.e);
            if g_free <= 1e-12 * scale {
                lm.stalled = true;
                return;
            }
        }
        if !self.ik_step(ik, &lm.e, lm.mu, task) {
            lm.reject();
            return;
        }
        let jdq = &ik.jac * &ik.dq;
        let predicted = 2.0 * lm.e.dot(&jdq) - jdq.norm_squared();
        for (j, joint) in self.joints().iter().enumerate() {
            ik.trial[j] = wrap_or_clamp(joint, ik.q[j] + ik.dq[j]);
        }
        let et = self.ik_error(kin, ik.trial.as_slice(), task);
        let ct = et.norm_squared();
        if ct < lm.cost {
            std::mem::swap(&mut ik.q, &mut ik.trial);
            lm.accept(et, ct, predicted);
        } else {
            lm.reject();
        }
    }

    /// Why a run that ended at `ik.q` without converging failed: joints blocked at a limit,
    /// a plateau (unreachable), a singular Jacobian or, failing those, too few iterations.
    fn ik_diagnose(
        &self,
        kin: &mut Kin,
        ik: &mut IkWork,
        task: &Task<'_>,
        lm: &Lm,
    ) -> IkFailureKind {
        // Still falling by under 1 % over the last window when the iterations ran out
        // counts as a plateau too.
        let old = lm.recent[lm.it % PLATEAU_WINDOW];
        let plateau = lm.stalled || old - lm.cost <= 1e-2 * lm.cost;
        self.fk_bodies(kin, ik.q.as_slice());
        self.ik_jacobian(kin, &mut ik.jac, task);
        let (g_free, scale) = self.ik_gradient(ik, &lm.e);
        let blocked: Vec<usize> = self
            .joints()
            .iter()
            .enumerate()
            .filter(|&(j, joint)| {
                let g = ik.dq[j];
                g.abs() > 1e-8 * scale && held(joint, ik.q[j], g)
            })
            .map(|(j, _)| j)
            .collect();
        if !blocked.is_empty() {
            IkFailureKind::JointLimit { joints: blocked }
        } else if plateau || g_free <= 1e-8 * scale {
            IkFailureKind::Unreachable
        } else if self.masked_singular(&ik.jac, task) {
            IkFailureKind::Singular
        } else {
            IkFailureKind::MaxIterations
        }
    }

    /// True if the masked Jacobian's smallest singular value is under 1e-4 of its largest
    /// (eigenvalues of J Jᵀ under 1e-8 of the largest).
    fn masked_singular(&self, jac: &Matrix6xX<f64>, task: &Task<'_>) -> bool {
        let mut jjt = Matrix6::zeros();
        for j in 0..self.dof() {
            let c = jac.fixed_view::<6, 1>(0, j);
            jjt += c * c.transpose();
        }
        let top = jjt.diagonal().max().max(f64::MIN_POSITIVE);
        for (k, &on) in task.opt.mask.iter().enumerate() {
            if !on {
                jjt[(k, k)] = top;
            }
        }
        let eig = jjt.symmetric_eigenvalues();
        eig.min() <= 1e-8 * eig.max()
    }
}

/// The state of one Levenberg–Marquardt run.
struct Lm {
    /// Masked task error and its squared norm (the cost) at the current configuration.
    e: Vector6<f64>,
    cost: f64,
    /// Damping μ = λ² and its growth factor ν (Nielsen's update).
    mu: f64,
    nu: f64,
    /// The Jacobian in `IkWork::jac` is that of the current configuration.
    jac_current: bool,
    /// No further progress is expected.
    stalled: bool,
    /// Costs of the last `PLATEAU_WINDOW` iterations, as a ring.
    recent: [f64; PLATEAU_WINDOW],
    /// Iterations done.
    it: usize,
}

impl Lm {
    fn new(e: Vector6<f64>, opt: &IkOptions) -> Lm {
        Lm {
            e,
            cost: e.norm_squared(),
            mu: (opt.initial_damping * opt.initial_damping).clamp(LAMBDA2_MIN, LAMBDA2_MAX),
            nu: 2.0,
            jac_current: false,
            stalled: false,
            recent: [f64::INFINITY; PLATEAU_WINDOW],
            it: 0,
        }
    }

    /// Records the cost; true if it fell by no more than `PLATEAU_DECREASE` (relative) over
    /// the window: a local minimum.
    fn on_plateau(&mut self) -> bool {
        let slot = self.it % PLATEAU_WINDOW;
        let old = self.recent[slot];
        self.recent[slot] = self.cost;
        old - self.cost <= PLATEAU_DECREASE * self.cost
    }

    /// A step to error `e` of cost `cost` was taken; `predicted` is the decrease the linear
    /// model promised. The damping shrinks by the gain ratio ρ.
    fn accept(&mut self, e: Vector6<f64>, cost: f64, predicted: f64) {
        let rho = (self.cost - cost) / predicted.max(f64::MIN_POSITIVE);
        self.e = e;
        self.cost = cost;
        self.jac_current = false;
        self.mu = (self.mu * (1.0 / 3.0f64).max(1.0 - (2.0 * rho - 1.0).powi(3))).max(LAMBDA2_MIN);
        self.nu = 2.0;
    }

    /// No step was taken: more damping; past `LAMBDA2_MAX` the run has stalled.
    fn reject(&mut self) {
        self.mu *= self.nu;
        self.nu *= 2.0;
        self.stalled = self.mu > LAMBDA2_MAX;
    }
}
