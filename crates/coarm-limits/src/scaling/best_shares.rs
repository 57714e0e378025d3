//! The fastest uniform time scaling when the constant load shares may be chosen too:
//! a bracketing search on u = 1/κ² with an exact interval test of the shares at each u.

use super::affine::{check_sampled, scale_bounds};
use super::duration::{check_rate_arms, rate_bound};
use super::{JointRates, ScalingError};

/// One arm's joint torques split two ways, by what the share multiplies and by what
/// scales with u = 1/κ² (κ: duration factor): at share ξ and scale u,
/// `τ = own_static + √u·own_viscous + u·own_dynamic + ξ·(object_static + u·object_dynamic)`,
/// each joint within `±limit` (`own_static` holds what does not change with u, Coulomb
/// friction included; `own_viscous` is the drives' damping·q̇ at the nominal speed, 0
/// unless given by [`SharedTorques::with_viscous`]). Series are `samples × joints` values, sample by sample;
/// `object_*` are the torques of carrying the whole object (ξ = 1).
#[derive(Clone, Debug, PartialEq)]
pub struct SharedTorques {
    limit: Vec<f64>,
    own_static: Vec<f64>,
    own_viscous: Vec<f64>,
    own_dynamic: Vec<f64>,
    object_static: Vec<f64>,
    object_dynamic: Vec<f64>,
}

impl SharedTorques {
    /// Checks and stores the four series and one limit per joint.
    ///
    /// Errors: no joints, lengths that disagree, a non-finite value, a negative limit.
    pub fn new(
        limit: Vec<f64>,
        own_static: Vec<f64>,
        own_dynamic: Vec<f64>,
        object_static: Vec<f64>,
        object_dynamic: Vec<f64>,
    ) -> Result<Self, ScalingError> {
        check_sampled(
            limit.len(),
            &limit,
            &[
                ("own_static", &own_static),
                ("own_dynamic", &own_dynamic),
                ("object_static", &object_static),
                ("object_dynamic", &object_dynamic),
            ],
        )?;
        Ok(SharedTorques {
            own_viscous: vec![0.0; own_static.len()],
            limit,
            own_static,
            own_dynamic,
            object_static,
            object_dynamic,
        })
    }

    /// The same torques with viscous friction `own_viscous·√u` (damping·q̇ at the
    /// nominal speed, `samples × joints` values).
    ///
    /// Errors: a length that disagrees, a non-finite value.
    pub fn with_viscous(mut self, own_viscous: Vec<f64>) -> Result<Self, ScalingError> {
        check_sampled(
            self.limit.len(),
            &self.limit,
            &[
                ("own_static", &self.own_static),
                ("own_viscous", &own_viscous),
            ],
        )?;
        self.own_viscous = own_viscous;
        Ok(self)
    }

    /// Number of joints.
    pub fn joints(&self) -> usize {
        self.limit.len()
    }

    /// Number of samples.
    pub fn samples(&self) -> usize {
        self.own_static.len() / self.limit.len()
    }

    /// The limit of a joint.
    pub fn limit(&self, joint: usize) -> f64 {
        self.limit[joint]
    }

    /// The torque of a joint at a sample, share ξ, scale u.
    pub fn torque(&self, sample: usize, joint: usize, xi: f64, u: f64) -> f64 {
        let i = sample * self.limit.len() + joint;
        self.own_static[i]
            + u.sqrt() * self.own_viscous[i]
            + u * self.own_dynamic[i]
            + xi * (self.object_static[i] + u * self.object_dynamic[i])
    }

    /// The bounds `(lo, hi)` on the share ξ ∈ [0, 1] this arm admits at scale u (none
    /// when lo > hi; `None` when a torque that no share changes is over its limit).
    fn share_bounds(&self, arm: usize, u: f64) -> Option<(f64, f64)> {
        let v = u.sqrt();
        let own = (self.own_static.iter().zip(&self.own_viscous)).zip(&self.own_dynamic);
        let object = self.object_static.iter().zip(&self.object_dynamic);
        let pairs = own
            .zip(object)
            .map(|(((s, d), y), (os, oy))| (s + v * d + u * y, os + u * oy));
        let r = scale_bounds(arm, &self.limit, pairs).ok()?;
        Some((r.min, r.max.min(1.0)))
    }
}

/// The fastest scaling with the best constant shares, from [`fastest_scaling_best_shares`].
#[derive(Clone, Debug, PartialEq)]
pub struct BestScaling {
    /// The largest u found (to the relative tolerance asked).
    pub u_max: f64,
    /// The shortest duration factor, 1/√u_max.
    pub kappa_min: f64,
    /// Constant shares (Σ = 1) that hold every limit at u_max.
    pub xi: Vec<f64>,
    /// Whether a joint-rate limit, not the torques, sets u_max.
    pub rate_limited: bool,
}

/// Constant shares at one scale u, and how far inside the limits they are.
struct Fit {
    /// ≥ 0 exactly when constant shares hold every limit at u: the least of every
    /// arm's `hi_i − lo_i`, `1 − Σlo` and `Σhi − 1` (see [`fit`]); −∞ when a torque that
    /// no share changes is over its limit. Continuous in u while the bounds stay finite.
    margin: f64,
    /// The shares, when the margin is ≥ 0.
    xi: Option<Vec<f64>>,
}

/// Constant shares that hold every arm's limits at scale u, if any: arm i admits
/// ξ_i ∈ [lo_i, hi_i] (an interval: its torques are affine in ξ_i), so shares exist iff
/// every interval is non-empty and Σlo ≤ 1 ≤ Σhi; then ξ_i = lo_i + θ·(hi_i − lo_i) with θ
/// making Σξ = 1.
fn fit(arms: &[SharedTorques], u: f64) -> Fit {
    let mut ranges = Vec::with_capacity(arms.len());
    let mut margin = f64::INFINITY;
    for (i, a) in arms.iter().enumerate() {
        let Some((lo, hi)) = a.share_bounds(i, u) else {
            return Fit {
                margin: f64::NEG_INFINITY,
                xi: None,
            };
        };
        margin = margin.min(hi - lo);
        ranges.push((lo, hi));
    }
    let lo: f64 = ranges.iter().map(|r| r.0).sum();
    let hi: f64 = ranges.iter().map(|r| r.1).sum();
    margin = margin.min(1.0 - lo).min(hi - 1.0);
    if margin.is_nan() || margin < 0.0 {
        return Fit { margin, xi: None };
    }
    let theta = if hi > lo { (1.0 - lo) / (hi - lo) } else { 0.0 };
    let xi = ranges.iter().map(|(l, h)| l + theta * (h - l)).collect();
    Fit {
        margin,
        xi: Some(xi),
    }
}

/// The fastest uniform time scaling when constant shares may be chosen as well.
///
/// At a given u the admissible shares are exact intervals (see [`SharedTorques`]); over
/// u they are not (τ is bilinear in (u, ξ)), so u_max is bracketed between the slowest
/// motion (u → 0, which must admit shares) and an infeasible u, and the bracket narrowed
/// (false position on the shares' margin, safeguarded by bisection) to `rel_tol`.
/// It is the upper end of the admissible u when those form an interval (as when no
/// dynamic torque relieves a static one); otherwise a boundary of the stretch the search
/// brackets. Rates (empty, or one per arm) cap u in closed form.
///
/// Errors: bad rates, no constant shares at rest speed ([`ScalingError::NoSharesAtRest`]),
/// or no bound on u at all (nothing scales: [`ScalingError::UnboundedSpeedUp`]).
///
/// ```
/// use coarm_limits::scaling::{SharedTorques, fastest_scaling_best_shares};
/// // Two one-joint arms, limit 10, no own torques; the whole object's torque is
/// // 4 static + 4u dynamic on each. Best shares ½, ½: 2 + 2u ≤ 10 → u = 4.
/// let arm = SharedTorques::new(vec![10.0], vec![0.0], vec![0.0], vec![4.0], vec![4.0]).unwrap();
/// let r = fastest_scaling_best_shares(&[arm.clone(), arm], &[], 1e-12).unwrap();
/// assert!((r.u_max - 4.0).abs() < 1e-9 && (r.xi[0] - 0.5).abs() < 1e-9);
/// ```
pub fn fastest_scaling_best_shares(
    arms: &[SharedTorques],
    rates: &[JointRates],
    rel_tol: f64,
) -> Result<BestScaling, ScalingError> {
    check_rate_arms(rates, arms.len())?;
    let mut cap = f64::INFINITY;
    for (arm, (t, r)) in arms.iter().zip(rates).enumerate() {
        let v = rate_bound(r, arm, t.joints(), t.samples())?.0;
        cap = cap.min(v * v);
    }
    let rest = fit(arms, 0.0);
    let Some(at_rest) = rest.xi else {
        return Err(ScalingError::NoSharesAtRest);
    };
    let finish = |u: f64, xi: Vec<f64>, rate_limited| BestScaling {
        u_max: u,
        kappa_min: 1.0 / u.sqrt(),
        xi,
        rate_limited,
    };
    if cap.is_finite()
        && let Some(xi) = fit(arms, cap).xi
    {
        return Ok(finish(cap, xi, true));
    }
    // A bracket [good, bad]: double from 1 until infeasible (or up to the rate cap).
    let (mut good, mut good_margin, mut good_xi) = (0.0, rest.margin, at_rest);
    let mut bad = cap.min(1.0);
    let mut bad_margin = loop {
        let f = fit(arms, bad);
        match f.xi {
            Some(xi) if bad < cap => {
                (good, good_margin, good_xi) = (bad, f.margin, xi);
                bad = (2.0 * bad).min(cap);
                if bad > 1e300 {
                    return Err(ScalingError::UnboundedSpeedUp);
                }
            }
            _ => break f.margin,
        }
    };
    // Narrow it by false position on the margin, Illinois variant (Dowell & Jarratt,
    // BIT 11, 1971: an end kept twice running has its margin halved), with a bisection
    // whenever the chord leaves the bracket, the margin is infinite, or two steps did not
    // halve the bracket: never more than about twice bisection's steps, and superlinear
    // where the margin is smooth.
    let (mut kept_good, mut kept_bad) = (0, 0);
    let (mut width, mut since_halved) = (bad - good, 0);
    while bad - good > rel_tol.max(f64::EPSILON) * bad {
        let chord = good + (bad - good) * good_margin / (good_margin - bad_margin);
        let u = if since_halved < 2 && bad_margin.is_finite() && chord > good && chord < bad {
            chord
        } else {
            0.5 * (good + bad)
        };
        let f = fit(arms, u);
        match f.xi {
            Some(xi) => {
                (good, good_margin, good_xi) = (u, f.margin, xi);
                (kept_bad, kept_good) = (kept_bad + 1, 0);
                if kept_bad > 1 {
                    bad_margin *= 0.5;
                }
            }
            None => {
                (bad, bad_margin) = (u, f.margin);
                (kept_good, kept_bad) = (kept_good + 1, 0);
                if kept_good > 1 {
                    good_margin *= 0.5;
                }
            }
        }
        since_halved += 1;
        if bad - good <= 0.5 * width {
            (width, since_halved) = (bad - good, 0);
        }
    }
    if good == 0.0 {
        return Err(ScalingError::NoFiniteDuration { by: None });
    }
    Ok(finish(good, good_xi, false))
}
