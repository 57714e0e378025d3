//! The analysis of a recording as MCAP (`--mcap OUT.mcap`), stamped with the
//! recording's own tick stamps so that Foxglove plays both files together. Messages are
//! coarm-log's (`InternalForce`, `GraspWrench`, `JointUtilization`); the file appears
//! whole or not at all (coarm-log's `Pending`).
//!
//! | topic | message | what |
//! |---|---|---|
//! | `/internal_force` | `internalforce.InternalForce` | Eq. (9) (`--definitions` with `eq9`) |
//! | `/internal_force/virtual_linkage` | `internalload.InternalLoad` | the virtual linkage's, with its largest squeeze |
//! | `/internal_force/erhart_hirche` | `internalload.InternalLoad` | Erhart–Hirche's |
//! | `/<arm>/wrench_object` | `graspwrench.GraspWrench` | the compensated wrench on the object |
//! | `/<arm>/deviation` | `graspwrench.GraspWrench` | it less the virtual-stick allocation |
//! | `/<arm>/utilization` | `jointutilization.JointUtilization` | replay: τ against the limits |

use crate::carry::CarryTick;
use crate::error::RecordError;
use crate::internal::{EQ9, InternalSample};
use coarm_log::messages::{GraspWrench, InternalForce, JointUtilization};
use coarm_log::{INTERNAL_FORCE_TOPIC, Pending};
use coarm_stick::Wrench;
use foxglove::Encode;
use foxglove::messages::{Timestamp, Vector3};
use mcap::records::MessageHeader;
use nalgebra::Rotation3;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

/// The internal force by one definition other than Eq. (9) at one tick.
#[derive(foxglove::Encode, Debug, Clone, Default, PartialEq)]
pub struct InternalLoad {
    /// Sample time (the message's log time).
    pub timestamp: Timestamp,
    /// The definition: `virtual_linkage` or `erhart_hirche`.
    pub definition: String,
    /// ½ Σ |f_i^int|, N.
    pub force: f64,
    /// The definition's internal moment magnitude, N·m.
    pub moment: f64,
    /// The virtual linkage's max |s_ij| between two grasps (> 0 compresses), N; NaN for
    /// a definition without pairs.
    pub largest_squeeze: f64,
    /// Each arm's internal force f_i^int, world axes, N (scene arm order).
    pub arm_force: Vec<Vector3>,
    /// Each arm's internal moment about its grasp origin, world axes, N·m.
    pub arm_moment: Vec<Vector3>,
}

/// The channel of a definition's internal force: Eq. (9) on `/internal_force`, any other
/// on `/internal_force/<definition>`.
pub fn internal_topic(definition: &str) -> String {
    if definition == EQ9 {
        INTERNAL_FORCE_TOPIC.to_string()
    } else {
        format!("{INTERNAL_FORCE_TOPIC}/{definition}")
    }
}

/// `/<arm>/wrench_object`.
pub fn wrench_object_topic(arm: &str) -> String {
    format!("/{arm}/wrench_object")
}
/// `/<arm>/deviation`.
pub fn deviation_topic(arm: &str) -> String {
    format!("/{arm}/deviation")
}

/// An MCAP file of analysis channels being written.
pub struct AnalysisLog {
    writer: mcap::Writer<BufWriter<File>>,
    pending: Pending,
    path: PathBuf,
    schemas: BTreeMap<String, u16>,
    buf: Vec<u8>,
    sequence: u32,
}

impl AnalysisLog {
    /// Starts the file at `path` (written beside it, renamed by [`AnalysisLog::finish`]).
    pub fn create(path: &Path) -> Result<Self, RecordError> {
        let out = |reason: String| RecordError::Output {
            path: path.to_path_buf(),
            reason,
        };
        let mut pending = Pending::create(path).map_err(|e| out(e.to_string()))?;
        let file = pending.file().try_clone().map_err(|e| out(e.to_string()))?;
        let writer = mcap::Writer::new(BufWriter::with_capacity(1 << 16, file))
            .map_err(|e| out(e.to_string()))?;
        Ok(AnalysisLog {
            writer,
            pending,
            path: path.to_path_buf(),
            schemas: BTreeMap::new(),
            buf: Vec::new(),
            sequence: 0,
        })
    }

    fn fail(&self, e: impl std::fmt::Display) -> RecordError {
        RecordError::Output {
            path: self.path.clone(),
            reason: e.to_string(),
        }
    }

    /// A channel of protobuf messages `T` on `topic`.
    pub fn channel<T: Encode>(&mut self, topic: &str) -> Result<u16, RecordError> {
        let schema = T::get_schema().expect("coarm-log's messages have schemas");
        let id = match self.schemas.get(&schema.name) {
            Some(&id) => id,
            None => {
                let id = self
                    .writer
                    .add_schema(&schema.name, &schema.encoding, &schema.data)
                    .map_err(|e| self.fail(e))?;
                self.schemas.insert(schema.name.clone(), id);
                id
            }
        };
        let encoding = T::get_message_encoding();
        self.writer
            .add_channel(id, topic, &encoding, &BTreeMap::new())
            .map_err(|e| self.fail(e))
    }

    /// Writes `msg` on `channel` at `stamp` (ns since the Unix epoch).
    pub fn write<T: Encode>(
        &mut self,
        channel: u16,
        stamp: i64,
        msg: &T,
    ) -> Result<(), RecordError> {
        let ns = u64::try_from(stamp)
            .map_err(|_| self.fail(format!("stamp {stamp} ns is before 1970")))?;
        self.buf.clear();
        msg.encode(&mut self.buf).expect("protobuf into memory");
        self.writer
            .write_to_known_channel(
                &MessageHeader {
                    channel_id: channel,
                    sequence: self.sequence,
                    log_time: ns,
                    publish_time: ns,
                },
                &self.buf,
            )
            .map_err(|e| self.fail(e))?;
        self.sequence = self.sequence.wrapping_add(1);
        Ok(())
    }

    /// Closes the file and puts it in place; its size in bytes.
    pub fn finish(mut self) -> Result<u64, RecordError> {
        self.writer.finish().map_err(|e| self.fail(e))?;
        drop(self.writer);
        self.pending.commit().map_err(|e| RecordError::Output {
            path: self.path.clone(),
            reason: e.to_string(),
        })
    }
}

/// Protobuf timestamp of a stamp in ns (clamped at 0).
pub fn timestamp(stamp: i64) -> Timestamp {
    let ns = stamp.max(0) as u64;
    Timestamp::new((ns / 1_000_000_000) as u32, (ns % 1_000_000_000) as u32)
}

fn v3(v: &nalgebra::Vector3<f64>) -> Vector3 {
    Vector3 {
        x: v.x,
        y: v.y,
        z: v.z,
    }
}

/// A `GraspWrench` of a world-axes wrench, also given in the grasp axes `grasp`.
fn grasp_wrench(stamp: i64, w: &Wrench, grasp: &Rotation3<f64>) -> GraspWrench {
    let local = w.rotated(&grasp.inverse());
    GraspWrench {
        timestamp: timestamp(stamp),
        frame_id: coarm_log::WORLD.to_string(),
        force: v3(&w.force),
        moment: v3(&w.moment),
        force_grasp: v3(&local.force),
        moment_grasp: v3(&local.moment),
    }
}

/// The channels of `coarm internal --mcap`.
pub struct InternalChannels {
    /// Per definition: its name (`eq9` writes `InternalForce`) and channel.
    definitions: Vec<(&'static str, u16)>,
    wrench: Vec<u16>,
    deviation: Vec<u16>,
}

impl InternalChannels {
    /// One channel per definition ([`internal_topic`]) and two per arm.
    pub fn new(
        log: &mut AnalysisLog,
        definitions: &[&'static str],
        arms: &[String],
    ) -> Result<Self, RecordError> {
        let mut d = Vec::new();
        for &name in definitions {
            let topic = internal_topic(name);
            let channel = if name == EQ9 {
                log.channel::<InternalForce>(&topic)?
            } else {
                log.channel::<InternalLoad>(&topic)?
            };
            d.push((name, channel));
        }
        let mut wrench = Vec::new();
        let mut deviation = Vec::new();
        for arm in arms {
            wrench.push(log.channel::<GraspWrench>(&wrench_object_topic(arm))?);
            deviation.push(log.channel::<GraspWrench>(&deviation_topic(arm))?);
        }
        Ok(InternalChannels {
            definitions: d,
            wrench,
            deviation,
        })
    }

    /// Writes one tick.
    pub fn write(
        &self,
        log: &mut AnalysisLog,
        c: &CarryTick,
        s: &InternalSample,
    ) -> Result<(), RecordError> {
        let stamp = c.tick.stamp;
        for ((&(name, ch), v), arms) in self.definitions.iter().zip(&s.values).zip(&s.arm_wrenches)
        {
            if name == EQ9 {
                let msg = InternalForce {
                    timestamp: timestamp(stamp),
                    force: v.force,
                    moment: v.moment,
                };
                log.write(ch, stamp, &msg)?;
            } else {
                let msg = InternalLoad {
                    timestamp: timestamp(stamp),
                    definition: name.to_string(),
                    force: v.force,
                    moment: v.moment,
                    largest_squeeze: v.largest_squeeze.unwrap_or(f64::NAN),
                    arm_force: arms.iter().map(|w| v3(&w.force)).collect(),
                    arm_moment: arms.iter().map(|w| v3(&w.moment)).collect(),
                };
                log.write(ch, stamp, &msg)?;
            }
        }
        for (k, arm) in c.arms.iter().enumerate() {
            let rot = arm.grasp.rotation.to_rotation_matrix();
            log.write(
                self.wrench[k],
                stamp,
                &grasp_wrench(stamp, &arm.on_object, &rot),
            )?;
            let d = &s.deviations[k];
            let dw = Wrench::new(d.force.into(), d.moment.into());
            log.write(self.deviation[k], stamp, &grasp_wrench(stamp, &dw, &rot))?;
        }
        Ok(())
    }
}

/// A `JointUtilization` of torques `tau` against `limits` (NaN where none).
pub fn utilization(stamp: i64, names: &[String], tau: &[f64], limits: &[f64]) -> JointUtilization {
    let utilization: Vec<f64> = tau.iter().zip(limits).map(|(t, l)| t.abs() / l).collect();
    JointUtilization {
        timestamp: timestamp(stamp),
        name: names.to_vec(),
        max: utilization
            .iter()
            .copied()
            .filter(|u| u.is_finite())
            .fold(0.0, f64::max),
        utilization,
        effort: tau.to_vec(),
        effort_limit: limits.to_vec(),
    }
}
