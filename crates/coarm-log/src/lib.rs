//! A carry written for people to look at: an MCAP file that Foxglove and Rerun open
//! (the arms moving with the object, the grasp wrenches as arrows, the joint torques
//! against their limits), a Foxglove layout for it, and with the cargo feature `rerun`
//! a native Rerun recording. It consumes the samples of a [`coarm_carry::Run`] and
//! computes nothing physical but the internal force of Eq. (9) (by coarm-stick).
//!
//! Channels (all timestamps = [`LogOptions::epoch_ns`] + simulated time, the same in
//! log time, publish time and each message's own stamp):
//!
//! | topic | schema (encoding) | what |
//! |---|---|---|
//! | `/<arm>/robot_description` | `std_msgs/msg/String` (cdr) | the arm's URDF, robot `<arm>`, links and joints `<arm>/…`; once |
//! | `/object/robot_description` | `std_msgs/msg/String` (cdr) | the object's box as a one-link URDF (link `object`); once, if the scene has `box` |
//! | `/tf` | `foxglove.FrameTransforms` (protobuf) | `tf#/`→`world`, `world`→`object`, `world`→`<arm>/<root>`, every joint parent→child, `object`→`<arm>/grasp` |
//! | `/scene` | `foxglove.SceneUpdate` (protobuf) | the object box (frame `object`), each arm's force and moment arrows (frame `world`) |
//! | `/<arm>/joint_states` | `sensor_msgs/msg/JointState` (cdr) | q, q̇, τ (effort) |
//! | `/<arm>/wrench` | `graspwrench.GraspWrench` (protobuf) | the grasp wrench, world and grasp axes |
//! | `/<arm>/utilization` | `jointutilization.JointUtilization` (protobuf) | \|τ\|/τ_max per joint |
//! | `/internal_force` | `internalforce.InternalForce` (protobuf) | Eq. (9) on the arms' wrenches |

#![warn(missing_docs)]

pub mod frames;
mod layout;
#[cfg(feature = "rerun")]
pub mod live;
mod mcap_log;
pub mod messages;
mod output;
pub mod ros;
#[cfg(feature = "rerun")]
mod rrd;
pub mod urdf;

pub use frames::{ArmFrames, JointFrame, JointMotion, OBJECT, RERUN_ROOT, WORLD, carry_frames};
pub use layout::foxglove_layout;
pub use mcap_log::{
    INTERNAL_FORCE_TOPIC, McapLog, OBJECT_DESCRIPTION_TOPIC, SCENE_TOPIC, TF_TOPIC,
    description_topic, joint_states_topic, utilization_topic, wrench_topic,
};
pub use output::Pending;
#[cfg(feature = "rerun")]
pub use rrd::RrdLog;

use coarm_carry::{CarryError, Rig, Run};
use coarm_scene::Scene;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

/// 2026-01-01T00:00:00Z in nanoseconds since the Unix epoch: simulated time 0 in a log.
pub const DEFAULT_EPOCH_NS: u64 = 1_767_225_600_000_000_000;

/// Whether this build can write Rerun recordings (cargo feature `rerun`).
pub const RERUN: bool = cfg!(feature = "rerun");

/// Something that stopped a log; no output file was written.
#[derive(Debug, thiserror::Error)]
pub enum LogError {
    /// The carry could not be evaluated (bad scene, an arm that cannot follow, …).
    #[error(transparent)]
    Carry(#[from] CarryError),
    /// Reading or writing a file.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The MCAP writer.
    #[error("MCAP: {0}")]
    Mcap(#[from] mcap::McapError),
    /// A URDF that could not be rewritten for the log.
    #[error("{0}")]
    Urdf(String),
    /// Names that would collide in a viewer.
    #[error("{0}")]
    Name(String),
    /// A sample time that the log's clock cannot hold.
    #[error("t = {0} s: epoch + t is not a time a log can hold (0 .. 2038-01-19 for ROS 2 stamps)")]
    Time(f64),
    /// A Rerun recording was asked of a build without the `rerun` feature, or failed.
    #[error("{0}")]
    Rerun(String),
    /// Stopped by the user (Ctrl-C).
    #[error("interrupted: no output written")]
    Interrupted,
}

/// Lengths of the wrench arrows in the viewers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArrowScale {
    /// Metres of arrow per newton.
    pub force: f64,
    /// Metres of arrow per newton-metre.
    pub moment: f64,
}

impl Default for ArrowScale {
    /// 1 cm per N and 2 cm per N·m: the paper's 9–23 N and 5–14 N·m become 9–28 cm
    /// arrows beside a 1.2 m board.
    fn default() -> Self {
        ArrowScale {
            force: 0.01,
            moment: 0.02,
        }
    }
}

/// How a log is written.
#[derive(Debug, Clone, PartialEq)]
pub struct LogOptions {
    /// Log time of simulated time 0, ns since the Unix epoch.
    pub epoch_ns: u64,
    /// Arrow lengths.
    pub arrows: ArrowScale,
    /// Roots that `package://` mesh URLs are looked for under (see
    /// [`coarm_robot::PackagePath`]); meshes found are published as `file://` URLs.
    pub package_path: Vec<std::path::PathBuf>,
}

impl Default for LogOptions {
    fn default() -> Self {
        LogOptions {
            epoch_ns: DEFAULT_EPOCH_NS,
            arrows: ArrowScale::default(),
            package_path: Vec::new(),
        }
    }
}

/// Log time (ns since the Unix epoch) of simulated time `t` (s): `epoch_ns` + t, to the
/// nearest nanosecond; an error when that is before 1970 or past what ROS 2 stamps hold.
pub fn nanos_at(epoch_ns: u64, t: f64) -> Result<u64, LogError> {
    let ns = epoch_ns as f64 + (t * 1e9).round();
    let limit = i32::MAX as f64 * 1e9;
    if !(t.is_finite() && ns >= 0.0 && ns < limit) {
        return Err(LogError::Time(t));
    }
    let offset = (t * 1e9).round() as i128;
    Ok((epoch_ns as i128 + offset) as u64)
}

/// Where a log goes.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Outputs {
    /// The MCAP file.
    pub mcap: PathBuf,
    /// A Foxglove layout for it.
    pub layout: Option<PathBuf>,
    /// A Rerun recording (needs the `rerun` feature).
    pub rrd: Option<PathBuf>,
}

/// What a log wrote.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Written {
    /// Samples logged.
    pub samples: u64,
    /// Size of the MCAP file, bytes.
    pub mcap_bytes: u64,
    /// Size of the layout file, bytes.
    pub layout_bytes: Option<u64>,
    /// Size of the Rerun recording, bytes.
    pub rrd_bytes: Option<u64>,
}

/// Evaluates the carry of `scene` by `rigs` with shares `xi` every `dt` and writes it to
/// `outputs`. Every output is written to a temporary file beside it and renamed when the
/// whole carry is written; on an error, or when `cancel` turns true (checked before each
/// sample), nothing is left and existing files keep their contents.
// One function on purpose: the Rerun recording (feature `rerun`) steps along with the
// MCAP file at each stage (create, every sample, finish, commit); split apart, each piece
// would carry both outputs and their cfg gates.
pub fn log_carry(
    scene: &Scene,
    rigs: &[Rig],
    xi: &[f64],
    dt: f64,
    outputs: &Outputs,
    options: &LogOptions,
    cancel: &AtomicBool,
) -> Result<Written, LogError> {
    if outputs.rrd.is_some() && !RERUN {
        return Err(LogError::Rerun(
            "--rrd: this coarm was built without Rerun; build it with `--features rerun`".into(),
        ));
    }
    let frames = carry_frames(scene, rigs)?;
    let mut run = Run::new(scene, rigs, xi, dt)?;
    nanos_at(options.epoch_ns, scene.trajectory.start())?;
    nanos_at(options.epoch_ns, scene.trajectory.end())?;

    let layout = match &outputs.layout {
        Some(path) => Some(pending_layout(path, &frames)?),
        None => None,
    };
    let mut mcap_file = Pending::create(&outputs.mcap)?;
    #[cfg(feature = "rerun")]
    let mut rrd = match &outputs.rrd {
        Some(path) => {
            let p = Pending::create(path)?;
            let log = RrdLog::new(p.path(), scene, &frames, options)?;
            // The recording closes its file before the pending file is deleted.
            Some((log, p))
        }
        None => None,
    };
    let mcap_path = outputs.mcap.clone();
    let at_mcap = |e: LogError| match e {
        LogError::Mcap(m) => LogError::Io {
            path: mcap_path.clone(),
            source: std::io::Error::other(m.to_string()),
        },
        other => other,
    };
    let mut log = McapLog::new(
        BufWriter::with_capacity(1 << 16, mcap_file.file()),
        scene,
        rigs,
        xi,
        frames,
        options,
    )
    .map_err(at_mcap)?;
    let mut samples = 0;
    loop {
        if cancel.load(Ordering::Relaxed) {
            return Err(LogError::Interrupted);
        }
        let Some(sample) = run.next_sample()? else {
            break;
        };
        log.write_sample(sample).map_err(at_mcap)?;
        #[cfg(feature = "rerun")]
        if let Some((r, _)) = &mut rrd {
            r.write_sample(sample)?;
        }
        samples += 1;
    }
    log.finish()
        .map_err(at_mcap)?
        .flush()
        .map_err(|source| LogError::Io {
            path: outputs.mcap.clone(),
            source,
        })?;
    #[cfg(feature = "rerun")]
    let rrd = match rrd {
        Some((r, p)) => {
            r.finish()?;
            Some(p)
        }
        None => None,
    };
    if cancel.load(Ordering::Relaxed) {
        return Err(LogError::Interrupted);
    }
    let mcap_bytes = mcap_file.commit()?;
    #[cfg(feature = "rerun")]
    let rrd_bytes = rrd.map(Pending::commit).transpose()?;
    #[cfg(not(feature = "rerun"))]
    let rrd_bytes = None;
    let layout_bytes = layout.map(Pending::commit).transpose()?;
    Ok(Written {
        samples,
        mcap_bytes,
        layout_bytes,
        rrd_bytes,
    })
}

/// The Foxglove layout of `frames`, written to a pending file at `path`.
fn pending_layout(path: &Path, frames: &[ArmFrames]) -> Result<Pending, LogError> {
    let mut p = Pending::create(path)?;
    let text = serde_json::to_string_pretty(&foxglove_layout(frames)).expect("a layout is JSON");
    p.file()
        .write_all(text.as_bytes())
        .map_err(|source| LogError::Io {
            path: path.to_path_buf(),
            source,
        })?;
    Ok(p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_time_is_the_epoch_plus_simulated_time_to_the_nanosecond() {
        assert_eq!(nanos_at(DEFAULT_EPOCH_NS, 0.0).unwrap(), DEFAULT_EPOCH_NS);
        assert_eq!(
            nanos_at(DEFAULT_EPOCH_NS, 0.01).unwrap(),
            DEFAULT_EPOCH_NS + 10_000_000
        );
        assert_eq!(
            nanos_at(DEFAULT_EPOCH_NS, 3.2).unwrap(),
            DEFAULT_EPOCH_NS + 3_200_000_000
        );
        assert_eq!(nanos_at(5, -5e-9).unwrap(), 0);
        assert!(nanos_at(0, -1.0).is_err());
        assert!(nanos_at(DEFAULT_EPOCH_NS, 1e12).is_err());
        assert!(nanos_at(DEFAULT_EPOCH_NS, f64::NAN).is_err());
    }
}
