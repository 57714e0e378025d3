//! Evaluating the rows of a shard on every core and writing them in row order, as they
//! finish, one whole line at a time: the file is a valid prefix of the result at any
//! moment, so an interrupted sweep resumes where it stopped.
//!
//! Memory stays constant whatever the number of rows: rows are generated from their
//! index, and at most a window of a few rows per thread is in flight or waits for an
//! earlier one to be written.

use crate::error::SweepError;
use crate::evaluate::{Evaluator, Outcome, Verdict};
use crate::output::{Format, Record};
use crate::plan::Plan;
use crate::shard::Shard;
use crate::spec::Setting;
use crate::summary::Summary;
use rayon::iter::{ParallelBridge, ParallelIterator};
use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Seek, SeekFrom, Write};
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Condvar, Mutex};
use std::time::Duration;

/// What to run and where to write it.
#[derive(Debug, Clone, Copy)]
pub struct Job<'a> {
    /// The rows.
    pub plan: &'a Plan,
    /// How each row is evaluated.
    pub evaluator: &'a Evaluator,
    /// The output file.
    pub output: &'a Path,
    /// Which rows.
    pub shard: Shard,
    /// Threads (≥ 1).
    pub jobs: usize,
    /// Keep the rows already in `output` and evaluate the rest.
    pub resume: bool,
    /// Show a progress bar on stderr.
    pub progress: bool,
}

/// How a sweep ended.
#[derive(Debug, Clone)]
pub struct Done {
    /// Rows of the shard found in the output when resuming.
    pub resumed: u64,
    /// Rows evaluated and written by this run.
    pub written: u64,
    /// The shard's rows.
    pub total: u64,
    /// Every row of the file (resumed ones included).
    pub summary: Summary,
}

impl Done {
    /// True when rows are missing (the run was interrupted).
    pub fn interrupted(&self) -> bool {
        self.resumed + self.written < self.total
    }
}

/// Runs the job until every row of its shard is written or `cancel` is set (then the
/// rows in flight are finished and written, and the rest left for `--resume`).
pub fn run(job: Job<'_>, cancel: &AtomicBool) -> Result<Done, SweepError> {
    let format = Format::of(job.output)?;
    let keys = job.plan.keys();
    let total = job.shard.len(job.plan.len());
    let mut summary = Summary::new(keys.clone(), job.plan.is_random());
    let (mut file, resumed) = if job.resume && job.output.exists() {
        reopen(&job, format, &keys, &mut summary)?
    } else {
        let mut file = File::create(job.output).map_err(SweepError::io(job.output))?;
        if let Some(header) = format.header(&keys, job.evaluator.limits()) {
            file.write_all(header.as_bytes())
                .map_err(SweepError::io(job.output))?;
        }
        (file, 0)
    };
    let bar = job.progress.then(|| progress_bar(total, resumed));
    let window = 4 * job.jobs as u64 + 4;
    let gate = Gate {
        written: Mutex::new(resumed),
        moved: Condvar::new(),
        window,
    };
    let stop = AtomicBool::new(false);
    let halted = || stop.load(Ordering::Relaxed) || cancel.load(Ordering::Relaxed);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(job.jobs)
        .build()
        .map_err(|e| SweepError::Option {
            option: "--jobs",
            expected: "a number of threads this machine can start".into(),
            found: format!("{} ({e})", job.jobs),
        })?;
    let (tx, rx) = std::sync::mpsc::sync_channel::<(u64, Vec<Setting>, Outcome)>(window as usize);
    let mut next = resumed;
    let mut failure = None;
    std::thread::scope(|scope| {
        scope.spawn(|| {
            pool.install(|| {
                (resumed..total)
                    .take_while(|&p| gate.admit(p, &halted))
                    .par_bridge()
                    .for_each_with(tx, |tx, p| {
                        let values = job.plan.row(job.shard.row(p));
                        let outcome = evaluate_guarded(job.evaluator, &values);
                        // The writer only stops receiving after every sender is gone.
                        let _ = tx.send((p, values, outcome));
                    })
            })
        });
        let mut pending = BTreeMap::new();
        for (p, values, outcome) in rx {
            if failure.is_some() {
                continue;
            }
            pending.insert(p, (values, outcome));
            while let Some((values, outcome)) = pending.remove(&next) {
                let index = job.shard.row(next);
                let line = format.encode(index, &keys, &values, &outcome, job.evaluator.limits());
                if let Err(e) = file.write_all(line.as_bytes()) {
                    failure = Some(SweepError::Io {
                        path: job.output.to_path_buf(),
                        source: e,
                    });
                    stop.store(true, Ordering::Relaxed);
                    break;
                }
                let values = values.iter().map(ToString::to_string).collect();
                summary.add(&Record {
                    index,
                    values,
                    outcome,
                });
                next += 1;
                gate.advance(next);
                if let Some(bar) = &bar {
                    bar.set_position(next);
                }
            }
        }
    });
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    if let Some(e) = failure {
        return Err(e);
    }
    file.flush().map_err(SweepError::io(job.output))?;
    Ok(Done {
        resumed,
        written: next - resumed,
        total,
        summary,
    })
}

/// Evaluates a row; a panic in the evaluation is that row's verdict, not the sweep's end.
fn evaluate_guarded(evaluator: &Evaluator, values: &[Setting]) -> Outcome {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| evaluator.evaluate(values)))
        .unwrap_or_else(|panic| {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            Outcome::failed(
                Verdict::Invalid,
                Vec::new(),
                &format!("internal error evaluating this row: {what}"),
            )
        })
}

/// Holds back rows more than a window ahead of the last one written.
struct Gate {
    written: Mutex<u64>,
    moved: Condvar,
    window: u64,
}

impl Gate {
    /// Waits until row `p` is inside the window; false when the sweep stops.
    fn admit(&self, p: u64, halted: &impl Fn() -> bool) -> bool {
        let mut written = self.written.lock().expect("no panic holds the gate");
        while p >= *written + self.window && !halted() {
            // The timeout notices a stop that no write will announce.
            written = self
                .moved
                .wait_timeout(written, Duration::from_millis(50))
                .expect("no panic holds the gate")
                .0;
        }
        !halted()
    }

    fn advance(&self, written: u64) {
        *self.written.lock().expect("no panic holds the gate") = written;
        self.moved.notify_all();
    }
}

fn progress_bar(total: u64, done: u64) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(total);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{elapsed_precise} [{wide_bar}] {pos}/{len} rows, {per_sec}, ETA {eta}",
        )
        .expect("a valid template"),
    );
    bar.set_position(done);
    bar.reset_eta();
    bar
}

/// Opens an output to resume: checks that its rows are this sweep's shard's first rows
/// (same keys and values), counts them, and drops a last line cut short by an interrupt.
fn reopen(
    job: &Job<'_>,
    format: Format,
    keys: &[String],
    summary: &mut Summary,
) -> Result<(File, u64), SweepError> {
    let path = job.output;
    let mut file = OpenOptions::new()
        .read(true)
        .write(true)
        .open(path)
        .map_err(SweepError::io(path))?;
    let mut reader = BufReader::new(&file);
    let (mut kept, mut rows, mut line_no) = (0u64, 0u64, 0u64);
    let mut line = String::new();
    let limits = job.evaluator.limits();
    let header = format.header(keys, limits);
    let total = job.shard.len(job.plan.len());
    loop {
        line.clear();
        let n = reader.read_line(&mut line).map_err(SweepError::io(path))?;
        if n == 0 || !line.ends_with('\n') {
            break; // the end, or a line the interrupt cut short
        }
        line_no += 1;
        if line_no == 1 && header.is_some() {
            if Some(&line) != header.as_ref() {
                return Err(SweepError::rows(
                    path,
                    format!(
                        "--resume: the header is {:?}, this sweep's is {:?} (other keys, or --limits?)",
                        line.trim_end(),
                        header.as_deref().unwrap_or("").trim_end()
                    ),
                ));
            }
            kept += n as u64;
            continue;
        }
        let record = format
            .decode(line.trim_end_matches('\n'), keys, limits)
            .map_err(|e| SweepError::rows(path, format!("line {line_no}: {e}")))?;
        let expected = job.shard.row(rows);
        let values: Vec<String> = if rows < total {
            job.plan
                .row(expected)
                .iter()
                .map(ToString::to_string)
                .collect()
        } else {
            Vec::new()
        };
        if rows >= total || record.index != expected || record.values != values {
            return Err(SweepError::rows(
                path,
                format!(
                    "--resume: line {line_no} is row {} ({}), this sweep's shard has row {expected} ({}) there: was it run with other keys, values, seed or shard?",
                    record.index,
                    record.values.join(", "),
                    values.join(", ")
                ),
            ));
        }
        summary.add(&record);
        rows += 1;
        kept += n as u64;
    }
    drop(reader);
    file.set_len(kept).map_err(SweepError::io(path))?;
    file.seek(SeekFrom::Start(kept))
        .map_err(SweepError::io(path))?;
    if kept == 0
        && let Some(header) = &header
    {
        // The interrupt came before the header was whole.
        file.write_all(header.as_bytes())
            .map_err(SweepError::io(path))?;
    }
    Ok((file, rows))
}
