//! The carry streamed to a Rerun viewer as it is evaluated (feature `rerun`): the same
//! entities as the `.rrd` recording of [`RrdLog`], sent over gRPC.

use crate::{LogError, LogOptions, RrdLog, carry_frames, nanos_at, rrd::APPLICATION};
use coarm_carry::{Rig, Run};
use coarm_scene::Scene;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// How long a viewer may take to receive a whole carry once it is sent.
pub const FLUSH_TIMEOUT: Duration = Duration::from_secs(10);

/// Which viewer a live carry goes to.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Viewer {
    /// A viewer (or gRPC proxy) at this URL, e.g. `rerun+http://127.0.0.1:9876/proxy`.
    Connect(String),
    /// The viewer listening on Rerun's default port, or a new one started from the
    /// `rerun` program on PATH.
    Spawn,
}

/// A new recording of `scene` going to `viewer`, one per stream so that the viewer
/// shows each edit of the scene as its own recording.
pub fn viewer_stream(viewer: &Viewer, scene: &Scene) -> Result<rerun::RecordingStream, LogError> {
    let builder = rerun::RecordingStreamBuilder::new(APPLICATION).recording_name(&scene.name);
    match viewer {
        Viewer::Connect(url) => {
            reachable(url)?;
            builder.connect_grpc_opts(url.clone())
        }
        Viewer::Spawn => builder.spawn(),
    }
    .map_err(|e| LogError::Rerun(format!("Rerun viewer: {e}")))
}

/// How long a viewer's address may take to accept a connection.
const CONNECT_TIMEOUT: Duration = Duration::from_secs(3);

/// Whether something listens at the host and port of a viewer URL
/// (`rerun+http://HOST:PORT/proxy`): the SDK's client retries a missing viewer for ever
/// and blocks the stream once its queue is full, so a missing one is told first.
fn reachable(url: &str) -> Result<(), LogError> {
    use std::net::{TcpStream, ToSocketAddrs};
    let authority = url
        .split_once("://")
        .map_or(url, |(_, rest)| rest)
        .split('/')
        .next()
        .unwrap_or_default();
    let addr = authority
        .to_socket_addrs()
        .ok()
        .and_then(|mut a| a.next())
        .ok_or_else(|| {
            LogError::Rerun(format!(
                "--live {url}: expected rerun+http://HOST:PORT/proxy, found no HOST:PORT"
            ))
        })?;
    TcpStream::connect_timeout(&addr, CONNECT_TIMEOUT)
        .map(drop)
        .map_err(|e| {
            LogError::Rerun(format!(
                "--live {url}: no Rerun viewer at {addr} ({e}); start one with `rerun`, or give the address of a running one"
            ))
        })
}

/// Evaluates the carry every `dt` and logs each sample to `rec` as it comes; then waits
/// up to [`FLUSH_TIMEOUT`] for the data to leave. Returns the samples sent; stops with
/// [`LogError::Interrupted`] when `cancel` turns true (checked before each sample).
pub fn stream_carry(
    rec: rerun::RecordingStream,
    scene: &Scene,
    rigs: &[Rig],
    xi: &[f64],
    dt: f64,
    options: &LogOptions,
    cancel: &AtomicBool,
) -> Result<u64, LogError> {
    let frames = carry_frames(scene, rigs)?;
    let mut run = Run::new(scene, rigs, xi, dt)?;
    nanos_at(options.epoch_ns, scene.trajectory.start())?;
    nanos_at(options.epoch_ns, scene.trajectory.end())?;
    let mut log = RrdLog::to_stream(rec, scene, &frames, options)?;
    let mut samples = 0;
    while let Some(sample) = run.next_sample()? {
        if cancel.load(Ordering::Relaxed) {
            return Err(LogError::Interrupted);
        }
        log.write_sample(sample)?;
        samples += 1;
    }
    log.finish_within(FLUSH_TIMEOUT)?;
    Ok(samples)
}
