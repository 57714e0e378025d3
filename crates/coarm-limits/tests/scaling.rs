//! The closed forms of `scaling` against brute-force bisection on the torques
//! themselves, and the binding constraint checked at 0.999× and 1.001× the factor.

use coarm_limits::Bound;
use coarm_limits::scaling::{
    AffineTorques, JointRates, ScalingError, ScalingLimit, SpeedTorques, TorqueBinding,
    fastest_scaling, heaviest_best, heaviest_fixed,
};
use proptest::prelude::*;

/// Every `|base + λ·slope| ≤ limit` of one arm, directly.
/// The torques as functions of the speed factor, without viscous friction.
fn speed(arms: &[AffineTorques]) -> Vec<SpeedTorques> {
    arms.iter().map(SpeedTorques::without_viscous).collect()
}

fn holds(arm: &AffineTorques, lambda: f64) -> bool {
    (0..arm.samples())
        .all(|t| (0..arm.joints()).all(|j| arm.torque(t, j, lambda).abs() <= arm.limit(j)))
}

/// The largest value in [0, cap] where `ok` holds, assuming `ok(0)` and one switch.
fn bisect(ok: impl Fn(f64) -> bool, cap: f64) -> f64 {
    if ok(cap) {
        return cap;
    }
    let (mut lo, mut hi) = (0.0, cap);
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if ok(mid) { lo = mid } else { hi = mid }
    }
    lo
}

fn binding_fails(arms: &[AffineTorques], b: TorqueBinding, lambda: f64) -> bool {
    let tau = arms[b.arm].torque(b.sample, b.joint, lambda);
    let limit = arms[b.arm].limit(b.joint);
    match b.bound {
        Bound::Upper => tau > limit,
        Bound::Lower => tau < -limit,
    }
}

/// Random arms whose own torques are within their limits (|a| < τmax), so λ = 0 holds.
fn arb_arms() -> impl Strategy<Value = Vec<AffineTorques>> {
    let arm = (1usize..7, 1usize..40).prop_flat_map(|(joints, samples)| {
        (
            prop::collection::vec(-0.9..0.9f64, joints * samples),
            prop::collection::vec(
                prop_oneof![4 => -20.0..20.0f64, 1 => Just(0.0)],
                joints * samples,
            ),
            prop::collection::vec(1.0..50.0f64, joints),
        )
            .prop_map(move |(frac, slope, limit)| {
                let base = frac
                    .iter()
                    .enumerate()
                    .map(|(i, f)| f * limit[i % joints])
                    .collect();
                AffineTorques::new(joints, base, slope, limit).unwrap()
            })
    });
    prop::collection::vec(arm, 1..5)
}

proptest! {
    #[test]
    fn capacity_matches_bisection(arms in arb_arms()) {
        for (i, arm) in arms.iter().enumerate() {
            let r = arm.range(i).unwrap();
            prop_assert_eq!(r.min, 0.0);
            let brute = bisect(|l| holds(arm, l), 1e6);
            if r.max == f64::INFINITY {
                prop_assert_eq!(brute, 1e6);
                prop_assert!(r.max_by.is_none());
                continue;
            }
            prop_assert!((r.max - brute).abs() <= 1e-9 * (1.0 + brute), "{} vs {}", r.max, brute);
            prop_assert!(holds(arm, 0.999 * r.max));
            let b = r.max_by.unwrap();
            prop_assert!(binding_fails(&arms, b, 1.001 * r.max));
        }
    }

    #[test]
    fn heaviest_fixed_matches_bisection(arms in arb_arms(), raw in prop::collection::vec(0.0..1.0f64, 5)) {
        let raw = &raw[..arms.len()];
        let total: f64 = raw.iter().sum();
        prop_assume!(total > 1e-3);
        let xi: Vec<f64> = raw.iter().map(|x| x / total).collect();
        let r = heaviest_fixed(&arms, &xi).unwrap();
        let all_hold = |k: f64| arms.iter().zip(&xi).all(|(a, x)| holds(a, k * x));
        let brute = bisect(all_hold, 1e7);
        if r.factor == f64::INFINITY {
            prop_assert_eq!(brute, 1e7);
        } else {
            prop_assert!((r.factor - brute).abs() <= 1e-9 * (1.0 + brute), "{} vs {}", r.factor, brute);
            prop_assert!(all_hold(0.999 * r.factor));
            let b = r.limited_by.unwrap();
            prop_assert!(binding_fails(&arms, b, 1.001 * r.factor * xi[b.arm]));
        }
    }

    /// k_best = Σc: the shares ξ_i = c_i/Σc carry 0.999·k_best, and at 1.001·k_best no
    /// shares do: every random point of the simplex, and each arm's own best share
    /// (all of it), leave some arm over a limit.
    #[test]
    fn heaviest_best_is_the_sum_of_capacities(arms in arb_arms(), samples in prop::collection::vec(prop::collection::vec(0.0..1.0f64, 5), 50)) {
        let r = heaviest_best(&arms).unwrap();
        prop_assume!(r.factor.is_finite() && r.factor > 0.0);
        let xi = r.xi.clone().unwrap();
        let carries = |k: f64, xi: &[f64]| arms.iter().zip(xi).all(|(a, x)| holds(a, k * x));
        prop_assert!(carries(0.999 * r.factor, &xi));
        for raw in &samples {
            let raw = &raw[..arms.len()];
            let total: f64 = raw.iter().sum();
            if total < 1e-6 { continue; }
            let other: Vec<f64> = raw.iter().map(|x| x / total).collect();
            prop_assert!(!carries(1.001 * r.factor, &other), "shares {:?} carry more", other);
        }
        prop_assert!(!carries(1.001 * r.factor, &xi));
        for (i, c) in r.capacities.iter().enumerate() {
            let b = c.max_by.unwrap();
            prop_assert_eq!(b.arm, i);
            prop_assert!(binding_fails(&arms, b, 1.001 * c.max));
        }
    }

    /// u* of the torques and rates against bisection on u of every constraint written
    /// out: |A + u·B| ≤ τmax and |q̇|·√u ≤ q̇max.
    #[test]
    fn fastest_scaling_matches_bisection(arms in arb_arms(), with_rates in any::<bool>(), seed in 0.1..3.0f64) {
        let rates: Vec<JointRates> = if with_rates {
            arms.iter().map(|a| {
                let n = a.samples() * a.joints();
                let rate = (0..n).map(|i| seed * ((i as f64 * 1.7).sin())).collect();
                JointRates::new(a.joints(), rate, vec![1.0 + seed; a.joints()]).unwrap()
            }).collect()
        } else {
            vec![]
        };
        let rate_ok = |u: f64| {
            rates.iter().zip(&arms).all(|(_, a)| {
                let n = a.samples() * a.joints();
                (0..n).all(|i| (seed * ((i as f64 * 1.7).sin())).abs() * u.sqrt() <= 1.0 + seed)
            })
        };
        let ok = |u: f64| arms.iter().all(|a| holds(a, u)) && rate_ok(u);
        let s = fastest_scaling(&speed(&arms), &rates).unwrap();
        let brute = bisect(ok, 1e8);
        if s.is_unbounded() {
            prop_assert_eq!(brute, 1e8);
            prop_assert_eq!(s.kappa_min, 0.0);
        } else {
            prop_assert!((s.u_max - brute).abs() <= 1e-9 * (1.0 + brute), "{} vs {}", s.u_max, brute);
            prop_assert!((s.kappa_min - 1.0 / s.u_max.sqrt()).abs() <= 1e-15 * s.kappa_min);
            prop_assert!(ok(0.999 * s.u_max));
            match s.limited_by.unwrap() {
                ScalingLimit::Torque(b) => prop_assert!(binding_fails(&arms, b, 1.001 * s.u_max)),
                ScalingLimit::Rate { arm, sample, joint } => {
                    let i = sample * arms[arm].joints() + joint;
                    let rate = seed * ((i as f64 * 1.7).sin());
                    prop_assert!(rate.abs() * (1.001 * s.u_max).sqrt() > 1.0 + seed);
                }
            }
        }
    }
}

fn one(base: Vec<f64>, slope: Vec<f64>, limit: f64) -> AffineTorques {
    AffineTorques::new(1, base, slope, vec![limit]).unwrap()
}

#[test]
fn no_limit_where_the_object_never_loads_a_joint() {
    // Joint 1 is never loaded by the object (slope 0): it sets no limit; joint 0 does.
    let arm = AffineTorques::new(
        2,
        vec![1.0, 3.0, 2.0, -3.0],
        vec![2.0, 0.0, -1.0, 0.0],
        vec![5.0, 4.0],
    )
    .unwrap();
    let r = arm.range(0).unwrap();
    assert_eq!(r.max, 2.0); // (5 − 1)/2 at sample 0
    assert_eq!(
        r.max_by,
        Some(TorqueBinding {
            arm: 0,
            sample: 0,
            joint: 0,
            bound: Bound::Upper
        })
    );
    // No joint loaded at all: no mass limit, and the best shares give it everything.
    let unloaded = one(vec![1.0, -2.0], vec![0.0, 0.0], 5.0);
    assert_eq!(unloaded.range(1).unwrap().max, f64::INFINITY);
    let best = heaviest_best(&[arm.clone(), unloaded.clone()]).unwrap();
    assert_eq!(best.factor, f64::INFINITY);
    assert_eq!(best.xi, Some(vec![0.0, 1.0]));
    let fixed = heaviest_fixed(&[arm, unloaded], &[0.0, 1.0]).unwrap();
    assert_eq!((fixed.factor, fixed.limited_by), (f64::INFINITY, None));
}

#[test]
fn nothing_scales_means_unbounded_speed_up() {
    let static_only = one(vec![1.0, 2.0], vec![0.0, 0.0], 5.0);
    let s = fastest_scaling(&speed(&[static_only]), &[]).unwrap();
    assert!(s.is_unbounded());
    assert_eq!((s.kappa_min, s.limited_by), (0.0, None));
}

#[test]
fn static_overload_no_speed_helps() {
    // Gravity 6 against a limit 5 at a sample at rest (B = 0).
    let arm = one(vec![1.0, 6.0], vec![1.0, 0.0], 5.0);
    assert_eq!(
        fastest_scaling(&speed(&[arm]), &[]),
        Err(ScalingError::OverLimitWhateverTheScale {
            arm: 0,
            sample: 1,
            joint: 0,
            torque: 6.0,
            limit: 5.0
        })
    );
}

#[test]
fn dynamic_torque_that_helps_gives_a_slowest_duration() {
    // Gravity 6 over the limit 5, but the inertial torque −2u opposes it: u ∈ [0.5, 5.5].
    let arm = one(vec![6.0], vec![-2.0], 5.0);
    let s = fastest_scaling(&speed(std::slice::from_ref(&arm)), &[]).unwrap();
    assert!((s.u_min - 0.5).abs() < 1e-15 && (s.u_max - 5.5).abs() < 1e-15);
    assert!((s.kappa_max - 2f64.sqrt()).abs() < 1e-12);
    assert_eq!(s.min_by.unwrap().bound, Bound::Upper);
    // Combined with a rate limit that forbids u ≥ 0.25: nothing works.
    let rates = JointRates::new(1, vec![2.0], vec![1.0]).unwrap();
    assert!(matches!(
        fastest_scaling(&speed(&[arm]), &[rates]),
        Err(ScalingError::NoCommonScale { .. })
    ));
    // A torque already at its limit that grows with u: only u = 0.
    let stuck = one(vec![5.0], vec![1.0], 5.0);
    assert!(matches!(
        fastest_scaling(&speed(&[stuck]), &[]),
        Err(ScalingError::NoFiniteDuration { .. })
    ));
}

#[test]
fn bad_input_is_named() {
    assert!(matches!(
        AffineTorques::new(2, vec![1.0; 4], vec![1.0; 4], vec![1.0]),
        Err(ScalingError::LimitCount {
            joints: 2,
            found: 1
        })
    ));
    assert!(matches!(
        AffineTorques::new(2, vec![1.0; 4], vec![1.0; 3], vec![1.0; 2]),
        Err(ScalingError::SampleCount { .. })
    ));
    assert!(matches!(
        AffineTorques::new(2, vec![1.0, 1.0, f64::NAN, 1.0], vec![1.0; 4], vec![1.0; 2]),
        Err(ScalingError::NotFinite {
            what: "base",
            sample: 1,
            joint: 0,
            ..
        })
    ));
    assert!(matches!(
        AffineTorques::new(1, vec![1.0], vec![1.0], vec![-1.0]),
        Err(ScalingError::Limit { joint: 0, .. })
    ));
    let arm = one(vec![1.0], vec![1.0], 5.0);
    assert!(matches!(
        heaviest_fixed(&[arm.clone(), arm.clone()], &[0.5, 0.6]),
        Err(ScalingError::Shares { arms: 2, .. })
    ));
    let rates = JointRates::new(1, vec![1.0, 2.0], vec![1.0]).unwrap();
    assert!(matches!(
        fastest_scaling(&speed(&[arm]), &[rates]),
        Err(ScalingError::RateCount {
            arm: 0,
            expected: 1,
            found: 2
        })
    ));
}

mod best_shares {
    use super::*;
    use coarm_limits::scaling::{SharedTorques, fastest_scaling_best_shares};

    /// Two-to-three random arms whose static torques stay within 90 % of the limit for any
    /// share (|own_static| + |object_static| ≤ 0.9·limit): then every share is admissible
    /// at rest and the admissible u form an interval, the union over ξ of [0, u(ξ)].
    fn arb_shared() -> impl Strategy<Value = Vec<SharedTorques>> {
        let arm = (1usize..4, 1usize..12).prop_flat_map(|(joints, samples)| {
            let n = joints * samples;
            (
                prop::collection::vec(1.0..20.0f64, joints),
                prop::collection::vec(-0.45..0.45f64, n),
                prop::collection::vec(-0.45..0.45f64, n),
                prop::collection::vec(-10.0..10.0f64, n),
                prop::collection::vec(-10.0..10.0f64, n),
            )
                .prop_map(move |(limit, own_s, obj_s, own_d, obj_d)| {
                    let scale = |v: Vec<f64>| -> Vec<f64> {
                        v.iter()
                            .enumerate()
                            .map(|(i, f)| f * limit[i % joints])
                            .collect()
                    };
                    SharedTorques::new(limit.clone(), scale(own_s), own_d, scale(obj_s), obj_d)
                        .unwrap()
                })
        });
        prop::collection::vec(arm, 2..3)
    }

    /// The same arm under fixed shares, as affine torques in u (closed form).
    fn fixed(arm: &SharedTorques, xi: f64) -> AffineTorques {
        let (mut base, mut slope) = (Vec::new(), Vec::new());
        for t in 0..arm.samples() {
            for j in 0..arm.joints() {
                let at_rest = arm.torque(t, j, xi, 0.0);
                base.push(at_rest);
                slope.push(arm.torque(t, j, xi, 1.0) - at_rest);
            }
        }
        AffineTorques::new(
            arm.joints(),
            base,
            slope,
            (0..arm.joints()).map(|j| arm.limit(j)).collect(),
        )
        .unwrap()
    }

    fn u_fixed(arms: &[SharedTorques], xi: &[f64]) -> f64 {
        let torques: Vec<AffineTorques> = arms.iter().zip(xi).map(|(a, x)| fixed(a, *x)).collect();
        fastest_scaling(&speed(&torques), &[]).unwrap().u_max
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// The shares returned reach u_max under the closed form of fixed shares, and no
        /// share on a fine grid of the simplex does better.
        #[test]
        fn best_shares_beat_every_fixed_share(arms in arb_shared()) {
            let r = fastest_scaling_best_shares(&arms, &[], 1e-12).unwrap();
            prop_assert!((r.xi.iter().sum::<f64>() - 1.0).abs() < 1e-12);
            prop_assert!(r.xi.iter().all(|x| *x >= -1e-12));
            prop_assert!(u_fixed(&arms, &r.xi) >= r.u_max * (1.0 - 1e-9));
            for k in 0..=500 {
                let t = k as f64 / 500.0;
                let u = u_fixed(&arms, &[t, 1.0 - t]);
                prop_assert!(u <= r.u_max * (1.0 + 1e-9), "ξ0 = {}: {} > {}", t, u, r.u_max);
            }
        }
    }

    #[test]
    fn one_arm_is_the_closed_form() {
        let arm = SharedTorques::new(
            vec![10.0, 5.0],
            vec![1.0, -1.0, 2.0, 0.5],
            vec![0.5, 2.0, -1.0, 1.0],
            vec![2.0, 0.5, -1.0, 1.0],
            vec![1.0, -0.5, 3.0, 0.2],
        )
        .unwrap();
        let r = fastest_scaling_best_shares(std::slice::from_ref(&arm), &[], 1e-13).unwrap();
        let closed = fastest_scaling(&speed(&[fixed(&arm, 1.0)]), &[]).unwrap();
        assert!((r.u_max - closed.u_max).abs() <= 1e-12 * closed.u_max);
        assert_eq!(r.xi, vec![1.0]);
        // A rate limit below that: it sets u exactly.
        let rates = JointRates::new(2, vec![1.0, 0.0, 0.0, 2.0], vec![1.0, 3.0]).unwrap();
        let r = fastest_scaling_best_shares(&[arm], &[rates], 1e-13).unwrap();
        assert!(r.rate_limited && (r.u_max - 1.0).abs() < 1e-15);
    }

    #[test]
    fn no_shares_at_rest_and_unbounded() {
        // The static load alone (8 on a limit of 5 whatever the share: own 8, object 0).
        let over =
            SharedTorques::new(vec![5.0], vec![8.0], vec![1.0], vec![0.0], vec![0.0]).unwrap();
        assert_eq!(
            fastest_scaling_best_shares(&[over], &[], 1e-9),
            Err(ScalingError::NoSharesAtRest)
        );
        let still =
            SharedTorques::new(vec![5.0], vec![1.0], vec![0.0], vec![1.0], vec![0.0]).unwrap();
        assert_eq!(
            fastest_scaling_best_shares(&[still], &[], 1e-9),
            Err(ScalingError::UnboundedSpeedUp)
        );
    }
}

/// `|F + D·v + B·v²| ≤ τmax` written out for every sample of an arm.
fn speed_holds(arm: &SpeedTorques, v: f64) -> bool {
    (0..arm.samples()).all(|t| (0..arm.joints()).all(|j| arm.torque(t, j, v).abs() <= arm.limit(j)))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// With viscous friction the admissible speed factors are a union of intervals; at
    /// every point of a fine grid of v, membership agrees with the torques evaluated
    /// directly (away from a 1e-9 neighbourhood of the interval ends), and the fastest
    /// factor is the largest feasible grid point to the grid's resolution.
    #[test]
    fn the_speed_set_is_where_every_quadratic_torque_holds(
        values in prop::collection::vec((-3.0..3.0f64, -2.0..2.0f64, -2.0..2.0f64), 1..6),
        limit in 1.0..4.0f64,
    ) {
        let fixed: Vec<f64> = values.iter().map(|v| v.0).collect();
        let viscous: Vec<f64> = values.iter().map(|v| v.1).collect();
        let dynamic: Vec<f64> = values.iter().map(|v| v.2).collect();
        let arm = SpeedTorques::new(1, fixed, viscous, dynamic, vec![limit]).unwrap();
        let Ok(set) = arm.admissible(0) else {
            prop_assert!(values.iter().any(|v| v.1 == 0.0 && v.2 == 0.0 && v.0.abs() > limit));
            return Ok(());
        };
        let near_end = |v: f64| set.intervals.iter().any(|i| (i.lo - v).abs() < 1e-9 || (i.hi - v).abs() < 1e-9);
        for k in 0..=4000 {
            let v = k as f64 * 1e-3;
            if !near_end(v) {
                prop_assert_eq!(set.contains(v), speed_holds(&arm, v), "v = {}", v);
            }
        }
        for w in set.intervals.windows(2) {
            prop_assert!(w[0].hi < w[1].lo);
        }
        if let Ok(s) = fastest_scaling(std::slice::from_ref(&arm), &[]) {
            let v_max = 1.0 / s.kappa_min;
            if v_max.is_finite() {
                prop_assert!(speed_holds(&arm, v_max * (1.0 - 1e-9)));
                prop_assert!(!speed_holds(&arm, v_max * (1.0 + 1e-6)));
            }
        }
    }
}

/// Friction that opposes the motion with 3 + 1·v, inertia 1·v², limit 10: the largest
/// v solves v² + v + 3 = 10, v = (−1 + √29)/2; the constant part alone is 3.
#[test]
fn viscous_and_coulomb_friction_give_the_root_of_the_quadratic() {
    let arm = SpeedTorques::new(1, vec![3.0], vec![1.0], vec![1.0], vec![10.0]).unwrap();
    let s = fastest_scaling(&[arm], &[]).unwrap();
    let v = (29f64.sqrt() - 1.0) / 2.0;
    assert!((1.0 / s.kappa_min - v).abs() < 1e-14);
    assert!((s.u_max - v * v).abs() < 1e-13);
    assert_eq!(s.intervals.len(), 1);
}
