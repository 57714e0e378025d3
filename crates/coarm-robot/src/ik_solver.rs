//! IK for one frame and task, closed form where the arm's structure has one
//! ([`crate::closed_form`]), the numerical solver ([`Model::inverse_kinematics`]) otherwise
//! and wherever the closed form cannot decide.

use nalgebra::{DVector, Isometry3, Matrix3, Vector3};

use crate::closed_form::ClosedForm;
use crate::data::Data;
use crate::geometry::to_isometry;
use crate::ik::{IkFailure, IkFailureKind, IkOptions, IkSolution, masked_error, norms};
use crate::model::{FrameId, Model};

/// The IK of one frame on the rows of an [`IkOptions`] mask, with the solver chosen once
/// from the model's kinematic structure.
///
/// Closed form for a chain of six revolute joints whose first two axes meet and whose
/// last three meet in one point (a PUMA-type shoulder and spherical wrist), full pose;
/// and for three revolute joints and a prismatic one, all parallel and vertical in the
/// world (a SCARA), position and yaw. Of the closed form's solutions the one nearest the
/// start is taken when it is clearly the nearest (the branch the numerical solver follows
/// from there), within the joint limits, and puts the frame within the tolerances;
/// otherwise — and for every other structure — [`Model::inverse_kinematics`] solves.
///
/// ```
/// use std::path::Path;
/// use coarm_robot::{IkOptions, Model};
///
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/puma560.urdf");
/// let puma = Model::from_urdf_file(Path::new(path))?;
/// let tool = puma.frame("tool").expect("tool link");
/// let solver = puma.ik_solver(tool, &IkOptions::full_pose())?;
/// assert!(solver.is_closed_form(), "a spherical wrist");
///
/// let mut data = puma.new_data();
/// let q_goal = [0.3, -0.4, -0.8, 0.2, -0.6, 1.1];
/// puma.forward_kinematics(&mut data, &q_goal)?;
/// let target = data.frame_pose(tool)?;
/// let start = [0.32, -0.38, -0.83, 0.21, -0.58, 1.12];
/// let closed = solver.solve(&puma, &mut data, &target, &start).expect("reachable");
/// let numerical = puma
///     .inverse_kinematics(&mut data, tool, &target, &start, &IkOptions::full_pose())
///     .expect("reachable");
/// assert_eq!(closed.iterations, 0);
/// assert!((&closed.q - &numerical.q).amax() < 1e-9);
/// # Ok::<(), coarm_robot::RobotError>(())
/// ```
#[derive(Debug, Clone)]
pub struct IkSolver {
    frame: FrameId,
    options: IkOptions,
    closed: Option<ClosedForm>,
}

impl Model {
    /// The IK solver of `frame` on the task rows of `options`, closed form where the
    /// chain's structure allows it. It stays valid for this model placed elsewhere
    /// ([`Model::with_base`]).
    pub fn ik_solver(
        &self,
        frame: FrameId,
        options: &IkOptions,
    ) -> Result<IkSolver, crate::RobotError> {
        self.frame_index(frame)?;
        Ok(IkSolver {
            frame,
            options: options.clone(),
            closed: ClosedForm::detect(self, frame, &options.mask),
        })
    }
}

impl Model {
    /// The point where the last three joint axes of the chain to `frame` meet (a spherical
    /// wrist), in `frame`'s coordinates, if the chain is of the PUMA type of
    /// [`IkSolver`]'s closed form. The point stays fixed in `frame` at every q, and the
    /// wrist joints give it no velocity: at it the frame's Jacobian is block triangular
    /// (Pieper 1968).
    ///
    /// ```
    /// use std::path::Path;
    /// use coarm_robot::Model;
    /// use coarm_robot::nalgebra::{Matrix6xX, Vector3};
    ///
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/puma560.urdf");
    /// let puma = Model::from_urdf_file(Path::new(path))?;
    /// let tool = puma.frame("tool").expect("tool link");
    /// let centre = puma.wrist_centre(tool).expect("a spherical wrist");
    /// let mut data = puma.new_data();
    /// let q = [0.3, -0.4, -0.8, 0.2, -0.6, 1.1];
    /// let mut jac = Matrix6xX::zeros(6);
    /// puma.frame_jacobian(&mut data, &q, tool, &mut jac)?;
    /// // Moved from the tool origin to the centre, the wrist columns' velocity vanishes.
    /// let d = data.frame_pose(tool)?.rotation * centre;
    /// for j in 3..6 {
    ///     let (v, w) = (jac.fixed_view::<3, 1>(0, j), jac.fixed_view::<3, 1>(3, j));
    ///     assert!((v + w.cross(&d)).norm() < 1e-12);
    /// }
    /// # Ok::<(), coarm_robot::RobotError>(())
    /// ```
    pub fn wrist_centre(&self, frame: FrameId) -> Option<Vector3<f64>> {
        ClosedForm::detect(self, frame, &[true; 6])?.wrist_centre()
    }
}

/// What [`IkSolver::solve_into`] found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkReached {
    /// Iterations of the numerical search: 0 where the start or the closed form solved.
    pub iterations: usize,
    /// The frame's pose at the solution (world).
    pub pose: Isometry3<f64>,
    /// The solution is the start, taken with its errors within the tolerances but not
    /// clearly within half of them: what it is off by stays in a start predicted from it.
    pub start_near_tolerance: bool,
}

impl IkSolver {
    /// The same solver without its closed form: the numerical solver alone, the closed
    /// form's oracle.
    pub fn numerical_only(mut self) -> IkSolver {
        self.closed = None;
        self
    }

    /// Whether the arm's structure has a closed form for this task.
    pub fn is_closed_form(&self) -> bool {
        self.closed.is_some()
    }

    /// The frame it solves for.
    pub fn frame(&self) -> FrameId {
        self.frame
    }

    /// The options of the numerical solver, and the task rows.
    pub fn options(&self) -> &IkOptions {
        &self.options
    }

    /// Joint positions that put the frame at `target` (world), as
    /// [`Model::inverse_kinematics`] from `q_start`: the same contract (on return `data`
    /// holds the kinematics of the returned q, the q is the one allocation), `iterations`
    /// 0 when the start already solves (the numerical solver's answer then, bitwise) or
    /// the closed form did.
    pub fn solve(
        &self,
        model: &Model,
        data: &mut Data,
        target: &Isometry3<f64>,
        q_start: &[f64],
    ) -> Result<IkSolution, IkFailure> {
        let mut q = DVector::zeros(model.dof());
        let Some((r, o, _)) = self.without_search(model, data, target, q_start, q.as_mut_slice())
        else {
            return model.inverse_kinematics(data, self.frame, target, q_start, &self.options);
        };
        let (position_error, orientation_error) = self.errors_at(target, &r, &o);
        Ok(IkSolution {
            q,
            iterations: 0,
            position_error,
            orientation_error,
        })
    }

    /// [`IkSolver::solve`] into `q` (of length dof), returning the iterations and the
    /// frame's pose at `q` ([`IkReached`]); allocates nothing when the closed form solves.
    /// On failure the best configuration is in the [`IkFailure`].
    pub fn solve_into(
        &self,
        model: &Model,
        data: &mut Data,
        target: &Isometry3<f64>,
        q_start: &[f64],
        q: &mut [f64],
    ) -> Result<IkReached, IkFailure> {
        let n = model.dof();
        if q.len() != n {
            return Err(IkFailure {
                kind: IkFailureKind::InvalidInput(format!(
                    "the output q has {} entries, the model {n} joints",
                    q.len()
                )),
                q: DVector::from_column_slice(q_start),
                iterations: 0,
                position_error: f64::NAN,
                orientation_error: f64::NAN,
            });
        }
        if let Some((r, o, start_near_tolerance)) =
            self.without_search(model, data, target, q_start, q)
        {
            return Ok(IkReached {
                iterations: 0,
                pose: to_isometry(&r, &o),
                start_near_tolerance,
            });
        }
        let sol = model.inverse_kinematics(data, self.frame, target, q_start, &self.options)?;
        q.copy_from_slice(sol.q.as_slice());
        model.fk_bodies(&mut data.kin, q);
        let (r, o) = model.frame_world(&data.kin, self.frame.0);
        Ok(IkReached {
            iterations: sol.iterations,
            pose: to_isometry(&r, &o),
            start_near_tolerance: false,
        })
    }

    /// A solution into `q` without the numerical search, if there is one (`data` then holds
    /// its kinematics): the start itself, brought into the limits, if it already puts the
    /// frame on `target` within the tolerances (the numerical solver's answer after no
    /// iteration, bitwise; along a trajectory a well-predicted start often does), else the
    /// closed form's. Returns the frame's world placement there and whether the solution is
    /// the start taken within the tolerances but not clearly within half of them. A clear
    /// acceptance needs no rotation log or root.
    // Inlined: a call here cost the per-sample IK about 70 instructions (callgrind).
    #[inline(always)]
    fn without_search(
        &self,
        model: &Model,
        data: &mut Data,
        target: &Isometry3<f64>,
        q_start: &[f64],
        q: &mut [f64],
    ) -> Option<(Matrix3<f64>, Vector3<f64>, bool)> {
        if self.place_start(model, data, q_start, q) {
            let (r, o) = model.frame_world(&data.kin, self.frame.0);
            if self.clearly_within(target, &r, &o) {
                return Some((r, o, false));
            }
            if self.within_tolerance(target, &r, &o).is_some() {
                return Some((r, o, true));
            }
        }
        self.closed_form_into(model, data, target, q_start, q)?;
        let (r, o) = model.frame_world(&data.kin, self.frame.0);
        Some((r, o, false))
    }

    /// `q_start` brought into the limits, into `q`, and its kinematics into `data`; false
    /// (nothing done) for a start of the wrong length or not finite.
    fn place_start(&self, model: &Model, data: &mut Data, q_start: &[f64], q: &mut [f64]) -> bool {
        if model.check_q(data, q_start).is_err() || q_start.iter().any(|x| !x.is_finite()) {
            return false;
        }
        for ((x, &s), j) in q.iter_mut().zip(q_start).zip(model.joints()) {
            *x = j.limits.clamp(s);
        }
        model.fk_bodies(&mut data.kin, q);
        true
    }

    /// True only where [`IkSolver::within_tolerance`] accepts, by a factor of two on both
    /// errors, without the rotation log and the roots. With E = R* Rᵀ of angle θ, the log
    /// is s θ / sin θ for s = vee(E − Eᵀ)/2, and cos θ = (tr E − 1)/2 > 1/2 bounds
    /// θ / sin θ below 1.21: so the task's rows of s within tol/4 put its rows of the log
    /// within tol/2; and the task's rows of p* − p within tol/2. False says nothing. The
    /// frame is at (`r`, `o`) in world.
    fn clearly_within(&self, target: &Isometry3<f64>, r: &Matrix3<f64>, o: &Vector3<f64>) -> bool {
        let options = &self.options;
        let mask = &options.mask;
        let dp = target.translation.vector - o;
        let near = 0.5 * options.position_tolerance;
        if (0..3)
            .filter(|&k| mask[k])
            .map(|k| dp[k] * dp[k])
            .sum::<f64>()
            > near * near
        {
            return false;
        }
        let e = target.rotation.to_rotation_matrix().into_inner() * r.transpose();
        let cos = 0.5 * (e.trace() - 1.0);
        let sin = 0.5
            * Vector3::new(
                e[(2, 1)] - e[(1, 2)],
                e[(0, 2)] - e[(2, 0)],
                e[(1, 0)] - e[(0, 1)],
            );
        let small = 0.25 * options.orientation_tolerance;
        let sin2: f64 = (0..3)
            .filter(|&k| mask[3 + k])
            .map(|k| sin[k] * sin[k])
            .sum();
        cos > 0.5 && sin2 <= small * small
    }

    /// The position and orientation errors of the frame, at (`r`, `o`) in world, against
    /// `target`, on the task's rows.
    fn errors_at(&self, target: &Isometry3<f64>, r: &Matrix3<f64>, o: &Vector3<f64>) -> (f64, f64) {
        let rot = target.rotation.to_rotation_matrix().into_inner();
        norms(&masked_error(
            &self.options.mask,
            &rot,
            &target.translation.vector,
            r,
            o,
        ))
    }

    /// [`IkSolver::errors_at`], if within the tolerances.
    fn within_tolerance(
        &self,
        target: &Isometry3<f64>,
        r: &Matrix3<f64>,
        o: &Vector3<f64>,
    ) -> Option<(f64, f64)> {
        let (pe, oe) = self.errors_at(target, r, o);
        (pe <= self.options.position_tolerance && oe <= self.options.orientation_tolerance)
            .then_some((pe, oe))
    }

    /// The closed-form solution into `q`, and its position and orientation errors; `None`
    /// (`q` and `data` then undefined) if there is no closed form or it cannot decide:
    /// unreachable, singular, out of the joint limits, or no branch clearly nearest
    /// `q_start`. On success `data` holds the kinematics of `q`. Allocates nothing.
    pub fn closed_form_into(
        &self,
        model: &Model,
        data: &mut Data,
        target: &Isometry3<f64>,
        q_start: &[f64],
        q: &mut [f64],
    ) -> Option<(f64, f64)> {
        let closed = self.closed.as_ref()?;
        let n = model.dof();
        if model.check_q(data, q_start).is_err()
            || q.len() != n
            || q_start.iter().any(|x| !x.is_finite())
            || !closed.fits_base(&model.base_rot)
        {
            return None;
        }
        let rot = target.rotation.to_rotation_matrix().into_inner();
        let pos = target.translation.vector;
        let (br, bp) = (model.base_rot, model.base_pos);
        let mut start = [0.0; 6];
        for ((s, &x), j) in start.iter_mut().zip(q_start).zip(model.joints()) {
            *s = j.limits.clamp(x);
        }
        let best = closed.solve(&br.tr_mul(&rot), &br.tr_mul(&(pos - bp)), &start)?;
        let inside = (model.joints().iter().zip(&best))
            .all(|(j, &x)| x >= j.limits.lower && x <= j.limits.upper);
        if !inside {
            // The nearest solution lies beyond a limit: the numerical solver decides.
            return None;
        }
        q.copy_from_slice(&best[..n]);
        model.fk_bodies(&mut data.kin, q);
        let (r, o) = model.frame_world(&data.kin, self.frame.0);
        self.within_tolerance(target, &r, &o)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};

    /// The quick acceptance never accepts what the exact errors refuse, and it accepts
    /// errors of a quarter of the tolerance: on the PUMA 560 (full pose) and the Adept One
    /// (position and yaw; its tilt is left free) at poses moved from the frame's own by
    /// 0–2 tolerances in position and in angle, about any axis.
    #[test]
    fn a_clear_acceptance_is_an_acceptance_and_small_errors_are_clear() {
        for (file, options) in [
            ("puma560.urdf", IkOptions::full_pose()),
            ("adept_one.urdf", IkOptions::position_and_yaw()),
        ] {
            let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/");
            let arm = Model::from_urdf_file(&std::path::Path::new(dir).join(file)).unwrap();
            let tool = arm.frame("tool").unwrap();
            let solver = arm.ik_solver(tool, &options).unwrap();
            let tol = solver.options.position_tolerance;
            assert_eq!(tol, solver.options.orientation_tolerance);
            let mut data = arm.new_data();
            let (mut clear, mut exact) = (0, 0);
            let mut k = 0u32;
            let mut next = || {
                k += 1;
                // Weyl's sequence: spread over [0, 1).
                (f64::from(k) * 0.618_033_988_749_895).fract()
            };
            for i in 0..400 {
                let q: Vec<f64> = (0..arm.dof()).map(|_| next() - 0.5).collect();
                arm.forward_kinematics(&mut data, &q).unwrap();
                let at = data.frame_pose(tool).unwrap();
                let dir = Vector3::new(next() - 0.5, next() - 0.5, next() - 0.5).normalize();
                let axis = Vector3::new(next() - 0.5, next() - 0.5, next() - 0.5).normalize();
                let (dp, da) = if i % 4 == 0 {
                    (0.24 * tol, 0.24 * tol)
                } else {
                    (2.0 * tol * next(), 2.0 * tol * next())
                };
                let target = Isometry3::from_parts(
                    Translation3::from(at.translation.vector + dir * dp),
                    UnitQuaternion::from_scaled_axis(axis * da) * at.rotation,
                );
                let (r, o) = arm.frame_world(&data.kin, tool.0);
                let quick = solver.clearly_within(&target, &r, &o);
                let within = solver.within_tolerance(&target, &r, &o).is_some();
                assert!(
                    !quick || within,
                    "{file}, pose {i}: accepted quickly, refused exactly"
                );
                if i % 4 == 0 {
                    assert!(
                        quick,
                        "{file}, pose {i}: a quarter of the tolerance is clear"
                    );
                }
                clear += usize::from(quick);
                exact += usize::from(within);
            }
            // Both outcomes occur among the others: the test sees the boundary.
            assert!(
                clear < exact && exact < 400,
                "{file}: {clear} clear, {exact} within"
            );
        }
    }
}
