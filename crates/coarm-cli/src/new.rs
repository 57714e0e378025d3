//! `coarm new`: a complete, commented scene from a box and the arms' URDFs, every base
//! placed as `coarm place` does.

use crate::InputError;
use crate::place::{summary, to_input, verdict, written};
use coarm_place::Requirements;
use coarm_place::author::{ArmSpec, BoxObject, Face, GraspSpec, NewScene, create};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of `coarm new`.
#[derive(clap::Args)]
pub struct Args {
    /// The scene file to write.
    output: PathBuf,
    /// The carried box: sides (m, object axes) and mass (kg).
    #[arg(long, value_name = "box:LX,LY,LZ:MASS")]
    object: String,
    /// An arm: its name, URDF and the link that holds the grasp (default: the URDF's
    /// `tool` link, else the tip of its longest chain). Repeatable, one per arm.
    #[arg(long = "arm", value_name = "NAME=URDF[:TOOL_LINK]", required = true)]
    arms: Vec<String>,
    /// Where an arm holds the box: a face (+x, -x, +y, -y, top; at its centre, with a tool
    /// orientation the arm can hold), or L and e_i's roll, pitch, yaw (m, degrees).
    /// Default: the faces -x, +x, -y, +y, top in arm order.
    #[arg(long = "grasp", value_name = "NAME=FACE|LX,LY,LZ,R,P,Y")]
    grasps: Vec<String>,
    /// How far the box is lifted (m).
    #[arg(
        long,
        value_name = "DZ",
        default_value_t = 0.1,
        allow_negative_numbers = true
    )]
    lift: f64,
    /// In how long (s), rest to rest.
    #[arg(long, value_name = "T", default_value_t = 2.0)]
    duration: f64,
    /// Put every base on the floor at this height (m; the box starts at z = 0); default:
    /// each arm on a pedestal at the height where its kinematics have most room.
    #[arg(long, value_name = "Z", allow_negative_numbers = true)]
    floor: Option<f64>,
}

/// The schema's file name, beside the scene (as in `scenes/`).
const SCHEMA_FILE: &str = "scene.schema.json";

/// Runs `coarm new`: exit 0 when the written scene passes `coarm check`, 1 when no
/// placement found makes it pass (the scene is written, and why is printed).
pub fn run(args: &Args) -> Result<ExitCode, InputError> {
    let clock = Instant::now();
    let object = BoxObject::parse(&args.object).map_err(to_input)?;
    let mut arms: Vec<(ArmSpec, GraspSpec)> = args
        .arms
        .iter()
        .enumerate()
        .map(|(i, a)| {
            let face = Face::ORDER[i % Face::ORDER.len()];
            ArmSpec::parse(a).map(|a| (a, GraspSpec::Face(face)))
        })
        .collect::<Result<_, _>>()
        .map_err(to_input)?;
    for g in &args.grasps {
        let (name, grasp) = GraspSpec::parse(g).map_err(to_input)?;
        let arm = arms
            .iter_mut()
            .find(|(a, _)| a.name == name)
            .ok_or_else(|| {
                InputError(format!(
                    "--grasp {g}: expected the name of an --arm ({}), found \"{name}\"",
                    args.arms
                        .iter()
                        .map(|a| a.split('=').next().unwrap_or(a))
                        .collect::<Vec<_>>()
                        .join(", ")
                ))
            })?;
        arm.1 = grasp;
    }
    let spec = NewScene {
        object,
        arms,
        lift: args.lift,
        duration: args.duration,
    };
    // The keep-out disc of `place`'s default: the box's footprint.
    let footprint = 0.5 * object.size.x.hypot(object.size.y);
    let req = Requirements {
        keep_out: footprint,
        ..Requirements::default()
    };
    let created = create(&spec, &args.output, args.floor, req).map_err(to_input)?;
    // An editor's TOML language server (taplo) completes and checks the scene from the
    // schema beside it; an existing schema file is left as it is. Both are written
    // before either replaces anything, and the schema goes if the scene cannot follow.
    let scene = written(
        &args.output,
        &format!("#:schema ./{SCHEMA_FILE}\n{}", created.text),
    )?;
    let schema_path = args.output.with_file_name(SCHEMA_FILE);
    let schema = if schema_path.exists() {
        None
    } else {
        Some(written(&schema_path, &coarm_scene::json_schema())?)
    };
    let failed = |e: coarm_log::LogError| InputError(e.to_string());
    if let Some(schema) = schema {
        schema.commit().map_err(failed)?;
        if let Err(e) = scene.commit() {
            let _ = std::fs::remove_file(&schema_path);
            return Err(failed(e));
        }
    } else {
        scene.commit().map_err(failed)?;
    }
    let seconds = clock.elapsed().as_secs_f64();
    print!(
        "{}",
        summary(&created.scene, &req, &created.placement, seconds)
    );
    println!("wrote {}", args.output.display());
    Ok(verdict(&created.placement.result))
}
