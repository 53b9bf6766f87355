use std::path::PathBuf;

/// Errors of the perception crate. Every variant names the file or the field at fault.
#[derive(Debug, thiserror::Error)]
pub enum PerceptionError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A file that exists but whose content is wrong; `field` says where.
    #[error("{path}: field `{field}`: {message}")]
    Format {
        path: PathBuf,
        field: String,
        message: String,
    },
    /// A value handed over in memory that breaks an invariant; `field` names it.
    #[error("invalid `{field}`: {message}")]
    Invalid { field: String, message: String },
}

impl PerceptionError {
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self::Io {
            path: path.into(),
            source,
        }
    }

    pub fn format(
        path: impl Into<PathBuf>,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        Self::Format {
            path: path.into(),
            field: field.into(),
            message: message.into(),
        }
    }

    pub fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self::Invalid {
            field: field.into(),
            message: message.into(),
        }
    }

    /// Places an `Invalid` error in the file its value came from (a `Format` error naming the
    /// same field); other errors are returned as they are.
    pub fn in_file(self, path: impl Into<PathBuf>) -> Self {
        match self {
            Self::Invalid { field, message } => Self::format(path, field, message),
            other => other,
        }
    }
}

pub type Result<T, E = PerceptionError> = std::result::Result<T, E>;
