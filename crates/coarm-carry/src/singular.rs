//! The smallest singular value of a task Jacobian along a trajectory, computed only
//! where it can lower the running minimum and then by warm-started Rayleigh quotient
//! iteration, every result certified; the full symmetric eigensolver is the fallback.
//!
//! σ_min(J)² is the smallest eigenvalue λ₁ of the smaller Gram matrix G (J Jᵀ over the
//! task rows, or Jᵀ J). Two facts do the work (Golub & Van Loan, *Matrix Computations*,
//! 4th ed., §8.1 and §8.2.3):
//! * G − μI has a Cholesky factor iff μ < λ₁ (Sylvester's law of inertia): one 6 × 6
//!   factorisation tells whether a sample can be a new minimum at all;
//! * for a unit vector v with Rayleigh quotient ρ = vᵀGv, λ₁ ≤ ρ, and some eigenvalue lies
//!   within ‖Gv − ρv‖ of ρ; a Cholesky factor of G − (ρ − ‖Gv − ρv‖ − η)I proves that it
//!   is λ₁ (to η, a few units of rounding of trace G).
//!
//! Before either, σ_min(J) ≥ σ_min(J_ref) − ‖J − J_ref‖_F (Weyl, *ibid.* Cor. 8.6.2)
//! from the last Jacobian whose σ_min was computed rules most samples out with one
//! difference of matrices.

use crate::check::Peak;
use crate::task::{SquareLu, cholesky_factor, cholesky_substitute};
use nalgebra::{Matrix6, Matrix6xX, Vector6};

/// Relative plateau of the running minimum: a value must be below the minimum by more
/// than this to replace it (as [`Peak::keep_max`] does for maxima), so that rounding
/// noise along a plateau keeps the first time.
pub const PLATEAU: f64 = 1e-9;

/// Rayleigh quotient iterations tried before falling back to the eigensolver.
const MAX_ITERATIONS: usize = 8;

/// The masked Gram matrix of J packed in a 6 × 6 matrix (the padding's diagonal above
/// every eigenvalue of the block, so it never holds the minimum), and the block's size.
fn gram(jac: &Matrix6xX<f64>, mask: &[bool; 6]) -> (Matrix6<f64>, usize) {
    let mut rows = [0; 6];
    let mut k = 0;
    for r in (0..6).filter(|&r| mask[r]) {
        rows[k] = r;
        k += 1;
    }
    let n = jac.ncols();
    let size = k.min(n);
    if k == 6 && n >= 6 {
        // Every row: J Jᵀ as a sum of the columns' outer products (no allocation), its
        // lower triangle accumulated and mirrored.
        let mut g = [[0.0; 6]; 6];
        for c in jac.as_slice().chunks_exact(6) {
            for (i, row) in g.iter_mut().enumerate() {
                for (j, x) in row.iter_mut().enumerate().take(i + 1) {
                    *x += c[i] * c[j];
                }
            }
        }
        return (Matrix6::from_fn(|i, j| g[i.max(j)][i.min(j)]), 6);
    }
    let mut g = Matrix6::zeros();
    for i in 0..size {
        for j in 0..=i {
            let x = if k <= n {
                jac.row(rows[i]).dot(&jac.row(rows[j]))
            } else {
                rows[..k].iter().map(|&r| jac[(r, i)] * jac[(r, j)]).sum()
            };
            g[(i, j)] = x;
            g[(j, i)] = x;
        }
    }
    let top = g.trace() + 1.0;
    for i in size..6 {
        g[(i, i)] = top;
    }
    (g, size)
}

/// G − μI as rows.
fn shifted(g: &Matrix6<f64>, mu: f64) -> [[f64; 6]; 6] {
    std::array::from_fn(|i| std::array::from_fn(|j| g[(i, j)] - if i == j { mu } else { 0.0 }))
}

/// Whether G − μI is positive definite (has a Cholesky factor).
fn above(g: &Matrix6<f64>, mu: f64) -> bool {
    cholesky_factor::<6>(&shifted(g, mu)).is_some()
}

/// A few units of rounding of a factorisation of G: the margin of the certificates.
fn rounding(g: &Matrix6<f64>) -> f64 {
    64.0 * f64::EPSILON * g.trace().abs()
}

/// λ₁ of G by the symmetric eigensolver, with its eigenvector.
fn eigen_smallest(g: &Matrix6<f64>) -> (f64, Vector6<f64>) {
    let eigen = g.symmetric_eigen();
    let k = eigen.eigenvalues.imin();
    (
        eigen.eigenvalues[k],
        eigen.eigenvectors.column(k).into_owned(),
    )
}

/// λ₁ of G by Rayleigh quotient iteration from `v`, when it converges and is certified
/// to be the smallest eigenvalue; the converged vector is left in `v`.
fn rayleigh_smallest(g: &Matrix6<f64>, v: &mut Vector6<f64>) -> Option<f64> {
    let norm = v.norm();
    if !(norm > 0.0 && norm.is_finite()) {
        return None;
    }
    *v /= norm;
    let eta = rounding(g);
    let mut rho = v.dot(&(g * *v));
    // Inverse iteration at μ = ρ − ‖Gv − ρv‖ − η: where G − μI has a Cholesky factor,
    // μ < λ₁, so the iteration converges to λ₁'s vector, by the ratio (λ₁ − μ)/(λ₂ − μ)
    // per step with the one factor (a warm start makes it small). Else, or if it stalls,
    // Rayleigh quotient iteration below.
    let residual = (g * *v - *v * rho).norm();
    if residual <= eta {
        return above(g, rho - residual - eta).then_some(rho);
    }
    if let Some((l, inv)) = cholesky_factor::<6>(&shifted(g, rho - residual - eta)) {
        let mut w = *v;
        for _ in 0..MAX_ITERATIONS {
            let y = cholesky_substitute::<6>(&l, &inv, &w.into());
            let ny = y.norm();
            if !(ny > 0.0 && ny.is_finite()) {
                break;
            }
            w = y / ny;
            let rho_w = w.dot(&(g * w));
            let residual = (g * w - w * rho_w).norm();
            if residual <= eta {
                if above(g, rho_w - residual - eta) {
                    *v = w;
                    return Some(rho_w);
                }
                break;
            }
        }
    }
    for _ in 0..MAX_ITERATIONS {
        let residual = (g * *v - *v * rho).norm();
        if residual <= eta {
            return above(g, rho - residual - eta).then_some(rho);
        }
        // (G − ρI) y = v; an exactly singular shift means ρ is an eigenvalue already.
        let Some(lu) = SquareLu::new(&(g - Matrix6::identity() * rho), 6) else {
            return above(g, rho - residual - eta).then_some(rho);
        };
        let mut y = [0.0; 6];
        lu.solve(v, &mut y);
        let y = Vector6::from(y);
        let ny = y.norm();
        if !(ny > 0.0 && ny.is_finite()) {
            return above(g, rho - residual - eta).then_some(rho);
        }
        *v = y / ny;
        rho = v.dot(&(g * *v));
    }
    let residual = (g * *v - *v * rho).norm();
    (residual <= 1e3 * eta && above(g, rho - residual - eta)).then_some(rho)
}

/// The smallest eigenvalue of G: Rayleigh quotient iteration from `warm` (updated), or
/// the eigensolver when that does not certify.
fn smallest_eigenvalue(g: &Matrix6<f64>, warm: &mut Vector6<f64>) -> f64 {
    if let Some(rho) = rayleigh_smallest(g, warm) {
        return rho;
    }
    let (lambda, v) = eigen_smallest(g);
    *warm = v;
    lambda
}

/// A Jacobian whose σ_min is known to be at least `floor`: by Weyl's inequality for
/// singular values (Golub & Van Loan, Cor. 8.6.2), σ_min(J) ≥ floor − ‖J − J_ref‖₂ ≥
/// floor − ‖J − J_ref‖_F on the task rows, which rules a sample out with one
/// difference of matrices and no Gram matrix.
#[derive(Debug, Clone)]
struct Reference {
    jac: Matrix6xX<f64>,
    floor: f64,
    /// The start of the reference's own iterations (apart from the watch's, so that
    /// the values the watch reports are computed exactly as without a reference).
    warm: Vector6<f64>,
}

impl Reference {
    /// A lower bound of σ_min(`jac`) on the rows `mask`, from the reference.
    fn bound(&self, jac: &Matrix6xX<f64>, mask: &[bool; 6]) -> f64 {
        if self.jac.ncols() != jac.ncols() {
            return f64::NEG_INFINITY;
        }
        // Column by column (6 rows each, column-major), the rows off the task weighed 0.
        let weight = mask.map(|m| if m { 1.0 } else { 0.0 });
        let mut d2 = 0.0;
        let columns = jac.as_slice().chunks_exact(6);
        for (a, b) in columns.zip(self.jac.as_slice().chunks_exact(6)) {
            for r in 0..6 {
                let d = a[r] - b[r];
                d2 += weight[r] * d * d;
            }
        }
        // The norm raised by far more than its rounding.
        self.floor - d2.sqrt() * (1.0 + 1e-12) - 1e-14
    }

    /// Takes `jac`, with σ_min = `sigma` computed to a few units of rounding.
    fn set(&mut self, jac: &Matrix6xX<f64>, sigma: f64) {
        if self.jac.ncols() == jac.ncols() {
            self.jac.copy_from(jac);
        } else {
            self.jac = jac.clone();
        }
        self.floor = sigma * (1.0 - 1e-10) - 1e-14;
    }
}

/// The running minimum of σ_min(J) of one arm, with its time.
#[derive(Debug, Clone)]
pub struct SingularityWatch {
    /// The minimum so far (∞ and no time before the first sample).
    pub min: Peak,
    /// The eigenvector of the last computed λ₁: the next iteration's start.
    warm: Vector6<f64>,
    /// The last Jacobian whose σ_min was computed, when there is one.
    reference: Reference,
}

impl Default for SingularityWatch {
    fn default() -> Self {
        SingularityWatch {
            min: Peak {
                value: f64::INFINITY,
                t: f64::NAN,
            },
            warm: Vector6::zeros(),
            reference: Reference {
                jac: Matrix6xX::zeros(0),
                floor: f64::NEG_INFINITY,
                warm: Vector6::zeros(),
            },
        }
    }
}

impl SingularityWatch {
    /// Adds the task Jacobian (rows `mask`) at time `t`. The minimum moves only when
    /// σ_min is below it by more than [`PLATEAU`] (relative), as if σ_min had been computed
    /// at every sample; it is computed only where one Cholesky factorisation cannot
    /// rule that out. Returns whether the minimum moved.
    ///
    /// Before that, the last Jacobian whose σ_min was computed bounds this one's from
    /// below (Weyl's inequality, Golub & Van Loan, Cor. 8.6.2); while the bound stays
    /// above the minimum (by far more than rounding), the sample is ruled out without a
    /// Gram matrix. The bound is renewed, by its own iteration, when it no longer rules
    /// samples out.
    pub fn add(&mut self, jac: &Matrix6xX<f64>, mask: &[bool; 6], t: f64) -> bool {
        let bar = self.min.value * (1.0 - PLATEAU);
        if bar.is_finite() && self.reference.bound(jac, mask) > bar * (1.0 + 1e-12) {
            return false;
        }
        let (g, _) = gram(jac, mask);
        // σ ≥ bar for sure when G − bar²·I (raised by the rounding) is positive definite.
        if bar.is_finite() && above(&g, bar * bar + rounding(&g)) {
            let reference = &mut self.reference;
            let sigma = smallest_eigenvalue(&g, &mut reference.warm).max(0.0).sqrt();
            reference.set(jac, sigma);
            return false;
        }
        let sigma = smallest_eigenvalue(&g, &mut self.warm).max(0.0).sqrt();
        self.reference.set(jac, sigma);
        let lower = !(self.min.value.is_finite()) || sigma < bar;
        if lower {
            self.min = Peak { value: sigma, t };
        }
        lower
    }
}

/// σ_min of J on the task rows `mask` by the eigensolver alone, at one sample.
pub(crate) fn smallest_singular_value(jac: &Matrix6xX<f64>, mask: &[bool; 6]) -> f64 {
    let (g, _) = gram(jac, mask);
    eigen_smallest(&g).0.max(0.0).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::tests::with_singular_values;
    use nalgebra::DMatrix;

    /// σ_min by a full SVD of the masked rows: an independent computation.
    fn svd_min(jac: &Matrix6xX<f64>, mask: &[bool; 6]) -> f64 {
        let rows: Vec<usize> = (0..6).filter(|&r| mask[r]).collect();
        let a = DMatrix::from_fn(rows.len(), jac.ncols(), |i, j| jac[(rows[i], j)]);
        a.svd(false, false).singular_values.min()
    }

    #[test]
    fn rayleigh_iteration_finds_the_smallest_singular_value_from_any_start() {
        let cases: [(&[f64], [bool; 6]); 4] = [
            (&[3.0, 2.0, 0.25, 1.5, 0.9, 1.1], [true; 6]),
            (&[3.0, 0.07, 1.0, 2.0], [true; 6]),
            (&[1.0, 1.0, 1.0, 1.0, 1.0, 1e-4], [true; 6]),
            (
                &[2.0, 0.3, 1.0, 0.8],
                [true, true, true, false, false, true],
            ),
        ];
        for (k, (sigma, mask)) in cases.iter().enumerate() {
            let j = with_singular_values(sigma, 0.1 * k as f64);
            let expected = svd_min(&j, mask);
            let (g, _) = gram(&j, mask);
            // Starts: the worst (the largest eigenvalue's vector), a basis vector, zero, and
            // a warm one (the smallest's vector moved by 1e-3, as from the sample before:
            // inverse iteration at a certified shift takes it).
            let top = g.symmetric_eigen();
            let smallest = top.eigenvectors.column(top.eigenvalues.imin()).into_owned();
            let starts = [
                top.eigenvectors.column(top.eigenvalues.imax()).into_owned(),
                Vector6::x(),
                Vector6::zeros(),
                smallest + Vector6::new(1.0, -0.5, 0.3, 0.2, -0.7, 0.4) * 1e-3,
            ];
            for start in starts {
                let mut warm = start;
                let lambda = smallest_eigenvalue(&g, &mut warm);
                let s = lambda.max(0.0).sqrt();
                assert!(
                    (s - expected).abs() <= 1e-12 * (1.0 + expected),
                    "case {k}: {s} vs SVD {expected}"
                );
            }
        }
    }

    #[test]
    fn samples_ruled_out_by_the_reference_leave_the_minimum_of_every_sample() {
        // A smooth path, finely sampled: σ_min falls, rises, falls lower, on masked rows
        // too; the minimum by SVD at every sample with the plateau rule is the oracle.
        for mask in [[true; 6], [true, true, true, false, false, true]] {
            let mut watch = SingularityWatch::default();
            let mut oracle = Peak {
                value: f64::INFINITY,
                t: f64::NAN,
            };
            let mut ruled_out = 0;
            for k in 0..2000 {
                let t = k as f64 * 1e-3;
                let s = 0.5 + 0.2 * (4.0 * t).cos() - 0.05 * t;
                let j = with_singular_values(&[2.0, 1.5, s, 1.0, 0.9 + 0.1 * t, 1.2], t);
                let sigma = svd_min(&j, &mask);
                if !oracle.value.is_finite() || sigma < oracle.value * (1.0 - PLATEAU) {
                    oracle = Peak { value: sigma, t };
                }
                let bar = watch.min.value * (1.0 - PLATEAU);
                ruled_out += usize::from(watch.reference.bound(&j, &mask) > bar * (1.0 + 1e-12));
                watch.add(&j, &mask, t);
            }
            assert!(
                ruled_out > 500,
                "the reference rules samples out ({ruled_out})"
            );
            assert!((watch.min.value - oracle.value).abs() <= 1e-12, "{mask:?}");
            assert_eq!(watch.min.t, oracle.t, "{mask:?}");
        }
    }

    #[test]
    fn the_watch_keeps_the_minimum_and_its_first_time() {
        // σ_min goes down to 0.2 at t = 3, stays there, and rises again.
        let path = [0.5, 0.4, 0.3, 0.2, 0.2, 0.2, 0.35, 0.6];
        let mut watch = SingularityWatch::default();
        for (t, s) in path.iter().enumerate() {
            let j = with_singular_values(&[2.0, 1.5, *s, 1.0, 0.9, 1.2], 0.3);
            let moved = watch.add(&j, &[true; 6], t as f64);
            assert_eq!(moved, t <= 3, "t = {t}");
        }
        assert!((watch.min.value - 0.2).abs() < 1e-12);
        assert_eq!(watch.min.t, 3.0);
    }
}
