//! Small rotation and inertia helpers shared by the model, its reader and the solvers.
//!
//! They are `#[inline]`: the kinematics, dynamics and IK loops call them and must not pay
//! for a call.

use nalgebra::{Isometry3, Matrix3, Quaternion, Translation3, UnitQuaternion, Vector3};

/// An isometry from a rotation matrix (orthonormal to rounding) and a translation.
///
/// The quaternion (w, x, y, z) is Shepperd's (*J. Guidance and Control* 1, 1978): the
/// component read off the diagonal is the largest of 4w² = 1 + tr R, 4x² = 1 + r₀₀ − r₁₁
/// − r₂₂ and their like (chosen as nalgebra's `from_rotation_matrix` chooses, so the sign
/// is its), and that component k times the quaternion, 4 q_k q, has the off-diagonal sums
/// and differences for its other entries. Normalising 4 q_k q takes one root and one
/// division, and takes up the matrix's drift from orthonormal (~1e-16 after products).
#[inline]
pub(crate) fn to_isometry(r: &Matrix3<f64>, p: &Vector3<f64>) -> Isometry3<f64> {
    let m = |i: usize, j: usize| r[(i, j)];
    let (m00, m11, m22) = (m(0, 0), m(1, 1), m(2, 2));
    let trace = m00 + m11 + m22;
    let scaled = if trace > 0.0 {
        Quaternion::new(
            1.0 + trace,
            m(2, 1) - m(1, 2),
            m(0, 2) - m(2, 0),
            m(1, 0) - m(0, 1),
        )
    } else if m00 > m11 && m00 > m22 {
        Quaternion::new(
            m(2, 1) - m(1, 2),
            1.0 + m00 - m11 - m22,
            m(0, 1) + m(1, 0),
            m(0, 2) + m(2, 0),
        )
    } else if m11 > m22 {
        Quaternion::new(
            m(0, 2) - m(2, 0),
            m(0, 1) + m(1, 0),
            1.0 - m00 + m11 - m22,
            m(1, 2) + m(2, 1),
        )
    } else {
        Quaternion::new(
            m(1, 0) - m(0, 1),
            m(0, 2) + m(2, 0),
            m(1, 2) + m(2, 1),
            1.0 - m00 - m11 + m22,
        )
    };
    Isometry3::from_parts(
        Translation3::from(*p),
        UnitQuaternion::new_unchecked(scaled * (1.0 / scaled.norm())),
    )
}

/// The cross-product matrix [v]×, so that [v]× u = v × u.
#[inline]
pub(crate) fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// Inertia of a point mass m at c about the origin: m (|c|² 1 − c cᵀ) (parallel-axis term).
#[inline]
pub(crate) fn point_inertia(m: f64, c: &Vector3<f64>) -> Matrix3<f64> {
    (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * m
}

/// Rotation vector (axis · angle, angle in [0, π]) of a rotation matrix: the log map.
#[inline]
pub fn rotation_log(r: &Matrix3<f64>) -> Vector3<f64> {
    let v = Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    ) * 0.5;
    let s = v.norm();
    let c = 0.5 * (r.trace() - 1.0);
    if s < 1e-5 && c > 0.5 {
        // θ = atan(s / c) < 1e-4, and atan x = x (1 − x²/3 + …): s / c stands for θ in
        // the factor below to a relative 1e-10 of its 1e-11 correction (no atan2 call).
        let t = s / c;
        return v * (1.0 + t * t / 6.0);
    }
    let theta = s.atan2(c);
    if theta < 1e-4 {
        // θ / sin θ = 1 + θ²/6 + O(θ⁴)
        return v * (1.0 + theta * theta / 6.0);
    }
    if c > -0.9 {
        return v * (theta / s);
    }
    // Near π, from the symmetric part: (R + Rᵀ)/2 − c·1 = (1 − c) a aᵀ.
    let b = (r + r.transpose()) * 0.5 - Matrix3::identity() * c;
    let k = (0..3)
        .max_by(|&i, &j| b[(i, i)].total_cmp(&b[(j, j)]))
        .unwrap_or(0);
    let mut a = b.column(k).into_owned();
    let n = a.norm();
    if n == 0.0 {
        return v * (theta / s.max(f64::MIN_POSITIVE));
    }
    a /= n;
    if a.dot(&v) < 0.0 {
        a = -a;
    }
    a * theta
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Rotation3, Unit};

    /// Its quaternion is unit, turns as the matrix does, and has nalgebra's sign, for
    /// rotations on every branch: small angles (w largest) and half turns about axes near
    /// x, y and z (that component largest), and matrices drifted from orthonormal by 1e-16.
    #[test]
    fn the_isometry_of_a_rotation_matrix_turns_as_it_does() {
        let p = Vector3::new(0.1, -0.2, 0.3);
        let mut cases = 0;
        for (axis, angles) in [
            (Vector3::new(0.3, -0.8, 0.5), [0.0, 1e-9, 0.4, 1.5]),
            (
                Vector3::new(1.0, 0.1, -0.05),
                [2.0, 3.0, 3.1, std::f64::consts::PI],
            ),
            (
                Vector3::new(0.05, -1.0, 0.1),
                [2.0, 3.0, 3.1, std::f64::consts::PI],
            ),
            (
                Vector3::new(-0.1, 0.02, 1.0),
                [2.0, 3.0, 3.1, std::f64::consts::PI],
            ),
        ] {
            for angle in angles {
                let rot = Rotation3::from_axis_angle(&Unit::new_normalize(axis), angle);
                for drift in [0.0, 1e-16] {
                    let r = rot.matrix() * (1.0 + drift);
                    let pose = to_isometry(&r, &p);
                    let q = pose.rotation;
                    assert!((q.norm() - 1.0).abs() < 1e-15, "{angle}");
                    let turned = q.to_rotation_matrix().into_inner();
                    assert!((turned - rot.matrix()).amax() < 1e-15, "{axis} {angle}");
                    let theirs = UnitQuaternion::from_rotation_matrix(&rot);
                    assert!((q.coords - theirs.coords).amax() < 1e-15, "{axis} {angle}");
                    assert_eq!(pose.translation.vector, p);
                    cases += 1;
                }
            }
        }
        assert_eq!(cases, 32);
    }

    /// Against nalgebra's axis–angle construction, across the small-angle shortcut
    /// (θ < 1e-5), the series branch (θ < 1e-4), the general formula and near π.
    #[test]
    fn the_log_map_inverts_an_axis_angle_rotation() {
        let axis = Unit::new_normalize(Vector3::new(0.3, -0.8, 0.5));
        for theta in [1e-12, 3e-9, 2e-6, 9.9e-6, 1.1e-5, 5e-5, 2e-4, 0.7, 2.5, 3.1] {
            let r = Rotation3::from_axis_angle(&axis, theta);
            let log = rotation_log(r.matrix());
            let expected = axis.into_inner() * theta;
            assert!(
                (log - expected).norm() <= 1e-14 * theta.max(1e-2),
                "θ = {theta}: {log} against {expected}"
            );
        }
    }
}
