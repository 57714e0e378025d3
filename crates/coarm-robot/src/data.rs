//! The reusable workspace of a model: every buffer an evaluation needs, allocated once.

use nalgebra::{DMatrix, DVector, Isometry3, Matrix3, Matrix6xX, Vector3};

use crate::error::RobotError;
use crate::geometry::to_isometry;
use crate::mimic::BodyCoordinates;
use crate::model::{FrameId, Model, Placement};

/// World poses of the bodies and world joint axes for the last q.
#[derive(Debug, Clone)]
pub(crate) struct Kin {
    pub rot: Vec<Matrix3<f64>>,
    pub pos: Vec<Vector3<f64>>,
    /// Joint axis of body b in world axes (unused for the base).
    pub axis: Vec<Vector3<f64>>,
    /// The q these poses are for, if `valid`: evaluations at the same q skip the FK.
    pub q: Vec<f64>,
    /// Body coordinates for `q` (models with mimic joints only; empty otherwise).
    pub q_body: Vec<f64>,
    pub valid: bool,
}

impl Kin {
    /// World rotation and origin of a frame with this placement.
    #[inline]
    pub fn place(&self, at: &Placement) -> (Matrix3<f64>, Vector3<f64>) {
        let r = self.rot[at.body];
        (r * at.rot, self.pos[at.body] + r * at.pos)
    }

    /// World origin of a frame placed at `pos` on `body`.
    #[inline]
    pub fn point(&self, body: usize, pos: &Vector3<f64>) -> Vector3<f64> {
        self.pos[body] + self.rot[body] * pos
    }
}

/// Per-body buffers of the dynamics passes.
#[derive(Debug, Clone)]
pub(crate) struct Dyn {
    pub omega: Vec<Vector3<f64>>,
    pub alpha: Vec<Vector3<f64>>,
    pub acc: Vec<Vector3<f64>>,
    pub force: Vec<Vector3<f64>>,
    pub moment: Vec<Vector3<f64>>,
    pub comp_m: Vec<f64>,
    pub comp_h: Vec<Vector3<f64>>,
    pub comp_i: Vec<Matrix3<f64>>,
}

/// Buffers of the IK solver.
#[derive(Debug, Clone)]
pub(crate) struct IkWork {
    pub q: DVector<f64>,
    pub trial: DVector<f64>,
    pub best: DVector<f64>,
    pub dq: DVector<f64>,
    pub jac: Matrix6xX<f64>,
    pub blocked: Vec<bool>,
}

/// Workspace of one [`Model`]: holds the state of the last evaluation; reuse it to allocate nothing.
#[derive(Debug, Clone)]
pub struct Data {
    pub(crate) model_id: u64,
    pub(crate) kin: Kin,
    pub(crate) dynamics: Dyn,
    /// Placement of each frame, copied from the model.
    pub(crate) frames: Vec<Placement>,
    pub(crate) tau: DVector<f64>,
    pub(crate) tau_gravity: DVector<f64>,
    pub(crate) mass_matrix: DMatrix<f64>,
    /// Body-coordinate buffers (models with mimic joints only; empty otherwise).
    pub(crate) body: BodyCoordinates,
    pub(crate) ik: IkWork,
}

impl Model {
    /// A fresh workspace for this model, set to q = 0.
    pub fn new_data(&self) -> Data {
        Data::new(self)
    }
}

impl Data {
    fn new(model: &Model) -> Data {
        let nb = model.bodies.len();
        let n = model.dof();
        let nbody = if model.coupling.is_some() {
            model.body_dof()
        } else {
            0
        };
        let v0 = vec![Vector3::zeros(); nb];
        let mut data = Data {
            model_id: model.id,
            kin: Kin {
                rot: vec![Matrix3::identity(); nb],
                pos: v0.clone(),
                axis: v0.clone(),
                q: vec![0.0; n],
                q_body: vec![0.0; nbody],
                valid: false,
            },
            dynamics: Dyn {
                omega: v0.clone(),
                alpha: v0.clone(),
                acc: v0.clone(),
                force: v0.clone(),
                moment: v0.clone(),
                comp_m: vec![0.0; nb],
                comp_h: v0,
                comp_i: vec![Matrix3::zeros(); nb],
            },
            frames: model.frames.iter().map(|f| f.placement).collect(),
            tau: DVector::zeros(n),
            tau_gravity: DVector::zeros(n),
            mass_matrix: DMatrix::zeros(n, n),
            body: BodyCoordinates::new(nbody),
            ik: IkWork {
                q: DVector::zeros(n),
                trial: DVector::zeros(n),
                best: DVector::zeros(n),
                dq: DVector::zeros(n),
                jac: Matrix6xX::zeros(n),
                blocked: vec![false; n],
            },
        };
        let zero = vec![0.0; n];
        model.fk_bodies(&mut data.kin, &zero);
        data
    }

    /// World pose of a frame at the q of the last call that took a q (q = 0 for a fresh Data).
    pub fn frame_pose(&self, frame: FrameId) -> Result<Isometry3<f64>, RobotError> {
        // The error is built only when it happens (it has drop glue).
        let Some(at) = self.frames.get(frame.0) else {
            return Err(RobotError::UnknownFrame {
                id: frame.0,
                count: self.frames.len(),
            });
        };
        let (r, p) = self.kin.place(at);
        Ok(to_isometry(&r, &p))
    }

    /// Joint torques of the last [`Model::rnea`].
    pub fn tau(&self) -> &DVector<f64> {
        &self.tau
    }

    /// Joint torques of the last [`Model::gravity_torques`].
    pub fn gravity_torques(&self) -> &DVector<f64> {
        &self.tau_gravity
    }

    /// Mass matrix of the last [`Model::mass_matrix`].
    pub fn mass_matrix(&self) -> &DMatrix<f64> {
        &self.mass_matrix
    }
}
