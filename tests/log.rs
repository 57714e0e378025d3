//! `coarm log`: the MCAP file read back with the mcap crate (CRCs validated) and checked
//! against `coarm trace` of the same carry; the layout; the failure cases (bad scene,
//! a carry that fails midway, Ctrl-C) leave no file and keep an existing one.

mod common;

use common::{
    FOREARM_MESH_URL, ROOT, coarm, forearm_mesh_package, puma560_with_forearm, scene, variant,
    with_puma560,
};

use foxglove::messages::{FrameTransforms, SceneUpdate, Timestamp, Vector3};
use mcap::sans_io::linear_reader::{LinearReadEvent, LinearReader, LinearReaderOptions};
use nalgebra::{Isometry3, Matrix3, Quaternion, Translation3, UnitQuaternion, Vector3 as V3};
use prost::Message as _;
use serde_json::Value;
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// 2026-01-01T00:00:00Z, the log's epoch, in ns since the Unix epoch.
const EPOCH_NS: u64 = 1_767_225_600 * 1_000_000_000;
const ARMS: [&str; 3] = ["adept1", "puma760", "puma562"];

fn files_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// One message as read back.
struct Msg {
    topic: String,
    log_time: u64,
    publish_time: u64,
    data: Vec<u8>,
}

/// The paper scene's log and trace, made once for every test of this file.
struct Paper {
    dir: PathBuf,
    bytes: Vec<u8>,
    summary: mcap::Summary,
    messages: Vec<Msg>,
    trace: Vec<Value>,
    layout: Value,
}

impl Paper {
    fn on(&self, topic: &str) -> Vec<&Msg> {
        self.messages.iter().filter(|m| m.topic == topic).collect()
    }
}

/// Reads every record with all three CRC checks on (chunks, data section, summary
/// section) and returns the CRCs that were stored, so a test can see they are real.
fn validate_crcs(bytes: &[u8]) -> Result<(Vec<u32>, u32, u32), String> {
    let mut reader = LinearReader::new_with_options(
        LinearReaderOptions::default()
            .with_validate_chunk_crcs(true)
            .with_validate_data_section_crc(true)
            .with_validate_summary_section_crc(true),
    );
    let mut rest = bytes;
    let (mut chunk_crcs, mut data_crc, mut summary_crc) = (Vec::new(), 0, 0);
    while let Some(event) = reader.next_event() {
        match event.map_err(|e| e.to_string())? {
            LinearReadEvent::ReadRequest(n) => {
                let k = std::io::Read::read(&mut rest, reader.insert(n)).unwrap();
                reader.notify_read(k);
            }
            LinearReadEvent::Record { opcode, data } => {
                match mcap::parse_record(opcode, data).map_err(|e| e.to_string())? {
                    mcap::records::Record::DataEnd(d) => data_crc = d.data_section_crc,
                    mcap::records::Record::Footer(f) => summary_crc = f.summary_crc,
                    _ => {}
                }
            }
        }
    }
    // Chunk CRCs, from the (now validated) summary's chunk indexes' chunks.
    let summary = mcap::Summary::read(bytes).unwrap().unwrap();
    for index in &summary.chunk_indexes {
        let start = index.chunk_start_offset as usize;
        let record = &bytes[start + 9..(start + index.chunk_length as usize)];
        // Chunk record body: start u64, end u64, uncompressed size u64, uncompressed crc u32.
        chunk_crcs.push(u32::from_le_bytes(record[24..28].try_into().unwrap()));
    }
    Ok((chunk_crcs, data_crc, summary_crc))
}

fn paper() -> &'static Paper {
    static PAPER: OnceLock<Paper> = OnceLock::new();
    PAPER.get_or_init(|| {
        let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("coarm-log-paper");
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let mcap_path = dir.join("run.mcap");
        let layout_path = dir.join("layout.json");
        let out = coarm(&[
            "log",
            &scene("wang1997_board"),
            "-o",
            mcap_path.to_str().unwrap(),
            "--layout",
            layout_path.to_str().unwrap(),
        ]);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let bytes = std::fs::read(&mcap_path).unwrap();
        let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary");
        let stream = mcap::MessageStream::new_with_options(
            &bytes,
            mcap::read::Options::ValidateChunkCrcs.into(),
        )
        .unwrap();
        let messages = stream
            .map(|m| {
                let m = m.expect("a valid message");
                Msg {
                    topic: m.channel.topic.clone(),
                    log_time: m.log_time,
                    publish_time: m.publish_time,
                    data: m.data.into_owned(),
                }
            })
            .collect();
        let trace = coarm(&["trace", &scene("wang1997_board")]);
        assert!(trace.status.success());
        let trace = String::from_utf8(trace.stdout)
            .unwrap()
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect();
        let layout = serde_json::from_slice(&std::fs::read(&layout_path).unwrap()).unwrap();
        Paper {
            dir,
            bytes,
            summary,
            messages,
            trace,
            layout,
        }
    })
}

fn f64s(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// Equal to the last bits: the trace's JSON is parsed back to within an ulp or two.
fn close(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| x == y || (x - y).abs() <= 8.0 * f64::EPSILON * x.abs().max(y.abs()))
}

fn matrix(v: &Value) -> Matrix3<f64> {
    let rows: Vec<Vec<f64>> = v.as_array().unwrap().iter().map(f64s).collect();
    Matrix3::from_fn(|i, j| rows[i][j])
}

fn nanos(t: &Timestamp) -> u64 {
    t.sec() as u64 * 1_000_000_000 + t.nsec() as u64
}

#[test]
fn the_log_has_its_channels_with_schemas_and_one_message_per_sample_with_valid_crcs() {
    let p = paper();
    let n = p.trace.len() as u64;
    assert_eq!(n, 321, "0 .. 3.2 s every 10 ms");
    let (chunks, data_crc, summary_crc) = validate_crcs(&p.bytes).unwrap();
    assert!(
        !chunks.is_empty() && chunks.iter().all(|&c| c != 0),
        "{chunks:?}"
    );
    assert!(data_crc != 0 && summary_crc != 0);
    for index in &p.summary.chunk_indexes {
        assert_eq!(index.compression, "zstd");
        assert!(!index.message_index_offsets.is_empty(), "message indexes");
    }

    let mut expected: BTreeMap<String, (&str, &str, &str, u64)> = BTreeMap::new();
    let proto = ("protobuf", "protobuf");
    expected.insert(
        "/tf".into(),
        ("foxglove.FrameTransforms", proto.0, proto.1, n),
    );
    expected.insert(
        "/scene".into(),
        ("foxglove.SceneUpdate", proto.0, proto.1, n),
    );
    expected.insert(
        "/internal_force".into(),
        ("internalforce.InternalForce", proto.0, proto.1, n),
    );
    expected.insert(
        "/object/robot_description".into(),
        ("std_msgs/msg/String", "ros2msg", "cdr", 1),
    );
    for arm in ARMS {
        expected.insert(
            format!("/{arm}/robot_description"),
            ("std_msgs/msg/String", "ros2msg", "cdr", 1),
        );
        expected.insert(
            format!("/{arm}/joint_states"),
            ("sensor_msgs/msg/JointState", "ros2msg", "cdr", n),
        );
        expected.insert(
            format!("/{arm}/wrench"),
            ("graspwrench.GraspWrench", proto.0, proto.1, n),
        );
        expected.insert(
            format!("/{arm}/utilization"),
            ("jointutilization.JointUtilization", proto.0, proto.1, n),
        );
    }
    let stats = p.summary.stats.as_ref().expect("statistics");
    let mut found = BTreeMap::new();
    for (id, ch) in &p.summary.channels {
        let schema = ch.schema.as_ref().expect("every channel has a schema");
        assert!(!schema.data.is_empty(), "{}: schema data", ch.topic);
        found.insert(
            ch.topic.clone(),
            (
                schema.name.clone(),
                schema.encoding.clone(),
                ch.message_encoding.clone(),
                stats.channel_message_counts[id],
            ),
        );
    }
    let expected: BTreeMap<String, (String, String, String, u64)> = expected
        .into_iter()
        .map(|(k, (a, b, c, d))| (k, (a.into(), b.into(), c.into(), d)))
        .collect();
    assert_eq!(found, expected);
    // The messages read back agree with the statistics.
    assert_eq!(p.messages.len() as u64, stats.message_count);
    // Protobuf schemas are FileDescriptorSets naming the message.
    for (id, ch) in &p.summary.channels {
        let schema = ch.schema.as_ref().unwrap();
        if schema.encoding == "protobuf" {
            let set = foxglove::prost_types::FileDescriptorSet::decode(&schema.data[..]).unwrap();
            let (package, name) = schema.name.rsplit_once('.').unwrap();
            assert!(
                set.file
                    .iter()
                    .any(|f| f.package() == package
                        && f.message_type.iter().any(|m| m.name() == name)),
                "{}: {id}",
                schema.name
            );
        }
    }
    // Nothing but the outputs in the folder: the temporary files are gone.
    assert_eq!(files_in(&p.dir), ["layout.json", "run.mcap"]);
}

#[test]
fn a_corrupted_byte_fails_the_crc_check() {
    let p = paper();
    let index = &p.summary.chunk_indexes[0];
    let mut bytes = p.bytes.clone();
    // A byte inside the first chunk's compressed records.
    let at = (index.chunk_start_offset + index.chunk_length / 2) as usize;
    bytes[at] ^= 0x55;
    assert!(validate_crcs(&bytes).is_err());
}

#[test]
fn timestamps_are_the_epoch_plus_simulated_time_in_log_publish_and_message_time() {
    let p = paper();
    let times: Vec<u64> = p
        .trace
        .iter()
        .map(|s| EPOCH_NS + (s["t"].as_f64().unwrap() * 1e9).round() as u64)
        .collect();
    for m in &p.messages {
        assert_eq!(m.log_time, m.publish_time, "{}", m.topic);
    }
    let tf = p.on("/tf");
    for (k, m) in tf.iter().enumerate() {
        assert_eq!(m.log_time, times[k]);
        let msg = FrameTransforms::decode(&m.data[..]).unwrap();
        for t in &msg.transforms {
            assert_eq!(nanos(t.timestamp.as_ref().unwrap()), times[k]);
        }
    }
    for m in p.on("/scene") {
        for e in SceneUpdate::decode(&m.data[..]).unwrap().entities {
            assert_eq!(nanos(e.timestamp.as_ref().unwrap()), m.log_time);
        }
    }
    for arm in ARMS {
        for (k, m) in p.on(&format!("/{arm}/joint_states")).iter().enumerate() {
            let js: JointState = cdr::deserialize(&m.data).unwrap();
            assert_eq!(m.log_time, times[k]);
            let stamp = js.header.stamp.sec as u64 * 1_000_000_000 + js.header.stamp.nanosec as u64;
            assert_eq!(stamp, times[k]);
        }
        for m in p.on(&format!("/{arm}/wrench")) {
            let w = GraspWrench::decode(&m.data[..]).unwrap();
            assert_eq!(nanos(w.timestamp.as_ref().unwrap()), m.log_time);
        }
        for m in p.on(&format!("/{arm}/utilization")) {
            let u = JointUtilization::decode(&m.data[..]).unwrap();
            assert_eq!(nanos(u.timestamp.as_ref().unwrap()), m.log_time);
        }
    }
    // The URDFs come first, at the trajectory's start.
    for m in p
        .messages
        .iter()
        .filter(|m| m.topic.ends_with("robot_description"))
    {
        assert_eq!(m.log_time, times[0]);
    }
}

#[derive(serde::Deserialize)]
struct Time {
    sec: i32,
    nanosec: u32,
}

#[derive(serde::Deserialize)]
struct Header {
    stamp: Time,
    #[allow(dead_code)]
    frame_id: String,
}

#[derive(serde::Deserialize)]
struct JointState {
    header: Header,
    name: Vec<String>,
    position: Vec<f64>,
    velocity: Vec<f64>,
    effort: Vec<f64>,
}

#[derive(serde::Deserialize)]
struct RosString {
    data: String,
}

/// The custom messages as their schemas declare them (field numbers in order).
#[derive(Clone, PartialEq, prost::Message)]
struct GraspWrench {
    #[prost(message, optional, tag = "1")]
    timestamp: Option<Timestamp>,
    #[prost(string, tag = "2")]
    frame_id: String,
    #[prost(message, optional, tag = "3")]
    force: Option<Vector3>,
    #[prost(message, optional, tag = "4")]
    moment: Option<Vector3>,
    #[prost(message, optional, tag = "5")]
    force_grasp: Option<Vector3>,
    #[prost(message, optional, tag = "6")]
    moment_grasp: Option<Vector3>,
}

#[derive(Clone, PartialEq, prost::Message)]
struct JointUtilization {
    #[prost(message, optional, tag = "1")]
    timestamp: Option<Timestamp>,
    #[prost(string, repeated, tag = "2")]
    name: Vec<String>,
    #[prost(double, repeated, tag = "3")]
    utilization: Vec<f64>,
    #[prost(double, repeated, tag = "4")]
    effort: Vec<f64>,
    #[prost(double, repeated, tag = "5")]
    effort_limit: Vec<f64>,
    #[prost(double, tag = "6")]
    max: f64,
}

#[derive(Clone, PartialEq, prost::Message)]
struct InternalForce {
    #[prost(message, optional, tag = "1")]
    timestamp: Option<Timestamp>,
    #[prost(double, tag = "2")]
    force: f64,
    #[prost(double, tag = "3")]
    moment: f64,
}

/// The fields a protobuf schema declares, as (number, name).
fn schema_fields(p: &Paper, topic: &str) -> Vec<(i32, String)> {
    let ch = p
        .summary
        .channels
        .values()
        .find(|c| c.topic == topic)
        .unwrap();
    let schema = ch.schema.as_ref().unwrap();
    let set = foxglove::prost_types::FileDescriptorSet::decode(&schema.data[..]).unwrap();
    let name = schema.name.rsplit_once('.').unwrap().1;
    let msg = set
        .file
        .iter()
        .flat_map(|f| &f.message_type)
        .find(|m| m.name() == name)
        .unwrap();
    msg.field
        .iter()
        .map(|f| (f.number(), f.name().to_string()))
        .collect()
}

fn v3(v: &Option<Vector3>) -> V3<f64> {
    let v = v.as_ref().unwrap();
    V3::new(v.x, v.y, v.z)
}

#[test]
fn joint_states_carry_the_carrys_positions_rates_and_torques() {
    let p = paper();
    for (i, arm) in ARMS.iter().enumerate() {
        let msgs = p.on(&format!("/{arm}/joint_states"));
        assert_eq!(msgs.len(), p.trace.len());
        for (m, s) in msgs.iter().zip(&p.trace) {
            let a = &s["arms"][i];
            assert_eq!(a["name"], *arm);
            let js: JointState = cdr::deserialize(&m.data).unwrap();
            let tau = f64s(&a["tau"]);
            assert!(
                close(&js.effort, &tau),
                "{arm} at t = {}: {:?} vs {tau:?}",
                s["t"],
                js.effort
            );
            assert!(close(&js.position, &f64s(&a["q"])));
            assert!(close(&js.velocity, &f64s(&a["qd"])));
            assert_eq!(js.name.len(), js.effort.len());
            assert!(
                js.name
                    .iter()
                    .all(|n| n.starts_with(&format!("{arm}/joint_"))),
                "{:?}",
                js.name
            );
        }
    }
}

/// Every frame's parent and pose in it, from one /tf message.
fn tree(m: &Msg) -> HashMap<String, (String, Isometry3<f64>)> {
    let msg = FrameTransforms::decode(&m.data[..]).unwrap();
    let mut out = HashMap::new();
    for t in msg.transforms {
        let (tr, r) = (t.translation.unwrap(), t.rotation.unwrap());
        let pose = Isometry3::from_parts(
            Translation3::new(tr.x, tr.y, tr.z),
            UnitQuaternion::new_normalize(Quaternion::new(r.w, r.x, r.y, r.z)),
        );
        let old = out.insert(t.child_frame_id.clone(), (t.parent_frame_id, pose));
        assert!(old.is_none(), "{} has two parents", t.child_frame_id);
    }
    out
}

/// `frame` in world, composed along the tree; also the frames passed through.
fn in_world(
    tree: &HashMap<String, (String, Isometry3<f64>)>,
    frame: &str,
) -> (Isometry3<f64>, Vec<String>) {
    let mut pose = Isometry3::identity();
    let mut path = vec![frame.to_string()];
    let mut at = frame.to_string();
    while at != "world" {
        let (parent, p) = tree
            .get(&at)
            .unwrap_or_else(|| panic!("{at} has no parent"));
        pose = p * pose;
        at = parent.clone();
        path.push(at.clone());
    }
    (pose, path)
}

fn assert_pose(what: &str, got: &Isometry3<f64>, position: &Value, rotation: &Value) {
    let dp = (got.translation.vector - V3::from_vec(f64s(position))).norm();
    let dr = (got.rotation.to_rotation_matrix().into_inner() - matrix(rotation)).norm();
    assert!(
        dp < 1e-9 && dr < 1e-9,
        "{what}: position off by {dp:e} m, rotation by {dr:e}"
    );
}

#[test]
fn transforms_reproduce_the_grasp_and_tool_poses_of_the_carry() {
    let p = paper();
    let tf = p.on("/tf");
    assert_eq!(tf.len(), p.trace.len());
    for (m, s) in tf.iter().zip(&p.trace) {
        let tree = tree(m);
        // The anchor of Rerun's default view.
        let (parent, anchor) = &tree["world"];
        assert_eq!(parent, "tf#/");
        assert_eq!(*anchor, Isometry3::identity());
        assert!(!tree.contains_key("tf#/"));
        let (object, path) = in_world(&tree, "object");
        assert_eq!(path, ["object", "world"]);
        assert_pose(
            "object",
            &object,
            &s["object"]["position"],
            &s["object"]["rotation"],
        );
        for (i, arm) in ARMS.iter().enumerate() {
            let a = &s["arms"][i];
            let (grasp, path) = in_world(&tree, &format!("{arm}/grasp"));
            assert_eq!(
                path,
                [format!("{arm}/grasp"), "object".into(), "world".into()]
            );
            assert_pose(
                &format!("{arm} grasp at t = {}", s["t"]),
                &grasp,
                &a["grasp_position"],
                &a["grasp_rotation"],
            );
            let (tool, path) = in_world(&tree, &format!("{arm}/tool"));
            let joints = a["q"].as_array().unwrap().len();
            // tool ← link_n ← … ← link_1 ← base_link ← world
            assert_eq!(path.len(), joints + 3, "{path:?}");
            assert_eq!(path[path.len() - 2], format!("{arm}/base_link"));
            assert_pose(
                &format!("{arm} tool at t = {}", s["t"]),
                &tool,
                &a["tool"]["position"],
                &a["tool"]["rotation"],
            );
        }
    }
}

#[test]
fn the_urdfs_in_the_log_are_the_robots_renamed_apart_and_every_link_has_a_transform() {
    let p = paper();
    let tree = tree(p.on("/tf")[0]);
    let mut robot_names = Vec::new();
    for arm in ARMS {
        let m = &p.on(&format!("/{arm}/robot_description"))[0];
        let urdf: RosString = cdr::deserialize(&m.data).unwrap();
        let model = coarm_robot::Model::from_urdf_str(&urdf.data).unwrap();
        robot_names.push(model.name().to_string());
        for link in model.frame_names() {
            assert!(link.starts_with(&format!("{arm}/")), "{link}");
            assert!(tree.contains_key(link), "no transform places {link}");
        }
        for j in model.joints().iter().chain(model.fixed_joints()) {
            assert_eq!(tree[&j.child_link].0, j.parent_link, "{}", j.name);
        }
    }
    assert_eq!(robot_names, ARMS);
    let m = &p.on("/object/robot_description")[0];
    let urdf: RosString = cdr::deserialize(&m.data).unwrap();
    let object = coarm_robot::Model::from_urdf_str(&urdf.data).unwrap();
    assert_eq!(object.frame_names().collect::<Vec<_>>(), ["object"]);
    assert!(
        urdf.data.contains(r#"<box size="0.916 1.214 0.024"/>"#),
        "{}",
        urdf.data
    );
}

#[test]
fn the_scene_holds_the_box_and_wrench_arrows_scaled_1_cm_per_newton() {
    let p = paper();
    let scene = p.on("/scene");
    assert_eq!(scene.len(), p.trace.len());
    for (m, s) in scene.iter().zip(&p.trace) {
        let u = SceneUpdate::decode(&m.data[..]).unwrap();
        let object = u.entities.iter().find(|e| e.id == "object").unwrap();
        assert_eq!(object.frame_id, "object");
        assert!(object.frame_locked);
        assert_eq!(v3(&object.cubes[0].size), V3::new(0.916, 1.214, 0.024));
        for (i, arm) in ARMS.iter().enumerate() {
            let a = &s["arms"][i];
            let w = f64s(&a["wrench_world"]);
            let e = u
                .entities
                .iter()
                .find(|e| e.id == format!("{arm}/wrench"))
                .unwrap();
            assert_eq!(e.frame_id, "world");
            assert_eq!(e.arrows.len(), 2, "a force and a moment");
            for (arrow, (v, scale)) in e.arrows.iter().zip([
                (V3::new(w[0], w[1], w[2]), 0.01),
                (V3::new(w[3], w[4], w[5]), 0.02),
            ]) {
                let pose = arrow.pose.as_ref().unwrap();
                let o = v3(&pose.position);
                assert!((o - V3::from_vec(f64s(&a["grasp_position"]))).norm() < 1e-9);
                let q = pose.orientation.as_ref().unwrap();
                let dir =
                    UnitQuaternion::new_normalize(Quaternion::new(q.w, q.x, q.y, q.z)) * V3::x();
                let length = arrow.shaft_length + arrow.head_length;
                assert!(
                    (dir * length - v * scale).norm() < 1e-9,
                    "{arm}: {dir} {length} vs {v}"
                );
            }
        }
    }
}

#[test]
fn wrench_utilisation_and_internal_force_follow_their_schemas_and_the_carry() {
    let p = paper();
    let names = |v: &[&str]| -> Vec<String> { v.iter().map(|s| s.to_string()).collect() };
    let fields = |t: &str| {
        schema_fields(p, t)
            .into_iter()
            .map(|(_, n)| n)
            .collect::<Vec<_>>()
    };
    let numbers = |t: &str| {
        schema_fields(p, t)
            .into_iter()
            .map(|(k, _)| k)
            .collect::<Vec<_>>()
    };
    assert_eq!(
        fields("/adept1/wrench"),
        names(&[
            "timestamp",
            "frame_id",
            "force",
            "moment",
            "force_grasp",
            "moment_grasp"
        ])
    );
    assert_eq!(numbers("/adept1/wrench"), [1, 2, 3, 4, 5, 6]);
    assert_eq!(
        fields("/adept1/utilization"),
        names(&[
            "timestamp",
            "name",
            "utilization",
            "effort",
            "effort_limit",
            "max"
        ])
    );
    assert_eq!(
        fields("/internal_force"),
        names(&["timestamp", "force", "moment"])
    );

    for (i, arm) in ARMS.iter().enumerate() {
        let urdf = format!(
            "{ROOT}/robots/{}.urdf",
            ["adept_one", "puma760", "puma560"][i]
        );
        let model = coarm_robot::Model::from_urdf_file(urdf.as_ref()).unwrap();
        let limits: Vec<f64> = model
            .joints()
            .iter()
            .map(|j| j.limits.effort.unwrap())
            .collect();
        let wrenches = p.on(&format!("/{arm}/wrench"));
        let utils = p.on(&format!("/{arm}/utilization"));
        for ((w, u), s) in wrenches.iter().zip(&utils).zip(&p.trace) {
            let a = &s["arms"][i];
            let ww = f64s(&a["wrench_world"]);
            let w = GraspWrench::decode(&w.data[..]).unwrap();
            assert_eq!(w.frame_id, "world");
            assert!(close(v3(&w.force).as_slice(), &ww[..3]));
            assert!(close(v3(&w.moment).as_slice(), &ww[3..]));
            // Grasp axes: the world wrench seen in e_i, whose axes are the columns of
            // the grasp rotation.
            let r = matrix(&a["grasp_rotation"]);
            assert!((v3(&w.force_grasp) - r.transpose() * v3(&w.force)).norm() < 1e-9);
            assert!((v3(&w.moment_grasp) - r.transpose() * v3(&w.moment)).norm() < 1e-9);

            let u = JointUtilization::decode(&u.data[..]).unwrap();
            let tau = f64s(&a["tau"]);
            assert!(close(&u.effort, &tau));
            assert_eq!(u.effort_limit, limits);
            let expected: Vec<f64> = tau.iter().zip(&limits).map(|(t, l)| t.abs() / l).collect();
            assert!(close(&u.utilization, &expected));
            assert!(close(
                &[u.max],
                &[expected.iter().copied().fold(0.0, f64::max)]
            ));
            assert!(
                u.max > 0.0 && u.max < 1.0,
                "the paper's carry is feasible: {}",
                u.max
            );
        }
    }
    // The paper's own grasp wrenches: arm 1 applies F = (0, 0, −9.0740) N in its grasp
    // axes while the board accelerates (README's table).
    let w = GraspWrench::decode(&p.on("/adept1/wrench")[30].data[..]).unwrap();
    assert!(
        (v3(&w.force_grasp) - V3::new(0.0, 0.0, -9.0740)).norm() < 1e-3,
        "{:?}",
        w.force_grasp
    );
    // The planned allocation has no internal force (Eq. (9)), up to rounding.
    let internal = p.on("/internal_force");
    assert_eq!(internal.len(), p.trace.len());
    for m in internal {
        let f = InternalForce::decode(&m.data[..]).unwrap();
        assert!(
            f.force.abs() < 1e-9 && f.moment.abs() < 1e-9,
            "{} {}",
            f.force,
            f.moment
        );
    }
}

#[test]
fn the_layout_has_a_urdf_layer_per_arm_moved_by_transforms_and_plots_of_logged_fields() {
    let p = paper();
    let config = &p.layout["configById"];
    let three_d = &config["3D!coarm"];
    let layers = three_d["layers"].as_object().unwrap();
    let urdfs = layers
        .values()
        .filter(|l| l["layerId"] == "foxglove.Urdf")
        .count();
    assert_eq!(urdfs, ARMS.len());
    let layers: Vec<&Value> = ARMS.iter().map(|a| &layers[&format!("urdf-{a}")]).collect();
    let topics: Vec<&str> = p
        .summary
        .channels
        .values()
        .map(|c| c.topic.as_str())
        .collect();
    for (arm, layer) in ARMS.iter().zip(&layers) {
        assert_eq!(layer["sourceType"], "topic");
        assert_eq!(layer["topic"], format!("/{arm}/robot_description"));
        assert_eq!(layer["controlMode"], "transforms");
        assert!(topics.contains(&layer["topic"].as_str().unwrap()));
    }
    assert_eq!(three_d["followTf"], "world");
    // Every plotted path is a field of a logged topic.
    let mut plotted = 0;
    for (id, panel) in config.as_object().unwrap() {
        if !id.starts_with("Plot!") {
            continue;
        }
        for path in panel["paths"].as_array().unwrap() {
            let value = path["value"].as_str().unwrap();
            let (topic, field) = value.split_once('.').unwrap();
            assert!(topics.contains(&topic), "{value}");
            let k: usize = field
                .split_once('[')
                .unwrap()
                .1
                .trim_end_matches(']')
                .parse()
                .unwrap();
            assert!(
                field.starts_with("effort[") || field.starts_with("utilization["),
                "{value}"
            );
            assert!(k < 6);
            plotted += 1;
        }
    }
    // 4 + 6 + 6 joints, torques and utilisation.
    assert_eq!(plotted, 2 * 16);
    // The panels named in the tree exist.
    let text = p.layout["layout"].to_string();
    for id in config.as_object().unwrap().keys() {
        assert!(text.contains(id.as_str()), "{id} is not placed");
    }
    // Every panel is titled for Foxglove and for Lichtblick, which read different keys.
    for (id, panel) in config.as_object().unwrap() {
        let title = panel["foxglovePanelTitle"].as_str();
        assert!(title.is_some_and(|t| !t.is_empty()), "{id} has no title");
        assert_eq!(panel["lichtblickPanelTitle"].as_str(), title, "{id}");
    }
}

#[test]
fn a_bad_scene_exits_2_with_a_located_message_and_keeps_the_existing_file() {
    let dir = tempfile::tempdir().unwrap();
    let bad = variant(
        dir.path(),
        "wang1997_board",
        &[(
            "[ 0.0, 1.0,  0.0],\n  [ 0.0, 0.0, -1.0],",
            "[ 0.0, -1.0,  0.0],\n  [ 0.0, 0.0, -1.0],",
        )],
    );
    let out_path = dir.path().join("run.mcap");
    std::fs::write(&out_path, "keep me").unwrap();
    let out = coarm(&[
        "log",
        bad.to_str().unwrap(),
        "-o",
        out_path.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("wang1997_board.toml:") && err.contains("arm[1].grasp.R"),
        "{err}"
    );
    assert!(out.stdout.is_empty());
    assert_eq!(std::fs::read_to_string(&out_path).unwrap(), "keep me");
    assert_eq!(files_in(dir.path()), ["run.mcap", "wang1997_board.toml"]);

    // A missing scene, a missing output folder, a bad step: exit 2, nothing written.
    let missing = dir.path().join("nope.toml");
    let good = scene("wang1997_board");
    let no_dir = dir.path().join("no/such/dir/run.mcap");
    for args in [
        vec![
            "log",
            missing.to_str().unwrap(),
            "-o",
            out_path.to_str().unwrap(),
        ],
        vec!["log", &good, "-o", no_dir.to_str().unwrap()],
        vec!["log", &good, "-o", out_path.to_str().unwrap(), "--dt", "-1"],
        vec![
            "log",
            &good,
            "-o",
            out_path.to_str().unwrap(),
            "--force-scale",
            "0",
        ],
    ] {
        let out = coarm(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(!out.stderr.is_empty());
        assert_eq!(std::fs::read_to_string(&out_path).unwrap(), "keep me");
        assert_eq!(files_in(dir.path()), ["run.mcap", "wang1997_board.toml"]);
    }
}

#[test]
fn a_carry_that_fails_midway_writes_nothing_and_keeps_the_existing_files() {
    let dir = tempfile::tempdir().unwrap();
    // From t = 1 s the board starts to roll: the Adept One (a SCARA) cannot tilt its tool.
    let rolling = variant(
        dir.path(),
        "wang1997_board",
        &[(
            "{ from = 0.64, to = 2.56, linear = [0.0, 0.0,  0.0] },",
            "{ from = 0.64, to = 1.0, linear = [0.0, 0.0,  0.0] },\n  { from = 1.0, to = 2.56, linear = [0.0, 0.0,  0.0], angular = [0.5, 0.0, 0.0] },",
        )],
    );
    let out_path = dir.path().join("run.mcap");
    let layout = dir.path().join("layout.json");
    std::fs::write(&out_path, "old log").unwrap();
    std::fs::write(&layout, "old layout").unwrap();
    let out = coarm(&[
        "log",
        rolling.to_str().unwrap(),
        "-o",
        out_path.to_str().unwrap(),
        "--layout",
        layout.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("adept1") && err.contains("t = 1"), "{err}");
    assert_eq!(std::fs::read_to_string(&out_path).unwrap(), "old log");
    assert_eq!(std::fs::read_to_string(&layout).unwrap(), "old layout");
    assert_eq!(
        files_in(dir.path()),
        ["layout.json", "run.mcap", "wang1997_board.toml"]
    );
}

#[test]
fn ctrl_c_exits_130_and_leaves_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let out_path = dir.path().join("run.mcap");
    std::fs::write(&out_path, "old log").unwrap();
    // 32 001 samples: long enough to be interrupted while it runs.
    let mut child = Command::new(env!("CARGO_BIN_EXE_coarm"))
        .args([
            "log",
            &scene("wang1997_board"),
            "-o",
            out_path.to_str().unwrap(),
            "--dt",
            "0.0001",
        ])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Wait for the temporary file: the log is running.
    let start = Instant::now();
    while files_in(dir.path()).len() < 2 {
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "the log never started"
        );
        assert!(child.try_wait().unwrap().is_none(), "the log ended early");
        std::thread::sleep(Duration::from_millis(10));
    }
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(130),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("interrupted"));
    assert_eq!(files_in(dir.path()), ["run.mcap"]);
    assert_eq!(std::fs::read_to_string(&out_path).unwrap(), "old log");
}

#[cfg(not(feature = "rerun"))]
#[test]
fn without_the_rerun_feature_rrd_is_refused_before_anything_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let mcap = dir.path().join("run.mcap");
    let rrd = dir.path().join("run.rrd");
    let out = coarm(&[
        "log",
        &scene("wang1997_board"),
        "-o",
        mcap.to_str().unwrap(),
        "--rrd",
        rrd.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--features rerun"));
    assert!(files_in(dir.path()).is_empty());
}

#[cfg(feature = "rerun")]
#[test]
fn with_the_rerun_feature_rrd_writes_a_recording_beside_the_mcap() {
    let dir = tempfile::tempdir().unwrap();
    let mcap = dir.path().join("run.mcap");
    let rrd = dir.path().join("run.rrd");
    let out = coarm(&[
        "log",
        &scene("wang1997_board"),
        "-o",
        mcap.to_str().unwrap(),
        "--rrd",
        rrd.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(files_in(dir.path()), ["run.mcap", "run.rrd"]);
    let bytes = std::fs::read(&rrd).unwrap();
    // An RRD stream starts with the magic "RRF2".
    assert_eq!(&bytes[..4], b"RRF2", "{:?}", &bytes[..8]);
    assert!(bytes.len() > 10_000, "{} bytes", bytes.len());
}

#[cfg(not(feature = "rerun"))]
#[test]
fn without_the_rerun_feature_live_is_refused() {
    for args in [
        vec!["log", "--live"],
        vec!["log", "--live", "rerun+http://127.0.0.1:9/proxy"],
    ] {
        let mut args: Vec<String> = args.into_iter().map(String::from).collect();
        args.insert(1, scene("wang1997_board"));
        let out = coarm(&args.iter().map(String::as_str).collect::<Vec<_>>());
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("--live") && err.contains("--features rerun"),
            "{err}"
        );
    }
}

#[test]
fn without_live_an_output_is_required() {
    let out = coarm(&["log", &scene("wang1997_board")]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--output"));
}

/// HTTP/2's client connection preface (RFC 9113 §3.4), which a gRPC client sends first.
#[cfg(feature = "rerun")]
const HTTP2_PREFACE: &[u8] = b"PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n";

/// The first bytes of the first connection on `listener` (within `common::RUN`) that
/// sends any: coarm's reachability probe connects and closes without a byte.
#[cfg(feature = "rerun")]
fn first_bytes_of_a_connection(listener: &std::net::TcpListener) -> Vec<u8> {
    use std::io::Read;
    listener.set_nonblocking(true).unwrap();
    let end = Instant::now() + common::RUN;
    loop {
        let conn = match listener.accept() {
            Ok((c, _)) => c,
            Err(e) if e.kind() == std::io::ErrorKind::WouldBlock && Instant::now() < end => {
                std::thread::sleep(Duration::from_millis(20));
                continue;
            }
            Err(e) => panic!("no connection: {e}"),
        };
        conn.set_nonblocking(false).unwrap();
        conn.set_read_timeout(Some(Duration::from_secs(30)))
            .unwrap();
        let mut bytes = Vec::new();
        let _ = conn
            .take(HTTP2_PREFACE.len() as u64)
            .read_to_end(&mut bytes);
        if !bytes.is_empty() {
            return bytes;
        }
    }
}

#[cfg(feature = "rerun")]
#[test]
fn live_streams_over_grpc_to_the_given_viewer_and_again_on_each_save() {
    // A listener in place of the viewer: it takes the connection and reads the gRPC
    // client's first bytes, then closes (so the stream fails, and the watch goes on).
    let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = listener.local_addr().unwrap().port();
    let url = format!("rerun+http://127.0.0.1:{port}/proxy");
    let dir = tempfile::tempdir().unwrap();
    let path = variant(dir.path(), "wang1997_board", &[]);
    let good = std::fs::read_to_string(&path).unwrap();
    // 1601 samples: far more than HTTP/2's first 64 KiB window, which a client may send
    // before the server answers; this one never answers, so the stream cannot be
    // delivered whatever the timing (at dt = 0.1 the whole carry could be written into
    // the socket before the connection closed, and the flush then succeeded).
    let mut w = common::Watching::start(&[
        "log",
        path.to_str().unwrap(),
        "--live",
        &url,
        "--dt",
        "0.002",
    ]);
    assert_eq!(first_bytes_of_a_connection(&listener), HTTP2_PREFACE);
    drop(listener);
    // No viewer took the stream: an error naming Rerun, and the watch goes on.
    w.until("Rerun");
    assert!(w.still_running());

    let listener = std::net::TcpListener::bind(("127.0.0.1", port)).unwrap();
    common::save(&path, &good.replacen("mass = 4.6 ", "mass = 9.2 ", 1));
    w.until("── run 2: ");
    assert_eq!(first_bytes_of_a_connection(&listener), HTTP2_PREFACE);
}

#[cfg(feature = "rerun")]
#[test]
fn live_to_an_address_where_no_viewer_listens_exits_2_naming_it() {
    // A port just freed: nothing listens there.
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let url = format!("rerun+http://127.0.0.1:{port}/proxy");
    let out = coarm(&["log", &scene("wang1997_board"), "--live", &url]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(&url) && err.contains("no Rerun viewer"),
        "{err}"
    );
    let out = coarm(&["log", &scene("wang1997_board"), "--live", "rerun+http://"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("HOST:PORT"));
}

#[cfg(feature = "rerun")]
#[test]
fn live_without_a_viewer_and_without_rerun_on_path_exits_2_naming_it() {
    let empty = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_coarm"))
        .args(["log", &scene("wang1997_board"), "--live"])
        .env("PATH", empty.path())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("rerun"), "{err}");
}

#[test]
fn a_mesh_found_on_the_package_path_is_published_as_its_absolute_file_url() {
    // The PUMA 560's link_4 collision as package://forearm_meshes/meshes/link_4.stl, the
    // package under a root given by --package-path.
    let dir = tempfile::tempdir().unwrap();
    let stl = forearm_mesh_package(&dir.path().join("root"));
    let urdf = puma560_with_forearm(
        dir.path(),
        "puma560_meshed.urdf",
        &format!(r#"<geometry><mesh filename="{FOREARM_MESH_URL}"/></geometry>"#),
    );
    let shipped = variant(dir.path(), "puma_pair_heavy_box", &[]);
    let path = with_puma560(&shipped, &urdf, dir.path(), "meshed.toml");
    let mcap_path = dir.path().join("run.mcap");
    let out = Command::new(env!("CARGO_BIN_EXE_coarm"))
        .args([
            "log",
            path.to_str().unwrap(),
            "-o",
            mcap_path.to_str().unwrap(),
        ])
        .args(["--package-path", dir.path().join("root").to_str().unwrap()])
        .env_remove("COARM_PACKAGE_PATH")
        .env_remove("ROS_PACKAGE_PATH")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bytes = std::fs::read(&mcap_path).unwrap();
    let description = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(Result::unwrap)
        .find(|m| m.channel.topic == "/puma560/robot_description")
        .unwrap();
    let urdf: RosString = cdr::deserialize(&description.data).unwrap();
    let expected = format!("file://{}", std::fs::canonicalize(&stl).unwrap().display());
    assert!(
        urdf.data
            .contains(&format!(r#"<mesh filename="{expected}"/>"#)),
        "{}",
        urdf.data
    );
    assert!(!urdf.data.contains(FOREARM_MESH_URL));
}

/// A viewer that hangs up at once, again and again: `log --live` reports the severed
/// stream and exits 2 every time. (Ended by SIGPIPE instead, it would exit silently
/// with no message: a vectored write to the closed socket raises the signal, which the
/// other commands leave at its default action for `| head`.)
#[cfg(feature = "rerun")]
#[test]
fn a_viewer_that_hangs_up_is_reported_not_a_signal_that_ends_coarm() {
    use std::io::Read;
    let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = listener.local_addr().unwrap().port();
    std::thread::spawn(move || {
        for mut conn in listener.incoming().map_while(Result::ok) {
            let mut preface = [0u8; 24];
            let _ = conn.read(&mut preface);
        }
    });
    let url = format!("rerun+http://127.0.0.1:{port}/proxy");
    for run in 0..6 {
        let out = coarm(&[
            "log",
            &scene("wang1997_board"),
            "--live",
            &url,
            "--dt",
            "0.1",
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(
            out.status.code(),
            Some(2),
            "run {run}: {:?}, {err}",
            out.status
        );
        assert!(err.contains("Rerun"), "run {run}: {err}");
    }
}
