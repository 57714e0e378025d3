//! `coarm new`: a complete, commented scene from a box, its mass and the arms' URDFs —
//! each arm's grasp on a named face with a tool orientation its kinematics can hold,
//! a lift as the trajectory, and every base placed by [`crate::place`].

use crate::edit::relative;
use crate::reach::Workspace;
use crate::{PlaceError, Placement, Problem, Requirements, place, write_bases};
use coarm_robot::Model;
use coarm_scene::Scene;
use nalgebra::{Matrix3, Rotation3, Vector3};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// The carried box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxObject {
    /// Sides (m, object axes).
    pub size: Vector3<f64>,
    /// kg.
    pub mass: f64,
}

impl BoxObject {
    /// Reads `box:LX,LY,LZ:MASS` (m, kg; every side and the mass positive).
    pub fn parse(spec: &str) -> Result<BoxObject, PlaceError> {
        let bad = || PlaceError::Argument {
            option: "--object",
            value: spec.to_string(),
            expected: "box:LX,LY,LZ:MASS with every side LX, LY, LZ > 0 (m) and MASS > 0 (kg)"
                .into(),
        };
        let rest = spec.strip_prefix("box:").ok_or_else(bad)?;
        let (sides, mass) = rest.split_once(':').ok_or_else(bad)?;
        let sides = numbers(sides).filter(|s| s.len() == 3).ok_or_else(bad)?;
        let mass: f64 = mass.trim().parse().map_err(|_| bad())?;
        if sides
            .iter()
            .chain([&mass])
            .any(|x| !(x.is_finite() && *x > 0.0))
        {
            return Err(bad());
        }
        Ok(BoxObject {
            size: Vector3::new(sides[0], sides[1], sides[2]),
            mass,
        })
    }
}

/// Comma-separated numbers, `None` when one is not a finite number.
fn numbers(text: &str) -> Option<Vec<f64>> {
    text.split(',')
        .map(|x| x.trim().parse::<f64>().ok().filter(|x| x.is_finite()))
        .collect()
}

/// One arm of the new scene: `NAME=URDF[:TOOL_LINK]`.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmSpec {
    /// Its name in the scene.
    pub name: String,
    /// The URDF file.
    pub urdf: PathBuf,
    /// The link that holds the grasp (default: the URDF's `tool` link, else the tip of
    /// its longest chain).
    pub tool_link: Option<String>,
}

impl ArmSpec {
    /// Reads `NAME=URDF[:TOOL_LINK]`.
    pub fn parse(spec: &str) -> Result<ArmSpec, PlaceError> {
        let (name, rest) = spec
            .split_once('=')
            .filter(|(n, r)| !n.is_empty() && !r.is_empty())
            .ok_or_else(|| PlaceError::Argument {
                option: "--arm",
                value: spec.to_string(),
                expected: "NAME=URDF[:TOOL_LINK]".into(),
            })?;
        // A tool link has no path separator; a colon inside a path is part of the path.
        let (urdf, tool) = match rest.rsplit_once(':') {
            Some((u, t)) if !t.is_empty() && !t.contains(['/', '\\']) => (u, Some(t.to_string())),
            _ => (rest, None),
        };
        Ok(ArmSpec {
            name: name.to_string(),
            urdf: PathBuf::from(urdf),
            tool_link: tool,
        })
    }
}

/// A face of the box, outward normal along an object axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Face {
    /// +x.
    PlusX,
    /// −x.
    MinusX,
    /// +y.
    PlusY,
    /// −y.
    MinusY,
    /// +z.
    Top,
}

impl Face {
    /// The faces in the order arms get them when `--grasp` does not say.
    pub const ORDER: [Face; 5] = [
        Face::MinusX,
        Face::PlusX,
        Face::MinusY,
        Face::PlusY,
        Face::Top,
    ];

    /// The face a word names: `+x`, `-x`, `+y`, `-y`, `top`.
    pub fn from_word(word: &str) -> Option<Face> {
        Face::ORDER.into_iter().find(|f| f.word() == word)
    }

    /// Its word.
    pub fn word(self) -> &'static str {
        match self {
            Face::PlusX => "+x",
            Face::MinusX => "-x",
            Face::PlusY => "+y",
            Face::MinusY => "-y",
            Face::Top => "top",
        }
    }

    /// The outward unit normal (object axes).
    pub fn normal(self) -> Vector3<f64> {
        match self {
            Face::PlusX => Vector3::x(),
            Face::MinusX => -Vector3::x(),
            Face::PlusY => Vector3::y(),
            Face::MinusY => -Vector3::y(),
            Face::Top => Vector3::z(),
        }
    }
}

/// Where and how an arm holds the box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GraspSpec {
    /// At the centre of a face, with a tool orientation the arm can hold.
    Face(Face),
    /// L (m, object axes) and e_i's orientation in the object frame (roll, pitch, yaw in
    /// degrees, Rz·Ry·Rx).
    Frame {
        /// L_i.
        l: [f64; 3],
        /// Degrees.
        rpy_deg: [f64; 3],
    },
}

impl GraspSpec {
    /// Reads `NAME=FACE` or `NAME=LX,LY,LZ,ROLL,PITCH,YAW`: the arm's name and its grasp.
    pub fn parse(spec: &str) -> Result<(String, GraspSpec), PlaceError> {
        let bad = || {
            PlaceError::Argument {
            option: "--grasp",
            value: spec.to_string(),
            expected: "NAME=FACE with FACE one of +x, -x, +y, -y, top, or NAME=LX,LY,LZ,ROLL,PITCH,YAW (m, degrees)".into(),
        }
        };
        let (name, what) = spec
            .split_once('=')
            .filter(|(n, _)| !n.is_empty())
            .ok_or_else(bad)?;
        let grasp = match Face::from_word(what.trim()) {
            Some(face) => GraspSpec::Face(face),
            None => {
                let x = numbers(what).filter(|x| x.len() == 6).ok_or_else(bad)?;
                GraspSpec::Frame {
                    l: [x[0], x[1], x[2]],
                    rpy_deg: [x[3], x[4], x[5]],
                }
            }
        };
        Ok((name.to_string(), grasp))
    }
}

/// What `coarm new` is asked for.
#[derive(Debug, Clone)]
pub struct NewScene {
    /// The box.
    pub object: BoxObject,
    /// The arms and their grasps, in scene order.
    pub arms: Vec<(ArmSpec, GraspSpec)>,
    /// How far the box is lifted (m) …
    pub lift: f64,
    /// … in how long (s), rest to rest.
    pub duration: f64,
}

/// A scene written and placed.
#[derive(Debug, Clone)]
pub struct Created {
    /// The scene text with every base placed.
    pub text: String,
    /// The scene it is (before placement: bases at their mounting only).
    pub scene: Scene,
    /// The placement.
    pub placement: Placement,
    /// Arms placed (every arm).
    pub movable: Vec<usize>,
}

/// A grasp frame chosen for an arm: L, e_i's orientation in the object frame and why.
#[derive(Debug, Clone)]
struct Hold {
    l: Vector3<f64>,
    orientation: Rotation3<f64>,
    why: String,
}

/// Writes the scene for `out` (its folder is where the URDF paths start), chooses each
/// arm's tool orientation and mounting height from its kinematics, and places every base.
pub fn create(
    spec: &NewScene,
    out: &Path,
    floor: Option<f64>,
    req: Requirements,
) -> Result<Created, PlaceError> {
    check_spec(spec)?;
    let tools: Vec<String> = spec
        .arms
        .iter()
        .map(|(arm, _)| tool_link(arm))
        .collect::<Result<_, _>>()?;
    // The arms' kinematics: fixed tool axes and the height where each has most room.
    let draft = text(
        spec,
        out,
        &tools,
        &vec![None; spec.arms.len()],
        &vec![0.0; spec.arms.len()],
    )?;
    let scene = parse(&draft, out)?;
    let rigs = coarm_carry::rigs(&scene)?;
    let workspaces: Vec<Workspace> = rigs.iter().map(Workspace::of).collect();
    let choices: Vec<Vec<Hold>> = spec
        .arms
        .iter()
        .zip(&workspaces)
        .map(|((_, grasp), ws)| holds(*grasp, &spec.object, ws))
        .collect();
    let rise = (spec.lift.min(0.0), spec.lift.max(0.0));
    let heights: Vec<f64> = choices
        .iter()
        .zip(&workspaces)
        .zip(&spec.arms)
        .map(|((c, ws), (arm, _))| match floor {
            Some(z) => Ok(z),
            None => ws
                .mounting_height(rise)
                .map(|h| c[0].l.z - h)
                .ok_or_else(|| PlaceError::OutOfReach {
                    arm: arm.name.clone(),
                    why: format!(
                        "a lift of {} m is more than its kinematics reach in height ({:.3} .. {:.3} m above its base)",
                        spec.lift,
                        ws.heights().0,
                        ws.heights().1
                    ),
                }),
        })
        .collect::<Result<_, _>>()?;
    // Each arm's orientation: the one its search alone scores best (arms separate at
    // fixed shares: see `search`).
    let variants = choices.iter().map(Vec::len).max().unwrap_or(1);
    let mut best: Vec<(usize, Option<crate::Assessment>)> = vec![(0, None); spec.arms.len()];
    for k in 0..variants {
        let pick: Vec<Option<&Hold>> = choices.iter().map(|c| c.get(k).or(c.last())).collect();
        let scene = parse(&text(spec, out, &tools, &pick, &heights)?, out)?;
        let problem = Problem::new(&scene, &[], None, req)?;
        for (i, c) in choices.iter().enumerate() {
            if k >= c.len() {
                continue;
            }
            let score = crate::search::search_arm(&problem, i)
                .ok()
                .map(|s| s.optima[0].1.clone());
            let improves = match (&score, &best[i].1) {
                (Some(s), Some(b)) => s.better_than(b, None),
                (Some(_), None) => true,
                _ => false,
            };
            if improves {
                best[i] = (k, score);
            }
        }
    }
    let pick: Vec<Option<&Hold>> = choices.iter().zip(&best).map(|(c, b)| c.get(b.0)).collect();
    let draft = text(spec, out, &tools, &pick, &heights)?;
    let scene = parse(&draft, out)?;
    let problem = Problem::new(&scene, &[], None, req)?;
    let placement = place(&problem)?;
    let note = format!(
        "placed by coarm place: margin {:.1} %",
        100.0 * placement.result.margin
    );
    let bases: Vec<_> = scene
        .arms
        .iter()
        .zip(&placement.poses)
        .map(|(a, p)| (a.name.clone(), *p, note.clone()))
        .collect();
    let text = write_bases(&draft, &out.display().to_string(), &bases)?;
    let movable = problem.movable.clone();
    drop(problem);
    Ok(Created {
        text,
        scene,
        placement,
        movable,
    })
}

fn parse(text: &str, out: &Path) -> Result<Scene, PlaceError> {
    Ok(Scene::from_toml(text, out)?)
}

fn check_spec(spec: &NewScene) -> Result<(), PlaceError> {
    if spec.arms.is_empty() {
        return Err(PlaceError::Argument {
            option: "--arm",
            value: "(none)".into(),
            expected: "at least one NAME=URDF[:TOOL_LINK]".into(),
        });
    }
    let bad = |option, value: f64, expected: &str| PlaceError::Argument {
        option,
        value: value.to_string(),
        expected: expected.into(),
    };
    if !spec.lift.is_finite() {
        return Err(bad("--lift", spec.lift, "a finite height (m)"));
    }
    if !(spec.duration.is_finite() && spec.duration > 0.0) {
        return Err(bad("--duration", spec.duration, "a positive duration (s)"));
    }
    Ok(())
}

/// The arm's tool link: the one asked for, which must be a link of the URDF; else the
/// URDF's `tool` link; else the tip of its longest chain.
fn tool_link(arm: &ArmSpec) -> Result<String, PlaceError> {
    let robot_error = |message: String| PlaceError::Robot {
        arm: arm.name.clone(),
        urdf: arm.urdf.display().to_string(),
        message,
    };
    let model = Model::from_urdf_file(&arm.urdf).map_err(|e| robot_error(e.to_string()))?;
    let links: Vec<&str> = model.frame_names().collect();
    match &arm.tool_link {
        Some(link) if links.contains(&link.as_str()) => Ok(link.clone()),
        Some(link) => Err(robot_error(format!(
            "expected a tool link of the URDF ({}), found \"{link}\"",
            links.join(", ")
        ))),
        None if links.contains(&"tool") => Ok("tool".into()),
        None => Ok(deepest_link(&model)),
    }
}

/// The link farthest from the root, counted in joints (fixed ones too).
fn deepest_link(model: &Model) -> String {
    let parents: Vec<(&str, &str)> = model
        .joints()
        .iter()
        .chain(model.fixed_joints())
        .map(|j| (j.child_link.as_str(), j.parent_link.as_str()))
        .collect();
    parents
        .iter()
        .map(|(child, _)| *child)
        .max_by_key(|l| depth(&parents, l))
        .unwrap_or_default()
        .to_string()
}

/// Joints from `link` to the root, following (child, parent) pairs.
fn depth<'a>(parents: &[(&'a str, &'a str)], mut link: &'a str) -> usize {
    let mut d = 0;
    while let Some((_, parent)) = parents.iter().find(|(c, _)| *c == link) {
        link = parent;
        d += 1;
        if d > parents.len() {
            break;
        }
    }
    d
}

/// The grasp frames to try for a face, those the arm's kinematics can hold: tool z
/// pointing down (at the face's centre), or into the face (sides only); an arm whose
/// kinematics keep a tool axis fixed (a SCARA) gets only frames with that axis where
/// it points. An explicit frame is the only one.
fn holds(grasp: GraspSpec, object: &BoxObject, ws: &Workspace) -> Vec<Hold> {
    let face = match grasp {
        GraspSpec::Frame { l, rpy_deg } => {
            let [r, p, y] = rpy_deg.map(f64::to_radians);
            return vec![Hold {
                l: Vector3::from(l),
                orientation: Rotation3::from_euler_angles(r, p, y),
                why: "as given".into(),
            }];
        }
        GraspSpec::Face(face) => face,
    };
    let n = face.normal();
    let l = n.component_mul(&object.size) / 2.0;
    let down = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[
        -Vector3::x(),
        Vector3::y(),
        -Vector3::z(),
    ]));
    let mut frames = vec![(down, "tool z pointing down".to_string())];
    if face != Face::Top {
        let (z, x) = (-n, -Vector3::z());
        let into = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, z.cross(&x), z]));
        frames.push((into, "tool z into the face".to_string()));
    }
    let frames = match ws.fixed_axis() {
        None => frames,
        Some((axis, direction)) => {
            let held: Vec<_> = frames
                .into_iter()
                .filter(|(r, _)| (r.matrix().column(axis) - direction).norm() < 1e-6)
                .map(|(r, why)| {
                    (
                        r,
                        format!(
                            "{why} (its kinematics keep the tool's {} axis fixed)",
                            ["x", "y", "z"][axis]
                        ),
                    )
                })
                .collect();
            if held.is_empty() {
                // Turn the local axis onto its fixed direction, the least rotation that does.
                let local = Vector3::ith(axis, 1.0);
                let r = Rotation3::rotation_between(&local, &direction).unwrap_or_else(|| {
                    let across = if axis == 0 {
                        Vector3::y()
                    } else {
                        Vector3::x()
                    };
                    Rotation3::from_axis_angle(
                        &nalgebra::Unit::new_normalize(across),
                        std::f64::consts::PI,
                    )
                });
                vec![(
                    r,
                    format!(
                        "its kinematics keep the tool's {} axis fixed",
                        ["x", "y", "z"][axis]
                    ),
                )]
            } else {
                held
            }
        }
    };
    frames
        .into_iter()
        .map(|(orientation, why)| Hold {
            l,
            orientation,
            why: format!("on the {} face, {why}", face.word()),
        })
        .collect()
}

/// The scene's text: object, arms (grasp `holds[i]`, base at height `heights[i]`, not
/// yet placed), trajectory; every block commented.
fn text(
    spec: &NewScene,
    out: &Path,
    tools: &[String],
    holds: &[Option<&Hold>],
    heights: &[f64],
) -> Result<String, PlaceError> {
    let name = out
        .file_stem()
        .map_or_else(|| "scene".into(), |s| s.to_string_lossy().into_owned());
    let b = &spec.object;
    let mut s = String::new();
    let f = |x: f64| format!("{:?}", (x * 1e6).round() / 1e6 + 0.0);
    let v = |x: [f64; 3]| format!("[{}, {}, {}]", f(x[0]), f(x[1]), f(x[2]));
    let _ = writeln!(
        s,
        "# A {} × {} × {} m box of {} kg carried by {} arm(s), written by `coarm new`.\n\
         # Every base is placed by `coarm place` (its comment gives the carry's torque margin);\n\
         # run `coarm place` again after editing grasps, object or trajectory.\n",
        f(b.size.x),
        f(b.size.y),
        f(b.size.z),
        f(b.mass),
        spec.arms.len()
    );
    let _ = writeln!(s, "name = \"{name}\"\n");
    let _ = writeln!(
        s,
        "# The constant shares ξ that keep the joints furthest from their torque limits."
    );
    let _ = writeln!(s, "xi = \"max-margin\"\n");
    let _ = writeln!(s, "[object]\nmass = {}                  # kg", f(b.mass));
    let _ = writeln!(
        s,
        "box = {}   # m, object axes: a solid box's inertia, collisions\n",
        v([b.size.x, b.size.y, b.size.z])
    );
    let folder = out.parent().unwrap_or(Path::new(""));
    for (i, (arm, _)) in spec.arms.iter().enumerate() {
        let _ = writeln!(s, "[[arm]]\nname = \"{}\"", arm.name);
        let _ = writeln!(
            s,
            "urdf = \"{}\"   # a relative path starts at this file's folder",
            relative(&arm.urdf, folder).display()
        );
        let _ = writeln!(s, "base = {{ xyz = [0.0, 0.0, {}] }}", f(heights[i]));
        let _ = writeln!(s, "tool = {{ link = \"{}\" }}", tools[i]);
        match holds[i] {
            Some(h) => {
                let (r, p, y) = h.orientation.euler_angles();
                let _ = writeln!(s, "# The grasp {}.", h.why);
                let _ = writeln!(
                    s,
                    "grasp.L = {}   # m, object axes, from the centre of mass",
                    v(h.l.into())
                );
                let _ = writeln!(
                    s,
                    "grasp.rpy_deg = {}   # e_i in the object frame (Rz·Ry·Rx)\n",
                    v([r, p, y].map(f64::to_degrees))
                );
            }
            None => {
                let _ = writeln!(
                    s,
                    "grasp.L = [0.0, 0.0, 0.0]\ngrasp.rpy_deg = [0.0, 180.0, 0.0]\n"
                );
            }
        }
    }
    let _ = writeln!(
        s,
        "# Lifted {} m in {} s, rest to rest (a quintic: zero velocity and acceleration at both ends).\n\
         [trajectory]\ndt = 0.01\ntiming = \"quintic\"\nwaypoints = [\n  {{ t = 0.0, xyz = [0.0, 0.0, 0.0] }},\n  {{ t = {}, xyz = [0.0, 0.0, {}] }},\n]",
        f(spec.lift),
        f(spec.duration),
        f(spec.duration),
        f(spec.lift)
    );
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_box_needs_three_positive_sides_and_a_positive_mass() {
        let b = BoxObject::parse("box:0.4,0.3,0.2:5").unwrap();
        assert_eq!((b.size, b.mass), (Vector3::new(0.4, 0.3, 0.2), 5.0));
        for bad in [
            "box:0.4,0,0.2:5",
            "box:0.4,0.3,-0.2:5",
            "box:0.4,0.3:5",
            "box:0.4,0.3,0.2:0",
            "ball:0.1:1",
            "box:a,b,c:1",
        ] {
            let e = BoxObject::parse(bad).unwrap_err().to_string();
            assert!(
                e.starts_with(&format!("--object {bad}: expected box:LX,LY,LZ:MASS")),
                "{e}"
            );
        }
    }

    #[test]
    fn arms_and_grasps_are_read_and_bad_faces_named() {
        let a = ArmSpec::parse("left=../robots/puma560.urdf:tool").unwrap();
        assert_eq!(
            (a.name.as_str(), a.urdf.as_path(), a.tool_link.as_deref()),
            ("left", Path::new("../robots/puma560.urdf"), Some("tool"))
        );
        assert_eq!(ArmSpec::parse("left=r.urdf").unwrap().tool_link, None);
        assert!(ArmSpec::parse("=r.urdf").is_err());
        assert_eq!(
            GraspSpec::parse("left=+y").unwrap(),
            ("left".into(), GraspSpec::Face(Face::PlusY))
        );
        assert_eq!(
            GraspSpec::parse("left=0.1,0,0.2,0,180,0").unwrap().1,
            GraspSpec::Frame {
                l: [0.1, 0.0, 0.2],
                rpy_deg: [0.0, 180.0, 0.0]
            }
        );
        let e = GraspSpec::parse("left=bottom").unwrap_err().to_string();
        assert!(
            e.starts_with(
                "--grasp left=bottom: expected NAME=FACE with FACE one of +x, -x, +y, -y, top"
            ),
            "{e}"
        );
    }

    #[test]
    fn face_frames_are_rotations_with_the_tool_axis_where_it_is_said_to_point() {
        let object = BoxObject {
            size: Vector3::new(0.4, 0.3, 0.2),
            mass: 1.0,
        };
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/wang1997_board.toml"
        );
        let rigs = coarm_carry::rigs(&Scene::load(Path::new(path)).unwrap()).unwrap();
        let (scara, puma) = (Workspace::of(&rigs[0]), Workspace::of(&rigs[1]));
        let side = holds(GraspSpec::Face(Face::PlusX), &object, &puma);
        assert_eq!(side.len(), 2);
        for h in &side {
            assert_eq!(h.l, Vector3::new(0.2, 0.0, 0.0));
            let r = h.orientation.matrix();
            assert!(
                (r.determinant() - 1.0).abs() < 1e-12
                    && (r * r.transpose() - Matrix3::identity()).norm() < 1e-12
            );
        }
        assert!(
            (side[1].orientation * Vector3::z() + Vector3::x()).norm() < 1e-12,
            "into the +x face"
        );
        // The SCARA's quill stays vertical: only the downward frame.
        let held = holds(GraspSpec::Face(Face::PlusX), &object, &scara);
        assert_eq!(held.len(), 1);
        assert!((held[0].orientation * Vector3::z() + Vector3::z()).norm() < 1e-12);
        assert_eq!(
            holds(GraspSpec::Face(Face::Top), &object, &puma)[0].l,
            Vector3::new(0.0, 0.0, 0.1)
        );
    }
}
