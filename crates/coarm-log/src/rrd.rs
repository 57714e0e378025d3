//! The carry as a native Rerun recording: the arms as lines through their link frames,
//! the object box, the wrench arrows, and plots of torques, utilisation and internal force.

use crate::frames::ArmFrames;
use crate::{ArrowScale, LogError, LogOptions};
use coarm_carry::Sample;
use coarm_scene::Scene;
use nalgebra::{Isometry3, Vector3};
use std::path::Path;

/// The application id of coarm's recordings.
pub const APPLICATION: &str = "coarm";

/// Timeline of simulated time (s).
const SIM_TIME: &str = "sim_time";

/// Writes a carry, sample by sample, to an `.rrd` file.
pub struct RrdLog {
    rec: rerun::RecordingStream,
    frames: Vec<ArmFrames>,
    object_box: Option<Vector3<f64>>,
    scale: ArrowScale,
    epoch_ns: u64,
    poses: Vec<Isometry3<f64>>,
}

fn rerun_error(e: impl std::fmt::Display) -> LogError {
    LogError::Rerun(format!("Rerun: {e}"))
}

fn f32x3(v: &Vector3<f64>) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

impl RrdLog {
    /// A recording written to `path`, with the series names and colours set once.
    pub fn new(
        path: &Path,
        scene: &Scene,
        frames: &[ArmFrames],
        options: &LogOptions,
    ) -> Result<RrdLog, LogError> {
        let rec = rerun::RecordingStreamBuilder::new(APPLICATION)
            .save(path)
            .map_err(rerun_error)?;
        RrdLog::to_stream(rec, scene, frames, options)
    }

    /// The carry logged to `rec` (a file, a viewer, memory), with the series names and
    /// colours set once.
    pub fn to_stream(
        rec: rerun::RecordingStream,
        scene: &Scene,
        frames: &[ArmFrames],
        options: &LogOptions,
    ) -> Result<RrdLog, LogError> {
        rec.log_static("world", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP())
            .map_err(rerun_error)?;
        // One plot per arm and quantity, one line per joint.
        for f in frames {
            let names = f.joint_names.iter().map(String::as_str);
            for what in ["torque", "utilization"] {
                rec.log_static(
                    format!("{what}/{}", f.arm),
                    &rerun::SeriesLines::new().with_names(names.clone()),
                )
                .map_err(rerun_error)?;
            }
        }
        Ok(RrdLog {
            rec,
            frames: frames.to_vec(),
            object_box: scene.object_box,
            scale: options.arrows,
            epoch_ns: options.epoch_ns,
            poses: Vec::new(),
        })
    }

    /// Logs one sample at its simulated time.
    pub fn write_sample(&mut self, sample: &Sample) -> Result<(), LogError> {
        let rec = &self.rec;
        let t = sample.object.t;
        rec.set_duration_secs(SIM_TIME, t);
        rec.set_timestamp_nanos_since_epoch("log_time", crate::nanos_at(self.epoch_ns, t)? as i64);
        let object = sample.object.pose();
        if let Some(size) = self.object_box {
            let q = object.rotation;
            rec.log(
                "world/object",
                &rerun::Boxes3D::from_centers_and_sizes(
                    [f32x3(&object.translation.vector)],
                    [f32x3(&size)],
                )
                .with_quaternions([rerun::Quaternion::from_xyzw([
                    q.i as f32, q.j as f32, q.k as f32, q.w as f32,
                ])])
                .with_fill_mode(rerun::FillMode::Solid)
                .with_colors([rerun::Color::from_unmultiplied_rgba(217, 158, 82, 200)]),
            )
            .map_err(rerun_error)?;
        }
        for (f, a) in self.frames.iter().zip(&sample.arms) {
            f.link_poses(a.q.as_slice(), &mut self.poses);
            let mut points = Vec::with_capacity(self.poses.len() + 1);
            points.push(f32x3(&f.base.translation.vector));
            points.extend(self.poses.iter().map(|p| f32x3(&p.translation.vector)));
            rec.log(
                format!("world/{}/links", f.arm),
                &rerun::LineStrips3D::new([points]).with_radii([0.025f32]),
            )
            .map_err(rerun_error)?;
            let origin = f32x3(&(object * f.grasp_in_object).translation.vector);
            let w = &a.wrench_world;
            rec.log(
                format!("world/{}/force", f.arm),
                &rerun::Arrows3D::from_vectors([f32x3(&(w.force * self.scale.force))])
                    .with_origins([origin])
                    .with_colors([rerun::Color::from_rgb(230, 51, 38)]),
            )
            .map_err(rerun_error)?;
            rec.log(
                format!("world/{}/moment", f.arm),
                &rerun::Arrows3D::from_vectors([f32x3(&(w.moment * self.scale.moment))])
                    .with_origins([origin])
                    .with_colors([rerun::Color::from_rgb(51, 115, 242)]),
            )
            .map_err(rerun_error)?;
            rec.log(
                format!("torque/{}", f.arm),
                &rerun::Scalars::new(a.tau.iter().copied()),
            )
            .map_err(rerun_error)?;
            // |τ| / τ_max; NaN (a gap) for a joint without an effort limit.
            let utilization = a
                .tau
                .iter()
                .zip(&f.effort_limits)
                .map(|(t, l)| l.map_or(f64::NAN, |l| t.abs() / l));
            rec.log(
                format!("utilization/{}", f.arm),
                &rerun::Scalars::new(utilization),
            )
            .map_err(rerun_error)?;
        }
        Ok(())
    }

    /// Flushes the recording to its file and closes it.
    pub fn finish(self) -> Result<(), LogError> {
        self.finish_within(std::time::Duration::MAX)
    }

    /// Flushes the recording, waiting at most `timeout` (a viewer that does not take
    /// the stream: an error), and closes it.
    pub fn finish_within(self, timeout: std::time::Duration) -> Result<(), LogError> {
        self.rec.flush_with_timeout(timeout).map_err(rerun_error)?;
        drop(self.rec);
        Ok(())
    }
}
