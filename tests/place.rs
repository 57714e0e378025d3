//! `coarm place` and `coarm new` through the binary: placed scenes judged by `coarm check`
//! (which knows nothing of the search), bad input exits 2 naming it and writes nothing.
//!
//! The searches run thousands of checks: run these tests in release mode
//! (`cargo test --release -p coarm-cli --test place`); a debug build takes minutes.

mod common;
use common::{ROOT, coarm, variant};
use serde_json::Value;
use std::path::Path;

/// `coarm check --json` of a scene: its exit code and report.
fn check(path: &Path) -> (Option<i32>, Value) {
    let out = coarm(&["check", "--json", path.to_str().unwrap()]);
    let json = serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stderr)));
    (out.status.code(), json)
}

/// 1 − the largest joint-torque utilisation `check` reports.
fn margin(report: &Value) -> f64 {
    let worst = report["arms"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|a| a["joints"].as_array().unwrap())
        .filter_map(|j| j["utilization"].as_f64())
        .fold(0.0, f64::max);
    1.0 - worst
}

/// Every joint of the report stays `fraction` of its range from its limits, and every
/// arm's σ_min(J) is at least `sigma`.
fn meets(report: &Value, fraction: f64, sigma: f64) {
    for arm in report["arms"].as_array().unwrap() {
        let s = arm["sigma_min"].as_f64().unwrap();
        assert!(s >= sigma - 1e-12, "{}: σ_min {s}", arm["name"]);
        for j in arm["joints"].as_array().unwrap() {
            let (Some(lo), Some(hi)) = (j["lower"].as_f64(), j["upper"].as_f64()) else {
                continue;
            };
            let (qmin, qmax) = (
                j["position_min"].as_f64().unwrap(),
                j["position_max"].as_f64().unwrap(),
            );
            let room = fraction * (hi - lo);
            assert!(
                qmin >= lo + room - 1e-9 && qmax <= hi - room + 1e-9,
                "{} {}: [{qmin}, {qmax}] in [{lo}, {hi}]",
                arm["name"],
                j["name"]
            );
        }
    }
}

#[test]
fn placed_shipped_scenes_pass_check_with_at_least_the_hand_made_margin() {
    let dir = tempfile::tempdir().unwrap();
    for name in [
        "wang1997_board",
        "puma_pair_heavy_box",
        "board_tilt_and_turn",
    ] {
        let hand = variant(dir.path(), name, &[]);
        let (code, before) = check(&hand);
        assert_eq!(code, Some(0), "{name} as shipped");
        let placed = dir.path().join(format!("{name}_placed.toml"));
        let out = coarm(&[
            "place",
            hand.to_str().unwrap(),
            "-o",
            placed.to_str().unwrap(),
        ]);
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{name}: {stdout}{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let (code, after) = check(&placed);
        assert_eq!(code, Some(0), "{name} placed: {after}");
        assert!(
            margin(&after) >= margin(&before) - 1e-9,
            "{name}: {} < {}",
            margin(&after),
            margin(&before)
        );
        meets(&after, 0.05, 0.05);
        assert!(stdout.contains("base poses evaluated"), "{stdout}");
        // Comments and every other line of the file survive the edit.
        let (text, placed_text) = (
            std::fs::read_to_string(&hand).unwrap(),
            std::fs::read_to_string(&placed).unwrap(),
        );
        for line in text.lines().filter(|l| l.trim_start().starts_with('#')) {
            assert!(placed_text.contains(line), "{name}: lost {line:?}");
        }
        assert_eq!(
            placed_text.matches("# placed by coarm place").count(),
            after["arms"].as_array().unwrap().len()
        );
    }
}

#[test]
fn one_arm_placed_on_the_floor_leaves_the_others_where_they_were() {
    let dir = tempfile::tempdir().unwrap();
    let hand = variant(dir.path(), "puma_pair_heavy_box", &[]);
    let placed = dir.path().join("placed.toml");
    let out = coarm(&[
        "place",
        hand.to_str().unwrap(),
        "--arm",
        "puma560",
        "--floor",
        "-0.4",
        "-o",
        placed.to_str().unwrap(),
    ]);
    assert!(
        matches!(out.status.code(), Some(0 | 1)),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&placed).unwrap();
    assert!(
        text.contains("base = { xyz = [1.0, 0.0, -0.72], rpy_deg = [0.0, 0.0, 180.0] }"),
        "{text}"
    );
    let scene = coarm_scene::Scene::load(&placed).unwrap();
    assert_eq!(
        scene.arms[0].robot.as_ref().unwrap().base.translation.z,
        -0.4
    );
}

#[test]
fn bad_place_input_exits_2_naming_it_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let hand = variant(dir.path(), "puma_pair_heavy_box", &[]);
    let placed = dir.path().join("placed.toml");
    let p = placed.to_str().unwrap();
    for (args, says) in [
        (
            vec!["--arm", "puma999"],
            "--arm puma999: expected an arm of the scene (puma560, puma760), found \"puma999\"",
        ),
        (
            vec!["--keep-out", "-1"],
            "--keep-out: expected a distance ≥ 0 (m), found -1",
        ),
        (
            vec!["--joint-margin", "0.7"],
            "--joint-margin: expected a fraction of each joint's range in [0, 0.5), found 0.7",
        ),
    ] {
        let mut all = vec!["place", hand.to_str().unwrap(), "-o", p];
        all.extend(args);
        let out = coarm(&all);
        assert_eq!(out.status.code(), Some(2));
        assert!(
            String::from_utf8_lossy(&out.stderr).contains(says),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(!placed.exists());
    }
    // An arm whose grasp no base pose at its mounting height reaches.
    let high = variant(
        dir.path(),
        "puma_pair_heavy_box",
        &[(
            "base = { xyz = [-0.75, 0.0, -0.35] }",
            "base = { xyz = [-0.75, 0.0, -5.0] }",
        )],
    );
    let out = coarm(&["place", high.to_str().unwrap(), "-o", p]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("arm \"puma560\" cannot reach its grasp from anywhere"),
        "{err}"
    );
    assert!(!placed.exists());
}

fn robot(name: &str) -> String {
    format!("{ROOT}/robots/{name}.urdf")
}

#[test]
fn a_new_scene_passes_check_and_holds_the_scara_s_tool_vertical() {
    let dir = tempfile::tempdir().unwrap();
    let out_path = dir.path().join("cell.toml");
    let (adept, puma) = (
        format!("scara={}", robot("adept_one")),
        format!("puma={}", robot("puma560")),
    );
    let out = coarm(&[
        "new",
        out_path.to_str().unwrap(),
        "--object",
        "box:0.6,0.4,0.05:4",
        "--arm",
        &adept,
        "--arm",
        &puma,
        "--grasp",
        "scara=-y",
        "--grasp",
        "puma=+x",
        "--lift",
        "0.1",
        "--duration",
        "2",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let (code, report) = check(&out_path);
    assert_eq!(code, Some(0), "{report}");
    let scene = coarm_scene::Scene::load(&out_path).unwrap();
    // The SCARA's grasp frame: z straight down, on the −y face's centre.
    let scara = &scene.arms[0].grasp;
    assert!((scara.offset() - nalgebra::Vector3::new(0.0, -0.2, 0.0)).norm() < 1e-12);
    let e_z = scara.rotation().matrix().row(2).transpose();
    assert!(
        (e_z - nalgebra::Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-9,
        "{e_z}"
    );
    assert!((scene.arms[1].grasp.offset() - nalgebra::Vector3::new(0.3, 0.0, 0.0)).norm() < 1e-12);
    let text = std::fs::read_to_string(&out_path).unwrap();
    assert!(
        text.contains("urdf = \"") && text.contains("# placed by coarm place"),
        "{text}"
    );
    // The editor directive, and the schema it names beside the scene, as `coarm schema`.
    assert!(text.starts_with("#:schema ./scene.schema.json\n"), "{text}");
    let schema = std::fs::read(dir.path().join("scene.schema.json")).unwrap();
    assert_eq!(schema, coarm(&["schema"]).stdout);
}

#[test]
fn bad_new_input_exits_2_naming_it_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out_path = dir.path().join("cell.toml");
    let o = out_path.to_str().unwrap();
    let puma = format!("puma={}", robot("puma560"));
    let missing = format!("puma={ROOT}/robots/no_such_robot.urdf");
    let no_tool = format!("puma={}:gripper", robot("puma560"));
    let scara = format!("s={}", robot("adept_one"));
    let cases: Vec<(Vec<&str>, String)> = vec![
        (vec!["--object", "box:0.4,0.3,0.2:5", "--arm", &missing], format!("--arm puma: {ROOT}/robots/no_such_robot.urdf")),
        (vec!["--object", "box:0.4,0.3,0.2:5", "--arm", &no_tool], "found \"gripper\"".into()),
        (vec!["--object", "box:0.4,0.3,0.2:5", "--arm", &puma, "--grasp", "puma=bottom"], "--grasp puma=bottom: expected NAME=FACE with FACE one of +x, -x, +y, -y, top".into()),
        (vec!["--object", "box:0.4,0,0.2:5", "--arm", &puma], "--object box:0.4,0,0.2:5: expected box:LX,LY,LZ:MASS with every side LX, LY, LZ > 0 (m) and MASS > 0 (kg)".into()),
        (vec!["--object", "box:0.2,0.2,3:1", "--arm", &scara, "--grasp", "s=top", "--floor", "-0.5"], "arm \"s\" cannot reach its grasp from anywhere".into()),
    ];
    for (args, says) in cases {
        let mut all = vec!["new", o];
        all.extend(args.iter().copied());
        let out = coarm(&all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(&says), "{args:?}: {err}");
        assert!(!out_path.exists());
        assert!(!dir.path().join("scene.schema.json").exists(), "{args:?}");
    }
    // A scene that cannot be written (its path is a directory): no schema beside it either.
    let taken = dir.path().join("taken.toml");
    std::fs::create_dir(&taken).unwrap();
    let out = coarm(&[
        "new",
        taken.to_str().unwrap(),
        "--object",
        "box:0.4,0.3,0.2:5",
        "--arm",
        &puma,
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("is a directory"), "{err}");
    assert!(!dir.path().join("scene.schema.json").exists());
    // The error names the tool links the URDF has.
    let out = coarm(&["new", o, "--object", "box:0.4,0.3,0.2:5", "--arm", &no_tool]);
    assert!(
        String::from_utf8_lossy(&out.stderr)
            .contains("expected a tool link of the URDF (base_link")
    );
}
