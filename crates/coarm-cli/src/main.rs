//! `coarm`: load distribution and feasibility for several arms carrying one object.

mod check;
mod compare;
mod completions;
mod distribute;
mod internal;
mod interrupt;
mod limits;
mod log;
mod man;
mod new;
mod place;
mod report;
mod retime;
mod robot;
mod trace;
mod ui;
mod watch;
mod xi;

use clap::{CommandFactory, Parser, Subcommand};
use coarm_carry::compare::CompareError;
use coarm_carry::{CarryError, Rig};
use coarm_scene::{Scene, SceneErrors};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Several robot arms carrying one rigid object: grasp wrenches by the virtual-stick
/// method (Wang et al.), internal force from wrist sensors.
#[derive(Parser)]
#[command(name = "coarm", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    #[command(flatten)]
    global: ui::Global,
}

#[derive(Subcommand)]
enum Command {
    /// Check a scene file; prints "ok" or every problem with its line and column.
    Validate {
        /// The scene file (TOML).
        scene: PathBuf,
        #[command(flatten)]
        watch: watch::Watch,
    },
    /// The grasp wrenches of the paper's Eqs. (4)–(6) along the trajectory.
    Distribute(distribute::Args),
    /// Internal force and moment (Eq. (9), virtual linkage, Erhart–Hirche) of recorded
    /// wrenches: `SCENE --measured FILE.csv` (wrenches at the grasps) or `RUN.mcap --scene
    /// SCENE` (a ROS 2 bag of wrist F/T sensors and joint states). Exit 2 on bad input.
    Internal(internal::Args),
    /// Is the carry feasible? Every joint's torque, rate and position against its limits.
    /// Exit 0 feasible, 1 infeasible, 2 bad input.
    Check(check::Args),
    /// Every allocator (virtual stick, Moore–Penrose, Erhart–Hirche, Walker, optimal) on the
    /// same carry: peak joint-torque use per arm, internal force, limits, time per sample.
    Compare(compare::Args),
    /// The load shares ξ of each policy (given, equal, capacity, max-margin) and their margins.
    Xi(xi::Args),
    /// Every arm's joints and torques along the trajectory, one record per sample.
    Trace(trace::Args),
    /// The carry as an MCAP file for Foxglove and Rerun (arms, object, wrench arrows,
    /// torques); optionally a Foxglove layout and a Rerun recording. Exit 130 on Ctrl-C.
    Log(log::Args),
    /// How heavy, how fast: the heaviest object, the fastest uniform timing and the
    /// time-optimal timing along the path the arms' torque and rate limits allow, and what
    /// binds.
    Limits(limits::Args),
    /// The scene's path with its time-optimal timing (limits × (1 − margin)), written as a
    /// scene with `trajectory.retimed` timing tables. Exit 0 written, 2 bad input or no
    /// such timing (nothing written).
    Retime(retime::Args),
    /// One arm model: its joints and limits, or its torques at one state.
    #[command(subcommand)]
    Robot(robot::RobotCommand),
    /// The joint torques a recorded carry (ROS 2 MCAP: F/T wrenches, joint states) needed,
    /// τ = ID(q, q̇, q̈) + Jᵀw, against each joint's limit and the recorded effort.
    Replay(coarm_record::cli::ReplayArgs),
    /// Vary keys of a scene over a grid or at random, every row checked as `check` does;
    /// `merge` joins the shards of a cluster run. Exit 0 done, 2 bad input, 130 on Ctrl-C.
    Sweep(coarm_sweep::cli::Args),
    /// Each arm's base pose (x, y, yaw) that maximises the carry's torque margin with
    /// joints inside their limits, no collision and J far from singular; writes the scene.
    /// Exit 0 when the placed scene passes `check`, 1 when no placement found does.
    Place(place::Args),
    /// Write a complete, commented scene from a box and the arms' URDFs: grasps on the
    /// named faces, a lift, every base placed as `place` does. Exit as `place`.
    New(new::Args),
    /// Print the JSON Schema of the scene format (for editors: completion and checks).
    Schema,
    /// Print a shell's completion script: `coarm completions bash > ~/.local/share/bash-completion/completions/coarm`.
    Completions(completions::Args),
    /// Print the manual page coarm(1), or write one page per command into a folder.
    Man(man::Args),
}

/// A failure the user can act on: printed on stderr, exit code 2.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct InputError(pub String);

impl From<SceneErrors> for InputError {
    fn from(e: SceneErrors) -> Self {
        InputError(e.to_string())
    }
}

/// `coarm validate`: the scene file, then each arm's robot and its reach at the start.
fn validate(path: &Path) -> Result<(), InputError> {
    let s = load_scene(path)?;
    let problems = coarm_carry::check_reach_at_start(&s);
    if !problems.is_empty() {
        let lines: Vec<String> = problems.iter().map(ToString::to_string).collect();
        return Err(InputError(lines.join("\n")));
    }
    // Where each arm's locked joints are held, said when a value was clamped into limits.
    for arm in s.arms.iter().filter(|a| a.robot.is_some()) {
        let rig = coarm_carry::Rig::load(arm)?;
        for l in rig.model.locked_joints().iter().filter(|l| l.clamped) {
            println!("note: arm \"{}\": {}", rig.name, robot::locked_line(l));
        }
    }
    let robots = s.arms.iter().filter(|a| a.robot.is_some()).count();
    ui::say(format_args!(
        "{}: {} ({} arms, {robots} with robots that reach their grasps; t = {} .. {} s)",
        ui::paint(ui::GOOD, "ok"),
        s.name,
        s.arms.len(),
        s.trajectory.start(),
        s.trajectory.end()
    ));
    Ok(())
}

/// Loads and validates a scene.
pub fn load_scene(path: &Path) -> Result<Scene, InputError> {
    Ok(Scene::load(path)?)
}

impl From<CarryError> for InputError {
    fn from(e: CarryError) -> Self {
        InputError(e.to_string())
    }
}

impl From<CompareError> for InputError {
    fn from(e: CompareError) -> Self {
        InputError(e.to_string())
    }
}

/// Loads a scene and its arms' robots, with the load shares of its policy (derived
/// ones resolved as `coarm check` does; the best ones when none is feasible).
pub fn load_carry(path: &Path) -> Result<(Scene, Vec<Rig>, Vec<f64>), InputError> {
    let scene = load_scene(path)?;
    let rigs = coarm_carry::rigs(&scene)?;
    let xi = coarm_carry::xi::shares(&scene, &rigs)?.xi;
    Ok((scene, rigs, xi))
}

/// The scene's load shares ξ_i, in arm order; a derived policy loads the arms' robots.
pub fn scene_xi(scene: &Scene) -> Result<Vec<f64>, InputError> {
    match scene.fixed_xi() {
        Some(xi) => Ok(xi),
        None => Ok(coarm_carry::xi::shares(scene, &coarm_carry::rigs(scene)?)?.xi),
    }
}

/// Rust ignores SIGPIPE, so printing into a closed pipe (`coarm check --json | head`)
/// would panic; with the default action the process ends quietly, as Unix tools do.
/// Not for a command that streams to a network peer (`log --live`): a viewer that goes
/// away must be an error it reports and outlives, not a signal that ends it (a vectored
/// write to a closed socket raises SIGPIPE).
fn default_sigpipe(command: &Command) {
    if matches!(command, Command::Log(args) if args.streams_live()) {
        return;
    }
    #[cfg(unix)]
    // SAFETY: called in `main` right after parsing, before any other thread exists;
    // SIG_DFL is a valid disposition for SIGPIPE.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

fn main() -> ExitCode {
    ui::apply_color_before_parsing(std::env::args_os());
    let cli = Cli::parse();
    default_sigpipe(&cli.command);
    ui::apply(&cli.global);
    let result = match cli.command {
        Command::Validate { scene, watch } => {
            return watch::run(watch, &scene, || {
                validate(&scene).map(|()| ExitCode::SUCCESS)
            });
        }
        Command::Distribute(args) => distribute::run(&args),
        Command::Internal(args) => internal::run(&args),
        Command::Trace(args) => trace::run(&args),
        Command::Robot(cmd) => robot::run(&cmd),
        Command::Check(args) => return watch::run(args.watch, &args.scene, || check::run(&args)),
        Command::Log(args) => return watch::run(args.watch, &args.scene, || log::run(&args)),
        Command::Xi(args) => xi::run(&args),
        Command::Compare(args) => compare::run(&args),
        Command::Limits(args) => limits::run(&args),
        Command::Retime(args) => retime::run(&args),
        Command::Replay(args) => coarm_record::cli::run_replay(&args)
            .map(|_| ())
            .map_err(|e| InputError(e.to_string())),
        Command::Sweep(mut args) => {
            args.quiet = ui::quiet();
            return exit(coarm_sweep::cli::run(args).map_err(|e| InputError(e.to_string())));
        }
        Command::Place(args) => return exit(place::run(&args)),
        Command::New(args) => return exit(new::run(&args)),
        Command::Schema => {
            print!("{}", coarm_scene::json_schema());
            Ok(())
        }
        Command::Completions(args) => completions::run(&args, Cli::command()),
        Command::Man(args) => man::run(&args, Cli::command()),
    };
    exit(result.map(|()| ExitCode::SUCCESS))
}

/// The exit code of a command; bad input prints its message and exits 2.
fn exit(result: Result<ExitCode, InputError>) -> ExitCode {
    match result {
        Ok(code) => code,
        Err(e) => {
            ui::error(e);
            ExitCode::from(2)
        }
    }
}
