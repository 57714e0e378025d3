//! What the URDF reader accepts beyond the bare format: mimic joints, inertias rounded
//! below positive definiteness, and elements no dynamics tool reads.

use coarm_robot::nalgebra::{Matrix6xX, Vector3, Vector6};
use coarm_robot::{Model, ModelWarning};

const INERTIAL: &str = r#"<inertial><origin xyz="0.1 0.05 -0.02"/><mass value="1.3"/><inertia ixx="0.02" ixy="0.001" ixz="0" iyy="0.03" iyz="0.002" izz="0.025"/></inertial>"#;

/// A 3-link chain; j2 and j3 carry `j2_extra`, `j3_extra` (e.g. a `<mimic>`).
fn chain(j2_extra: &str, j3_extra: &str) -> String {
    format!(
        r#"<robot name="r"><link name="a"/><link name="b">{INERTIAL}</link><link name="c">{INERTIAL}</link><link name="d">{INERTIAL}</link>
        <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="5" velocity="1"/></joint>
        <joint name="j2" type="revolute"><origin xyz="0.3 0 0.1" rpy="0.2 0 0.4"/><parent link="b"/><child link="c"/><axis xyz="0 0.6 0.8"/><limit lower="-2" upper="2" effort="5" velocity="1"/>{j2_extra}</joint>
        <joint name="j3" type="prismatic"><origin xyz="0.2 0.1 0"/><parent link="c"/><child link="d"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="5" velocity="1"/>{j3_extra}</joint>
        </robot>"#
    )
}

/// A mimic joint against the same robot with the joint independent and set by hand:
/// q₂ = k q₁ + c, τ = Gᵀ τ_full, J = J_full G (virtual work), M = Gᵀ M_full G.
#[test]
fn mimic_joint_is_the_projected_independent_model() {
    let (k, c) = (-0.7, 0.25);
    let coupled = Model::from_urdf_str(&chain(
        &format!(r#"<mimic joint="j1" multiplier="{k}" offset="{c}"/>"#),
        "",
    ))
    .unwrap();
    let free = Model::from_urdf_str(&chain("", "")).unwrap();
    assert_eq!(coupled.dof(), 2);
    let names: Vec<&str> = coupled.joints().iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["j1", "j3"]);
    let m = &coupled.mimic_joints()[0];
    assert_eq!((m.joint.name.as_str(), m.mimicked.as_str()), ("j2", "j1"));
    assert_eq!((m.multiplier, m.offset), (k, c));
    // No limit warnings about the mimic joint: its motion is j1's.
    assert!(coupled.warnings().is_empty(), "{:?}", coupled.warnings());

    let g = Vector3::new(0.0, 0.0, -9.81);
    let (q, qd, qdd) = ([0.4, 0.3], [0.9, -0.5], [-1.2, 0.7]);
    let full = |x: [f64; 2], off: f64| [x[0], k * x[0] + off, x[1]];
    let tool = coupled.frame("d").unwrap();
    let w = Vector6::new(1.0, -2.0, 0.5, 0.3, 0.1, -0.2);
    let mut dc = coupled.new_data();
    let mut df = free.new_data();
    let tau_c = coupled
        .rnea(&mut dc, &q, &qd, &qdd, &g, Some((tool, &w)))
        .unwrap()
        .clone();
    let tau_f = free
        .rnea(
            &mut df,
            &full(q, c),
            &full(qd, 0.0),
            &full(qdd, 0.0),
            &g,
            Some((tool, &w)),
        )
        .unwrap()
        .clone();
    let projected = [tau_f[0] + k * tau_f[1], tau_f[2]];
    for i in 0..2 {
        assert!(
            (tau_c[i] - projected[i]).abs() < 1e-12,
            "tau {i}: {tau_c} vs {projected:?}"
        );
    }
    let mut jc = Matrix6xX::zeros(2);
    coupled.frame_jacobian(&mut dc, &q, tool, &mut jc).unwrap();
    let mut jf = Matrix6xX::zeros(3);
    free.frame_jacobian(&mut df, &full(q, c), tool, &mut jf)
        .unwrap();
    assert!((jc.column(0) - (jf.column(0) + jf.column(1) * k)).amax() < 1e-12);
    assert!((jc.column(1) - jf.column(2)).amax() < 1e-12);
    // J̇q̇ from the summed columns would be wrong: refused, and the body pass answers.
    assert!(coupled.bias_from_jacobian(&jc, &qd).is_none());
    let bias_c = coupled
        .frame_bias_acceleration(&mut dc, &q, &qd, tool)
        .unwrap();
    let bias_f = free
        .frame_bias_acceleration(&mut df, &full(q, c), &full(qd, 0.0), tool)
        .unwrap();
    assert!((bias_c - bias_f).amax() < 1e-12);
    let pc = dc.frame_pose(tool).unwrap();
    let pf = df.frame_pose(tool).unwrap();
    assert!((pc.translation.vector - pf.translation.vector).norm() < 1e-12);
    let mc = coupled.mass_matrix(&mut dc, &q).unwrap().clone();
    let mf = free.mass_matrix(&mut df, &full(q, c)).unwrap().clone();
    let gmat = coarm_robot::nalgebra::DMatrix::from_row_slice(3, 2, &[1.0, 0.0, k, 0.0, 0.0, 1.0]);
    assert!((mc - gmat.transpose() * mf * &gmat).amax() < 1e-12);
    // Gravity torques and kinetic energy go through the same coupling.
    let gc = coupled.gravity_torques(&mut dc, &q, &g).unwrap().clone();
    let gf = free
        .gravity_torques(&mut df, &full(q, c), &g)
        .unwrap()
        .clone();
    assert!((gc[0] - (gf[0] + k * gf[1])).abs() < 1e-12 && (gc[1] - gf[2]).abs() < 1e-12);
    let kc = coupled.kinetic_energy(&mut dc, &q, &qd).unwrap();
    let kf = free
        .kinetic_energy(&mut df, &full(q, c), &full(qd, 0.0))
        .unwrap();
    assert!((kc - kf).abs() < 1e-12);
    // The frame of the mimic body belongs to the joint it follows.
    assert_eq!(coupled.frame_joint(coupled.frame("c").unwrap()), Some(0));
    assert_eq!(coupled.frame_joint(tool), Some(1));
}

/// A mimic joint may come before the joint it follows in the tree (Romeo's fingers do).
#[test]
fn mimic_before_its_joint_in_tree_order() {
    // j3 (deeper) drives j2.
    let model = Model::from_urdf_str(&chain(r#"<mimic joint="j3" multiplier="2"/>"#, "")).unwrap();
    let names: Vec<&str> = model.joints().iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["j1", "j3"]);
    assert_eq!(model.mimic_joints()[0].mimicked, "j3");
}

fn one_link(inertia: &str, mass: f64) -> Result<Model, coarm_robot::RobotError> {
    Model::from_urdf_str(&format!(
        r#"<robot name="r"><link name="a"/><link name="b"><inertial><mass value="{mass}"/><inertia {inertia}/></inertial></link>
        <joint name="j" type="continuous"><parent link="a"/><child link="b"/><limit effort="1" velocity="1"/></joint></robot>"#
    ))
}

#[test]
fn inertia_tolerances() {
    // Rank one, all entries 1e−6 (ANYmal, HyQ): λ_min ≈ −2e−22 is rounding, but a single
    // non-zero moment is no rigid body: the triangle inequality is warned about, nothing else.
    let m = one_link(
        r#"ixx="1e-6" ixy="1e-6" ixz="1e-6" iyy="1e-6" iyz="1e-6" izz="1e-6""#,
        1.0,
    )
    .unwrap();
    assert_eq!(
        m.warnings(),
        [ModelWarning::InertiaTriangleInequality { link: "b".into() }]
    );
    // Semi-definite (a thin rod): accepted; the triangle inequality holds (0 + b = c).
    let m = one_link(
        r#"ixx="0" ixy="0" ixz="0" iyy="0.35" iyz="0" izz="0.35""#,
        1.0,
    )
    .unwrap();
    assert!(m.warnings().is_empty(), "{:?}", m.warnings());
    // Only one non-zero moment: semi-definite, but no rigid body: a warning.
    let m = one_link(r#"ixx="0" ixy="0" ixz="0" iyy="0.35" iyz="0" izz="0""#, 1.0).unwrap();
    assert_eq!(
        m.warnings(),
        [ModelWarning::InertiaTriangleInequality { link: "b".into() }]
    );
    // λ_min = −1e−5·trace: more than rounding, less than gross: loads with a warning.
    let m = one_link(
        r#"ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="-2e-6""#,
        1.0,
    )
    .unwrap();
    assert!(
        matches!(&m.warnings()[0], ModelWarning::InertiaNotPositiveSemidefinite { link, min_eigenvalue, .. }
            if link == "b" && *min_eigenvalue == -2e-6),
        "{:?}",
        m.warnings()
    );
    assert!(m.warnings()[0].to_string().contains("negative eigenvalue"));
    // Zero mass with an inertia: kept, with a warning.
    let m = one_link(
        r#"ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1""#,
        0.0,
    )
    .unwrap();
    assert_eq!(
        m.warnings(),
        [ModelWarning::MasslessInertia { link: "b".into() }]
    );
    let mut d = m.new_data();
    let tau = m
        .rnea(&mut d, &[0.0], &[0.0], &[2.0], &Vector3::zeros(), None)
        .unwrap();
    // τ = I_zz q̈ about the z axis (the default URDF axis is x: I_xx).
    assert!((tau[0] - 0.2).abs() < 1e-12, "{tau}");
}

/// Textures (even without a filename), materials, gazebo, transmission, sensor and
/// unknown tags change nothing; line numbers of later errors are those of the file.
#[test]
fn unused_elements_are_ignored() {
    let plain = chain("", "");
    let decorated = plain
        .replace(
            r#"<link name="b">"#,
            r#"<link name="b"><visual><geometry><box size="1 1 1"/></geometry><material name="m"><color rgba="1 0 0 1"/><texture/></material></visual>"#,
        )
        .replace(
            "</robot>",
            r#"<material name="skin"><texture/></material>
            <gazebo reference="b"><link name="fake"/><sensor name="s" type="camera"/></gazebo>
            <transmission name="t"><type>x</type><joint name="j1"><hardwareInterface>h</hardwareInterface></joint></transmission>
            <my_vendor_tag anything="1"><nested/></my_vendor_tag>
            </robot>"#,
        );
    let a = Model::from_urdf_str(&plain).unwrap();
    let b = Model::from_urdf_str(&decorated).unwrap();
    assert_eq!(a.dof(), b.dof());
    assert_eq!(a.frame_count(), b.frame_count());
    assert_eq!(a.total_mass(), b.total_mass());
    let (mut da, mut db) = (a.new_data(), b.new_data());
    let g = Vector3::new(0.0, 0.0, -9.81);
    let q = [0.3, -0.2, 0.1];
    let ta = a.rnea(&mut da, &q, &q, &q, &g, None).unwrap().clone();
    let tb = b.rnea(&mut db, &q, &q, &q, &g, None).unwrap().clone();
    assert_eq!(ta, tb);
    // Still an error: a robot without links, even with only unused elements.
    let e = Model::from_urdf_str(
        r#"<robot name="r"><gazebo/><material name="m"><texture/></material></robot>"#,
    )
    .unwrap_err();
    assert!(matches!(e, coarm_robot::RobotError::NoLinks), "{e:?}");
}
