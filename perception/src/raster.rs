//! PNG images into the flat row-major buffers of `RgbdFrame` and masks, and RGB images out
//! to PNG files.

use std::io::Cursor;
use std::path::Path;

use image::{DynamicImage, ImageFormat, RgbImage};

use densegrasp_core::{write_atomic, DataError, Result};

/// A decoded single-channel image, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct Gray<T> {
    /// Image width, pixels (the row length of `pixels`).
    pub width: u32,
    /// Image height, pixels (the number of rows).
    pub height: u32,
    /// `width × height` samples, row by row from the top-left pixel.
    pub pixels: Vec<T>,
}

fn open(path: &Path) -> Result<DynamicImage> {
    image::open(path).map_err(|e| match e {
        image::ImageError::IoError(io) => DataError::io(path, io),
        other => DataError::format(path, "png", other.to_string()),
    })
}

/// 8-bit RGB, 3 bytes per pixel (grey or RGBA inputs are converted).
pub fn read_rgb(path: &Path) -> Result<Gray<[u8; 3]>> {
    let img = open(path)?.into_rgb8();
    let (width, height) = img.dimensions();
    let pixels = img.pixels().map(|p| p.0).collect();
    Ok(Gray {
        width,
        height,
        pixels,
    })
}

/// Writes `image` as a PNG file, atomically (through a temporary file beside it).
pub fn write_png(path: &Path, image: &RgbImage) -> Result<()> {
    let mut bytes = Cursor::new(Vec::new());
    image
        .write_to(&mut bytes, ImageFormat::Png)
        .map_err(|e| DataError::format(path, "png", e.to_string()))?;
    write_atomic(path, bytes.get_ref())
}

/// Flattens RGB pixels to the frame's byte layout.
pub fn rgb_bytes(pixels: &[[u8; 3]]) -> Vec<u8> {
    pixels.iter().flatten().copied().collect()
}

/// A 16-bit single-channel image (depth); an 8-bit or colour file is a format error.
pub fn read_u16(path: &Path) -> Result<Gray<u16>> {
    match open(path)? {
        DynamicImage::ImageLuma16(img) => {
            let (width, height) = img.dimensions();
            Ok(Gray {
                width,
                height,
                pixels: img.into_raw(),
            })
        }
        other => Err(DataError::format(
            path,
            "png.color_type",
            format!("expected 16-bit greyscale, found {:?}", other.color()),
        )),
    }
}

/// An 8-bit single-channel image (labels, masks); colour inputs use their first channel.
pub fn read_u8(path: &Path) -> Result<Gray<u8>> {
    let img = open(path)?;
    let (width, height) = (img.width(), img.height());
    let pixels = match img {
        DynamicImage::ImageLuma8(g) => g.into_raw(),
        DynamicImage::ImageLuma16(_) => {
            return Err(DataError::format(
                path,
                "png.color_type",
                "expected 8 bits, found 16-bit greyscale",
            ))
        }
        other => other.into_rgb8().pixels().map(|p| p.0[0]).collect(),
    };
    Ok(Gray {
        width,
        height,
        pixels,
    })
}

/// Depth in metres from raw units (`metres_per_unit` each); 0 stays "no measurement".
pub fn depth_metres(raw: &[u16], metres_per_unit: f64) -> Vec<f32> {
    raw.iter()
        .map(|&d| (f64::from(d) * metres_per_unit) as f32)
        .collect()
}

/// An image of another size than `source` (the camera file or the colour image it must
/// match) is an error naming both files.
pub fn check_size(
    path: &Path,
    size: (u32, u32),
    source: &Path,
    expected: (u32, u32),
) -> Result<()> {
    if size != expected {
        return Err(DataError::format(
            path,
            "size",
            format!(
                "{}x{} image, but {} is {}x{}",
                size.0,
                size.1,
                source.display(),
                expected.0,
                expected.1
            ),
        ));
    }
    Ok(())
}
