//! `coarm log`: the carry as an MCAP file for Foxglove and Rerun, a Foxglove layout,
//! and (cargo feature `rerun`) a native Rerun recording or a live stream to a viewer.

use crate::{InputError, load_scene, ui};
use coarm_log::{ArrowScale, LogError, LogOptions, Outputs};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::AtomicBool;

/// Arguments of `coarm log`.
#[derive(clap::Args)]
pub struct Args {
    /// The scene file (TOML); every arm needs `urdf` and `tool`.
    pub scene: PathBuf,
    #[command(flatten)]
    pub watch: crate::watch::Watch,
    /// The MCAP file to write (replaced only when the whole carry is written).
    #[arg(
        short = 'o',
        long = "output",
        value_name = "FILE.mcap",
        required_unless_present = "live"
    )]
    output: Option<PathBuf>,
    /// Stream the carry to a Rerun viewer as it is evaluated (needs `--features rerun`):
    /// the viewer at URL (e.g. rerun+http://127.0.0.1:9876/proxy), or without URL the one
    /// on Rerun's default port, started from `rerun` on PATH if none runs. With `--watch`,
    /// every save streams a new recording.
    #[arg(long, value_name = "URL", num_args = 0..=1, default_missing_value = "")]
    live: Option<String>,
    /// Also write a Foxglove layout: a 3D panel with every arm's URDF, torque and
    /// utilisation plots (Foxglove: Layouts → Import from file).
    #[arg(long, value_name = "FILE.json", requires = "output")]
    layout: Option<PathBuf>,
    /// Also write a native Rerun recording (needs a coarm built with `--features rerun`).
    #[arg(long, value_name = "FILE.rrd", requires = "output")]
    rrd: Option<PathBuf>,
    /// Sample step (s); default: the scene's `trajectory.dt`.
    #[arg(long)]
    dt: Option<f64>,
    /// Length of the force arrows, m per N.
    #[arg(long, default_value_t = ArrowScale::default().force)]
    force_scale: f64,
    /// A folder searched for the packages of `package://` mesh URLs (repeatable), before
    /// COARM_PACKAGE_PATH and ROS_PACKAGE_PATH; meshes found are published as `file://` URLs.
    #[arg(long = "package-path", value_name = "DIR")]
    package_path: Vec<PathBuf>,
    /// Length of the moment arrows, m per N·m.
    #[arg(long, default_value_t = ArrowScale::default().moment)]
    moment_scale: f64,
}

impl Args {
    /// Whether the carry is streamed to a viewer over the network (`--live`).
    pub fn streams_live(&self) -> bool {
        self.live.is_some()
    }
}

/// Runs `coarm log`: 0 written, 2 bad input (nothing written), 130 interrupted (nothing written).
pub fn run(args: &Args) -> Result<ExitCode, InputError> {
    for (name, v) in [
        ("--force-scale", args.force_scale),
        ("--moment-scale", args.moment_scale),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(InputError(format!(
                "{name}: expected a positive length per unit, found {v}"
            )));
        }
    }
    if let Some(dt) = args.dt.filter(|dt| !(dt.is_finite() && *dt > 0.0)) {
        return Err(InputError(format!(
            "--dt: expected a positive step (s), found {dt}"
        )));
    }
    for (asked, option) in [
        (args.rrd.is_some(), "--rrd"),
        (args.live.is_some(), "--live"),
    ] {
        if asked && !coarm_log::RERUN {
            return Err(InputError(format!(
                "{option}: this coarm was built without Rerun; build it with `cargo build --release -p coarm-cli --features rerun`"
            )));
        }
    }
    let scene = load_scene(&args.scene)?;
    let rigs = coarm_carry::rigs(&scene)?;
    // A derived ξ policy is resolved as `coarm check` does; an infeasible carry is logged
    // with its best shares, so that it can be looked at.
    let xi = coarm_carry::xi::shares(&scene, &rigs)?.xi;
    // Set by Ctrl-C; the log checks it before each sample.
    let interrupted = crate::interrupt::catch()?;
    let options = LogOptions {
        arrows: ArrowScale {
            force: args.force_scale,
            moment: args.moment_scale,
        },
        package_path: coarm_robot::PackagePath::with_environment(&args.package_path)
            .roots()
            .to_vec(),
        ..LogOptions::default()
    };
    let carry = Carry {
        scene: &scene,
        rigs: &rigs,
        xi: &xi,
        dt: args.dt.unwrap_or(scene.dt),
        options: &options,
        interrupted,
    };
    if let Some(mcap) = &args.output {
        let outputs = Outputs {
            mcap: mcap.clone(),
            layout: args.layout.clone(),
            rrd: args.rrd.clone(),
        };
        let code = write(&carry, &outputs)?;
        if code != ExitCode::SUCCESS {
            return Ok(code);
        }
    }
    #[cfg(feature = "rerun")]
    if let Some(url) = &args.live {
        return stream(&carry, url);
    }
    Ok(ExitCode::SUCCESS)
}

/// A carry ready to log: the scene, its arms and shares, the step, how to draw it, and
/// the Ctrl-C flag the log looks at before each sample.
struct Carry<'a> {
    scene: &'a coarm_scene::Scene,
    rigs: &'a [coarm_carry::Rig],
    xi: &'a [f64],
    dt: f64,
    options: &'a LogOptions,
    interrupted: &'a AtomicBool,
}

/// Writes the carry to `outputs`: 0 written, 130 interrupted (nothing written).
fn write(c: &Carry, outputs: &Outputs) -> Result<ExitCode, InputError> {
    let started = std::time::Instant::now();
    match coarm_log::log_carry(
        c.scene,
        c.rigs,
        c.xi,
        c.dt,
        outputs,
        c.options,
        c.interrupted,
    ) {
        Ok(w) => {
            let kib = |b: u64| b as f64 / 1024.0;
            ui::say(format_args!(
                "{}: {} samples, {:.1} KiB in {:.2} s",
                outputs.mcap.display(),
                w.samples,
                kib(w.mcap_bytes),
                started.elapsed().as_secs_f64()
            ));
            if let (Some(p), Some(b)) = (&outputs.layout, w.layout_bytes) {
                ui::say(format_args!(
                    "{}: Foxglove layout, {:.1} KiB",
                    p.display(),
                    kib(b)
                ));
            }
            if let (Some(p), Some(b)) = (&outputs.rrd, w.rrd_bytes) {
                ui::say(format_args!(
                    "{}: Rerun recording, {:.1} KiB",
                    p.display(),
                    kib(b)
                ));
            }
            Ok(ExitCode::SUCCESS)
        }
        Err(e) => failed(e, "nothing written"),
    }
}

/// Streams the carry to the viewer at `url` (`""`: the default one, spawned if need be):
/// 0 sent, 130 interrupted.
#[cfg(feature = "rerun")]
fn stream(c: &Carry, url: &str) -> Result<ExitCode, InputError> {
    use coarm_log::live::{Viewer, stream_carry, viewer_stream};
    let viewer = if url.is_empty() {
        Viewer::Spawn
    } else {
        Viewer::Connect(url.to_string())
    };
    let started = std::time::Instant::now();
    let rec = viewer_stream(&viewer, c.scene).map_err(|e| InputError(e.to_string()))?;
    match stream_carry(rec, c.scene, c.rigs, c.xi, c.dt, c.options, c.interrupted) {
        Ok(samples) => {
            ui::say(format_args!(
                "{}: {samples} samples streamed to {} in {:.2} s",
                c.scene.name,
                if url.is_empty() {
                    "the Rerun viewer"
                } else {
                    url
                },
                started.elapsed().as_secs_f64()
            ));
            Ok(ExitCode::SUCCESS)
        }
        Err(e) => failed(e, "the stream stopped"),
    }
}

/// A log that stopped: 130 after Ctrl-C (saying what became of the output), else bad input.
fn failed(e: LogError, outcome: &str) -> Result<ExitCode, InputError> {
    match e {
        LogError::Interrupted => {
            eprintln!("interrupted: {outcome}");
            Ok(ExitCode::from(crate::interrupt::EXIT_CODE))
        }
        e => Err(InputError(e.to_string())),
    }
}
