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
use coarm_robot::{BodySpheres, Collider, Data, PackagePath, Sphere, rigid_with, shapes_intersect};
use coarm_scene::Scene;
use nalgebra::{Isometry3, Matrix3, Vector3};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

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
    /// Its bounding spheres in the bodies of this arm's model.
    in_bodies: BodySpheres,
    /// Per shape: moves with the tool (may touch the object).
    holds: Vec<bool>,
    /// Per shape: carried by a joint of the arm (not fixed to its base).
    moves: Vec<bool>,
    /// The robot this arm is a chain of (`held::robot_of_each_arm`).
    robot: usize,
    /// World bounding sphere of each shape at this sample.
    spheres: Vec<Sphere>,
    /// A sphere holding all of them (computed when a pair of this arm is tested).
    whole: Option<Sphere>,
    /// `whole` is this sample's.
    whole_fresh: bool,
    /// The centers of `spheres` at the last sample.
    last: Vec<Vector3<f64>>,
    /// How far any point of any shape can have moved since the first sample: the sum
    /// over samples of the longest step of a sphere's center.
    travel: f64,
}

/// A lower bound on the gap between two bodies' bounding spheres at some sample, and
/// each body's travel then: while the gap exceeds what both have travelled since, no
/// sphere of one reaches a sphere of the other and the pair needs no test.
#[derive(Clone, Copy)]
struct Clearance {
    gap: f64,
    travel: (f64, f64),
}

impl Clearance {
    /// Not known: the pair is tested.
    const UNKNOWN: Clearance = Clearance {
        gap: f64::NEG_INFINITY,
        travel: (0.0, 0.0),
    };

    /// True when the pair is still apart, the bodies having travelled `a` and `b`.
    fn holds(&self, a: f64, b: f64) -> bool {
        self.gap - (a - self.travel.0) - (b - self.travel.1) > CLEARANCE_MARGIN
    }
}

/// Distances below this (m) are not trusted to rule a pair out: far above the rounding
/// of the gaps and travels, far below any shape's size.
const CLEARANCE_MARGIN: f64 = 1e-9;

impl ArmShapes {
    /// This sample's enclosing sphere, when not computed yet.
    fn enclose(&mut self) {
        if !self.whole_fresh {
            self.whole = enclosing(&self.spheres);
            self.whole_fresh = true;
        }
    }

    /// Adds the longest step of a sphere's center since the last sample to the travel.
    fn advance(&mut self) {
        if self.last.len() == self.spheres.len() {
            let step = self
                .spheres
                .iter()
                .zip(&self.last)
                .map(|(s, c)| (s.center - c).norm_squared())
                .fold(0.0, f64::max)
                .sqrt();
            self.travel += step * (1.0 + 1e-12);
        }
        self.last.clear();
        self.last.extend(self.spheres.iter().map(|s| s.center));
    }
}

/// The object's box in world: its pose and half extents, and a sphere holding it.
struct ObjectBox {
    shape: SharedShape,
    half: Vector3<f64>,
    pose: Isometry3<f64>,
    /// The pose's rotation as a matrix (turns world vectors into box axes, transposed).
    axes: Matrix3<f64>,
    sphere: Sphere,
    /// How far any point of the box can have moved since the first sample: per sample,
    /// |Δp| + ‖ΔR‖_F ρ (ρ the bounding sphere's radius; ‖·‖₂ ≤ ‖·‖_F).
    travel: f64,
}

impl ObjectBox {
    /// True when the sphere reaches into the box (distance from its center to the
    /// closest point of the box at most its radius).
    fn reached_by(&self, s: &Sphere) -> bool {
        self.outside(&s.center).norm_squared() <= s.radius * s.radius
    }

    /// How far a point is outside the box along each of its axes (0 inside).
    fn outside(&self, point: &Vector3<f64>) -> Vector3<f64> {
        let local = self.axes.tr_mul(&(point - self.pose.translation.vector));
        (local.abs() - self.half).map(|d| d.max(0.0))
    }

    /// Moves the box to `pose`, adding the step to its travel.
    fn move_to(&mut self, pose: Isometry3<f64>, first: bool) {
        let axes = pose.rotation.to_rotation_matrix().into_inner();
        if !first {
            let shift = (pose.translation.vector - self.pose.translation.vector).norm();
            let turn = (axes - self.axes).norm();
            self.travel += (shift + turn * self.sphere.radius) * (1.0 + 1e-12);
        }
        self.pose = pose;
        self.axes = axes;
        self.sphere.center = pose.translation.vector;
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

/// Collision geometry read once: by URDF, `package://` search roots and the model's
/// frames (a collider is reused for a model with the same frames in the same order, so
/// that every shape's frame is the same link). One [`Collisions::new`] reads a URDF
/// shared by several arms (a ring of one robot, Baxter's two arms) once; a cache kept
/// across checks ([`crate::check::check_with`]: the rows of a sweep, on any thread)
/// reads it once for all.
#[derive(Default)]
pub struct ColliderCache {
    read: Mutex<Vec<Read>>,
}

impl std::fmt::Debug for ColliderCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let read = self.read.lock().unwrap_or_else(|e| e.into_inner());
        let urdfs: Vec<_> = read.iter().map(|r| &r.urdf).collect();
        f.debug_struct("ColliderCache")
            .field("read", &urdfs)
            .finish()
    }
}

/// A collider read, and what it was read for.
struct Read {
    urdf: PathBuf,
    roots: Vec<PathBuf>,
    frames: Vec<String>,
    collider: Collider,
}

impl ColliderCache {
    /// How many colliders it holds.
    pub fn len(&self) -> usize {
        self.read.lock().unwrap_or_else(|e| e.into_inner()).len()
    }

    /// Whether it holds none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The collision geometry of `urdf` placed on `rig`'s model.
    fn of(&self, urdf: &Path, rig: &Rig, packages: &PackagePath) -> Result<Collider, CarryError> {
        let frames = || rig.model.frame_names();
        let same = |r: &&Read| {
            r.urdf == urdf
                && r.roots == packages.roots()
                && r.frames.iter().map(String::as_str).eq(frames())
        };
        // Held while reading: another thread that needs the same URDF waits for it.
        let mut read = self.read.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(r) = read.iter().find(same) {
            return Ok(r.collider.clone());
        }
        let collider = Collider::from_urdf_file(urdf, &rig.model, packages).map_err(|e| {
            CarryError::Robot {
                arm: ArmRef::new(&rig.name, &rig.location),
                urdf: urdf.display().to_string(),
                error: Box::new(e),
            }
        })?;
        read.push(Read {
            urdf: urdf.to_path_buf(),
            roots: packages.roots().to_vec(),
            frames: frames().map(str::to_string).collect(),
            collider: collider.clone(),
        });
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
///
/// A pair tested keeps a lower bound on the gap between its spheres;
/// while that gap exceeds how far both bodies can have moved since (each sample, the
/// longest step of a sphere's center, and for the box |Δp| + ‖ΔR‖ ρ), no sphere of one
/// can reach the other and the pair is not tested again: most samples cost each pair one
/// comparison.
pub struct Collisions {
    arms: Vec<ArmShapes>,
    object: Option<ObjectBox>,
    found: Vec<(PairKey, Contact)>,
    /// This sample's overlapping pairs (reused).
    hits: Vec<PairKey>,
    /// Per arm pair, the shapes of each near the other (reused).
    near: (Vec<usize>, Vec<usize>),
    /// Arms i < j's clearance at index i·n + j.
    pairs: Vec<Clearance>,
    /// Each arm's clearance from the object.
    with_object: Vec<Clearance>,
    /// No sample seen yet.
    first: bool,
    /// Geometry that is not checked (missing or unreadable meshes), as
    /// `arm link: file (why)`.
    pub unchecked: Vec<String>,
}

impl Collisions {
    /// Every arm's collision geometry (meshes found through `packages`), read or taken
    /// from `cache`; the object is its `box`, if given.
    pub fn new(
        scene: &Scene,
        rigs: &[Rig],
        packages: &PackagePath,
        cache: &ColliderCache,
    ) -> Result<Self, CarryError> {
        let mut unchecked = Vec::new();
        let mut arms = Vec::with_capacity(rigs.len());
        let robots = crate::held::robot_of_each_arm(scene);
        for ((rig, arm), &robot) in rigs.iter().zip(&scene.arms).zip(&robots) {
            let urdf = &arm.robot.as_ref().expect("a rig has a robot").urdf;
            let collider = cache.of(urdf, rig, packages)?;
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
            let in_bodies =
                (collider.body_spheres(&rig.model.new_data())).map_err(|e| evaluation(rig, e))?;
            arms.push(ArmShapes {
                in_bodies,
                spheres: Vec::with_capacity(collider.shapes.len()),
                collider,
                holds,
                moves,
                robot,
                whole: None,
                whole_fresh: false,
                last: Vec::new(),
                travel: 0.0,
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
                travel: 0.0,
            }
        });
        let n = arms.len();
        Ok(Collisions {
            pairs: vec![Clearance::UNKNOWN; n * n],
            with_object: vec![Clearance::UNKNOWN; n],
            first: true,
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
            (a.in_bodies.place(kinematics(i), &mut a.spheres)).map_err(|e| evaluation(rig, e))?;
            a.whole_fresh = false;
            a.advance();
        }
        if let Some(object) = &mut self.object {
            object.move_to(sample.object.pose(), self.first);
        }
        self.first = false;
        self.hits.clear();
        let n = self.arms.len();
        for i in 0..n {
            for j in i + 1..n {
                let (ti, tj) = (self.arms[i].travel, self.arms[j].travel);
                if !self.pairs[i * n + j].holds(ti, tj) {
                    self.arms[i].enclose();
                    self.arms[j].enclose();
                    self.arm_pair(rigs, &kinematics, i, j)?;
                    let gap = self.pair_gap(i, j);
                    self.pairs[i * n + j] = Clearance {
                        gap,
                        travel: (ti, tj),
                    };
                }
            }
            if let Some(object) = &self.object {
                let (ti, to) = (self.arms[i].travel, object.travel);
                if !self.with_object[i].holds(ti, to) {
                    self.arms[i].enclose();
                    self.arm_and_object(rigs, &kinematics, i)?;
                    let gap = self.object_gap(i);
                    self.with_object[i] = Clearance {
                        gap,
                        travel: (ti, to),
                    };
                }
            }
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

    /// A lower bound on the gap between any sphere of arm i and any of arm j that
    /// [`Collisions::arm_pair`] tests (≤ 0 when two of them overlap): a sphere clear of
    /// the other arm's enclosing sphere by g is clear of all its spheres by g.
    fn pair_gap(&self, i: usize, j: usize) -> f64 {
        let (ai, aj) = (&self.arms[i], &self.arms[j]);
        let (Some(wi), Some(wj)) = (ai.whole, aj.whole) else {
            return f64::INFINITY;
        };
        let whole = (wi.center - wj.center).norm() - wi.radius - wj.radius;
        if whole > 0.0 {
            return whole;
        }
        let one_robot = ai.robot == aj.robot;
        let tested = |a: &ArmShapes, s: usize| !one_robot || a.moves[s];
        let mut gap = f64::INFINITY;
        for (si, a) in ai.spheres.iter().enumerate() {
            if !tested(ai, si) {
                continue;
            }
            let clear = (a.center - wj.center).norm() - a.radius - wj.radius;
            if clear > 0.0 {
                gap = gap.min(clear);
                continue;
            }
            for (sj, b) in aj.spheres.iter().enumerate() {
                if tested(aj, sj) {
                    gap = gap.min((a.center - b.center).norm() - a.radius - b.radius);
                }
            }
        }
        gap
    }

    /// A lower bound on the gap between the object's box and any sphere of arm i that
    /// [`Collisions::arm_and_object`] tests (≤ 0 when one reaches into it).
    fn object_gap(&self, i: usize) -> f64 {
        let (Some(object), a) = (&self.object, &self.arms[i]) else {
            return f64::INFINITY;
        };
        let Some(w) = a.whole else {
            return f64::INFINITY;
        };
        let whole = (w.center - object.sphere.center).norm() - w.radius - object.sphere.radius;
        if whole > 0.0 {
            return whole;
        }
        a.spheres
            .iter()
            .zip(&a.holds)
            .filter(|(_, holds)| !**holds)
            .map(|(s, _)| object.outside(&s.center).norm() - s.radius)
            .fold(f64::INFINITY, f64::min)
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
