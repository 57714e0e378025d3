//! `coarm sweep` end to end through its library entry point (`cli::run` with parsed
//! arguments): row sets, verdicts against a direct check, threads, shards, resume, and
//! every kind of bad input.

use clap::Parser;
use coarm_carry::check::check;
use coarm_scene::Scene;
use coarm_sweep::SweepError;
use coarm_sweep::cli;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

#[derive(Parser)]
struct Cli {
    #[command(flatten)]
    args: cli::Args,
}

fn sweep(args: &[&str]) -> Result<ExitCode, SweepError> {
    let cli = Cli::try_parse_from(std::iter::once("sweep").chain(args.iter().copied()))
        .unwrap_or_else(|e| panic!("{args:?}: {e}"));
    cli::run(cli.args)
}

fn shipped(name: &str) -> String {
    format!("{ROOT}/scenes/{name}.toml")
}

/// The PUMA pair scene sampled every 0.05 s (a faster check), URDF paths absolute;
/// `edits` replace text once each.
fn scene_text(edits: &[(&str, &str)]) -> String {
    let mut text = std::fs::read_to_string(shipped("puma_pair_heavy_box")).unwrap();
    text = text.replace("\"../robots/", &format!("\"{ROOT}/robots/"));
    for (from, to) in [("dt = 0.01", "dt = 0.05")].iter().chain(edits) {
        assert!(text.contains(from), "the scene lacks {from:?}");
        text = text.replacen(from, to, 1);
    }
    text
}

fn write_scene(dir: &Path, edits: &[(&str, &str)]) -> PathBuf {
    let path = dir.join("pair.toml");
    std::fs::write(&path, scene_text(edits)).unwrap();
    path
}

/// A temporary folder holding the PUMA pair scene.
fn pair_scene() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path(), &[]);
    (dir, scene)
}

fn lines(path: &Path) -> Vec<String> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(str::to_string)
        .collect()
}

fn csv_rows(path: &Path) -> Vec<Vec<String>> {
    let mut reader = csv::Reader::from_path(path).unwrap();
    reader
        .records()
        .map(|r| r.unwrap().iter().map(str::to_string).collect())
        .collect()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn a_grid_is_every_combination_first_key_slowest() {
    let (dir, scene) = pair_scene();
    let out = dir.path().join("grid.csv");
    let code = sweep(&[
        s(&scene),
        "--vary",
        "object.mass=10..30:3",
        "--vary",
        "xi=equal,max-margin",
        "-o",
        s(&out),
    ])
    .unwrap();
    assert_eq!(code, ExitCode::SUCCESS);
    let rows = csv_rows(&out);
    let grid: Vec<(&str, &str, &str)> = rows
        .iter()
        .map(|r| (r[0].as_str(), r[1].as_str(), r[2].as_str()))
        .collect();
    assert_eq!(
        grid,
        [
            ("0", "10", "equal"),
            ("1", "10", "max-margin"),
            ("2", "20", "equal"),
            ("3", "20", "max-margin"),
            ("4", "30", "equal"),
            ("5", "30", "max-margin"),
        ]
    );
    // The shipped scene's own claim (README, tests/check.rs): at 30 kg equal shares put
    // the PUMA 560's wrist over its 20.1 N·m; max-margin shares keep every joint inside.
    let verdicts: Vec<&str> = rows.iter().map(|r| r[3].as_str()).collect();
    assert_eq!(
        verdicts,
        [
            "feasible",
            "feasible",
            "feasible",
            "feasible",
            "infeasible",
            "feasible"
        ]
    );
    assert_eq!(
        (rows[4][5].as_str(), rows[4][6].as_str()),
        ("puma560", "joint_5")
    );
    assert!(
        rows[4][9].contains("puma560 joint_5: |τ|"),
        "{}",
        rows[4][9]
    );
    assert_eq!(rows[0][8], "0.5;0.5");
    for r in &rows {
        let u: f64 = r[4].parse().unwrap();
        assert_eq!(u > 1.0, r[3] == "infeasible", "{r:?}");
    }
}

/// What `coarm check` concludes for a scene text: peak utilisation and shares, through
/// coarm-carry directly (robots loaded from their URDFs, no sweep code).
fn direct_check(text: &str, path: &Path) -> (f64, Vec<f64>) {
    let scene = Scene::from_toml(text, path).unwrap();
    let rigs = coarm_carry::rigs(&scene).unwrap();
    let xi = coarm_carry::xi::shares(&scene, &rigs).unwrap().xi;
    let packages = coarm_robot::PackagePath::with_environment(&[]);
    let report = check(&scene, &rigs, &xi, scene.dt, &packages, |_, _| {}).unwrap();
    let peak = report
        .arms
        .iter()
        .flat_map(|a| a.joints.iter().filter_map(|j| j.utilisation()))
        .fold(0.0, f64::max);
    (peak, xi)
}

#[test]
fn a_row_is_the_check_of_the_scene_with_its_values_written_in() {
    // Row values set by the sweep's TOML edit (and its robots reused, re-based) against
    // the same scene edited as text and loaded afresh.
    let (dir, scene) = pair_scene();
    let out = dir.path().join("rows.jsonl");
    sweep(&[
        s(&scene),
        "--vary",
        "arm.puma560.base.xyz[2]=-0.36,-0.33",
        "--vary",
        "arm.puma760.grasp.L[2]=0.24",
        "--vary",
        "object.mass=25",
        "-o",
        s(&out),
    ])
    .unwrap();
    let rows: Vec<serde_json::Value> = lines(&out)
        .iter()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(rows.len(), 2);
    for (row, z) in rows.iter().zip(["-0.36", "-0.33"]) {
        let text = scene_text(&[
            (
                "xyz = [-0.75, 0.0, -0.35]",
                &format!("xyz = [-0.75, 0.0, {z}]"),
            ),
            ("grasp.L = [0.15, 0.0, 0.25]", "grasp.L = [0.15, 0.0, 0.24]"),
            ("mass = 30.0", "mass = 25.0"),
        ]);
        let (peak, xi) = direct_check(&text, &scene);
        assert_eq!(row["verdict"], "feasible", "{row}");
        assert_eq!(row["peak_utilisation"].as_f64().unwrap(), peak, "{row}");
        let used: Vec<f64> = row["xi_used"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert_eq!(used, xi);
    }
    assert_ne!(rows[0]["peak_utilisation"], rows[1]["peak_utilisation"]);
}

#[test]
fn urdf_paths_resolve_against_the_scene_folder() {
    // The shipped scene names its robots relative to scenes/.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("wang.csv");
    sweep(&[
        &shipped("wang1997_board"),
        "--vary",
        "object.mass=4.6",
        "--dt",
        "0.4",
        "-o",
        s(&out),
    ])
    .unwrap();
    let rows = csv_rows(&out);
    assert_eq!(rows.len(), 1);
    assert_eq!(rows[0][2], "feasible", "{:?}", rows[0]);
    assert_eq!(rows[0][7], "0.2;0.5;0.3");
}

#[test]
fn the_output_is_the_same_whatever_the_number_of_threads() {
    let (dir, scene) = pair_scene();
    for ext in ["csv", "jsonl"] {
        let mut outputs = Vec::new();
        for jobs in ["1", "2", "3"] {
            let out = dir.path().join(format!("j{jobs}.{ext}"));
            sweep(&[
                s(&scene),
                "--vary",
                "object.mass=uniform(20,40)",
                "--samples",
                "7",
                "--vary",
                "arm.puma760.xi=0.5",
                "--jobs",
                jobs,
                "-o",
                s(&out),
            ])
            .unwrap();
            outputs.push(std::fs::read(&out).unwrap());
        }
        assert!(outputs.iter().all(|o| *o == outputs[0]), "{ext}");
        assert_eq!(
            String::from_utf8_lossy(&outputs[0]).lines().count(),
            if ext == "csv" { 8 } else { 7 }
        );
    }
}

#[test]
fn shards_merge_into_the_single_machine_file_byte_for_byte() {
    let (dir, scene) = pair_scene();
    let vary = [
        "--vary",
        "object.mass=15..35:5",
        "--vary",
        "xi=equal,[0.3, 0.7]",
    ];
    for ext in ["csv", "jsonl"] {
        let single = dir.path().join(format!("single.{ext}"));
        let mut args: Vec<&str> = vec![s(&scene)];
        args.extend(vary);
        sweep(&[&args[..], &["-o", s(&single)]].concat()).unwrap();
        let mut parts = Vec::new();
        for i in 0..3 {
            let part = dir.path().join(format!("part{i}.{ext}"));
            let shard = format!("{i}/3");
            sweep(&[&args[..], &["--shard", &shard, "-o", s(&part)]].concat()).unwrap();
            // Shard i holds rows i, i + 3, …
            let indices: Vec<u64> = lines(&part)
                .iter()
                .filter(|l| !l.starts_with("row,"))
                .map(|l| {
                    coarm_sweep::output::Format::of(&part)
                        .unwrap()
                        .index(l)
                        .unwrap()
                })
                .collect();
            assert_eq!(
                indices,
                (i..10).step_by(3).collect::<Vec<u64>>(),
                "{ext} shard {i}"
            );
            parts.push(part);
        }
        let all = dir.path().join(format!("all.{ext}"));
        let inputs = [s(&parts[2]), s(&parts[0]), s(&parts[1])];
        sweep(&[&["merge"][..], &inputs, &["-o", s(&all)]].concat()).unwrap();
        assert_eq!(
            std::fs::read(&all).unwrap(),
            std::fs::read(&single).unwrap(),
            "{ext}"
        );

        // A missing shard, and an unfinished one, are refused.
        let e = sweep(&["merge", s(&parts[0]), s(&parts[2]), "-o", s(&all)]).unwrap_err();
        assert!(
            e.to_string().contains("row 1 is in none of the inputs"),
            "{e}"
        );
        let text = std::fs::read_to_string(&parts[1]).unwrap();
        let cut = dir.path().join(format!("cut.{ext}"));
        std::fs::write(&cut, &text[..text.len() - 5]).unwrap();
        let e = sweep(&["merge", s(&parts[0]), s(&cut), s(&parts[2]), "-o", s(&all)]).unwrap_err();
        assert!(e.to_string().contains("cut short"), "{e}");
    }
}

#[test]
fn a_cut_output_resumes_into_the_complete_file() {
    let (dir, scene) = pair_scene();
    for ext in ["csv", "jsonl"] {
        let out = dir.path().join(format!("full.{ext}"));
        let args = |out: &Path, resume: bool| {
            let mut a = vec![
                s(&scene).to_string(),
                "--vary".into(),
                "object.mass=normal(30,3)".into(),
                "--samples".into(),
                "6".into(),
                "--seed".into(),
                "11".into(),
                "--latin".into(),
                "--shard".into(),
                "1/2".into(),
                "-o".into(),
                s(out).to_string(),
            ];
            if resume {
                a.push("--resume".into());
            }
            a
        };
        let run = |a: Vec<String>| sweep(&a.iter().map(String::as_str).collect::<Vec<_>>());
        run(args(&out, false)).unwrap();
        let full = std::fs::read_to_string(&out).unwrap();
        let first_row = full.find('\n').unwrap() + 1;
        let second_row = first_row + full[first_row..].find('\n').unwrap() + 1;
        // Cut inside a row, at a row's end, inside the header, and nothing at all.
        for cut in [second_row + 7, second_row, 5, 0, full.len()] {
            let part = dir.path().join(format!("part.{ext}"));
            std::fs::write(&part, &full[..cut]).unwrap();
            run(args(&part, true)).unwrap();
            assert_eq!(
                std::fs::read_to_string(&part).unwrap(),
                full,
                "{ext}, cut at {cut}"
            );
        }
        // Rows of another sweep are not resumed.
        let other = dir.path().join(format!("other.{ext}"));
        std::fs::write(&other, &full[..second_row]).unwrap();
        let mut a = args(&other, true);
        a[6] = "12".into();
        let e = run(a).unwrap_err();
        assert!(e.to_string().contains("--resume: line"), "{e}");
    }
}

#[test]
fn a_bad_spec_stops_before_any_work() {
    let (dir, scene) = pair_scene();
    let out = dir.path().join("never.csv");
    let cases: &[&[&str]] = &[
        &["--vary", "object.mass"],
        &["--vary", "=10"],
        &["--vary", "object.mass="],
        &["--vary", "object.mass=10..60"],
        &["--vary", "object.mass=10..60:0"],
        &["--vary", "object.mass=ten..60:3"],
        &["--vary", "object.mass=normal(4.6)"],
        &["--vary", "object.mass=normal(4.6,-0.2)"],
        &["--vary", "object.mass=uniform(0.02,-0.02)"],
        &["--vary", "object.mass=1,,2"],
        &["--vary", "object..mass=1"],
        &["--vary", "object.mass[x]=1"],
        &["--vary", "object.mass=normal(4.6,0.2)"],
        &["--vary", "object.mass=1,2", "--samples", "3"],
        &["--vary", "object.mass=1,2", "--latin"],
        &["--vary", "object.mass=1", "--vary", "object.mass=2"],
        &["--vary", "object.mass=1", "--shard", "2/2"],
        &["--vary", "object.mass=1", "--shard", "auto"],
        &["--vary", "object.mass=1", "--jobs", "0"],
        &["--vary", "object.mass=1", "--dt=-1"],
    ];
    for case in cases {
        let e = sweep(&[&[s(&scene), "-o", s(&out)][..], case].concat());
        let e = e.expect_err(&format!("{case:?} was accepted"));
        assert!(!out.exists(), "{case:?} wrote rows");
        let message = e.to_string();
        assert!(message.starts_with("--"), "{case:?}: {message}");
    }
    let e = sweep(&[
        s(&scene),
        "--vary",
        "object.mass=1",
        "-o",
        s(&dir.path().join("x.parquet")),
    ])
    .unwrap_err();
    assert!(
        e.to_string()
            .contains("expected a file name ending in .csv or .jsonl"),
        "{e}"
    );
}

#[test]
fn missing_keys_and_invalid_values_are_rows_with_located_messages() {
    let (dir, scene) = pair_scene();
    let file = scene.display().to_string();
    let row = |vary: &str| {
        let out = dir.path().join("one.csv");
        sweep(&[s(&scene), "--vary", vary, "-o", s(&out)]).unwrap();
        let rows = csv_rows(&out);
        assert_eq!(rows.len(), 1, "{vary}");
        (rows[0][2].clone(), rows[0][8].clone())
    };
    let (verdict, message) = row("arm.nobody.xi=0.5");
    assert_eq!(verdict, "invalid");
    assert!(
        message.starts_with(&format!("{file}:"))
            && message.contains("no entry of arm is named \"nobody\" (names: puma560, puma760)"),
        "{message}"
    );
    let (verdict, message) = row("arm.puma560.grasp.L[3]=0");
    assert_eq!(verdict, "invalid");
    assert!(
        message.contains("arm.puma560.grasp.L has 3 entries, found index 3"),
        "{message}"
    );
    // Line 16 of the scene (after its `#:schema` line): `mass = 30.0`.
    let (verdict, message) = row("object.mass=-1");
    assert_eq!(verdict, "invalid");
    assert!(
        message.starts_with(&format!("{file}:16:")) && message.contains("object.mass"),
        "{message}"
    );
    let (verdict, message) = row("object.mass=heavy");
    assert_eq!(verdict, "invalid");
    assert!(message.starts_with(&format!("{file}:16:")), "{message}");
    // A key the file leaves out is added, and the scene says it cannot be there.
    let (verdict, message) = row("object.mas=1");
    assert_eq!(verdict, "invalid");
    assert!(message.contains("mas"), "{message}");
}

#[test]
fn an_arm_out_of_reach_is_unreachable() {
    let (dir, scene) = pair_scene();
    let out = dir.path().join("reach.csv");
    sweep(&[
        s(&scene),
        "--vary",
        "arm.puma560.base.xyz[0]=-0.75,-3",
        "-o",
        s(&out),
    ])
    .unwrap();
    let rows = csv_rows(&out);
    assert_eq!(rows[0][2], "feasible", "{:?}", rows[0]);
    assert_eq!(rows[1][2], "unreachable", "{:?}", rows[1]);
    assert!(
        rows[1][8].contains("puma560") && rows[1][8].contains("cannot reach"),
        "{}",
        rows[1][8]
    );
}

/// `coarm`'s shape: `sweep` as a subcommand holding these arguments.
#[derive(Parser)]
enum Coarm {
    Sweep(cli::Args),
}

#[test]
fn the_arguments_wire_into_coarm_as_a_subcommand() {
    let Coarm::Sweep(args) =
        Coarm::try_parse_from(["coarm", "sweep", "merge", "a.csv", "b.csv", "-o", "all.csv"])
            .unwrap();
    let Some(cli::Command::Merge(m)) = args.command else {
        panic!("not a merge")
    };
    assert_eq!(m.inputs, [PathBuf::from("a.csv"), PathBuf::from("b.csv")]);
    assert_eq!(m.output, PathBuf::from("all.csv"));
    let Coarm::Sweep(args) = Coarm::try_parse_from([
        "coarm",
        "sweep",
        "s.toml",
        "--vary",
        "object.mass=1,2",
        "--vary",
        "xi=equal",
        "-o",
        "o.csv",
        "--shard",
        "auto",
        "--jobs",
        "2",
    ])
    .unwrap();
    assert!(args.command.is_none());
    assert_eq!(args.scene, Some(PathBuf::from("s.toml")));
    assert_eq!(args.vary, ["object.mass=1,2", "xi=equal"]);
    assert_eq!((args.shard.as_deref(), args.jobs), (Some("auto"), Some(2)));
    // SCENE, --vary and -o are required unless it is `merge`.
    assert!(Coarm::try_parse_from(["coarm", "sweep", "s.toml", "-o", "o.csv"]).is_err());
    assert!(Coarm::try_parse_from(["coarm", "sweep", "--vary", "x=1", "-o", "o.csv"]).is_err());
    assert!(Coarm::try_parse_from(["coarm", "sweep", "merge", "-o", "o.csv"]).is_err());
}
