//! Errors of the grasp planner. Every variant names the input or the field at fault.

use densegrasp_core::{DataError, FieldError};

/// Why the planner could not plan at all (a rejected candidate is not an error: see
/// `RejectReason`).
#[derive(Debug, thiserror::Error)]
pub enum GraspError {
    /// A pose with NaN or infinite entries, or a quaternion that is not a rotation.
    #[error("pose of object {obj_id} ({field}): {message}")]
    InvalidPose {
        /// The object whose pose is bad.
        obj_id: u32,
        /// `translation`, `rotation` or `score`.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A pose for an object the planner has no model of.
    #[error("object {obj_id} has a pose but no model (known ids: {known:?})")]
    UnknownObject {
        /// The unknown id.
        obj_id: u32,
        /// The ids the planner knows.
        known: Vec<u32>,
    },
    /// A model the planner cannot grasp (no extent, no graspable direction).
    #[error("model of object {obj_id} (`{name}`) is degenerate: {message}")]
    DegenerateModel {
        /// The object's id.
        obj_id: u32,
        /// The object's name.
        name: String,
        /// What is wrong.
        message: String,
    },
    /// The planner needs the support plane.
    #[error("the scene has no table: the planner needs the support plane")]
    NoTable,
    /// A bad value in memory or in a file (configs, meshes).
    #[error(transparent)]
    Data(#[from] DataError),
}

impl GraspError {
    /// A field of a value in memory that breaks an invariant.
    pub fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self::Data(DataError::invalid(field, message))
    }
}

impl From<FieldError> for GraspError {
    fn from(e: FieldError) -> Self {
        Self::Data(e.into())
    }
}

/// Result of the planner's fallible functions.
pub type Result<T, E = GraspError> = std::result::Result<T, E>;
