//! Inverse dynamics (RNEA) with a wrench at a frame, gravity torques, the mass matrix
//! (CRBA), kinetic energy and centre of mass.
//!
//! Everything is computed in world axes, as in the kinematics. Body b ≥ 1 moves with q[b − 1].

use nalgebra::{DMatrix, DVector, Vector3, Vector6};

use crate::checks::check_len;
use crate::data::{Data, Dyn, Kin};
use crate::error::RobotError;
use crate::geometry::point_inertia;
use crate::model::{FrameId, Model, Motion};

impl Model {
    /// Inverse dynamics (recursive Newton–Euler): τ = ID(q, q̇, q̈) + Jᵀ w.
    ///
    /// `gravity` is the gravity acceleration in world axes, e.g. (0, 0, −9.81). `wrench` is
    /// the wrench (force, moment) the robot applies to its environment at a frame, moment about
    /// the frame origin, world axes. Returns the torques, also kept in [`Data::tau`].
    ///
    /// The recursion is Luh, Walker & Paul's (1980) in world axes, each body's Newton–Euler
    /// equations taken about its origin: an outward pass for velocities and accelerations
    /// (gravity enters as an upward acceleration of the base), an inward pass for wrenches.
    ///
    /// ```
    /// use std::path::Path;
    /// use coarm_robot::Model;
    /// use coarm_robot::nalgebra::{Matrix6xX, Vector3, Vector6};
    ///
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/puma560.urdf");
    /// let puma = Model::from_urdf_file(Path::new(path))?;
    /// let mut data = puma.new_data();
    /// let tool = puma.frame("tool").expect("tool link");
    /// let q = [0.3, -0.4, -0.8, 0.2, -0.6, 1.1];
    /// let rest = [0.0; 6];
    /// let g = Vector3::new(0.0, 0.0, -9.81);
    ///
    /// // At rest, τ holds the arm against gravity: the torques of the subtree centres of mass.
    /// let tau = puma.rnea(&mut data, &q, &rest, &rest, &g, None)?.clone();
    /// let hold = puma.gravity_torques(&mut data, &q, &g)?;
    /// assert!((&tau - hold).amax() < 1e-9 * hold.amax());
    ///
    /// // Without gravity, at rest, a wrench w at the tool costs exactly Jᵀ w.
    /// let w = Vector6::new(10.0, -5.0, 20.0, 1.0, 0.5, -2.0);
    /// let tau = puma.rnea(&mut data, &q, &rest, &rest, &Vector3::zeros(), Some((tool, &w)))?.clone();
    /// let mut jac = Matrix6xX::zeros(puma.dof());
    /// puma.frame_jacobian(&mut data, &q, tool, &mut jac)?;
    /// assert!((tau - jac.transpose() * w).amax() < 1e-9);
    /// # Ok::<(), coarm_robot::RobotError>(())
    /// ```
    pub fn rnea<'d>(
        &self,
        data: &'d mut Data,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        gravity: &Vector3<f64>,
        wrench: Option<(FrameId, &Vector6<f64>)>,
    ) -> Result<&'d DVector<f64>, RobotError> {
        self.check_q(data, q)?;
        check_len("qd", qd, self.dof())?;
        check_len("qdd", qdd, self.dof())?;
        let wrench = match wrench {
            Some((frame, w)) => Some((self.frame_index(frame)?, w)),
            None => None,
        };
        let Data {
            kin,
            dynamics: d,
            tau,
            body,
            ..
        } = data;
        self.fk_bodies(kin, q);
        // With mimic joints the passes run on body coordinates: rates G q̇, G q̈, torques
        // Gᵀ τ_body. One instance of each pass either way (they are inlined).
        let (qd, qdd) = match &self.coupling {
            None => (qd, qdd),
            Some(c) => {
                c.expand_rates(qd, &mut body.qd);
                c.expand_rates(qdd, &mut body.qdd);
                (body.qd.as_slice(), body.qdd.as_slice())
            }
        };
        self.rnea_outward(kin, d, qd, qdd, gravity);
        if let Some((f, w)) = wrench {
            self.add_frame_wrench(kin, d, f, w);
        }
        let out = match &self.coupling {
            None => tau.as_mut_slice(),
            Some(_) => body.tau.as_mut_slice(),
        };
        self.rnea_inward(kin, d, out);
        if let Some(c) = &self.coupling {
            c.project_forces(body.tau.as_slice(), tau.as_mut_slice());
        }
        Ok(&data.tau)
    }

    /// RNEA outward pass: each body's angular velocity, angular acceleration and origin
    /// acceleration, then the wrench about its origin that this motion takes.
    // Inlined: one step of `rnea`, split out for reading only.
    #[inline(always)]
    fn rnea_outward(
        &self,
        kin: &Kin,
        d: &mut Dyn,
        qd: &[f64],
        qdd: &[f64],
        gravity: &Vector3<f64>,
    ) {
        d.omega[0] = Vector3::zeros();
        d.alpha[0] = Vector3::zeros();
        // A fixed base accelerating upwards at −g stands in for gravity.
        d.acc[0] = -gravity;
        for b in 1..self.bodies.len() {
            let body = &self.bodies[b];
            let p = body.parent;
            let r = kin.pos[b] - kin.pos[p];
            let z = kin.axis[b];
            let (wp, alp) = (d.omega[p], d.alpha[p]);
            let mut a = d.acc[p] + alp.cross(&r) + wp.cross(&wp.cross(&r));
            let (qdi, qddi) = (qd[b - 1], qdd[b - 1]);
            let (w, al) = match body.motion {
                Motion::Prismatic => {
                    a += wp.cross(&z) * (2.0 * qdi) + z * qddi;
                    (wp, alp)
                }
                _ => (wp + z * qdi, alp + wp.cross(&z) * qdi + z * qddi),
            };
            d.omega[b] = w;
            d.alpha[b] = al;
            d.acc[b] = a;
            // Newton–Euler of the body about its origin, with h = m c and I_o about the origin.
            let rot = kin.rot[b];
            let h = rot * body.h;
            let iw = rot * (body.inertia_o * rot.tr_mul(&w));
            let ial = rot * (body.inertia_o * rot.tr_mul(&al));
            d.force[b] = a * body.mass + al.cross(&h) + w.cross(&w.cross(&h));
            d.moment[b] = ial + w.cross(&iw) + h.cross(&a);
        }
    }

    /// Adds the wrench `w` the robot applies at frame `f` to its body's wrench, moment
    /// moved from the frame origin to the body origin (nothing if the frame is on the base).
    // Inlined: one step of `rnea`, split out for reading only.
    #[inline(always)]
    fn add_frame_wrench(&self, kin: &Kin, d: &mut Dyn, f: usize, w: &Vector6<f64>) {
        let fr = &self.frames[f].placement;
        if fr.body > 0 {
            let o = kin.point(fr.body, &fr.pos);
            let force = w.fixed_rows::<3>(0).into_owned();
            let moment = w.fixed_rows::<3>(3).into_owned();
            d.force[fr.body] += force;
            d.moment[fr.body] += moment + (o - kin.pos[fr.body]).cross(&force);
        }
    }

    /// RNEA inward pass: each joint's torque (or force) from its body's wrench, which is
    /// then passed on to the parent body.
    // Inlined: one step of `rnea`, split out for reading only.
    #[inline(always)]
    fn rnea_inward(&self, kin: &Kin, d: &mut Dyn, tau: &mut [f64]) {
        for b in (1..self.bodies.len()).rev() {
            let body = &self.bodies[b];
            let z = kin.axis[b];
            tau[b - 1] = match body.motion {
                Motion::Prismatic => z.dot(&d.force[b]),
                _ => z.dot(&d.moment[b]),
            };
            let p = body.parent;
            if p > 0 {
                let f = d.force[b];
                let m = d.moment[b] + (kin.pos[b] - kin.pos[p]).cross(&f);
                d.force[p] += f;
                d.moment[p] += m;
            }
        }
    }

    /// Joint torques that hold the robot still against `gravity` (world axes): RNEA at q̇ = q̈ = 0.
    ///
    /// Computed from subtree masses and centres of mass; kept in [`Data::gravity_torques`].
    pub fn gravity_torques<'d>(
        &self,
        data: &'d mut Data,
        q: &[f64],
        gravity: &Vector3<f64>,
    ) -> Result<&'d DVector<f64>, RobotError> {
        self.check_q(data, q)?;
        let Data {
            kin,
            dynamics: d,
            tau_gravity,
            body: body_coords,
            ..
        } = data;
        self.fk_bodies(kin, q);
        let tau = match self.coupling {
            None => tau_gravity.as_mut_slice(),
            Some(_) => body_coords.tau.as_mut_slice(),
        };
        let p0 = kin.pos[0];
        for (b, body) in self.bodies.iter().enumerate().skip(1) {
            d.comp_m[b] = body.mass;
            d.comp_h[b] = (kin.point(b, &body.com) - p0) * body.mass;
        }
        for b in (1..self.bodies.len()).rev() {
            let body = &self.bodies[b];
            let z = kin.axis[b];
            let (m, h) = (d.comp_m[b], d.comp_h[b]);
            tau[b - 1] = match body.motion {
                Motion::Prismatic => -m * z.dot(gravity),
                // Moment about the joint of the subtree's weight: (H − M r) × (−g).
                _ => z.dot(&(h - (kin.pos[b] - p0) * m).cross(&-gravity)),
            };
            let p = body.parent;
            if p > 0 {
                d.comp_m[p] += m;
                d.comp_h[p] += h;
            }
        }
        if let Some(c) = &self.coupling {
            c.project_forces(body_coords.tau.as_slice(), tau_gravity.as_mut_slice());
        }
        Ok(&data.tau_gravity)
    }

    /// Joint-space mass matrix M(q) (composite rigid body algorithm, Walker & Orin 1982);
    /// kept in [`Data::mass_matrix`].
    pub fn mass_matrix<'d>(
        &self,
        data: &'d mut Data,
        q: &[f64],
    ) -> Result<&'d DMatrix<f64>, RobotError> {
        self.check_q(data, q)?;
        let Data {
            kin,
            dynamics: d,
            mass_matrix,
            body: body_coords,
            ..
        } = data;
        self.fk_bodies(kin, q);
        let mm = match self.coupling {
            None => &mut *mass_matrix,
            Some(_) => &mut body_coords.mass_matrix,
        };
        // Composite inertias as (mass, first moment, rotational inertia) about the base origin.
        let p0 = kin.pos[0];
        for (b, body) in self.bodies.iter().enumerate().skip(1) {
            let rot = kin.rot[b];
            let c = kin.point(b, &body.com) - p0;
            d.comp_m[b] = body.mass;
            d.comp_h[b] = c * body.mass;
            d.comp_i[b] = rot * body.inertia_c * rot.transpose() + point_inertia(body.mass, &c);
        }
        for b in (1..self.bodies.len()).rev() {
            let p = self.bodies[b].parent;
            if p > 0 {
                let (m, h, i) = (d.comp_m[b], d.comp_h[b], d.comp_i[b]);
                d.comp_m[p] += m;
                d.comp_h[p] += h;
                d.comp_i[p] += i;
            }
        }
        // Motion axis of joint b as (ω, velocity of the point at the base origin).
        let axis = |b: usize| -> (Vector3<f64>, Vector3<f64>) {
            let z = kin.axis[b];
            match self.bodies[b].motion {
                Motion::Prismatic => (Vector3::zeros(), z),
                _ => (z, (kin.pos[b] - p0).cross(&z)),
            }
        };
        mm.fill(0.0);
        for i in 1..self.bodies.len() {
            let (wi, vi) = axis(i);
            let (m, h, ic) = (d.comp_m[i], d.comp_h[i], d.comp_i[i]);
            // Momentum of the subtree moving with joint i's unit motion.
            let lin = vi * m + wi.cross(&h);
            let ang = ic * wi + h.cross(&vi);
            mm[(i - 1, i - 1)] = wi.dot(&ang) + vi.dot(&lin);
            let mut j = self.bodies[i].parent;
            while j > 0 {
                let (wj, vj) = axis(j);
                let v = wj.dot(&ang) + vj.dot(&lin);
                mm[(i - 1, j - 1)] = v;
                mm[(j - 1, i - 1)] = v;
                j = self.bodies[j].parent;
            }
        }
        if let Some(c) = &self.coupling {
            c.project_mass_matrix(&body_coords.mass_matrix, mass_matrix);
        }
        Ok(&data.mass_matrix)
    }

    /// Kinetic energy of all bodies at (q, q̇) (J), summed from body velocities.
    pub fn kinetic_energy(
        &self,
        data: &mut Data,
        q: &[f64],
        qd: &[f64],
    ) -> Result<f64, RobotError> {
        self.check_q(data, q)?;
        check_len("qd", qd, self.dof())?;
        let Data {
            kin, dynamics: d, ..
        } = data;
        self.fk_bodies(kin, q);
        // Velocity of each body origin kept in `acc`, angular velocity in `omega`.
        d.omega[0] = Vector3::zeros();
        d.acc[0] = Vector3::zeros();
        let mut ke = 0.0;
        for (b, body) in self.bodies.iter().enumerate().skip(1) {
            let p = body.parent;
            let zq = kin.axis[b] * self.body_rate(qd, b);
            let wp = d.omega[p];
            let mut v = d.acc[p] + wp.cross(&(kin.pos[b] - kin.pos[p]));
            let w = match body.motion {
                Motion::Prismatic => {
                    v += zq;
                    wp
                }
                _ => wp + zq,
            };
            d.omega[b] = w;
            d.acc[b] = v;
            let rot = kin.rot[b];
            let h = rot * body.h;
            let iw = rot * (body.inertia_o * rot.tr_mul(&w));
            ke += 0.5 * body.mass * v.norm_squared() + v.dot(&w.cross(&h)) + 0.5 * w.dot(&iw);
        }
        Ok(ke)
    }

    /// Centre of mass of the whole robot (base links included) in the world; the base origin if massless.
    pub fn center_of_mass(&self, data: &mut Data, q: &[f64]) -> Result<Vector3<f64>, RobotError> {
        self.check_q(data, q)?;
        let kin = &mut data.kin;
        self.fk_bodies(kin, q);
        let mut h = Vector3::zeros();
        for (b, body) in self.bodies.iter().enumerate() {
            h += kin.point(b, &body.com) * body.mass;
        }
        let m = self.total_mass();
        Ok(if m > 0.0 { h / m } else { kin.pos[0] })
    }
}
