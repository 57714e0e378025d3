//! The benchmark's rings of PUMA 560s are carries that hold: every arm reaches and
//! follows its grasp, no limit is broken and no link touches another arm or the plate.

#[path = "../benches/ring/mod.rs"]
mod ring;

use coarm_carry::check::check;
use coarm_carry::xi::shares;
use coarm_robot::PackagePath;

#[test]
fn rings_of_two_and_eight_pumas_are_feasible() {
    for arms in [2, 8] {
        let scene = ring::ring(arms);
        let rigs = coarm_carry::rigs(&scene).unwrap();
        let shares = shares(&scene, &rigs).unwrap();
        assert!(shares.infeasible.is_none(), "{arms} arms");
        let xi = shares.xi;
        let report = check(&scene, &rigs, &xi, 0.01, &PackagePath::default(), |_, _| {}).unwrap();
        assert_eq!(report.arms.len(), arms);
        assert!(report.feasible(), "{arms} arms: {:?}", report.violations());
        assert!(report.collisions.is_empty());
    }
}
