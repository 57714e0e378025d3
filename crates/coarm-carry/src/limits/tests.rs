use super::*;
use coarm_scene::Scene;

fn scene(name: &str) -> Scene {
    let path = format!("{}/../../scenes/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    Scene::load(std::path::Path::new(&path)).unwrap()
}

/// The pipeline run on the trajectory slowed by κ gives, at each scaled sample, the
/// torques (A + C) + D/κ + B/κ² of the nominal samples, drives included: the split is
/// exact (to IK tolerance).
fn slowed_torques_are_static_plus_dynamic_over_kappa_squared(name: &str) {
    let s = scene(name);
    let rigs = crate::rigs(&s).unwrap();
    assert!(rigs.iter().any(|r| {
        r.model
            .drives()
            .iter()
            .any(|d| d.damping > 0.0 && d.friction > 0.0)
    }));
    let xi = crate::xi::shares(&s, &rigs).unwrap().xi;
    let sampled = Sampled::gather(&s, &rigs, &xi, s.dt).unwrap();
    let split = sampled.speed_torques().unwrap();
    for kappa in [0.5, 1.7] {
        let mut slow = s.clone();
        slow.trajectory = s.trajectory.slowed(kappa);
        let mut run = Run::new(&slow, &rigs, &xi, s.dt * kappa).unwrap();
        let (mut k, mut worst) = (0, 0.0f64);
        while let Some(sample) = run.next_sample().unwrap() {
            assert!((sample.object.t - kappa * sampled.times[k]).abs() < 1e-9);
            for (i, arm) in sample.arms.iter().enumerate() {
                for j in 0..arm.tau.len() {
                    if sampled.arms[i].effort[j] == 0.0 {
                        continue;
                    }
                    let predicted = split[i].torque(k, j, 1.0 / kappa);
                    let scale = sampled.arms[i].effort[j];
                    worst = worst.max((arm.tau[j] - predicted).abs() / scale);
                }
            }
            k += 1;
        }
        assert_eq!(k, sampled.times.len());
        assert!(
            worst < 1e-7,
            "{name}, κ = {kappa}: |τ − (A + C + D/κ + B/κ²)|/τmax up to {worst}"
        );
    }
}

#[test]
fn the_speed_split_is_exact_on_the_paper_board() {
    slowed_torques_are_static_plus_dynamic_over_kappa_squared("wang1997_board");
}

#[test]
fn the_speed_split_is_exact_on_the_heavy_box() {
    slowed_torques_are_static_plus_dynamic_over_kappa_squared("puma_pair_heavy_box");
}

/// An object of mass k·M (inertia k·I) changes each torque by (k − 1)·ξ·unit: the
/// pipeline on the heavier object agrees with the affine form.
#[test]
fn a_heavier_object_adds_its_share_of_the_unit_load() {
    let s = scene("wang1997_board");
    let rigs = crate::rigs(&s).unwrap();
    let xi = s.fixed_xi().unwrap();
    let sampled = Sampled::gather(&s, &rigs, &xi, s.dt).unwrap();
    let k = 2.5;
    let mut heavy = s.clone();
    heavy.object =
        coarm_stick::RigidObject::new(s.object.mass() * k, s.object.inertia() * k).unwrap();
    let mut run = Run::new(&heavy, &rigs, &xi, s.dt).unwrap();
    let mut n = 0;
    while let Some(sample) = run.next_sample().unwrap() {
        for (i, arm) in sample.arms.iter().enumerate() {
            let a = &sampled.arms[i];
            for j in 0..arm.tau.len() {
                let idx = n * a.joints.len() + j;
                if a.effort[j] == 0.0 {
                    continue;
                }
                let predicted = a.own[idx] + xi[i] * k * a.unit[idx];
                assert!((arm.tau[j] - predicted).abs() < 1e-8 * a.effort[j]);
            }
        }
        n += 1;
    }
    assert_eq!(n, sampled.times.len());
}
