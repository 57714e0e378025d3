//! The `internal` command form through the library: arguments parsed by clap, the
//! analysis written as MCAP on the recording's own stamps.

use clap::Parser;
use coarm_record::cli::{InternalArgs, run_internal};
use std::collections::BTreeMap;
use std::path::Path;

#[derive(Parser)]
struct Cli {
    #[command(flatten)]
    args: InternalArgs,
}

fn data(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data/recordings")
        .join(name)
        .display()
        .to_string()
}

#[test]
fn internal_writes_its_channels_on_the_recordings_stamps() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("analysis.mcap");
    let cli = Cli::parse_from([
        "internal",
        &data("squeeze.mcap"),
        "--scene",
        &data("two_arm.toml"),
        "--mcap",
        &out.display().to_string(),
    ]);
    let report = run_internal(&cli.args).unwrap();
    assert_eq!(report.samples, 1001);

    let bytes = std::fs::read(&out).unwrap();
    let mut times: BTreeMap<String, Vec<u64>> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        times
            .entry(m.channel.topic.clone())
            .or_default()
            .push(m.log_time);
    }
    let topics: Vec<&str> = times.keys().map(String::as_str).collect();
    assert_eq!(
        topics,
        [
            "/internal_force",
            "/internal_force/erhart_hirche",
            "/internal_force/virtual_linkage",
            "/left/deviation",
            "/left/wrench_object",
            "/right/deviation",
            "/right/wrench_object"
        ]
    );
    // The recording's stamps: 2026-01-01T00:00:00Z + k · 2 ms.
    let epoch = 1_767_225_600_000_000_000u64;
    let expected: Vec<u64> = (0..=1000).map(|k| epoch + k * 2_000_000).collect();
    for (topic, t) in &times {
        assert_eq!(t, &expected, "{topic}");
    }
}

#[test]
fn options_that_do_not_go_together_are_refused() {
    let cli = Cli::parse_from([
        "internal",
        &data("squeeze.mcap"),
        "--scene",
        &data("two_arm.toml"),
        "--pose-topic",
        "/mocap",
    ]);
    let e = run_internal(&cli.args).unwrap_err().to_string();
    assert!(e.contains("--motion topic"), "{e}");
    let cli = Cli::parse_from([
        "internal",
        &data("squeeze.mcap"),
        "--scene",
        &data("two_arm.toml"),
        "--rate=-5",
    ]);
    let e = run_internal(&cli.args).unwrap_err().to_string();
    assert!(e.contains("--rate -5"), "{e}");
}
