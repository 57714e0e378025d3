//! The fastest uniform time scaling of a sampled trajectory, in closed form.

use super::affine::check_sampled;
use super::speed::{SpeedInterval, SpeedSet, SpeedTorques};
use super::{ScalingError, TorqueBinding};

/// Joint rates of one arm sampled along the trajectory at its nominal duration
/// (κ = 1), with their limits: scaling the duration by κ divides them by κ.
#[derive(Clone, Debug, PartialEq)]
pub struct JointRates {
    joints: usize,
    rate: Vec<f64>,
    limit: Vec<f64>,
}

impl JointRates {
    /// `rate` holds `samples × joints` values of q̇ (sample by sample), `limit` one q̇max
    /// per joint.
    ///
    /// Errors: no joints, lengths that disagree, a non-finite value, a negative limit.
    pub fn new(joints: usize, rate: Vec<f64>, limit: Vec<f64>) -> Result<Self, ScalingError> {
        check_sampled(joints, &limit, &[("rate", &rate)])?;
        Ok(JointRates {
            joints,
            rate,
            limit,
        })
    }

    /// The largest speed factor v = 1/κ with `|q̇|·v ≤ q̇max` everywhere,
    /// `v ≤ q̇max/|q̇|`, and the sample and joint that set it (`(∞, None)` when no joint
    /// moves).
    fn v_max(&self) -> (f64, Option<(usize, usize)>) {
        let mut best = (f64::INFINITY, None);
        for (i, r) in self.rate.iter().enumerate() {
            if *r != 0.0 {
                let v = self.limit[i % self.joints] / r.abs();
                if v < best.0 {
                    best = (v, Some((i / self.joints, i % self.joints)));
                }
            }
        }
        best
    }
}

/// The largest speed factor v = 1/κ the rates of `arm` allow and what sets it, after
/// checking they match the arm's torques (`joints`, `samples`).
pub(super) fn rate_bound(
    r: &JointRates,
    arm: usize,
    joints: usize,
    samples: usize,
) -> Result<(f64, Option<ScalingLimit>), ScalingError> {
    if r.joints != joints || r.rate.len() != joints * samples {
        return Err(ScalingError::RateCount {
            arm,
            expected: joints * samples,
            found: r.rate.len(),
        });
    }
    let (v, at) = r.v_max();
    Ok((
        v,
        at.map(|(sample, joint)| ScalingLimit::Rate { arm, sample, joint }),
    ))
}

/// Rates are either absent or one set per arm.
pub(super) fn check_rate_arms(rates: &[JointRates], arms: usize) -> Result<(), ScalingError> {
    if rates.is_empty() || rates.len() == arms {
        Ok(())
    } else {
        Err(ScalingError::RateArms {
            arms,
            found: rates.len(),
        })
    }
}

/// What stops the speed-up.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ScalingLimit {
    /// A joint torque at its limit.
    Torque(TorqueBinding),
    /// A joint rate at its limit.
    Rate {
        /// Arm.
        arm: usize,
        /// Sample.
        sample: usize,
        /// Joint.
        joint: usize,
    },
}

/// The admissible uniform time scalings, from [`fastest_scaling`]: durations κ·T with
/// κ in `[kappa_min, kappa_max]`, i.e. u = 1/κ² in `[u_min, u_max]`, except for the gaps
/// between `intervals` when there are several.
#[derive(Clone, Debug, PartialEq)]
pub struct TimeScaling {
    /// The largest u (+∞: nothing scales, the motion can be sped up without bound).
    pub u_max: f64,
    /// The shortest duration factor, 1/√u_max (0 when unbounded).
    pub kappa_min: f64,
    /// What sets u_max (`None` when unbounded).
    pub limited_by: Option<ScalingLimit>,
    /// The smallest u: above 0 when a slow motion cannot hold a static load that the
    /// dynamic torques help with.
    pub u_min: f64,
    /// The longest duration factor, 1/√u_min (+∞ when u_min = 0).
    pub kappa_max: f64,
    /// What sets u_min when it is above 0.
    pub min_by: Option<TorqueBinding>,
    /// The admissible speed factors v = 1/κ = √u, in increasing order: one interval
    /// unless some torque is feasible only at low and at high speed but not in between.
    pub intervals: Vec<SpeedInterval>,
}

impl TimeScaling {
    /// Whether nothing bounds the speed-up.
    pub fn is_unbounded(&self) -> bool {
        self.u_max == f64::INFINITY
    }
}

fn torque_of(limit: Option<ScalingLimit>) -> Option<TorqueBinding> {
    match limit {
        Some(ScalingLimit::Torque(b)) => Some(b),
        _ => None,
    }
}

/// The fastest uniform time scaling. Running the trajectory κ times slower multiplies q̇
/// by v = 1/κ and q̈, the object's acceleration, ω̇ and ω×Iω by v²; gravity, static
/// wrenches and Coulomb friction stay, viscous friction scales with v. So each torque is
/// `F + D·v + B·v²` (`torques[i]`, see [`SpeedTorques`]) and each joint rate
/// `|q̇(t)|·v ≤ q̇max`. The admissible v is the intersection of the intervals these give
/// (exact roots of each quadratic): its largest v gives the shortest duration
/// κ_min·T = T/v_max. `rates` is empty (no rate limits) or one per arm. Results are
/// given in u = v² as well.
///
/// Errors: a static torque over its limit (nothing that scales: no speed helps), torques
/// that admit no common v, v_max = 0 (no finite duration), rates not one per arm of
/// matching size.
///
/// ```
/// use coarm_limits::scaling::{AffineTorques, JointRates, SpeedTorques, fastest_scaling};
/// // One joint, limit 10: gravity 2, inertial 2 at the nominal speed → u ≤ 4 (κ ≥ ½).
/// let arm = AffineTorques::new(1, vec![2.0], vec![2.0], vec![10.0]).unwrap();
/// let arm = SpeedTorques::without_viscous(&arm);
/// assert_eq!(fastest_scaling(&[arm.clone()], &[]).unwrap().kappa_min, 0.5);
/// // A rate of 1 with limit 1.5: v ≤ 1.5 binds first (κ ≥ 2/3).
/// let rates = JointRates::new(1, vec![1.0], vec![1.5]).unwrap();
/// let s = fastest_scaling(&[arm], &[rates]).unwrap();
/// assert!((s.kappa_min - 2.0 / 3.0).abs() < 1e-15);
/// // With viscous friction 2·v as well: 2 + 2v + 2v² ≤ 10 → v = (−1 + √17)/2.
/// let arm = SpeedTorques::new(1, vec![2.0], vec![2.0], vec![2.0], vec![10.0]).unwrap();
/// let s = fastest_scaling(&[arm], &[]).unwrap();
/// assert!((s.kappa_min - 2.0 / (17f64.sqrt() - 1.0)).abs() < 1e-15);
/// ```
pub fn fastest_scaling(
    torques: &[SpeedTorques],
    rates: &[JointRates],
) -> Result<TimeScaling, ScalingError> {
    check_rate_arms(rates, torques.len())?;
    let mut set = SpeedSet::all();
    for (arm, t) in torques.iter().enumerate() {
        set = set.intersect(&t.admissible(arm)?);
        if let Some(r) = rates.get(arm) {
            let (v, at) = rate_bound(r, arm, t.joints(), t.samples())?;
            set = set.intersect(&SpeedSet::up_to(v, at));
        }
    }
    let (Some(first), Some(last)) = (set.intervals.first(), set.intervals.last()) else {
        let (lowest, highest) = set.emptied_by.unwrap_or((None, None));
        return Err(ScalingError::NoCommonScale {
            lowest: torque_of(lowest),
            highest: torque_of(highest),
        });
    };
    if last.hi <= 0.0 {
        return Err(ScalingError::NoFiniteDuration {
            by: torque_of(last.hi_by),
        });
    }
    let (u_max, u_min) = (last.hi * last.hi, first.lo * first.lo);
    Ok(TimeScaling {
        u_max,
        kappa_min: 1.0 / last.hi,
        limited_by: last.hi_by,
        u_min,
        kappa_max: 1.0 / first.lo,
        min_by: torque_of(first.lo_by),
        intervals: set.intervals.clone(),
    })
}
