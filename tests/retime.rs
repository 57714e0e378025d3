//! `coarm retime` against `coarm check`: the retimed scene is within its (derated) limits
//! up to the discretisation error, sped up by 2 % it is not, and bad input writes nothing.

mod common;

use common::{coarm, variant};
use serde_json::Value;
use std::path::{Path, PathBuf};

const SCENES: [&str; 3] = [
    "wang1997_board",
    "puma_pair_heavy_box",
    "board_tilt_and_turn",
];

/// Runs `coarm retime` on `scene` into `dir`, returning the output path and the exit code.
fn retime(scene: &str, dir: &Path, margin: &str) -> (PathBuf, Option<i32>, String) {
    retime_with(scene, dir, margin, &[])
}

/// `retime` with more arguments.
fn retime_with(
    scene: &str,
    dir: &Path,
    margin: &str,
    more: &[&str],
) -> (PathBuf, Option<i32>, String) {
    let out = dir.join("fast.toml");
    let mut args = vec![
        "retime",
        scene,
        "-o",
        out.to_str().unwrap(),
        "--margin",
        margin,
    ];
    args.extend_from_slice(more);
    let r = coarm(&args);
    let text = String::from_utf8_lossy(&r.stderr).into_owned();
    (out, r.status.code(), text)
}

/// `check --json` on `scene`: exit code, largest |τ|/τmax and |q̇|/q̇max.
fn peak_use(scene: &Path) -> (Option<i32>, f64, f64) {
    let out = coarm(&["check", scene.to_str().unwrap(), "--json"]);
    let r: Value = serde_json::from_slice(&out.stdout).unwrap();
    let (mut torque, mut rate) = (0.0f64, 0.0f64);
    for arm in r["arms"].as_array().unwrap() {
        for j in arm["joints"].as_array().unwrap() {
            let f = |k: &str| j[k].as_f64().unwrap_or(0.0);
            if f("effort_limit") > 0.0 {
                torque = torque.max(f("peak_torque") / f("effort_limit"));
            }
            if f("velocity_limit") > 0.0 {
                rate = rate.max(f("peak_rate") / f("velocity_limit"));
            }
        }
    }
    (out.status.code(), torque, rate)
}

/// The duration of a retimed scene: its last knot's time minus its first's.
fn retimed_duration(path: &Path) -> f64 {
    let doc: toml::Table = toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let tables = doc["trajectory"]["retimed"].as_array().unwrap();
    let t = |table: &toml::Value, last: bool| {
        let knots = table["knots"].as_array().unwrap();
        let k = if last { knots.last() } else { knots.first() };
        k.unwrap()[0].as_float().unwrap()
    };
    t(tables.last().unwrap(), true) - t(&tables[0], false)
}

/// The retimed scene with every time t → t₀ + (t − t₀)/factor (ṡ × factor, dt / factor).
fn sped_up(path: &Path, factor: f64) -> PathBuf {
    let mut doc: toml::Table = toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let trajectory = doc["trajectory"].as_table_mut().unwrap();
    let dt = trajectory["dt"].as_float().unwrap();
    trajectory.insert("dt".into(), (dt / factor).into());
    let tables = trajectory["retimed"].as_array_mut().unwrap();
    let t0 = tables[0]["knots"][0][0].as_float().unwrap();
    for table in tables.iter_mut() {
        for knot in table["knots"].as_array_mut().unwrap() {
            let k = knot.as_array_mut().unwrap();
            let (t, sd) = (k[0].as_float().unwrap(), k[2].as_float().unwrap());
            k[0] = (t0 + (t - t0) / factor).into();
            k[2] = (sd * factor).into();
        }
    }
    let out = path.with_file_name("faster.toml");
    std::fs::write(&out, toml::to_string(&doc).unwrap()).unwrap();
    out
}

/// With margin 0.001 each row holds at the TOPP grid points at 0.999 of its limit; between
/// them (check samples at its own dt) the error is second order in the grid step: on the
/// shipped scenes under 1e-4 of the limit, so the true limits hold. Every scene is
/// time-optimal: some torque or rate reaches 0.999 of its limit.
///
/// The same holds for the timing with the best shares (`--best-xi`), which is never
/// slower than the scene's.
#[test]
fn a_retimed_scene_is_within_its_limits_and_2_percent_faster_it_is_not() {
    for (name, more) in SCENES
        .iter()
        .flat_map(|n| [(*n, &[][..]), (*n, &["--best-xi"][..])])
    {
        let dir = tempfile::tempdir().unwrap();
        let (fast, code, text) = retime_with(&common::scene(name), dir.path(), "0.001", more);
        assert_eq!(code, Some(0), "{name} {more:?}: {text}");
        if !more.is_empty() {
            let other = tempfile::tempdir().unwrap();
            let (scene_xi, _, _) = retime(&common::scene(name), other.path(), "0.001");
            let (best, at_scene) = (retimed_duration(&fast), retimed_duration(&scene_xi));
            assert!(
                best <= at_scene * (1.0 + 1e-9),
                "{name}: {best} vs {at_scene}"
            );
        }
        let (code, torque, rate) = peak_use(&fast);
        assert_eq!(code, Some(0), "{name}");
        let bound = 0.999 * (1.0 + 1e-4);
        assert!(torque <= bound && rate <= bound, "{name}: {torque}, {rate}");
        assert!(
            torque.max(rate) >= 0.999 * (1.0 - 1e-6),
            "{name}: {torque}, {rate}"
        );
        let out = coarm(&["check", sped_up(&fast, 1.02).to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(1), "{name} 2 % faster");
    }
}

/// The default margin: `check` passes with room to spare; `trace`, `compare` and `log`
/// read the retimed scene like any other.
#[test]
fn the_retimed_scene_is_read_like_any_scene() {
    let dir = tempfile::tempdir().unwrap();
    let (fast, code, text) = retime(&common::scene("puma_pair_heavy_box"), dir.path(), "0.05");
    assert_eq!(code, Some(0), "{text}");
    let (code, torque, rate) = peak_use(&fast);
    assert_eq!(code, Some(0));
    assert!(torque <= 0.95 * (1.0 + 1e-4) && rate <= 0.95 * (1.0 + 1e-4));
    let f = fast.to_str().unwrap();
    let mcap = dir.path().join("fast.mcap");
    for args in [
        vec!["trace", f],
        vec!["compare", f],
        vec!["log", f, "-o", mcap.to_str().unwrap()],
    ] {
        let out = coarm(&args);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    assert!(std::fs::metadata(&mcap).unwrap().len() > 0);
}

#[test]
fn a_bad_margin_exits_2_and_writes_nothing() {
    for margin in ["0", "-0.1", "1", "NaN", "inf"] {
        let dir = tempfile::tempdir().unwrap();
        let (fast, code, text) = retime(&common::scene("wang1997_board"), dir.path(), margin);
        assert_eq!(code, Some(2), "{margin}: {text}");
        assert!(text.contains("--margin"), "{text}");
        assert!(!fast.exists());
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}

#[test]
fn a_static_load_over_the_limits_exits_2_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let heavy = variant(
        dir.path(),
        "puma_pair_heavy_box",
        &[("mass = 30.0", "mass = 300.0")],
    );
    let (fast, code, text) = retime(heavy.to_str().unwrap(), dir.path(), "0.05");
    assert_eq!(code, Some(2), "{text}");
    assert!(text.contains("no time-optimal timing"), "{text}");
    assert!(!fast.exists());
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

/// A segment trajectory that comes to rest at t = 2 s and moves on: its parameter (time)
/// stops mid-leg, so neither `retime` nor `limits` find a timing along it, and say so.
#[test]
fn a_path_that_stops_mid_leg_has_no_time_optimal_timing() {
    let dir = tempfile::tempdir().unwrap();
    let stop = variant(
        dir.path(),
        "wang1997_board",
        &[(
            "segments = [\n  { from = 0.0,  to = 0.64, linear = [0.0, 0.0,  0.063] },\n  { from = 0.64, to = 2.56, linear = [0.0, 0.0,  0.0] },\n  { from = 2.56, to = 3.2,  linear = [0.0, 0.0, -0.063] },\n]",
            "segments = [\n  { from = 0.0, to = 1.0, linear = [0.0, 0.0, 0.05] },\n  { from = 1.0, to = 2.0, linear = [0.0, 0.0, -0.05] },\n  { from = 2.0, to = 3.0, linear = [0.0, 0.0, 0.05] },\n  { from = 3.0, to = 4.0, linear = [0.0, 0.0, -0.05] },\n]",
        )],
    );
    let (fast, code, text) = retime(stop.to_str().unwrap(), dir.path(), "0.05");
    assert_eq!(code, Some(2), "{text}");
    assert!(text.contains("stops mid-leg"), "{text}");
    assert!(!fast.exists());
    let out = coarm(&["limits", stop.to_str().unwrap(), "--json"]);
    assert_eq!(out.status.code(), Some(0));
    let r: Value = serde_json::from_slice(&out.stdout).unwrap();
    let why = r["scene_xi"]["time_optimal"]["none"].as_str().unwrap();
    assert!(why.contains("stops mid-leg"), "{why}");
}

/// Timing tables that break a rule are reported at their key, with what was expected.
#[test]
fn a_bad_timing_table_is_a_located_error() {
    let dir = tempfile::tempdir().unwrap();
    let (fast, code, text) = retime(&common::scene("puma_pair_heavy_box"), dir.path(), "0.05");
    assert_eq!(code, Some(0), "{text}");
    let good = std::fs::read_to_string(&fast).unwrap();
    let mut doc: toml::Table = toml::from_str(&good).unwrap();
    let tables = doc["trajectory"]["retimed"].as_array().unwrap().clone();
    type Edit = Box<dyn Fn(&mut Vec<toml::Value>)>;
    let cases: Vec<(Edit, &str)> = vec![
        (
            Box::new(|t| {
                t.pop();
            }),
            "trajectory.retimed",
        ),
        (
            Box::new(|t| {
                let k = t[0]["knots"].as_array().unwrap().clone();
                let mut k = k;
                k.swap(3, 4);
                t[0].as_table_mut()
                    .unwrap()
                    .insert("knots".into(), toml::Value::Array(k));
            }),
            "trajectory.retimed[0].knots[4]",
        ),
        (
            Box::new(|t| {
                let mut k = t[1]["knots"].as_array().unwrap().clone();
                k[5].as_array_mut().unwrap()[2] = (-1.0).into();
                t[1].as_table_mut()
                    .unwrap()
                    .insert("knots".into(), toml::Value::Array(k));
            }),
            "trajectory.retimed[1].knots[5]",
        ),
    ];
    for (edit, key) in cases {
        let mut t = tables.clone();
        edit(&mut t);
        doc["trajectory"]
            .as_table_mut()
            .unwrap()
            .insert("retimed".into(), toml::Value::Array(t));
        let bad = dir.path().join("bad.toml");
        std::fs::write(&bad, toml::to_string(&doc).unwrap()).unwrap();
        let out = coarm(&["validate", bad.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2), "{key}");
        let text = String::from_utf8_lossy(&out.stdout) + String::from_utf8_lossy(&out.stderr);
        assert!(text.contains(key), "expected {key} in {text}");
    }
}
