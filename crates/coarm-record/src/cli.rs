//! The command-line forms `coarm internal RUN.mcap --scene SCENE` and
//! `coarm replay RUN.mcap --scene SCENE`, ready to be wired into the `coarm` binary.

use crate::carry::MotionSource;
use crate::clock::Ticks;
use crate::error::RecordError;
use crate::internal::{Definition, InternalDefinition, InternalOptions, analyse_internal};
use crate::output::{AnalysisLog, InternalChannels, utilization};
use crate::pipeline::{PassOptions, Stamp};
use crate::replay::replay;
use coarm_log::messages::JointUtilization;
use coarm_log::utilization_topic;
use coarm_scene::Scene;
use std::path::PathBuf;

/// The recording and its scene (shared by `internal` and `replay`).
#[derive(clap::Args, Debug, Clone)]
pub struct ReadArgs {
    /// The recording: a ROS 2 bag in MCAP.
    pub recording: PathBuf,
    /// The scene file (TOML) with each arm's `ft` table.
    #[arg(long)]
    pub scene: PathBuf,
    /// How to read it.
    #[command(flatten)]
    pub options: ReadOptions,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// How a recording is read and where its analysis goes.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct ReadOptions {
    /// Which stamp places a message on the clock.
    #[arg(long, value_enum, default_value_t = Stamp::Header)]
    pub stamp: Stamp,
    /// A fixed clock rate (Hz) instead of the union of the wrench topics' stamps.
    #[arg(long, value_name = "HZ")]
    pub rate: Option<f64>,
    /// Samples further apart than this (s) are not interpolated between; the gap is reported.
    #[arg(long, default_value_t = 0.05, value_name = "S")]
    pub max_gap: f64,
    /// How long (s) a message waits for earlier stamps logged after it.
    #[arg(long, default_value_t = 0.05, value_name = "S")]
    pub reorder_window: f64,
    /// Stamp of recording time 0 (ns since the Unix epoch; default: the first message's).
    #[arg(long, value_name = "NS")]
    pub epoch: Option<i64>,
    /// Savitzky–Golay half-width for q̇, q̈ and pose derivatives (samples either side).
    #[arg(long, default_value_t = crate::smooth::DEFAULT_HALF_WIDTH)]
    pub sg_half: usize,
    /// Savitzky–Golay polynomial order (≥ 2).
    #[arg(long, default_value_t = crate::smooth::DEFAULT_ORDER)]
    pub sg_order: usize,
    /// Also write the analysis as MCAP channels stamped like the recording.
    #[arg(long, value_name = "OUT.mcap")]
    pub mcap: Option<PathBuf>,
}

impl ReadOptions {
    /// The argument ids of these options (for a command that offers them beside another form).
    pub const IDS: [&'static str; 8] = [
        "stamp",
        "rate",
        "max_gap",
        "reorder_window",
        "epoch",
        "sg_half",
        "sg_order",
        "mcap",
    ];

    /// The pass options these arguments ask for.
    pub fn pass(&self) -> Result<PassOptions, RecordError> {
        let bad = |what: String| Err(RecordError::Scene(what));
        if self.sg_order < 2 || 2 * self.sg_half <= self.sg_order {
            return bad(format!(
                "--sg-order {} --sg-half {}: expected an order ≥ 2 below the window 2·half + 1",
                self.sg_order, self.sg_half
            ));
        }
        let ticks = match self.rate {
            None => Ticks::Union,
            Some(hz) if hz.is_finite() && hz > 0.0 && hz <= 1e9 => {
                Ticks::Period((1e9 / hz).round() as i64)
            }
            Some(hz) => return bad(format!("--rate {hz}: expected a rate in (0, 1e9] Hz")),
        };
        for (name, v) in [
            ("--max-gap", self.max_gap),
            ("--reorder-window", self.reorder_window),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(format!("{name} {v}: expected a duration ≥ 0 (s)"));
            }
        }
        Ok(PassOptions {
            stamp: self.stamp,
            ticks,
            max_gap: (self.max_gap * 1e9).round() as i64,
            reorder_window: (self.reorder_window * 1e9).round() as i64,
            sg_half: self.sg_half,
            sg_order: self.sg_order,
            epoch: self.epoch,
            until: None,
        })
    }
}

impl ReadArgs {
    fn scene(&self) -> Result<Scene, RecordError> {
        Scene::load(&self.scene).map_err(|e| RecordError::Scene(e.to_string()))
    }
}

/// Where `internal` takes the object's motion from.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MotionArg {
    /// The scene's trajectory.
    #[default]
    Trajectory,
    /// The arms' forward kinematics of their recorded joint states.
    Kinematics,
    /// A pose topic (`--pose-topic`).
    Topic,
}

/// Arguments of `coarm internal RUN.mcap --scene SCENE`.
#[derive(clap::Args, Debug, Clone)]
pub struct InternalArgs {
    /// The recording and how to read it.
    #[command(flatten)]
    pub read: ReadArgs,
    /// What to compute.
    #[command(flatten)]
    pub analysis: AnalysisArgs,
}

/// What `coarm internal RUN.mcap` computes.
#[derive(clap::Args, Debug, Clone)]
pub struct AnalysisArgs {
    /// The definitions of the internal force to report, comma-separated, in this order.
    #[arg(
        long,
        value_enum,
        value_delimiter = ',',
        default_values_t = Definition::ALL,
        value_name = "LIST"
    )]
    pub definitions: Vec<Definition>,
    /// Where the object's motion comes from.
    #[arg(long, value_enum, default_value_t = MotionArg::Trajectory)]
    pub motion: MotionArg,
    /// With `--motion topic`: a `geometry_msgs/msg/PoseStamped` topic of the object in
    /// world, or a `tf2_msgs/msg/TFMessage` topic with `--object-frame`.
    #[arg(long)]
    pub pose_topic: Option<String>,
    /// The object's child frame in a TFMessage pose topic.
    #[arg(long)]
    pub object_frame: Option<String>,
}

impl AnalysisArgs {
    /// The argument ids of these options (for a command that offers them beside another form).
    pub const IDS: [&'static str; 4] = ["definitions", "motion", "pose_topic", "object_frame"];
}

/// Runs `coarm internal RUN.mcap`: prints the summary (or JSON) and returns it.
pub fn run_internal(args: &InternalArgs) -> Result<crate::internal::InternalReport, RecordError> {
    let scene = args.read.scene()?;
    let a = &args.analysis;
    let motion = match (a.motion, &a.pose_topic, &a.object_frame) {
        (MotionArg::Trajectory, None, None) => MotionSource::Trajectory,
        (MotionArg::Kinematics, None, None) => MotionSource::Kinematics,
        (MotionArg::Topic, Some(t), None) => MotionSource::PoseTopic(t.clone()),
        (MotionArg::Topic, Some(t), Some(f)) => MotionSource::TfTopic {
            topic: t.clone(),
            child: f.clone(),
        },
        _ => {
            return Err(RecordError::Scene(
                "--pose-topic (and --object-frame for a TFMessage topic) go with --motion topic, which needs --pose-topic".into(),
            ));
        }
    };
    let options = InternalOptions {
        pass: args.read.options.pass()?,
        motion,
    };
    let mut chosen: Vec<Definition> = Vec::new();
    for d in &a.definitions {
        if !chosen.contains(d) {
            chosen.push(*d);
        }
    }
    let mut definitions: Vec<Box<dyn InternalDefinition>> =
        chosen.iter().map(|d| d.build(scene.arms.len())).collect();
    let names: Vec<&str> = definitions.iter().map(|d| d.name()).collect();
    let arms: Vec<String> = scene.arms.iter().map(|a| a.name.clone()).collect();
    let mut log = match &args.read.options.mcap {
        Some(path) => {
            let mut log = AnalysisLog::create(path)?;
            let channels = InternalChannels::new(&mut log, &names, &arms)?;
            Some((log, channels))
        }
        None => None,
    };
    let report = analyse_internal(
        &args.read.recording,
        &scene,
        &options,
        &mut definitions,
        |c, s| match &mut log {
            Some((log, channels)) => channels.write(log, c, s),
            None => Ok(()),
        },
    )?;
    conclude(log, args.read.json, &report, |report| {
        println!(
            "{}: {} ticks of {} (ξ = {:?})",
            report.scene,
            report.samples,
            args.read.recording.display(),
            report.xi
        );
        for d in &report.definitions {
            println!(
                "  {}: max |F_in| = {:.4} N at t = {:.3} s, RMS {:.4} N; max |N_in| = {:.4} N·m at t = {:.3} s, RMS {:.4} N·m",
                d.name,
                d.force.max,
                d.force.t_max,
                d.force.rms,
                d.moment.max,
                d.moment.t_max,
                d.moment.rms
            );
            if let Some(s) = &d.largest_squeeze {
                println!(
                    "  {}: largest squeeze between two grasps max {:.4} N at t = {:.3} s, RMS {:.4} N",
                    d.name, s.max, s.t_max, s.rms
                );
            }
        }
        for a in &report.arms {
            println!(
                "  {}: deviation from the virtual stick: max |Δf| = {:.4} N at t = {:.3} s, max |Δn| = {:.4} N·m at t = {:.3} s; bias f = {:?} N, n = {:?} N·m",
                a.name,
                a.deviation_force.max,
                a.deviation_force.t_max,
                a.deviation_moment.max,
                a.deviation_moment.t_max,
                a.bias[0],
                a.bias[1]
            );
        }
        if let Some((d, angle)) = &report.spread {
            println!(
                "  spread between the arms' object poses: max {:.4} m at t = {:.3} s, {:.4} rad at t = {:.3} s",
                d.max, d.t_max, angle.max, angle.t_max
            );
        }
        print_pass(&report.pass);
    })?;
    Ok(report)
}

/// Arguments of `coarm replay RUN.mcap --scene SCENE`.
#[derive(clap::Args, Debug, Clone)]
pub struct ReplayArgs {
    /// The recording and how to read it.
    #[command(flatten)]
    pub read: ReadArgs,
}

/// Runs `coarm replay RUN.mcap`: prints the per-joint report (or JSON) and returns it.
pub fn run_replay(args: &ReplayArgs) -> Result<crate::replay::ReplayReport, RecordError> {
    let scene = args.read.scene()?;
    let rigs = coarm_carry::rigs(&scene)?;
    let mut log = match &args.read.options.mcap {
        Some(path) => {
            let mut log = AnalysisLog::create(path)?;
            let channels = scene
                .arms
                .iter()
                .map(|a| log.channel::<JointUtilization>(&utilization_topic(&a.name)))
                .collect::<Result<Vec<_>, _>>()?;
            Some((log, channels))
        }
        None => None,
    };
    let joints: Vec<(Vec<String>, Vec<f64>)> = rigs
        .iter()
        .map(|r| {
            let j = r.model.joints();
            (
                j.iter().map(|j| j.name.clone()).collect(),
                j.iter()
                    .map(|j| j.limits.effort.unwrap_or(f64::NAN))
                    .collect(),
            )
        })
        .collect();
    let report = replay(
        &args.read.recording,
        &scene,
        &args.read.options.pass()?,
        |tick, tau| {
            let Some((log, channels)) = &mut log else {
                return Ok(());
            };
            for ((&ch, (names, limits)), tau) in channels.iter().zip(&joints).zip(tau) {
                log.write(ch, tick.stamp, &utilization(tick.stamp, names, tau, limits))?;
            }
            Ok(())
        },
    )?;
    conclude(log, args.read.json, &report, |report| {
        println!(
            "{}: {} ticks; q̈ by Savitzky–Golay, window {} samples, order {}",
            report.scene, report.samples, report.differentiator.0, report.differentiator.1
        );
        for arm in &report.arms {
            println!("  {}:", arm.name);
            for j in &arm.joints {
                let limit = j.limit.map_or("—".into(), |l| format!("{l:.2}"));
                let use_ = j
                    .utilization
                    .map_or("—".into(), |u| format!("{:.1} %", 100.0 * u));
                let effort = j.effort_error.map_or(String::new(), |e| {
                    format!(", |τ − effort| max {:.3}, RMS {:.3}", e.max, e.rms)
                });
                println!(
                    "    {}: peak |τ| {:.3} at t = {:.3} s, limit {limit}, use {use_}{effort}",
                    j.name, j.torque.max, j.torque.t_max
                );
            }
        }
        print_pass(&report.pass);
    })?;
    Ok(report)
}

/// Puts the MCAP output in place, then prints the report as JSON or as `text` says.
fn conclude<C, R: serde::Serialize>(
    log: Option<(AnalysisLog, C)>,
    json: bool,
    report: &R,
    text: impl FnOnce(&R),
) -> Result<(), RecordError> {
    if let Some((log, _)) = log {
        log.finish()?;
    }
    if json {
        println!(
            "{}",
            serde_json::to_string_pretty(report).expect("plain data serialises")
        );
    } else {
        text(report);
    }
    Ok(())
}

fn print_pass(pass: &crate::pipeline::PassReport) {
    for t in &pass.topics {
        if t.duplicates + t.late > 0 {
            println!(
                "  {}: {} messages, {} duplicate stamps, {} later than the reorder window (unused)",
                t.topic, t.messages, t.duplicates, t.late
            );
        }
    }
    for (topic, from, to) in &pass.gaps {
        println!("  gap in {topic}: {from:.4} s to {to:.4} s (not interpolated)");
    }
    if pass.skipped > 0 {
        println!(
            "  {} ticks not evaluated (outside a topic or in a gap)",
            pass.skipped
        );
    }
}
