//! The load on joints a carry holds still.
//!
//! An arm that is a chain of a bigger robot moves only the joints on its path root → tool;
//! the others are locked (`locked`, `lock`) or lie above its root. Each arm's check sees its
//! own moving joints only, so a locked joint that carries the arm (a torso lift, a torso
//! turn locked with `lock`, a joint between the URDF's root and the arm's `root`) is not
//! checked against its limit. Its torque is computable on the whole robot: with every arm
//! of that robot at its sample's q, q̇, q̈ and each held joint at its value, at rest,
//!
//! τ = ID(q, q̇, q̈) + Σ_i J_iᵀ w_i
//!
//! (the arms' grasp wrenches w_i applied at their tools, as in each arm's own τ), read at the
//! held joints. Friction adds nothing at a joint held at rest (`coarm_robot::sliding_direction`).
//! When two arms of one robot disagree (a joint that moves in both, a joint locked at two
//! values), there is no one configuration and the torque is not computed: [`HeldLoads::notes`]
//! says why.

use std::collections::BTreeMap;
use std::path::PathBuf;

use coarm_robot::{Data, FrameId, Model};
use coarm_scene::Scene;
use nalgebra::{DVector, Isometry3, Matrix6xX, Vector3, Vector6};

use crate::check::Peak;
use crate::run::evaluation as eval;
use crate::{ArmRef, CarryError, Rig, Sample};

/// A held joint that carries an arm: its name, the arms it carries, and the torque (N·m, or
/// N for a prismatic joint) it must hold.
#[derive(Debug, Clone, PartialEq)]
pub struct HeldJoint {
    /// Joint name in the URDF.
    pub name: String,
    /// The URDF.
    pub urdf: PathBuf,
    /// Arms whose chain (from the URDF's root to their tool) runs through it.
    pub arms: Vec<String>,
    /// The value it is held at (rad or m).
    pub value: f64,
    /// Peak |τ| and its time.
    pub torque: Peak,
    /// Its URDF effort limit, when given.
    pub effort_limit: Option<f64>,
}

impl HeldJoint {
    /// Peak |τ| over the effort limit, when there is one.
    pub fn utilisation(&self) -> Option<f64> {
        Some(self.torque.finite()? / self.effort_limit?)
    }
}

/// One robot that several arms (or one) are chains of.
struct Body {
    model: Model,
    data: Data,
    /// Per arm of this robot: its rig index, tool frame in `model`, and, per joint of the
    /// arm, the joint's index in `model`'s q.
    arms: Vec<(usize, FrameId, Vec<usize>)>,
    /// The held joints that carry an arm: index in q, and the index of their report.
    held: Vec<(usize, usize)>,
    q: DVector<f64>,
    qd: DVector<f64>,
    qdd: DVector<f64>,
    tau: DVector<f64>,
    jac: Matrix6xX<f64>,
}

/// The held joints of a carry and their peak torques so far.
pub struct HeldLoads {
    bodies: Vec<Body>,
    /// The held joints found, with their peaks.
    pub joints: Vec<HeldJoint>,
    /// Why some robot's held torques are not computed.
    pub notes: Vec<String>,
}

impl HeldLoads {
    /// Finds each robot's held joints that carry an arm. Robots none of whose held joints
    /// carry an arm (every arm starts at the URDF's root and locks nothing on its path)
    /// cost nothing per sample.
    pub fn new(scene: &Scene, rigs: &[Rig]) -> Result<HeldLoads, CarryError> {
        let mut groups: Vec<(Key, Vec<usize>)> = Vec::new();
        for (i, &g) in robot_of_each_arm(scene).iter().enumerate() {
            match groups.get_mut(g) {
                Some((_, members)) => members.push(i),
                None => groups.push((Key::of(&scene.arms[i]), vec![i])),
            }
        }
        let mut out = HeldLoads {
            bodies: Vec::new(),
            joints: Vec::new(),
            notes: Vec::new(),
        };
        for (key, members) in groups {
            let carries = members.iter().any(|&i| {
                let robot = scene.arms[i].robot.as_ref().expect("a rig has a robot");
                robot.root.is_some() || rigs[i].model.locked_joints().iter().any(|l| l.on_path)
            });
            if carries {
                out.add_robot(&key, &members, scene, rigs)?;
            }
        }
        Ok(out)
    }

    fn add_robot(
        &mut self,
        key: &Key,
        members: &[usize],
        scene: &Scene,
        rigs: &[Rig],
    ) -> Result<(), CarryError> {
        let first = &rigs[members[0]];
        let model = Model::from_urdf_file(&key.0).map_err(|e| CarryError::Robot {
            arm: ArmRef::new(&first.name, &first.location),
            urdf: key.0.display().to_string(),
            error: Box::new(e),
        })?;
        let names: Vec<&str> = members.iter().map(|&i| rigs[i].name.as_str()).collect();
        let robot = format!("{} (arms {})", key.0.display(), names.join(", "));
        // Who moves each joint, and where the others are held.
        let mut mover: BTreeMap<usize, usize> = BTreeMap::new();
        let mut arms = Vec::new();
        for &i in members {
            let mut index = Vec::new();
            for joint in rigs[i].model.joints() {
                let Some(j) = model.joint_index(&joint.name) else {
                    {
                        self.notes.push(format!(
                        "{robot}: joint '{}' of arm {} is not a moving joint of the whole robot: held torques not computed",
                        joint.name, rigs[i].name
                    ));
                        return Ok(());
                    }
                };
                if let Some(other) = mover.insert(j, i) {
                    {
                        self.notes.push(format!(
                        "{robot}: joint '{}' moves in arms {} and {}, each moving it on its own: no one configuration of the robot, held torques not computed (lock it in one of them with `lock`)",
                        joint.name, rigs[other].name, rigs[i].name
                    ));
                        return Ok(());
                    }
                }
                index.push(j);
            }
            let tool_name = rigs[i]
                .model
                .frame_name(rigs[i].tool)
                .expect("the tool frame");
            let tool = model
                .frame(tool_name)
                .expect("the whole robot has the arm's tool link");
            arms.push((i, tool, index));
        }
        let mut q = DVector::zeros(model.dof());
        for (j, joint) in model.joints().iter().enumerate() {
            if mover.contains_key(&j) {
                continue;
            }
            let mut values = members.iter().map(|&i| held_value(scene, &rigs[i], joint));
            let v = values.next().expect("a robot has an arm");
            if let Some(w) = values.find(|w| (w - v).abs() > 1e-12) {
                {
                    self.notes.push(format!(
                    "{robot}: joint '{}' is held at {v} by one arm and {w} by another: held torques not computed",
                    joint.name
                ));
                    return Ok(());
                }
            }
            q[j] = v;
        }
        // The whole robot's base: the arms' `root` link sits at their base pose.
        let root = match &key.2 {
            Some(root) => {
                let f = model
                    .frame(root)
                    .expect("the arm's root is a link of its URDF");
                let mut data = model.new_data();
                model
                    .forward_kinematics(&mut data, q.as_slice())
                    .map_err(|e| eval(first, e))?;
                data.frame_pose(f).map_err(|e| eval(first, e))?
            }
            None => Isometry3::identity(),
        };
        let model = model.with_base(key.1 * root.inverse());
        let mut data = model.new_data();
        let mut jac = Matrix6xX::zeros(model.dof());
        // The held joints on some arm's path: a non-zero column of that arm's Jacobian.
        let mut held = Vec::new();
        for (j, joint) in model.joints().iter().enumerate() {
            if mover.contains_key(&j) {
                continue;
            }
            let mut carried = Vec::new();
            for (i, tool, _) in &arms {
                model
                    .frame_jacobian(&mut data, q.as_slice(), *tool, &mut jac)
                    .map_err(|e| eval(first, e))?;
                if jac.column(j).iter().any(|&x| x != 0.0) {
                    carried.push(rigs[*i].name.clone());
                }
            }
            if carried.is_empty() {
                continue;
            }
            held.push((j, self.joints.len()));
            self.joints.push(HeldJoint {
                name: joint.name.clone(),
                urdf: key.0.clone(),
                arms: carried,
                value: q[j],
                torque: Peak::none(),
                effort_limit: joint.limits.effort,
            });
        }
        if held.is_empty() {
            return Ok(());
        }
        let n = model.dof();
        self.bodies.push(Body {
            model,
            data,
            arms,
            held,
            q,
            qd: DVector::zeros(n),
            qdd: DVector::zeros(n),
            tau: DVector::zeros(n),
            jac,
        });
        Ok(())
    }

    /// Adds one sample: each held joint's torque with the arms where the sample has them.
    pub fn add(
        &mut self,
        rigs: &[Rig],
        sample: &Sample,
        gravity: &Vector3<f64>,
    ) -> Result<(), CarryError> {
        let t = sample.object.t;
        for body in &mut self.bodies {
            for (i, _, index) in &body.arms {
                let arm = &sample.arms[*i];
                for (k, &j) in index.iter().enumerate() {
                    body.q[j] = arm.q[k];
                    body.qd[j] = arm.qd[k];
                    body.qdd[j] = arm.qdd[k];
                }
            }
            let first = &rigs[body.arms[0].0];
            let id = body
                .model
                .rnea(
                    &mut body.data,
                    body.q.as_slice(),
                    body.qd.as_slice(),
                    body.qdd.as_slice(),
                    gravity,
                    None,
                )
                .map_err(|e| eval(first, e))?;
            body.tau.copy_from(id);
            for (i, tool, _) in &body.arms {
                let arm = &sample.arms[*i];
                // The wrench the arm applies, moved from its grasp origin to its tool origin.
                let w = &arm.wrench_world;
                let lever = arm.grasp_pose.translation.vector - arm.tool_pose.translation.vector;
                let m = w.moment + lever.cross(&w.force);
                let at_tool = Vector6::new(w.force.x, w.force.y, w.force.z, m.x, m.y, m.z);
                body.model
                    .frame_jacobian(&mut body.data, body.q.as_slice(), *tool, &mut body.jac)
                    .map_err(|e| eval(first, e))?;
                body.tau.gemv_tr(1.0, &body.jac, &at_tool, 1.0);
            }
            for &(j, report) in &body.held {
                self.joints[report].torque.keep_max(body.tau[j].abs(), t);
            }
        }
        Ok(())
    }
}

/// Which robot an arm is a chain of: its URDF, base pose and root link.
#[derive(PartialEq)]
struct Key(PathBuf, Isometry3<f64>, Option<String>);

impl Key {
    fn of(arm: &coarm_scene::Arm) -> Key {
        let robot = arm.robot.as_ref().expect("a rig has a robot");
        Key(robot.urdf.clone(), robot.base, robot.root.clone())
    }
}

/// For each arm, the index of the robot it is a chain of, robots numbered in the order
/// their first arm comes: arms with the same URDF, base and root share one.
pub(crate) fn robot_of_each_arm(scene: &Scene) -> Vec<usize> {
    let mut robots: Vec<Key> = Vec::new();
    scene
        .arms
        .iter()
        .map(|arm| {
            let key = Key::of(arm);
            robots.iter().position(|k| *k == key).unwrap_or_else(|| {
                robots.push(key);
                robots.len() - 1
            })
        })
        .collect()
}

/// The value arm `rig` holds `joint` at: its locked value in the arm's model, else (above the
/// arm's root, or a branch the arm leaves out) the scene's `locked` value or 0, clamped.
fn held_value(scene: &Scene, rig: &Rig, joint: &coarm_robot::Joint) -> f64 {
    if let Some(l) = rig
        .model
        .locked_joints()
        .iter()
        .find(|l| l.name == joint.name)
    {
        return l.value;
    }
    let arm = scene.arms.iter().find(|a| a.name == rig.name);
    let asked = arm
        .and_then(|a| a.robot.as_ref())
        .and_then(|r| r.locked.get(&joint.name).copied())
        .unwrap_or(0.0);
    joint.limits.clamp(asked)
}
