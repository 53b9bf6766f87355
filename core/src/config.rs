//! The one way a YAML config is read, checked and written back: `load_yaml` parses into a
//! typed struct and runs its `Validate` rules, and every error names the file and the field.

use std::path::Path;

use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::atomic::write_atomic;
use crate::error::{DataError, FieldError, Result};

/// The rules a config's values must keep beyond their types.
pub trait Validate {
    /// The first field that breaks a rule, named by its dotted path.
    fn validate(&self) -> Result<(), FieldError>;
}

/// Reads `path` as YAML into `T` and validates it. A syntax or type error names the field
/// where the parser stopped; a rule error names the field `validate` reports.
pub fn load_yaml<T: DeserializeOwned + Validate>(path: &Path) -> Result<T> {
    let text = std::fs::read_to_string(path).map_err(|e| DataError::io(path, e))?;
    let value = parse_yaml::<T>(&text).map_err(|e| e.in_file(path))?;
    value.validate().map_err(|e| e.in_file(path))?;
    Ok(value)
}

/// Parses YAML text into `T`, without the rules (for text that is not a file).
pub fn parse_yaml<T: DeserializeOwned>(text: &str) -> Result<T, FieldError> {
    let mut field = String::new();
    serde_saphyr::with_deserializer_from_str(text, |de| {
        serde_path_to_error::deserialize::<_, T>(de).map_err(|e| {
            field = e.path().to_string();
            e.into_inner()
        })
    })
    .map_err(|e| {
        let field = if field.is_empty() || field == "." {
            "(document)".to_owned()
        } else {
            field
        };
        FieldError::new(field, e.to_string())
    })
}

/// The YAML text of a config, as every run writes the config it used.
pub fn to_yaml<T: Serialize>(value: &T) -> Result<String, FieldError> {
    serde_saphyr::to_string(value).map_err(|e| FieldError::new("(document)", e.to_string()))
}

/// Writes the config a run used to `path` (atomically).
pub fn write_yaml<T: Serialize>(path: &Path, value: &T) -> Result<()> {
    let text = to_yaml(value).map_err(|e| e.in_file(path))?;
    write_atomic(path, text.as_bytes())
}

/// `Ok` when `value` is finite and > 0.
pub fn positive(field: &str, value: f64) -> Result<(), FieldError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(FieldError::new(field, format!("must be > 0, got {value}")))
    }
}

/// `Ok` when `value` is finite and ≥ 0.
pub fn non_negative(field: &str, value: f64) -> Result<(), FieldError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(FieldError::new(field, format!("must be ≥ 0, got {value}")))
    }
}

/// `Ok` when `value` is finite and within `[lo, hi]`.
pub fn in_range(field: &str, value: f64, lo: f64, hi: f64) -> Result<(), FieldError> {
    if value.is_finite() && (lo..=hi).contains(&value) {
        Ok(())
    } else {
        Err(FieldError::new(
            field,
            format!("must be within [{lo}, {hi}], got {value}"),
        ))
    }
}

/// `Ok` when a count is at least 1.
pub fn at_least_one(field: &str, count: usize) -> Result<(), FieldError> {
    if count >= 1 {
        Ok(())
    } else {
        Err(FieldError::new(field, "must be at least 1"))
    }
}

/// `Ok` when a list has at least one entry.
pub fn non_empty<T>(field: &str, values: &[T]) -> Result<(), FieldError> {
    if values.is_empty() {
        Err(FieldError::new(field, "must not be empty"))
    } else {
        Ok(())
    }
}

/// `Ok` when every value is finite.
pub fn all_finite(field: &str, values: &[f64]) -> Result<(), FieldError> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(FieldError::new(
            format!("{field}[{i}]"),
            format!("{} is not finite", values[i]),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Inner {
        steps: usize,
        height: f64,
    }

    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Outer {
        name: String,
        inner: Inner,
    }

    impl Validate for Outer {
        fn validate(&self) -> Result<(), FieldError> {
            at_least_one("steps", self.inner.steps).map_err(|e| e.within("inner"))?;
            positive("inner.height", self.inner.height)
        }
    }

    fn write(dir: &Path, text: &str) -> std::path::PathBuf {
        let path = dir.join("c.yaml");
        std::fs::write(&path, text).unwrap();
        path
    }

    #[test]
    fn round_trip_through_a_file() {
        let dir = tempfile::tempdir().unwrap();
        let value = Outer {
            name: "a".into(),
            inner: Inner {
                steps: 3,
                height: 0.5,
            },
        };
        let path = dir.path().join("used.yaml");
        write_yaml(&path, &value).unwrap();
        assert_eq!(load_yaml::<Outer>(&path).unwrap(), value);
    }

    #[test]
    fn errors_name_the_file_and_the_field() {
        let dir = tempfile::tempdir().unwrap();
        let path = write(dir.path(), "name: a\ninner: {steps: 0, height: 1.0}\n");
        let err = load_yaml::<Outer>(&path).unwrap_err().to_string();
        assert!(
            err.contains("c.yaml: field `inner.steps`: must be at least 1"),
            "{err}"
        );
        let path = write(dir.path(), "name: a\ninner: {steps: 2, height: -1.0}\n");
        let err = load_yaml::<Outer>(&path).unwrap_err().to_string();
        assert!(
            err.contains("field `inner.height`: must be > 0, got -1"),
            "{err}"
        );
        let path = write(dir.path(), "name: a\ninner: {steps: many, height: 1.0}\n");
        let err = load_yaml::<Outer>(&path).unwrap_err().to_string();
        assert!(err.contains("c.yaml: field `inner.steps`"), "{err}");
        let path = write(
            dir.path(),
            "name: a\ninner: {steps: 1, height: 1.0, extra: 2}\n",
        );
        let err = load_yaml::<Outer>(&path).unwrap_err().to_string();
        assert!(err.contains("c.yaml") && err.contains("extra"), "{err}");
        let err = load_yaml::<Outer>(&dir.path().join("none.yaml"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("none.yaml"), "{err}");
    }

    #[test]
    fn range_checks() {
        assert!(non_negative("f", 0.0).is_ok());
        assert!(non_negative("f", -0.1).is_err());
        let err = all_finite("offsets", &[0.1, f64::INFINITY]).unwrap_err();
        assert_eq!(err.field, "offsets[1]");
    }
}
