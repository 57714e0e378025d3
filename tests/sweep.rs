//! `coarm sweep` through the binary: a grid run whole and as two shards merged gives the
//! same bytes; a bad SPEC exits 2 before any file is written.

mod common;

use common::{coarm, variant};

#[test]
fn shards_merged_are_the_whole_run_and_a_bad_spec_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    let scene = variant(
        dir.path(),
        "puma_pair_heavy_box",
        &[("dt = 0.01", "dt = 0.05")],
    );
    let scene = scene.to_str().unwrap();
    let out = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let vary = [
        "--vary",
        "object.mass=20..40:3",
        "--vary",
        "xi=equal,max-margin",
    ];
    let run = |extra: &[&str], file: &str| {
        let mut args = vec!["sweep", scene];
        args.extend(vary);
        args.extend(["-o", file]);
        args.extend(extra);
        let o = coarm(&args);
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
    };
    let (whole, a, b, merged) = (
        out("whole.csv"),
        out("a.csv"),
        out("b.csv"),
        out("merged.csv"),
    );
    run(&[], &whole);
    run(&["--shard", "0/2"], &a);
    run(&["--shard", "1/2"], &b);
    let o = coarm(&["sweep", "merge", &a, &b, "-o", &merged]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let whole_text = std::fs::read_to_string(&whole).unwrap();
    assert_eq!(whole_text, std::fs::read_to_string(&merged).unwrap());
    // 3 masses × 2 policies, and a header.
    assert_eq!(whole_text.lines().count(), 7);
    // 30 kg at equal shares overloads the PUMA 560's wrist (the scene's own claim).
    let row = whole_text
        .lines()
        .find(|l| l.contains(",30,") && l.contains("equal"))
        .unwrap();
    assert!(
        row.contains("infeasible") && row.contains("joint_5"),
        "{row}"
    );

    let bad = out("bad.csv");
    let o = coarm(&["sweep", scene, "--vary", "object.mass=10..60", "-o", &bad]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.starts_with("--vary object.mass=10..60: expected"),
        "{err}"
    );
    assert!(!std::path::Path::new(&bad).exists());
}

/// `coarm limits --json` of a scene file: its scene-ξ heaviest mass and fastest duration.
fn limits_of(scene: &std::path::Path) -> (Option<f64>, Option<f64>) {
    let o = coarm(&["limits", scene.to_str().unwrap(), "--json"]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    (
        v["scene_xi"]["payload"]["mass"].as_f64(),
        v["scene_xi"]["uniform"]["duration"].as_f64(),
    )
}

#[test]
fn limits_columns_are_those_of_coarm_limits_on_each_varied_scene() {
    let dir = tempfile::tempdir().unwrap();
    let scene = variant(
        dir.path(),
        "puma_pair_heavy_box",
        &[("dt = 0.01", "dt = 0.05")],
    );
    let out = dir.path().join("limits.jsonl");
    let sweep = |vary: &str| {
        let o = coarm(&[
            "sweep",
            scene.to_str().unwrap(),
            "--vary",
            vary,
            "-o",
            out.to_str().unwrap(),
            "--limits",
        ]);
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        std::fs::read_to_string(&out)
            .unwrap()
            .lines()
            .map(|l| serde_json::from_str::<serde_json::Value>(l).unwrap())
            .collect::<Vec<_>>()
    };
    // A feasible row, an infeasible one (its heaviest payload below its mass) and an
    // invalid one.
    let rows = sweep("object.mass=10,60,-1");
    assert_eq!(rows.len(), 3);
    for (row, (mass, verdict)) in rows
        .iter()
        .zip([("10.0", "feasible"), ("60.0", "infeasible")])
    {
        assert_eq!(row["verdict"], verdict, "{row}");
        let varied = dir.path().join(format!("mass_{mass}"));
        std::fs::create_dir_all(&varied).unwrap();
        let edited = variant(
            &varied,
            "puma_pair_heavy_box",
            &[
                ("dt = 0.01", "dt = 0.05"),
                ("mass = 30.0", &format!("mass = {mass}")),
            ],
        );
        let (payload, duration) = limits_of(&edited);
        let close = |a: Option<f64>, b: Option<f64>| match (a, b) {
            (Some(a), Some(b)) => (a - b).abs() <= 1e-12 * b.abs(),
            (a, b) => a == b,
        };
        let (got_payload, got_duration) = (row["payload_kg"].as_f64(), row["duration_s"].as_f64());
        // Both rows have a heaviest payload; a fastest duration only where some speed is
        // feasible (at 60 kg no uniform timing is: `limits` says so, and so must the row).
        assert!(payload.is_some(), "{mass} kg has a payload limit");
        assert_eq!(
            duration.is_some(),
            verdict == "feasible",
            "{mass} kg: {duration:?}"
        );
        assert!(close(got_payload, payload), "{row} vs limits {payload:?}");
        assert!(
            close(got_duration, duration),
            "{row} vs limits {duration:?}"
        );
    }
    let heaviest = rows[1]["payload_kg"].as_f64().unwrap();
    assert!(heaviest > 10.0 && heaviest < 60.0, "{heaviest}");
    assert_eq!(rows[2]["verdict"], "invalid");
    assert!(rows[2]["payload_kg"].is_null() && rows[2]["duration_s"].is_null());
    // An arm moved out of reach: unreachable, and no limits either.
    let rows = sweep("arm.puma560.base.xyz[0]=-3");
    assert_eq!(rows[0]["verdict"], "unreachable", "{}", rows[0]);
    assert!(rows[0]["payload_kg"].is_null() && rows[0]["duration_s"].is_null());
    // Without --limits the columns are not there.
    let o = coarm(&[
        "sweep",
        scene.to_str().unwrap(),
        "--vary",
        "object.mass=10",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0));
    assert!(
        !std::fs::read_to_string(&out)
            .unwrap()
            .contains("payload_kg")
    );
}
