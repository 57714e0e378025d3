//! Collision geometry from URDF: shapes placed where the URDF puts them, overlap tests
//! against hand-placed cases, and the links that move with the tool.

use coarm_robot::nalgebra::{Isometry3, Vector3};
use coarm_robot::parry3d_f64::shape::SharedShape;
use coarm_robot::{Collider, MeshError, Model, PackagePath, rigid_with, shapes_overlap};
use std::path::Path;

const ROD: &str = r#"<robot name="rod">
  <link name="base"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="rod">
    <inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.5" rpy="0 0 0"/><geometry><cylinder radius="0.1" length="1.0"/></geometry></collision>
    <collision><geometry><mesh filename="rod.stl"/></geometry></collision>
  </link>
  <link name="tip"><inertial><mass value="0.1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j" type="revolute"><parent link="base"/><child link="rod"/><axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/></joint>
  <joint name="fix" type="fixed"><parent link="rod"/><child link="tip"/><origin xyz="0 0 1"/></joint>
</robot>"#;

fn rod() -> (Model, Collider) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("rod.urdf");
    std::fs::write(&path, ROD).unwrap();
    let model = Model::from_urdf_file(&path).unwrap();
    let collider = Collider::from_urdf_file(&path, &model, &PackagePath::default()).unwrap();
    (model, collider)
}

#[test]
fn a_urdf_cylinder_runs_along_its_link_z_axis() {
    let (model, collider) = rod();
    assert_eq!(collider.shapes.len(), 1);
    // rod.stl is not there: listed, not checked.
    assert_eq!(collider.unchecked.len(), 1);
    assert_eq!(
        (
            collider.unchecked[0].link.as_str(),
            collider.unchecked[0].filename.as_str()
        ),
        ("rod", "rod.stl")
    );
    assert!(matches!(
        collider.unchecked[0].reason,
        MeshError::Read { .. }
    ));
    let mut data = model.new_data();
    let probe = SharedShape::ball(0.05);
    let at = |x: f64, y: f64, z: f64| Isometry3::translation(x, y, z);
    for (q, inside, outside) in [
        // Upright: the rod fills z in [0, 1] within 0.1 of the z axis.
        (0.0, at(0.0, 0.0, 0.9), at(0.0, 0.9, 0.1)),
        // Turned +90° about x: the rod now lies along -y.
        (
            std::f64::consts::FRAC_PI_2,
            at(0.0, -0.9, 0.0),
            at(0.0, 0.0, 0.9),
        ),
    ] {
        model.forward_kinematics(&mut data, &[q]).unwrap();
        let mut poses = Vec::new();
        collider.world_poses(&data, &mut poses).unwrap();
        let rod = &collider.shapes[0].shape;
        assert!(shapes_overlap(rod, &poses[0], &probe, &inside), "q = {q}");
        assert!(!shapes_overlap(rod, &poses[0], &probe, &outside), "q = {q}");
    }
}

#[test]
fn boxes_overlap_exactly_when_their_gap_closes() {
    // Two unit cubes side by side along x: centres 1.0 + gap apart.
    let cube = SharedShape::cuboid(0.5, 0.5, 0.5);
    let a = Isometry3::identity();
    assert!(shapes_overlap(
        &cube,
        &a,
        &cube,
        &Isometry3::translation(0.999, 0.0, 0.0)
    ));
    assert!(!shapes_overlap(
        &cube,
        &a,
        &cube,
        &Isometry3::translation(1.001, 0.0, 0.0)
    ));
    // Turned 45° about z the second cube reaches √2/2 towards the first.
    let turned = Isometry3::new(
        Vector3::new(0.5 + std::f64::consts::FRAC_1_SQRT_2 - 0.001, 0.0, 0.0),
        Vector3::z() * std::f64::consts::FRAC_PI_4,
    );
    assert!(shapes_overlap(&cube, &a, &cube, &turned));
    let turned = Isometry3::new(
        Vector3::new(0.5 + std::f64::consts::FRAC_1_SQRT_2 + 0.001, 0.0, 0.0),
        Vector3::z() * std::f64::consts::FRAC_PI_4,
    );
    assert!(!shapes_overlap(&cube, &a, &cube, &turned));
}

#[test]
fn the_tool_moves_with_the_last_moving_link() {
    let (model, _) = rod();
    let mut group = rigid_with(&model, model.frame("tip").unwrap());
    group.sort();
    assert_eq!(group, ["rod", "tip"]);
    let puma = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/puma560.urdf");
    let model = Model::from_urdf_file(&puma).unwrap();
    let mut group = rigid_with(&model, model.frame("tool").unwrap());
    group.sort();
    assert_eq!(group, ["link_6", "tool"]);
    let collider = Collider::from_urdf_file(&puma, &model, &PackagePath::default()).unwrap();
    assert!(collider.unchecked.is_empty());
    for link in model.frame_names() {
        assert!(
            collider.shapes.iter().any(|s| s.link == link),
            "{link} has no collision shape"
        );
    }
}

#[test]
fn world_spheres_hold_every_shape_wherever_the_arm_is() {
    let puma = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/puma560.urdf");
    let model = Model::from_urdf_file(&puma).unwrap();
    let collider = Collider::from_urdf_file(&puma, &model, &PackagePath::default()).unwrap();
    let mut data = model.new_data();
    // Held in their bodies once, placed at every q (as `check` does along a run).
    let in_bodies = collider.body_spheres(&data).unwrap();
    let (mut spheres, mut poses, mut placed) = (Vec::new(), Vec::new(), Vec::new());
    for q in [
        [0.0; 6],
        [0.3, -0.4, -0.8, 0.2, -0.6, 1.1],
        [2.0, 1.0, -2.5, 1.5, 1.2, -3.0],
    ] {
        model.forward_kinematics(&mut data, &q).unwrap();
        collider.world_spheres(&data, &mut spheres).unwrap();
        in_bodies.place(&data, &mut placed).unwrap();
        assert_eq!(placed, spheres);
        collider.world_poses(&data, &mut poses).unwrap();
        for (k, (s, pose)) in collider.shapes.iter().zip(&poses).enumerate() {
            let w = &spheres[k];
            assert!(
                (collider.world_pose(&data, k).unwrap().translation.vector
                    - pose.translation.vector)
                    .norm()
                    < 1e-12
            );
            // Parry's own bounding sphere of the placed shape: same center, the radius at most ours.
            let parry = s
                .shape
                .compute_bounding_sphere(&coarm_robot::parry_pose(pose));
            let c = Vector3::new(parry.center.x, parry.center.y, parry.center.z);
            assert!((w.center - c).norm() < 1e-12, "{} at {q:?}", s.link);
            assert!(w.radius >= parry.radius && w.radius < parry.radius + 1e-8);
            // A probe ball just outside the sphere never touches the shape.
            let probe = SharedShape::ball(0.01);
            let outside =
                Isometry3::translation(w.center.x + w.radius + 0.0101, w.center.y, w.center.z);
            assert!(!shapes_overlap(&s.shape, pose, &probe, &outside));
            assert!(w.overlaps(&coarm_robot::Sphere {
                center: outside.translation.vector,
                radius: 0.0102
            }));
        }
    }
}

/// A collider is shared by arms of one URDF with the same frames (a ring of one robot, the
/// rows of a sweep), so it must not keep anything of the model it was read for beyond the
/// frames: here it is read for a PUMA 560 with joint 2 locked at 0 and used with one
/// locked at 1.2 rad, where the upper arm (link 2) sits elsewhere on the body it is fixed
/// to. Its spheres are still parry's bounding spheres of the shapes as that model places
/// them.
#[test]
fn a_collider_read_for_one_locked_value_places_its_spheres_for_another() {
    let puma = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/puma560.urdf");
    let chain = |value: f64| {
        let spec = coarm_robot::ChainSpec {
            root: None,
            tool: "tool".to_string(),
            locked: [("joint_2".to_string(), value)].into_iter().collect(),
            lock: vec!["joint_2".to_string()],
        };
        Model::chain_from_urdf_file(&puma, &spec).unwrap()
    };
    let (read_for, used_with) = (chain(0.0), chain(1.2));
    assert!(read_for.frame_names().eq(used_with.frame_names()));
    let collider = Collider::from_urdf_file(&puma, &read_for, &PackagePath::default()).unwrap();
    let mut data = used_with.new_data();
    used_with
        .forward_kinematics(&mut data, &[0.3, -0.4, -0.8, 0.2, 1.1])
        .unwrap();
    let (mut spheres, mut poses) = (Vec::new(), Vec::new());
    collider.world_spheres(&data, &mut spheres).unwrap();
    collider.world_poses(&data, &mut poses).unwrap();
    // Spheres held in the bodies of one model are for that model's kinematics only.
    let of_read_for = collider.body_spheres(&read_for.new_data()).unwrap();
    assert!(matches!(
        of_read_for.place(&data, &mut Vec::new()),
        Err(coarm_robot::RobotError::DataMismatch)
    ));
    let mut upper_arm = 0;
    for ((s, pose), w) in collider.shapes.iter().zip(&poses).zip(&spheres) {
        let parry = s
            .shape
            .compute_bounding_sphere(&coarm_robot::parry_pose(pose));
        let c = Vector3::new(parry.center.x, parry.center.y, parry.center.z);
        assert!((w.center - c).norm() < 1e-12, "{}", s.link);
        upper_arm += usize::from(s.link == "link_2");
    }
    assert!(upper_arm > 0, "the link past the locked joint has a shape");
}
