//! Collisions along a carry: between links of different arms, and between an arm's
//! links and the object (the links that move with the tool, which hold the object,
//! excepted). Shapes are the URDFs' collision primitives, their collision meshes' convex
//! hulls and the object's box.
//!
//! Two arms that are chains of one robot (the same URDF, base and root, as Baxter's two
//! arms) share its fixed parts, and each arm's model holds the other arm as a rigid copy
//! at its locked values, not where it is: for such a pair only the links that move in
//! each are tested against each other.

use crate::{ArmRef, CarryError, Rig, Sample};
use coarm_robot::parry3d_f64::shape::SharedShape;
use coarm_robot::{Collider, Data, PackagePath, rigid_with, shapes_overlap};
use coarm_scene::Scene;
use nalgebra::Isometry3;

/// Two bodies found overlapping.
#[derive(Debug, Clone, PartialEq)]
pub struct Contact {
    /// `arm/link`.
    pub a: String,
    /// `arm/link`, or `object`.
    pub b: String,
    /// First time (s).
    pub first: f64,
    /// Samples in contact.
    pub samples: usize,
}

struct ArmShapes {
    collider: Collider,
    /// Per shape: moves with the tool (may touch the object).
    holds: Vec<bool>,
    /// Per shape: carried by a joint of the arm (not fixed to its base).
    moves: Vec<bool>,
    /// The robot this arm is a chain of: URDF, base pose, root link.
    robot: (std::path::PathBuf, Isometry3<f64>, Option<String>),
    data: Data,
    poses: Vec<Isometry3<f64>>,
}

/// The collision geometry of a carry and the contacts seen so far.
pub struct Collisions {
    arms: Vec<ArmShapes>,
    object: Option<SharedShape>,
    /// Keyed by (arm, shape, arm or usize::MAX for the object, shape).
    found: Vec<((usize, usize, usize, usize), Contact)>,
    /// Geometry that is not checked (missing or unreadable meshes), as
    /// `arm link: file (why)`.
    pub unchecked: Vec<String>,
}

impl Collisions {
    /// Reads every arm's collision geometry (meshes found through `packages`); the object
    /// is its `box`, if given.
    pub fn new(scene: &Scene, rigs: &[Rig], packages: &PackagePath) -> Result<Self, CarryError> {
        let mut unchecked = Vec::new();
        let mut arms = Vec::with_capacity(rigs.len());
        for (rig, arm) in rigs.iter().zip(&scene.arms) {
            let urdf = &arm.robot.as_ref().expect("a rig has a robot").urdf;
            let collider = Collider::from_urdf_file(urdf, &rig.model, packages).map_err(|e| {
                CarryError::Robot {
                    arm: ArmRef::new(&rig.name, &rig.location),
                    urdf: urdf.display().to_string(),
                    error: Box::new(e),
                }
            })?;
            let holding = rigid_with(&rig.model, rig.tool);
            let holds = collider
                .shapes
                .iter()
                .map(|s| holding.contains(&s.link))
                .collect();
            let moves = collider
                .shapes
                .iter()
                .map(|s| {
                    let frame = rig.model.frame(&s.link);
                    frame.is_some_and(|f| rig.model.frame_joint(f).is_some())
                })
                .collect();
            let robot = arm.robot.as_ref().expect("a rig has a robot");
            let robot = (robot.urdf.clone(), robot.base, robot.root.clone());
            unchecked.extend(
                collider
                    .unchecked
                    .iter()
                    .map(|u| format!("{} {u}", rig.name)),
            );
            arms.push(ArmShapes {
                collider,
                holds,
                moves,
                robot,
                data: rig.model.new_data(),
                poses: Vec::new(),
            });
        }
        let object = scene
            .object_box
            .map(|b| SharedShape::cuboid(b.x / 2.0, b.y / 2.0, b.z / 2.0));
        Ok(Collisions {
            arms,
            object,
            found: Vec::new(),
            unchecked,
        })
    }

    /// Checks one sample.
    pub fn add(&mut self, rigs: &[Rig], sample: &Sample) -> Result<(), CarryError> {
        let t = sample.object.t;
        for ((a, rig), arm) in self.arms.iter_mut().zip(rigs).zip(&sample.arms) {
            let eval = |e| CarryError::Evaluation {
                arm: rig.name.clone(),
                error: Box::new(e),
            };
            rig.model
                .forward_kinematics(&mut a.data, arm.q.as_slice())
                .map_err(eval)?;
            a.collider
                .world_poses(&a.data, &mut a.poses)
                .map_err(eval)?;
        }
        let object_pose = sample.object.pose();
        let mut hits = Vec::new();
        for i in 0..self.arms.len() {
            let ai = &self.arms[i];
            for (si, shape) in ai.collider.shapes.iter().enumerate() {
                for (j, aj) in self.arms.iter().enumerate().skip(i + 1) {
                    let one_robot = ai.robot == aj.robot;
                    if one_robot && !ai.moves[si] {
                        continue;
                    }
                    for (sj, other) in aj.collider.shapes.iter().enumerate() {
                        if one_robot && !aj.moves[sj] {
                            continue;
                        }
                        if shapes_overlap(&shape.shape, &ai.poses[si], &other.shape, &aj.poses[sj])
                        {
                            hits.push((i, si, j, sj));
                        }
                    }
                }
                if let Some(object) = &self.object
                    && !ai.holds[si]
                    && shapes_overlap(&shape.shape, &ai.poses[si], object, &object_pose)
                {
                    hits.push((i, si, usize::MAX, 0));
                }
            }
        }
        for key in hits {
            match self.found.iter_mut().find(|(k, _)| *k == key) {
                Some((_, c)) => c.samples += 1,
                None => {
                    let name = |arm: usize, shape: usize| {
                        format!(
                            "{}/{}",
                            rigs[arm].name, self.arms[arm].collider.shapes[shape].link
                        )
                    };
                    let b = if key.2 == usize::MAX {
                        "object".to_string()
                    } else {
                        name(key.2, key.3)
                    };
                    self.found.push((
                        key,
                        Contact {
                            a: name(key.0, key.1),
                            b,
                            first: t,
                            samples: 1,
                        },
                    ));
                }
            }
        }
        Ok(())
    }

    /// The contacts found, in the order first seen.
    pub fn contacts(&self) -> Vec<Contact> {
        self.found.iter().map(|(_, c)| c.clone()).collect()
    }
}
