//! Argument checks shared by every evaluation.

use crate::data::Data;
use crate::error::RobotError;
use crate::model::{FrameId, Model};

/// Checks that `v` has `expected` entries; `what` names it in the error.
pub(crate) fn check_len(what: &'static str, v: &[f64], expected: usize) -> Result<(), RobotError> {
    if v.len() == expected {
        Ok(())
    } else {
        Err(RobotError::Dimension {
            what,
            expected,
            found: v.len(),
        })
    }
}

impl Model {
    /// Checks that `data` was made by this model.
    pub(crate) fn check_data(&self, data: &Data) -> Result<(), RobotError> {
        if data.model_id != self.id {
            return Err(RobotError::DataMismatch);
        }
        Ok(())
    }

    /// Checks that `data` was made by this model and `q` has `dof` entries.
    pub(crate) fn check_q(&self, data: &Data, q: &[f64]) -> Result<(), RobotError> {
        self.check_data(data)?;
        check_len("q", q, self.dof())
    }

    /// Index of a frame, checked.
    pub(crate) fn frame_index(&self, frame: FrameId) -> Result<usize, RobotError> {
        if frame.0 < self.frames.len() {
            Ok(frame.0)
        } else {
            Err(RobotError::UnknownFrame {
                id: frame.0,
                count: self.frames.len(),
            })
        }
    }
}
