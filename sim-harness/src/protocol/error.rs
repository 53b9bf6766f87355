//! Why a protocol run stopped.

use densegrasp_core::{DataError, FieldError};

use crate::scene::SceneError;

/// A protocol run that could not go on (a failed attempt is not an error: see
/// `FailureReason`).
#[derive(Debug, thiserror::Error)]
pub enum ProtocolError {
    #[error(transparent)]
    Data(#[from] DataError),
    #[error(transparent)]
    Scene(#[from] SceneError),
    #[error(transparent)]
    Grasp(#[from] grasp::GraspError),
    #[error("robot model: {0}")]
    Robot(#[from] robot_model::RobotModelError),
}

impl From<FieldError> for ProtocolError {
    fn from(e: FieldError) -> Self {
        Self::Data(e.into())
    }
}
