//! Errors of the grasp planner. Every variant names the input or the field at fault.

use std::path::PathBuf;

use perception::PerceptionError;

#[derive(Debug, thiserror::Error)]
pub enum GraspError {
    /// A value handed over in memory that breaks an invariant; `field` names it.
    #[error("invalid `{field}`: {message}")]
    Invalid { field: String, message: String },
    /// A pose with NaN or infinite entries, or a quaternion that is not a rotation.
    #[error("pose of object {obj_id} ({field}): {message}")]
    InvalidPose {
        obj_id: u32,
        field: String,
        message: String,
    },
    #[error("object {obj_id} has a pose but no model (known ids: {known:?})")]
    UnknownObject { obj_id: u32, known: Vec<u32> },
    #[error("model of object {obj_id} (`{name}`) is degenerate: {message}")]
    DegenerateModel {
        obj_id: u32,
        name: String,
        message: String,
    },
    #[error("the scene has no table: the planner needs the support plane")]
    NoTable,
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{path}: {message}")]
    Config { path: PathBuf, message: String },
    #[error(transparent)]
    Perception(#[from] PerceptionError),
}

impl GraspError {
    pub fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self::Invalid {
            field: field.into(),
            message: message.into(),
        }
    }
}

pub type Result<T, E = GraspError> = std::result::Result<T, E>;
