//! `coarm retime`: the scene's path with its time-optimal timing under limits derated by
//! a margin, written as a scene with `trajectory.retimed` timing tables.
//!
//! The output is the input scene's TOML with: `trajectory.retimed` (one table of knots
//! `[t, s, ṡ]` per moving leg: the TOPP-RA profile's grid, its times and √(ṡ²); s̈ is
//! constant between knots, as in the profile), `trajectory.dt` scaled by the speed-up,
//! the shares pinned to those the timing was computed with (`xi` per arm), and relative
//! URDF paths made absolute (the output may live elsewhere). It is written to a temporary
//! file beside the output, loaded back as a scene, and only then renamed: on any error
//! nothing is written.

use crate::{InputError, load_scene};
use coarm_carry::limits::path::sample_path;
use coarm_carry::limits::topp::time_optimal;
use coarm_carry::limits::{Sampled, best};
use coarm_carry::xi::shares;
use std::path::{Path, PathBuf};

/// Arguments of `coarm retime`.
#[derive(clap::Args)]
pub struct Args {
    /// The scene file (TOML); every arm needs `urdf` and `tool`.
    scene: PathBuf,
    /// Where to write the retimed scene.
    #[arg(short, long, value_name = "FAST.toml")]
    output: PathBuf,
    /// Every torque and rate limit × (1 − margin) for the timing, 0 < margin < 1.
    #[arg(long, default_value_t = 0.05, allow_negative_numbers = true)]
    margin: f64,
    /// Path grid step (s of nominal time per grid point; default: the scene's `dt`).
    #[arg(long, value_name = "DT")]
    dt: Option<f64>,
    /// Time the carry with the best constant shares for it (those of `coarm limits`'
    /// best-shares time-optimal timing, within the derated limits) instead of the scene's;
    /// the output pins them.
    #[arg(long)]
    best_xi: bool,
}

/// Runs `coarm retime`.
pub fn run(args: &Args) -> Result<(), InputError> {
    if !(args.margin.is_finite() && args.margin > 0.0 && args.margin < 1.0) {
        return Err(InputError(format!(
            "--margin {}: expected a fraction in (0, 1) (each limit × (1 − margin))",
            args.margin
        )));
    }
    let scene = load_scene(&args.scene)?;
    let dt = coarm_carry::sample_step(args.dt, &scene)?;
    let rigs = coarm_carry::rigs(&scene)?;
    let xi = shares(&scene, &rigs)?.xi;
    let sampled = Sampled::gather(&scene, &rigs, &xi, dt)?;
    let legs = sample_path(&scene, &rigs, &xi, dt).map_err(|e| {
        InputError(format!(
            "{}: no time-optimal timing: {e}",
            args.scene.display()
        ))
    })?;
    let scale = 1.0 - args.margin;
    let no_timing = |leg: usize, e: coarm_limits::topp::ToppError| {
        InputError(format!(
            "{}: no time-optimal timing within the limits × {scale}: leg {leg}: {e}",
            args.scene.display(),
        ))
    };
    let (xi, timing) = if args.best_xi {
        let (heaviest, fastest) = (sampled.heaviest_best(), sampled.fastest_best());
        let seeds = best::seeds(&sampled, heaviest.as_ref().ok(), fastest.as_ref().ok());
        let known = time_optimal(&sampled, &legs, scale).ok();
        match best::best_time_optimal(&sampled, &legs, &seeds, scale, known.as_ref()) {
            Some(Ok(b)) => (b.xi, b.timing),
            Some(Err((leg, e))) => return Err(no_timing(leg, e)),
            None => {
                return Err(InputError(format!(
                    "{}: no time-optimal timing within the limits × {scale} with any shares tried",
                    args.scene.display()
                )));
            }
        }
    } else {
        let timing = time_optimal(&sampled, &legs, scale).map_err(|(leg, e)| no_timing(leg, e))?;
        (xi, timing)
    };
    let start = scene.trajectory.start();
    let tables: Vec<toml::Value> = timing
        .legs
        .iter()
        .flatten()
        .scan(start, |t0, leg| {
            let p = &leg.profile;
            let knots: Vec<toml::Value> = (0..p.s.len())
                .map(|k| {
                    toml::Value::Array(vec![
                        (*t0 + p.t[k]).into(),
                        p.s[k].into(),
                        p.x[k].max(0.0).sqrt().into(),
                    ])
                })
                .collect();
            *t0 += p.duration();
            let mut table = toml::Table::new();
            table.insert("knots".into(), toml::Value::Array(knots));
            Some(toml::Value::Table(table))
        })
        .collect();
    let nominal = scene.trajectory.end() - start;
    let new_dt = scene.dt * timing.duration / nominal;
    let text = std::fs::read_to_string(&args.scene)
        .map_err(|e| InputError(format!("{}: {e}", args.scene.display())))?;
    let folder = args.scene.parent().unwrap_or(Path::new(""));
    let out = retimed_text(&text, folder, tables, new_dt, &xi)
        .map_err(|e| InputError(format!("{}: {e}", args.scene.display())))?;
    write_checked(&args.output, &out)?;
    eprintln!(
        "{}: {:.4} s → {:.4} s (limits × {scale}), {} timing table(s)",
        args.output.display(),
        nominal,
        timing.duration,
        timing.legs.iter().flatten().count()
    );
    Ok(())
}

/// The scene text with the timing tables, the new step, pinned shares and absolute URDF
/// paths.
fn retimed_text(
    text: &str,
    folder: &Path,
    tables: Vec<toml::Value>,
    dt: f64,
    xi: &[f64],
) -> Result<String, String> {
    let mut doc: toml::Table = toml::from_str(text).map_err(|e| e.to_string())?;
    doc.remove("xi");
    if let Some(toml::Value::Array(arms)) = doc.get_mut("arm") {
        for (arm, x) in arms.iter_mut().zip(xi) {
            let Some(arm) = arm.as_table_mut() else {
                continue;
            };
            arm.insert("xi".into(), (*x).into());
            if let Some(toml::Value::String(urdf)) = arm.get_mut("urdf")
                && Path::new(urdf.as_str()).is_relative()
            {
                let absolute = std::path::absolute(folder.join(urdf.as_str()))
                    .map_err(|e| format!("{urdf}: {e}"))?;
                *urdf = absolute.display().to_string();
            }
        }
    }
    let trajectory = doc
        .get_mut("trajectory")
        .and_then(|t| t.as_table_mut())
        .ok_or("no [trajectory] table")?;
    trajectory.insert("dt".into(), dt.into());
    trajectory.insert("retimed".into(), toml::Value::Array(tables));
    toml::to_string(&doc).map_err(|e| e.to_string())
}

/// Writes `text` to a temporary file beside `output`, checks it loads as a scene, then
/// renames it to `output`; on any error the temporary file is removed and `output` is
/// left as it was.
fn write_checked(output: &Path, text: &str) -> Result<(), InputError> {
    let name = output
        .file_name()
        .ok_or_else(|| InputError(format!("-o {}: not a file name", output.display())))?;
    let folder = output.parent().unwrap_or(Path::new(""));
    let temporary = folder.join(format!(".{}.partial", name.to_string_lossy()));
    std::fs::write(&temporary, text)
        .map_err(|e| InputError(format!("{}: {e}", temporary.display())))?;
    let loaded = coarm_scene::Scene::load(&temporary);
    let result = match loaded {
        Ok(_) => std::fs::rename(&temporary, output)
            .map_err(|e| InputError(format!("{}: {e}", output.display()))),
        Err(e) => Err(InputError(format!(
            "the retimed scene does not load (a bug): {e}"
        ))),
    };
    if result.is_err() {
        let _ = std::fs::remove_file(&temporary);
    }
    result
}
