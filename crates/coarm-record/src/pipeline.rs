//! One streaming pass over a recording: decode each wanted topic, check every number,
//! put each topic in stamp order, differentiate joint states and poses (Savitzky–Golay),
//! and interpolate everything at the common clock's ticks, handing each tick to the
//! analysis. Memory is bounded by the reorder window and the smoothing windows.

use crate::cdr_read::{self, JointStateRef};
use crate::clock::{Gap, Reorder, Resampler, Stamped, Ticks};
use crate::error::{LogTime, RecordError};
use crate::ros::{self, MessageType, PoseStamped, TfMessage};
use crate::smooth::SavitzkyGolay;
use crate::source::{MessageRef, Wanted, read_messages};
use std::path::Path;

/// Which stamp places a message on the clock.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Stamp {
    /// The message's `header.stamp` (when the data was taken).
    #[default]
    Header,
    /// The MCAP log time (when the recorder received it).
    Log,
}

/// What one input topic is.
#[derive(Debug, Clone, PartialEq)]
pub enum InputKind {
    /// A wrench sensor: values fx fy fz tx ty tz.
    Wrench,
    /// An arm's joint states, matched by name to `joints` (model order): values q, q̇, q̈,
    /// effort (NaN when not recorded), n each.
    Joints {
        /// The model's moving joints, in order.
        joints: Vec<String>,
        /// The URDF, for messages.
        urdf: String,
    },
    /// A pose (`PoseStamped`, or the transform of `child` in a `TFMessage`): values
    /// position (3), quaternion x y z w (4), velocity (3), q̇ (4), acceleration (3), q̈ (4).
    Pose {
        /// For a `TFMessage`: the child frame to follow.
        child: Option<String>,
    },
}

/// One topic of the pass.
#[derive(Debug, Clone, PartialEq)]
pub struct Input {
    /// The topic.
    pub topic: String,
    /// What it carries.
    pub kind: InputKind,
    /// Whether its stamps are ticks of the clock (with [`Ticks::Union`]).
    pub clock: bool,
}

/// How the pass reads and resamples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PassOptions {
    /// Which stamp to use.
    pub stamp: Stamp,
    /// The clock.
    pub ticks: Ticks,
    /// Samples further apart than this (ns) are not interpolated between.
    pub max_gap: i64,
    /// How long (ns) a sample waits for earlier stamps that arrive after it.
    pub reorder_window: i64,
    /// Savitzky–Golay half-width (samples either side).
    pub sg_half: usize,
    /// Savitzky–Golay polynomial order.
    pub sg_order: usize,
    /// Stamp (ns) of recording time 0; `None`: the stamp of the first message read.
    pub epoch: Option<i64>,
    /// Stop reading once the clock passes this recording time (s).
    pub until: Option<f64>,
}

impl Default for PassOptions {
    fn default() -> Self {
        PassOptions {
            stamp: Stamp::Header,
            ticks: Ticks::Union,
            max_gap: 50_000_000,
            reorder_window: 50_000_000,
            sg_half: crate::smooth::DEFAULT_HALF_WIDTH,
            sg_order: crate::smooth::DEFAULT_ORDER,
            epoch: None,
            until: None,
        }
    }
}

/// Per topic, what the pass found besides the samples it used.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct TopicReport {
    /// The topic.
    pub topic: String,
    /// Messages read.
    pub messages: u64,
    /// Messages whose stamp repeated an earlier one (the first kept).
    pub duplicates: u64,
    /// Messages later than the reorder window (not used).
    pub late: u64,
    /// Ticks not evaluated because they fell outside this topic's samples.
    pub outside: u64,
}

/// What a pass found.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct PassReport {
    /// Per input topic.
    pub topics: Vec<TopicReport>,
    /// Samples further apart than the gap bound: (topic, from, to), s of recording time.
    pub gaps: Vec<(String, f64, f64)>,
    /// Ticks evaluated.
    pub ticks: u64,
    /// Ticks not evaluated (outside a topic's samples or in a gap).
    pub skipped: u64,
    /// Stamp of recording time 0, ns since the Unix epoch.
    pub epoch: i64,
}

/// A tick of the common clock.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tick {
    /// Stamp, ns since the Unix epoch.
    pub stamp: i64,
    /// Recording time, s (since the epoch of the pass).
    pub t: f64,
}

/// What decoding one input remembers from message to message.
#[derive(Default)]
struct DecodeState {
    joint_map: Option<JointMap>,
    messages: u64,
    last_quat: Option<[f64; 4]>,
}

/// Joint states' layout: joints, whether velocities and efforts are recorded.
type JointLayout = (usize, bool, bool);

/// One decoded message, handed from the reading thread to the analysis.
struct Decoded {
    lane: usize,
    stamp: i64,
    values: Vec<f64>,
    layout: Option<JointLayout>,
}

/// Messages are handed over in batches of this many.
const BATCH: usize = 4096;

/// Ordered samples of one input, before resampling.
struct Lane {
    reorder: Reorder,
    smooth: Option<SavitzkyGolay>,
    layout: Option<JointLayout>,
}

/// Where each name of a joint-state message goes in model order, fixed by the first message.
struct JointMap {
    index: Vec<usize>,
    names: Vec<String>,
    velocity: bool,
    effort: bool,
}

/// Runs one pass over `path`, calling `tick` with the tick and the resampler (its
/// [`Resampler::value`] per input) for every tick that all inputs cover.
pub fn run_pass(
    path: &Path,
    inputs: &[Input],
    options: &PassOptions,
    mut tick: impl FnMut(Tick, &Resampler) -> Result<(), RecordError>,
) -> Result<PassReport, RecordError> {
    let wanted: Vec<Wanted> = inputs
        .iter()
        .map(|i| Wanted {
            topic: i.topic.clone(),
            kind: match (&i.kind, i.topic.as_str()) {
                (InputKind::Wrench, _) => MessageType::WrenchStamped,
                (InputKind::Joints { .. }, _) => MessageType::JointState,
                (InputKind::Pose { child: Some(_) }, _) => MessageType::TfMessage,
                (InputKind::Pose { child: None }, _) => MessageType::PoseStamped,
            },
        })
        .collect();
    let mut lanes: Vec<Lane> = inputs
        .iter()
        .map(|i| Lane {
            reorder: Reorder::new(options.reorder_window),
            smooth: match i.kind {
                InputKind::Wrench => None,
                _ => SavitzkyGolay::new(options.sg_half, options.sg_order),
            },
            layout: None,
        })
        .collect();
    let clock: Vec<bool> = inputs.iter().map(|i| i.clock).collect();
    let mut resampler = Resampler::new(&clock, options.ticks, options.max_gap);
    let mut ticks = 0u64;
    let mut epoch = options.epoch;
    let until = options.until.unwrap_or(f64::INFINITY);
    // Evaluates every ready tick; false once the clock has passed `until`.
    let mut drain = |resampler: &mut Resampler, ticks: &mut u64, epoch: i64| {
        while let Some(stamp) = resampler.next_tick() {
            let t = (stamp - epoch) as f64 * 1e-9;
            if t > until {
                return Ok(false);
            }
            *ticks += 1;
            tick(Tick { stamp, t }, resampler)?;
        }
        Ok::<_, RecordError>(true)
    };
    // One thread reads, decompresses and decodes; this one orders, differentiates,
    // resamples and analyses. The bounded channel keeps memory constant.
    let (tx, rx) = std::sync::mpsc::sync_channel::<Vec<Decoded>>(4);
    let read = std::thread::scope(|scope| {
        let reader = scope.spawn(|| read_and_decode(path, inputs, &wanted, options.stamp, tx));
        // Owned here, so that an analysis error drops it and frees a blocked reader.
        let rx = rx;
        let mut go_on = true;
        let mut released = Vec::new();
        for batch in &rx {
            for d in batch {
                let epoch = *epoch.get_or_insert(d.stamp);
                let lane = &mut lanes[d.lane];
                lane.layout = d.layout.or(lane.layout);
                lane.reorder
                    .push(d.stamp, d.values, &mut |s| released.push(s));
                for s in released.drain(..) {
                    feed(&mut resampler, lane, d.lane, s);
                }
                go_on = drain(&mut resampler, &mut ticks, epoch)?;
                if !go_on {
                    break;
                }
            }
            if !go_on {
                break;
            }
        }
        // Stops the reader at its next batch when the analysis stopped first.
        drop(rx);
        let read = reader.join().expect("the reading thread does not panic");
        Ok::<_, RecordError>(go_on.then_some(read))
    })?;
    let messages = match read {
        Some(result) => result?,
        None => vec![0; inputs.len()],
    };
    let epoch = epoch.unwrap_or(0);
    for (k, lane) in lanes.iter_mut().enumerate() {
        let mut out = Vec::new();
        lane.reorder.flush(&mut |s| out.push(s));
        for s in out {
            feed(&mut resampler, lane, k, s);
        }
        resampler.finish(k);
    }
    drain(&mut resampler, &mut ticks, epoch)?;
    Ok(PassReport {
        epoch,
        topics: inputs
            .iter()
            .zip(&lanes)
            .enumerate()
            .map(|(k, (i, l))| TopicReport {
                topic: i.topic.clone(),
                messages: messages[k],
                duplicates: l.reorder.duplicates,
                late: l.reorder.late,
                outside: resampler.outside(k),
            })
            .collect(),
        gaps: resampler
            .gaps
            .iter()
            .map(|g: &Gap| {
                (
                    inputs[g.stream].topic.clone(),
                    (g.from - epoch) as f64 * 1e-9,
                    (g.to - epoch) as f64 * 1e-9,
                )
            })
            .collect(),
        ticks,
        skipped: resampler.skipped,
    })
}

/// Reads `path` and sends its decoded messages in batches; the message count per input.
/// Stops early, without error, when the receiver is gone.
fn read_and_decode(
    path: &Path,
    inputs: &[Input],
    wanted: &[Wanted],
    stamp: Stamp,
    tx: std::sync::mpsc::SyncSender<Vec<Decoded>>,
) -> Result<Vec<u64>, RecordError> {
    let mut states: Vec<DecodeState> = inputs.iter().map(|_| DecodeState::default()).collect();
    let mut batch = Vec::with_capacity(BATCH);
    let mut receiver_gone = false;
    let result = read_messages(path, wanted, |m: MessageRef| {
        let input = &inputs[m.topic];
        let state = &mut states[m.topic];
        state.messages += 1;
        let fail = |reason: String| RecordError::Message {
            path: path.to_path_buf(),
            topic: input.topic.clone(),
            time: LogTime(m.log_time),
            reason,
        };
        let Some((header, values)) = decode(input, state, m, path, &fail)? else {
            return Ok(true);
        };
        batch.push(Decoded {
            lane: m.topic,
            stamp: match stamp {
                Stamp::Header => header,
                Stamp::Log => m.log_time as i64,
            },
            values,
            layout: state
                .joint_map
                .as_ref()
                .map(|j| (j.index.len(), j.velocity, j.effort)),
        });
        if batch.len() == BATCH && tx.send(std::mem::take(&mut batch)).is_err() {
            receiver_gone = true;
            return Ok(false);
        }
        Ok(true)
    });
    // What was read before an error is analysed before the error is reported.
    if !receiver_gone && !batch.is_empty() {
        let _ = tx.send(batch);
    }
    result?;
    Ok(states.iter().map(|s| s.messages).collect())
}

/// An ordered sample into the resampler, through the differentiator where the lane has one.
fn feed(resampler: &mut Resampler, lane: &mut Lane, k: usize, s: Stamped) {
    let Some(sg) = &mut lane.smooth else {
        resampler.push(k, s);
        return;
    };
    // Joint states: differentiate q̇ once when recorded, else q twice; poses: all 7 values.
    let layout = lane.layout;
    match layout {
        Some((n, true, _)) => sg.set_columns(n..2 * n, false),
        Some((n, false, _)) => sg.set_columns(0..n, true),
        None => sg.set_columns(0..7, true),
    }
    let mut out = sg.take_spare();
    let Some(d) = sg.push(s) else {
        return;
    };
    let raw = &d.sample.v;
    match layout {
        Some((n, velocity, effort)) => {
            // Recorded layout: q, q̇ (if recorded), effort (if recorded).
            out.extend_from_slice(&raw[..n]);
            if velocity {
                out.extend_from_slice(&raw[n..2 * n]);
                out.extend_from_slice(&d.first);
            } else {
                out.extend_from_slice(&d.first);
                out.extend_from_slice(&d.second);
            }
            let e0 = if velocity { 2 * n } else { n };
            if effort {
                out.extend_from_slice(&raw[e0..e0 + n]);
            } else {
                out.extend(std::iter::repeat_n(f64::NAN, n));
            }
        }
        None => {
            out.extend_from_slice(raw);
            out.extend_from_slice(&d.first);
            out.extend_from_slice(&d.second);
        }
    }
    let t = d.sample.t;
    resampler.push(k, Stamped { t, v: out });
}

/// One message → its stamp (ns) and values; `None` for a TF message without the frame.
fn decode(
    input: &Input,
    lane: &mut DecodeState,
    m: MessageRef,
    path: &Path,
    fail: &dyn Fn(String) -> RecordError,
) -> Result<Option<(i64, Vec<f64>)>, RecordError> {
    let finite = |what: &str, v: &[f64]| match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(fail(format!(
            "{what}[{i}] is {} (expected a finite number)",
            v[i]
        ))),
        None => Ok(()),
    };
    match &input.kind {
        InputKind::Wrench => {
            let (stamp, v) = cdr_read::wrench_stamped(m.data).map_err(fail)?;
            finite("wrench (force xyz, torque xyz)", &v)?;
            Ok(Some((stamp, v.to_vec())))
        }
        InputKind::Joints { joints, urdf } => {
            let js = match &lane.joint_map {
                Some(map) => {
                    let js = JointStateRef::read(m.data, |i, name| match map.names.get(i) {
                        Some(first) if first == name => Ok(()),
                        _ => Err(format!(
                            "joint name {i} is {name:?}; the first message's names are {:?}",
                            map.names
                        )),
                    })
                    .map_err(fail)?;
                    if js.joints != map.names.len() {
                        return Err(fail(format!(
                            "{} joint names; the first message's are {:?}",
                            js.joints, map.names
                        )));
                    }
                    js
                }
                None => {
                    let mut names = Vec::new();
                    let js = JointStateRef::read(m.data, |_, name| {
                        names.push(name.to_string());
                        Ok(())
                    })
                    .map_err(fail)?;
                    let map = joint_map(&names, js.lengths(), joints, urdf, input, m, path)?;
                    lane.joint_map = Some(map);
                    js
                }
            };
            let map = lane.joint_map.as_ref().expect("set above");
            let n = js.joints;
            let [positions, velocities, efforts] = js.lengths();
            let lengths_ok = positions == n
                && velocities == if map.velocity { n } else { 0 }
                && efforts == if map.effort { n } else { 0 };
            if !lengths_ok {
                return Err(fail(format!(
                    "{n} names but {positions} positions, {velocities} velocities, {efforts} efforts (the first message had {})",
                    [
                        "positions",
                        if map.velocity { "velocities" } else { "" },
                        if map.effort { "efforts" } else { "" }
                    ]
                    .iter()
                    .filter(|s| !s.is_empty())
                    .copied()
                    .collect::<Vec<_>>()
                    .join(", ")
                )));
            }
            // Model order: value of model joint j is at message index map.index[j].
            let mut v = Vec::with_capacity(4 * n);
            for (which, what) in ["position", "velocity", "effort"].iter().enumerate() {
                if js.lengths()[which] == 0 {
                    continue;
                }
                if let Some((i, x)) = js.array(which).enumerate().find(|(_, x)| !x.is_finite()) {
                    return Err(fail(format!(
                        "{what}[{i}] is {x} (expected a finite number)"
                    )));
                }
                v.extend(map.index.iter().map(|&i| js.value(which, i)));
            }
            Ok(Some((js.stamp, v)))
        }
        InputKind::Pose { child } => {
            let (stamp, pose) = match child {
                None => {
                    let p: PoseStamped = ros::decode(m.data).map_err(fail)?;
                    (p.header.stamp.nanos(), p.pose.components())
                }
                Some(frame) => {
                    let tf: TfMessage = ros::decode(m.data).map_err(fail)?;
                    let Some(t) = tf.transforms.iter().find(|t| &t.child_frame_id == frame) else {
                        return Ok(None);
                    };
                    let (p, q) = (t.transform.translation, t.transform.rotation);
                    (t.header.stamp.nanos(), [p.x, p.y, p.z, q.x, q.y, q.z, q.w])
                }
            };
            finite("pose (position xyz, quaternion xyzw)", &pose)?;
            let mut v = pose.to_vec();
            let norm = v[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
            if (norm - 1.0).abs() > 1e-3 {
                return Err(fail(format!("quaternion of norm {norm} (expected 1)")));
            }
            v[3..7].iter_mut().for_each(|x| *x /= norm);
            // Keep the quaternion on the previous one's side, so interpolation and the
            // differentiator see a continuous curve.
            if let Some(prev) = lane.last_quat
                && prev.iter().zip(&v[3..7]).map(|(a, b)| a * b).sum::<f64>() < 0.0
            {
                v[3..7].iter_mut().for_each(|x| *x = -*x);
            }
            lane.last_quat = Some([v[3], v[4], v[5], v[6]]);
            Ok(Some((stamp, v)))
        }
    }
}

/// Matches the first joint-state message's names to the model's joints.
fn joint_map(
    names: &[String],
    [_, velocities, efforts]: [usize; 3],
    joints: &[String],
    urdf: &str,
    input: &Input,
    m: MessageRef,
    path: &Path,
) -> Result<JointMap, RecordError> {
    let err = |reason: String| RecordError::Joint {
        path: path.to_path_buf(),
        topic: input.topic.clone(),
        time: LogTime(m.log_time),
        reason,
        joints: format!("the URDF {urdf} has joints: {}", joints.join(", ")),
    };
    if let Some(unknown) = names.iter().find(|n| !joints.contains(n)) {
        return Err(err(format!(
            "joint {unknown:?} is not a moving joint of the arm"
        )));
    }
    let index = joints
        .iter()
        .map(|j| {
            names
                .iter()
                .position(|n| n == j)
                .ok_or_else(|| err(format!("joint {j:?} is not in the message")))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let n = names.len();
    Ok(JointMap {
        index,
        names: names.to_vec(),
        velocity: velocities == n && n > 0,
        effort: efforts == n && n > 0,
    })
}
