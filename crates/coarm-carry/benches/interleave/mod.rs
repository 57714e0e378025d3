//! Two pieces of work timed in alternation, for a ratio that the machine's drift does not
//! move: on a shared machine whose speed changes by half within a minute, criterion's
//! benches (run one after the other) can land in different minutes; here both parts of
//! every ratio are timed seconds apart.

use std::time::Instant;

/// Medians of the two times and of their ratio over the rounds, with the ratio's quartiles.
pub struct Alternation {
    pub a: f64,
    pub b: f64,
    pub ratio: f64,
    pub quartiles: (f64, f64),
}

/// `a` then `b`, `rounds` times, each timed (seconds).
pub fn alternate(rounds: usize, mut a: impl FnMut(), mut b: impl FnMut()) -> Alternation {
    let time = |f: &mut dyn FnMut()| {
        let t0 = Instant::now();
        f();
        t0.elapsed().as_secs_f64()
    };
    let (mut ta, mut tb, mut ratio) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..rounds.max(1) {
        let (x, y) = (time(&mut a), time(&mut b));
        ta.push(x);
        tb.push(y);
        ratio.push(x / y);
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (a, b, r) = (median(&mut ta), median(&mut tb), median(&mut ratio));
    let n = ratio.len();
    Alternation {
        a,
        b,
        ratio: r,
        quartiles: (ratio[n / 4], ratio[(3 * n) / 4]),
    }
}

/// The first number among the bench's arguments, else `default`.
pub fn rounds(default: usize) -> usize {
    std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(default)
}
