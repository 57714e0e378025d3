//! One full sample of the paper's scene: allocation (Eqs. (4)–(6)) for three arms, then
//! for each arm IK (warm-started), q̇, q̈, RNEA, drive torques and Jᵀw; and, in the same
//! run as its yardstick, the three arms' RNEA + frame Jacobian at the same samples' q.

use coarm_carry::Run;
use coarm_robot::nalgebra::{DVector, Matrix6xX, Vector3};
use coarm_scene::Scene;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::Path;

fn paper_sample(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/wang1997_board.toml");
    let scene = Scene::load(&path).expect("the paper scene");
    let rigs = coarm_carry::rigs(&scene).expect("its robots");
    let xi = scene.fixed_xi().expect("fixed shares");
    let states: Vec<_> = scene.trajectory.states(scene.dt).collect();
    // Every sample's (q, q̇, q̈) per arm, for the yardstick.
    let mut motions: Vec<Vec<[DVector<f64>; 3]>> = vec![Vec::new(); rigs.len()];
    let mut run = Run::new(&scene, &rigs, &xi, scene.dt).expect("a run");
    for s in &states {
        let sample = run.step(s).expect("feasible");
        for (m, a) in motions.iter_mut().zip(&sample.arms) {
            m.push([a.q.clone(), a.qd.clone(), a.qdd.clone()]);
        }
    }
    let mut run = Run::new(&scene, &rigs, &xi, scene.dt).expect("a run");
    let mut k = 0;
    c.bench_function("paper scene: one sample (allocation + 3 arms)", |b| {
        b.iter(|| {
            // Walk the trajectory in order so that IK is warm-started as in a real run.
            let sample = run
                .step(black_box(&states[k % states.len()]))
                .expect("feasible");
            k += 1;
            black_box(sample.arms[0].tau[0])
        })
    });
    let mut data: Vec<_> = rigs.iter().map(|r| r.model.new_data()).collect();
    let mut jac: Vec<_> = rigs.iter().map(|r| Matrix6xX::zeros(r.dof())).collect();
    let g = Vector3::new(0.0, 0.0, -9.8);
    let mut k = 0;
    c.bench_function("paper scene: 3 arms' RNEA + frame Jacobian", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for (i, rig) in rigs.iter().enumerate() {
                let [q, qd, qdd] = &motions[i][k % states.len()];
                let (q, qd, qdd) = (q.as_slice(), qd.as_slice(), qdd.as_slice());
                rig.model
                    .frame_jacobian(&mut data[i], q, rig.tool, &mut jac[i])
                    .expect("jacobian");
                let tau = rig
                    .model
                    .rnea(&mut data[i], q, qd, qdd, &g, None)
                    .expect("rnea");
                sum += tau[0] + jac[i][(0, 0)];
            }
            k += 1;
            black_box(sum)
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().measurement_time(std::time::Duration::from_secs(4));
    targets = paper_sample
}
criterion_main!(benches);
