//! Texture images referenced by mesh files.

use std::path::Path;
use std::sync::Arc;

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

/// The texture `file` that `referrer` (an MTL or PLY file) names in `field`; a missing file is
/// an error naming both.
pub(super) fn resolve_texture(file: &Path, referrer: &Path, field: &str) -> Result<Arc<Texture>> {
    if !file.is_file() {
        return Err(DataError::format(
            referrer,
            field,
            format!("texture file {} does not exist", file.display()),
        ));
    }
    load_texture(file).map(Arc::new)
}
