//! `coarm place`: each arm's base pose that maximises the carry's torque margin, written
//! into the scene.

use crate::report::{Table, num};
use crate::{InputError, load_scene};
use coarm_place::{
    Assessment, BasePose, Placement, Problem, Requirements, move_urdfs, place, write_bases,
};
use coarm_scene::Scene;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of `coarm place`.
#[derive(clap::Args)]
pub struct Args {
    /// The scene file (TOML); every arm needs `urdf` and `tool`.
    scene: PathBuf,
    /// Place only this arm (repeatable; default: every arm). The others stay where they are.
    #[arg(long = "arm", value_name = "NAME")]
    arms: Vec<String>,
    /// Put the placed bases on the floor at this height (m, world z); default: each
    /// base keeps its height (its mounting) in the scene.
    #[arg(long, value_name = "Z", allow_negative_numbers = true)]
    floor: Option<f64>,
    /// Keep every base at least this far (m, horizontally) from the object's centre at
    /// the start; default: half the diagonal of the object's box footprint.
    #[arg(long = "keep-out", value_name = "R", allow_negative_numbers = true)]
    keep_out: Option<f64>,
    /// Every joint stays this fraction of its range from each position limit.
    #[arg(long = "joint-margin", value_name = "FRACTION", default_value_t = Requirements::default().joint_margin)]
    joint_margin: f64,
    /// The smallest singular value of every arm's task Jacobian stays at least this.
    #[arg(long = "min-sigma", value_name = "S", default_value_t = Requirements::default().min_sigma)]
    min_sigma: f64,
    /// Write the placed scene here (default: the scene file itself, comments kept).
    #[arg(short = 'o', long = "output", value_name = "OUT.toml")]
    output: Option<PathBuf>,
}

/// Runs `coarm place`: exit 0 when the placed carry passes `coarm check`, 1 when even the
/// best placement found does not (the scene is written all the same, and why is printed).
pub fn run(args: &Args) -> Result<ExitCode, InputError> {
    let clock = Instant::now();
    let scene = load_scene(&args.scene)?;
    let keep_out = args.keep_out.unwrap_or_else(|| default_keep_out(&scene));
    let req = Requirements {
        joint_margin: args.joint_margin,
        min_sigma: args.min_sigma,
        keep_out,
    };
    let problem = Problem::new(&scene, &args.arms, args.floor, req).map_err(to_input)?;
    let placement = place(&problem).map_err(to_input)?;
    let out = args.output.as_deref().unwrap_or(&args.scene);
    let text = std::fs::read_to_string(&args.scene)
        .map_err(|e| InputError(format!("{}: {e}", args.scene.display())))?;
    let mut edited = placed_text(&text, &args.scene, &problem, &placement)?;
    let folder = |p: &Path| {
        let parent = p
            .parent()
            .filter(|f| !f.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        std::fs::canonicalize(parent).ok()
    };
    if folder(out) != folder(&args.scene) {
        // Relative URDF paths start at the scene's folder: rewritten for the new one.
        let urdfs: Vec<(String, PathBuf)> = scene
            .arms
            .iter()
            .filter_map(|a| Some((a.name.clone(), a.robot.as_ref()?.urdf.clone())))
            .collect();
        let into = out
            .parent()
            .filter(|f| !f.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        edited = move_urdfs(&edited, &args.scene.display().to_string(), &urdfs, into)
            .map_err(to_input)?;
    }
    write_whole(out, &edited)?;
    let seconds = clock.elapsed().as_secs_f64();
    print!("{}", summary(&scene, &problem.req, &placement, seconds));
    println!("wrote {}", out.display());
    Ok(verdict(&placement.result))
}

/// Exit 0 when `coarm check` passes on the placed scene, else 1 with the reasons on stderr.
pub fn verdict(result: &Assessment) -> ExitCode {
    if result.feasible() {
        ExitCode::SUCCESS
    } else {
        eprintln!("no placement found passes coarm check; the best one found:");
        for why in &result.why {
            eprintln!("  {why}");
        }
        ExitCode::from(1)
    }
}

/// Half the diagonal of the object's box footprint (0 without a box): a base there would
/// stand under the object.
pub fn default_keep_out(scene: &coarm_scene::Scene) -> f64 {
    scene.object_box.map_or(0.0, |b| 0.5 * b.x.hypot(b.y))
}

/// A placement error as bad input (exit 2).
pub fn to_input(e: coarm_place::PlaceError) -> InputError {
    InputError(e.to_string())
}

/// The scene text with the placed bases of the problem's movable arms.
fn placed_text(
    text: &str,
    scene: &Path,
    problem: &Problem,
    placement: &Placement,
) -> Result<String, InputError> {
    let note = format!(
        "placed by coarm place: margin {} %",
        num(100.0 * placement.result.margin, 1)
    );
    let bases: Vec<(String, BasePose, String)> = problem
        .movable
        .iter()
        .map(|&i| {
            (
                problem.scene().arms[i].name.clone(),
                placement.poses[i],
                note.clone(),
            )
        })
        .collect();
    write_bases(text, &scene.display().to_string(), &bases).map_err(to_input)
}

/// Writes `text` to `out` whole or not at all (a temporary file renamed over it).
pub fn write_whole(out: &Path, text: &str) -> Result<(), InputError> {
    written(out, text)?
        .commit()
        .map(|_| ())
        .map_err(|e| InputError(e.to_string()))
}

/// `text` written to a temporary file beside `out`, which replaces `out` on
/// [`coarm_log::Pending::commit`] (dropped uncommitted, it leaves nothing).
pub fn written(out: &Path, text: &str) -> Result<coarm_log::Pending, InputError> {
    let mut pending = coarm_log::Pending::create(out).map_err(|e| InputError(e.to_string()))?;
    pending
        .file()
        .write_all(text.as_bytes())
        .map_err(|e| InputError(format!("{}: {e}", out.display())))?;
    Ok(pending)
}

/// The placed poses, their margins, the runners-up and the search's figures.
pub fn summary(scene: &Scene, req: &Requirements, p: &Placement, seconds: f64) -> String {
    let pct = |a: &Assessment| {
        if a.margin.is_finite() {
            format!("{} %", num(100.0 * a.margin, 1))
        } else {
            "-".into()
        }
    };
    let mut t = Table::new(&[
        "arm",
        "x (m)",
        "y (m)",
        "z (m)",
        "yaw (°)",
        "runner-up x, y, yaw",
        "carry margin with it",
    ]);
    for r in &p.runners_up {
        let pose = p.poses[r.arm];
        let (alt, alt_margin) = match &r.pose {
            Some((q, a)) => (
                format!(
                    "{}, {}, {}",
                    num(q.x, 3),
                    num(q.y, 3),
                    num(q.yaw.to_degrees(), 1)
                ),
                pct(a),
            ),
            None => ("-".into(), "-".into()),
        };
        t.row(vec![
            scene.arms[r.arm].name.clone(),
            num(pose.x, 4),
            num(pose.y, 4),
            num(pose.z, 4),
            num(pose.yaw.to_degrees(), 2),
            alt,
            alt_margin,
        ]);
    }
    format!(
        "{}: {} arm(s) placed; {} base poses evaluated in {seconds:.1} s ({} coordinate-descent rounds)\n{}\
         torque margin {} (shares {}); the starting bases: {}{}\n\
         requirements: every joint ≥ {} % of its range from its limits, σ_min(J) ≥ {}, bases ≥ {} m from the object's centre, no collision\n",
        scene.name,
        p.runners_up.len(),
        p.evaluated,
        p.rounds,
        t.render(),
        pct(&p.result),
        p.result
            .xi
            .iter()
            .map(|x| num(*x, 4))
            .collect::<Vec<_>>()
            .join(", "),
        pct(&p.start),
        if p.kept_start {
            " (kept: nothing found beats them)"
        } else {
            ""
        },
        num(100.0 * req.joint_margin, 1),
        req.min_sigma,
        num(req.keep_out, 3),
    )
}
