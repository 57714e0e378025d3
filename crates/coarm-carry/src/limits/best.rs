//! The time-optimal timing with the best constant shares.
//!
//! With shares ξ fixed, every torque along the path is `a·s̈ + b·ṡ² + c` with a, b, c
//! affine in ξ_i ([`super::path::LegPath::reshared`]), and TOPP-RA gives the shortest
//! duration T(ξ) ([`super::topp::time_optimal`]). With ξ free as well the constraints are
//! bilinear in (ξ, s̈, ṡ²): no LP covers them, so T is minimised over the simplex
//! {ξ_i ≥ 0, Σ ξ_i = 1} by a compass search (Kolda, Lewis & Torczon, "Optimization by
//! direct search", SIAM Review 45(3), 2003, §3): from the best of the seed shares, move
//! a step δ of share between arm 0 and each other arm, both ways (±(e₀ − e_j): a
//! positive spanning set of the plane Σ ξ_i = 1), while that shortens T, halve δ when no
//! move does, stop below [`SMALLEST_STEP`]. A move is cut short at ξ_i = 0; a ξ with
//! no admissible timing counts as T = ∞.
//!
//! T(ξ) is continuous but need not be convex: the search finds a local minimum near its
//! seeds, never worse than the best of them. It compares shares on every
//! [`SEARCH_STRIDE`]-th grid point with viscous friction left out (a pass instead of
//! three, on a sixteenth of the points); the shares it settles on are then timed on the
//! full grid with every drive term, and compared with the scene's shares' timing.

use super::Sampled;
use super::path::LegPath;
use super::topp::{TimeOptimal, rigid_duration, time_optimal};
use coarm_limits::scaling::{BestScaling, BestShares};
use coarm_limits::topp::ToppError;

/// The first step of share moved between two arms (the seeds are already good shares:
/// the best for the payload and for a uniform scaling).
pub const FIRST_STEP: f64 = 1.0 / 16.0;

/// The search stops when the step falls below this.
pub const SMALLEST_STEP: f64 = 1.0 / 256.0;

/// The search's grid: every this many points of the full one.
pub const SEARCH_STRIDE: usize = 16;

/// At most this many timings in one search.
pub const MAX_EVALUATIONS: usize = 400;

/// The time-optimal timing with the best constant shares found.
#[derive(Debug, Clone)]
pub struct BestTiming {
    /// The shares.
    pub xi: Vec<f64>,
    /// Their time-optimal timing on the full grid.
    pub timing: TimeOptimal,
    /// Timings computed by the search (on its grid).
    pub evaluations: usize,
}

/// The seed shares of the search: the scene's, equal shares, and the best constant
/// shares for the payload and for a uniform time scaling where they exist.
pub fn seeds(
    s: &Sampled,
    heaviest: Option<&BestShares>,
    fastest: Option<&BestScaling>,
) -> Vec<Vec<f64>> {
    let m = s.xi.len();
    let mut out = vec![s.xi.clone(), vec![1.0 / m as f64; m]];
    out.extend(heaviest.and_then(|h| h.xi.clone()));
    out.extend(fastest.map(|f| f.xi.clone()));
    out
}

/// The total duration with shares `xi` on the search grid, viscous friction left out
/// (∞: no admissible timing).
fn duration(s: &Sampled, coarse: &[Option<LegPath>], xi: &[f64], scale: f64) -> f64 {
    rigid_duration(s, &reshared(coarse, xi), scale).unwrap_or(f64::INFINITY)
}

/// Every leg of a path (`None` for a hold) with shares `xi`.
pub fn reshared(legs: &[Option<LegPath>], xi: &[f64]) -> Vec<Option<LegPath>> {
    legs.iter()
        .map(|l| l.as_ref().map(|l| l.reshared(xi)))
        .collect()
}

/// The best constant shares for the time-optimal timing of `legs` (sampled with any
/// shares) with every limit × `scale`, searched from `seeds` (each summing to 1).
/// `known`, if given, is the timing of the legs' own shares (on the same limits): the
/// result is then never slower than it. `None` when no seed and no share the search
/// tries has an admissible timing; the error of the full-grid timing of the shares found
/// otherwise.
pub fn best_time_optimal(
    s: &Sampled,
    legs: &[Option<LegPath>],
    seeds: &[Vec<f64>],
    scale: f64,
    known: Option<&TimeOptimal>,
) -> Option<Result<BestTiming, (usize, ToppError)>> {
    let coarse: Vec<Option<LegPath>> = legs
        .iter()
        .map(|l| l.as_ref().map(|l| l.coarse(SEARCH_STRIDE)))
        .collect();
    let evaluations = std::cell::Cell::new(0);
    let time = |xi: &[f64]| {
        evaluations.set(evaluations.get() + 1);
        duration(s, &coarse, xi, scale)
    };
    let (mut xi, mut best) = seeds
        .iter()
        .map(|x| (x.clone(), time(x)))
        .min_by(|a, b| a.1.total_cmp(&b.1))?;
    let m = xi.len();
    let mut step = FIRST_STEP;
    while step >= SMALLEST_STEP && evaluations.get() < MAX_EVALUATIONS {
        let mut moved = false;
        for (to, from) in (1..m).flat_map(|j| [(0, j), (j, 0)]) {
            let d = step.min(xi[from]);
            if d <= 0.0 {
                continue;
            }
            let mut trial = xi.clone();
            trial[to] += d;
            trial[from] -= d;
            let t = time(&trial);
            if t < best {
                (xi, best, moved) = (trial, t, true);
            }
        }
        if !moved {
            step /= 2.0;
        }
    }
    if !best.is_finite() {
        return None;
    }
    let mut timing = time_optimal(s, &reshared(legs, &xi), scale);
    // The search compares on a coarser grid without viscous friction: on the full one
    // the legs' own shares may still be faster.
    if let (Some(known), Some(own)) = (known, legs.iter().flatten().next().map(|l| &l.xi))
        && timing.as_ref().is_ok_and(|t| known.duration < t.duration)
    {
        (xi, timing) = (own.clone(), Ok(known.clone()));
    }
    Some(timing.map(|timing| BestTiming {
        xi,
        timing,
        evaluations: evaluations.get(),
    }))
}
