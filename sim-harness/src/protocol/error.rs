//! Why a protocol run stopped.

use densegrasp_core::{DataError, FieldError};

use crate::scene::SceneError;

/// A protocol run that could not go on (a failed attempt is not an error: see
/// `FailureReason`).
#[derive(Debug, thiserror::Error)]
pub enum ProtocolError {
    /// A file or config value could not be read or is invalid; names the file and the field.
    #[error(transparent)]
    Data(#[from] DataError),
    /// A table configuration could not be built.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The grasp planner refused its models or its input (not a failed plan, which is a
    /// `FailureReason`).
    #[error(transparent)]
    Grasp(#[from] grasp::GraspError),
    /// The robot model failed, e.g. forward kinematics of the observe posture.
    #[error("robot model: {0}")]
    Robot(#[from] robot_model::RobotModelError),
}

impl From<FieldError> for ProtocolError {
    fn from(e: FieldError) -> Self {
        Self::Data(e.into())
    }
}
