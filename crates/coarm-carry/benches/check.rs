//! The whole `check` against the step it is built on, per sample, in the same run:
//! * the paper scene at dt = 0.1 ms (32 001 samples): the run alone (allocation, IK, q̇, q̈,
//!   RNEA, Jᵀw for three arms) and `check` (the run, plus limits, ξ evidence, σ_min and
//!   collisions);
//! * rings of 2 and 8 PUMA 560s (`ring/mod.rs`), per arm and sample: `check`'s cost per
//!   arm should not grow with the number of arms.
//!
//! Throughput is in samples (paper scene) or arm-samples (rings) per second.

mod ring;
mod whole;

use coarm_scene::Scene;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::Path;
use whole::{check_all, run_all};

fn compare(c: &mut Criterion, group: &str, scene: &Scene, dt: f64, per_sample: u64) {
    let rigs = coarm_carry::rigs(scene).expect("its robots");
    let xi = coarm_carry::xi::shares(scene, &rigs).expect("shares").xi;
    let samples = scene.trajectory.sample_times(dt).count() as u64;
    let mut g = c.benchmark_group(group);
    g.sample_size(10);
    g.throughput(Throughput::Elements(samples * per_sample));
    g.bench_function("run", |b| {
        b.iter(|| black_box(run_all(scene, &rigs, &xi, dt)))
    });
    g.bench_function("check", |b| {
        b.iter(|| black_box(check_all(scene, &rigs, &xi, dt)))
    });
    g.finish();
}

fn paper_scene(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/wang1997_board.toml");
    let scene = Scene::load(&path).expect("the paper scene");
    compare(c, "paper scene, dt = 0.1 ms, per sample", &scene, 1e-4, 1);
}

fn rings(c: &mut Criterion) {
    for arms in [2, 8] {
        let scene = ring::ring(arms);
        let group = format!("ring of {arms} PUMA 560s, dt = 1 ms, per arm and sample");
        compare(c, &group, &scene, 1e-3, arms as u64);
    }
}

criterion_group!(benches, paper_scene, rings);
criterion_main!(benches);
