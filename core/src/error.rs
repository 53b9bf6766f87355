//! The one error of bad input: a file that cannot be read, or a value (in a file or in
//! memory) that breaks a rule, named by its field.

use std::fmt;
use std::path::{Path, PathBuf};

/// A field whose value breaks a rule: `file` is the file it came from, when there is one.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FieldError {
    /// The file the value was read from; `None` for a value handed over in memory.
    pub file: Option<PathBuf>,
    /// Dotted path of the field, e.g. `candidates.roll_steps`.
    pub field: String,
    /// What is wrong, with the value.
    pub message: String,
}

impl FieldError {
    /// A field of a value in memory.
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            file: None,
            field: field.into(),
            message: message.into(),
        }
    }

    /// The same error placed in the file the value came from (kept if already placed).
    pub fn in_file(mut self, path: impl Into<PathBuf>) -> Self {
        if self.file.is_none() {
            self.file = Some(path.into());
        }
        self
    }

    /// The same error for a field nested under `prefix` (`planner` + `checks.max_plans`).
    pub fn within(mut self, prefix: &str) -> Self {
        self.field = if self.field.is_empty() {
            prefix.to_owned()
        } else {
            format!("{prefix}.{}", self.field)
        };
        self
    }
}

impl fmt::Display for FieldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.file {
            Some(file) => write!(
                f,
                "{}: field `{}`: {}",
                file.display(),
                self.field,
                self.message
            ),
            None => write!(f, "invalid `{}`: {}", self.field, self.message),
        }
    }
}

impl std::error::Error for FieldError {}

/// Errors of reading, checking and writing data. Every variant names the file or the field.
#[derive(Debug, thiserror::Error)]
pub enum DataError {
    /// A file that cannot be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        #[source]
        source: std::io::Error,
    },
    /// A value that breaks a rule.
    #[error(transparent)]
    Field(#[from] FieldError),
}

impl DataError {
    /// A file that cannot be read or written.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self::Io {
            path: path.into(),
            source,
        }
    }

    /// A field of a file whose content is wrong.
    pub fn format(
        path: impl Into<PathBuf>,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        Self::Field(FieldError::new(field, message).in_file(path))
    }

    /// A field of a value in memory that breaks an invariant.
    pub fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self::Field(FieldError::new(field, message))
    }

    /// Places a field error in the file its value came from; other errors are returned as
    /// they are.
    pub fn in_file(self, path: impl AsRef<Path>) -> Self {
        match self {
            Self::Field(e) => Self::Field(e.in_file(path.as_ref())),
            other => other,
        }
    }
}

/// Result of the core's fallible functions.
pub type Result<T, E = DataError> = std::result::Result<T, E>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_file_and_field() {
        let e = DataError::format("a/b.yaml", "camera.width", "must be > 0, got 0");
        assert_eq!(
            e.to_string(),
            "a/b.yaml: field `camera.width`: must be > 0, got 0"
        );
        let e = DataError::invalid("frame.rgb", "too short");
        assert_eq!(e.to_string(), "invalid `frame.rgb`: too short");
        assert_eq!(
            e.in_file("x.json").to_string(),
            "x.json: field `frame.rgb`: too short"
        );
    }

    #[test]
    fn nesting_and_placing_keep_the_first_file() {
        let e = FieldError::new("max_plans", "must be > 0")
            .within("checks")
            .within("planner")
            .in_file("p.yaml")
            .in_file("other.yaml");
        assert_eq!(e.field, "planner.checks.max_plans");
        assert_eq!(e.file.as_deref(), Some(Path::new("p.yaml")));
    }
}
