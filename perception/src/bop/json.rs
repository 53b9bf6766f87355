//! JSON files of the BOP format: reading with errors that name the file and the field path
//! (`12[0].cam_t_m2c`), writing atomically.

use std::path::Path;

use serde::de::DeserializeOwned;
use serde::Serialize;

use densegrasp_core::write_atomic;
use densegrasp_core::{DataError, Result};

pub(crate) fn read_json<T: DeserializeOwned>(path: &Path) -> Result<T> {
    let bytes = std::fs::read(path).map_err(|e| DataError::io(path, e))?;
    let mut de = serde_json::Deserializer::from_slice(&bytes);
    let value = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let field = match e.path().to_string() {
            p if p == "." => "(root)".to_string(),
            p => p,
        };
        DataError::format(path, field, e.into_inner().to_string())
    })?;
    de.end()
        .map_err(|e| DataError::format(path, "(root)", e.to_string()))?;
    Ok(value)
}

pub(crate) fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<()> {
    let bytes = serde_json::to_vec_pretty(value)
        .map_err(|e| DataError::format(path, "(root)", e.to_string()))?;
    write_atomic(path, &bytes)
}
