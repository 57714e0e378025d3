//! `coarm limits` against `coarm check` on the paper's scene, in the same run: the work
//! of each command after the scene and robots are loaded. `limits` samples the carry
//! (each sample also re-evaluated held still), computes the heaviest object and the
//! fastest uniform timing for the scene's and the best shares, then samples the path (a
//! step and two re-evaluations at its pose per grid point) and runs TOPP-RA with the
//! scene's shares and in the search for the best constant shares; `check` runs the carry
//! once with collision and singularity tracking. Goal: limits within 3× check.

use coarm_carry::limits::path::sample_path;
use coarm_carry::limits::topp::time_optimal;
use coarm_carry::limits::{Sampled, best};
use coarm_robot::PackagePath;
use coarm_scene::Scene;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::Path;

fn limits_vs_check(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/wang1997_board.toml");
    let scene = Scene::load(&path).expect("the paper scene");
    let rigs = coarm_carry::rigs(&scene).expect("its robots");
    let xi = coarm_carry::xi::shares(&scene, &rigs).expect("shares").xi;
    let packages = PackagePath::with_environment(&[]);
    let mut group = c.benchmark_group("paper_scene");
    group.sample_size(10);
    group.bench_function("check", |b| {
        b.iter(|| {
            coarm_carry::check::check(&scene, &rigs, &xi, scene.dt, &packages, |_, _| {})
                .expect("checked")
        })
    });
    group.bench_function("limits", |b| {
        b.iter(|| {
            let s = Sampled::gather(&scene, &rigs, &xi, scene.dt).expect("sampled");
            black_box(s.heaviest_fixed().ok());
            black_box(s.fastest_fixed().ok());
            let (heaviest, fastest) = (s.heaviest_best(), s.fastest_best());
            let legs = sample_path(&scene, &rigs, &xi, scene.dt).expect("the path");
            let at_scene = time_optimal(&s, &legs, 1.0).expect("a timing");
            let seeds = best::seeds(&s, heaviest.as_ref().ok(), fastest.as_ref().ok());
            let found =
                best::best_time_optimal(&s, &legs, &seeds, 1.0, Some(&at_scene)).expect("shares");
            black_box(found.expect("a timing").timing.duration)
        })
    });
    group.finish();
}

criterion_group!(benches, limits_vs_check);
criterion_main!(benches);
