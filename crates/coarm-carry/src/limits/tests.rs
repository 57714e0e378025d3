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

/// q′ and q″ from the pipeline's differential kinematics against central finite
/// differences of the IK positions q(s) (step h = 1e-4 of s, error O(h²)), on every leg
/// of the heavy box and the board (13 points: none on the board's segment boundaries,
/// where X″ jumps).
#[test]
fn path_derivatives_match_finite_differences_of_ik() {
    for name in ["puma_pair_heavy_box", "wang1997_board"] {
        let s = scene(name);
        let rigs = crate::rigs(&s).unwrap();
        let xi = crate::xi::shares(&s, &rigs).unwrap().xi;
        for (i, leg) in s.trajectory.legs().iter().enumerate() {
            if !leg.moves() {
                continue;
            }
            let (s0, s1) = leg.range();
            let h = 1e-4 * (s1 - s0);
            let path = path::sample_leg(&s, &rigs, &xi, leg, i, 13).unwrap();
            for k in 1..12 {
                let at = path.s[k];
                let q = |x: f64| {
                    let mut run = Run::new(&s, &rigs, &xi, s.dt).unwrap();
                    // Seed from the sampled point, then reach x.
                    run.step(&leg.state(at, 0.0, 0.0)).unwrap();
                    let sample = run.step(&leg.state(x, 0.0, 0.0)).unwrap();
                    sample
                        .arms
                        .iter()
                        .map(|a| a.q.as_slice().to_vec())
                        .collect::<Vec<_>>()
                };
                let (minus, mid, plus) = (q(at - h), q(at), q(at + h));
                for (a, arm) in path.arms.iter().enumerate() {
                    let n = mid[a].len();
                    for j in 0..n {
                        let d1 = (plus[a][j] - minus[a][j]) / (2.0 * h);
                        let d2 = (plus[a][j] - 2.0 * mid[a][j] + minus[a][j]) / (h * h);
                        let (dq, ddq) = (arm.dq[k * n + j], arm.ddq[k * n + j]);
                        assert!(
                            (d1 - dq).abs() < 1e-5 * (1.0 + dq.abs()),
                            "{name} leg {i} point {k} arm {a} joint {j}: q′ {dq} vs {d1}"
                        );
                        assert!(
                            (d2 - ddq).abs() < 1e-2 * (1.0 + ddq.abs()),
                            "{name} leg {i} point {k} arm {a} joint {j}: q″ {ddq} vs {d2}"
                        );
                    }
                }
            }
        }
    }
}

/// The pipeline at a state moving with (ṡ, s̈) along the path gives exactly
/// a·s̈ + b·ṡ² + c + D·ṡ from the three unit states: the torque is linear in s̈ and ṡ²
/// (drives included: the sliding direction of q′ṡ is that of q′).
#[test]
fn path_torques_are_linear_in_the_path_acceleration_and_speed_squared() {
    let s = scene("puma_pair_heavy_box");
    let rigs = crate::rigs(&s).unwrap();
    let xi = crate::xi::shares(&s, &rigs).unwrap().xi;
    let legs = s.trajectory.legs();
    let path = path::sample_leg(&s, &rigs, &xi, &legs[0], 0, 21).unwrap();
    let mut run = Run::new(&s, &rigs, &xi, s.dt).unwrap();
    for k in 1..20 {
        for (sd, sdd) in [(0.7, -2.3), (3.1, 4.0), (0.2, 0.0)] {
            let sample = run.step(&legs[0].state(path.s[k], sd, sdd)).unwrap();
            for (i, arm) in sample.arms.iter().enumerate() {
                let p = &path.arms[i];
                let n = arm.tau.len();
                for j in 0..n {
                    let m = k * n + j;
                    let predicted = p.a[m] * sdd + p.b[m] * sd * sd + p.c[m] + p.viscous[m] * sd;
                    let scale = 1.0 + arm.tau[j].abs();
                    assert!(
                        (arm.tau[j] - predicted).abs() < 1e-7 * scale,
                        "point {k} arm {i} joint {j}: {} vs {predicted}",
                        arm.tau[j]
                    );
                }
            }
        }
    }
}

/// The coefficients of a leg sampled with one set of shares and moved to another
/// ([`path::LegPath::reshared`]) equal those the pipeline gives when the leg is sampled
/// with the other shares.
#[test]
fn reshared_coefficients_equal_the_pipeline_with_those_shares() {
    for (name, to) in [
        ("wang1997_board", vec![0.6, 0.1, 0.3]),
        ("puma_pair_heavy_box", vec![0.9, 0.1]),
    ] {
        let s = scene(name);
        let rigs = crate::rigs(&s).unwrap();
        let xi = crate::xi::shares(&s, &rigs).unwrap().xi;
        let leg = &s.trajectory.legs()[0];
        let moved = path::sample_leg(&s, &rigs, &xi, leg, 0, 17)
            .unwrap()
            .reshared(&to);
        let fresh = path::sample_leg(&s, &rigs, &to, leg, 0, 17).unwrap();
        for (m, f) in moved.arms.iter().zip(&fresh.arms) {
            for (x, y) in [(&m.a, &f.a), (&m.b, &f.b), (&m.c, &f.c)] {
                for (x, y) in x.iter().zip(y) {
                    assert!((x - y).abs() < 1e-9 * (1.0 + y.abs()), "{name}: {x} vs {y}");
                }
            }
        }
    }
}

/// With two arms the shares are one number: the search's duration is within 1e-4 of the
/// smallest of 51 evenly spaced shares timed on the full grid (the search stops at
/// steps of 1/512 of share, and the duration is flat near its minimum), and no faster
/// than the bound from the rate limits alone.
#[test]
fn the_best_shares_search_finds_the_minimum_of_a_brute_force_scan() {
    for name in ["puma_pair_heavy_box", "board_tilt_and_turn"] {
        let s = scene(name);
        let rigs = crate::rigs(&s).unwrap();
        let xi = crate::xi::shares(&s, &rigs).unwrap().xi;
        let sampled = Sampled::gather(&s, &rigs, &xi, s.dt).unwrap();
        let legs = path::sample_path(&s, &rigs, &xi, s.dt).unwrap();
        let seeds = best::seeds(&sampled, None, None);
        let found = best::best_time_optimal(&sampled, &legs, &seeds, 1.0, None)
            .unwrap()
            .unwrap();
        let scan = (0..=50)
            .map(|k| {
                let x = k as f64 / 50.0;
                let legs = best::reshared(&legs, &[x, 1.0 - x]);
                topp::time_optimal(&sampled, &legs, 1.0).map_or(f64::INFINITY, |t| t.duration)
            })
            .fold(f64::INFINITY, f64::min);
        let t = found.timing.duration;
        assert!(scan.is_finite(), "{name}");
        assert!(
            t <= scan * (1.0 + 1e-4),
            "{name}: search {t} vs scan {scan}"
        );
        assert!(t >= found.timing.rate_bound, "{name}");
        assert!((found.xi.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        assert!(found.xi.iter().all(|x| *x >= 0.0));
    }
}
