//! `check`'s smallest singular values and collisions against computations that do not
//! share its shortcuts: σ_min by a full SVD of the task Jacobian at every sample (and by
//! the run's own eigensolver), collisions by testing every pair of shapes with parry at
//! every sample. Same minima at the same times, same contacts, on every shipped scene,
//! a variant with collisions, the benchmark's rings of PUMA 560s and a tight ring of eight
//! whose neighbours collide.

#[path = "../benches/ring/mod.rs"]
mod ring;

use coarm_carry::check::{JointReport, Peak, Report, check};
use coarm_carry::singular::PLATEAU;
use coarm_carry::xi::shares;
use coarm_carry::{Rig, Run};
use coarm_robot::nalgebra::{DMatrix, DVector, Matrix6xX};
use coarm_robot::parry3d_f64::shape::SharedShape;
use coarm_robot::{Collider, PackagePath, rigid_with, shapes_overlap};
use coarm_scene::Scene;
use std::path::Path;

fn scenes() -> Vec<(String, Scene)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let mut out = Vec::new();
    for name in [
        "wang1997_board",
        "puma_pair_heavy_box",
        "board_tilt_and_turn",
    ] {
        let path = dir.join(format!("{name}.toml"));
        out.push((name.to_string(), Scene::load(&path).unwrap()));
    }
    // The PUMA pair with its grasps lowered: the PUMA 560's forearm goes through the box.
    let path = dir.join("puma_pair_heavy_box.toml");
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace(
            "grasp.L = [-0.15, 0.0, 0.25]",
            "grasp.L = [-0.15, 0.0, 0.1]",
        )
        .replace("grasp.L = [0.15, 0.0, 0.25]", "grasp.L = [0.15, 0.0, 0.1]");
    out.push((
        "forearm through the box".into(),
        Scene::from_toml(&text, &path).unwrap(),
    ));
    for arms in [2, 8] {
        out.push((format!("ring of {arms}"), ring::ring(arms)));
    }
    // Eight arms close together: neighbours' links overlap, the broad phase keeps near
    // pairs from sample to sample.
    out.push(("tight ring of 8".into(), ring::ring_at(8, 0.12)));
    out
}

/// σ_min of the task rows by a full SVD.
fn svd_min(jac: &Matrix6xX<f64>, mask: &[bool; 6]) -> f64 {
    let rows: Vec<usize> = (0..6).filter(|&r| mask[r]).collect();
    let a = DMatrix::from_fn(rows.len(), jac.ncols(), |i, j| jac[(rows[i], j)]);
    a.svd(false, false).singular_values.min()
}

/// The first of the lowest values, a value replacing the minimum only when lower by more
/// than the plateau (the rule `check` documents).
fn keep_min(min: &mut Peak, value: f64, t: f64) {
    if !min.value.is_finite() || value < min.value * (1.0 - PLATEAU) {
        *min = Peak { value, t };
    }
}

/// (a, b, first, samples) of every contact, in the order first seen, by every pair.
fn brute_force_contacts(
    scene: &Scene,
    rigs: &[Rig],
    xi: &[f64],
    dt: f64,
) -> Vec<(String, String, f64, usize)> {
    let colliders: Vec<Collider> = rigs
        .iter()
        .zip(&scene.arms)
        .map(|(r, a)| {
            let urdf = &a.robot.as_ref().unwrap().urdf;
            Collider::from_urdf_file(urdf, &r.model, &PackagePath::default()).unwrap()
        })
        .collect();
    let holding: Vec<Vec<String>> = rigs.iter().map(|r| rigid_with(&r.model, r.tool)).collect();
    let object = scene
        .object_box
        .map(|b| SharedShape::cuboid(b.x / 2.0, b.y / 2.0, b.z / 2.0));
    let mut data: Vec<_> = rigs.iter().map(|r| r.model.new_data()).collect();
    let mut found: Vec<(String, String, f64, usize)> = Vec::new();
    let mut seen =
        |a: String, b: String, t: f64| match found.iter_mut().find(|c| c.0 == a && c.1 == b) {
            Some(c) => c.3 += 1,
            None => found.push((a, b, t, 1)),
        };
    let mut run = Run::new(scene, rigs, xi, dt).unwrap();
    while let Some(s) = run.next_sample().unwrap() {
        let mut poses = Vec::new();
        for (i, rig) in rigs.iter().enumerate() {
            rig.model
                .forward_kinematics(&mut data[i], s.arms[i].q.as_slice())
                .unwrap();
            let mut p = Vec::new();
            colliders[i].world_poses(&data[i], &mut p).unwrap();
            poses.push(p);
        }
        let name = |i: usize, k: usize| format!("{}/{}", rigs[i].name, colliders[i].shapes[k].link);
        for i in 0..rigs.len() {
            for (si, a) in colliders[i].shapes.iter().enumerate() {
                for j in i + 1..rigs.len() {
                    for (sj, b) in colliders[j].shapes.iter().enumerate() {
                        if shapes_overlap(&a.shape, &poses[i][si], &b.shape, &poses[j][sj]) {
                            seen(name(i, si), name(j, sj), s.object.t);
                        }
                    }
                }
                if let Some(o) = &object
                    && !holding[i].contains(&a.link)
                    && shapes_overlap(&a.shape, &poses[i][si], o, &s.object.pose())
                {
                    seen(name(i, si), "object".into(), s.object.t);
                }
            }
        }
    }
    found
}

#[test]
fn check_reports_the_minima_and_contacts_of_the_exhaustive_computation() {
    let mut contacts_seen = 0;
    for (name, scene) in scenes() {
        let rigs = coarm_carry::rigs(&scene).unwrap();
        let xi = shares(&scene, &rigs).unwrap().xi;
        let dt = scene.dt.max(0.02);
        let report = check(&scene, &rigs, &xi, dt, &PackagePath::default(), |_, _| {}).unwrap();

        // σ_min at every sample, by SVD and by the run's eigensolver.
        let mut by_svd = vec![
            Peak {
                value: f64::INFINITY,
                t: f64::NAN
            };
            rigs.len()
        ];
        let mut by_eigen = by_svd.clone();
        let mut data: Vec<_> = rigs.iter().map(|r| r.model.new_data()).collect();
        let mut jac: Vec<_> = rigs.iter().map(|r| Matrix6xX::zeros(r.dof())).collect();
        let mut run = Run::new(&scene, &rigs, &xi, dt)
            .unwrap()
            .track_singularity(true);
        while let Some(s) = run.next_sample().unwrap() {
            for (i, rig) in rigs.iter().enumerate() {
                let q = s.arms[i].q.as_slice();
                rig.model
                    .frame_jacobian(&mut data[i], q, rig.tool, &mut jac[i])
                    .unwrap();
                keep_min(
                    &mut by_svd[i],
                    svd_min(&jac[i], &rig.ik.options().mask),
                    s.object.t,
                );
                keep_min(&mut by_eigen[i], s.arms[i].sigma_min.unwrap(), s.object.t);
            }
        }
        for (i, arm) in report.arms.iter().enumerate() {
            for (what, oracle) in [("SVD", by_svd[i]), ("eigensolver", by_eigen[i])] {
                let (got, want) = (arm.sigma_min, oracle);
                assert!(
                    (got.value - want.value).abs() <= 1e-10 * want.value.max(1e-6),
                    "{name} {}: σ_min {} vs {what} {}",
                    arm.name,
                    got.value,
                    want.value
                );
                assert_eq!(
                    got.t, want.t,
                    "{name} {}: time of σ_min vs {what}",
                    arm.name
                );
            }
        }

        let want = brute_force_contacts(&scene, &rigs, &xi, dt);
        let got: Vec<_> = report
            .collisions
            .iter()
            .map(|c| (c.a.clone(), c.b.clone(), c.first, c.samples))
            .collect();
        assert_eq!(got, want, "{name}: contacts");
        if name.starts_with("tight ring") {
            assert!(
                got.iter().any(|c| c.1 != "object"),
                "{name}: neighbours' links overlap"
            );
        }
        contacts_seen += got.len();
    }
    assert!(
        contacts_seen > 0,
        "some scene collides, so the comparison tests contacts"
    );
}

/// A scene's name, its start time, its check report and, per arm and joint, a run's
/// largest |x| and its time.
type PeakCase = (String, f64, Report, Vec<Vec<(f64, f64)>>);

/// Every shipped scene's check report, with each joint's largest |x| over a plain run and
/// its first time (on a plateau, equal within 1e-9 relative, the first, as documented),
/// x the arm sample's entries that `pick` gives: the oracle of the peak tests below.
fn reports_and_run_peaks(pick: impl Fn(&coarm_carry::ArmSample) -> &DVector<f64>) -> Vec<PeakCase> {
    let mut out = Vec::new();
    for (name, scene) in scenes() {
        let rigs = coarm_carry::rigs(&scene).unwrap();
        let xi = shares(&scene, &rigs).unwrap().xi;
        let dt = scene.dt.max(0.02);
        let report = check(&scene, &rigs, &xi, dt, &PackagePath::default(), |_, _| {}).unwrap();
        let mut largest: Vec<Vec<(f64, f64)>> = rigs
            .iter()
            .map(|r| vec![(0.0, f64::NAN); r.dof()])
            .collect();
        let mut run = Run::new(&scene, &rigs, &xi, dt).unwrap();
        while let Some(s) = run.next_sample().unwrap() {
            for (arm, peaks) in s.arms.iter().zip(&mut largest) {
                for (x, peak) in pick(arm).iter().zip(peaks.iter_mut()) {
                    if peak.1.is_nan() || x.abs() > peak.0 * (1.0 + 1e-9) {
                        *peak = (x.abs(), s.object.t);
                    }
                }
            }
        }
        out.push((name, scene.trajectory.start(), report, largest));
    }
    out
}

/// Checks every joint's reported peak (`peak` of its report) against the run's: the same
/// value and time, or 0 at the start where the run's largest is below `noise`. Returns
/// how many joints were below it.
fn check_peaks(cases: &[PeakCase], noise: f64, peak: impl Fn(&JointReport) -> Peak) -> usize {
    let mut below = 0;
    for (name, start, report, largest) in cases {
        for (arm, peaks) in report.arms.iter().zip(largest) {
            for (joint, &(value, t)) in arm.joints.iter().zip(peaks) {
                let what = format!("{name} {} {}", arm.name, joint.name);
                let reported = peak(joint);
                if value < noise {
                    below += 1;
                    assert_eq!((reported.value, reported.t), (0.0, *start), "{what}");
                } else {
                    assert!((reported.value - value).abs() <= 1e-9 * value, "{what}");
                    assert!(
                        (reported.t - t).abs() < 1e-12,
                        "{what}: {} vs {t}",
                        reported.t
                    );
                }
            }
        }
    }
    below
}

/// Each joint's peak rate is the largest |q̇| of a plain run, at its (first) time; a joint that
/// does not move (every |q̇| below `RATE_NOISE`, rounding noise) peaks at 0 at the start
/// rather than wherever the noise was largest. The paper's board has such joints (the
/// PUMAs' waists and wrist rolls), so the case is exercised.
#[test]
fn peak_rates_are_the_runs_largest_and_still_joints_peak_at_zero_at_the_start() {
    let cases = reports_and_run_peaks(|arm| &arm.qd);
    let still = check_peaks(&cases, coarm_carry::check::RATE_NOISE, |j| j.rate);
    assert!(still > 0, "no joint stood still");
}

/// Each joint's peak torque is the largest |τ| of a plain run, at its (first) time; a joint
/// that carries nothing (every |τ| below `TORQUE_NOISE`, rounding noise) peaks at 0 at the
/// start rather than wherever the noise was largest. The PUMAs' wrist rolls and the Adept
/// One's turns on the paper's board are such joints, so the case is exercised.
#[test]
fn peak_torques_are_the_runs_largest_and_idle_joints_peak_at_zero_at_the_start() {
    let cases = reports_and_run_peaks(|arm| &arm.tau);
    let idle = check_peaks(&cases, coarm_carry::check::TORQUE_NOISE, |j| j.torque);
    assert!(idle > 0, "no joint carried nothing");
}

/// A check with collision geometry from a cache (a sweep's rows, `check_with`) reports
/// exactly what a check that reads it does, the first time and when the cache is warm;
/// the cache holds one collider per URDF (the PUMA pair's two robots, the rings' one).
#[test]
fn checks_with_a_collider_cache_report_the_same() {
    use coarm_carry::check::check_with;
    use coarm_carry::collide::ColliderCache;
    let mut all = scenes();
    all.push(("ring of 8".into(), ring::ring(8)));
    for (name, scene) in all {
        let rigs = coarm_carry::rigs(&scene).unwrap();
        let xi = shares(&scene, &rigs).unwrap().xi;
        let dt = scene.dt.max(0.02);
        let packages = PackagePath::default();
        let read = check(&scene, &rigs, &xi, dt, &packages, |_, _| {}).unwrap();
        let cache = ColliderCache::default();
        for pass in ["cold", "warm"] {
            let cached = check_with(&scene, &rigs, &xi, dt, &packages, &cache, |_, _| {});
            assert_eq!(
                format!("{read:?}"),
                format!("{:?}", cached.unwrap()),
                "{name} {pass}"
            );
        }
        let urdfs: std::collections::BTreeSet<_> = scene
            .arms
            .iter()
            .map(|a| a.robot.as_ref().unwrap().urdf.clone())
            .collect();
        assert_eq!(cache.len(), urdfs.len(), "{name}");
    }
}
