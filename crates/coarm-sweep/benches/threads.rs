//! A sweep's throughput with one thread and with two, in the same run (#12: ≥ 1.8× on
//! two cores): 32 rows of the paper scene (`object.mass` over a grid, dt = 0.01 s), each
//! checked as `coarm check` does and written in row order to a CSV file, exactly the
//! path `coarm sweep` takes. Throughput is in rows per second.

use coarm_sweep::evaluate::Evaluator;
use coarm_sweep::plan::{Plan, Sampling};
use coarm_sweep::shard::Shard;
use coarm_sweep::sweep::{Job, run};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::path::Path;
use std::sync::atomic::AtomicBool;

const ROWS: u64 = 32;

/// Every row of `plan`, on `jobs` threads, to `output`.
fn sweep(plan: &Plan, evaluator: &Evaluator, output: &Path, jobs: usize) {
    let job = Job {
        plan,
        evaluator,
        output,
        shard: Shard::ALL,
        jobs,
        resume: false,
        progress: false,
    };
    let done = run(job, &AtomicBool::new(false)).expect("a sweep");
    assert_eq!(done.written, ROWS);
}

fn threads(c: &mut Criterion) {
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/wang1997_board.toml");
    let text = std::fs::read_to_string(&scene).expect("the paper scene");
    let vary = [format!("object.mass=4.4..4.8:{ROWS}")];
    let plan = Plan::new(&vary, None, 0, Sampling::MonteCarlo).expect("a plan");
    let evaluator = Evaluator::new(&scene, &text, &plan, Some(0.01)).expect("an evaluator");
    let dir = tempfile::tempdir().expect("a temporary folder");
    let output = dir.path().join("rows.csv");
    let mut group = c.benchmark_group("sweep_paper_scene");
    group.throughput(Throughput::Elements(ROWS));
    group.sample_size(10);
    for jobs in [1, 2] {
        group.bench_function(format!("jobs_{jobs}"), |b| {
            b.iter(|| sweep(&plan, &evaluator, &output, jobs))
        });
    }
    group.finish();
}

criterion_group!(benches, threads);
criterion_main!(benches);
