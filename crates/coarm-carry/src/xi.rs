//! Load shares ξ from joint-torque limits.
//!
//! The closed chain fixes every arm's motion, so arm i's torques are affine in its own
//! share alone: τ_ij(t) = a_ij(t) + ξ_i b_ij(t), with a = ID(q, q̇, q̈) + τ_drive (the
//! arm's own dynamics and its drives' armature and friction, `ArmSample::tau_own`) and b = Jᵀ w_unit (the full object load of Eqs. (4)–(6) with ξ_i = 1). The
//! utilisation of arm i at share ξ is u_i(ξ) = max over joints j and samples t of
//! |a_ij + ξ b_ij| / τmax_j: the upper envelope of lines, convex and piecewise linear.
//! Both policies below are exact on that envelope.

use crate::{ArmSample, Rig};

/// A line u = intercept + slope · ξ.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Line {
    slope: f64,
    intercept: f64,
}

impl Line {
    fn at(&self, x: f64) -> f64 {
        self.intercept + self.slope * x
    }
}

/// The upper envelope of lines on ξ ∈ [0, 1], kept small by pruning the lines that are
/// nowhere on top: memory is bounded by the envelope's size, not the trajectory's length.
#[derive(Debug, Clone)]
pub struct Envelope {
    lines: Vec<Line>,
    /// The envelope of the last pruning at 0, at its breakpoints inside (0, 1) and at 1,
    /// as (ξ, u): a new line at or below it at all of them is below it on all of [0, 1]
    /// (the envelope minus a line is convex and piecewise linear, with its kinks there),
    /// so it is never on top and is not kept.
    corners: Vec<(f64, f64)>,
    /// The lowest of the corners: the envelope's minimum on [0, 1] (it is convex), so a
    /// line whose ends are at or below it is below the envelope everywhere (−∞ before
    /// the first pruning).
    floor: f64,
}

impl Default for Envelope {
    fn default() -> Self {
        Envelope {
            lines: Vec::new(),
            corners: Vec::new(),
            floor: f64::NEG_INFINITY,
        }
    }
}

/// Lines gathered before a pruning pass.
const PRUNE_AT: usize = 256;

impl Envelope {
    fn push(&mut self, line: Line) {
        // The quick test first: most lines lie below the envelope's lowest point.
        if line.intercept.max(line.at(1.0)) <= self.floor
            || (!self.corners.is_empty() && self.corners.iter().all(|&(x, u)| line.at(x) <= u))
        {
            return;
        }
        self.lines.push(line);
        if self.lines.len() >= PRUNE_AT {
            self.prune();
        }
    }

    /// Keeps only the lines on top somewhere in [0, 1] (convex-hull trick).
    fn prune(&mut self) {
        let lines = &mut self.lines;
        lines.sort_by(|a, b| {
            a.slope
                .total_cmp(&b.slope)
                .then(b.intercept.total_cmp(&a.intercept))
        });
        lines.dedup_by(|b, a| a.slope == b.slope); // keeps the first (highest) of each slope
        let mut hull: Vec<Line> = Vec::with_capacity(lines.len());
        for &l in lines.iter() {
            while hull.len() >= 2 {
                let (a, b) = (hull[hull.len() - 2], hull[hull.len() - 1]);
                // b is useless if c overtakes a no later than b does.
                let x_ac = (a.intercept - l.intercept) / (l.slope - a.slope);
                let x_ab = (a.intercept - b.intercept) / (b.slope - a.slope);
                if x_ac <= x_ab {
                    hull.pop();
                } else {
                    break;
                }
            }
            hull.push(l);
        }
        // Drop the lines whose stretch of the hull lies outside [0, 1].
        let cross = |a: &Line, b: &Line| (a.intercept - b.intercept) / (b.slope - a.slope);
        let n = hull.len();
        let kept: Vec<Line> = (0..n)
            .filter(|&k| {
                let from = if k == 0 {
                    f64::NEG_INFINITY
                } else {
                    cross(&hull[k - 1], &hull[k])
                };
                let to = if k + 1 == n {
                    f64::INFINITY
                } else {
                    cross(&hull[k], &hull[k + 1])
                };
                to >= 0.0 && from <= 1.0
            })
            .map(|k| hull[k])
            .collect();
        let inside = kept
            .windows(2)
            .map(|w| cross(&w[0], &w[1]))
            .filter(|x| *x > 0.0 && *x < 1.0);
        let top = |x: f64| {
            kept.iter()
                .map(|l| l.at(x))
                .fold(f64::NEG_INFINITY, f64::max)
        };
        self.corners = std::iter::once(0.0)
            .chain(inside)
            .chain(std::iter::once(1.0))
            .map(|x| (x, top(x)))
            .collect();
        self.floor = self
            .corners
            .iter()
            .map(|&(_, u)| u)
            .fold(f64::INFINITY, f64::min);
        *lines = kept;
    }

    /// u(ξ): the largest utilisation at share ξ (0 with no lines).
    pub fn at(&self, xi: f64) -> f64 {
        self.lines.iter().map(|l| l.at(xi)).fold(0.0, f64::max)
    }

    /// The shares ξ ∈ [0, 1] with u(ξ) ≤ level, as [lo, hi], or `None`.
    pub fn sublevel(&self, level: f64) -> Option<(f64, f64)> {
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for l in &self.lines {
            let room = level - l.intercept;
            if l.slope > 0.0 {
                hi = hi.min(room / l.slope);
            } else if l.slope < 0.0 {
                lo = lo.max(room / l.slope);
            } else if room < 0.0 {
                return None;
            }
        }
        (lo <= hi).then_some((lo, hi))
    }
}

/// What one arm's samples say about the shares it can take.
#[derive(Debug, Clone)]
pub struct ArmEvidence {
    /// u_i(ξ) on [0, 1].
    pub envelope: Envelope,
    /// Largest λ ≥ 0 with |a + λ b| ≤ τmax for every checked joint and sample (may exceed 1);
    /// 0 when even λ = 0 breaks a limit.
    pub capacity: f64,
    /// Joints whose effort limit is unknown: they constrain nothing here.
    pub unchecked_joints: Vec<String>,
    lambda: (f64, f64),
}

impl ArmEvidence {
    /// Evidence from no samples yet.
    pub fn new(rig: &Rig) -> Self {
        let unchecked = rig.model.unchecked_effort_joints();
        Self::with_unchecked(unchecked.map(|j| j.name.clone()).collect())
    }

    /// Evidence from no samples yet, for an arm whose joints `unchecked_joints` have no
    /// effort limit.
    pub fn with_unchecked(unchecked_joints: Vec<String>) -> Self {
        ArmEvidence {
            envelope: Envelope::default(),
            capacity: 0.0,
            unchecked_joints,
            lambda: (0.0, f64::INFINITY),
        }
    }

    /// Adds one sample of this arm.
    pub fn add(&mut self, rig: &Rig, arm: &ArmSample) {
        let limits = rig.model.joints().iter().map(|j| j.limits.effort);
        self.add_torques(limits, arm.tau_own.as_slice(), arm.tau_unit.as_slice());
    }

    /// Adds one sample as per-joint effort limits, own torques a and full-load torques b
    /// (τ = a + ξ b).
    pub fn add_torques(
        &mut self,
        limits: impl Iterator<Item = Option<f64>>,
        own: &[f64],
        unit: &[f64],
    ) {
        for ((limit, &a), &b) in limits.zip(own).zip(unit) {
            let Some(limit) = limit else {
                continue;
            };
            // Reciprocals, each shared by a pair of quotients: two divisions per joint, not four.
            let scale = 1.0 / limit;
            let (a, b) = (a * scale, b * scale);
            self.envelope.push(Line {
                slope: b,
                intercept: a,
            });
            self.envelope.push(Line {
                slope: -b,
                intercept: -a,
            });
            // -1 ≤ a + λ b ≤ 1.
            let (lo, hi) = &mut self.lambda;
            let per = 1.0 / b;
            if b > 0.0 {
                *hi = hi.min((1.0 - a) * per);
                *lo = lo.max((-1.0 - a) * per);
            } else if b < 0.0 {
                *hi = hi.min((-1.0 - a) * per);
                *lo = lo.max((1.0 - a) * per);
            } else if a.abs() > 1.0 {
                *hi = f64::NEG_INFINITY;
            }
        }
        let (lo, hi) = self.lambda;
        self.capacity = if lo.max(0.0) <= hi { hi } else { 0.0 };
    }
}

/// The outcome of a ξ policy.
#[derive(Debug, Clone, PartialEq)]
pub enum XiChoice {
    /// Shares that keep every joint inside its limit.
    Feasible {
        /// The shares, arm order.
        xi: Vec<f64>,
        /// The largest utilisation they give (≤ 1).
        utilisation: f64,
    },
    /// No constant ξ keeps every joint inside its limit.
    Infeasible {
        /// Each arm's interval [lo, hi] of feasible shares (`None`: no share at all);
        /// together they miss the simplex Σξ = 1.
        intervals: Vec<Option<(f64, f64)>>,
        /// The policy's best shares all the same.
        best_xi: Vec<f64>,
        /// The largest utilisation they give (> 1).
        utilisation: f64,
    },
}

/// Largest utilisation over all arms at shares `xi`.
pub fn utilisation(evidence: &[ArmEvidence], xi: &[f64]) -> f64 {
    evidence
        .iter()
        .zip(xi)
        .map(|(e, &x)| e.envelope.at(x))
        .fold(0.0, f64::max)
}

/// `xi = "capacity"`: ξ_i = c_i / Σ c_k with c_i the arm's load capacity — the largest
/// multiple of the full object load it could add, alone, along the whole trajectory,
/// on top of its own dynamics, with every joint inside its effort limit. `None` when
/// no arm has any capacity (or one is unbounded: an arm whose joints feel no load).
pub fn capacity(evidence: &[ArmEvidence]) -> Option<Vec<f64>> {
    let c: Vec<f64> = evidence.iter().map(|e| e.capacity).collect();
    let total: f64 = c.iter().sum();
    (total > 0.0 && total.is_finite()).then(|| c.iter().map(|x| x / total).collect())
}

/// `xi = "max-margin"`: the constant ξ on the simplex that minimises the largest
/// utilisation max_i u_i(ξ_i). Bisection on the level u: the shares with u_i(ξ_i) ≤ u
/// form an interval [lo_i(u), hi_i(u)] per arm, and a level is reachable iff every
/// interval exists and Σ lo_i ≤ 1 ≤ Σ hi_i.
pub fn max_margin(evidence: &[ArmEvidence]) -> XiChoice {
    let reachable = |u: f64| -> Option<Vec<(f64, f64)>> {
        let iv: Option<Vec<(f64, f64)>> = evidence.iter().map(|e| e.envelope.sublevel(u)).collect();
        iv.filter(|iv| {
            let (lo, hi) = iv.iter().fold((0.0, 0.0), |(l, h), (a, b)| (l + a, h + b));
            lo <= 1.0 && 1.0 <= hi
        })
    };
    // At the level of the worst endpoint every interval is [0, 1]: reachable.
    let mut top = evidence
        .iter()
        .map(|e| e.envelope.at(0.0).max(e.envelope.at(1.0)))
        .fold(0.0, f64::max);
    let mut bottom = 0.0;
    for _ in 0..200 {
        let mid = 0.5 * (bottom + top);
        if reachable(mid).is_some() {
            top = mid
        } else {
            bottom = mid
        }
        if top - bottom <= 1e-13 * top.max(1e-300) {
            break;
        }
    }
    let intervals = reachable(top).expect("the upper level is reachable");
    let xi = pick_on_simplex(&intervals);
    let u = utilisation(evidence, &xi);
    if u <= 1.0 + 1e-12 {
        XiChoice::Feasible { xi, utilisation: u }
    } else {
        XiChoice::Infeasible {
            intervals: evidence.iter().map(|e| e.envelope.sublevel(1.0)).collect(),
            best_xi: xi,
            utilisation: u,
        }
    }
}

/// A point of the simplex inside the given intervals (Σ lo ≤ 1 ≤ Σ hi): each lo, plus
/// the rest shared in proportion to the interval widths.
fn pick_on_simplex(iv: &[(f64, f64)]) -> Vec<f64> {
    let lo: f64 = iv.iter().map(|p| p.0).sum();
    let width: f64 = iv.iter().map(|p| p.1 - p.0).sum();
    let share = if width > 0.0 { (1.0 - lo) / width } else { 0.0 };
    let mut xi: Vec<f64> = iv.iter().map(|&(a, b)| a + share * (b - a)).collect();
    let sum: f64 = xi.iter().sum();
    xi.iter_mut().for_each(|x| *x /= sum);
    xi
}

/// Each arm's evidence along the whole trajectory (independent of ξ: the motion is fixed).
pub fn gather(
    scene: &coarm_scene::Scene,
    rigs: &[Rig],
) -> Result<Vec<ArmEvidence>, crate::CarryError> {
    let equal = vec![1.0 / rigs.len() as f64; rigs.len()];
    let mut evidence: Vec<ArmEvidence> = rigs.iter().map(ArmEvidence::new).collect();
    let mut run = crate::Run::new(scene, rigs, &equal, scene.dt)?;
    while let Some(sample) = run.next_sample()? {
        for ((ev, rig), arm) in evidence.iter_mut().zip(rigs).zip(&sample.arms) {
            ev.add(rig, arm);
        }
    }
    Ok(evidence)
}

/// The shares the scene's policy gives: fixed ones as written, derived ones from the
/// evidence. `Err(Infeasible)` when the policy finds no feasible ξ: for max-margin the
/// per-arm intervals are the proof that none exists; for capacity, no arm has any.
pub fn resolve(scene: &coarm_scene::Scene, evidence: &[ArmEvidence]) -> Result<Vec<f64>, XiChoice> {
    use coarm_scene::XiPolicy;
    match &scene.xi {
        XiPolicy::Given(_) | XiPolicy::Equal => Ok(scene.fixed_xi().expect("fixed policy")),
        XiPolicy::Capacity => capacity(evidence).ok_or_else(|| {
            let equal = vec![1.0 / evidence.len() as f64; evidence.len()];
            XiChoice::Infeasible {
                intervals: evidence.iter().map(|e| e.envelope.sublevel(1.0)).collect(),
                utilisation: utilisation(evidence, &equal),
                best_xi: equal,
            }
        }),
        XiPolicy::MaxMargin => match max_margin(evidence) {
            XiChoice::Feasible { xi, .. } => Ok(xi),
            infeasible => Err(infeasible),
        },
    }
}

/// The policy's name as a scene writes it (`xi = "equal"`, `"capacity"`, `"max-margin"`);
/// `given` for shares written out.
pub fn policy_name(policy: &coarm_scene::XiPolicy) -> &'static str {
    use coarm_scene::XiPolicy;
    match policy {
        XiPolicy::Given(_) => "given",
        XiPolicy::Equal => "equal",
        XiPolicy::Capacity => "capacity",
        XiPolicy::MaxMargin => "max-margin",
    }
}

/// The proof that no constant ξ is feasible, in words: each arm's interval of feasible
/// shares (`None`: it is over a limit at any share), by name, and their sums, which do
/// not bracket Σξ = 1.
pub fn infeasibility_proof<'a>(
    names: impl Iterator<Item = &'a str>,
    intervals: &[Option<(f64, f64)>],
) -> String {
    let parts: Vec<String> = names
        .zip(intervals)
        .map(|(name, iv)| match iv {
            Some((lo, hi)) => format!("{name} needs ξ in [{lo:.4}, {hi:.4}]"),
            None => format!("{name} is over a limit at any ξ"),
        })
        .collect();
    let (lo, hi) = intervals
        .iter()
        .flatten()
        .fold((0.0, 0.0), |(l, h), (a, b)| (l + a, h + b));
    format!(
        "{}; these do not meet Σξ = 1 (Σ lo = {lo:.4}, Σ hi = {hi:.4})",
        parts.join(", ")
    )
}

/// The load shares a run uses, and whether its policy found them feasible.
#[derive(Debug, Clone, PartialEq)]
pub struct Shares {
    /// ξ in arm order: the scene's, its policy's, or the policy's best when none is feasible.
    pub xi: Vec<f64>,
    /// When the policy found no feasible constant ξ: each arm's interval of feasible
    /// shares (`None`: none), which together miss the simplex — the proof.
    pub infeasible: Option<Vec<Option<(f64, f64)>>>,
}

/// The shares of the scene's policy: fixed ones as written; derived ones from the
/// evidence along the whole trajectory (one pass of the pipeline).
pub fn shares(scene: &coarm_scene::Scene, rigs: &[Rig]) -> Result<Shares, crate::CarryError> {
    if let Some(xi) = scene.fixed_xi() {
        return Ok(Shares {
            xi,
            infeasible: None,
        });
    }
    Ok(match resolve(scene, &gather(scene, rigs)?) {
        Ok(xi) | Err(XiChoice::Feasible { xi, .. }) => Shares {
            xi,
            infeasible: None,
        },
        Err(XiChoice::Infeasible {
            intervals, best_xi, ..
        }) => Shares {
            xi: best_xi,
            infeasible: Some(intervals),
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn envelope(lines: &[(f64, f64)]) -> Envelope {
        let mut e = Envelope::default();
        for &(slope, intercept) in lines {
            e.push(Line { slope, intercept });
        }
        e
    }

    #[test]
    fn pruning_keeps_the_envelope_on_the_unit_interval() {
        // Many random lines: the pruned envelope must agree with the brute-force maximum.
        let mut seed = 0x2545F4914F6CDD1Du64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
        };
        let lines: Vec<(f64, f64)> = (0..5000).map(|_| (next(), next())).collect();
        let mut e = envelope(&lines);
        e.prune();
        assert!(e.lines.len() < 40, "{}", e.lines.len());
        for k in 0..=1000 {
            let x = k as f64 / 1000.0;
            let brute = lines
                .iter()
                .map(|&(s, c)| c + s * x)
                .fold(f64::NEG_INFINITY, f64::max);
            assert!((e.at(x) - brute.max(0.0)).abs() < 1e-12, "at {x}");
        }
    }

    #[test]
    fn policy_names_are_the_ones_scenes_are_written_with() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/puma_pair_heavy_box.toml"
        );
        let text = std::fs::read_to_string(path).unwrap();
        for name in ["equal", "capacity", "max-margin"] {
            let edited = text.replacen("\nxi = \"max-margin\"", &format!("\nxi = \"{name}\""), 1);
            let scene = coarm_scene::Scene::parse(&edited, path, "pair").unwrap();
            assert_eq!(policy_name(&scene.xi), name);
        }
        let given = text.replacen("\nxi = \"max-margin\"", "\nxi = [0.4, 0.6]", 1);
        let scene = coarm_scene::Scene::parse(&given, path, "pair").unwrap();
        assert_eq!(policy_name(&scene.xi), "given");
    }

    #[test]
    fn the_proof_names_each_arm_and_sums_the_intervals() {
        let text = infeasibility_proof(
            ["a", "b", "c"].into_iter(),
            &[Some((0.1, 0.3)), None, Some((0.2, 0.25))],
        );
        assert_eq!(
            text,
            "a needs ξ in [0.1000, 0.3000], b is over a limit at any ξ, c needs ξ in [0.2000, 0.2500]; \
             these do not meet Σξ = 1 (Σ lo = 0.3000, Σ hi = 0.5500)"
        );
    }

    #[test]
    fn sublevel_sets_are_intervals_of_the_envelope() {
        // u(ξ) = max(1 - 2ξ, 3ξ - 1): ≤ 0.5 for ξ in [0.25, 0.5].
        let e = envelope(&[(-2.0, 1.0), (3.0, -1.0)]);
        let (lo, hi) = e.sublevel(0.5).unwrap();
        assert!((lo - 0.25).abs() < 1e-15 && (hi - 0.5).abs() < 1e-15);
        assert_eq!(e.sublevel(0.1), None); // the minimum is 0.2 at ξ = 0.4
    }
}
