//! The live stream of a carry (feature `rerun`): into a recording kept in memory, the
//! same entities as the `.rrd` file, one row per sample for every arm.
#![cfg(feature = "rerun")]

use coarm_log::LogOptions;
use coarm_log::live::stream_carry;
use std::collections::BTreeMap;
use std::sync::atomic::AtomicBool;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

#[test]
fn every_sample_reaches_the_stream_with_each_arm_and_the_object() {
    let scene = coarm_scene::Scene::load(std::path::Path::new(&format!(
        "{ROOT}/scenes/wang1997_board.toml"
    )))
    .unwrap();
    let rigs = coarm_carry::rigs(&scene).unwrap();
    let xi = coarm_carry::xi::shares(&scene, &rigs).unwrap().xi;
    let dt = 0.1;
    let (rec, storage) = rerun::RecordingStreamBuilder::new("coarm")
        .memory()
        .unwrap();
    let cancel = AtomicBool::new(false);
    let sent = stream_carry(rec, &scene, &rigs, &xi, dt, &LogOptions::default(), &cancel).unwrap();
    // The trajectory's sample times, counted by coarm-scene.
    let expected = scene.trajectory.sample_times(dt).count() as u64;
    assert_eq!(sent, expected);

    // Rows per entity, over every chunk the recording received.
    let mut rows: BTreeMap<String, usize> = BTreeMap::new();
    for msg in storage.take() {
        if let rerun::log::LogMsg::ArrowMsg(_, chunk) = msg {
            let schema = chunk.batch.schema();
            let path = schema
                .metadata()
                .get("rerun:entity_path")
                .cloned()
                .unwrap_or_default();
            *rows.entry(path).or_default() += chunk.batch.num_rows();
        }
    }
    for arm in &scene.arms {
        for what in ["links", "force", "moment"] {
            let path = format!("/world/{}/{what}", arm.name);
            assert_eq!(
                rows.get(&path).copied(),
                Some(expected as usize),
                "{path} in {rows:?}"
            );
        }
        // The plots: one row per sample, and one static row naming the joints' series.
        for what in ["torque", "utilization"] {
            let path = format!("/{what}/{}", arm.name);
            let found = rows.get(&path).copied();
            assert_eq!(found, Some(expected as usize + 1), "{path} in {rows:?}");
        }
    }
    assert_eq!(
        rows.get("/world/object").copied(),
        Some(expected as usize),
        "{rows:?}"
    );
}
