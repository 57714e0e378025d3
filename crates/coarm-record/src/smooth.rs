//! A smoothing differentiator: the Savitzky–Golay fit (Savitzky & Golay, Anal. Chem.
//! 36 (1964) 1627), generalised to uneven stamps: at each sample, the least-squares
//! polynomial of `order` through the `2·half + 1` samples centred on it, whose first and
//! second derivatives at the centre are the estimates. On even stamps it is the classical
//! filter. The first and last `half` samples get no estimate.

use crate::clock::Stamped;
use nalgebra::{DMatrix, DVector};
use std::collections::VecDeque;

/// Default half-width: 7 samples either side (a 15-sample window).
pub const DEFAULT_HALF_WIDTH: usize = 7;
/// Default polynomial order.
pub const DEFAULT_ORDER: usize = 3;

/// A streaming Savitzky–Golay differentiator of vector samples.
#[derive(Debug, Clone)]
pub struct SavitzkyGolay {
    half: usize,
    order: usize,
    window: VecDeque<Stamped>,
    /// The values differentiated (the others pass through in the centre sample).
    columns: std::ops::Range<usize>,
    /// Whether the second derivative is wanted (else [`Derivatives::second`] stays empty).
    second: bool,
    /// The stamps' offsets from the centre (ns) the weights below were made for:
    /// evenly spaced stamps reuse them from window to window.
    offsets: Vec<i64>,
    /// Weights of the first and second derivative, one per window sample.
    weights: (DVector<f64>, DVector<f64>),
    /// The last fit (its buffers reused from sample to sample).
    out: Derivatives,
    /// A sample buffer the window gave up, for the next sample pushed.
    spare: Option<Vec<f64>>,
}

/// The fit at one sample: its stamp and values, and the first and second derivatives
/// (per second, per second²).
#[derive(Debug, Clone, PartialEq)]
pub struct Derivatives {
    /// The centre sample as recorded.
    pub sample: Stamped,
    /// First derivative of each value differentiated.
    pub first: Vec<f64>,
    /// Second derivative of each value differentiated.
    pub second: Vec<f64>,
}

impl SavitzkyGolay {
    /// A fit of `order` (≥ 2, for a second derivative) over `2·half + 1` samples
    /// (`2·half + 1 > order`).
    pub fn new(half: usize, order: usize) -> Option<Self> {
        (order >= 2 && 2 * half > order).then(|| SavitzkyGolay {
            half,
            order,
            window: VecDeque::with_capacity(2 * half + 1),
            columns: 0..usize::MAX,
            second: true,
            offsets: Vec::new(),
            weights: (DVector::zeros(0), DVector::zeros(0)),
            out: Derivatives {
                sample: Stamped {
                    t: 0,
                    v: Vec::new(),
                },
                first: Vec::new(),
                second: Vec::new(),
            },
            spare: None,
        })
    }

    /// Differentiates only the values `columns` of each sample (default: all); the
    /// derivatives are then indexed from the range's start. Without `second`, only the
    /// first derivative is computed.
    pub fn set_columns(&mut self, columns: std::ops::Range<usize>, second: bool) {
        self.columns = columns;
        self.second = second;
    }

    /// Takes the next sample (stamps increasing); gives the fit at the sample `half`
    /// places back once the window is full.
    pub fn push(&mut self, sample: Stamped) -> Option<&Derivatives> {
        if self.window.len() == 2 * self.half + 1
            && let Some(old) = self.window.pop_front()
        {
            self.spare = Some(old.v);
        }
        self.window.push_back(sample);
        if self.window.len() < 2 * self.half + 1 {
            return None;
        }
        self.fit();
        Some(&self.out)
    }

    /// A buffer for the next sample's values: one the window gave up, or a new one.
    pub fn take_spare(&mut self) -> Vec<f64> {
        let mut v = self.spare.take().unwrap_or_default();
        v.clear();
        v
    }

    fn fit(&mut self) {
        let t_centre = self.window[self.half].t;
        let same = self.offsets.len() == self.window.len()
            && self
                .window
                .iter()
                .zip(&self.offsets)
                .all(|(s, o)| s.t - t_centre == *o);
        if !same {
            self.offsets.clear();
            self.offsets
                .extend(self.window.iter().map(|s| s.t - t_centre));
            self.weights = self.derivative_weights();
        }
        let (w1, w2) = &self.weights;
        let centre = &self.window[self.half];
        let columns = self.columns.start.min(centre.v.len())..self.columns.end.min(centre.v.len());
        let out = &mut self.out;
        out.first.clear();
        out.first.resize(columns.len(), 0.0);
        out.second.clear();
        for (i, s) in self.window.iter().enumerate() {
            let a = w1[i];
            for (d1, y) in out.first.iter_mut().zip(&s.v[columns.clone()]) {
                *d1 += a * y;
            }
        }
        if self.second {
            out.second.resize(columns.len(), 0.0);
            for (i, s) in self.window.iter().enumerate() {
                let b = w2[i];
                for (d2, y) in out.second.iter_mut().zip(&s.v[columns.clone()]) {
                    *d2 += b * y;
                }
            }
        }
        out.sample.t = centre.t;
        out.sample.v.clone_from(&centre.v);
    }

    /// The weights that give the fit's first and second derivatives at the centre.
    fn derivative_weights(&self) -> (DVector<f64>, DVector<f64>) {
        let centre = &self.window[self.half];
        let (n, p) = (self.window.len(), self.order + 1);
        // Times in seconds from the centre, scaled by the window's span for conditioning.
        let span = ((self.window[n - 1].t - self.window[0].t) as f64 * 1e-9).max(1e-12);
        let a = DMatrix::from_fn(n, p, |i, j| {
            (((self.window[i].t - centre.t) as f64 * 1e-9) / span).powi(j as i32)
        });
        // Rows 1 and 2 of (AᵀA)⁻¹Aᵀ are the weights of the coefficients c1, c2 of u and
        // u²; with u = τ/span, d/dτ = c1/span and d²/dτ² = 2 c2/span².
        let gram = a
            .tr_mul(&a)
            .cholesky()
            .expect("distinct stamps make AᵀA positive definite");
        let mut unit = DVector::zeros(p);
        let mut weights = |k: usize| {
            unit.fill(0.0);
            unit[k] = 1.0;
            &a * gram.solve(&unit)
        };
        (weights(1) / span, weights(2) * (2.0 / (span * span)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cubic is fitted exactly by an order-3 window, whatever the spacing.
    #[test]
    fn a_cubic_on_uneven_stamps_is_differentiated_exactly() {
        let f = |t: f64| 1.0 - 2.0 * t + 0.5 * t * t + 3.0 * t * t * t;
        let (d1, d2) = (|t: f64| -2.0 + t + 9.0 * t * t, |t: f64| 1.0 + 18.0 * t);
        let mut sg = SavitzkyGolay::new(3, 3).unwrap();
        let mut seen = 0;
        let mut t_ns = 0i64;
        for k in 0..20 {
            t_ns += 1_000_000 + (k % 3) * 400_000;
            let t = t_ns as f64 * 1e-9;
            if let Some(d) = sg.push(Stamped {
                t: t_ns,
                v: vec![f(t)],
            }) {
                let tc = d.sample.t as f64 * 1e-9;
                assert!(
                    (d.first[0] - d1(tc)).abs() < 1e-6,
                    "{} vs {}",
                    d.first[0],
                    d1(tc)
                );
                assert!(
                    (d.second[0] - d2(tc)).abs() < 1e-4,
                    "{} vs {}",
                    d.second[0],
                    d2(tc)
                );
                seen += 1;
            }
        }
        assert_eq!(seen, 20 - 6);
    }

    /// The classical 5-point quadratic second-derivative weights (2, −1, −2, −1, 2)/7h².
    #[test]
    fn on_even_stamps_it_is_the_classical_filter() {
        let h = 0.01;
        let ys = [0.3, -1.0, 2.0, 0.5, 4.0];
        let mut sg = SavitzkyGolay::new(2, 2).unwrap();
        let mut out = None;
        for (k, y) in ys.iter().enumerate() {
            out = sg.push(Stamped {
                t: k as i64 * 10_000_000,
                v: vec![*y],
            });
        }
        let d = out.unwrap();
        let classical = (2.0 * ys[0] - ys[1] - 2.0 * ys[2] - ys[3] + 2.0 * ys[4]) / (7.0 * h * h);
        assert!((d.second[0] - classical).abs() < 1e-8 * classical.abs());
        let slope = (-2.0 * ys[0] - ys[1] + ys[3] + 2.0 * ys[4]) / (10.0 * h);
        assert!((d.first[0] - slope).abs() < 1e-9 * slope.abs().max(1.0));
    }
}
