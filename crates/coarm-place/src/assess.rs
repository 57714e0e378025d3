//! How good a placement is: the carry's torque margin, and how far it is from meeting
//! the placement's requirements (0 when it meets them all).

use coarm_carry::check::Report;
use coarm_carry::xi::utilisation;

/// What a placement must meet besides the torque limits, which it maximises the margin to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Requirements {
    /// Every joint stays this fraction of its range away from each position limit.
    pub joint_margin: f64,
    /// The smallest singular value of every arm's task Jacobian stays at least this.
    pub min_sigma: f64,
    /// Every base stands at least this far (m, horizontally) from the object's centre
    /// at the start.
    pub keep_out: f64,
}

impl Default for Requirements {
    fn default() -> Self {
        Requirements {
            joint_margin: 0.05,
            min_sigma: 0.05,
            keep_out: 0.0,
        }
    }
}

/// One placement evaluated.
#[derive(Debug, Clone, PartialEq)]
pub struct Assessment {
    /// How far from meeting the requirements: 0 when every requirement holds, a sum of
    /// relative shortfalls otherwise, +∞ when an arm cannot reach or follow its grasp.
    pub shortfall: f64,
    /// 1 − the largest |τ|/τmax over the arms, joints and samples, at the shares used.
    pub margin: f64,
    /// Per arm evaluated: 1 − its own largest |τ|/τmax at its share.
    pub own: Vec<f64>,
    /// The shares used.
    pub xi: Vec<f64>,
    /// What breaks a requirement or a limit, in words (empty when nothing does).
    pub why: Vec<String>,
    /// Pairs of bodies found overlapping.
    pub collisions: usize,
    /// The smallest distance of a joint from a position limit, as a fraction of its range
    /// (1 when no joint has limits).
    pub clearance: f64,
}

impl Assessment {
    /// A placement where an arm cannot reach or follow its grasp (`why` says which).
    pub fn unreachable(why: String) -> Assessment {
        Assessment {
            shortfall: f64::INFINITY,
            margin: f64::NEG_INFINITY,
            own: Vec::new(),
            xi: Vec::new(),
            why: vec![why],
            collisions: 0,
            clearance: f64::NEG_INFINITY,
        }
    }

    /// Every requirement holds (the torque margin may still be negative).
    pub fn meets_requirements(&self) -> bool {
        self.shortfall == 0.0
    }

    /// Every requirement and every torque limit holds: `coarm check` passes.
    pub fn feasible(&self) -> bool {
        self.meets_requirements() && self.margin >= 0.0 && self.why.is_empty()
    }

    /// What placements are ranked by, smallest best: the shortfall; then the margin and
    /// (for arm `arm`, when given) the arm's own margin, each in steps of 0.01 % so that
    /// rounding noise does not decide; then the joints' clearance from their limits.
    /// A total order (tuples of floats compared with `total_cmp`).
    pub fn rank_key(&self, arm: Option<usize>) -> [f64; 4] {
        let step = |m: f64| {
            if m.is_finite() {
                -(m * 1e4).round()
            } else {
                f64::INFINITY
            }
        };
        let own = arm.and_then(|i| self.own.get(i).copied()).unwrap_or(0.0);
        [
            self.shortfall,
            step(self.margin),
            step(own),
            -self.clearance,
        ]
    }

    /// How `self` ranks against `other` ([`Assessment::rank_key`]; `Less` is better).
    pub fn rank(&self, other: &Assessment, arm: Option<usize>) -> std::cmp::Ordering {
        let (a, b) = (self.rank_key(arm), other.rank_key(arm));
        a.iter()
            .zip(&b)
            .map(|(x, y)| x.total_cmp(y))
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
    }

    /// Whether `self` ranks strictly before `other`.
    pub fn better_than(&self, other: &Assessment, arm: Option<usize>) -> bool {
        self.rank(other, arm).is_lt()
    }
}

/// The assessment of a check report at shares `xi` (one per arm of the report).
pub fn assess(report: &Report, xi: &[f64], req: &Requirements) -> Assessment {
    let mut shortfall = 0.0;
    let mut clearance: f64 = 1.0;
    let mut why = Vec::new();
    for arm in &report.arms {
        for j in &arm.joints {
            let (lo, hi) = j.position_limits;
            if lo.is_finite() && hi.is_finite() && hi > lo {
                let room = req.joint_margin * (hi - lo);
                let (qmin, qmax) = j.position_range;
                clearance = clearance.min((qmin - lo).min(hi - qmax) / (hi - lo));
                let over = (lo + room - qmin).max(0.0) + (qmax - (hi - room)).max(0.0);
                if over > 0.0 {
                    shortfall += over / (hi - lo);
                    why.push(format!(
                        "{} {}: q in [{qmin:.4}, {qmax:.4}] comes within {:.0} % of its range of a limit [{lo:.4}, {hi:.4}]",
                        arm.name, j.name, 100.0 * req.joint_margin
                    ));
                }
            }
            if let (Some(limit), rate) = (j.velocity_limit, j.rate.value)
                && rate > limit
            {
                shortfall += rate / limit - 1.0;
                why.push(format!(
                    "{} {}: |q̇| = {rate:.4} exceeds its limit {limit:.4}",
                    arm.name, j.name
                ));
            }
        }
        if arm.ik_failures.count > 0 {
            shortfall += 1.0 + arm.ik_failures.count as f64 / report.samples.max(1) as f64;
            why.push(format!(
                "{}: IK failed at {} samples",
                arm.name, arm.ik_failures.count
            ));
        }
        let sigma = arm.sigma_min.value;
        if sigma < req.min_sigma {
            shortfall += (req.min_sigma - sigma) / req.min_sigma;
            why.push(format!(
                "{}: smallest singular value of J {sigma:.4} at t = {} s, below {}",
                arm.name, arm.sigma_min.t, req.min_sigma
            ));
        }
    }
    for c in &report.collisions {
        shortfall += 1.0 + c.samples as f64 / report.samples.max(1) as f64;
        why.push(format!(
            "collision: {} and {} overlap at {} samples, first at t = {} s",
            c.a, c.b, c.samples, c.first
        ));
    }
    let own: Vec<f64> = report
        .evidence
        .iter()
        .zip(xi)
        .map(|(e, &x)| 1.0 - e.envelope.at(x))
        .collect();
    let margin = 1.0 - utilisation(&report.evidence, xi);
    if margin < 0.0 {
        why.push(format!(
            "a joint torque exceeds its limit ({:.1} % of it)",
            100.0 * (1.0 - margin)
        ));
    }
    Assessment {
        shortfall,
        margin,
        own,
        xi: xi.to_vec(),
        why,
        collisions: report.collisions.len(),
        clearance,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with(shortfall: f64, margin: f64, own: f64) -> Assessment {
        Assessment {
            shortfall,
            margin,
            own: vec![own],
            xi: vec![1.0],
            why: Vec::new(),
            collisions: 0,
            clearance: 0.5,
        }
    }

    #[test]
    fn requirements_come_before_margin_and_ties_go_to_the_arm_s_own_margin() {
        assert!(with(0.0, 0.1, 0.1).better_than(&with(0.2, 0.9, 0.9), None));
        assert!(with(0.1, 0.1, 0.1).better_than(&with(0.2, 0.9, 0.9), None));
        assert!(with(0.0, 0.5, 0.1).better_than(&with(0.0, 0.4, 0.9), Some(0)));
        assert!(with(0.0, 0.5, 0.6).better_than(&with(0.0, 0.5, 0.5), Some(0)));
        assert!(!with(0.0, 0.5, 0.6).better_than(&with(0.0, 0.5, 0.5), None));
        // Margins within rounding noise tie, and the clearance from joint limits decides.
        let mut clear = with(0.0, 0.5 - 1e-7, 0.5);
        clear.clearance = 0.7;
        assert!(clear.better_than(&with(0.0, 0.5, 0.5), None));
        let lost = Assessment::unreachable("far".into());
        assert!(with(5.0, -3.0, -3.0).better_than(&lost, None));
        assert!(!lost.better_than(&lost, None));
    }
}
