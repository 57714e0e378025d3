//! `coarm sweep`: its arguments and what it does with them (exit 0 done, 2 bad input,
//! 130 interrupted with every finished row written).

use crate::error::SweepError;
use crate::evaluate::Evaluator;
use crate::plan::{Plan, Sampling};
use crate::shard::Shard;
use crate::sweep::{Job, run as run_job};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};

/// Arguments of `coarm sweep`.
#[derive(clap::Args, Debug)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct Args {
    /// `merge`: shard outputs into one file.
    #[command(subcommand)]
    pub command: Option<Command>,
    /// The scene file (TOML).
    #[arg(required = true)]
    pub scene: Option<PathBuf>,
    /// A key of the scene and its values: `KEY=FROM..TO:COUNT`, `KEY=A,B,C`,
    /// `KEY=normal(MEAN,SD)` or `KEY=uniform(LO,HI)`. KEY is a dotted path with `[i]`
    /// indices: `object.mass`, `arm.NAME.grasp.L[0]`, `arm.NAME.base.xyz[2]`,
    /// `trajectory.waypoints[1].t`, `xi` (a policy or `[shares]`). Several keys make a
    /// full-factorial grid (the first varies slowest).
    #[arg(long = "vary", value_name = "KEY=SPEC", required = true)]
    pub vary: Vec<String>,
    /// The output: .csv or .jsonl.
    #[arg(short = 'o', long = "output", value_name = "OUT", required = true)]
    pub output: Option<PathBuf>,
    /// Draws of the distribution keys (per grid point).
    #[arg(long, value_name = "N")]
    pub samples: Option<u64>,
    /// Seed of the draws.
    #[arg(long, value_name = "S", default_value_t = 0)]
    pub seed: u64,
    /// Draw a Latin hypercube instead of independent samples.
    #[arg(long)]
    pub latin: bool,
    /// Also each row's heaviest payload (kg) and fastest uniform duration (s) with its
    /// shares, as `coarm limits` gives them: columns `payload_kg` and `duration_s`.
    #[arg(long)]
    pub limits: bool,
    /// Keep the rows already in OUT and evaluate the rest.
    #[arg(long)]
    pub resume: bool,
    /// Threads (default: every core).
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
    /// Evaluate part I of N (from 0) of the rows, or `auto` from the Slurm array or
    /// Kubernetes Indexed Job environment.
    #[arg(long, value_name = "I/N|auto")]
    pub shard: Option<String>,
    /// Sample step (s) (default: each row's `trajectory.dt`).
    #[arg(long, value_name = "DT")]
    pub dt: Option<f64>,
    /// No progress bar and no summary (the binary's global `--quiet`).
    #[arg(skip)]
    pub quiet: bool,
}

/// `coarm sweep` subcommands.
#[derive(clap::Subcommand, Debug)]
pub enum Command {
    /// Merge shard outputs into the file one machine would have written.
    Merge(MergeArgs),
}

/// Arguments of `coarm sweep merge`.
#[derive(clap::Args, Debug)]
pub struct MergeArgs {
    /// The shards' outputs, in any order.
    #[arg(required = true)]
    pub inputs: Vec<PathBuf>,
    /// The merged output (same format as the inputs).
    #[arg(short = 'o', long = "output", value_name = "ALL")]
    pub output: PathBuf,
}

/// Set by Ctrl-C: the sweep stops taking rows, writes those in flight, and exits 130.
static CANCEL: AtomicBool = AtomicBool::new(false);

/// Runs `coarm sweep`.
pub fn run(args: Args) -> Result<ExitCode, SweepError> {
    if let Some(Command::Merge(m)) = args.command {
        let rows = crate::merge::merge(&m.inputs, &m.output)?;
        if args.quiet {
            return Ok(ExitCode::SUCCESS);
        }
        eprintln!(
            "{rows} rows from {} files in {}",
            m.inputs.len(),
            m.output.display()
        );
        return Ok(ExitCode::SUCCESS);
    }
    let (Some(scene), Some(output)) = (&args.scene, &args.output) else {
        return Err(SweepError::Option {
            option: "coarm sweep",
            expected: "SCENE and -o OUT (or `merge`)".into(),
            found: "neither".into(),
        });
    };
    if let Some(dt) = args.dt.filter(|dt| !(dt.is_finite() && *dt > 0.0)) {
        return Err(SweepError::Option {
            option: "--dt",
            expected: "a positive step (s)".into(),
            found: dt.to_string(),
        });
    }
    let jobs = match args.jobs {
        Some(0) => {
            return Err(SweepError::Option {
                option: "--jobs",
                expected: "at least 1 thread".into(),
                found: "0".into(),
            });
        }
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let shard = match &args.shard {
        Some(text) => Shard::parse(text, |name| std::env::var(name).ok())?,
        None => Shard::ALL,
    };
    let sampling = if args.latin {
        Sampling::LatinHypercube
    } else {
        Sampling::MonteCarlo
    };
    let plan = Plan::new(&args.vary, args.samples, args.seed, sampling)?;
    crate::output::Format::of(output)?;
    let text = std::fs::read_to_string(scene).map_err(SweepError::io(scene))?;
    let evaluator = Evaluator::new(scene, &text, &plan, args.dt)
        .map_err(|message| SweepError::Scene {
            path: scene.clone(),
            message,
        })?
        .with_limits(args.limits);
    for missing in evaluator.missing_keys() {
        eprintln!("warning: {missing}; every row is invalid");
    }
    // A second Ctrl-C stops at once (the file then ends at most with a cut line, which
    // --resume drops).
    let _ = ctrlc::set_handler(|| {
        if CANCEL.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
        eprintln!("\ninterrupted: writing the rows in progress (Ctrl-C again to stop now)");
    });
    let job = Job {
        plan: &plan,
        evaluator: &evaluator,
        output,
        shard,
        jobs,
        resume: args.resume,
        progress: !args.quiet && std::io::stderr().is_terminal(),
    };
    let done = run_job(job, &CANCEL)?;
    if !args.quiet {
        eprint!("{}", done.summary.render());
    }
    if done.interrupted() {
        eprintln!(
            "interrupted after {} of {} rows: `--resume` goes on from there",
            done.resumed + done.written,
            done.total
        );
        return Ok(ExitCode::from(130));
    }
    Ok(ExitCode::SUCCESS)
}
