//! Collision geometry of a robot: the URDF's `<collision>` primitives as parry3d shapes
//! and its collision meshes as their convex hulls, placed by forward kinematics; each
//! with a bounding sphere in its link frame, computed once, for broad phases.

use crate::mesh::{MeshError, PackagePath, mesh_hull, resolve_mesh};
use crate::urdf;
use crate::{Data, FrameId, Model, RobotError};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::query;
use parry3d_f64::shape::SharedShape;
use std::path::Path;

/// One collision primitive fixed to a link.
#[derive(Clone)]
pub struct CollisionShape {
    /// The link it belongs to.
    pub link: String,
    /// The link's frame.
    pub frame: FrameId,
    /// The shape's pose in the link frame (the URDF `<origin>`, and for a cylinder the
    /// turn from URDF's z axis to parry's y axis).
    pub origin: Isometry3<f64>,
    /// The shape.
    pub shape: SharedShape,
    /// A sphere holding the shape, in the link frame (parry's local bounding sphere
    /// placed by `origin`, its radius raised by a rounding margin).
    pub bound: Sphere,
}

/// A sphere: center and radius (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    /// Center.
    pub center: Vector3<f64>,
    /// Radius.
    pub radius: f64,
}

impl Sphere {
    /// True when the two spheres overlap (touching counts).
    #[inline]
    pub fn overlaps(&self, other: &Sphere) -> bool {
        let r = self.radius + other.radius;
        (self.center - other.center).norm_squared() <= r * r
    }

    /// The bounding sphere of `shape` placed at `origin`, its radius raised by a
    /// rounding margin so that it holds the shape wherever it is moved.
    pub fn bounding(shape: &SharedShape, origin: &Isometry3<f64>) -> Sphere {
        let local = shape.compute_local_bounding_sphere();
        let c = local.center;
        let radius = local.radius;
        Sphere {
            center: (origin * nalgebra::Point3::new(c.x, c.y, c.z)).coords,
            radius: radius + 1e-9 * (1.0 + radius),
        }
    }
}

impl std::fmt::Debug for CollisionShape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "CollisionShape({} at {:?})", self.link, self.origin)
    }
}

/// A `<collision>` geometry that is not checked, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct UncheckedGeometry {
    /// The link it belongs to.
    pub link: String,
    /// The mesh filename as the URDF writes it.
    pub filename: String,
    /// Why it could not be read.
    pub reason: MeshError,
}

impl std::fmt::Display for UncheckedGeometry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {} ({})", self.link, self.filename, self.reason)
    }
}

/// A robot's collision geometry: boxes, cylinders, spheres, capsules, and meshes as
/// their convex hulls; the meshes that could not be read are listed in `unchecked`.
#[derive(Debug, Clone, Default)]
pub struct Collider {
    /// Every checked shape.
    pub shapes: Vec<CollisionShape>,
    /// The geometries left out (missing or unreadable meshes).
    pub unchecked: Vec<UncheckedGeometry>,
}

impl Collider {
    /// The collision geometry of the URDF at `path`, which `model` was loaded from; mesh
    /// filenames are resolved against the URDF's folder and `packages`
    /// ([`crate::resolve_mesh`]).
    pub fn from_urdf_file(
        path: &Path,
        model: &Model,
        packages: &PackagePath,
    ) -> Result<Collider, RobotError> {
        let robot = urdf::parse(&urdf::read_text(path)?)?;
        let urdf_dir = path.parent().unwrap_or(Path::new("."));
        let mut collider = Collider::default();
        for link in &robot.links {
            let Some(frame) = model.frame(&link.name) else {
                continue;
            };
            for c in &link.collision {
                match shape_of(c, urdf_dir, packages) {
                    Ok((shape, origin)) => collider.shapes.push(CollisionShape {
                        link: link.name.clone(),
                        frame,
                        origin,
                        bound: Sphere::bounding(&shape, &origin),
                        shape,
                    }),
                    Err((filename, reason)) => collider.unchecked.push(UncheckedGeometry {
                        link: link.name.clone(),
                        filename: filename.to_string(),
                        reason,
                    }),
                }
            }
        }
        Ok(collider)
    }

    /// World poses of every shape, from the forward kinematics held in `data`.
    pub fn world_poses(
        &self,
        data: &Data,
        out: &mut Vec<Isometry3<f64>>,
    ) -> Result<(), RobotError> {
        out.clear();
        for s in &self.shapes {
            out.push(data.frame_pose(s.frame)? * s.origin);
        }
        Ok(())
    }

    /// World bounding spheres of every shape, from the forward kinematics held in `data`
    /// (no pose is built). It finds the spheres in their bodies first, and allocates for
    /// them: along a run of one model, keep [`Collider::body_spheres`] and place those.
    pub fn world_spheres(&self, data: &Data, out: &mut Vec<Sphere>) -> Result<(), RobotError> {
        self.body_spheres(data)?.place(data, out)
    }

    /// Every shape's bounding sphere in the body that carries it, for the model `data` was
    /// made for: fixed for that model (its frames' placements on their bodies), so a run
    /// of one model finds them once and places them at each sample with
    /// [`BodySpheres::place`]. Another model with the same frames may carry them elsewhere
    /// (a joint locked at another value): the collider itself keeps them in their links.
    pub fn body_spheres(&self, data: &Data) -> Result<BodySpheres, RobotError> {
        let mut spheres = Vec::with_capacity(self.shapes.len());
        for s in &self.shapes {
            let Some(at) = data.frames.get(s.frame.0) else {
                return Err(RobotError::UnknownFrame {
                    id: s.frame.0,
                    count: data.frames.len(),
                });
            };
            spheres.push((at.body, at.pos + at.rot * s.bound.center, s.bound.radius));
        }
        Ok(BodySpheres {
            model_id: data.model_id,
            spheres,
        })
    }

    /// World pose of shape `k`, from the forward kinematics held in `data`.
    pub fn world_pose(&self, data: &Data, k: usize) -> Result<Isometry3<f64>, RobotError> {
        let s = &self.shapes[k];
        Ok(data.frame_pose(s.frame)? * s.origin)
    }
}

/// A collider's bounding spheres held in the bodies of one model
/// ([`Collider::body_spheres`]).
#[derive(Debug, Clone, PartialEq)]
pub struct BodySpheres {
    model_id: u64,
    /// Per shape: its body, its sphere's centre in the body, its radius.
    spheres: Vec<(usize, Vector3<f64>, f64)>,
}

impl BodySpheres {
    /// The world spheres at the forward kinematics held in `data` (made by the same model),
    /// into `out`: only the centres move, each by its body's pose.
    pub fn place(&self, data: &Data, out: &mut Vec<Sphere>) -> Result<(), RobotError> {
        if data.model_id != self.model_id {
            return Err(RobotError::DataMismatch);
        }
        out.clear();
        out.extend(self.spheres.iter().map(|&(body, c, radius)| Sphere {
            center: data.kin.point(body, &c),
            radius,
        }));
        Ok(())
    }
}

/// A `<collision>` element as a parry shape and its pose in the link frame, or the mesh
/// filename that could not be read and why.
fn shape_of<'a>(
    c: &'a urdf_rs::Collision,
    urdf_dir: &Path,
    packages: &PackagePath,
) -> Result<(SharedShape, Isometry3<f64>), (&'a str, MeshError)> {
    let (xyz, rpy) = (c.origin.xyz.0, c.origin.rpy.0);
    let origin = Isometry3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    );
    let (shape, turn) = match &c.geometry {
        urdf_rs::Geometry::Box { size } => (
            SharedShape::cuboid(size[0] / 2.0, size[1] / 2.0, size[2] / 2.0),
            false,
        ),
        urdf_rs::Geometry::Cylinder { radius, length } => {
            (SharedShape::cylinder(length / 2.0, *radius), true)
        }
        urdf_rs::Geometry::Capsule { radius, length } => {
            (SharedShape::capsule_y(length / 2.0, *radius), true)
        }
        urdf_rs::Geometry::Sphere { radius } => (SharedShape::ball(*radius), false),
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let scale = scale.as_ref().map_or([1.0; 3], |s| s.0);
            let hull = resolve_mesh(filename, urdf_dir, packages)
                .and_then(|file| mesh_hull(&file, scale))
                .map_err(|e| (filename.as_str(), e))?;
            (hull, false)
        }
    };
    // parry's cylinders and capsules run along y, URDF's along z.
    let origin = if turn {
        origin * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2)
    } else {
        origin
    };
    Ok((shape, origin))
}

/// A parry pose from a nalgebra isometry.
pub fn parry_pose(p: &Isometry3<f64>) -> Pose {
    let (t, q) = (p.translation.vector, p.rotation.quaternion());
    Pose::from_parts(
        Vector::new(t.x, t.y, t.z),
        parry3d_f64::math::Rotation::from_xyzw(q.i, q.j, q.k, q.w),
    )
}

/// True when the two placed shapes overlap (touching counts).
pub fn shapes_overlap(
    a: &SharedShape,
    pose_a: &Isometry3<f64>,
    b: &SharedShape,
    pose_b: &Isometry3<f64>,
) -> bool {
    // Bounding spheres first: most pairs are far apart.
    Sphere::bounding(a, pose_a).overlaps(&Sphere::bounding(b, pose_b))
        && shapes_intersect(a, pose_a, b, pose_b)
}

/// [`shapes_overlap`] without its bounding-sphere test, for pairs a broad phase kept.
pub fn shapes_intersect(
    a: &SharedShape,
    pose_a: &Isometry3<f64>,
    b: &SharedShape,
    pose_b: &Isometry3<f64>,
) -> bool {
    let (pa, pb) = (parry_pose(pose_a), parry_pose(pose_b));
    query::intersection_test(&pa, a.as_ref(), &pb, b.as_ref()).is_ok_and(|r| r.intersecting)
}

/// Links that move rigidly with `frame` (joined to its link by fixed joints only).
pub fn rigid_with(model: &Model, frame: FrameId) -> Vec<String> {
    let Some(name) = model.frame_name(frame) else {
        return Vec::new();
    };
    // Climb fixed joints to the link that a moving joint (or nothing) carries.
    let parent_by_fixed = |link: &str| {
        model
            .fixed_joints()
            .iter()
            .find(|j| j.child_link == link)
            .map(|j| j.parent_link.clone())
    };
    let mut top = name.to_string();
    while let Some(p) = parent_by_fixed(&top) {
        top = p;
    }
    // Then everything hanging from it by fixed joints.
    let mut group = vec![top];
    let mut k = 0;
    while k < group.len() {
        let children: Vec<String> = model
            .fixed_joints()
            .iter()
            .filter(|j| j.parent_link == group[k])
            .map(|j| j.child_link.clone())
            .collect();
        group.extend(children);
        k += 1;
    }
    group
}
