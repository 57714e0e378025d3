//! A real dual-arm robot from one URDF (Baxter, robots/baxter.urdf as its maker publishes
//! it): the shipped scene end to end, what `validate` says of locked joints, and the
//! scene's drive overrides.

mod common;

use common::{coarm, scene, variant};
use serde_json::Value;

fn stdout(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn stderr(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn baxter_lifts_the_box_with_both_arms_of_one_urdf() {
    let out = coarm(&["check", &scene("baxter_box"), "--json"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}{}",
        stdout(&out),
        stderr(&out)
    );
    let report: Value = serde_json::from_str(&stdout(&out)).unwrap();
    let arms = report["arms"].as_array().unwrap();
    assert_eq!(arms.len(), 2);
    for (arm, side) in arms.iter().zip(["left", "right"]) {
        let names: Vec<&str> = arm["joints"]
            .as_array()
            .unwrap()
            .iter()
            .map(|j| j["name"].as_str().unwrap())
            .collect();
        let expected: Vec<String> = ["s0", "s1", "e0", "e1", "w0", "w1", "w2"]
            .iter()
            .map(|j| format!("{side}_{j}"))
            .collect();
        assert_eq!(names, expected, "{side}: the chain base → {side}_gripper");
    }
    // The two arms' rigid copies of each other (locked at 0) and the shared torso are
    // not collision partners: only links that move are tested between them.
    assert_eq!(
        report["collisions"].as_array().unwrap().len(),
        0,
        "{report}"
    );
    // Nothing locked carries an arm: Baxter's torso is welded to `base`.
    assert_eq!(report["held_joints"].as_array().unwrap().len(), 0);
}

#[test]
fn validate_says_when_a_locked_value_was_clamped() {
    let dir = tempfile::tempdir().unwrap();
    // head_pan's limits are ±1.3963 rad.
    let path = variant(
        dir.path(),
        "baxter_box",
        &[("head_pan = 0.0 }", "head_pan = 2.0 }")],
    );
    let out = coarm(&["validate", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(
        stdout(&out).contains(
            "note: arm \"left\": locked joint head_pan at 1.396300 (clamped from 2.000000), off the path"
        ),
        "{}",
        stdout(&out)
    );
    // In range: nothing to say.
    let out = coarm(&["validate", &scene("baxter_box")]);
    assert!(!stdout(&out).contains("clamped"), "{}", stdout(&out));
}

#[test]
fn scene_drives_override_the_urdf_field_by_field() {
    let dir = tempfile::tempdir().unwrap();
    let (heavy, fixed) = ("xi = \"max-margin\"", "xi = [0.24, 0.76]");
    // The PUMA 560's published drives (puma560.urdf) make the heavy box's peak; taking
    // joint 2's armature and friction away leaves its damping and lowers that joint's peak.
    let peak = |path: &std::path::Path| -> f64 {
        let out = coarm(&["check", path.to_str().unwrap(), "--json"]);
        let r: Value =
            serde_json::from_str(&stdout(&out)).unwrap_or_else(|e| panic!("{e}: {}", stderr(&out)));
        r["arms"][0]["joints"][1]["peak_torque"].as_f64().unwrap()
    };
    let base = variant(dir.path(), "puma_pair_heavy_box", &[(heavy, fixed)]);
    let edited = dir.path().join("edited.toml");
    let text = std::fs::read_to_string(&base).unwrap().replacen(
        "tool = { link = \"tool\" }",
        "tool = { link = \"tool\" }\ndrives = { joint_2 = { armature = 0.0, friction = 0.0 } }",
        1,
    );
    std::fs::write(&edited, &text).unwrap();
    assert!(peak(&edited) < peak(&base));
    // Bad values and unknown joints: exit 2, located.
    for (drives, needle) in [
        (
            "{ joint_2 = { armature = -1.0 } }",
            "drives.joint_2.armature",
        ),
        ("{ joint_2 = { stiffness = 1.0 } }", "stiffness"),
        (
            "{ joint_9 = { damping = 1.0 } }",
            "joint 'joint_9' is not a moving joint",
        ),
    ] {
        let bad = dir.path().join("bad.toml");
        let text = std::fs::read_to_string(&base).unwrap().replacen(
            "tool = { link = \"tool\" }",
            &format!("tool = {{ link = \"tool\" }}\ndrives = {drives}"),
            1,
        );
        std::fs::write(&bad, text).unwrap();
        let out = coarm(&["check", bad.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2), "{drives}: {}", stderr(&out));
        assert!(stderr(&out).contains(needle), "{drives}: {}", stderr(&out));
        assert!(
            stderr(&out).contains("bad.toml"),
            "{drives}: {}",
            stderr(&out)
        );
    }
}
