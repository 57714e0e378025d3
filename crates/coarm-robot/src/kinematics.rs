//! Forward kinematics, frame Jacobians, frame velocities and bias accelerations.
//!
//! Everything is computed in world axes. Body b ≥ 1 moves with q[b − 1]; its origin lies on
//! its joint axis (the URDF child link frame is the joint frame).

use nalgebra::{Matrix3, Matrix6xX, Vector3, Vector6};

use crate::checks::check_len;
use crate::data::{Data, Kin};
use crate::error::RobotError;
use crate::model::{FrameId, Model, Motion, Placement, PrincipalAxis};

impl Model {
    /// World poses of all bodies and world joint axes (q unchecked); skipped if `kin` already
    /// holds them for this q (bitwise the same inputs give bitwise the same poses).
    pub(crate) fn fk_bodies(&self, kin: &mut Kin, q: &[f64]) {
        if kin.valid && kin.q.as_slice() == q {
            return;
        }
        match &self.coupling {
            None => self.place_bodies(kin, q),
            Some(c) => {
                // Taken out and put back: no allocation.
                let mut q_body = std::mem::take(&mut kin.q_body);
                c.expand_positions(q, &mut q_body);
                self.place_bodies(kin, &q_body);
                kin.q_body = q_body;
            }
        }
        kin.q.copy_from_slice(q);
        kin.valid = true;
    }

    /// World poses of all bodies and world joint axes for body coordinates `q` (one per moving body).
    #[inline(always)]
    fn place_bodies(&self, kin: &mut Kin, q: &[f64]) {
        kin.rot[0] = self.base_rot;
        kin.pos[0] = self.base_pos;
        for (b, (body, &qi)) in self.bodies.iter().skip(1).zip(q).enumerate() {
            let b = b + 1;
            let rp = kin.rot[body.parent];
            let pj = kin.pos[body.parent] + rp * body.pf;
            match (body.motion, body.principal) {
                // About ±e_k: turn the other two columns of rp·rf; the axis is column k.
                (Motion::Revolute, Some(PrincipalAxis { index: k, sign })) => {
                    let (s, c) = qi.sin_cos();
                    let m = rp * body.rf;
                    let s = s * sign;
                    let (c0, c1, c2) = (m.column(0), m.column(1), m.column(2));
                    let (rot, z) = match k {
                        0 => (
                            Matrix3::from_columns(&[
                                c0.into_owned(),
                                c1 * c + c2 * s,
                                c2 * c - c1 * s,
                            ]),
                            c0 * sign,
                        ),
                        1 => (
                            Matrix3::from_columns(&[
                                c0 * c - c2 * s,
                                c1.into_owned(),
                                c2 * c + c0 * s,
                            ]),
                            c1 * sign,
                        ),
                        _ => (
                            Matrix3::from_columns(&[
                                c0 * c + c1 * s,
                                c1 * c - c0 * s,
                                c2.into_owned(),
                            ]),
                            c2 * sign,
                        ),
                    };
                    kin.rot[b] = rot;
                    kin.axis[b] = z;
                    kin.pos[b] = pj;
                }
                (Motion::Revolute, None) => {
                    let (s, c) = qi.sin_cos();
                    kin.rot[b] = rp * (body.rf + body.rf_k * s + body.rf_k2 * (1.0 - c));
                    kin.axis[b] = rp * body.axis_pb;
                    kin.pos[b] = pj;
                }
                (Motion::Prismatic, _) => {
                    let z = rp * body.axis_pb;
                    kin.rot[b] = rp * body.rf;
                    kin.axis[b] = z;
                    kin.pos[b] = pj + z * qi;
                }
                (Motion::Base, _) => {}
            }
        }
    }

    /// World rotation and origin of frame `f` from the current body poses.
    #[inline]
    pub(crate) fn frame_world(&self, kin: &Kin, f: usize) -> (Matrix3<f64>, Vector3<f64>) {
        kin.place(&self.frames[f].placement)
    }

    /// Jacobian of frame `f` from the current body poses into `out` (6 × dof).
    pub(crate) fn jacobian_into(&self, kin: &Kin, f: usize, out: &mut Matrix6xX<f64>) {
        out.fill(0.0);
        let fr = &self.frames[f].placement;
        let o = kin.point(fr.body, &fr.pos);
        let cols = out.as_mut_slice();
        match &self.coupling {
            None => {
                for &j in &self.support[fr.body] {
                    let col = self.body_column(kin, j, &o);
                    cols[6 * (j - 1)..6 * j].copy_from_slice(&col);
                }
            }
            // J G: a mimic body's column adds k times into the column of the joint it follows.
            Some(c) => {
                for &j in &self.support[fr.body] {
                    let col = self.body_column(kin, j, &o);
                    let (k, m) = (c.coord[j - 1], c.mult[j - 1]);
                    for (dst, src) in cols[6 * k..6 * k + 6].iter_mut().zip(col) {
                        *dst += m * src;
                    }
                }
            }
        }
    }

    /// Jacobian column of body `j`'s joint for the point `o`: (z × (o − p), z) revolute, (z, 0) prismatic.
    #[inline(always)]
    fn body_column(&self, kin: &Kin, j: usize, o: &Vector3<f64>) -> [f64; 6] {
        let z = kin.axis[j];
        match self.bodies[j].motion {
            Motion::Revolute => {
                let v = z.cross(&(o - kin.pos[j]));
                [v.x, v.y, v.z, z.x, z.y, z.z]
            }
            Motion::Prismatic => [z.x, z.y, z.z, 0.0, 0.0, 0.0],
            Motion::Base => [0.0; 6],
        }
    }

    /// Rate of body `b`'s joint from the independent rates `qd`.
    #[inline]
    pub(crate) fn body_rate(&self, qd: &[f64], b: usize) -> f64 {
        match &self.coupling {
            None => qd[b - 1],
            Some(c) => c.rate(qd, b - 1),
        }
    }

    /// Places every body and frame for `q` (world axes, base placement included); read them with [`Data::frame_pose`].
    ///
    /// ```
    /// use coarm_robot::Model;
    /// use coarm_robot::nalgebra::Vector3;
    ///
    /// // A planar arm: links of 0.4 m and 0.3 m, both joints about z.
    /// let arm = Model::from_urdf_str(
    ///     r#"<robot name="planar">
    ///       <link name="base"/><link name="upper"/><link name="fore"/><link name="hand"/>
    ///       <joint name="shoulder" type="continuous">
    ///         <parent link="base"/><child link="upper"/><axis xyz="0 0 1"/>
    ///       </joint>
    ///       <joint name="elbow" type="continuous">
    ///         <origin xyz="0.4 0 0"/>
    ///         <parent link="upper"/><child link="fore"/><axis xyz="0 0 1"/>
    ///       </joint>
    ///       <joint name="flange" type="fixed">
    ///         <origin xyz="0.3 0 0"/><parent link="fore"/><child link="hand"/>
    ///       </joint>
    ///     </robot>"#,
    /// )?;
    /// let hand = arm.frame("hand").expect("hand link");
    /// let mut data = arm.new_data();
    /// let (q1, q2) = (0.7, -1.2);
    /// arm.forward_kinematics(&mut data, &[q1, q2])?;
    /// let pose = data.frame_pose(hand)?;
    /// // The textbook planar two-link FK.
    /// let x = 0.4 * q1.cos() + 0.3 * (q1 + q2).cos();
    /// let y = 0.4 * q1.sin() + 0.3 * (q1 + q2).sin();
    /// assert!((pose.translation.vector - Vector3::new(x, y, 0.0)).norm() < 1e-12);
    /// assert!((pose.rotation.angle() - (q1 + q2).abs()).abs() < 1e-12);
    /// # Ok::<(), coarm_robot::RobotError>(())
    /// ```
    pub fn forward_kinematics(&self, data: &mut Data, q: &[f64]) -> Result<(), RobotError> {
        self.check_q(data, q)?;
        self.fk_bodies(&mut data.kin, q);
        Ok(())
    }

    /// Geometric Jacobian of `frame` into `out` (6 × dof): rows vx vy vz ωx ωy ωz of the frame origin, world axes.
    ///
    /// Column j is (z_j × (o − p_j), z_j) for a revolute joint and (z_j, 0) for a prismatic
    /// one, z_j its world axis and p_j a point on it, o the frame origin.
    ///
    /// ```
    /// use std::path::Path;
    /// use coarm_robot::{Model, rotation_log};
    /// use coarm_robot::nalgebra::{Matrix6xX, Vector6};
    ///
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/puma560.urdf");
    /// let puma = Model::from_urdf_file(Path::new(path))?;
    /// let tool = puma.frame("tool").expect("tool link");
    /// let mut data = puma.new_data();
    /// let q = [0.3, -0.4, -0.8, 0.2, -0.6, 1.1];
    /// let mut jac = Matrix6xX::zeros(puma.dof());
    /// puma.frame_jacobian(&mut data, &q, tool, &mut jac)?;
    ///
    /// // Each column against central differences of the tool pose.
    /// let h = 1e-6;
    /// for j in 0..puma.dof() {
    ///     let mut pose_at = |dq: f64| {
    ///         let mut qj = q;
    ///         qj[j] += dq;
    ///         puma.forward_kinematics(&mut data, &qj)?;
    ///         data.frame_pose(tool)
    ///     };
    ///     let (plus, minus) = (pose_at(h)?, pose_at(-h)?);
    ///     let dp = (plus.translation.vector - minus.translation.vector) / (2.0 * h);
    ///     let turn = plus.rotation.to_rotation_matrix() * minus.rotation.to_rotation_matrix().inverse();
    ///     let dr = rotation_log(turn.matrix()) / (2.0 * h);
    ///     let fd = Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z);
    ///     assert!((jac.column(j) - fd).norm() < 1e-8, "column {j}");
    /// }
    /// # Ok::<(), coarm_robot::RobotError>(())
    /// ```
    pub fn frame_jacobian(
        &self,
        data: &mut Data,
        q: &[f64],
        frame: FrameId,
        out: &mut Matrix6xX<f64>,
    ) -> Result<(), RobotError> {
        self.check_q(data, q)?;
        self.fk_bodies(&mut data.kin, q);
        self.placed_frame_jacobian(data, frame, out)
    }

    /// [`Model::frame_jacobian`] at the q of the last call that took a q (as
    /// [`Data::frame_pose`] reads it): for a pipeline whose IK has just placed the bodies,
    /// without checking q and its kinematics again.
    ///
    /// ```
    /// use std::path::Path;
    /// use coarm_robot::{Model, RobotError};
    /// use coarm_robot::nalgebra::Matrix6xX;
    ///
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/puma560.urdf");
    /// let puma = Model::from_urdf_file(Path::new(path))?;
    /// let tool = puma.frame("tool").expect("tool link");
    /// let mut data = puma.new_data();
    /// let q = [0.3, -0.4, -0.8, 0.2, -0.6, 1.1];
    /// let (mut placed, mut fresh) = (Matrix6xX::zeros(6), Matrix6xX::zeros(6));
    /// puma.forward_kinematics(&mut data, &q)?;
    /// puma.placed_frame_jacobian(&data, tool, &mut placed)?;
    /// puma.frame_jacobian(&mut puma.new_data(), &q, tool, &mut fresh)?;
    /// assert_eq!(placed, fresh);
    /// // Another model's kinematics are refused.
    /// let other = Model::from_urdf_file(Path::new(path))?;
    /// let refused = other.placed_frame_jacobian(&data, tool, &mut placed);
    /// assert!(matches!(refused, Err(RobotError::DataMismatch)));
    /// # Ok::<(), RobotError>(())
    /// ```
    pub fn placed_frame_jacobian(
        &self,
        data: &Data,
        frame: FrameId,
        out: &mut Matrix6xX<f64>,
    ) -> Result<(), RobotError> {
        self.check_data(data)?;
        let f = self.frame_index(frame)?;
        if out.ncols() != self.dof() {
            return Err(RobotError::Dimension {
                what: "jacobian columns",
                expected: self.dof(),
                found: out.ncols(),
            });
        }
        self.jacobian_into(&data.kin, f, out);
        Ok(())
    }

    /// The checked arguments of a query at (q, q̇) about `frame`: the body poses at q and the
    /// frame's placement.
    fn kinematics_for_rates<'d>(
        &self,
        data: &'d mut Data,
        q: &[f64],
        qd: &[f64],
        frame: FrameId,
    ) -> Result<(&'d Kin, &Placement), RobotError> {
        self.check_q(data, q)?;
        check_len("qd", qd, self.dof())?;
        let f = self.frame_index(frame)?;
        self.fk_bodies(&mut data.kin, q);
        Ok((&data.kin, &self.frames[f].placement))
    }

    /// Twist of `frame`: (velocity of its origin, angular velocity), world axes; equals J q̇.
    pub fn frame_velocity(
        &self,
        data: &mut Data,
        q: &[f64],
        qd: &[f64],
        frame: FrameId,
    ) -> Result<Vector6<f64>, RobotError> {
        let (kin, fr) = self.kinematics_for_rates(data, q, qd, frame)?;
        let (mut v, mut w) = (Vector3::zeros(), Vector3::zeros());
        let mut p_prev = kin.pos[0];
        for &j in &self.support[fr.body] {
            let p = kin.pos[j];
            v += w.cross(&(p - p_prev));
            let zq = kin.axis[j] * self.body_rate(qd, j);
            match self.bodies[j].motion {
                Motion::Revolute => w += zq,
                Motion::Prismatic => v += zq,
                Motion::Base => {}
            }
            p_prev = p;
        }
        v += w.cross(&(kin.point(fr.body, &fr.pos) - p_prev));
        Ok(Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z))
    }

    /// Bias acceleration J̇q̇ of a frame from its Jacobian `jac` at q (as
    /// [`Model::frame_jacobian`] gives it) and `qd`: [`Model::frame_bias_acceleration`]
    /// without another pass over the bodies: (acceleration of the frame origin o, angular
    /// acceleration) at q̈ = 0, world axes, linear rows first as in J. `None` for a model
    /// with mimic joints (its columns then sum several bodies') or a `qd` of another
    /// length.
    ///
    /// Column i = (J_v,i, J_ω,i) of joint i (axis z_i through p_i) moves with the body before it, which turns at
    /// ω_{i−1} = Σ_{k<i} J_ω,k q̇_k; the frame origin moves against joint i's axis at
    /// V_i + ω_{i−1} × (o − p_i), with V_i = Σ_{k≥i} J_v,k q̇_k. Differentiating
    /// (z_i × (o − p_i), z_i) with ż_i = ω_{i−1} × z_i, by Jacobi's identity,
    /// J̇_i = (ω_{i−1} × J_v,i + J_ω,i × V_i, ω_{i−1} × J_ω,i); a prismatic column (z_i, 0)
    /// gives (ω_{i−1} × z_i, 0), the same formula. Bodies are numbered parents first, so
    /// the columns come in the chain's order and those off the frame's chain are zero.
    ///
    /// Summed with a_i = J_ω,i q̇_i, b_i = J_v,i q̇_i and ω_i = ω_{i−1} + a_i: the terms
    /// a_i × V_i = Σ_{k≥i} a_i × b_k regroup by k into ω_k × b_k, so
    /// J̇q̇ = (Σ_i (ω_{i−1} + ω_i) × b_i, Σ_i ω_{i−1} × a_i), one pass and two cross
    /// products per column.
    pub fn bias_from_jacobian(&self, jac: &Matrix6xX<f64>, qd: &[f64]) -> Option<Vector6<f64>> {
        if self.coupling.is_some() || qd.len() != jac.ncols() {
            return None;
        }
        let (mut w, mut lin, mut ang) = (Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
        for (c, &x) in jac.as_slice().chunks_exact(6).zip(qd) {
            let b = Vector3::new(c[0], c[1], c[2]) * x;
            let a = Vector3::new(c[3], c[4], c[5]) * x;
            // Here w = ω_{i−1}.
            let next = w + a;
            lin += (w + next).cross(&b);
            ang += w.cross(&a);
            w = next;
        }
        Some(Vector6::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z))
    }

    /// Bias acceleration J̇q̇ of `frame`: (acceleration of its origin, angular acceleration) at q̈ = 0, world axes.
    ///
    /// The linear part is the classical acceleration of the origin, so a_origin = J q̈ + J̇q̇ exactly.
    pub fn frame_bias_acceleration(
        &self,
        data: &mut Data,
        q: &[f64],
        qd: &[f64],
        frame: FrameId,
    ) -> Result<Vector6<f64>, RobotError> {
        let (kin, fr) = self.kinematics_for_rates(data, q, qd, frame)?;
        let (mut w, mut al, mut a) = (Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
        let mut p_prev = kin.pos[0];
        for &j in &self.support[fr.body] {
            let p = kin.pos[j];
            let r = p - p_prev;
            a += al.cross(&r) + w.cross(&w.cross(&r));
            let zq = kin.axis[j] * self.body_rate(qd, j);
            match self.bodies[j].motion {
                Motion::Revolute => {
                    al += w.cross(&zq);
                    w += zq;
                }
                Motion::Prismatic => a += w.cross(&zq) * 2.0,
                Motion::Base => {}
            }
            p_prev = p;
        }
        let r = kin.point(fr.body, &fr.pos) - p_prev;
        a += al.cross(&r) + w.cross(&w.cross(&r));
        Ok(Vector6::new(a.x, a.y, a.z, al.x, al.y, al.z))
    }
}
