//! The time-optimal timing of the carry along its path: the sampled coefficients of
//! [`super::path`] fed to TOPP-RA ([`coarm_limits::topp::solve`]), leg by leg.
//!
//! Per grid point and checked joint, `|a·s̈ + b·ṡ² + c + D·ṡ| ≤ τmax` with D = damping·q′
//! (viscous friction), and per joint with a rate limit `ṡ² ≤ (q̇max/|q′|)²`. Viscous
//! friction is linear in ṡ = √x, not in x = ṡ²; it is bounded conservatively by a tangent
//! of the concave √x: `√x ≤ √x₀/2 + x/(2√x₀)` for any x₀ > 0 (equality at x₀). Each joint
//! gives two one-sided rows: `τ ≤ τmax` with the tangent where D > 0 (where D ≤ 0 the term
//! only lowers τ and is dropped, i.e. bounded by 0), and `τ ≥ −τmax` mirrored. Every row
//! then implies the true constraint at any x, so the profile is admissible with drives.
//! The tangent points are the previous profile's ṡ² (the largest of the point and its
//! neighbours, so that rest points tangent where the profile moves): a first pass without
//! viscous friction, then [`VISCOUS_PASSES`] conservative passes, each exact where it
//! meets the tangent point.
//!
//! Coulomb friction is `friction·sign q′` while the path moves; at a leg's end at rest its
//! direction is that of q̈ = q′s̈ (braking reverses it), so there each side takes the
//! friction that pushes it towards its limit.
//!
//! Rows at both ends of every interval ([`Discretisation::Interpolation`]): between the
//! grid points the continuous constraints hold to O(Δs²).

use super::Sampled;
use super::path::LegPath;
use coarm_limits::Bound;
use coarm_limits::topp::{
    Discretisation, Limit, Options, PathConstraints, Profile, Row, ToppError, solve, speed_bound,
};

/// Conservative passes after the first (see the module doc).
pub const VISCOUS_PASSES: usize = 2;

/// What a row or speed bound is: a joint of an arm.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct JointRef {
    arm: usize,
    joint: usize,
}

/// What holds the profile back on a stretch of time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bind {
    /// A joint torque at a limit (while accelerating, or braking on a row).
    Torque(Bound),
    /// A joint rate at its limit.
    Velocity,
    /// On the edge of the controllable set: braking for a limit further on.
    Braking,
    /// The end condition.
    End,
}

/// A stretch of the time-optimal profile with one binding constraint.
#[derive(Debug, Clone, PartialEq)]
pub struct Stretch {
    /// Start (s, from the start of the carry on the optimal timing).
    pub from: f64,
    /// End (s).
    pub to: f64,
    /// What binds.
    pub bind: Bind,
    /// Arm and joint names (`None` for braking and the end).
    pub at: Option<(String, String)>,
}

/// One leg's time-optimal timing.
#[derive(Debug, Clone)]
pub struct LegTiming {
    /// The profile on the leg's grid (times from the leg's start).
    pub profile: Profile,
    /// The leg's time if only the joint-rate limits applied: Σ 2Δ/(√xv_k + √xv_{k+1})
    /// with xv the rate bound on ṡ² — no admissible profile on this grid is faster.
    pub rate_bound: f64,
}

/// The time-optimal timing of the whole path.
#[derive(Debug, Clone)]
pub struct TimeOptimal {
    /// Per leg (holds included, with `None`: the object does not move, 0 s).
    pub legs: Vec<Option<LegTiming>>,
    /// Total duration (s).
    pub duration: f64,
    /// The velocity-limits-only lower bound on it (s).
    pub rate_bound: f64,
    /// Stretches of time and what binds there, in order.
    pub stretches: Vec<Stretch>,
}

/// The joints with a limit (`limit(arm)` > 0 per joint), in arm and joint order.
fn joints_with(s: &Sampled, limit: impl Fn(&super::ArmSeries) -> &[f64]) -> Vec<JointRef> {
    let mut out = Vec::new();
    for (arm, a) in s.arms.iter().enumerate() {
        for (joint, l) in limit(a).iter().enumerate() {
            if *l > 0.0 {
                out.push(JointRef { arm, joint });
            }
        }
    }
    out
}

/// The rows' joints: every joint with an effort limit, two rows each (upper, lower).
fn torque_joints(s: &Sampled) -> Vec<JointRef> {
    joints_with(s, |a| &a.effort)
}

/// The joints with a rate limit.
fn rate_joints(s: &Sampled) -> Vec<JointRef> {
    joints_with(s, |a| &a.velocity)
}

/// The bound on ṡ² at point k from the rate limits (× `scale`), and the joint setting it.
fn rate_limit(
    s: &Sampled,
    leg: &LegPath,
    rates: &[JointRef],
    k: usize,
    scale: f64,
) -> (f64, Option<JointRef>) {
    let (dq, max): (Vec<f64>, Vec<f64>) = rates
        .iter()
        .map(|r| {
            let n = s.arms[r.arm].joints.len();
            (
                leg.arms[r.arm].dq[k * n + r.joint],
                s.arms[r.arm].velocity[r.joint] * scale,
            )
        })
        .unzip();
    let (x, at) = speed_bound(&dq, &max);
    (x, at.map(|i| rates[i]))
}

/// The tangent point at k: the largest ṡ² of the point and its neighbours.
fn tangent_point(x: &[f64], k: usize) -> f64 {
    let lo = k.saturating_sub(1);
    let hi = (k + 1).min(x.len() - 1);
    x[lo..=hi].iter().copied().fold(0.0, f64::max).max(1e-12)
}

/// `D·√x` bounded above by a line in x: the tangent at x₀ (given as √x₀) where D > 0,
/// 0 otherwise.
fn viscous_above(d: f64, root_x0: Option<f64>) -> (f64, f64) {
    match root_x0 {
        Some(r) if d > 0.0 => (d / (2.0 * r), d * r / 2.0),
        _ => (0.0, 0.0),
    }
}

/// The leg's bound on ṡ² at every point from the rate limits × `scale`.
fn rate_limits(s: &Sampled, leg: &LegPath, scale: f64) -> Vec<f64> {
    let rates = rate_joints(s);
    (0..leg.s.len())
        .map(|k| rate_limit(s, leg, &rates, k, scale).0)
        .collect()
}

/// The leg's constraints with every limit × `scale` and the bounds `x_max` on ṡ² (from
/// [`rate_limits`]); viscous friction tangent at `x0` (`None`: left out).
fn constraints(
    s: &Sampled,
    leg: &LegPath,
    scale: f64,
    x_max: &[f64],
    x0: Option<&[f64]>,
) -> Result<PathConstraints, ToppError> {
    let per_point = torque_joints(s).len();
    let points = leg.s.len();
    let mut rows = Vec::with_capacity(points * 2 * per_point);
    let (v0, v1) = leg.end_speeds;
    for k in 0..points {
        let root = x0.map(|x| tangent_point(x, k).sqrt());
        let at_rest = (k == 0 && v0 == 0.0) || (k + 1 == points && v1 == 0.0);
        // Arm by arm, joint by joint: the order of `torque_joints`.
        for (arm, p) in s.arms.iter().zip(&leg.arms) {
            let n = arm.joints.len();
            let at = k * n..(k + 1) * n;
            let (a, b, c) = (&p.a[at.clone()], &p.b[at.clone()], &p.c[at.clone()]);
            let (viscous, coulomb) = (&p.viscous[at.clone()], &p.coulomb[at.clone()]);
            let friction = &p.friction[at];
            for j in (0..n).filter(|&j| arm.effort[j] > 0.0) {
                let limit = arm.effort[j] * scale;
                let (bu, cu) = viscous_above(viscous[j], root);
                // −D·√x ≤ line  ⇔  D·√x ≥ −line: the lower row's bound on the viscous term.
                let (bl, cl) = viscous_above(-viscous[j], root);
                // At rest Coulomb friction opposes q̈, whichever way: its worst case per side.
                let (up, down) = if at_rest {
                    let rigid = c[j] - coulomb[j];
                    (rigid + friction[j], rigid - friction[j])
                } else {
                    (c[j], c[j])
                };
                rows.push(Row {
                    a: a[j],
                    b: b[j] + bu,
                    c: up + cu,
                    lo: f64::NEG_INFINITY,
                    hi: limit,
                });
                rows.push(Row {
                    a: a[j],
                    b: b[j] - bl,
                    c: down - cl,
                    lo: -limit,
                    hi: f64::INFINITY,
                });
            }
        }
    }
    PathConstraints::new(leg.s.clone(), 2 * per_point, rows, x_max.to_vec())
}

/// The time-optimal profile of one leg with every limit × `scale` (1 − margin).
pub fn leg_profile(s: &Sampled, leg: &LegPath, scale: f64) -> Result<LegTiming, ToppError> {
    leg_profile_with(s, leg, scale, VISCOUS_PASSES)
}

/// [`leg_profile`] with `passes` conservative passes for viscous friction (0: viscous
/// friction left out, a timing that may break a limit by the viscous torque: for
/// comparing shares, not for use).
fn leg_profile_with(
    s: &Sampled,
    leg: &LegPath,
    scale: f64,
    passes: usize,
) -> Result<LegTiming, ToppError> {
    let (v0, v1) = leg.end_speeds;
    let options = Options {
        x_start: v0 * v0,
        x_end: v1 * v1,
        discretisation: Discretisation::Interpolation,
    };
    let xv = rate_limits(s, leg, scale);
    let mut profile = solve(&constraints(s, leg, scale, &xv, None)?, &options)?;
    let damped = leg.arms.iter().any(|a| a.viscous.iter().any(|d| *d != 0.0));
    if damped {
        for _ in 0..passes {
            let pc = constraints(s, leg, scale, &xv, Some(&profile.x))?;
            profile = solve(&pc, &options)?;
        }
    }
    let rate_bound = (0..leg.s.len() - 1)
        .map(|k| 2.0 * (leg.s[k + 1] - leg.s[k]) / (xv[k].sqrt() + xv[k + 1].sqrt()))
        .sum();
    Ok(LegTiming {
        profile,
        rate_bound,
    })
}

/// The time-optimal timing of every leg (`None` for a hold: `legs[i]` is `None`) with
/// every limit × `scale`, and where each stretch of it is bound.
pub fn time_optimal(
    s: &Sampled,
    legs: &[Option<LegPath>],
    scale: f64,
) -> Result<TimeOptimal, (usize, ToppError)> {
    let (torques, rates) = (torque_joints(s), rate_joints(s));

    let mut out = TimeOptimal {
        legs: Vec::new(),
        duration: 0.0,
        rate_bound: 0.0,
        stretches: Vec::new(),
    };
    for (i, leg) in legs.iter().enumerate() {
        let Some(leg) = leg else {
            out.legs.push(None);
            continue;
        };
        let timing = leg_profile(s, leg, scale).map_err(|e| (i, e))?;
        let p = &timing.profile;
        let first = out.stretches.len();
        for (k, limit) in p.limits.iter().enumerate() {
            let (bind, at) = match *limit {
                Limit::Row { row, bound, .. } => (Bind::Torque(bound), Some(torques[row / 2])),
                Limit::Speed { point } => {
                    (Bind::Velocity, rate_limit(s, leg, &rates, point, scale).1)
                }
                Limit::Controllable { .. } => (Bind::Braking, None),
                Limit::End => (Bind::End, None),
            };
            let at = at.map(|r| {
                let a = &s.arms[r.arm];
                (a.name.clone(), a.joints[r.joint].clone())
            });
            let (from, to) = (out.duration + p.t[k], out.duration + p.t[k + 1]);
            let same = out.stretches.len() > first
                && out
                    .stretches
                    .last()
                    .is_some_and(|l| l.bind == bind && l.at == at);
            match out.stretches.last_mut() {
                Some(last) if same => last.to = to,
                _ => out.stretches.push(Stretch { from, to, bind, at }),
            }
        }
        out.duration += p.duration();
        out.rate_bound += timing.rate_bound;
        out.legs.push(Some(timing));
    }
    Ok(out)
}

/// The total duration of the time-optimal timing with viscous friction left out (a
/// timing that may break a limit by the viscous torque): what the search for the best
/// shares compares, not a timing to use.
pub fn rigid_duration(
    s: &Sampled,
    legs: &[Option<LegPath>],
    scale: f64,
) -> Result<f64, (usize, ToppError)> {
    let mut total = 0.0;
    for (i, leg) in legs.iter().enumerate() {
        if let Some(leg) = leg {
            total += leg_profile_with(s, leg, scale, 0)
                .map_err(|e| (i, e))?
                .profile
                .duration();
        }
    }
    Ok(total)
}
