//! The constraints of each step (u_k, x_k) after discretisation: rows with a u term as
//! [`Line`]s, rows without one folded into the step's x range.

use super::lp::{Line, Side, ordered};
use super::{Bound, Discretisation, PathConstraints, Row, ToppError};

/// Where a line of a step's LP came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Source {
    /// A row of the problem.
    Row {
        point: usize,
        row: usize,
        bound: Bound,
    },
    /// `x_k + 2Δ_k u_k ≤ max K_{k+1}`.
    NextMax,
    /// `x_k + 2Δ_k u_k ≥ min K_{k+1}`.
    NextMin,
}

/// What sets an end of a step's x range.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum XCause {
    /// x ≥ 0, or no upper bound.
    Natural,
    /// The point's bound on ṡ².
    Speed { point: usize },
    /// A row without a u term.
    Row {
        point: usize,
        row: usize,
        bound: Bound,
    },
}

/// The x range of one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct XRange {
    pub lo: f64,
    pub hi: f64,
    pub lo_cause: XCause,
    pub hi_cause: XCause,
}

impl XRange {
    pub fn contains(&self, x: f64) -> bool {
        ordered(self.lo, x) && ordered(x, self.hi)
    }

    /// Narrows the range by `lo ≤ b·x + c ≤ hi` (a row without a u term).
    fn fold(&mut self, row: &Row, point: usize, index: usize) -> Result<(), ToppError> {
        let cause = |bound| XCause::Row {
            point,
            row: index,
            bound,
        };
        if row.b == 0.0 {
            for (ok, bound) in [
                (ordered(row.lo, row.c), Bound::Lower),
                (ordered(row.c, row.hi), Bound::Upper),
            ] {
                if !ok {
                    return Err(ToppError::Inadmissible {
                        point,
                        row: index,
                        bound,
                    });
                }
            }
            return Ok(());
        }
        // b·x + c ≤ hi and ≥ lo; dividing by b < 0 swaps which bound limits x from above.
        let (above, below) = if row.b > 0.0 {
            ((row.hi, Bound::Upper), (row.lo, Bound::Lower))
        } else {
            ((row.lo, Bound::Lower), (row.hi, Bound::Upper))
        };
        let x_hi = (above.0 - row.c) / row.b;
        if x_hi < self.hi {
            (self.hi, self.hi_cause) = (x_hi, cause(above.1));
        }
        let x_lo = (below.0 - row.c) / row.b;
        if x_lo > self.lo {
            (self.lo, self.lo_cause) = (x_lo, cause(below.1));
        }
        if ordered(self.lo, self.hi) {
            return Ok(());
        }
        let culprit = [self.hi_cause, self.lo_cause]
            .into_iter()
            .find_map(|c| match c {
                XCause::Row { point, row, bound } => Some((point, row, bound)),
                _ => None,
            });
        let (point, row, bound) = culprit.unwrap_or((point, index, above.1));
        Err(ToppError::Inadmissible { point, row, bound })
    }
}

/// Every step's lines and x range: steps 0..N are the intervals, step N the last point
/// alone (its own rows, for the end condition).
pub(crate) struct Steps {
    lines: Vec<Line<Source>>,
    start: Vec<usize>,
    ranges: Vec<XRange>,
}

impl Steps {
    pub fn build(pc: &PathConstraints, scheme: Discretisation) -> Result<Self, ToppError> {
        let points = pc.points();
        let mut steps = Steps {
            lines: Vec::with_capacity(points * pc.rows_per_point() * 2),
            start: Vec::with_capacity(points + 1),
            ranges: Vec::with_capacity(points),
        };
        for k in 0..points {
            steps.start.push(steps.lines.len());
            let x_max = pc.x_max(k);
            let mut range = XRange {
                lo: 0.0,
                hi: x_max,
                lo_cause: XCause::Natural,
                hi_cause: if x_max.is_finite() {
                    XCause::Speed { point: k }
                } else {
                    XCause::Natural
                },
            };
            let last = k + 1 == points;
            for (r, row) in pc.rows_at(k).iter().enumerate() {
                if row.a == 0.0 {
                    range.fold(row, k, r)?;
                } else if !last || scheme == Discretisation::Collocation {
                    steps.push_row(row, row.a, k, r);
                }
            }
            if !last && scheme == Discretisation::Interpolation {
                // Rows of point k+1 on x_{k+1} = x_k + 2Δ u_k: a' = a + 2Δ b. Rows without
                // a u term there bound x_{k+1} alone, which K_{k+1} already enforces.
                let two_delta = 2.0 * (pc.grid()[k + 1] - pc.grid()[k]);
                for (r, row) in pc.rows_at(k + 1).iter().enumerate() {
                    if row.a == 0.0 {
                        continue;
                    }
                    let a = row.a + two_delta * row.b;
                    if a == 0.0 {
                        range.fold(row, k + 1, r)?;
                    } else {
                        steps.push_row(row, a, k + 1, r);
                    }
                }
            }
            steps.ranges.push(range);
        }
        steps.start.push(steps.lines.len());
        Ok(steps)
    }

    /// `lo ≤ a·u + b·x + c ≤ hi` as bounds on u: `u ≤/≥ (end − c)/a − (b/a)·x`.
    fn push_row(&mut self, row: &Row, a: f64, point: usize, index: usize) {
        let inv = 1.0 / a;
        let q = -row.b * inv;
        // An upper end bounds u from above where a > 0, a lower end where a < 0.
        let (above, below) = if a > 0.0 {
            (Side::Upper, Side::Lower)
        } else {
            (Side::Lower, Side::Upper)
        };
        for (end, bound, side) in [(row.hi, Bound::Upper, above), (row.lo, Bound::Lower, below)] {
            if end.is_finite() {
                self.lines.push(Line {
                    p: (end - row.c) * inv,
                    q,
                    side,
                    source: Source::Row {
                        point,
                        row: index,
                        bound,
                    },
                });
            }
        }
    }

    /// The lines of step k (interval k, or the last point for k = N).
    pub fn lines(&self, k: usize) -> &[Line<Source>] {
        &self.lines[self.start[k]..self.start[k + 1]]
    }

    /// The x range of step k.
    pub fn range(&self, k: usize) -> &XRange {
        &self.ranges[k]
    }
}
