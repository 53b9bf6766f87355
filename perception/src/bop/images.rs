//! The PNG images of a BOP scene: 8-bit RGB colour, 16-bit depth, 8-bit masks (0 / 255).

use std::path::Path;

use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{DynamicImage, ExtendedColorType, ImageEncoder};

use densegrasp_core::write_atomic;
use densegrasp_core::{DataError, Result};

/// A decoded image: size and row-major samples.
pub(crate) struct Raster<T> {
    pub width: u32,
    pub height: u32,
    pub data: Vec<T>,
}

fn encode(
    path: &Path,
    bytes: &[u8],
    width: u32,
    height: u32,
    color: ExtendedColorType,
) -> Result<()> {
    let mut png = Vec::new();
    // Fast compression: datasets hold many images, and PNG stays lossless either way.
    PngEncoder::new_with_quality(&mut png, CompressionType::Fast, FilterType::Adaptive)
        .write_image(bytes, width, height, color)
        .map_err(|e| DataError::format(path, "image", e.to_string()))?;
    write_atomic(path, &png)
}

pub(crate) fn write_rgb(path: &Path, width: u32, height: u32, rgb: &[u8]) -> Result<()> {
    encode(path, rgb, width, height, ExtendedColorType::Rgb8)
}

pub(crate) fn write_depth(path: &Path, width: u32, height: u32, depth: &[u16]) -> Result<()> {
    // The encoder takes 16-bit samples in native byte order.
    let bytes: Vec<u8> = depth.iter().flat_map(|d| d.to_ne_bytes()).collect();
    encode(path, &bytes, width, height, ExtendedColorType::L16)
}

pub(crate) fn write_mask(path: &Path, width: u32, height: u32, mask: &[bool]) -> Result<()> {
    let bytes: Vec<u8> = mask.iter().map(|&m| if m { 255 } else { 0 }).collect();
    encode(path, &bytes, width, height, ExtendedColorType::L8)
}

fn decode(path: &Path) -> Result<DynamicImage> {
    let bytes = std::fs::read(path).map_err(|e| DataError::io(path, e))?;
    image::load_from_memory(&bytes).map_err(|e| DataError::format(path, "image", e.to_string()))
}

pub(crate) fn read_rgb(path: &Path) -> Result<Raster<u8>> {
    let image = decode(path)?.into_rgb8();
    Ok(Raster {
        width: image.width(),
        height: image.height(),
        data: image.into_raw(),
    })
}

/// A 16-bit single-channel image (anything else is refused: it cannot be a BOP depth map).
pub(crate) fn read_depth(path: &Path) -> Result<Raster<u16>> {
    match decode(path)? {
        DynamicImage::ImageLuma16(image) => Ok(Raster {
            width: image.width(),
            height: image.height(),
            data: image.into_raw(),
        }),
        other => Err(DataError::format(
            path,
            "image",
            format!("depth must be a 16-bit grey PNG, got {:?}", other.color()),
        )),
    }
}

/// A mask: any non-zero sample is inside.
pub(crate) fn read_mask(path: &Path) -> Result<Raster<bool>> {
    let image = decode(path)?.into_luma8();
    Ok(Raster {
        width: image.width(),
        height: image.height(),
        data: image.as_raw().iter().map(|&v| v > 0).collect(),
    })
}
