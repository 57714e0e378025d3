//! `coarm robot info` and `coarm robot torque` end to end.

mod common;

use common::coarm;

use serde_json::Value;
use std::process::Output;

const ROBOTS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots");

fn json(out: &Output) -> Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn info_lists_the_puma_560_joints_with_their_published_limits() {
    let info = json(&coarm(&[
        "robot",
        "info",
        &format!("{ROBOTS}/puma560.urdf"),
        "--json",
    ]));
    assert_eq!(info["dof"], 6);
    let joints = info["joints"].as_array().unwrap();
    // Effort limits of Armstrong, Khatib & Burdick (1986), N·m.
    let published = [97.6, 186.4, 89.4, 24.2, 20.1, 21.3];
    for (j, e) in joints.iter().zip(published) {
        assert_eq!(j["type"], "revolute");
        assert_eq!(j["effort"].as_f64(), Some(e));
    }
    assert!(
        info["frames"]
            .as_array()
            .unwrap()
            .iter()
            .any(|f| f == "tool")
    );
}

#[test]
fn torque_is_gravity_plus_the_jacobian_transpose_wrench() {
    // At rest, τ = g(q) + Jᵀ w: checked from the printed Jacobian and gravity torques.
    let w = [3.0, -2.0, -10.0, 0.5, 0.2, -0.1];
    let w_text = w.map(|x| x.to_string()).join(",");
    let out = json(&coarm(&[
        "robot",
        "torque",
        &format!("{ROBOTS}/puma560.urdf"),
        "--frame",
        "tool",
        "--q",
        "0.1,0.5,-0.3,0.2,0.4,-0.6",
        "--wrench",
        &w_text,
        "--json",
    ]));
    for key in [
        "frame",
        "position",
        "rotation",
        "jacobian",
        "tau",
        "tau_gravity",
    ] {
        assert!(!out[key].is_null(), "{key}");
    }
    let jac: Vec<Vec<f64>> = out["jacobian"]
        .as_array()
        .unwrap()
        .iter()
        .map(floats)
        .collect();
    assert_eq!((jac.len(), jac[0].len()), (6, 6));
    let (tau, g) = (floats(&out["tau"]), floats(&out["tau_gravity"]));
    for k in 0..6 {
        let jt_w: f64 = (0..6).map(|r| jac[r][k] * w[r]).sum();
        assert!((tau[k] - g[k] - jt_w).abs() < 1e-10, "joint {k}");
    }
    // The rotation is orthonormal (rows).
    let r: Vec<Vec<f64>> = out["rotation"]
        .as_array()
        .unwrap()
        .iter()
        .map(floats)
        .collect();
    for i in 0..3 {
        for j in 0..3 {
            let dot: f64 = (0..3).map(|k| r[i][k] * r[j][k]).sum();
            assert!((dot - if i == j { 1.0 } else { 0.0 }).abs() < 1e-12);
        }
    }
}

#[test]
fn bad_arguments_exit_2_with_a_message() {
    let urdf = format!("{ROBOTS}/puma560.urdf");
    for (args, needle) in [
        (
            vec!["--frame", "hand", "--q", "0,0,0,0,0,0"],
            "--frame: expected one of",
        ),
        (
            vec!["--frame", "tool", "--q", "0,0,0"],
            "--q: expected 6 numbers, found 3",
        ),
        (
            vec!["--frame", "tool", "--q", "0,0,0,0,0,x"],
            "--q: expected 6 finite",
        ),
        (
            vec!["--frame", "tool", "--q", "0,0,0,0,0,0", "--wrench", "1,2"],
            "--wrench: expected 6 numbers",
        ),
    ] {
        let mut all = vec!["robot", "torque", urdf.as_str()];
        all.extend(args);
        let out = coarm(&all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains(needle), "{needle:?} not in {err}");
    }
    let out = coarm(&["robot", "info", "/nonexistent.urdf"]);
    assert_eq!(out.status.code(), Some(2));
}

const CORPUS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/urdf");

/// Every published URDF of tests/data/urdf/ is listed, with as many coordinates as
/// Pinocchio's model (its mimic model where it has one) and its mimic joints named.
#[test]
fn info_lists_every_published_urdf() {
    let mut names: Vec<String> = std::fs::read_dir(CORPUS)
        .unwrap()
        .filter_map(|e| {
            let name = e.unwrap().file_name().into_string().unwrap();
            name.strip_suffix(".urdf").map(str::to_string)
        })
        .collect();
    names.sort();
    assert_eq!(names.len(), 14, "{names:?}");
    for name in &names {
        let info = json(&coarm(&[
            "robot",
            "info",
            &format!("{CORPUS}/{name}.urdf"),
            "--json",
        ]));
        let text = std::fs::read_to_string(format!("{CORPUS}/{name}.ref.json")).unwrap();
        let reference: Value = serde_json::from_str(&text).unwrap();
        let mimic_tags = reference["models"]["independent"]["joints"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|j| !j["mimic"].is_null())
            .count() as u64;
        let independent = reference["models"]["independent"]["nv"].as_u64().unwrap();
        assert_eq!(
            info["dof"].as_u64().unwrap(),
            independent - mimic_tags,
            "{name}"
        );
        assert_eq!(
            info["mimic_joints"].as_array().unwrap().len() as u64,
            mimic_tags,
            "{name}"
        );
        if let Some(nv) = reference["models"]["mimic"]["nv"].as_u64() {
            assert_eq!(info["dof"].as_u64().unwrap(), nv, "{name}");
        }
    }
    // The text output names a mimic joint and what it follows.
    let out = coarm(&["robot", "info", &format!("{CORPUS}/panda.urdf")]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains(
            "mimic joint panda_finger_joint2 (prismatic): q = 1.000000 * q(panda_finger_joint1) + 0.000000"
        ),
        "{text}"
    );
}

/// Bad mimic tags and grossly wrong inertias: exit 2, the joint or link named.
#[test]
fn info_rejects_bad_mimics_and_inertias_with_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let base = |extra: &str, inertia: &str| {
        format!(
            r#"<robot name="r"><link name="a"/><link name="b"><inertial><mass value="1"/><inertia {inertia}/></inertial></link><link name="c"/>
            <joint name="j1" type="continuous"><parent link="a"/><child link="b"/><limit effort="1" velocity="1"/></joint>
            <joint name="j2" type="continuous"><parent link="b"/><child link="c"/><limit effort="1" velocity="1"/>{extra}</joint></robot>"#
        )
    };
    let good = r#"ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1""#;
    for (file, urdf, named) in [
        (
            "missing.urdf",
            base(r#"<mimic joint="ghost"/>"#, good),
            "'ghost'",
        ),
        (
            "self.urdf",
            base(r#"<mimic joint="j2"/>"#, good),
            "j2 -> j2",
        ),
        (
            "nan.urdf",
            base(r#"<mimic joint="j1" multiplier="nan"/>"#, good),
            "mimic multiplier",
        ),
        (
            "inertia.urdf",
            base("", r#"ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="-1""#),
            "link 'b'",
        ),
    ] {
        let path = dir.path().join(file);
        std::fs::write(&path, urdf).unwrap();
        let out = coarm(&["robot", "info", path.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2), "{file}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(named) && err.contains(file), "{file}: {err}");
    }
}

/// `--tool`, `--root`, `--lock`: Baxter's left arm from the shipped URDF, head and
/// right arm locked; its torques equal those of the whole robot at the same state.
#[test]
fn info_and_torque_of_a_chain() {
    let urdf = format!("{ROBOTS}/baxter.urdf");
    let info = json(&coarm(&[
        "robot",
        "info",
        &urdf,
        "--root",
        "base",
        "--tool",
        "left_gripper",
        "--lock",
        "head_pan=9",
        "--json",
    ]));
    assert_eq!(info["dof"], 7);
    let locked = info["locked_joints"].as_array().unwrap();
    let head = locked.iter().find(|l| l["name"] == "head_pan").unwrap();
    assert_eq!(head["clamped"], true);
    assert_eq!(head["requested"].as_f64(), Some(9.0));
    let q = "0.1,-0.3,0.2,0.8,-0.1,0.4,0.3";
    let arm = json(&coarm(&[
        "robot",
        "torque",
        &urdf,
        "--tool",
        "left_gripper",
        "--frame",
        "left_gripper",
        "--q",
        q,
        "--json",
    ]));
    // The whole robot: 15 independent joints in file order (head_pan, left arm, ...).
    let whole = json(&coarm(&["robot", "info", &urdf, "--json"]));
    let names: Vec<&str> = whole["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|j| j["name"].as_str().unwrap())
        .collect();
    let arm_q: Vec<f64> = q.split(',').map(|x| x.parse().unwrap()).collect();
    let arm_names = [
        "left_s0", "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2",
    ];
    let full_q: Vec<String> = names
        .iter()
        .map(|n| {
            arm_names
                .iter()
                .position(|a| a == n)
                .map_or(0.0, |i| arm_q[i])
                .to_string()
        })
        .collect();
    let full = json(&coarm(&[
        "robot",
        "torque",
        &urdf,
        "--frame",
        "left_gripper",
        "--q",
        &full_q.join(","),
        "--json",
    ]));
    let (ta, tf) = (floats(&arm["tau"]), floats(&full["tau"]));
    for (i, a) in arm_names.iter().enumerate() {
        let k = names.iter().position(|n| n == a).unwrap();
        assert!(
            (ta[i] - tf[k]).abs() < 1e-9 * (1.0 + tf[k].abs()),
            "{a}: {} vs {}",
            ta[i],
            tf[k]
        );
    }
    // A bad lock is exit 2.
    let out = coarm(&[
        "robot",
        "info",
        &urdf,
        "--tool",
        "left_gripper",
        "--lock",
        "neck=1",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("'neck'"));
}

#[test]
fn torque_adds_the_drives_as_info_lists_them() {
    // The PUMA 560's armature is I_m·G², from Armstrong, Khatib & Burdick (1986): motor
    // inertias 291e-6 and 409e-6 kg·m², gear ratios 62.61 and 107.82 (joints 1, 2).
    let urdf = format!("{ROBOTS}/puma560.urdf");
    let info = json(&coarm(&["robot", "info", &urdf, "--json"]));
    let drive = |k: usize, field: &str| info["joints"][k][field].as_f64().unwrap();
    for (k, jm, g) in [(0, 291e-6, 62.61), (1, 409e-6, 107.82)] {
        let armature: f64 = jm * g * g;
        assert!(
            (drive(k, "armature") - armature).abs() < 1e-6 * armature,
            "joint {k}"
        );
    }
    // Joints 1..3 move (friction opposes q̇), 4..6 start from rest (it opposes q̈).
    let (qd, qdd) = (
        [1.0, -0.5, 0.2, 0.0, 0.0, 0.0],
        [2.0, 1.0, -1.0, 3.0, -2.0, 1.0],
    );
    let text = |v: [f64; 6]| v.map(|x| x.to_string()).join(",");
    let out = json(&coarm(&[
        "robot",
        "torque",
        &urdf,
        "--frame",
        "tool",
        "--q",
        "0.1,0.5,-0.3,0.2,0.4,-0.6",
        "--qd",
        &text(qd),
        "--qdd",
        &text(qdd),
        "--json",
    ]));
    let (tau, tau_drive, tau_motor) = (
        floats(&out["tau"]),
        floats(&out["tau_drive"]),
        floats(&out["tau_motor"]),
    );
    for k in 0..6 {
        let sliding = if qd[k] != 0.0 {
            qd[k].signum()
        } else {
            qdd[k].signum()
        };
        let expected = drive(k, "armature") * qdd[k]
            + drive(k, "damping") * qd[k]
            + drive(k, "friction") * sliding;
        assert!(
            (tau_drive[k] - expected).abs() < 1e-9,
            "joint {k}: {} vs {expected}",
            tau_drive[k]
        );
        assert!(
            (tau_motor[k] - tau[k] - tau_drive[k]).abs() < 1e-12,
            "joint {k}"
        );
    }
}
