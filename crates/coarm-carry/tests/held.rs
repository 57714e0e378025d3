//! The load on locked joints that carry arms, on TIAGo Pro (PAL Robotics' URDF as
//! published, tests/data/urdf): its two arms hold a box at rest with the vertical torso
//! lift locked. At rest the lift holds the weight of everything above it, arms and box:
//! F = g (m_above + M), with m_above summed here from the URDF's `<inertial>` masses.

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use coarm_carry::check::check;
use coarm_robot::{ChainSpec, Model, PackagePath};
use coarm_scene::Scene;

const G: f64 = 9.81;
const BOX_MASS: f64 = 3.0;

fn tiago() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/urdf/tiago_pro.urdf")
}

/// Mass of `link` and everything below it, from the URDF read by urdf-rs.
fn subtree_mass(urdf: &Path, link: &str) -> f64 {
    let robot = urdf_rs::read_file(urdf).unwrap();
    let mass: HashMap<&str, f64> = robot
        .links
        .iter()
        .map(|l| (l.name.as_str(), l.inertial.mass.value))
        .collect();
    let mut below = HashSet::from([link.to_string()]);
    let mut grew = true;
    while grew {
        grew = false;
        for j in &robot.joints {
            if below.contains(&j.parent.link) && below.insert(j.child.link.clone()) {
                grew = true;
            }
        }
    }
    below.iter().map(|l| mass[l.as_str()]).sum()
}

/// A scene in which both arms hold a box at rest: each grasp is where the arm's tool is at
/// a chosen configuration (its q0), the box's centre midway between them.
fn scene(lock_torso: bool) -> Scene {
    scene_from("base_footprint", lock_torso)
}

/// [`scene`] with the arms' chains starting at link `root` (the torso lift lies above
/// `torso_lift_link`: then it is held at its `locked` value, outside both chains).
fn scene_from(root: &str, lock_torso: bool) -> Scene {
    let urdf = tiago();
    let lock = if lock_torso {
        r#"lock = ["torso_lift_joint"]"#
    } else {
        ""
    };
    let arm_q = |side: &str| match side {
        "left" => [0.6, -0.4, 0.3, -1.4, 0.2, 0.3, 0.1],
        _ => [0.6, -0.4, -0.3, -1.4, -0.2, 0.3, -0.1],
    };
    let mut poses = Vec::new();
    for side in ["left", "right"] {
        let spec = ChainSpec {
            root: Some(root.into()),
            tool: format!("arm_{side}_7_link"),
            locked: HashMap::from([("torso_lift_joint".to_string(), 0.2)]),
            lock: vec!["torso_lift_joint".into()],
        };
        let model = Model::chain_from_urdf_file(&urdf, &spec).unwrap();
        let mut data = model.new_data();
        model.forward_kinematics(&mut data, &arm_q(side)).unwrap();
        poses.push(data.frame_pose(model.frame(&spec.tool).unwrap()).unwrap());
    }
    let centre = (poses[0].translation.vector + poses[1].translation.vector) / 2.0;
    let mut arms = String::new();
    for (side, pose) in ["left", "right"].iter().zip(&poses) {
        let l = pose.translation.vector - centre;
        // R_ic maps object axes (world axes here) into e_i: the tool's rotation transposed.
        let r = pose.rotation.to_rotation_matrix().matrix().transpose();
        let row = |i: usize| format!("[{}, {}, {}]", r[(i, 0)], r[(i, 1)], r[(i, 2)]);
        // Unlocked, the lift is the chain's first joint.
        let lift = if lock_torso || root != "base_footprint" {
            ""
        } else {
            "0.2, "
        };
        let q = lift.to_string() + &arm_q(side).map(|x| x.to_string()).join(", ");
        arms += &format!(
            r#"
[[arm]]
name = "{side}"
urdf = "{urdf}"
root = "{root}"
tool = {{ link = "arm_{side}_7_link" }}
locked = {{ torso_lift_joint = 0.2 }}
{lock}
grasp.L = [{}, {}, {}]
grasp.R = [{}, {}, {}]
q0 = [{q}]
"#,
            l.x,
            l.y,
            l.z,
            row(0),
            row(1),
            row(2),
            urdf = urdf.display(),
        );
    }
    let text = format!(
        r#"
name = "tiago_hold"
xi = "equal"
[object]
mass = {BOX_MASS}
box = [0.2, 0.2, 0.2]
{arms}
[trajectory]
dt = 0.1
waypoints = [
  {{ t = 0.0, xyz = [{x}, {y}, {z}] }},
  {{ t = 1.0, xyz = [{x}, {y}, {z}] }},
]
"#,
        x = centre.x,
        y = centre.y,
        z = centre.z,
    );
    Scene::from_toml(&text, Path::new("tiago_hold.toml")).unwrap_or_else(|e| panic!("{e}"))
}

/// Checks the hold of `scene` and the torso lift's entry: it carries both arms, is held
/// at 0.2 m and holds the weight above it, g·(m_above + M); returns the report.
fn lift_holds_the_weight(scene: &Scene) -> coarm_carry::check::Report {
    let rigs = coarm_carry::rigs(scene).unwrap();
    let report = check(
        scene,
        &rigs,
        &[0.5, 0.5],
        0.1,
        &PackagePath::default(),
        |_, _| (),
    )
    .unwrap();
    assert!(report.held_notes.is_empty(), "{:?}", report.held_notes);
    let lift = report
        .held
        .iter()
        .find(|h| h.name == "torso_lift_joint")
        .unwrap_or_else(|| panic!("torso lift not listed: {:?}", report.held));
    assert_eq!(lift.arms, ["left", "right"]);
    assert_eq!(lift.value, 0.2);
    let weight = G * (subtree_mass(&tiago(), "torso_lift_link") + BOX_MASS);
    let held = lift.torque.finite().unwrap();
    assert!(
        (held - weight).abs() < 1e-9 * weight,
        "lift holds {held} N, weight above it {weight} N"
    );
    report
}

#[test]
fn a_locked_torso_lift_holds_the_weight_of_both_arms_and_the_box() {
    let report = lift_holds_the_weight(&scene(true));
    let lift = report.held.iter().find(|h| h.name == "torso_lift_joint");
    assert_eq!(lift.unwrap().effort_limit, Some(2000.0));
    // Only joints on the arms' paths are listed: not the wheels, head or fingers.
    assert_eq!(report.held.len(), 1, "{:?}", report.held);
}

/// The same hold with each arm's chain starting above the lift (root `torso_lift_link`):
/// the lift is no joint of either chain, yet it carries both, and holds the same weight.
#[test]
fn a_lift_above_the_arms_roots_holds_the_same_weight() {
    let scene = scene_from("torso_lift_link", false);
    let rigs = coarm_carry::rigs(&scene).unwrap();
    assert!(
        rigs.iter().all(|r| r.dof() == 7),
        "the lift is outside the chains"
    );
    lift_holds_the_weight(&scene);
}

#[test]
fn a_joint_both_arms_move_is_reported_and_not_computed() {
    let scene = scene(false);
    let rigs = coarm_carry::rigs(&scene).unwrap();
    let report = check(
        &scene,
        &rigs,
        &[0.5, 0.5],
        0.1,
        &PackagePath::default(),
        |_, _| (),
    )
    .unwrap();
    assert!(report.held.is_empty(), "{:?}", report.held);
    assert_eq!(report.held_notes.len(), 1, "{:?}", report.held_notes);
    let note = &report.held_notes[0];
    assert!(
        note.contains("'torso_lift_joint' moves in arms left and right"),
        "{note}"
    );
}
