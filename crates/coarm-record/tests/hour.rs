//! One timed hour of a recorded carry (three wrist sensors and three joint-state topics
//! at 1 kHz: 21.6 million messages), generated here and analysed in one pass. Run in
//! release, by hand: `cargo test --release -p coarm-record --test hour -- --ignored --nocapture`
//! (`COARM_HOUR_SECONDS` for a shorter run; `COARM_HOUR_KEEP=1` keeps the scene and the
//! recording, for timing `coarm internal` on them under `/usr/bin/time -v`).

use coarm_record::carry::MotionSource;
use coarm_record::internal::{
    Definition, InternalDefinition, InternalOptions, VirtualStickInternal, analyse_internal,
};
use coarm_record::pipeline::PassOptions;
use std::time::Instant;

#[path = "../benches/synth.rs"]
mod synth;

/// Peak resident memory of this process (kB).
fn peak_rss_kb() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .unwrap_or(0)
}

/// CPU time of this process so far (user + system, s; clock ticks of 10 ms).
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let after = stat.rsplit_once(')').map_or("", |(_, rest)| rest);
    let fields: Vec<&str> = after.split_whitespace().collect();
    let ticks = |i: usize| {
        fields
            .get(i)
            .and_then(|f| f.parse::<f64>().ok())
            .unwrap_or(0.0)
    };
    (ticks(11) + ticks(12)) / 100.0
}

#[test]
#[ignore = "an hour of 1 kHz topics: several GB of disk and a minute or more"]
fn an_hour_of_three_arms_at_one_kilohertz() {
    let seconds: f64 = std::env::var("COARM_HOUR_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(3600.0);
    let dir =
        tempfile::tempdir_in(std::env::var("COARM_HOUR_DIR").unwrap_or("/tmp".into())).unwrap();
    let scene_path = synth::write_scene(dir.path(), seconds);
    let recording = dir.path().join("hour.mcap");
    let start = Instant::now();
    let messages = synth::write_recording(&recording, seconds, 1000);
    let bytes = std::fs::metadata(&recording).unwrap().len();
    println!(
        "generated {messages} messages, {:.1} MB, in {:.1} s",
        bytes as f64 / 1e6,
        start.elapsed().as_secs_f64()
    );
    let rss_before = peak_rss_kb();
    let scene = coarm_scene::Scene::load(&scene_path).unwrap();
    let options = InternalOptions {
        pass: PassOptions::default(),
        motion: MotionSource::Kinematics,
    };
    // What `coarm internal` computes by default: all three definitions.
    let mut definitions: Vec<Box<dyn InternalDefinition>> = Definition::ALL
        .iter()
        .map(|d| d.build(scene.arms.len()))
        .collect();
    let start = Instant::now();
    let cpu = cpu_seconds();
    let report = analyse_internal(
        &recording,
        &scene,
        &options,
        &mut definitions,
        |_, _| Ok(()),
    )
    .unwrap();
    let elapsed = start.elapsed().as_secs_f64();
    let cpu = cpu_seconds() - cpu;
    println!(
        "internal (kinematics): {} ticks from {messages} messages in {elapsed:.1} s wall, {cpu:.1} s CPU ({:.2} M messages per CPU second); peak RSS {} kB before, {} kB after",
        report.samples,
        messages as f64 / cpu.max(1e-9) / 1e6,
        rss_before,
        peak_rss_kb()
    );
    assert!(report.samples as f64 > 0.99 * seconds * 1000.0);
    if std::env::var_os("COARM_HOUR_KEEP").is_some() {
        println!("kept {} and {}", scene_path.display(), recording.display());
        let _ = dir.keep();
    }
}

/// An analysis that fails at its first tick returns that error at once, with the
/// reading thread stopped (it would block on a full channel otherwise): 30 000 messages
/// are more than the channel holds.
#[test]
fn an_error_in_the_analysis_stops_the_reading() {
    let dir = tempfile::tempdir().unwrap();
    let scene_path = synth::write_scene(dir.path(), 5.0);
    let recording = dir.path().join("short.mcap");
    synth::write_recording(&recording, 5.0, 1000);
    let scene = coarm_scene::Scene::load(&scene_path).unwrap();
    let options = InternalOptions {
        pass: PassOptions::default(),
        motion: MotionSource::Trajectory,
    };
    let mut definitions: Vec<Box<dyn InternalDefinition>> =
        vec![Box::new(VirtualStickInternal::default())];
    let mut calls = 0;
    let result = analyse_internal(&recording, &scene, &options, &mut definitions, |_, _| {
        calls += 1;
        Err(coarm_record::RecordError::Scene("stop here".into()))
    });
    assert_eq!(calls, 1);
    assert!(matches!(result, Err(coarm_record::RecordError::Scene(s)) if s == "stop here"));
}
