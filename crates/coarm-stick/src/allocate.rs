//! The virtual-stick allocation, Eqs. (3)–(6).

use nalgebra::{Rotation3, Vector3};

use crate::error::{StickError, check_finite, check_xi};
use crate::motion::ObjectMotion;
use crate::object::{Grasp, RigidObject};
use crate::wrench::Wrench;

/// One grasp wrench split into its static part, its dynamic part and their sum.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct WrenchParts {
    /// Eq. (4): static part F_i^sd, N_i^sd (balances the stick's share of gravity).
    pub static_part: Wrench,
    /// Eq. (5): dynamic part F_i^md, N_i^md (accelerates the stick's share of mass and inertia).
    pub dynamic_part: Wrench,
    /// Eq. (6): desired grasp wrench F_i^d, N_i^d = static + dynamic.
    pub total: Wrench,
}

impl WrenchParts {
    /// Eq. (6): the parts with their total.
    pub fn new(static_part: Wrench, dynamic_part: Wrench) -> Self {
        Self {
            static_part,
            dynamic_part,
            total: static_part + dynamic_part,
        }
    }

    /// All three wrenches expressed in other axes.
    pub fn rotated(&self, r: &Rotation3<f64>) -> Self {
        // The total rotated is the sum of the parts rotated (a rotation is linear).
        Self::new(self.static_part.rotated(r), self.dynamic_part.rotated(r))
    }
}

/// The wrench allocated to one arm, in three sets of axes; moments always about the grasp origin.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ArmWrench {
    /// The arm's load share ξ_i.
    pub xi: f64,
    /// Object axes e_c.
    pub object: WrenchParts,
    /// Grasp axes e_i (= R_ic · object axes), as a wrist sensor reads them.
    pub grasp: WrenchParts,
    /// World axes (= orientation · object axes).
    pub world: WrenchParts,
}

/// The motion and gravity of one instant, in object axes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ObjectFrameMotion {
    /// Object axes -> world axes.
    pub(crate) to_world: Rotation3<f64>,
    /// X_c''.
    pub(crate) linear_acceleration: Vector3<f64>,
    /// ω.
    pub(crate) angular_velocity: Vector3<f64>,
    /// ω'.
    pub(crate) angular_acceleration: Vector3<f64>,
    /// g.
    pub(crate) gravity: Vector3<f64>,
}

impl ObjectFrameMotion {
    /// Checks the inputs are finite and rotates them from world into object axes.
    pub(crate) fn new(
        motion: &ObjectMotion,
        gravity_world: &Vector3<f64>,
    ) -> Result<Self, StickError> {
        motion.check()?;
        check_finite(gravity_world.iter(), "gravity")?;
        // World → object axes by the rotation matrix's transpose (one matrix product per
        // vector, cheaper than a quaternion rotation each).
        let to_world = motion.orientation.to_rotation_matrix();
        let to_object = |v: &Vector3<f64>| to_world.inverse_transform_vector(v);
        Ok(Self {
            to_world,
            linear_acceleration: to_object(&motion.linear_acceleration),
            angular_velocity: to_object(&motion.angular_velocity),
            angular_acceleration: to_object(&motion.angular_acceleration),
            gravity: to_object(gravity_world),
        })
    }
}

/// Eqs. (2)–(3): the inertial force and moment and the gravity on a stick with the
/// share ξ of the object's mass and inertia, (q_f, q_n, g_i), object axes.
fn stick_loads(
    object: &RigidObject,
    xi: f64,
    m: &ObjectFrameMotion,
) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    // Eq. (3): the stick's share of mass and inertia.
    let m_i = xi * object.mass();
    let i_ci = object.inertia() * xi;
    // Eq. (2): inertial loads and gravity on the stick.
    let q_f = -m_i * m.linear_acceleration;
    let q_n =
        -(i_ci * m.angular_acceleration) - m.angular_velocity.cross(&(i_ci * m.angular_velocity));
    (q_f, q_n, m_i * m.gravity)
}

/// Eqs. (3)–(6) for one arm, everything in object axes.
pub(crate) fn arm_parts(
    object: &RigidObject,
    grasp: &Grasp,
    xi: f64,
    m: &ObjectFrameMotion,
) -> WrenchParts {
    let l = grasp.offset();
    let (q_f, q_n, g_i) = stick_loads(object, xi, m);
    // Eq. (4): static part.
    let f_sd = -g_i;
    let n_sd = -l.cross(&f_sd);
    // Eq. (5): dynamic part.
    let f_md = -q_f;
    let n_md = -l.cross(&f_md) - q_n;
    WrenchParts::new(Wrench::new(f_sd, n_sd), Wrench::new(f_md, n_md))
}

/// Checks the per-arm inputs: matching counts and valid ξ.
pub(crate) fn check_arms(grasps: &[Grasp], xi: &[f64]) -> Result<(), StickError> {
    check_count(grasps, xi.len(), "xi")?;
    check_xi(xi)
}

/// Errors with [`StickError::CountMismatch`] unless `found` equals the number of grasps.
pub(crate) fn check_count(
    grasps: &[Grasp],
    found: usize,
    what: &'static str,
) -> Result<(), StickError> {
    if grasps.len() == found {
        Ok(())
    } else {
        Err(StickError::CountMismatch {
            grasps: grasps.len(),
            found,
            what,
        })
    }
}

/// Eqs. (3)–(6) with a whole share ξ_i = 1 at every grasp: the total wrench each arm
/// applies to the object, world axes, moment about its grasp origin, into `out`. Eq. (3)
/// is linear in ξ_i, so arm i's wrench under shares ξ is ξ_i times its entry; a pipeline
/// that needs only the world totals skips the parts and the other axes of
/// [`allocate_into`].
///
/// Errors: `out` not one per grasp, a motion or gravity that is not finite.
pub fn unit_totals_into(
    object: &RigidObject,
    grasps: &[Grasp],
    motion: &ObjectMotion,
    gravity_world: &Vector3<f64>,
    out: &mut [Wrench],
) -> Result<(), StickError> {
    check_count(grasps, out.len(), "output slots")?;
    let m = ObjectFrameMotion::new(motion, gravity_world)?;
    // Eqs. (4) + (5) at ξ_i = 1: the force f = −g_i − q_f is every arm's, the moment
    // −L_i × f − q_n differs by the lever alone; so f and −q_n are rotated once.
    let (q_f, q_n, g_i) = stick_loads(object, 1.0, &m);
    let force = m.to_world * (-g_i - q_f);
    let moment = m.to_world * -q_n;
    for (slot, grasp) in out.iter_mut().zip(grasps) {
        let lever = m.to_world * grasp.offset();
        *slot = Wrench::new(force, moment - lever.cross(&force));
    }
    Ok(())
}

/// Eqs. (3)–(6): the wrench each arm must apply, one per grasp; see [`allocate_into`].
pub fn allocate(
    object: &RigidObject,
    grasps: &[Grasp],
    xi: &[f64],
    motion: &ObjectMotion,
    gravity_world: &Vector3<f64>,
) -> Result<Vec<ArmWrench>, StickError> {
    let mut out = vec![ArmWrench::default(); grasps.len()];
    allocate_into(object, grasps, xi, motion, gravity_world, &mut out)?;
    Ok(out)
}

/// Eqs. (3)–(6) into `out` (one slot per grasp) without allocating; `out` is untouched on error.
///
/// `motion` and `gravity_world` are in world axes; arm i gets the share ξ_i of the object's
/// mass and inertia on a virtual stick from its grasp to the CoM, and the sticks exert no
/// force on each other at the CoM.
///
/// A controller calls it once per cycle into a buffer allocated once. The paper's board
/// (section 4: 4.6 kg, three grasps, ξ = (0.2, 0.5, 0.3)) lifted with a varying
/// acceleration; the check is the object's own Newton's law, Σ F_i = M (ẍ − g):
///
/// ```
/// use coarm_stick::{ArmWrench, Grasp, ObjectMotion, RigidObject, allocate_into};
/// use nalgebra::{Matrix3, UnitQuaternion, Vector3};
///
/// let diag = |x, y, z| Matrix3::from_diagonal(&Vector3::new(x, y, z));
/// let board = RigidObject::new(4.6, diag(0.5652, 0.3219, 0.8866))?;
/// let grasps = [
///     Grasp::new(Vector3::new(0.0, -0.6, 0.04), diag(1.0, -1.0, -1.0))?,
///     Grasp::new(Vector3::new(0.0, 0.6, 0.29), diag(-1.0, 1.0, -1.0))?,
///     Grasp::new(Vector3::new(0.45, 0.0, 0.18), diag(-1.0, 1.0, -1.0))?,
/// ];
/// let xi = [0.2, 0.5, 0.3];
/// let g = Vector3::new(0.0, 0.0, -9.8);
/// let mut out = [ArmWrench::default(); 3]; // allocated once, before the loop
/// for k in 0..100 {
///     let a = 0.063 * (0.1 * k as f64).cos(); // vertical acceleration, m/s²
///     let motion = ObjectMotion::new(
///         UnitQuaternion::identity(),
///         Vector3::new(0.0, 0.0, a),
///         Vector3::zeros(),
///         Vector3::zeros(),
///     );
///     allocate_into(&board, &grasps, &xi, &motion, &g, &mut out)?;
///     let total: Vector3<f64> = out.iter().map(|arm| arm.world.total.force).sum();
///     let newton = 4.6 * (Vector3::new(0.0, 0.0, a) - g); // M (ẍ − g)
///     assert!((total - newton).norm() < 1e-12);
///     // Arm 2 carries half: 0.5 · 4.6 · (a + 9.8) upwards, world axes.
///     assert!((out[1].world.total.force.z - 2.3 * (a + 9.8)).abs() < 1e-12);
/// }
/// # Ok::<(), coarm_stick::StickError>(())
/// ```
pub fn allocate_into(
    object: &RigidObject,
    grasps: &[Grasp],
    xi: &[f64],
    motion: &ObjectMotion,
    gravity_world: &Vector3<f64>,
    out: &mut [ArmWrench],
) -> Result<(), StickError> {
    check_arms(grasps, xi)?;
    check_count(grasps, out.len(), "output slots")?;
    let m = ObjectFrameMotion::new(motion, gravity_world)?;
    for ((slot, grasp), &xi_i) in out.iter_mut().zip(grasps).zip(xi) {
        let object_axes = arm_parts(object, grasp, xi_i, &m);
        *slot = ArmWrench {
            xi: xi_i,
            object: object_axes,
            grasp: object_axes.rotated(&grasp.rotation()),
            world: object_axes.rotated(&m.to_world),
        };
    }
    Ok(())
}
