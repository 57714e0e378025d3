//! One full sample of the paper's scene (`paper/mod.rs`) and, in the same run as its
//! yardstick, the three arms' RNEA + frame Jacobian at the same samples' q.

mod paper;

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn paper_sample(c: &mut Criterion) {
    let paper = paper::Paper::load();
    let mut run = paper.run();
    let mut k = 0;
    c.bench_function("paper scene: one sample (allocation + 3 arms)", |b| {
        b.iter(|| {
            k += 1;
            black_box(paper.step(&mut run, k - 1))
        })
    });
    let mut buffers = paper.yardstick_buffers();
    let mut k = 0;
    c.bench_function("paper scene: 3 arms' RNEA + frame Jacobian", |b| {
        b.iter(|| {
            k += 1;
            black_box(paper.yardstick(&mut buffers, k - 1))
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().measurement_time(std::time::Duration::from_secs(4));
    targets = paper_sample
}
criterion_main!(benches);
