//! Sampled joint torques affine in one scalar, `τ_j(t) = base_j(t) + λ·slope_j(t)`, and
//! the closed-form range of λ under `|τ_j| ≤ limit_j`.

use super::ScalingError;
use crate::Bound;

/// One joint at one sample at one end of its limit: what stops a scale factor.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct TorqueBinding {
    /// Arm (index in the slice given).
    pub arm: usize,
    /// Sample along the trajectory.
    pub sample: usize,
    /// Joint of that arm.
    pub joint: usize,
    /// `Upper`: τ reaches +limit; `Lower`: τ reaches −limit.
    pub bound: Bound,
}

/// One arm's joint torques sampled along a trajectory, affine in a scalar λ:
/// `τ_j(t) = base_j(t) + λ·slope_j(t)`, each within `±limit_j`.
///
/// For the payload: `base` the arm's own dynamics, `slope` the torque of carrying the
/// whole object (ξ = 1), λ = ξ·k. For the duration: `base` the part that stays when the
/// motion is slowed (gravity, static wrenches), `slope` the part that scales with
/// u = 1/κ². Samples are stored sample by sample: index `t·joints + j`.
#[derive(Clone, Debug, PartialEq)]
pub struct AffineTorques {
    joints: usize,
    base: Vec<f64>,
    slope: Vec<f64>,
    limit: Vec<f64>,
}

/// The range `[min, max]` of a scalar λ ≥ 0 for which every torque stays within its
/// limit, with the joint and sample that set each end (`None`: the end is 0 for
/// `min`, +∞ for `max`, i.e. nothing bounds it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScaleRange {
    /// Smallest admissible λ (≥ 0).
    pub min: f64,
    /// What sets `min` when it is above 0.
    pub min_by: Option<TorqueBinding>,
    /// Largest admissible λ (+∞ when no torque grows with λ towards a limit).
    pub max: f64,
    /// What sets `max` when it is finite.
    pub max_by: Option<TorqueBinding>,
}

/// Checks per-joint sampled series (`samples × joints` values each, all of one length,
/// finite) and their limits (one per joint, finite, ≥ 0).
pub(super) fn check_sampled(
    joints: usize,
    limit: &[f64],
    series: &[(&'static str, &[f64])],
) -> Result<(), ScalingError> {
    if joints == 0 || limit.len() != joints {
        return Err(ScalingError::LimitCount {
            joints,
            found: limit.len(),
        });
    }
    let length = series.first().map_or(0, |(_, v)| v.len());
    for (what, values) in series {
        if !values.len().is_multiple_of(joints) || values.len() != length {
            return Err(ScalingError::SampleCount {
                what,
                joints,
                found: values.len(),
            });
        }
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return Err(ScalingError::NotFinite {
                what,
                sample: i / joints,
                joint: i % joints,
                value: values[i],
            });
        }
    }
    if let Some(j) = limit.iter().position(|l| !(l.is_finite() && *l >= 0.0)) {
        return Err(ScalingError::Limit {
            joint: j,
            value: limit[j],
        });
    }
    Ok(())
}

impl AffineTorques {
    /// Checks and stores one arm's samples; `base` and `slope` hold `samples × joints`
    /// values, `limit` one per joint.
    ///
    /// Errors: no joints, lengths that disagree, a non-finite value, a negative limit.
    pub fn new(
        joints: usize,
        base: Vec<f64>,
        slope: Vec<f64>,
        limit: Vec<f64>,
    ) -> Result<Self, ScalingError> {
        check_sampled(joints, &limit, &[("base", &base), ("slope", &slope)])?;
        Ok(AffineTorques {
            joints,
            base,
            slope,
            limit,
        })
    }

    /// Number of joints.
    pub fn joints(&self) -> usize {
        self.joints
    }

    /// Number of samples.
    pub fn samples(&self) -> usize {
        self.base.len() / self.joints
    }

    /// `τ_j(t)` at the scalar λ.
    pub fn torque(&self, sample: usize, joint: usize, lambda: f64) -> f64 {
        let i = sample * self.joints + joint;
        self.base[i] + lambda * self.slope[i]
    }

    /// The limit of a joint.
    pub fn limit(&self, joint: usize) -> f64 {
        self.limit[joint]
    }

    /// The `base` and `slope` series, `samples × joints` each.
    pub fn series(&self) -> (&[f64], &[f64]) {
        (&self.base, &self.slope)
    }

    /// The range of λ ≥ 0 keeping every `|base + λ·slope| ≤ limit`: per joint and sample
    /// an interval (`slope > 0`: `λ ≤ (limit − base)/slope`, `λ ≥ (−limit − base)/slope`;
    /// mirrored for `slope < 0`), intersected. `arm` names this arm in bindings and errors.
    ///
    /// Errors: a torque that does not depend on λ (`slope = 0`) over its limit (no λ
    /// helps), or intervals with no common point.
    ///
    /// ```
    /// use coarm_limits::scaling::AffineTorques;
    /// // One joint, limit 10; own torque 4 and 6 per unit λ, then −2 and −3.
    /// let arm = AffineTorques::new(1, vec![4.0, -2.0], vec![6.0, -3.0], vec![10.0]).unwrap();
    /// let r = arm.range(0).unwrap();
    /// assert_eq!(r.max, 1.0); // (10 − 4)/6 at sample 0
    /// assert_eq!(r.max_by.unwrap().sample, 0);
    /// ```
    pub fn range(&self, arm: usize) -> Result<ScaleRange, ScalingError> {
        scale_range(
            arm,
            &self.limit,
            self.base.iter().copied().zip(self.slope.iter().copied()),
        )
    }
}

/// The range of λ ≥ 0 keeping `|base + λ·slope| ≤ limit_j` for `(base, slope)` pairs
/// given sample by sample (joint `i % joints` for the i-th pair): see
/// [`AffineTorques::range`].
pub(super) fn scale_range(
    arm: usize,
    limit: &[f64],
    pairs: impl Iterator<Item = (f64, f64)>,
) -> Result<ScaleRange, ScalingError> {
    let r = scale_bounds(arm, limit, pairs)?;
    if r.min > r.max {
        return Err(ScalingError::NoCommonScale {
            lowest: r.min_by,
            highest: r.max_by,
        });
    }
    Ok(r)
}

/// The largest lower and smallest upper bound on λ ≥ 0 from the pairs of
/// [`scale_range`], `min > max` when they have no common point.
///
/// Errors: a torque that does not depend on λ over its limit.
pub(super) fn scale_bounds(
    arm: usize,
    limit: &[f64],
    pairs: impl Iterator<Item = (f64, f64)>,
) -> Result<ScaleRange, ScalingError> {
    let joints = limit.len();
    let mut r = ScaleRange {
        min: 0.0,
        min_by: None,
        max: f64::INFINITY,
        max_by: None,
    };
    let (mut sample, mut joint) = (0, 0);
    for (base, slope) in pairs {
        let limit = limit[joint];
        let at = |bound| TorqueBinding {
            arm,
            sample,
            joint,
            bound,
        };
        if slope == 0.0 {
            if base.abs() > limit {
                return Err(ScalingError::OverLimitWhateverTheScale {
                    arm,
                    sample,
                    joint,
                    torque: base,
                    limit,
                });
            }
        } else {
            // τ grows with λ towards +limit when slope > 0, towards −limit when < 0.
            let (toward, away) = if slope > 0.0 {
                ((limit, Bound::Upper), (-limit, Bound::Lower))
            } else {
                ((-limit, Bound::Lower), (limit, Bound::Upper))
            };
            let hi = (toward.0 - base) / slope;
            if hi < r.max {
                (r.max, r.max_by) = (hi, Some(at(toward.1)));
            }
            let lo = (away.0 - base) / slope;
            if lo > r.min {
                (r.min, r.min_by) = (lo, Some(at(away.1)));
            }
        }
        joint += 1;
        if joint == joints {
            (sample, joint) = (sample + 1, 0);
        }
    }
    Ok(r)
}
