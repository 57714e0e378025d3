//! Joint torques under a uniform time scaling with joint drives, and the exact set of
//! admissible speed factors.
//!
//! Running a trajectory κ times slower (t → κt) multiplies q̇ by v = 1/κ and q̈, the
//! object's acceleration, ω̇ and ω×Iω by v² = u; gravity and static wrenches stay. A
//! joint drive adds `armature·q̈ + damping·q̇ + friction·s(q̇, q̈)`, with s the sliding
//! direction (sign q̇, or sign q̈ at rest), which a positive factor leaves unchanged. So at
//! every sample and joint
//!
//! `τ(v) = F + D·v + B·v²`
//!
//! with `F` = the static torque plus Coulomb friction (`friction·s`), `D = damping·q̇` at
//! the nominal speed and `B` everything that scales with v²: inertial and velocity-product
//! torques, the object's dynamic wrench and the armature's `armature·q̈`. `|τ| ≤ τmax` is
//! then two quadratic inequalities in v (`τ − τmax ≤ 0`, `−τ − τmax ≤ 0`), each solved in
//! closed form (its roots: [`below`]); a joint rate gives `|q̇|·v ≤ q̇max`. The admissible v
//! is the intersection of all of them, a union of intervals ([`SpeedSet`]), computed
//! exactly up to rounding of the roots. With D = 0 (rigid bodies, or no viscous friction)
//! each constraint is affine in u = v², the classical case.

use super::affine::check_sampled;
use super::{AffineTorques, ScalingError, ScalingLimit, TorqueBinding};
use crate::Bound;

/// One arm's joint torques as functions of the speed factor v = 1/κ:
/// `τ_j(t, v) = fixed + viscous·v + dynamic·v²`, each within `±limit_j`; series are
/// `samples × joints` values, sample by sample.
#[derive(Clone, Debug, PartialEq)]
pub struct SpeedTorques {
    joints: usize,
    fixed: Vec<f64>,
    viscous: Vec<f64>,
    dynamic: Vec<f64>,
    limit: Vec<f64>,
}

impl SpeedTorques {
    /// Checks and stores one arm's series (`fixed`: static and Coulomb, `viscous`:
    /// damping·q̇, `dynamic`: the rest at the nominal speed) and one limit per joint.
    ///
    /// Errors: no joints, lengths that disagree, a non-finite value, a negative limit.
    pub fn new(
        joints: usize,
        fixed: Vec<f64>,
        viscous: Vec<f64>,
        dynamic: Vec<f64>,
        limit: Vec<f64>,
    ) -> Result<Self, ScalingError> {
        check_sampled(
            joints,
            &limit,
            &[
                ("fixed", &fixed),
                ("viscous", &viscous),
                ("dynamic", &dynamic),
            ],
        )?;
        Ok(SpeedTorques {
            joints,
            fixed,
            viscous,
            dynamic,
            limit,
        })
    }

    /// Torques without viscous friction, `base + u·slope` (u = v²).
    pub fn without_viscous(t: &AffineTorques) -> Self {
        let n = t.samples() * t.joints();
        let (base, slope) = t.series();
        SpeedTorques {
            joints: t.joints(),
            fixed: base.to_vec(),
            viscous: vec![0.0; n],
            dynamic: slope.to_vec(),
            limit: (0..t.joints()).map(|j| t.limit(j)).collect(),
        }
    }

    /// Number of joints.
    pub fn joints(&self) -> usize {
        self.joints
    }

    /// Number of samples.
    pub fn samples(&self) -> usize {
        self.fixed.len() / self.joints
    }

    /// The limit of a joint.
    pub fn limit(&self, joint: usize) -> f64 {
        self.limit[joint]
    }

    /// `τ_j(t)` at speed factor v = 1/κ.
    pub fn torque(&self, sample: usize, joint: usize, v: f64) -> f64 {
        let i = sample * self.joints + joint;
        self.fixed[i] + v * (self.viscous[i] + v * self.dynamic[i])
    }

    /// The v ≥ 0 keeping every torque of this arm within its limit (`arm` names it in
    /// bindings and errors).
    ///
    /// Errors: a torque that does not change with v over its limit.
    pub fn admissible(&self, arm: usize) -> Result<SpeedSet, ScalingError> {
        let (mut set, mut scratch) = (SpeedSet::all(), SpeedSet::all());
        for i in 0..self.fixed.len() {
            let (sample, joint) = (i / self.joints, i % self.joints);
            let limit = self.limit[joint];
            let (f, d, b) = (self.fixed[i], self.viscous[i], self.dynamic[i]);
            let at = |bound| {
                Some(ScalingLimit::Torque(TorqueBinding {
                    arm,
                    sample,
                    joint,
                    bound,
                }))
            };
            if d == 0.0 && b == 0.0 {
                if f.abs() > limit {
                    return Err(ScalingError::OverLimitWhateverTheScale {
                        arm,
                        sample,
                        joint,
                        torque: f,
                        limit,
                    });
                }
                continue;
            }
            // Intersected in place, two buffers in turn: no allocation per constraint.
            for (b, d, c, by) in [
                (b, d, f - limit, at(Bound::Upper)),
                (-b, -d, -f - limit, at(Bound::Lower)),
            ] {
                let spans = below_spans(b, d, c, by);
                if spans.is_empty() {
                    return Ok(SpeedSet::empty((by, by)));
                }
                intersect_into(&set.intervals, &spans, &mut scratch);
                std::mem::swap(&mut set, &mut scratch);
                if set.emptied_by.is_some() {
                    return Ok(set);
                }
            }
        }
        Ok(set)
    }
}

/// One interval `[lo, hi]` of admissible speed factors, with what sets each end
/// (`None`: 0 for `lo`, +∞ for `hi`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpeedInterval {
    /// Lower end (≥ 0).
    pub lo: f64,
    /// What sets it.
    pub lo_by: Option<ScalingLimit>,
    /// Upper end (may be +∞).
    pub hi: f64,
    /// What sets it.
    pub hi_by: Option<ScalingLimit>,
}

/// A set of speed factors v ≥ 0: disjoint closed intervals in increasing order.
#[derive(Clone, Debug, PartialEq)]
pub struct SpeedSet {
    /// The intervals.
    pub intervals: Vec<SpeedInterval>,
    /// When empty: the two ends that failed to meet (the last lower end and upper end
    /// intersected).
    pub emptied_by: Option<(Option<ScalingLimit>, Option<ScalingLimit>)>,
}

impl SpeedSet {
    /// Every v ≥ 0.
    pub fn all() -> Self {
        SpeedSet {
            intervals: vec![SpeedInterval {
                lo: 0.0,
                lo_by: None,
                hi: f64::INFINITY,
                hi_by: None,
            }],
            emptied_by: None,
        }
    }

    /// `v ≤ hi`, set by `by`.
    pub fn up_to(hi: f64, by: Option<ScalingLimit>) -> Self {
        SpeedSet {
            intervals: vec![SpeedInterval {
                lo: 0.0,
                lo_by: None,
                hi,
                hi_by: by,
            }],
            emptied_by: None,
        }
    }

    fn empty(by: (Option<ScalingLimit>, Option<ScalingLimit>)) -> Self {
        SpeedSet {
            intervals: Vec::new(),
            emptied_by: Some(by),
        }
    }

    /// Whether `v` lies in the set.
    pub fn contains(&self, v: f64) -> bool {
        self.intervals.iter().any(|i| i.lo <= v && v <= i.hi)
    }

    /// The intersection of two sets (a merge of the sorted intervals).
    pub fn intersect(&self, other: &SpeedSet) -> SpeedSet {
        if let Some(by) = self.emptied_by.or(other.emptied_by) {
            return SpeedSet::empty(by);
        }
        let mut out = SpeedSet::all();
        intersect_into(&self.intervals, &other.intervals, &mut out);
        out
    }
}

/// The intersection of two sorted lists of disjoint intervals, each non-empty, into
/// `out` (its intervals replaced; when nothing is left, the two ends that failed to meet
/// last).
fn intersect_into(x: &[SpeedInterval], y: &[SpeedInterval], out: &mut SpeedSet) {
    out.intervals.clear();
    let (mut a, mut b, mut failed) = (0, 0, None);
    while a < x.len() && b < y.len() {
        let (x, y) = (&x[a], &y[b]);
        let (lo, lo_by) = if x.lo >= y.lo {
            (x.lo, x.lo_by)
        } else {
            (y.lo, y.lo_by)
        };
        let (hi, hi_by) = if x.hi <= y.hi {
            (x.hi, x.hi_by)
        } else {
            (y.hi, y.hi_by)
        };
        if lo <= hi {
            out.intervals.push(SpeedInterval {
                lo,
                lo_by,
                hi,
                hi_by,
            });
        } else {
            failed = Some((lo_by, hi_by));
        }
        if x.hi <= y.hi {
            a += 1;
        } else {
            b += 1;
        }
    }
    out.emptied_by = if out.intervals.is_empty() {
        Some(failed.unwrap_or((None, None)))
    } else {
        None
    };
}

/// The v ≥ 0 with `b·v² + d·v + c ≤ 0`, each finite end set by `by`.
///
/// Linear (`b = 0`): one half-line. Otherwise the roots `r₁ ≤ r₂` of the quadratic, computed
/// without cancellation (`q = −½(d + sign(d)·√(d² − 4bc))`, roots `q/b` and `c/q`;
/// Press et al., "Numerical Recipes", § 5.6): `b > 0` admits `[r₁, r₂]`, `b < 0` admits
/// `(−∞, r₁] ∪ [r₂, ∞)`; a negative discriminant admits nothing (`b > 0`) or everything.
/// Everything is then cut to v ≥ 0.
///
/// ```
/// use coarm_limits::scaling::below;
/// // v² − 3v + 2 ≤ 0 ⇔ v ∈ [1, 2].
/// let s = below(1.0, -3.0, 2.0, None);
/// assert_eq!((s.intervals[0].lo, s.intervals[0].hi), (1.0, 2.0));
/// ```
pub fn below(b: f64, d: f64, c: f64, by: Option<ScalingLimit>) -> SpeedSet {
    let spans = below_spans(b, d, c, by);
    if spans.is_empty() {
        SpeedSet::empty((by, by))
    } else {
        SpeedSet {
            intervals: spans.to_vec(),
            emptied_by: None,
        }
    }
}

/// The intervals of [`below`], at most two, in a buffer of two: `(buffer, count)`.
struct Spans([SpeedInterval; 2], usize);

impl std::ops::Deref for Spans {
    type Target = [SpeedInterval];
    fn deref(&self) -> &[SpeedInterval] {
        &self.0[..self.1]
    }
}

/// [`below`] without allocating.
fn below_spans(b: f64, d: f64, c: f64, by: Option<ScalingLimit>) -> Spans {
    let span = |lo: f64, lo_by, hi: f64, hi_by| SpeedInterval {
        lo,
        lo_by,
        hi,
        hi_by,
    };
    let all = span(f64::NEG_INFINITY, None, f64::INFINITY, None);
    let (raw, n) = if b == 0.0 {
        if d > 0.0 {
            ([span(f64::NEG_INFINITY, None, -c / d, by), all], 1)
        } else if d < 0.0 {
            ([span(-c / d, by, f64::INFINITY, None), all], 1)
        } else if c <= 0.0 {
            ([all, all], 1)
        } else {
            ([all, all], 0)
        }
    } else {
        let disc = d * d - 4.0 * b * c;
        if disc < 0.0 {
            ([all, all], if b > 0.0 { 0 } else { 1 })
        } else {
            let q = -0.5 * (d + d.signum() * disc.sqrt());
            let (r1, r2) = if q == 0.0 {
                (0.0, 0.0)
            } else {
                let (x, y) = (q / b, c / q);
                (x.min(y), x.max(y))
            };
            if b > 0.0 {
                ([span(r1, by, r2, by), all], 1)
            } else {
                (
                    [
                        span(f64::NEG_INFINITY, None, r1, by),
                        span(r2, by, f64::INFINITY, None),
                    ],
                    2,
                )
            }
        }
    };
    // Cut to v ≥ 0.
    let mut out = Spans([all, all], 0);
    for i in raw.into_iter().take(n).filter(|i| i.hi >= 0.0) {
        out.0[out.1] = if i.lo < 0.0 {
            span(0.0, None, i.hi, i.hi_by)
        } else {
            i
        };
        out.1 += 1;
    }
    out
}
