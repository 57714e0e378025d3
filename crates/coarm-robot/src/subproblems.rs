//! The Paden–Kahan subproblems: joint angles that rotate one point onto another about
//! one or two axes, or to a given distance from a point.
//!
//! Statements and solutions follow Murray, Li & Sastry, *A Mathematical Introduction to
//! Robotic Manipulation* (1994), §3.2.2. Axes are unit vectors; points are given relative
//! to a point on the axis (for two axes, to their intersection). Each returns `None`
//! where the angle is undefined (a point on its axis) or no solution exists.

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};

/// `v` less its component along the unit `axis`.
#[inline]
fn perpendicular(axis: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    v - axis * axis.dot(v)
}

/// Below this length (m or unit vector) a projection is taken as a point on the axis.
const ON_AXIS: f64 = 1e-9;

/// The rotation by `angle` about the unit `axis`.
#[inline]
pub(crate) fn rotation(axis: &Vector3<f64>, angle: f64) -> Matrix3<f64> {
    Rotation3::from_axis_angle(&Unit::new_unchecked(*axis), angle).into_inner()
}

/// Subproblem 1: the angle θ with R(axis, θ) u = v, for u and v of equal components
/// along and across the axis (Murray, Li & Sastry, §3.2.2, subproblem 1).
#[inline]
pub(crate) fn rotate_onto(axis: &Vector3<f64>, u: &Vector3<f64>, v: &Vector3<f64>) -> Option<f64> {
    let (u, v) = (perpendicular(axis, u), perpendicular(axis, v));
    if u.norm() < ON_AXIS || v.norm() < ON_AXIS {
        return None;
    }
    Some(axis.dot(&u.cross(&v)).atan2(u.dot(&v)))
}

/// Subproblem 2: the pairs (θ1, θ2) with R(ω1, θ1) R(ω2, θ2) u = v, for axes through one
/// point (u, v relative to it) that are not parallel: zero, one (given twice) or two
/// pairs (Murray, Li & Sastry, §3.2.2, subproblem 2).
///
/// The intermediate point z = R(ω2, θ2) u = R(ω1, −θ1) v keeps u's component along ω2
/// and v's along ω1: z = α ω1 + β ω2 ± γ ω1 × ω2 with |z| = |u|.
pub(crate) fn rotate_onto_about_two(
    w1: &Vector3<f64>,
    w2: &Vector3<f64>,
    u: &Vector3<f64>,
    v: &Vector3<f64>,
) -> Option<[(f64, f64); 2]> {
    let c = w1.dot(w2);
    let det = c * c - 1.0;
    let cross = w1.cross(w2);
    let n2 = cross.norm_squared();
    if n2 < ON_AXIS {
        return None;
    }
    let (u1, v1) = (w2.dot(u), w1.dot(v));
    let alpha = (c * u1 - v1) / det;
    let beta = (c * v1 - u1) / det;
    let gamma2 = (u.norm_squared() - alpha * alpha - beta * beta - 2.0 * alpha * beta * c) / n2;
    // A little below zero is rounding of a tangent case; more is no solution.
    if gamma2 < -1e-9 * (1.0 + u.norm_squared()) {
        return None;
    }
    let gamma = gamma2.max(0.0).sqrt();
    let base = w1 * alpha + w2 * beta;
    let mut pairs = [(0.0, 0.0); 2];
    for (pair, g) in pairs.iter_mut().zip([gamma, -gamma]) {
        let z = base + cross * g;
        *pair = (rotate_onto(w1, &z, v)?, rotate_onto(w2, u, &z)?);
    }
    Some(pairs)
}

/// Subproblem 3: the angles θ with |R(axis, θ) u − v| = δ (u, v relative to a point on
/// the axis): zero, one (given twice) or two (Murray, Li & Sastry, §3.2.2, subproblem 3).
pub(crate) fn rotate_to_distance(
    axis: &Vector3<f64>,
    u: &Vector3<f64>,
    v: &Vector3<f64>,
    delta: f64,
) -> Option<[f64; 2]> {
    let (up, vp) = (perpendicular(axis, u), perpendicular(axis, v));
    let (nu, nv) = (up.norm(), vp.norm());
    if nu < ON_AXIS || nv < ON_AXIS {
        return None;
    }
    let along = axis.dot(&(u - v));
    let delta2 = delta * delta - along * along;
    let theta0 = axis.dot(&up.cross(&vp)).atan2(up.dot(&vp));
    let cos = (nu * nu + nv * nv - delta2) / (2.0 * nu * nv);
    if cos.abs() > 1.0 + 1e-9 {
        return None;
    }
    let turn = cos.clamp(-1.0, 1.0).acos();
    Some([theta0 - turn, theta0 + turn])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit(x: f64, y: f64, z: f64) -> Vector3<f64> {
        Vector3::new(x, y, z).normalize()
    }

    #[test]
    fn subproblem_1_recovers_a_known_rotation() {
        let axis = unit(0.3, -0.5, 0.8);
        let u = Vector3::new(0.4, 0.1, -0.7);
        for angle in [-3.0, -1.2, 0.0, 0.4, 2.9] {
            let v = rotation(&axis, angle) * u;
            let theta = rotate_onto(&axis, &u, &v).unwrap();
            assert!((rotation(&axis, theta) * u - v).norm() < 1e-14);
            assert!((theta - angle).abs() < 1e-12);
        }
        assert!(rotate_onto(&axis, &(axis * 2.0), &u).is_none());
    }

    #[test]
    fn subproblem_2_finds_both_pairs_and_each_maps_u_onto_v() {
        let (w1, w2) = (unit(0.0, 0.0, 1.0), unit(0.2, 1.0, 0.1));
        let u = Vector3::new(0.3, -0.2, 0.5);
        let (a1, a2) = (0.7, -1.1);
        let v = rotation(&w1, a1) * rotation(&w2, a2) * u;
        let pairs = rotate_onto_about_two(&w1, &w2, &u, &v).unwrap();
        for (t1, t2) in pairs {
            assert!((rotation(&w1, t1) * rotation(&w2, t2) * u - v).norm() < 1e-13);
        }
        let known = pairs
            .iter()
            .any(|&(t1, t2)| (t1 - a1).abs() < 1e-12 && (t2 - a2).abs() < 1e-12);
        assert!(known, "{pairs:?}");
        // A v of another length is out of reach.
        assert!(rotate_onto_about_two(&w1, &w2, &u, &(v * 1.5)).is_none());
    }

    #[test]
    fn subproblem_3_puts_the_point_at_the_distance() {
        let axis = unit(0.1, 0.2, 1.0);
        let (u, v) = (Vector3::new(0.5, 0.0, 0.2), Vector3::new(-0.1, 0.6, -0.3));
        let target = rotation(&axis, 1.3) * u;
        let delta = (target - v).norm();
        let angles = rotate_to_distance(&axis, &u, &v, delta).unwrap();
        for a in angles {
            assert!(((rotation(&axis, a) * u - v).norm() - delta).abs() < 1e-13);
        }
        let wrapped = |a: f64| (a - 1.3 + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU);
        assert!(
            angles
                .iter()
                .any(|&a| (wrapped(a) - std::f64::consts::PI).abs() < 1e-12)
        );
        assert!(rotate_to_distance(&axis, &u, &v, 10.0).is_none());
    }
}
