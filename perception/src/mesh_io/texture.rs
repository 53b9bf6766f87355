//! Texture images referenced by mesh files.

use std::path::Path;
use std::sync::Arc;

use super::MeshOptions;
use densegrasp_core::Texture;
use densegrasp_core::{DataError, Result};

/// Loads an 8-bit image file as an RGB texture.
pub fn load_texture(path: &Path) -> Result<Texture> {
    let bytes = std::fs::read(path).map_err(|e| DataError::io(path, e))?;
    let image = image::load_from_memory(&bytes)
        .map_err(|e| DataError::format(path, "image", e.to_string()))?
        .into_rgb8();
    Ok(Texture {
        width: image.width(),
        height: image.height(),
        rgb: image.into_raw(),
    })
}

/// The texture `file` that the mesh file `referrer` names in `field`. A missing file is an
/// error unless the caller gave a fallback colour; then the mesh goes untextured.
pub(super) fn resolve_texture(
    file: &Path,
    referrer: &Path,
    field: &str,
    options: &MeshOptions,
) -> Result<Option<Arc<Texture>>> {
    if file.exists() {
        return load_texture(file).map(|t| Some(Arc::new(t)));
    }
    if options.fallback_color.is_none() {
        return Err(DataError::format(
            referrer,
            field,
            format!("texture file {} does not exist", file.display()),
        ));
    }
    tracing::warn!(
        texture = %file.display(),
        mesh = %referrer.display(),
        "texture file missing; using the fallback colour"
    );
    Ok(None)
}
