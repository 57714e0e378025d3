//! `coarm internal RUN.mcap --scene SCENE` through the binary, on recordings written by
//! Python's `mcap` and `mcap-ros2-support` (scripts/make_recordings.py), not by coarm.
//! Expected numbers are the script's own (its `SQUEEZE`, its slip), read from it.

mod common;

use foxglove::messages::{Timestamp, Vector3};
use prost::Message as _;
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::Path;
use std::process::Output;

/// A fixture under tests/data/recordings.
fn data(name: &str) -> String {
    format!("{}/tests/data/recordings/{name}", common::ROOT)
}

/// A number the fixture script states, from its line `<prefix><number>…` (Python's `_`
/// digit separators dropped).
fn script_number<T: std::str::FromStr<Err: std::fmt::Debug>>(prefix: &str) -> T {
    let script =
        std::fs::read_to_string(format!("{}/scripts/make_recordings.py", common::ROOT)).unwrap();
    let line = script
        .lines()
        .map(str::trim)
        .find_map(|l| l.strip_prefix(prefix))
        .unwrap_or_else(|| panic!("no {prefix:?} in the script"));
    let end = line
        .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == '_'))
        .unwrap_or(line.len());
    line[..end].replace('_', "").parse().unwrap()
}

fn internal(args: &[&str]) -> Output {
    common::coarm(&[&["internal"], args].concat())
}

/// Exit 2, nothing on stdout; the message on stderr.
fn refused(out: &Output) -> String {
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    assert!(out.stdout.is_empty(), "{out:?}");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The summary of one definition in `--json`.
fn definition<'a>(report: &'a Value, name: &str) -> &'a Value {
    common::named(&report["definitions"], name)
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("{v} is not a number"))
}

#[test]
fn a_carry_recorded_from_the_virtual_stick_has_no_eq9_internal_force() {
    let report = common::json_ok(&internal(&[
        &data("stick_carry.mcap"),
        "--scene",
        &data("two_arm.toml"),
        "--json",
    ]));
    // 500 Hz for 2 s on both topics.
    assert_eq!(report["samples"], 1001);
    let eq9 = definition(&report, "eq9");
    assert!(num(&eq9["force"]["max"]) < 1e-9, "{eq9}");
    assert!(num(&eq9["moment"]["max"]) < 1e-9, "{eq9}");
    for arm in report["arms"].as_array().unwrap() {
        assert!(num(&arm["deviation_force"]["max"]) < 1e-9, "{arm}");
    }
}

#[test]
fn the_squeeze_recording_gives_back_the_scripts_squeeze() {
    let squeeze: f64 = script_number("SQUEEZE = ");
    let out = internal(&[&data("squeeze.mcap"), "--scene", &data("two_arm.toml")]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text
        .lines()
        .find(|l| l.trim_start().starts_with("eq9:"))
        .unwrap_or_else(|| panic!("no eq9 line in:\n{text}"));
    // Both arms push SQUEEZE N towards each other: ½ (S + S) = S at every tick.
    assert!(
        line.contains(&format!("max |F_in| = {squeeze:.4} N"))
            && line.contains(&format!("RMS {squeeze:.4} N;")),
        "{line}"
    );
    let report = common::json_ok(&internal(&[
        &data("squeeze.mcap"),
        "--scene",
        &data("two_arm.toml"),
        "--json",
    ]));
    let eq9 = definition(&report, "eq9");
    assert!((num(&eq9["force"]["max"]) - squeeze).abs() < 1e-9, "{eq9}");
    assert!((num(&eq9["force"]["rms"]) - squeeze).abs() < 1e-9, "{eq9}");
    assert!(num(&eq9["moment"]["max"]) < 1e-9, "{eq9}");
    assert!(definition(&report, "virtual_linkage")["largest_squeeze"].is_object());
    assert!(definition(&report, "erhart_hirche")["largest_squeeze"].is_null());
}

/// `InternalLoad` of `/internal_force/<definition>` (field numbers in declaration order).
#[derive(Clone, PartialEq, prost::Message)]
struct InternalLoad {
    #[prost(message, optional, tag = "1")]
    timestamp: Option<Timestamp>,
    #[prost(string, tag = "2")]
    definition: String,
    #[prost(double, tag = "3")]
    force: f64,
    #[prost(double, tag = "4")]
    moment: f64,
    #[prost(double, tag = "5")]
    largest_squeeze: f64,
    #[prost(message, repeated, tag = "6")]
    arm_force: Vec<Vector3>,
    #[prost(message, repeated, tag = "7")]
    arm_moment: Vec<Vector3>,
}

/// Every message of an MCAP file: topic → [(log time, payload)].
fn messages(path: &Path) -> BTreeMap<String, Vec<(u64, Vec<u8>)>> {
    let bytes = std::fs::read(path).unwrap();
    let mut out: BTreeMap<String, Vec<(u64, Vec<u8>)>> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        out.entry(m.channel.topic.clone())
            .or_default()
            .push((m.log_time, m.data.into_owned()));
    }
    out
}

/// `coarm internal RECORDING --scene two_arm.toml --mcap OUT`, then OUT read back.
fn analysed(dir: &Path, recording: &str) -> BTreeMap<String, Vec<(u64, Vec<u8>)>> {
    let out = dir.join(recording);
    let run = internal(&[
        &data(recording),
        "--scene",
        &data("two_arm.toml"),
        "--mcap",
        &out.display().to_string(),
    ]);
    assert_eq!(
        run.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    messages(&out)
}

fn loads(channels: &BTreeMap<String, Vec<(u64, Vec<u8>)>>, topic: &str) -> Vec<InternalLoad> {
    channels[topic]
        .iter()
        .map(|(_, b)| InternalLoad::decode(&b[..]).unwrap())
        .collect()
}

fn v(x: &Vector3) -> nalgebra::Vector3<f64> {
    nalgebra::Vector3::new(x.x, x.y, x.z)
}

#[test]
fn every_definition_sees_the_squeeze_added_on_top_of_the_stick_carry() {
    // squeeze.mcap is stick_carry.mcap plus a self-balanced wrench s (±S along the bar,
    // no moments): s lies in the null space of the grasp map, where each definition's
    // internal part is the identity (I − G*G s = s; the linkage's h − w^VL(G h)). So per
    // tick and arm, internal(squeeze) − internal(stick) = s, and the linkage's pair
    // squeeze s_ij = ½ (f_i − f_j)·e_ij, linear in h, grows by exactly S (the channel
    // carries its magnitude).
    let squeeze: f64 = script_number("SQUEEZE = ");
    let dir = tempfile::tempdir().unwrap();
    let stick = analysed(dir.path(), "stick_carry.mcap");
    let squeezed = analysed(dir.path(), "squeeze.mcap");
    for topic in [
        "/internal_force/virtual_linkage",
        "/internal_force/erhart_hirche",
    ] {
        let (a, b) = (loads(&stick, topic), loads(&squeezed, topic));
        assert_eq!((a.len(), b.len()), (1001, 1001), "{topic}");
        for (k, (a, b)) in a.iter().zip(&b).enumerate() {
            let d: Vec<_> = (0..2)
                .map(|i| {
                    (
                        v(&b.arm_force[i]) - v(&a.arm_force[i]),
                        v(&b.arm_moment[i]) - v(&a.arm_moment[i]),
                    )
                })
                .collect();
            let at = format!("{topic}, tick {k}: {d:?}");
            assert!((d[0].0.norm() - squeeze).abs() < 1e-9, "{at}");
            assert!((d[0].0 + d[1].0).norm() < 1e-9, "{at}");
            // The bar turns about world z only: the squeeze stays horizontal.
            assert!(d[0].0.z.abs() < 1e-9, "{at}");
            assert!(d[0].1.norm() < 1e-9 && d[1].1.norm() < 1e-9, "{at}");
            if topic.ends_with("virtual_linkage") {
                // The squeeze pushes grasp 0 towards grasp 1: along e_01. The pair's
                // signed squeeze of the stick carry, ½ (f_0 − f_1)·e_01, grows by S.
                let e = d[0].0 / d[0].0.norm();
                let s = 0.5 * (v(&a.arm_force[0]) - v(&a.arm_force[1])).dot(&e);
                assert!((a.largest_squeeze - s.abs()).abs() < 1e-9, "{at}: {s}");
                let grown = (s + squeeze).abs();
                assert!((b.largest_squeeze - grown).abs() < 1e-9, "{at}: {s}");
            } else {
                assert!(a.largest_squeeze.is_nan() && b.largest_squeeze.is_nan());
            }
        }
    }
}

#[test]
fn mcap_output_has_the_listed_channels_on_the_recordings_timestamps() {
    let dir = tempfile::tempdir().unwrap();
    let out = analysed(dir.path(), "squeeze.mcap");
    let topics: Vec<&str> = out.keys().map(String::as_str).collect();
    assert_eq!(
        topics,
        [
            "/internal_force",
            "/internal_force/erhart_hirche",
            "/internal_force/virtual_linkage",
            "/left/deviation",
            "/left/wrench_object",
            "/right/deviation",
            "/right/wrench_object",
        ]
    );
    // The clock is the union of the wrench topics' stamps; here both topics share them,
    // so every channel carries exactly the recording's /left/ft log times.
    let recording = messages(Path::new(&data("squeeze.mcap")));
    let stamps: Vec<u64> = recording["/left/ft"].iter().map(|(t, _)| *t).collect();
    assert_eq!(stamps.len(), 1001);
    for (topic, messages) in &out {
        let times: Vec<u64> = messages.iter().map(|(t, _)| *t).collect();
        assert_eq!(times, stamps, "{topic}");
    }
    // --definitions chooses the channels.
    let path = dir.path().join("eq9_only.mcap");
    let run = internal(&[
        &data("squeeze.mcap"),
        "--scene",
        &data("two_arm.toml"),
        "--definitions",
        "eq9",
        "--mcap",
        &path.display().to_string(),
    ]);
    assert_eq!(run.status.code(), Some(0));
    let only = messages(&path);
    assert!(only.contains_key("/internal_force"));
    assert!(!only.keys().any(|t| t.starts_with("/internal_force/")));
}

#[test]
fn an_arm_reading_the_scripts_slip_shows_half_of_it_as_the_spread() {
    // The right gantry's x reads the script's slip too far; the mean of two arms' object
    // poses lies half-way, so each arm is slip / 2 from it (the bar only translates by it).
    let slip: f64 = script_number("write(\"gantry_slip.mcap\", gantry_carry(slip=");
    let report = common::json_ok(&internal(&[
        &data("gantry_slip.mcap"),
        "--scene",
        &data("gantry_pair.toml"),
        "--motion",
        "kinematics",
        "--json",
    ]));
    let distance = &report["spread"][0];
    // Savitzky–Golay and interpolation do not touch positions by more than rounding.
    assert!(
        (num(&distance["max"]) - slip / 2.0).abs() < 1.5e-6,
        "{distance}"
    );
    assert!(
        (num(&distance["rms"]) - slip / 2.0).abs() < 1.5e-6,
        "{distance}"
    );
    assert!(num(&report["spread"][1]["max"]) < 1e-9);
}

#[test]
fn a_nan_exits_2_naming_its_topic_and_log_time() {
    let e = refused(&internal(&[
        &data("bad_nan.mcap"),
        "--scene",
        &data("two_arm.toml"),
    ]));
    // The script writes the NaN into /left/ft at t = 1.0 s after its EPOCH.
    let epoch: u64 = script_number("EPOCH = ");
    let at = epoch + 1_000_000_000;
    assert!(e.contains("bad_nan.mcap"), "{e}");
    assert!(e.contains("topic /left/ft"), "{e}");
    assert!(e.contains(&format!("log time {at} ns")), "{e}");
    assert!(e.contains("NaN"), "{e}");
}

#[test]
fn a_topic_of_another_type_exits_2_naming_it() {
    let e = refused(&internal(&[
        &data("bad_type.mcap"),
        "--scene",
        &data("two_arm.toml"),
    ]));
    assert!(e.contains("topic /right/ft"), "{e}");
    assert!(e.contains("geometry_msgs/msg/WrenchStamped"), "{e}");
    assert!(e.contains("geometry_msgs/msg/PoseStamped"), "{e}");
}

#[test]
fn a_joint_not_in_the_urdf_exits_2_naming_it_the_topic_and_log_time() {
    let e = refused(&internal(&[
        &data("bad_joint.mcap"),
        "--scene",
        &data("two_arm.toml"),
        "--motion",
        "kinematics",
    ]));
    let epoch: u64 = script_number("EPOCH = ");
    assert!(e.contains("topic /left/joint_states"), "{e}");
    assert!(e.contains(&format!("log time {epoch} ns")), "{e}");
    assert!(e.contains("\"elbow\""), "{e}");
    assert!(e.contains("puma560.urdf"), "{e}");
}

#[test]
fn a_missing_topic_exits_2_listing_those_present() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(data("two_arm.toml"))
        .unwrap()
        .replace("\"../../../robots/", &format!("\"{}/robots/", common::ROOT))
        .replace(
            "ft = { topic = \"/right/ft\" }",
            "ft = { topic = \"/right/wrench\" }",
        );
    let scene = dir.path().join("renamed.toml");
    std::fs::write(&scene, text).unwrap();
    let e = refused(&internal(&[
        &data("stick_carry.mcap"),
        "--scene",
        &scene.display().to_string(),
    ]));
    assert!(e.contains("topic /right/wrench"), "{e}");
    assert!(
        e.contains("/right/ft (geometry_msgs/msg/WrenchStamped)"),
        "{e}"
    );
}

#[test]
fn a_damaged_recording_exits_2_saying_how_far_it_got() {
    let bytes = std::fs::read(data("stick_carry.mcap")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let cut = dir.path().join("cut.mcap");
    std::fs::write(&cut, &bytes[..bytes.len() * 2 / 3]).unwrap();
    let mut flipped = bytes.clone();
    // A byte inside the first chunk's records: its CRC no longer matches.
    flipped[400] ^= 0x5a;
    let crc = dir.path().join("crc.mcap");
    std::fs::write(&crc, flipped).unwrap();
    for path in [cut, crc] {
        let e = refused(&internal(&[
            &path.display().to_string(),
            "--scene",
            &data("two_arm.toml"),
        ]));
        assert!(e.contains(&path.display().to_string()), "{e}");
        assert!(e.contains("damaged MCAP after"), "{e}");
    }
}

#[test]
fn the_two_forms_are_told_apart_and_a_wrong_combination_exits_2() {
    let scene = data("two_arm.toml");
    let run = data("squeeze.mcap");
    // Neither --measured nor --scene.
    let e = refused(&internal(&[&scene]));
    assert!(e.contains("--measured") && e.contains("--scene"), "{e}");
    // Both.
    let e = refused(&internal(&[&run, "--scene", &scene, "--measured", "x.csv"]));
    assert!(e.contains("cannot be used with"), "{e}");
    // A recording's option with the CSV form.
    let e = refused(&internal(&[&scene, "--measured", "x.csv", "--rate", "100"]));
    assert!(e.contains("--rate"), "{e}");
    // The scene where the recording belongs, and a recording where the scene belongs.
    let e = refused(&internal(&[&scene, "--scene", &scene]));
    assert!(
        e.contains("with --scene the positional is the recording"),
        "{e}"
    );
    let e = refused(&internal(&[&run, "--measured", "x.csv"]));
    assert!(
        e.contains("with --measured the positional is the scene"),
        "{e}"
    );
}
