//! `coarm limits` against `coarm check`: the heaviest object and the fastest uniform
//! timing it reports are checked by building the scene with that object (that timing)
//! just inside and just outside the limit and asking `check`, which knows nothing of them.

mod common;

use common::{coarm, variant};
use serde_json::Value;
use std::path::{Path, PathBuf};

fn limits(scene: &str) -> Value {
    let out = coarm(&["limits", scene, "--json"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// `check`'s exit code and its report.
fn check(scene: &Path) -> (Option<i32>, String) {
    let out = coarm(&["check", scene.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&out.stdout) + String::from_utf8_lossy(&out.stderr);
    (out.status.code(), text.into_owned())
}

/// `check` passes on the scene `scene_at` writes for `inside` and fails on the one for
/// `outside`, naming the binding's joint and quantity (`|τ|` or `|q̇|`).
fn edge(scene_at: impl Fn(&Path, f64) -> PathBuf, inside: f64, outside: f64, binding: &Value) {
    let dir = tempfile::tempdir().unwrap();
    let (code, text) = check(&scene_at(dir.path(), inside));
    assert_eq!(code, Some(0), "{text}");
    let (code, text) = check(&scene_at(dir.path(), outside));
    assert_eq!(code, Some(1), "{text}");
    let symbol = if binding["kind"] == "velocity" {
        "|q̇|"
    } else {
        "|τ|"
    };
    let named = format!(
        "{} {}: {symbol}",
        binding["arm"].as_str().unwrap(),
        binding["joint"].as_str().unwrap()
    );
    assert!(text.contains(&named), "expected {named:?} in:\n{text}");
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("a number, found {v}"))
}

/// The paper's board with object mass and inertia × k, and the scene's edits `more`.
fn board_times_mass(dir: &Path, k: f64, more: &[(&str, String)]) -> PathBuf {
    let mut edits: Vec<(String, String)> = vec![
        ("mass = 4.6 ".into(), format!("mass = {} ", 4.6 * k)),
        ("[0.5652, 0.0,".into(), format!("[{}, 0.0,", 0.5652 * k)),
        ("0.3219,".into(), format!("{},", 0.3219 * k)),
        ("0.8866]".into(), format!("{}]", 0.8866 * k)),
    ];
    edits.extend(more.iter().map(|(a, b)| (a.to_string(), b.clone())));
    let edits: Vec<(&str, &str)> = edits
        .iter()
        .map(|(a, b)| (a.as_str(), b.as_str()))
        .collect();
    variant(dir, "wang1997_board", &edits)
}

#[test]
fn the_heaviest_board_under_the_paper_shares_is_the_edge_of_feasibility() {
    let r = limits(&common::scene("wang1997_board"));
    let p = &r["scene_xi"]["payload"];
    let k = f(&p["factor"]);
    assert!((f(&p["mass"]) - 4.6 * k).abs() < 1e-9);
    assert_eq!(p["binding"]["kind"], "torque");
    let heavier = |dir: &Path, k: f64| board_times_mass(dir, k, &[]);
    edge(heavier, 0.999 * k, 1.001 * k, &p["binding"]);
}

#[test]
fn no_constant_shares_carry_more_than_the_best_ones() {
    let r = limits(&common::scene("wang1997_board"));
    let p = &r["best_xi"]["payload"];
    let k = f(&p["factor"]);
    let xi: Vec<f64> = p["xi"].as_array().unwrap().iter().map(f).collect();
    // The best shares of one arm each are more than the paper's.
    assert!(k > f(&r["scene_xi"]["payload"]["factor"]));
    let dir = tempfile::tempdir().unwrap();
    let given: Vec<(&str, String)> = ["xi = 0.2\n", "xi = 0.5\n", "xi = 0.3\n"]
        .into_iter()
        .zip(&xi)
        .map(|(from, x)| (from, format!("xi = {x}\n")))
        .collect();
    let (code, text) = check(&board_times_mass(dir.path(), 0.999 * k, &given));
    assert_eq!(code, Some(0), "{text}");
    let (code, text) = check(&board_times_mass(dir.path(), 1.001 * k, &given));
    assert_eq!(code, Some(1), "{text}");
    // Any constant shares: the max-margin policy (its own LP on the ξ envelopes) finds none.
    let policy: Vec<(&str, String)> = vec![
        ("gravity = ", "xi = \"max-margin\"\ngravity = ".into()),
        ("xi = 0.2\n", String::new()),
        ("xi = 0.5\n", String::new()),
        ("xi = 0.3\n", String::new()),
    ];
    let (code, text) = check(&board_times_mass(dir.path(), 1.001 * k, &policy));
    assert_eq!(code, Some(1), "{text}");
    assert!(text.contains("no constant ξ"), "{text}");
    let (code, text) = check(&board_times_mass(dir.path(), 0.999 * k, &policy));
    assert_eq!(code, Some(0), "{text}");
}

/// The heavy box with its shares pinned to `xi` and every time × κ.
fn box_slowed(dir: &Path, kappa: f64, xi: &[f64]) -> PathBuf {
    let edits: Vec<(String, String)> = vec![
        ("\nxi = \"max-margin\"".into(), "\n".into()),
        (
            "name = \"puma560\"\n".into(),
            format!("name = \"puma560\"\nxi = {}\n", xi[0]),
        ),
        (
            "name = \"puma760\"\n".into(),
            format!("name = \"puma760\"\nxi = {}\n", xi[1]),
        ),
        ("dt = 0.01".into(), format!("dt = {}", 0.01 * kappa)),
        ("t = 1.5,".into(), format!("t = {},", 1.5 * kappa)),
        ("t = 2.0,".into(), format!("t = {},", 2.0 * kappa)),
        ("t = 3.5,".into(), format!("t = {},", 3.5 * kappa)),
    ];
    let edits: Vec<(&str, &str)> = edits
        .iter()
        .map(|(a, b)| (a.as_str(), b.as_str()))
        .collect();
    variant(dir, "puma_pair_heavy_box", &edits)
}

#[test]
fn the_fastest_uniform_timing_of_the_heavy_box_is_the_edge_of_feasibility() {
    let r = limits(&common::scene("puma_pair_heavy_box"));
    let xi: Vec<f64> = r["scene_xi"]["xi"]
        .as_array()
        .unwrap()
        .iter()
        .map(f)
        .collect();
    let u = &r["scene_xi"]["uniform"];
    let kappa = f(&u["factor"]);
    assert!((f(&u["duration"]) - 3.5 * kappa).abs() < 1e-9);
    let b = &u["binding"];
    let slowed = |dir: &Path, k: f64| box_slowed(dir, k, &xi);
    edge(slowed, 1.001 * kappa, 0.999 * kappa, b);
}

#[test]
fn the_fastest_uniform_timing_of_the_board_is_the_edge_of_feasibility() {
    let r = limits(&common::scene("wang1997_board"));
    let u = &r["scene_xi"]["uniform"];
    let kappa = f(&u["factor"]);
    let b = &u["binding"];
    let segments = |kappa: f64| {
        let a = 0.063 / (kappa * kappa);
        let t = |x: f64| x * kappa;
        format!(
            "segments = [\n  {{ from = 0.0, to = {}, linear = [0.0, 0.0, {a}] }},\n  {{ from = {}, to = {}, linear = [0.0, 0.0, 0.0] }},\n  {{ from = {}, to = {}, linear = [0.0, 0.0, {}] }},\n]",
            t(0.64),
            t(0.64),
            t(2.56),
            t(2.56),
            t(3.2),
            -a
        )
    };
    let original = "segments = [\n  { from = 0.0,  to = 0.64, linear = [0.0, 0.0,  0.063] },\n  { from = 0.64, to = 2.56, linear = [0.0, 0.0,  0.0] },\n  { from = 2.56, to = 3.2,  linear = [0.0, 0.0, -0.063] },\n]";
    let slowed = |dir: &Path, k: f64| {
        let (dt, seg) = (format!("dt = {}", 0.01 * k), segments(k));
        variant(
            dir,
            "wang1997_board",
            &[("dt = 0.01", &dt), (original, &seg)],
        )
    };
    edge(slowed, 1.001 * kappa, 0.999 * kappa, b);
}

/// The fastest uniform duration is a property of the path, not of its timing: the heavy
/// box with every time × 0.9 gives the same one (drive friction scaled exactly).
#[test]
fn the_fastest_uniform_duration_does_not_depend_on_the_nominal_timing() {
    let nominal = limits(&common::scene("puma_pair_heavy_box"));
    let xi: Vec<f64> = nominal["scene_xi"]["xi"]
        .as_array()
        .unwrap()
        .iter()
        .map(f)
        .collect();
    let dir = tempfile::tempdir().unwrap();
    let faster = limits(box_slowed(dir.path(), 0.9, &xi).to_str().unwrap());
    let (a, b) = (
        f(&nominal["scene_xi"]["uniform"]["duration"]),
        f(&faster["scene_xi"]["uniform"]["duration"]),
    );
    assert!((a - b).abs() < 1e-6 * a, "{a} s vs {b} s");
    assert!(
        (f(&faster["scene_xi"]["uniform"]["factor"]) * 0.9
            - f(&nominal["scene_xi"]["uniform"]["factor"]))
        .abs()
            < 1e-6
    );
}

#[test]
fn a_static_load_over_the_limits_has_no_speed_limit_and_says_why() {
    let dir = tempfile::tempdir().unwrap();
    let heavy = variant(
        dir.path(),
        "puma_pair_heavy_box",
        &[("mass = 30.0", "mass = 300.0")],
    );
    let r = limits(heavy.to_str().unwrap());
    let why = r["scene_xi"]["uniform"]["none"].as_str().unwrap();
    assert!(why.contains("no speed helps"), "{why}");
    assert!(
        r["best_xi"]["uniform"]["none"]
            .as_str()
            .unwrap()
            .contains("no speed helps")
    );
    // The payload limit still exists: below today's mass.
    assert!(f(&r["scene_xi"]["payload"]["factor"]) < 1.0);
}

#[test]
fn a_bad_step_exits_2() {
    let out = coarm(&["limits", &common::scene("wang1997_board"), "--dt", "0"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--dt 0"));
}

/// On every shipped scene the time-optimal duration along the path lies between the
/// bound of the rate limits alone (no profile on the grid is faster) and the fastest
/// uniform timing (one admissible timing of the same path), and its stretches tile it;
/// the same for the best constant shares, whose timing is no slower than the scene's
/// and whose shares are shares.
#[test]
fn the_time_optimal_duration_lies_between_the_rate_bound_and_the_uniform_one() {
    for name in [
        "wang1997_board",
        "puma_pair_heavy_box",
        "board_tilt_and_turn",
    ] {
        let r = limits(&common::scene(name));
        let best = f(&r["best_xi"]["time_optimal"]["duration"]);
        let at_scene = f(&r["scene_xi"]["time_optimal"]["duration"]);
        assert!(best <= at_scene, "{name}: {best} vs {at_scene}");
        let xi: Vec<f64> = r["best_xi"]["time_optimal"]["xi"]
            .as_array()
            .unwrap()
            .iter()
            .map(f)
            .collect();
        assert!(xi.iter().all(|x| *x >= 0.0) && (xi.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        for shares in ["scene_xi", "best_xi"] {
            time_optimal_within_bounds(name, &r[shares]);
        }
    }
}

/// One set of shares' time-optimal timing between its bounds, its stretches tiling it.
fn time_optimal_within_bounds(name: &str, r: &Value) {
    let t = &r["time_optimal"];
    let optimal = f(&t["duration"]);
    let uniform = f(&r["uniform"]["duration"]);
    let bound = f(&t["rate_bound"]);
    assert!(
        bound > 0.0 && bound <= optimal,
        "{name}: {bound} vs {optimal}"
    );
    assert!(optimal <= uniform, "{name}: {optimal} vs {uniform}");
    let stretches = t["stretches"].as_array().unwrap();
    assert_eq!(f(&stretches[0]["from"]), 0.0);
    assert!((f(&stretches[stretches.len() - 1]["to"]) - optimal).abs() < 1e-12);
    for w in stretches.windows(2) {
        assert!((f(&w[0]["to"]) - f(&w[1]["from"])).abs() < 1e-12);
    }
    assert!(stretches.iter().any(|s| s["kind"] == "torque"), "{name}");
}
