//! Collisions along a carry: between links of different arms, and between an arm's
//! links and the object (the links that move with the tool, which hold the object,
//! excepted). Shapes are the URDFs' collision primitives, their collision meshes' convex
//! hulls and the object's box.
//!
//! Two arms that are chains of one robot (the same URDF, base and root, as Baxter's two
//! arms) share its fixed parts, and each arm's model holds the other arm as a rigid copy
//! at its locked values, not where it is: for such a pair only the links that move in
//! each are tested against each other.

use crate::run::evaluation;
use crate::{ArmRef, CarryError, Rig, Sample};
use coarm_robot::parry3d_f64::shape::SharedShape;
use coarm_robot::{Collider, Data, PackagePath, Sphere, rigid_with, shapes_intersect};
use coarm_scene::Scene;
use nalgebra::{Isometry3, Matrix3, Vector3};
use std::path::{Path, PathBuf};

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
    /// The robot this arm is a chain of (`held::robot_of_each_arm`).
    robot: usize,
    /// World bounding sphere of each shape at this sample.
    spheres: Vec<Sphere>,
    /// A sphere holding all of them.
    whole: Option<Sphere>,
}

/// The object's box in world: its pose and half extents, and a sphere holding it.
struct ObjectBox {
    shape: SharedShape,
    half: Vector3<f64>,
    pose: Isometry3<f64>,
    /// The pose's rotation as a matrix (turns world vectors into box axes, transposed).
    axes: Matrix3<f64>,
    sphere: Sphere,
}

impl ObjectBox {
    /// True when the sphere reaches into the box (distance from its center to the
    /// closest point of the box at most its radius).
    fn reached_by(&self, s: &Sphere) -> bool {
        let local = self.axes.tr_mul(&(s.center - self.pose.translation.vector));
        let outside = local.abs() - self.half;
        outside.map(|d| d.max(0.0)).norm_squared() <= s.radius * s.radius
    }
}

/// A sphere holding a set of spheres (`None` for none): the center of their box, the
/// largest reach from it.
fn enclosing(spheres: &[Sphere]) -> Option<Sphere> {
    let first = spheres.first()?;
    let (mut lo, mut hi) = (first.center, first.center);
    for s in spheres {
        let r = Vector3::repeat(s.radius);
        lo = lo.inf(&(s.center - r));
        hi = hi.sup(&(s.center + r));
    }
    let center = 0.5 * (lo + hi);
    let radius = spheres
        .iter()
        .map(|s| (s.center - center).norm() + s.radius)
        .fold(0.0, f64::max);
    Some(Sphere {
        center,
        radius: radius + 1e-9 * (1.0 + radius),
    })
}

/// The colliders read so far in one [`Collisions::new`]: a URDF shared by several arms
/// (a ring of one robot, Baxter's two arms) is read once. A collider is reused for an arm
/// whose model has the same frames in the same order, so that every shape's frame is
/// the same link.
#[derive(Default)]
struct ReadColliders {
    read: Vec<(PathBuf, Vec<String>, Collider)>,
}

impl ReadColliders {
    /// The collision geometry of `urdf` placed on `rig`'s model.
    fn of(
        &mut self,
        urdf: &Path,
        rig: &Rig,
        packages: &PackagePath,
    ) -> Result<Collider, CarryError> {
        let frames = || rig.model.frame_names();
        let same = |(path, names, _): &&(PathBuf, Vec<String>, Collider)| {
            path == urdf && names.iter().map(String::as_str).eq(frames())
        };
        if let Some((_, _, collider)) = self.read.iter().find(same) {
            return Ok(collider.clone());
        }
        let collider = Collider::from_urdf_file(urdf, &rig.model, packages).map_err(|e| {
            CarryError::Robot {
                arm: ArmRef::new(&rig.name, &rig.location),
                urdf: urdf.display().to_string(),
                error: Box::new(e),
            }
        })?;
        let names = frames().map(str::to_string).collect();
        self.read
            .push((urdf.to_path_buf(), names, collider.clone()));
        Ok(collider)
    }
}

/// Which pair a contact is between: (arm, shape, other arm or [`OBJECT`], its shape).
type PairKey = (usize, usize, usize, usize);

/// The "arm" index of the object in a [`PairKey`].
const OBJECT: usize = usize::MAX;

/// The collision geometry of a carry and the contacts seen so far.
///
/// Each sample, a broad phase keeps the pairs whose bounding spheres can touch: arms
/// whose enclosing spheres overlap, then the shapes of each that reach the other's
/// enclosing sphere, then their own spheres; a shape and the object when its sphere
/// reaches into the object's box. Only those pairs go to parry's exact test, so the
/// cost grows with the arms' neighbours, not with every pair of arms.
pub struct Collisions {
    arms: Vec<ArmShapes>,
    object: Option<ObjectBox>,
    found: Vec<(PairKey, Contact)>,
    /// This sample's overlapping pairs (reused).
    hits: Vec<PairKey>,
    /// Per arm pair, the shapes of each near the other (reused).
    near: (Vec<usize>, Vec<usize>),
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
        let robots = crate::held::robot_of_each_arm(scene);
        let mut read = ReadColliders::default();
        for ((rig, arm), &robot) in rigs.iter().zip(&scene.arms).zip(&robots) {
            let urdf = &arm.robot.as_ref().expect("a rig has a robot").urdf;
            let collider = read.of(urdf, rig, packages)?;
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
            unchecked.extend(
                collider
                    .unchecked
                    .iter()
                    .map(|u| format!("{} {u}", rig.name)),
            );
            arms.push(ArmShapes {
                spheres: Vec::with_capacity(collider.shapes.len()),
                collider,
                holds,
                moves,
                robot,
                whole: None,
            });
        }
        let object = scene.object_box.map(|b| {
            let half = Vector3::new(b.x, b.y, b.z) / 2.0;
            let shape = SharedShape::cuboid(half.x, half.y, half.z);
            ObjectBox {
                sphere: Sphere::bounding(&shape, &Isometry3::identity()),
                shape,
                half,
                pose: Isometry3::identity(),
                axes: Matrix3::identity(),
            }
        });
        Ok(Collisions {
            arms,
            object,
            found: Vec::new(),
            hits: Vec::new(),
            near: (Vec::new(), Vec::new()),
            unchecked,
        })
    }

    /// Checks one sample; `kinematics(i)` holds arm i's forward kinematics at the
    /// sample's q.
    pub fn add<'d>(
        &mut self,
        rigs: &[Rig],
        kinematics: impl Fn(usize) -> &'d Data,
        sample: &Sample,
    ) -> Result<(), CarryError> {
        let t = sample.object.t;
        for (i, (a, rig)) in self.arms.iter_mut().zip(rigs).enumerate() {
            a.collider
                .world_spheres(kinematics(i), &mut a.spheres)
                .map_err(|e| evaluation(rig, e))?;
            a.whole = enclosing(&a.spheres);
        }
        if let Some(object) = &mut self.object {
            object.pose = sample.object.pose();
            object.axes = object.pose.rotation.to_rotation_matrix().into_inner();
            object.sphere.center = object.pose.translation.vector;
        }
        self.hits.clear();
        for i in 0..self.arms.len() {
            for j in i + 1..self.arms.len() {
                self.arm_pair(rigs, &kinematics, i, j)?;
            }
            self.arm_and_object(rigs, &kinematics, i)?;
        }
        // The order the pairs were once tested in: arm, shape, then the other arm's
        // shapes and last the object.
        self.hits.sort_unstable();
        for k in 0..self.hits.len() {
            let key = self.hits[k];
            match self.found.iter_mut().find(|(f, _)| *f == key) {
                Some((_, c)) => c.samples += 1,
                None => {
                    let name = |arm: usize, shape: usize| {
                        format!(
                            "{}/{}",
                            rigs[arm].name, self.arms[arm].collider.shapes[shape].link
                        )
                    };
                    let b = if key.2 == OBJECT {
                        "object".to_string()
                    } else {
                        name(key.2, key.3)
                    };
                    let contact = Contact {
                        a: name(key.0, key.1),
                        b,
                        first: t,
                        samples: 1,
                    };
                    self.found.push((key, contact));
                }
            }
        }
        Ok(())
    }

    /// The overlapping shapes of arms i < j.
    fn arm_pair<'d>(
        &mut self,
        rigs: &[Rig],
        kinematics: &impl Fn(usize) -> &'d Data,
        i: usize,
        j: usize,
    ) -> Result<(), CarryError> {
        let (ai, aj) = (&self.arms[i], &self.arms[j]);
        let (Some(wi), Some(wj)) = (ai.whole, aj.whole) else {
            return Ok(());
        };
        if !wi.overlaps(&wj) {
            return Ok(());
        }
        // Arms of one robot: their fixed parts are one body, and each holds a rigid copy
        // of the other; only what moves is theirs to collide.
        let one_robot = ai.robot == aj.robot;
        let (near_i, near_j) = &mut self.near;
        near_i.clear();
        near_i.extend(
            (0..ai.spheres.len())
                .filter(|&s| (!one_robot || ai.moves[s]) && ai.spheres[s].overlaps(&wj)),
        );
        near_j.clear();
        near_j.extend(
            (0..aj.spheres.len())
                .filter(|&s| (!one_robot || aj.moves[s]) && aj.spheres[s].overlaps(&wi)),
        );
        for &si in near_i.iter() {
            for &sj in near_j.iter() {
                if !ai.spheres[si].overlaps(&aj.spheres[sj]) {
                    continue;
                }
                let pose_i = ai
                    .collider
                    .world_pose(kinematics(i), si)
                    .map_err(|e| evaluation(&rigs[i], e))?;
                let pose_j = aj
                    .collider
                    .world_pose(kinematics(j), sj)
                    .map_err(|e| evaluation(&rigs[j], e))?;
                let (a, b) = (&ai.collider.shapes[si].shape, &aj.collider.shapes[sj].shape);
                if shapes_intersect(a, &pose_i, b, &pose_j) {
                    self.hits.push((i, si, j, sj));
                }
            }
        }
        Ok(())
    }

    /// The shapes of arm i, other than those that hold the object, that overlap it.
    fn arm_and_object<'d>(
        &mut self,
        rigs: &[Rig],
        kinematics: &impl Fn(usize) -> &'d Data,
        i: usize,
    ) -> Result<(), CarryError> {
        let (Some(object), a) = (&self.object, &self.arms[i]) else {
            return Ok(());
        };
        if a.whole.is_none_or(|w| !w.overlaps(&object.sphere)) {
            return Ok(());
        }
        for (s, sphere) in a.spheres.iter().enumerate() {
            if a.holds[s] || !object.reached_by(sphere) {
                continue;
            }
            let pose = a
                .collider
                .world_pose(kinematics(i), s)
                .map_err(|e| evaluation(&rigs[i], e))?;
            if shapes_intersect(
                &a.collider.shapes[s].shape,
                &pose,
                &object.shape,
                &object.pose,
            ) {
                self.hits.push((i, s, OBJECT, 0));
            }
        }
        Ok(())
    }

    /// The contacts found, in the order first seen.
    pub fn contacts(&self) -> Vec<Contact> {
        self.found.iter().map(|(_, c)| c.clone()).collect()
    }
}
