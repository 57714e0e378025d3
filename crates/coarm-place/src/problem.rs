//! One placement problem: the scene, its arms' robots, which arms may move, and the
//! evaluation of a base pose — one arm alone, or every arm together — by coarm-carry's
//! `check` (the same pipeline and report as `coarm check`).

use crate::PlaceError;
use crate::assess::{Assessment, Requirements, assess};
use crate::pose::BasePose;
use crate::reach::Workspace;
use coarm_carry::check::check_with;
use coarm_carry::collide::ColliderCache;
use coarm_carry::xi::{XiChoice, resolve, shares};
use coarm_carry::{Rig, grasp_pose};
use coarm_robot::PackagePath;
use coarm_scene::{Scene, XiPolicy};
use nalgebra::{Vector2, Vector3};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Samples along the trajectory while searching (the final check uses the scene's step).
pub const SEARCH_SAMPLES: f64 = 40.0;

/// The scene to place and everything its evaluations share (read by every thread).
pub struct Problem<'a> {
    scene: &'a Scene,
    rigs: Vec<Rig>,
    /// Each arm's base as the search starts: the scene's, on the floor when one is given.
    pub start: Vec<BasePose>,
    /// Arms the search moves (indices into the scene's arms).
    pub movable: Vec<usize>,
    /// What every placement must meet.
    pub req: Requirements,
    /// Each arm's workspace (from its kinematics).
    pub workspaces: Vec<Workspace>,
    /// The shares an arm is assessed at when it is evaluated alone.
    pub reference_xi: Vec<f64>,
    packages: PackagePath,
    /// Collision geometry, read once for every evaluation (and thread).
    colliders: ColliderCache,
    /// Sample step while searching.
    pub search_dt: f64,
    evaluated: AtomicUsize,
    centre: Vector2<f64>,
}

impl<'a> Problem<'a> {
    /// The problem of placing the arms named in `arms` (every arm when empty), on the
    /// floor at height `floor` when given, else at each base's height in the scene.
    pub fn new(
        scene: &'a Scene,
        arms: &[String],
        floor: Option<f64>,
        req: Requirements,
    ) -> Result<Problem<'a>, PlaceError> {
        check_options(floor, &req)?;
        let rigs = coarm_carry::rigs(scene)?;
        let movable = if arms.is_empty() {
            (0..scene.arms.len()).collect()
        } else {
            arms.iter()
                .map(|name| {
                    scene
                        .arms
                        .iter()
                        .position(|a| &a.name == name)
                        .ok_or_else(|| PlaceError::UnknownArm {
                            name: name.clone(),
                            arms: scene
                                .arms
                                .iter()
                                .map(|a| a.name.as_str())
                                .collect::<Vec<_>>()
                                .join(", "),
                        })
                })
                .collect::<Result<Vec<_>, _>>()?
        };
        let start = scene
            .arms
            .iter()
            .enumerate()
            .map(|(i, a)| {
                let mut p = BasePose::of(&a.robot.as_ref().expect("a rig has a robot").base);
                if let (Some(z), true) = (floor, movable.contains(&i)) {
                    p.z = z;
                }
                p
            })
            .collect();
        let m = scene.arms.len();
        let reference_xi = match scene.fixed_xi() {
            Some(xi) => xi,
            // A derived policy: the shares it gives the scene as written, when it can.
            None => shares(scene, &rigs).map_or_else(|_| vec![1.0 / m as f64; m], |s| s.xi),
        };
        let duration = scene.trajectory.end() - scene.trajectory.start();
        let object = scene
            .trajectory
            .state_at(scene.trajectory.start())
            .expect("the start is on the trajectory");
        Ok(Problem {
            scene,
            workspaces: rigs.iter().map(Workspace::of).collect(),
            rigs,
            start,
            movable,
            req,
            reference_xi,
            packages: PackagePath::with_environment(&[]),
            colliders: ColliderCache::default(),
            search_dt: (duration / SEARCH_SAMPLES).max(scene.dt),
            evaluated: AtomicUsize::new(0),
            centre: object.position.xy(),
        })
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        self.scene
    }

    /// Base poses evaluated so far.
    pub fn evaluated(&self) -> usize {
        self.evaluated.load(Ordering::Relaxed)
    }

    /// Arm i's grasp origin at the start (world).
    pub fn grasp_at_start(&self, i: usize) -> Vector3<f64> {
        let object = self
            .scene
            .trajectory
            .state_at(self.scene.trajectory.start())
            .expect("the start is on the trajectory")
            .pose();
        grasp_pose(&object, &self.scene.arms[i].grasp)
            .translation
            .vector
    }

    /// Whether a base may stand there: outside the keep-out disc around the object.
    pub fn allowed(&self, pose: &BasePose) -> bool {
        (Vector2::new(pose.x, pose.y) - self.centre).norm() >= self.req.keep_out
    }

    /// The scene with every base at `poses`.
    pub fn placed(&self, poses: &[BasePose]) -> Scene {
        let mut scene = self.scene.clone();
        for (arm, pose) in scene.arms.iter_mut().zip(poses) {
            arm.robot.as_mut().expect("a rig has a robot").base = pose.isometry();
        }
        scene
    }

    fn rig_at(&self, i: usize, pose: &BasePose) -> Rig {
        let mut rig = self.rigs[i].clone();
        rig.model = rig.model.with_base(pose.isometry());
        rig
    }

    /// Arm i alone at `pose`, its grasp wrench that of Eqs. (4)–(6) for its own stick
    /// (it does not depend on the other arms' grasps), at its reference share: every
    /// requirement that concerns it and its own margin.
    pub fn assess_arm(&self, i: usize, pose: &BasePose, dt: f64) -> Assessment {
        self.evaluated.fetch_add(1, Ordering::Relaxed);
        let mut alone = self.scene.clone();
        let mut arm = alone.arms.swap_remove(i);
        arm.robot.as_mut().expect("a rig has a robot").base = pose.isometry();
        alone.arms = vec![arm];
        alone.xi = XiPolicy::Given(vec![1.0]);
        let rig = [self.rig_at(i, pose)];
        let (packages, colliders) = (&self.packages, &self.colliders);
        match check_with(&alone, &rig, &[1.0], dt, packages, colliders, |_, _| {}) {
            Ok(report) => assess(&report, &self.reference_xi[i..=i], &self.req),
            Err(e) => Assessment::unreachable(e.to_string()),
        }
    }

    /// Every arm at `poses`, with the shares the scene's policy gives them (its best
    /// ones when none is feasible): the carry as `coarm check` sees it.
    pub fn assess_all(&self, poses: &[BasePose], dt: f64) -> Assessment {
        self.evaluated.fetch_add(1, Ordering::Relaxed);
        let scene = self.placed(poses);
        let rigs: Vec<Rig> = poses
            .iter()
            .enumerate()
            .map(|(i, p)| self.rig_at(i, p))
            .collect();
        let report = match check_with(
            &scene,
            &rigs,
            &self.reference_xi,
            dt,
            &self.packages,
            &self.colliders,
            |_, _| {},
        ) {
            Ok(report) => report,
            Err(e) => return Assessment::unreachable(e.to_string()),
        };
        let xi = match resolve(&scene, &report.evidence) {
            Ok(xi) | Err(XiChoice::Feasible { xi, .. }) => xi,
            Err(XiChoice::Infeasible { best_xi, .. }) => best_xi,
        };
        assess(&report, &xi, &self.req)
    }

    /// Whether the arms interact through more than collisions: the scene's policy derives
    /// the shares from every arm's torques, so one arm's base changes another's share.
    pub fn shares_couple(&self) -> bool {
        self.scene.fixed_xi().is_none()
    }
}

fn check_options(floor: Option<f64>, req: &Requirements) -> Result<(), PlaceError> {
    let bad = |option: &'static str, expected: &str, found: f64| PlaceError::Option {
        option,
        expected: expected.into(),
        found: found.to_string(),
    };
    if let Some(z) = floor.filter(|z| !z.is_finite()) {
        return Err(bad("--floor", "a finite height (m)", z));
    }
    if !(req.keep_out.is_finite() && req.keep_out >= 0.0) {
        return Err(bad("--keep-out", "a distance ≥ 0 (m)", req.keep_out));
    }
    if !(req.min_sigma.is_finite() && req.min_sigma >= 0.0) {
        return Err(bad("--min-sigma", "a singular value ≥ 0", req.min_sigma));
    }
    if !(0.0..0.5).contains(&req.joint_margin) {
        return Err(bad(
            "--joint-margin",
            "a fraction of each joint's range in [0, 0.5)",
            req.joint_margin,
        ));
    }
    Ok(())
}
