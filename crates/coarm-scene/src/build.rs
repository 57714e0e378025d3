//! From the file as written (`raw`) to a validated [`Scene`], reporting every problem.

use crate::diagnostic::Reporter;
use crate::raw::{
    Mat3, Quat, RawArm, RawContact, RawGrasp, RawObject, RawPose, RawScene, RawTrajectory, Vec3,
};
use crate::trajectory::{Knot, Segment, Timing, Trajectory, TrajectoryError, Waypoint};
use crate::{
    Arm, ArmRobot, DEFAULT_DT, DEFAULT_GRAVITY, DEFAULT_RAMP, DriveOverride, GraspContact, Scene,
    XiPolicy, grasp_rpy_to_r_ic,
};
use coarm_stick::{Grasp, RigidObject, StickError};
use nalgebra::{Isometry3, Matrix3, Quaternion, Translation3, Unit, UnitQuaternion, Vector3};
use std::ops::Range;
use std::path::Path;
use toml::Spanned;

/// Turns the raw file into a scene; `None` if anything was reported.
pub(crate) fn scene(
    raw: RawScene,
    r: &mut Reporter,
    default_name: &str,
    folder: &Path,
) -> Option<Scene> {
    let gravity = match &raw.gravity {
        Some(g) => finite_vec(r, g, "gravity"),
        None => Some(Vector3::from(DEFAULT_GRAVITY)),
    };
    let object_raw = raw.object.get_ref();
    let object = object(r, object_raw);
    let object_box = object_raw
        .box_size
        .as_ref()
        .and_then(|b| finite_vec(r, b, "object.box"));
    let arms = arms(r, &raw, folder);
    let xi = xi_policy(r, &raw);
    let (trajectory, dt) = trajectory(r, raw.trajectory.get_ref(), object_raw);
    if !r.found.is_empty() {
        return None;
    }
    Some(Scene {
        name: raw
            .name
            .map_or_else(|| default_name.to_string(), Spanned::into_inner),
        gravity: gravity?,
        object: object?,
        object_box,
        xi: xi?,
        arms: arms?,
        trajectory: trajectory?,
        dt: dt?,
    })
}

fn object(r: &mut Reporter, o: &RawObject) -> Option<RigidObject> {
    let mass = finite(r, &o.mass, "object.mass")?;
    let (made, span, key) = match (&o.inertia, &o.box_size) {
        (Some(i), _) => {
            let inertia = finite_mat(r, i, "object.inertia")?;
            (RigidObject::new(mass, inertia), i.span(), "object.inertia")
        }
        (None, Some(b)) => {
            let size = finite_vec(r, b, "object.box")?;
            (
                RigidObject::solid_box(mass, size.into()),
                b.span(),
                "object.box",
            )
        }
        (None, None) => {
            r.report(
                o.mass.span(),
                "object",
                "`inertia` (3×3 about the CoM, object axes) or `box` (its size, m)",
                "neither",
            );
            return None;
        }
    };
    made.map_err(|e| {
        let (span, key) = match e {
            StickError::Mass { .. } => (o.mass.span(), "object.mass"),
            _ => (span, key),
        };
        r.report(span, key, "", e.to_string());
    })
    .ok()
}

fn arms(r: &mut Reporter, raw: &RawScene, folder: &Path) -> Option<Vec<Arm>> {
    let list = raw.arms.get_ref();
    if list.is_empty() {
        r.report(raw.arms.span(), "arm", "at least one [[arm]]", "none");
        return None;
    }
    let mut arms = Vec::with_capacity(list.len());
    for (k, arm) in list.iter().enumerate() {
        let a = arm.get_ref();
        let key = |field: &str| format!("arm[{k}].{field}");
        let name = a.name.get_ref().trim().to_string();
        let unique = if name.is_empty() {
            r.report(a.name.span(), key("name"), "a non-empty name", "\"\"");
            false
        } else if list[..k]
            .iter()
            .any(|b| b.get_ref().name.get_ref().trim() == name)
        {
            r.report(
                a.name.span(),
                key("name"),
                "a name unique in the scene",
                format!("a second \"{name}\""),
            );
            false
        } else {
            true
        };
        let grasp = grasp(r, a.grasp.get_ref(), &key("grasp"));
        let contact = match &a.grasp.get_ref().contact {
            Some(c) => contact(r, c.get_ref(), &key("grasp.contact")).map(Some),
            None => Some(None),
        };
        let robot = robot(r, a, arm.span(), &key(""), folder);
        if let (true, Some(grasp), Some(contact), Some(robot)) = (unique, grasp, contact, robot) {
            let location = r.locate(arm.span().start);
            arms.push(Arm {
                name,
                location,
                grasp,
                contact,
                robot,
            });
        }
    }
    (arms.len() == list.len()).then_some(arms)
}

/// The arm's robot: `None` on error, `Some(None)` when the arm names no URDF.
fn robot(
    r: &mut Reporter,
    a: &RawArm,
    arm_span: Range<usize>,
    key: &str,
    folder: &Path,
) -> Option<Option<ArmRobot>> {
    let Some(urdf) = &a.urdf else {
        for (present, field) in [
            (a.base.is_some(), "base"),
            (a.tool.is_some(), "tool"),
            (a.q0.is_some(), "q0"),
            (a.ft.is_some(), "ft"),
            (a.root.is_some(), "root"),
            (a.locked.is_some(), "locked"),
            (a.lock.is_some(), "lock"),
            (a.drives.is_some(), "drives"),
        ] {
            if present {
                r.report(
                    arm_span.clone(),
                    format!("{key}{field}"),
                    "a `urdf` for the arm it belongs to",
                    "no `urdf`",
                );
                return None;
            }
        }
        return Some(None);
    };
    let path = folder.join(urdf.get_ref());
    let mut ok = true;
    if !path.is_file() {
        r.report(
            urdf.span(),
            format!("{key}urdf"),
            "a URDF file (relative to the scene file)",
            format!("no file at {}", path.display()),
        );
        ok = false;
    }
    let base = match &a.base {
        Some(p) => pose(r, PoseKeys::of_pose(p), &format!("{key}base")),
        None => Some(Isometry3::identity()),
    };
    let tool = tool(r, a, arm_span, key);
    let q0 = q0(r, a, key);
    let ft = match &a.ft {
        Some(ft) => {
            let arm_name = a.name.get_ref().trim();
            let location = r.locate(ft.span().start);
            crate::ft::sensor(r, ft.get_ref(), arm_name, location, &format!("{key}ft")).map(Some)
        }
        None => Some(None),
    };
    let locked = locked(r, a, key);
    let drives = drives(r, a, key);
    let (base, (tool_link, tool_offset), q0, ft, locked) = (base?, tool?, q0?, ft?, locked?);
    let drives = drives?;
    ok.then_some(Some(ArmRobot {
        urdf: path,
        base,
        tool_link,
        tool_offset,
        q0,
        ft,
        root: a.root.as_ref().map(|s| s.get_ref().clone()),
        locked,
        lock: a
            .lock
            .as_ref()
            .map_or_else(Vec::new, |l| l.get_ref().clone()),
        drives,
    }))
}

/// The drive overrides, each value finite and ≥ 0.
fn drives(
    r: &mut Reporter,
    a: &RawArm,
    key: &str,
) -> Option<std::collections::BTreeMap<String, DriveOverride>> {
    let Some(drives) = &a.drives else {
        return Some(Default::default());
    };
    let mut ok = true;
    let mut out = std::collections::BTreeMap::new();
    for (joint, d) in drives.get_ref() {
        for (field, value) in [
            ("armature", d.armature),
            ("damping", d.damping),
            ("friction", d.friction),
        ] {
            if let Some(v) = value.filter(|v| !(v.is_finite() && *v >= 0.0)) {
                r.report(
                    drives.span(),
                    format!("{key}drives.{joint}.{field}"),
                    "a finite value ≥ 0",
                    v.to_string(),
                );
                ok = false;
            }
        }
        let (armature, damping, friction) = (d.armature, d.damping, d.friction);
        out.insert(
            joint.clone(),
            DriveOverride {
                armature,
                damping,
                friction,
            },
        );
    }
    ok.then_some(out)
}

/// The tool link and its offset; the key is required with a `urdf`.
fn tool(
    r: &mut Reporter,
    a: &RawArm,
    arm_span: Range<usize>,
    key: &str,
) -> Option<(String, Isometry3<f64>)> {
    let Some(t) = &a.tool else {
        r.report(
            arm_span,
            format!("{key}tool"),
            "`tool = { link = \"…\" }`, the URDF link that holds the grasp",
            "none",
        );
        return None;
    };
    let t = t.get_ref();
    let keys = PoseKeys {
        xyz: &t.xyz,
        rpy: &t.rpy,
        rpy_deg: &t.rpy_deg,
        quat: &t.quat,
    };
    pose(r, keys, &format!("{key}tool")).map(|offset| (t.link.get_ref().clone(), offset))
}

/// The IK start: `None` on error, `Some(None)` when not given.
/// The locked joints' values, finite.
fn locked(
    r: &mut Reporter,
    a: &RawArm,
    key: &str,
) -> Option<std::collections::BTreeMap<String, f64>> {
    let Some(locked) = &a.locked else {
        return Some(Default::default());
    };
    if let Some((joint, v)) = locked.get_ref().iter().find(|(_, v)| !v.is_finite()) {
        r.report(
            locked.span(),
            format!("{key}locked.{joint}"),
            "a finite joint position",
            v.to_string(),
        );
        return None;
    }
    Some(locked.get_ref().clone())
}

fn q0(r: &mut Reporter, a: &RawArm, key: &str) -> Option<Option<Vec<f64>>> {
    match &a.q0 {
        Some(q) if q.get_ref().iter().all(|x| x.is_finite()) => Some(Some(q.get_ref().clone())),
        Some(q) => {
            r.report(
                q.span(),
                format!("{key}q0"),
                "finite joint positions",
                format!("{:?}", q.get_ref()),
            );
            None
        }
        None => Some(None),
    }
}

fn xi_policy(r: &mut Reporter, raw: &RawScene) -> Option<XiPolicy> {
    let list = raw.arms.get_ref();
    let per_arm: Vec<Option<&Spanned<f64>>> =
        list.iter().map(|a| a.get_ref().xi.as_ref()).collect();
    let policy = match &raw.xi {
        None => per_arm_xi(r, raw, &per_arm)?,
        Some(top) => {
            if let Some(k) = per_arm.iter().position(Option::is_some) {
                let span = per_arm[k].expect("found").span();
                r.report(
                    span,
                    format!("arm[{k}].xi"),
                    "no per-arm ξ when the top-level `xi` is set",
                    "both",
                );
                return None;
            }
            top_level_xi(r, top, list.len())?
        }
    };
    if let XiPolicy::Given(xi) = &policy
        && let Err(e) = coarm_stick::check_xi(xi)
    {
        let (span, key) = match (&e, &raw.xi, per_arm.first()) {
            (StickError::XiNegative { index, .. }, None, _) => (
                per_arm[*index].expect("per-arm").span(),
                format!("arm[{index}].xi"),
            ),
            (_, Some(top), _) => (top.span(), "xi".to_string()),
            _ => (raw.arms.span(), "arm[*].xi".to_string()),
        };
        r.report(span, key, "", e.to_string());
        return None;
    }
    Some(policy)
}

/// Shares given in every `[[arm]]`.
fn per_arm_xi(
    r: &mut Reporter,
    raw: &RawScene,
    per_arm: &[Option<&Spanned<f64>>],
) -> Option<XiPolicy> {
    let list = raw.arms.get_ref();
    if let Some(k) = per_arm.iter().position(Option::is_none) {
        r.report(
            list[k].span(),
            format!("arm[{k}].xi"),
            "a load share ξ (or a top-level `xi`)",
            "none",
        );
        return None;
    }
    let mut xi = Vec::with_capacity(list.len());
    for (k, x) in per_arm.iter().enumerate() {
        xi.push(finite(
            r,
            x.expect("checked above"),
            &format!("arm[{k}].xi"),
        )?);
    }
    Some(XiPolicy::Given(xi))
}

/// The top-level `xi`: a policy name or one share per arm.
fn top_level_xi(r: &mut Reporter, top: &Spanned<toml::Value>, arms: usize) -> Option<XiPolicy> {
    Some(match top.get_ref() {
        toml::Value::String(s) if s == "equal" => XiPolicy::Equal,
        toml::Value::String(s) if s == "capacity" => XiPolicy::Capacity,
        toml::Value::String(s) if s == "max-margin" => XiPolicy::MaxMargin,
        toml::Value::Array(values) if values.len() == arms => {
            let xi: Option<Vec<f64>> = values
                .iter()
                .map(|v| {
                    v.as_float()
                        .or(v.as_integer().map(|i| i as f64))
                        .filter(|x| x.is_finite())
                })
                .collect();
            match xi {
                Some(xi) => XiPolicy::Given(xi),
                None => {
                    r.report(
                        top.span(),
                        "xi",
                        "finite numbers",
                        top.get_ref().to_string(),
                    );
                    return None;
                }
            }
        }
        other => {
            let expected =
                format!("\"equal\", \"capacity\", \"max-margin\" or {arms} numbers (one per arm)");
            r.report(top.span(), "xi", expected, other.to_string());
            return None;
        }
    })
}

fn grasp(r: &mut Reporter, g: &RawGrasp, key: &str) -> Option<Grasp> {
    let offset = finite_vec(r, &g.L, &format!("{key}.L"));
    let rotation = match (&g.R, &g.rpy, &g.rpy_deg) {
        (Some(m), None, None) => {
            finite_mat(r, m, &format!("{key}.R")).map(|r_ic| (r_ic, m.span(), "R"))
        }
        (None, Some(v), None) => finite_vec(r, v, &format!("{key}.rpy"))
            .map(|rpy| (grasp_rpy_to_r_ic(rpy), v.span(), "rpy")),
        (None, None, Some(v)) => finite_vec(r, v, &format!("{key}.rpy_deg")).map(|rpy| {
            (
                grasp_rpy_to_r_ic(rpy.map(f64::to_radians)),
                v.span(),
                "rpy_deg",
            )
        }),
        _ => {
            r.report(
                g.L.span(),
                key,
                "exactly one of `R` (R_ic), `rpy` or `rpy_deg`",
                "none or several",
            );
            None
        }
    };
    let (offset, (r_ic, span, which)) = (offset?, rotation?);
    Grasp::new(offset, r_ic)
        .map_err(|e| r.report(span, format!("{key}.{which}"), "", e.to_string()))
        .ok()
}

/// `grasp.contact = { mu, normal }`: μ finite and ≥ 0, the normal finite and not zero (normalised here).
fn contact(r: &mut Reporter, c: &RawContact, key: &str) -> Option<GraspContact> {
    let mu = finite(r, &c.mu, &format!("{key}.mu")).and_then(|mu| {
        if mu >= 0.0 {
            Some(mu)
        } else {
            let expected = "a friction coefficient μ ≥ 0";
            r.report(c.mu.span(), format!("{key}.mu"), expected, mu.to_string());
            None
        }
    });
    let normal = finite_vec(r, &c.normal, &format!("{key}.normal")).and_then(|n| {
        let unit = Unit::try_new(n, 1e-12);
        if unit.is_none() {
            r.report(
                c.normal.span(),
                format!("{key}.normal"),
                "a non-zero normal (grasp axes, pointing into the object)",
                format!("{:?}", c.normal.get_ref()),
            );
        }
        unit
    });
    Some(GraspContact {
        mu: mu?,
        normal: normal?,
    })
}

/// The pose keys shared by `object.pose`, `base`, `tool` and waypoints.
pub(crate) struct PoseKeys<'a> {
    xyz: &'a Option<Vec3>,
    rpy: &'a Option<Vec3>,
    rpy_deg: &'a Option<Vec3>,
    quat: &'a Option<Quat>,
}

impl<'a> PoseKeys<'a> {
    pub(crate) fn of_pose(p: &'a RawPose) -> Self {
        PoseKeys {
            xyz: &p.xyz,
            rpy: &p.rpy,
            rpy_deg: &p.rpy_deg,
            quat: &p.quat,
        }
    }
}

/// A pose from `xyz` and at most one of `rpy`, `rpy_deg`, `quat` (x, y, z, w).
pub(crate) fn pose(r: &mut Reporter, p: PoseKeys, key: &str) -> Option<Isometry3<f64>> {
    let xyz = match p.xyz {
        Some(v) => finite_vec(r, v, &format!("{key}.xyz"))?,
        None => Vector3::zeros(),
    };
    let rotation = match (p.rpy, p.rpy_deg, p.quat) {
        (None, None, None) => UnitQuaternion::identity(),
        (Some(v), None, None) => {
            let rpy = finite_vec(r, v, &format!("{key}.rpy"))?;
            UnitQuaternion::from_euler_angles(rpy.x, rpy.y, rpy.z)
        }
        (None, Some(v), None) => {
            let rpy = finite_vec(r, v, &format!("{key}.rpy_deg"))?.map(f64::to_radians);
            UnitQuaternion::from_euler_angles(rpy.x, rpy.y, rpy.z)
        }
        (None, None, Some(q)) => {
            let [x, y, z, w] = *q.get_ref();
            let norm = (x * x + y * y + z * z + w * w).sqrt();
            if !norm.is_finite() || (norm - 1.0).abs() > 1e-6 {
                r.report(
                    q.span(),
                    format!("{key}.quat"),
                    "a unit quaternion (x, y, z, w), |q| = 1 ± 1e-6",
                    format!("|q| = {norm}"),
                );
                return None;
            }
            UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z))
        }
        _ => {
            let span = [p.rpy, p.rpy_deg]
                .into_iter()
                .flatten()
                .next()
                .map_or(0..0, |v| v.span());
            r.report(
                span,
                key,
                "at most one of `rpy`, `rpy_deg`, `quat`",
                "several",
            );
            return None;
        }
    };
    Some(Isometry3::from_parts(Translation3::from(xyz), rotation))
}

fn trajectory(
    r: &mut Reporter,
    t: &RawTrajectory,
    object: &RawObject,
) -> (Option<Trajectory>, Option<f64>) {
    let dt = match &t.dt {
        Some(dt) => finite(r, dt, "trajectory.dt").and_then(|v| {
            if v > 0.0 {
                Some(v)
            } else {
                r.report(
                    dt.span(),
                    "trajectory.dt",
                    "a positive step (s)",
                    v.to_string(),
                );
                None
            }
        }),
        None => Some(DEFAULT_DT),
    };
    let trajectory = match (&t.segments, &t.waypoints) {
        (Some(segments), None) => {
            if !no_waypoint_keys(r, t) {
                return (None, dt);
            }
            let initial = match &object.pose {
                Some(p) => pose(r, PoseKeys::of_pose(p), "object.pose"),
                None => Some(Isometry3::identity()),
            };
            initial.and_then(|initial| from_segments(r, t, segments, initial))
        }
        (None, Some(waypoints)) => {
            if !no_segment_keys(r, t, object) {
                return (None, dt);
            }
            from_waypoints(r, t, waypoints)
        }
        (Some(s), Some(_)) => {
            r.report(
                s.span(),
                "trajectory",
                "one of `segments` or `waypoints`",
                "both",
            );
            None
        }
        (None, None) => {
            r.report(0..0, "trajectory", "`segments` or `waypoints`", "neither");
            None
        }
    };
    let trajectory = match (&t.retimed, trajectory) {
        (Some(tables), Some(base)) => retimed(r, tables, base),
        (_, trajectory) => trajectory,
    };
    (trajectory, dt)
}

/// The path of `base` timed by `trajectory.retimed`.
fn retimed(
    r: &mut Reporter,
    tables: &Spanned<Vec<Spanned<crate::raw::RawTimingTable>>>,
    base: Trajectory,
) -> Option<Trajectory> {
    let knots: Vec<Vec<Knot>> = tables
        .get_ref()
        .iter()
        .map(|table| {
            table
                .get_ref()
                .knots
                .get_ref()
                .iter()
                .map(|&[t, s, sd]| Knot { t, s, sd })
                .collect()
        })
        .collect();
    Trajectory::retimed(base, knots)
        .map_err(|e| match e {
            TrajectoryError::Knot {
                table,
                knot,
                what,
                expected,
                found,
            } => r.report(
                tables.get_ref()[table].get_ref().knots.span(),
                format!("trajectory.retimed[{table}].knots[{knot}]"),
                format!("{what} {expected}"),
                found.to_string(),
            ),
            other => r.report(
                tables.span(),
                "trajectory.retimed",
                "one timing table per moving leg of the path",
                other.to_string(),
            ),
        })
        .ok()
}

/// With `segments`: no timing keys (they go with waypoints); reports the first found.
fn no_waypoint_keys(r: &mut Reporter, t: &RawTrajectory) -> bool {
    for (present, name) in [
        (t.timing.as_ref().map(|s| s.span()), "timing"),
        (t.ramp.as_ref().map(|s| s.span()), "ramp"),
    ] {
        if let Some(span) = present {
            r.report(
                span,
                format!("trajectory.{name}"),
                "no timing keys with `segments` (they go with `waypoints`)",
                name,
            );
            return false;
        }
    }
    true
}

/// With `waypoints`: no start pose or initial velocities (the first waypoint is the
/// start, at rest); reports the first found.
fn no_segment_keys(r: &mut Reporter, t: &RawTrajectory, object: &RawObject) -> bool {
    if let Some(p) = &object.pose {
        let span = p
            .xyz
            .as_ref()
            .or(p.rpy.as_ref())
            .or(p.rpy_deg.as_ref())
            .map_or(0..0, |v| v.span());
        r.report(
            span,
            "object.pose",
            "no `object.pose` with waypoints (the first waypoint is the start)",
            "both",
        );
        return false;
    }
    for (present, name) in [
        (&t.initial_velocity, "initial_velocity"),
        (&t.initial_angular_velocity, "initial_angular_velocity"),
    ] {
        if let Some(v) = present {
            r.report(
                v.span(),
                format!("trajectory.{name}"),
                "no initial velocity with waypoints (legs start at rest)",
                "one",
            );
            return false;
        }
    }
    true
}

fn from_segments(
    r: &mut Reporter,
    t: &RawTrajectory,
    raw_segments: &Spanned<Vec<Spanned<crate::raw::RawSegment>>>,
    initial: Isometry3<f64>,
) -> Option<Trajectory> {
    let v0 = t
        .initial_velocity
        .as_ref()
        .map_or(Some(Vector3::zeros()), |v| {
            finite_vec(r, v, "trajectory.initial_velocity")
        });
    let w0 = t
        .initial_angular_velocity
        .as_ref()
        .map_or(Some(Vector3::zeros()), |v| {
            finite_vec(r, v, "trajectory.initial_angular_velocity")
        });
    let list = raw_segments.get_ref();
    let mut segments = Vec::with_capacity(list.len());
    for (k, s) in list.iter().enumerate() {
        let s = s.get_ref();
        let key = |f: &str| format!("trajectory.segments[{k}].{f}");
        let zero = Some(Vector3::zeros());
        let parts = (
            finite(r, &s.from, &key("from")),
            finite(r, &s.to, &key("to")),
            s.linear
                .as_ref()
                .map_or(zero, |v| finite_vec(r, v, &key("linear"))),
            s.angular
                .as_ref()
                .map_or(zero, |v| finite_vec(r, v, &key("angular"))),
        );
        if let (Some(from), Some(to), Some(linear), Some(angular)) = parts {
            segments.push(Segment {
                from,
                to,
                linear,
                angular,
            });
        }
    }
    let (v0, w0) = (v0?, w0?);
    if segments.len() != list.len() {
        return None;
    }
    Trajectory::from_segments(initial, v0, w0, segments)
        .map_err(|e| report_segment_error(r, e, raw_segments))
        .ok()
}

/// A segment error located at the key that causes it.
fn report_segment_error(
    r: &mut Reporter,
    e: TrajectoryError,
    raw_segments: &Spanned<Vec<Spanned<crate::raw::RawSegment>>>,
) {
    let list = raw_segments.get_ref();
    let at = |i: usize| list[i].get_ref();
    let (span, key, expected, found) = match e {
        TrajectoryError::NotIncreasing { index, from, to } => (
            at(index).to.span(),
            format!("trajectory.segments[{index}].to"),
            format!("a time after `from` = {from}"),
            to.to_string(),
        ),
        TrajectoryError::Overlap {
            index,
            from,
            previous_to,
        } => (
            at(index).from.span(),
            format!("trajectory.segments[{index}].from"),
            format!("{previous_to}, the end of the previous segment (segments overlap)"),
            from.to_string(),
        ),
        TrajectoryError::Gap {
            index,
            from,
            previous_to,
        } => (
            at(index).from.span(),
            format!("trajectory.segments[{index}].from"),
            format!("{previous_to}, the end of the previous segment (segments leave a gap)"),
            from.to_string(),
        ),
        _ => (
            raw_segments.span(),
            "trajectory.segments".into(),
            "at least one segment".into(),
            "none".into(),
        ),
    };
    r.report(span, key, expected, found);
}

fn from_waypoints(
    r: &mut Reporter,
    t: &RawTrajectory,
    raw_waypoints: &Spanned<Vec<Spanned<crate::raw::RawWaypoint>>>,
) -> Option<Trajectory> {
    let timing = timing(r, t);
    let list = raw_waypoints.get_ref();
    let mut waypoints = Vec::with_capacity(list.len());
    for (k, w) in list.iter().enumerate() {
        let w = w.get_ref();
        let key = format!("trajectory.waypoints[{k}]");
        let time = finite(r, &w.t, &format!("{key}.t"));
        let keys = PoseKeys {
            xyz: &w.xyz,
            rpy: &w.rpy,
            rpy_deg: &w.rpy_deg,
            quat: &w.quat,
        };
        if let (Some(t), Some(pose)) = (time, pose(r, keys, &key)) {
            waypoints.push(Waypoint { t, pose });
        }
    }
    let timing = timing?;
    if waypoints.len() != list.len() {
        return None;
    }
    Trajectory::from_waypoints(waypoints, timing)
        .map_err(|e| match e {
            TrajectoryError::WaypointTime { index, t, previous } => r.report(
                list[index].get_ref().t.span(),
                format!("trajectory.waypoints[{index}].t"),
                format!("a time after {previous}"),
                t.to_string(),
            ),
            _ => r.report(
                raw_waypoints.span(),
                "trajectory.waypoints",
                "at least two waypoints",
                list.len().to_string(),
            ),
        })
        .ok()
}

/// `timing` and `ramp` of waypoint legs.
fn timing(r: &mut Reporter, t: &RawTrajectory) -> Option<Timing> {
    match t.timing.as_ref().map(|s| s.get_ref().as_str()) {
        None | Some("quintic") => match &t.ramp {
            None => Some(Timing::Quintic),
            Some(v) => {
                let expected = "`ramp` only with `timing = \"trapezoidal\"`";
                r.report(v.span(), "trajectory.ramp", expected, "quintic timing");
                None
            }
        },
        Some("trapezoidal") => match &t.ramp {
            None => Some(Timing::Trapezoidal { ramp: DEFAULT_RAMP }),
            Some(v) => finite(r, v, "trajectory.ramp").and_then(|ramp| {
                if ramp > 0.0 && ramp <= 0.5 {
                    Some(Timing::Trapezoidal { ramp })
                } else {
                    r.report(
                        v.span(),
                        "trajectory.ramp",
                        "a fraction in (0, 0.5]",
                        ramp.to_string(),
                    );
                    None
                }
            }),
        },
        Some(other) => {
            let span = t.timing.as_ref().map_or(0..0, |s| s.span());
            r.report(
                span,
                "trajectory.timing",
                "\"quintic\" or \"trapezoidal\"",
                format!("\"{other}\""),
            );
            None
        }
    }
}

pub(crate) fn finite(r: &mut Reporter, v: &Spanned<f64>, key: &str) -> Option<f64> {
    let x = *v.get_ref();
    if x.is_finite() {
        Some(x)
    } else {
        r.report(v.span(), key, "a finite number", x.to_string());
        None
    }
}

pub(crate) fn finite_vec(r: &mut Reporter, v: &Vec3, key: &str) -> Option<Vector3<f64>> {
    let x = Vector3::from(*v.get_ref());
    if x.iter().all(|c| c.is_finite()) {
        Some(x)
    } else {
        r.report(
            v.span(),
            key,
            "3 finite numbers",
            format!("{:?}", v.get_ref()),
        );
        None
    }
}

pub(crate) fn finite_mat(r: &mut Reporter, m: &Mat3, key: &str) -> Option<Matrix3<f64>> {
    let rows = m.get_ref();
    if rows.iter().flatten().all(|c| c.is_finite()) {
        Some(Matrix3::from_fn(|i, j| rows[i][j]))
    } else {
        r.report(
            m.span(),
            key,
            "a 3×3 matrix of finite numbers (rows)",
            format!("{rows:?}"),
        );
        None
    }
}
