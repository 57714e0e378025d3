//! One common clock for topics that tick at different rates: each topic's samples are
//! put in stamp order (a bounded reorder window; duplicates and samples later than the
//! window counted, not silently lost), then every topic is linearly interpolated at the
//! clock's ticks — the union of the clock topics' stamps, or a fixed rate. A tick that
//! falls outside a topic's samples, or between two samples further apart than the gap
//! bound, is not evaluated and the gap is reported.

use std::collections::{BTreeSet, VecDeque};

/// A sample of one topic: stamp (ns since the Unix epoch) and values.
#[derive(Debug, Clone, PartialEq)]
pub struct Stamped {
    /// Stamp, ns.
    pub t: i64,
    /// Values.
    pub v: Vec<f64>,
}

/// Puts one topic's samples in stamp order, holding each until `window` ns of later
/// stamps have arrived. A stamp equal to one held or released is a duplicate (the first
/// is kept); a stamp older than the last released is late. Both are counted.
#[derive(Debug, Clone)]
pub struct Reorder {
    window: i64,
    /// Held samples, sorted by stamp (in-order arrivals append at the back).
    held: VecDeque<Stamped>,
    newest: i64,
    last_out: i64,
    /// Samples whose stamp repeated an earlier one.
    pub duplicates: u64,
    /// Samples that arrived after later stamps had been released (not used).
    pub late: u64,
    /// Samples put out in order.
    pub released: u64,
}

impl Reorder {
    /// A reorder stage that waits `window` ns (≥ 0).
    pub fn new(window: i64) -> Self {
        Reorder {
            window: window.max(0),
            held: VecDeque::new(),
            newest: i64::MIN,
            last_out: i64::MIN,
            duplicates: 0,
            late: 0,
            released: 0,
        }
    }

    /// Takes one sample and hands `out` every sample now older than the window.
    pub fn push(&mut self, t: i64, v: Vec<f64>, out: &mut impl FnMut(Stamped)) {
        if t == self.last_out {
            self.duplicates += 1;
            return;
        }
        if t < self.last_out {
            self.late += 1;
            return;
        }
        match self.held.back() {
            Some(last) if last.t >= t => match self.held.binary_search_by_key(&t, |s| s.t) {
                Ok(_) => {
                    self.duplicates += 1;
                    return;
                }
                Err(at) => self.held.insert(at, Stamped { t, v }),
            },
            _ => self.held.push_back(Stamped { t, v }),
        }
        self.newest = self.newest.max(t);
        let keep_from = self.newest.saturating_sub(self.window);
        while self.held.front().is_some_and(|s| s.t < keep_from) {
            let s = self.held.pop_front().expect("a front sample");
            self.emit(s, out);
        }
    }

    /// Hands `out` every sample still held (end of the recording).
    pub fn flush(&mut self, out: &mut impl FnMut(Stamped)) {
        while let Some(s) = self.held.pop_front() {
            self.emit(s, out);
        }
    }

    fn emit(&mut self, s: Stamped, out: &mut impl FnMut(Stamped)) {
        self.last_out = s.t;
        self.released += 1;
        out(s);
    }
}

/// Where the clock's ticks come from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Ticks {
    /// Every stamp of the clock streams.
    Union,
    /// Every multiple of this period (ns) inside the recording.
    Period(i64),
}

/// Two samples of one stream further apart than the gap bound.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Gap {
    /// The stream.
    pub stream: usize,
    /// Stamp of the sample before, ns.
    pub from: i64,
    /// Stamp of the sample after, ns.
    pub to: i64,
}

struct Stream {
    samples: VecDeque<Stamped>,
    last: i64,
    finished: bool,
    clock: bool,
    value: Vec<f64>,
    outside: u64,
}

/// Linear interpolation of sorted streams at common ticks.
pub struct Resampler {
    streams: Vec<Stream>,
    ticks: Ticks,
    pending: BTreeSet<i64>,
    next_periodic: Option<i64>,
    max_gap: i64,
    /// Gaps found, in the order found.
    pub gaps: Vec<Gap>,
    /// Ticks not evaluated (outside a stream's samples or in a gap).
    pub skipped: u64,
}

impl Resampler {
    /// Streams `clock[k]` true give the ticks (with [`Ticks::Union`]; with a period they
    /// bound the recording); samples further apart than `max_gap` ns are not bridged.
    pub fn new(clock: &[bool], ticks: Ticks, max_gap: i64) -> Self {
        Resampler {
            streams: clock
                .iter()
                .map(|&clock| Stream {
                    samples: VecDeque::new(),
                    last: i64::MIN,
                    finished: false,
                    clock,
                    value: Vec::new(),
                    outside: 0,
                })
                .collect(),
            ticks,
            pending: BTreeSet::new(),
            next_periodic: None,
            max_gap,
            gaps: Vec::new(),
            skipped: 0,
        }
    }

    /// The next sample of `stream`, in stamp order.
    pub fn push(&mut self, stream: usize, sample: Stamped) {
        let s = &mut self.streams[stream];
        debug_assert!(sample.t > s.last, "streams arrive sorted");
        s.last = sample.t;
        if s.clock {
            match self.ticks {
                Ticks::Union => {
                    self.pending.insert(sample.t);
                }
                Ticks::Period(p) => {
                    if self.next_periodic.is_none() {
                        self.next_periodic = Some((sample.t + p - 1).div_euclid(p) * p);
                    }
                }
            }
        }
        s.samples.push_back(sample);
    }

    /// `stream` has no more samples.
    pub fn finish(&mut self, stream: usize) {
        self.streams[stream].finished = true;
    }

    /// Ticks not evaluated because they fell outside `stream`'s samples.
    pub fn outside(&self, stream: usize) -> u64 {
        self.streams[stream].outside
    }

    /// The next tick every stream can be interpolated at (values in [`Self::value`]),
    /// or `None` until more samples arrive (or at the end).
    pub fn next_tick(&mut self) -> Option<i64> {
        loop {
            let t = self.candidate()?;
            if !self.streams.iter().all(|s| s.finished || s.last >= t) {
                return None;
            }
            self.take_candidate();
            if self.interpolate_all(t) {
                return Some(t);
            }
            self.skipped += 1;
        }
    }

    /// The interpolated values of `stream` at the last tick returned.
    pub fn value(&self, stream: usize) -> &[f64] {
        &self.streams[stream].value
    }

    fn candidate(&self) -> Option<i64> {
        match self.ticks {
            Ticks::Union => self.pending.first().copied(),
            Ticks::Period(_) => {
                let t = self.next_periodic?;
                let end = self
                    .streams
                    .iter()
                    .filter(|s| s.clock)
                    .map(|s| s.last)
                    .max()
                    .unwrap_or(i64::MIN);
                let clock_done = self.streams.iter().filter(|s| s.clock).all(|s| s.finished);
                (!(clock_done && t > end)).then_some(t)
            }
        }
    }

    fn take_candidate(&mut self) {
        match self.ticks {
            Ticks::Union => {
                self.pending.pop_first();
            }
            Ticks::Period(p) => self.next_periodic = self.next_periodic.map(|t| t + p),
        }
    }

    fn interpolate_all(&mut self, t: i64) -> bool {
        let mut ok = true;
        for (k, s) in self.streams.iter_mut().enumerate() {
            while s.samples.len() >= 2 && s.samples[1].t <= t {
                s.samples.pop_front();
            }
            let Some(a) = s.samples.front() else {
                s.outside += 1;
                ok = false;
                continue;
            };
            if a.t == t {
                s.value.clone_from(&a.v);
                continue;
            }
            let Some(b) = s.samples.get(1).filter(|_| a.t < t) else {
                s.outside += 1;
                ok = false;
                continue;
            };
            if b.t - a.t > self.max_gap {
                let gap = Gap {
                    stream: k,
                    from: a.t,
                    to: b.t,
                };
                if self.gaps.last() != Some(&gap) {
                    self.gaps.push(gap);
                }
                ok = false;
                continue;
            }
            let u = (t - a.t) as f64 / (b.t - a.t) as f64;
            s.value.clear();
            s.value
                .extend(a.v.iter().zip(&b.v).map(|(x, y)| x + u * (y - x)));
        }
        ok
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn collect(r: &mut Reorder, input: &[i64]) -> Vec<i64> {
        let mut out = Vec::new();
        for &t in input {
            r.push(t, vec![t as f64], &mut |s| out.push(s.t));
        }
        r.flush(&mut |s| out.push(s.t));
        out
    }

    #[test]
    fn stamps_within_the_window_come_out_sorted_and_duplicates_are_counted() {
        let mut r = Reorder::new(10);
        let out = collect(&mut r, &[0, 5, 3, 3, 20, 12, 40]);
        assert_eq!(out, vec![0, 3, 5, 12, 20, 40]);
        assert_eq!((r.duplicates, r.late), (1, 0));
    }

    #[test]
    fn a_stamp_older_than_the_window_is_counted_late() {
        let mut r = Reorder::new(2);
        let out = collect(&mut r, &[0, 10, 20, 1]);
        assert_eq!(out, vec![0, 10, 20]);
        assert_eq!(r.late, 1);
    }

    /// A line sampled at two rates is reproduced exactly at the union of the stamps.
    #[test]
    fn interpolation_of_a_line_is_exact_at_every_union_tick() {
        let mut r = Resampler::new(&[true, false], Ticks::Union, 100);
        let line = |t: i64| 2.0 + 0.5 * t as f64;
        let mut got = Vec::new();
        for t in (0..=60).step_by(3) {
            r.push(0, Stamped { t, v: vec![1.0] });
            if t % 10 == 0 {
                r.push(
                    1,
                    Stamped {
                        t,
                        v: vec![line(t)],
                    },
                );
            }
            while let Some(tick) = r.next_tick() {
                got.push((tick, r.value(1)[0]));
            }
        }
        r.finish(0);
        r.finish(1);
        while let Some(tick) = r.next_tick() {
            got.push((tick, r.value(1)[0]));
        }
        assert_eq!(got.len(), 21);
        for (t, v) in got {
            assert!((v - line(t)).abs() < 1e-12, "t = {t}");
        }
    }

    #[test]
    fn a_gap_longer_than_the_bound_is_reported_and_not_bridged() {
        let mut r = Resampler::new(&[true], Ticks::Period(10), 25);
        for t in [0, 10, 20, 80, 90] {
            r.push(
                0,
                Stamped {
                    t,
                    v: vec![t as f64],
                },
            );
        }
        r.finish(0);
        let mut ticks = Vec::new();
        while let Some(t) = r.next_tick() {
            ticks.push(t);
        }
        assert_eq!(ticks, vec![0, 10, 20, 80, 90]);
        assert_eq!(
            r.gaps,
            vec![Gap {
                stream: 0,
                from: 20,
                to: 80
            }]
        );
        assert_eq!(r.skipped, 5);
    }
}
