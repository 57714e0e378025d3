//! `coarm check`, `coarm xi`, `coarm trace` and `coarm validate` on scenes with robots:
//! verdicts, exit codes, located messages.

mod common;

use common::{
    FOREARM_MESH_URL, coarm, forearm_mesh_package, puma560_with_forearm, scene, variant,
    with_puma560,
};
use std::process::Output;

use serde_json::Value;

fn code_and_text(out: &Output) -> (Option<i32>, String, String) {
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn the_shipped_scenes_are_feasible() {
    for name in [
        "wang1997_board",
        "puma_pair_heavy_box",
        "board_tilt_and_turn",
    ] {
        let (code, out, err) = code_and_text(&coarm(&["check", &scene(name)]));
        assert_eq!(code, Some(0), "{name}: {out}{err}");
        assert!(
            out.contains("feasible: every joint stays within its limits"),
            "{out}"
        );
    }
}

#[test]
fn equal_shares_overload_the_weaker_wrist_and_exit_1() {
    let dir = tempfile::tempdir().unwrap();
    let path = variant(
        dir.path(),
        "puma_pair_heavy_box",
        &[("\nxi = \"max-margin\"", "\nxi = \"equal\"")],
    );
    let (code, out, _) = code_and_text(&coarm(&["check", path.to_str().unwrap()]));
    assert_eq!(code, Some(1), "{out}");
    assert!(out.contains("INFEASIBLE"), "{out}");
    assert!(out.contains("puma560 joint_5: |τ|"), "{out}");
    let (code, json, _) = code_and_text(&coarm(&["check", path.to_str().unwrap(), "--json"]));
    assert_eq!(code, Some(1));
    let json: Value = serde_json::from_str(&json).unwrap();
    assert_eq!(json["feasible"], false);
    let joint5 = &json["arms"][0]["joints"][4];
    assert_eq!(joint5["name"], "joint_5");
    // The PUMA 560's wrist limit (AKB 1986): 20.1 N·m.
    assert_eq!(joint5["effort_limit"], 20.1);
    assert!(joint5["utilization"].as_f64().unwrap() > 1.0);
    assert!(joint5["peak_torque"].as_f64().unwrap() > 20.1);
}

/// The PUMA pair with grasp frames on the box's top face: the PUMA 560's forearm comes
/// down through it.
fn forearm_through_the_box(dir: &std::path::Path) -> std::path::PathBuf {
    variant(
        dir,
        "puma_pair_heavy_box",
        &[
            (
                "grasp.L = [-0.15, 0.0, 0.25]",
                "grasp.L = [-0.15, 0.0, 0.1]",
            ),
            ("grasp.L = [0.15, 0.0, 0.25]", "grasp.L = [0.15, 0.0, 0.1]"),
        ],
    )
}

#[test]
fn a_forearm_through_the_box_is_a_collision() {
    let dir = tempfile::tempdir().unwrap();
    let path = forearm_through_the_box(dir.path());
    let (code, out, _) = code_and_text(&coarm(&["check", path.to_str().unwrap(), "--json"]));
    assert_eq!(code, Some(1), "{out}");
    let json: Value = serde_json::from_str(&out).unwrap();
    let hits = json["collisions"].as_array().unwrap();
    assert!(
        hits.iter()
            .any(|c| c["a"] == "puma560/link_4" && c["b"] == "object"),
        "{hits:?}"
    );
    // The links that hold the object (link_6 and the tool) are not reported against it.
    assert!(hits.iter().all(|c| !(c["b"] == "object"
        && (c["a"].as_str().unwrap().ends_with("/tool")
            || c["a"].as_str().unwrap().ends_with("/link_6")))));
}

#[test]
fn max_margin_beats_equal_and_capacity_is_proportional() {
    let (code, out, err) = code_and_text(&coarm(&["xi", &scene("puma_pair_heavy_box"), "--json"]));
    assert_eq!(code, Some(0), "{err}");
    let json: Value = serde_json::from_str(&out).unwrap();
    let policies = json["policies"].as_array().unwrap();
    let get = |name: &str| policies.iter().find(|p| p["policy"] == name).unwrap();
    let (equal, margin) = (get("equal"), get("max-margin"));
    let u = |p: &Value| p["peak_utilization"].as_f64().unwrap();
    assert!(u(equal) > 1.0 && u(margin) < 1.0, "{equal} {margin}");
    // Capacity: ξ_i = c_i / Σ c.
    let caps: Vec<f64> = json["arms"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a["capacity"].as_f64().unwrap())
        .collect();
    let xi: Vec<f64> = get("capacity")["xi"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    for (c, x) in caps.iter().zip(&xi) {
        assert!((x - c / caps.iter().sum::<f64>()).abs() < 1e-12);
    }
}

#[test]
fn trace_keeps_its_keys_and_one_record_per_sample() {
    let out = coarm(&["trace", &scene("wang1997_board")]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 321, "t = 0 .. 3.2 s every 0.01 s");
    let r: Value = serde_json::from_str(lines[100]).unwrap();
    assert!((r["t"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    assert_eq!(r["object"]["rotation"].as_array().unwrap().len(), 3);
    for arm in r["arms"].as_array().unwrap() {
        for key in [
            "name",
            "q",
            "qd",
            "qdd",
            "tau",
            "wrench_world",
            "grasp_position",
            "grasp_rotation",
            "tool",
        ] {
            assert!(!arm[key].is_null(), "{key}");
        }
        assert_eq!(arm["wrench_world"].as_array().unwrap().len(), 6);
    }
    // At t = 1 s (cruise) the Adept One holds ξ·M·g = 0.2·4.6·9.8 = 9.016 N up.
    assert!((r["arms"][0]["wrench_world"][2].as_f64().unwrap() - 9.016).abs() < 1e-12);
    let csv = coarm(&["trace", &scene("wang1997_board"), "--format", "csv"]);
    let csv = String::from_utf8(csv.stdout).unwrap();
    assert_eq!(csv.lines().count(), 1 + 321 * 3);
}

/// A label, the edits that break the scene, and what the message must say.
type Case<'a> = (&'a str, &'a [(&'a str, &'a str)], &'a [&'a str]);

#[test]
fn derived_shares_serve_every_command() {
    // puma_pair_heavy_box has xi = "max-margin": trace and distribute resolve it as check does.
    let out = coarm(&["trace", &scene("puma_pair_heavy_box")]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(String::from_utf8(out.stdout).unwrap().lines().count(), 351);
    let out = coarm(&[
        "distribute",
        &scene("puma_pair_heavy_box"),
        "--json",
        "--at",
        "1.0",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: Value = serde_json::from_slice(&out.stdout).unwrap();
    let xi: Vec<f64> = json["samples"][0]["arms"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a["xi"].as_f64().unwrap())
        .collect();
    let (code, check, _) =
        code_and_text(&coarm(&["check", &scene("puma_pair_heavy_box"), "--json"]));
    assert_eq!(code, Some(0));
    let check: Value = serde_json::from_str(&check).unwrap();
    for (k, x) in xi.iter().enumerate() {
        assert_eq!(check["arms"][k]["xi"].as_f64(), Some(*x));
    }
    assert!((xi.iter().sum::<f64>() - 1.0).abs() < 1e-12 && xi[1] > 0.7);
}

#[test]
fn robot_problems_exit_2_with_the_arm_located() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [Case; 5] = [
        // Out of reach: the Adept One moved 0.7 m further away.
        (
            "far",
            &[("xyz = [0.0, -1.2, -0.22]", "xyz = [0.0, -1.9, -0.22]")],
            &[
                // Line 32 of scenes/wang1997_board.toml: the adept1 `[[arm]]`.
                ":32:1: arm \"adept1\" cannot reach its grasp at t = 0 s",
                "unreachable",
            ],
        ),
        (
            "tool",
            &[("tool = { link = \"tool\" }", "tool = { link = \"hand\" }")],
            &[
                "arm \"adept1\": tool.link: expected a link of",
                "found \"hand\"",
            ],
        ),
        (
            "q0",
            &[(
                "tool = { link = \"tool\" }",
                "tool = { link = \"tool\" }\nq0 = [0.0, 0.0]",
            )],
            &["arm \"adept1\": q0: expected 4 joint positions, found 2"],
        ),
        (
            "urdf",
            &[("adept_one.urdf", "adept_two.urdf")],
            &["arm[0].urdf: expected a URDF file", "adept_two.urdf"],
        ),
        // A SCARA asked to hold a tilted grasp: e_1 turned 90° about x.
        (
            "tilt",
            &[(
                "[0.0, -1.0,  0.0],\n  [0.0,  0.0, -1.0],",
                "[0.0,  0.0,  1.0],\n  [0.0, -1.0,  0.0],",
            )],
            &[
                "arm \"adept1\" cannot follow its grasp at t = 0 s",
                "orientation",
            ],
        ),
    ];
    for (label, edits, needles) in cases {
        let sub = dir.path().join(label);
        std::fs::create_dir(&sub).unwrap();
        let path = variant(&sub, "wang1997_board", edits);
        for command in ["validate", "check"] {
            let (code, out, err) = code_and_text(&coarm(&[command, path.to_str().unwrap()]));
            assert_eq!(code, Some(2), "{label} {command}: {out}{err}");
            assert!(out.is_empty(), "{label} {command}: {out}");
            for n in needles {
                assert!(err.contains(n), "{label} {command}: {n:?} not in {err}");
            }
        }
    }
}

#[test]
fn times_scaled_by_nine_tenths_are_checked_not_a_panic() {
    // 0.01 × 0.9 = 0.009000000000000001: 350 such steps end an ulp past 3.15 s, which
    // once put the last sample off the trajectory (a panic in every command).
    let dir = tempfile::tempdir().unwrap();
    let path = variant(
        dir.path(),
        "puma_pair_heavy_box",
        &[
            ("dt = 0.01", "dt = 0.009000000000000001"),
            ("t = 1.5,", "t = 1.35,"),
            ("t = 2.0,", "t = 1.8,"),
            ("t = 3.5,", "t = 3.15,"),
        ],
    );
    let path = path.to_str().unwrap();
    let mcap = dir.path().join("run.mcap");
    for args in [
        vec!["check", path],
        vec!["trace", path],
        vec!["xi", path],
        vec!["compare", path],
        vec!["log", path, "-o", mcap.to_str().unwrap()],
    ] {
        let (code, out, err) = code_and_text(&coarm(&args));
        assert_eq!(code, Some(0), "coarm {args:?}: {err}");
        assert!(
            !out.is_empty() || mcap.exists(),
            "coarm {args:?} printed nothing"
        );
    }
    let (_, out, _) = code_and_text(&coarm(&["check", path, "--json"]));
    let json: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(json["samples"], 351);
}

#[test]
fn a_collision_mesh_found_on_the_package_path_collides_as_its_primitive_does() {
    // The forearm-through-the-box carry, with the PUMA 560's link_4 collision a
    // 0.09 × 0.09 × 0.16 m box: once a <box>, once the same box as a package:// STL.
    let dir = tempfile::tempdir().unwrap();
    forearm_mesh_package(&dir.path().join("root/src"));
    let (d, through) = (dir.path(), forearm_through_the_box(dir.path()));
    let boxed = puma560_with_forearm(
        d,
        "box.urdf",
        r#"<geometry><box size="0.09 0.09 0.16"/></geometry>"#,
    );
    let meshed = puma560_with_forearm(
        d,
        "mesh.urdf",
        &format!(r#"<geometry><mesh filename="{FOREARM_MESH_URL}"/></geometry>"#),
    );
    let boxed = with_puma560(&through, &boxed, d, "box.toml");
    let meshed = with_puma560(&through, &meshed, d, "mesh.toml");
    let run = |scene: &std::path::Path, package_path: Option<&std::path::Path>| {
        let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_coarm"));
        cmd.args(["check", scene.to_str().unwrap(), "--json"])
            .env_remove("COARM_PACKAGE_PATH")
            .env_remove("ROS_PACKAGE_PATH");
        if let Some(p) = package_path {
            cmd.env("COARM_PACKAGE_PATH", p);
        }
        let out = cmd.output().unwrap();
        let (code, json, err) = code_and_text(&out);
        let json: Value = serde_json::from_str(&json).unwrap_or_else(|e| panic!("{e}: {err}"));
        (code, json, err)
    };
    let link_4_hits = |json: &Value| -> Vec<Value> {
        json["collisions"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|c| c["a"] == "puma560/link_4" || c["b"] == "puma560/link_4")
            .cloned()
            .collect()
    };
    let (_, primitive, _) = run(&boxed, None);
    let (_, mesh, err) = run(&meshed, Some(&dir.path().join("root")));
    assert!(!link_4_hits(&primitive).is_empty(), "{primitive}");
    assert_eq!(link_4_hits(&mesh), link_4_hits(&primitive), "{err}");
    assert_eq!(mesh["unchecked_geometry"], serde_json::json!([]));
    assert!(!err.contains("warning"), "{err}");
    // Without the package path: a warning, the mesh listed, its contacts unchecked.
    let (code, unresolved, err) = run(&meshed, None);
    assert!(code.is_some(), "no crash");
    assert!(link_4_hits(&unresolved).is_empty(), "{unresolved}");
    let listed = unresolved["unchecked_geometry"].as_array().unwrap();
    assert_eq!(listed.len(), 1, "{listed:?}");
    let line = listed[0].as_str().unwrap();
    assert!(
        line.starts_with("puma560 link_4: package://forearm_meshes/meshes/link_4.stl (package 'forearm_meshes' not found"),
        "{line}"
    );
    assert!(
        err.contains(&format!("warning: collision geometry not checked: {line}")),
        "{err}"
    );
}
