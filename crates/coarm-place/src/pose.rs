//! A base pose as `place` searches it: x, y and yaw free, the height and the tilt kept.

use nalgebra::{Isometry3, Translation3, UnitQuaternion};

/// Where an arm's base (its URDF root) stands: position (m) and Rz(yaw)·Ry(pitch)·Rx(roll)
/// (rad), world axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BasePose {
    /// m.
    pub x: f64,
    /// m.
    pub y: f64,
    /// m: the floor or the mounting height, never searched.
    pub z: f64,
    /// rad, about world z.
    pub yaw: f64,
    /// rad, kept as the scene has it.
    pub roll: f64,
    /// rad, kept as the scene has it.
    pub pitch: f64,
}

impl BasePose {
    /// The pose of an isometry (its Euler angles, Rz·Ry·Rx).
    pub fn of(iso: &Isometry3<f64>) -> BasePose {
        let (roll, pitch, yaw) = iso.rotation.euler_angles();
        let t = iso.translation.vector;
        BasePose {
            x: t.x,
            y: t.y,
            z: t.z,
            yaw,
            roll,
            pitch,
        }
    }

    /// The isometry it is.
    pub fn isometry(&self) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::new(self.x, self.y, self.z),
            UnitQuaternion::from_euler_angles(self.roll, self.pitch, self.yaw),
        )
    }

    /// The same pose moved by (dx, dy) and turned by dyaw (yaw kept in (−π, π]).
    pub fn moved(&self, dx: f64, dy: f64, dyaw: f64) -> BasePose {
        BasePose {
            x: self.x + dx,
            y: self.y + dy,
            yaw: wrap(self.yaw + dyaw),
            ..*self
        }
    }

    /// Rounded as the scene file writes it: 0.1 mm and 0.01°.
    pub fn rounded(&self) -> BasePose {
        let mm = |v: f64| (v * 1e4).round() / 1e4;
        let centideg = |a: f64| (a.to_degrees() * 100.0).round().to_radians() / 100.0;
        BasePose {
            x: mm(self.x),
            y: mm(self.y),
            z: mm(self.z),
            yaw: centideg(self.yaw),
            roll: centideg(self.roll),
            pitch: centideg(self.pitch),
        }
    }

    /// Horizontal distance to another pose (m) and the yaw between them (rad, ≥ 0).
    pub fn distance(&self, other: &BasePose) -> (f64, f64) {
        (
            (self.x - other.x).hypot(self.y - other.y),
            wrap(self.yaw - other.yaw).abs(),
        )
    }
}

/// An angle in (−π, π].
pub fn wrap(a: f64) -> f64 {
    let t = a.rem_euclid(std::f64::consts::TAU);
    if t > std::f64::consts::PI {
        t - std::f64::consts::TAU
    } else {
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pose_survives_the_round_trip_through_its_isometry() {
        let p = BasePose {
            x: 0.3,
            y: -1.2,
            z: -0.22,
            yaw: 2.5,
            roll: 0.1,
            pitch: -0.2,
        };
        let q = BasePose::of(&p.isometry());
        for (a, b) in [
            (p.x, q.x),
            (p.y, q.y),
            (p.z, q.z),
            (p.yaw, q.yaw),
            (p.roll, q.roll),
            (p.pitch, q.pitch),
        ] {
            assert!((a - b).abs() < 1e-12, "{a} vs {b}");
        }
    }

    #[test]
    fn yaw_wraps_into_one_turn() {
        let p = BasePose::of(&Isometry3::identity()).moved(0.0, 0.0, 3.0 * std::f64::consts::PI);
        assert!((p.yaw - std::f64::consts::PI).abs() < 1e-12);
        assert!((wrap(-std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
    }
}
