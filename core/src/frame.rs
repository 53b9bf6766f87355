//! An RGB-D frame: 8-bit RGB and metric depth on the same pixel grid.

use crate::camera::CameraIntrinsics;
use crate::config::Validate;
use crate::error::{DataError, Result};

/// Row-major images; `rgb` holds 3 bytes per pixel, `depth` metres per pixel with 0 meaning
/// "no measurement".
#[derive(Clone, Debug, PartialEq)]
pub struct RgbdFrame {
    /// The camera both images come from.
    pub intrinsics: CameraIntrinsics,
    /// Colour, 3 bytes per pixel.
    pub rgb: Vec<u8>,
    /// Depth, metres (0: no measurement).
    pub depth: Vec<f32>,
}

impl RgbdFrame {
    /// Builds a frame, checking sizes against the intrinsics and the depth values.
    pub fn new(intrinsics: CameraIntrinsics, rgb: Vec<u8>, depth: Vec<f32>) -> Result<Self> {
        let frame = Self {
            intrinsics,
            rgb,
            depth,
        };
        frame.validate()?;
        Ok(frame)
    }

    /// Image width, pixels.
    pub fn width(&self) -> u32 {
        self.intrinsics.width
    }

    /// Image height, pixels.
    pub fn height(&self) -> u32 {
        self.intrinsics.height
    }

    /// Checks the sizes against the intrinsics and every depth value.
    pub fn validate(&self) -> Result<()> {
        self.intrinsics.validate().map_err(|e| e.within("camera"))?;
        let n = self.intrinsics.pixel_count();
        if self.rgb.len() != 3 * n {
            return Err(DataError::invalid(
                "frame.rgb",
                format!(
                    "{} bytes do not match the {}x{} intrinsics ({} expected)",
                    self.rgb.len(),
                    self.intrinsics.width,
                    self.intrinsics.height,
                    3 * n
                ),
            ));
        }
        if self.depth.len() != n {
            return Err(DataError::invalid(
                "frame.depth",
                format!(
                    "{} values do not match the {}x{} intrinsics",
                    self.depth.len(),
                    self.intrinsics.width,
                    self.intrinsics.height
                ),
            ));
        }
        if let Some(i) = self.depth.iter().position(|d| !d.is_finite() || *d < 0.0) {
            return Err(DataError::invalid(
                "frame.depth",
                format!(
                    "pixel ({}, {}) holds {} (depth must be finite and >= 0)",
                    i % self.intrinsics.width as usize,
                    i / self.intrinsics.width as usize,
                    self.depth[i]
                ),
            ));
        }
        Ok(())
    }

    /// Depth at pixel (u, v), metres.
    pub fn depth_at(&self, u: u32, v: u32) -> f32 {
        self.depth[v as usize * self.intrinsics.width as usize + u as usize]
    }

    /// Colour at pixel (u, v).
    pub fn rgb_at(&self, u: u32, v: u32) -> [u8; 3] {
        let i = 3 * (v as usize * self.intrinsics.width as usize + u as usize);
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cam() -> CameraIntrinsics {
        CameraIntrinsics {
            width: 4,
            height: 3,
            fx: 10.0,
            fy: 10.0,
            cx: 1.5,
            cy: 1.0,
        }
    }

    #[test]
    fn size_mismatch_is_rejected_with_the_field() {
        let err = RgbdFrame::new(cam(), vec![0; 35], vec![0.0; 12]).unwrap_err();
        assert!(err.to_string().contains("frame.rgb"));
        let err = RgbdFrame::new(cam(), vec![0; 36], vec![0.0; 11]).unwrap_err();
        assert!(err.to_string().contains("frame.depth"));
    }

    #[test]
    fn nan_depth_is_rejected_with_its_pixel() {
        let mut depth = vec![1.0; 12];
        depth[6] = f32::NAN;
        let err = RgbdFrame::new(cam(), vec![0; 36], depth)
            .unwrap_err()
            .to_string();
        assert!(err.contains("pixel (2, 1)"), "{err}");
    }
}
