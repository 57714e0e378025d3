//! The run alone and the whole `check` of a scene, as the check benches time them.

use coarm_carry::check::check;
use coarm_carry::{Rig, Run};
use coarm_robot::PackagePath;
use coarm_scene::Scene;

/// Every sample of the run alone.
pub fn run_all(scene: &Scene, rigs: &[Rig], xi: &[f64], dt: f64) -> f64 {
    let mut run = Run::new(scene, rigs, xi, dt).expect("a run");
    let mut last = 0.0;
    while let Some(s) = run.next_sample().expect("feasible") {
        last = s.arms[0].tau[0];
    }
    last
}

/// The whole check.
pub fn check_all(scene: &Scene, rigs: &[Rig], xi: &[f64], dt: f64) -> usize {
    let packages = PackagePath::default();
    let report = check(scene, rigs, xi, dt, &packages, |_, _| {}).expect("a report");
    report.samples + report.collisions.len()
}
