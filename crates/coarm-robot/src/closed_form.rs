//! Closed-form inverse kinematics for two kinematic structures, recognised from the joint
//! axes at q = 0 (never from a robot's name):
//!
//! - six revolute joints whose first two axes meet and whose last three meet in one
//!   point (the PUMA type: a shoulder and a spherical wrist; Pieper 1968), full pose;
//! - three revolute joints and one prismatic joint, all parallel (a SCARA), position and
//!   yaw about that common direction.
//!
//! Both are written as products of exponentials, T(q) = e^{ξ1 q1} ⋯ e^{ξn qn} M (Brockett
//! 1984), and solved by the Paden–Kahan subproblems ([`crate::subproblems`]). Everything
//! here is in the robot's root frame, so a change of base placement keeps it valid.

use nalgebra::{Matrix3, Vector3};

use crate::model::{FrameId, Model, Motion};
use crate::subproblems::{rotate_onto, rotate_onto_about_two, rotate_to_distance, rotation};

/// A joint axis at q = 0, root frame: a point on it and its unit direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Line {
    point: Vector3<f64>,
    dir: Vector3<f64>,
}

/// Lines closer than this (m) meet; directions closer than this (rad) are parallel.
const MEET: f64 = 1e-9;

impl Line {
    /// The point where two non-parallel lines meet, if they do (within [`MEET`]).
    fn meet(&self, other: &Line) -> Option<Vector3<f64>> {
        let n = self.dir.cross(&other.dir);
        let n2 = n.norm_squared();
        if n2 < MEET * MEET {
            return None;
        }
        let d = other.point - self.point;
        if n.dot(&d).abs() / n2.sqrt() > MEET {
            return None;
        }
        // Closest point on self: s with (d − s a) ⟂ b × n … solved by the cross products.
        let s = d.cross(&other.dir).dot(&n) / n2;
        Some(self.point + self.dir * s)
    }

    /// Distance of a point from the line.
    fn distance(&self, p: &Vector3<f64>) -> f64 {
        (p - self.point).cross(&self.dir).norm()
    }

    fn parallel(&self, other: &Line) -> bool {
        self.dir.cross(&other.dir).norm() < MEET
    }
}

/// The tool frame's pose at q = 0 (M), root frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Home {
    rot: Matrix3<f64>,
    pos: Vector3<f64>,
}

/// A closed-form solvable arm, with its geometry at q = 0.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum ClosedForm {
    /// The PUMA type: axes 1 and 2 meet at the shoulder, axes 4, 5, 6 at the wrist centre.
    Wrist {
        axes: [Line; 6],
        shoulder: Vector3<f64>,
        centre: Vector3<f64>,
        home: Home,
    },
    /// A SCARA: revolute joints `revolute` and prismatic joint `prismatic`, all along `up`.
    Scara {
        axes: [Line; 4],
        revolute: [usize; 3],
        prismatic: usize,
        up: Vector3<f64>,
        home: Home,
    },
}

/// A closed-form solution is taken only if it is this close to the start (rad or m, joint
/// space norm) …
const NEAR_START: f64 = 0.2;
/// … and every other solution is farther by more than this factor: then the numerical
/// solver, started there, converges to it too.
const BRANCH_MARGIN: f64 = 3.0;

/// The branch nearest a start, picked stage by stage (each subproblem gives two): the
/// joints fixed so far, their squared distance from the start, and a lower bound on the
/// distance of every solution through a branch not taken (its joints fixed so far).
struct Nearest<'s> {
    start: &'s [f64; 6],
    /// Joints that turn (a multiple of 2π away is the same pose).
    turns: [bool; 6],
    q: [f64; 6],
    d2: f64,
    other: f64,
}

impl<'s> Nearest<'s> {
    fn new(start: &'s [f64; 6], turns: [bool; 6]) -> Self {
        Nearest {
            start,
            turns,
            q: [0.0; 6],
            d2: 0.0,
            other: f64::INFINITY,
        }
    }

    /// `x` for joint `j`, turned by whole turns to lie nearest the start.
    fn near(&self, j: usize, x: f64) -> f64 {
        if self.turns[j] {
            let tau = std::f64::consts::TAU;
            x + tau * ((self.start[j] - x) / tau).round()
        } else {
            x
        }
    }

    /// Squared distance the joints `idx` at `values` add.
    fn cost<const K: usize>(&self, idx: [usize; K], values: [f64; K]) -> f64 {
        idx.iter()
            .zip(values)
            .map(|(&j, x)| (self.near(j, x) - self.start[j]).powi(2))
            .sum()
    }

    /// Fixes joints `idx` at the nearer of two options; returns the options' index taken.
    fn choose<const K: usize>(&mut self, idx: [usize; K], options: [[f64; K]; 2]) -> usize {
        let (c0, c1) = (self.cost(idx, options[0]), self.cost(idx, options[1]));
        let (k, taken, left) = if c0 <= c1 { (0, c0, c1) } else { (1, c1, c0) };
        self.other = self.other.min((self.d2 + left).sqrt());
        self.fix(idx, options[k]);
        self.d2 += taken;
        k
    }

    /// Fixes joints `idx` at `values` (the only option).
    fn fix<const K: usize>(&mut self, idx: [usize; K], values: [f64; K]) {
        for (&j, x) in idx.iter().zip(values) {
            self.q[j] = self.near(j, x);
        }
    }

    /// The solution if it is near the start and clearly the nearest.
    fn result(&self, n: usize) -> Option<[f64; 6]> {
        let d2: f64 = (0..n).map(|j| (self.q[j] - self.start[j]).powi(2)).sum();
        let d = d2.sqrt();
        (d <= NEAR_START && BRANCH_MARGIN * d < self.other).then_some(self.q)
    }
}

/// The task rows a SCARA's closed form solves: position and yaw.
const POSITION_AND_YAW: [bool; 6] = [true, true, true, false, false, true];

impl ClosedForm {
    /// The closed form of `model`'s chain to `frame` for the task rows `mask`, if its
    /// structure has one: a serial chain without mimic joints whose every joint moves
    /// `frame`, of one of the two structures above.
    pub(crate) fn detect(model: &Model, frame: FrameId, mask: &[bool; 6]) -> Option<ClosedForm> {
        let n = model.dof();
        let placement = model.frames.get(frame.0)?.placement;
        let serial = model.coupling.is_none()
            && model.bodies.len() == n + 1
            && model
                .bodies
                .iter()
                .enumerate()
                .skip(1)
                .all(|(b, body)| body.parent == b - 1)
            && placement.body == n;
        if !serial {
            return None;
        }
        let motions: Vec<Motion> = model.bodies[1..].iter().map(|b| b.motion).collect();
        let (lines, home) = root_geometry(model, frame);
        if n == 6 && *mask == [true; 6] && motions.iter().all(|m| *m == Motion::Revolute) {
            let axes: [Line; 6] = lines.try_into().ok()?;
            let shoulder = axes[0].meet(&axes[1])?;
            let centre = axes[3].meet(&axes[4])?;
            if axes[5].distance(&centre) > MEET || axes[4].parallel(&axes[5]) {
                return None;
            }
            return Some(ClosedForm::Wrist {
                axes,
                shoulder,
                centre,
                home,
            });
        }
        if n == 4 && *mask == POSITION_AND_YAW {
            let axes: [Line; 4] = lines.try_into().ok()?;
            let up = axes[0].dir;
            if !axes.iter().all(|a| a.parallel(&axes[0])) {
                return None;
            }
            let prismatic = motions.iter().position(|m| *m == Motion::Prismatic)?;
            let mut revolute = [0; 3];
            let mut k = 0;
            for (j, m) in motions.iter().enumerate() {
                if *m == Motion::Revolute {
                    *revolute.get_mut(k)? = j;
                    k += 1;
                }
            }
            // Two coincident axes would leave a free joint.
            let (r1, r2) = (&axes[revolute[0]], &axes[revolute[1]]);
            if k != 3
                || r1.distance(&r2.point) < MEET
                || r2.distance(&axes[revolute[2]].point) < MEET
            {
                return None;
            }
            return Some(ClosedForm::Scara {
                axes,
                revolute,
                prismatic,
                up,
                home,
            });
        }
        None
    }

    /// The wrist centre of the PUMA type in the frame's own coordinates, where it stays
    /// at every q (axes 4, 5 and 6 turn about it); none for a SCARA.
    pub(crate) fn wrist_centre(&self) -> Option<Vector3<f64>> {
        match self {
            ClosedForm::Wrist { centre, home, .. } => Some(home.rot.tr_mul(&(centre - home.pos))),
            ClosedForm::Scara { .. } => None,
        }
    }

    /// Whether the yaw row of the task (about world z) is about this SCARA's common axis
    /// once the root is placed by `base_rot`; always true for the full-pose structure.
    pub(crate) fn fits_base(&self, base_rot: &Matrix3<f64>) -> bool {
        match self {
            ClosedForm::Wrist { .. } => true,
            ClosedForm::Scara { up, .. } => (base_rot * up).cross(&Vector3::z()).norm() < MEET,
        }
    }

    /// The joint solution for the frame's target pose (`rot`, `pos`) in the root frame
    /// nearest `start` (angles by whole turns nearest it), if it is near and clearly the
    /// nearest; none where a subproblem has no solution or is degenerate (a singular
    /// configuration), or where a SCARA is asked to tilt its tool. Limits are not checked.
    pub(crate) fn solve(
        &self,
        rot: &Matrix3<f64>,
        pos: &Vector3<f64>,
        start: &[f64; 6],
    ) -> Option<[f64; 6]> {
        match self {
            ClosedForm::Wrist {
                axes,
                shoulder,
                centre,
                home,
            } => {
                let mut pick = Nearest::new(start, [true; 6]);
                wrist_solution(axes, shoulder, centre, home, rot, pos, &mut pick)?;
                pick.result(6)
            }
            ClosedForm::Scara {
                axes,
                revolute,
                prismatic,
                up,
                home,
            } => {
                let mut turns = [true; 6];
                turns[*prismatic] = false;
                let mut pick = Nearest::new(start, turns);
                scara_solution(axes, *revolute, *prismatic, up, home, rot, pos, &mut pick)?;
                pick.result(4)
            }
        }
    }
}

/// The joint lines at q = 0 and the frame's pose M, root frame.
fn root_geometry(model: &Model, frame: FrameId) -> (Vec<Line>, Home) {
    // Placed at the identity, so that the geometry is bitwise the same whatever the base.
    let root = model.clone().with_base(nalgebra::Isometry3::identity());
    let data = root.new_data(); // set to q = 0
    let kin = &data.kin;
    let lines = (1..root.bodies.len())
        .map(|b| Line {
            point: kin.pos[b],
            dir: kin.axis[b].normalize(),
        })
        .collect();
    let (rot, pos) = root.frame_world(kin, frame.0);
    (lines, Home { rot, pos })
}

/// g_d = T M⁻¹: the motion e^{ξ1 q1} ⋯ e^{ξn qn} that puts the frame at (rot, pos).
fn desired_motion(
    home: &Home,
    rot: &Matrix3<f64>,
    pos: &Vector3<f64>,
) -> (Matrix3<f64>, Vector3<f64>) {
    let r = rot * home.rot.transpose();
    (r, pos - r * home.pos)
}

/// A direction across the unit `axis`, to measure angles about it.
fn across(axis: &Vector3<f64>) -> Vector3<f64> {
    let other = if axis.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    axis.cross(&other)
}

/// The rotation of a joint-space motion: R(ω1, q1) R(ω2, q2) ⋯ for the given lines.
fn rotation_of(axes: &[Line], q: &[f64]) -> Matrix3<f64> {
    axes.iter()
        .zip(q)
        .fold(Matrix3::identity(), |r, (a, &t)| r * rotation(&a.dir, t))
}

/// The PUMA type by Pieper's decoupling: the wrist centre W, fixed by joints 4–6, gives
/// q3 from its distance to the shoulder (subproblem 3), then q1, q2 (subproblem 2); the
/// remaining rotation gives q4, q5 (subproblem 2 on axis 6) and q6 (subproblem 1).
#[allow(clippy::too_many_arguments)]
fn wrist_solution(
    axes: &[Line; 6],
    shoulder: &Vector3<f64>,
    centre: &Vector3<f64>,
    home: &Home,
    rot: &Matrix3<f64>,
    pos: &Vector3<f64>,
    pick: &mut Nearest,
) -> Option<()> {
    let (rd, td) = desired_motion(home, rot, pos);
    let wd = rd * centre + td;
    let delta = (wd - shoulder).norm();
    let a3 = &axes[2];
    let elbows = rotate_to_distance(&a3.dir, &(centre - a3.point), &(shoulder - a3.point), delta)?;
    let w6 = axes[5].dir;
    let across = across(&w6);
    let q3 = elbows[pick.choose([2], [[elbows[0]], [elbows[1]]])];
    let p = a3.point + rotation(&a3.dir, q3) * (centre - a3.point);
    let shoulders = rotate_onto_about_two(
        &axes[0].dir,
        &axes[1].dir,
        &(p - shoulder),
        &(wd - shoulder),
    )?;
    let (q1, q2) = shoulders[pick.choose([0, 1], shoulders.map(|(a, b)| [a, b]))];
    let rest = rotation_of(&axes[..3], &[q1, q2, q3]).transpose() * rd;
    let wrists = rotate_onto_about_two(&axes[3].dir, &axes[4].dir, &w6, &(rest * w6))?;
    let (q4, q5) = wrists[pick.choose([3, 4], wrists.map(|(a, b)| [a, b]))];
    let last = rotation_of(&axes[3..5], &[q4, q5]).transpose() * rest;
    pick.fix([5], [rotate_onto(&w6, &across, &(last * across))?]);
    Some(())
}

/// A SCARA: the prismatic joint commutes with rotations about parallel axes, so it is
/// moved last; the yaw gives the sum of the angles, the height the slide, the point on the
/// last revolute axis q2 (subproblem 3 about the first axis' distance) and q1 (subproblem 1).
#[allow(clippy::too_many_arguments)]
fn scara_solution(
    axes: &[Line; 4],
    revolute: [usize; 3],
    prismatic: usize,
    up: &Vector3<f64>,
    home: &Home,
    rot: &Matrix3<f64>,
    pos: &Vector3<f64>,
    pick: &mut Nearest,
) -> Option<()> {
    let (rd, td) = desired_motion(home, rot, pos);
    // The target must be a pure turn about the common axis: a tilted tool is no solution.
    if (rd * up - up).norm() > 1e-12 {
        return None;
    }
    let across = across(up);
    let yaw = rotate_onto(up, &across, &(rd * across))?;
    let [j1, j2, j3] = revolute;
    let (a1, a2) = (&axes[j1], &axes[j2]);
    let w = axes[j3].point;
    let target = rd * w + td;
    let rise = (target - w).dot(up);
    let p = w + up * rise;
    let elbows = rotate_to_distance(
        &a2.dir,
        &(p - a2.point),
        &(a1.point - a2.point),
        (target - a1.point).norm(),
    )?;
    let sign = |j: usize| axes[j].dir.dot(up).signum();
    let q2 = elbows[pick.choose([j2], [[elbows[0]], [elbows[1]]])];
    let moved = a2.point + rotation(&a2.dir, q2) * (p - a2.point);
    let q1 = rotate_onto(&a1.dir, &(moved - a1.point), &(target - a1.point))?;
    pick.fix([j1], [q1]);
    pick.fix([j3], [sign(j3) * (yaw - sign(j1) * q1 - sign(j2) * q2)]);
    pick.fix([prismatic], [sign(prismatic) * rise]);
    Some(())
}
