//! `coarm internal`: the internal force of recorded grasp wrenches by three definitions —
//! Eqs. (8)–(9) of the paper, the virtual linkage's (Williams & Khatib) and
//! Erhart–Hirche's — in two forms, told apart by which of `--measured` and `--scene` is
//! given (exactly one is required):
//!
//! - `coarm internal SCENE --measured FILE.csv`: the positional is the scene, the CSV
//!   holds wrenches already at the grasps;
//! - `coarm internal RUN.mcap --scene SCENE`: the positional is a ROS 2 bag in MCAP, read
//!   by `coarm-record` (its options are refused with `--measured`).
//!
//! JSON of the CSV form:
//! keys `scene`, `axes`, `samples` (per sample: `t`; Eq. (9): `force`, `moment`
//! and `arms` (`name`, `force`, `moment`, `moment_about_com`, object axes);
//! `virtual_linkage`: `force`, `moment`, `largest_squeeze`, `pairs` (`first`, `second`,
//! `distance`, `squeeze`) and `arms` (`name`, `force`, `moment`, world axes);
//! `erhart_hirche`: `force`, `moment` and `arms` as the linkage's), then the summaries
//! `{max, rms}`: `force` and `moment` (Eq. (9)), `virtual_linkage` (`force`, `moment`,
//! `largest_squeeze`) and `erhart_hirche` (`force`, `moment`).

use crate::report::{Table, num, v3};
use crate::{InputError, load_scene, scene_xi};
use clap::ArgGroup;
use coarm_record::cli::{AnalysisArgs, InternalArgs, ReadArgs, ReadOptions, run_internal};
use coarm_scene::Scene;
use coarm_scene::measured::read_measured;
use coarm_stick::{
    ErhartHircheInternal, InternalForce, LinkageInternal, Wrench, erhart_hirche_internal,
    internal_force, virtual_linkage_internal,
};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Arguments of `coarm internal`: `SCENE --measured FILE.csv` or `RUN.mcap --scene SCENE`.
#[derive(clap::Args)]
#[command(group(ArgGroup::new("form").required(true).args(["measured", "scene"])))]
#[command(group(
    ArgGroup::new("recording_options")
        .multiple(true)
        .args(ReadOptions::IDS)
        .args(AnalysisArgs::IDS)
))]
pub struct Args {
    /// With `--measured`: the scene file (TOML). With `--scene`: the recording, a ROS 2 bag
    /// in MCAP.
    #[arg(value_name = "SCENE | RUN.mcap")]
    input: PathBuf,
    /// Recorded wrist wrenches: CSV `t,arm,fx,fy,fz,nx,ny,nz`, grasp axes, applied by
    /// each arm to the object, moments about the grasp origin (the positional is the scene).
    #[arg(long, value_name = "FILE.csv", conflicts_with = "recording_options")]
    measured: Option<PathBuf>,
    /// The scene (TOML, each arm's `ft` table) of the recording given as the positional.
    #[arg(long, value_name = "SCENE")]
    scene: Option<PathBuf>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
    /// Reading a recording (with `--scene`).
    #[command(flatten, next_help_heading = "Recording (with --scene)")]
    read: ReadOptions,
    /// What to compute on a recording (with `--scene`).
    #[command(flatten, next_help_heading = "Recording (with --scene)")]
    analysis: AnalysisArgs,
}

/// Whether `path` names an MCAP file by its extension.
fn is_mcap(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("mcap"))
}

/// Runs `coarm internal` in the form its arguments ask for.
pub fn run(args: &Args) -> Result<(), InputError> {
    match (&args.measured, &args.scene) {
        (Some(measured), None) => {
            if is_mcap(&args.input) {
                return Err(InputError(format!(
                    "{}: with --measured the positional is the scene (TOML); for a recording: \
                     coarm internal {} --scene SCENE",
                    args.input.display(),
                    args.input.display()
                )));
            }
            run_measured(&args.input, measured, args.json)
        }
        (None, Some(scene)) => {
            if !is_mcap(&args.input) {
                return Err(InputError(format!(
                    "{}: with --scene the positional is the recording (RUN.mcap, a ROS 2 bag in \
                     MCAP); for wrenches in CSV: coarm internal SCENE --measured FILE.csv",
                    args.input.display()
                )));
            }
            let recording = InternalArgs {
                read: ReadArgs {
                    recording: args.input.clone(),
                    scene: scene.clone(),
                    options: args.read.clone(),
                    json: args.json,
                },
                analysis: args.analysis.clone(),
            };
            run_internal(&recording)
                .map(|_| ())
                .map_err(|e| InputError(e.to_string()))
        }
        // The `form` group admits exactly one of the two; kept for a caller that builds `Args` otherwise.
        _ => Err(InputError(
            "expected exactly one of --measured FILE.csv (the positional is the scene) and \
             --scene SCENE (the positional is the recording)"
                .into(),
        )),
    }
}

/// Largest value and root mean square of a series.
#[derive(Serialize, Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    max: f64,
    rms: f64,
}

impl Summary {
    fn of(values: impl Iterator<Item = f64> + Clone) -> Summary {
        let n = values.clone().count().max(1) as f64;
        Summary {
            max: values.clone().fold(0.0, f64::max),
            rms: (values.map(|v| v * v).sum::<f64>() / n).sqrt(),
        }
    }
}

#[derive(Serialize)]
struct JsonArm<'a> {
    name: &'a str,
    force: [f64; 3],
    moment: [f64; 3],
    moment_about_com: [f64; 3],
}

/// One arm's internal wrench, world axes, moment about its grasp origin.
#[derive(Serialize)]
struct JsonWorldArm<'a> {
    name: &'a str,
    force: [f64; 3],
    moment: [f64; 3],
}

/// The force along the line between two grasps ([`coarm_stick::GraspPair`]).
#[derive(Serialize)]
struct JsonPair {
    first: usize,
    second: usize,
    distance: f64,
    squeeze: f64,
}

#[derive(Serialize)]
struct JsonLinkage<'a> {
    force: f64,
    moment: f64,
    largest_squeeze: f64,
    pairs: Vec<JsonPair>,
    arms: Vec<JsonWorldArm<'a>>,
}

#[derive(Serialize)]
struct JsonErhartHirche<'a> {
    force: f64,
    moment: f64,
    arms: Vec<JsonWorldArm<'a>>,
}

#[derive(Serialize)]
struct JsonSample<'a> {
    t: f64,
    force: f64,
    moment: f64,
    arms: Vec<JsonArm<'a>>,
    virtual_linkage: JsonLinkage<'a>,
    erhart_hirche: JsonErhartHirche<'a>,
}

#[derive(Serialize)]
struct LinkageSummary {
    force: Summary,
    moment: Summary,
    largest_squeeze: Summary,
}

#[derive(Serialize)]
struct ErhartHircheSummary {
    force: Summary,
    moment: Summary,
}

#[derive(Serialize)]
struct JsonOutput<'a> {
    scene: &'a str,
    axes: &'static str,
    samples: Vec<JsonSample<'a>>,
    force: Summary,
    moment: Summary,
    virtual_linkage: LinkageSummary,
    erhart_hirche: ErhartHircheSummary,
}

/// One recorded sample's internal force by each definition.
struct Internal {
    t: f64,
    eq9: InternalForce,
    linkage: LinkageInternal,
    erhart_hirche: ErhartHircheInternal,
}

/// Per arm, its world-axes internal wrench with the arm's name.
fn world_arms<'a>(scene: &'a Scene, wrenches: &[Wrench]) -> Vec<JsonWorldArm<'a>> {
    scene
        .arms
        .iter()
        .zip(wrenches)
        .map(|(arm, w)| JsonWorldArm {
            name: &arm.name,
            force: v3(&w.force),
            moment: v3(&w.moment),
        })
        .collect()
}

/// Runs `coarm internal SCENE --measured FILE.csv`.
fn run_measured(scene_path: &Path, measured_path: &Path, json: bool) -> Result<(), InputError> {
    let scene = load_scene(scene_path)?;
    let measured = read_measured(measured_path, &scene)?;
    let (grasps, xi) = (scene.grasps(), scene_xi(&scene)?);
    let mut world = vec![Wrench::default(); grasps.len()];
    let mut results: Vec<Internal> = Vec::with_capacity(measured.len());
    for sample in &measured {
        let at = |e: &dyn std::fmt::Display| {
            InputError(format!(
                "{}: t = {}: {e}",
                measured_path.display(),
                sample.t
            ))
        };
        let state = scene.trajectory.state_at(sample.t).ok_or_else(|| {
            InputError(format!(
                "{}: t = {}: expected a time inside the trajectory [{}, {}] s",
                measured_path.display(),
                sample.t,
                scene.trajectory.start(),
                scene.trajectory.end()
            ))
        })?;
        let motion = state.motion();
        let eq9 = internal_force(
            &scene.object,
            &grasps,
            &xi,
            &motion,
            &scene.gravity,
            &sample.wrenches,
        )
        .map_err(|e| at(&e))?;
        // Grasp axes -> world axes: v_world = R R_icᵀ v_grasp.
        let to_world = state.orientation.to_rotation_matrix();
        for ((slot, w), g) in world.iter_mut().zip(&sample.wrenches).zip(&grasps) {
            *slot = w.rotated(&(to_world * g.rotation().inverse()));
        }
        let linkage =
            virtual_linkage_internal(&grasps, &state.orientation, &world).map_err(|e| at(&e))?;
        let erhart_hirche =
            erhart_hirche_internal(&scene.object, &grasps, &xi, &state.orientation, &world)
                .map_err(|e| at(&e))?;
        results.push(Internal {
            t: sample.t,
            eq9,
            linkage,
            erhart_hirche,
        });
    }
    let summary = |f: fn(&Internal) -> f64| Summary::of(results.iter().map(f));
    let force = summary(|r| r.eq9.force);
    let moment = summary(|r| r.eq9.moment);
    let linkage = LinkageSummary {
        force: summary(|r| r.linkage.force),
        moment: summary(|r| r.linkage.moment),
        largest_squeeze: summary(|r| r.linkage.largest_squeeze),
    };
    let erhart_hirche = ErhartHircheSummary {
        force: summary(|r| r.erhart_hirche.force),
        moment: summary(|r| r.erhart_hirche.moment),
    };
    if json {
        let out = JsonOutput {
            scene: &scene.name,
            axes: "Eq. (9) per-arm vectors in object axes, moment about the grasp origin, \
                   moment_about_com about the CoM; virtual-linkage and Erhart–Hirche per-arm \
                   vectors in world axes, moment about the grasp origin",
            samples: results
                .iter()
                .map(|r| JsonSample {
                    t: r.t,
                    force: r.eq9.force,
                    moment: r.eq9.moment,
                    arms: scene
                        .arms
                        .iter()
                        .zip(&r.eq9.arms)
                        .map(|(arm, a)| JsonArm {
                            name: &arm.name,
                            force: v3(&a.force),
                            moment: v3(&a.moment),
                            moment_about_com: v3(&a.moment_about_com),
                        })
                        .collect(),
                    virtual_linkage: JsonLinkage {
                        force: r.linkage.force,
                        moment: r.linkage.moment,
                        largest_squeeze: r.linkage.largest_squeeze,
                        pairs: r
                            .linkage
                            .pairs
                            .iter()
                            .map(|p| JsonPair {
                                first: p.first,
                                second: p.second,
                                distance: p.distance,
                                squeeze: p.squeeze,
                            })
                            .collect(),
                        arms: world_arms(&scene, &r.linkage.arms),
                    },
                    erhart_hirche: JsonErhartHirche {
                        force: r.erhart_hirche.force,
                        moment: r.erhart_hirche.moment,
                        arms: world_arms(&scene, &r.erhart_hirche.arms),
                    },
                })
                .collect(),
            force,
            moment,
            virtual_linkage: linkage,
            erhart_hirche,
        };
        println!(
            "{}",
            serde_json::to_string_pretty(&out).expect("plain data serialises")
        );
    } else {
        let mut t = Table::new(&[
            "t (s)",
            "|F_c^in| (N)",
            "|N_c^in| (N·m)",
            "VL squeeze (N)",
            "VL N (N·m)",
            "E–H F (N)",
            "E–H N (N·m)",
        ]);
        for r in &results {
            t.row(vec![
                num(r.t, 3),
                num(r.eq9.force, 4),
                num(r.eq9.moment, 4),
                num(r.linkage.largest_squeeze, 4),
                num(r.linkage.moment, 4),
                num(r.erhart_hirche.force, 4),
                num(r.erhart_hirche.moment, 4),
            ]);
        }
        print!(
            "{}: internal force and moment by three definitions\n\
             Eq. (9) (the paper's: the wrench minus the virtual stick's plan), at the centre of mass;\n\
             VL: the virtual linkage's (Williams & Khatib): largest squeeze between two grasps \
             (> 0 compresses), ½ Σ |n_i^int|;\n\
             E–H: Erhart–Hirche's (I − G*G)h: ½ Σ |f_i^int|, ½ Σ |n_i^int + r_i × f_i^int|\n{}",
            scene.name,
            t.render()
        );
        let line = |what: &str, s: Summary, unit: &str| {
            format!(
                "max {what} = {} {unit}, RMS {} {unit}",
                num(s.max, 4),
                num(s.rms, 4)
            )
        };
        println!(
            "Eq. (9): {}; {} ({} samples)",
            line("|F_c^in|", force, "N"),
            line("|N_c^in|", moment, "N·m"),
            results.len()
        );
        println!(
            "virtual linkage: {}; {}; {}",
            line("squeeze", linkage.largest_squeeze, "N"),
            line("|f^int|", linkage.force, "N"),
            line("|n^int|", linkage.moment, "N·m")
        );
        println!(
            "Erhart–Hirche: {}; {}",
            line("|f^int|", erhart_hirche.force, "N"),
            line("|n^int|", erhart_hirche.moment, "N·m")
        );
    }
    Ok(())
}
