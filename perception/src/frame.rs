//! An RGB-D frame: 8-bit RGB and metric depth on the same pixel grid.

use crate::camera::CameraIntrinsics;
use crate::error::{PerceptionError, Result};

/// Row-major images; `rgb` holds 3 bytes per pixel, `depth` metres per pixel with 0 meaning
/// "no measurement".
#[derive(Clone, Debug, PartialEq)]
pub struct RgbdFrame {
    pub intrinsics: CameraIntrinsics,
    pub rgb: Vec<u8>,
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

    pub fn width(&self) -> u32 {
        self.intrinsics.width
    }

    pub fn height(&self) -> u32 {
        self.intrinsics.height
    }

    pub fn validate(&self) -> Result<()> {
        self.intrinsics.validate()?;
        let n = self.intrinsics.pixel_count();
        if self.rgb.len() != 3 * n {
            return Err(PerceptionError::invalid(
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
            return Err(PerceptionError::invalid(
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
            return Err(PerceptionError::invalid(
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

    pub fn depth_at(&self, u: u32, v: u32) -> f32 {
        self.depth[v as usize * self.intrinsics.width as usize + u as usize]
    }

    pub fn rgb_at(&self, u: u32, v: u32) -> [u8; 3] {
        let i = 3 * (v as usize * self.intrinsics.width as usize + u as usize);
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }

    /// Share of pixels with a depth measurement.
    pub fn valid_depth_fraction(&self) -> f64 {
        self.depth.iter().filter(|d| **d > 0.0).count() as f64 / self.depth.len().max(1) as f64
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
