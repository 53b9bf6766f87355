//! Pinhole camera intrinsics.
//!
//! Pixel convention, stated once for the whole workspace: pixel (u, v) is column u, row v, and
//! its centre lies at the continuous image coordinate (u, v) — OpenCV's convention. So a point
//! projects to `u = fx·x/z + cx`, and the pixel it falls in is `round(u)`; back-projecting the
//! pixel (u, v) with depth z gives `x = (u − cx)·z/fx`. The renderer samples triangles at
//! these pixel centres, so render → back-project is exact.

use nalgebra::{Matrix3, Point2, Point3};
use serde::{Deserialize, Serialize};

use crate::config::Validate;
use crate::error::FieldError;

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
/// Pinhole intrinsics of a registered colour and depth camera, pixels.
pub struct CameraIntrinsics {
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Focal length along x.
    pub fx: f64,
    /// Focal length along y.
    pub fy: f64,
    /// Principal point, column.
    pub cx: f64,
    /// Principal point, row.
    pub cy: f64,
}

impl CameraIntrinsics {
    /// The HSR head's Asus Xtion at 640 × 480 (the default of configs/synth.yaml): the
    /// calibrated focal length, principal point at the image centre under the pixel-centre
    /// convention above.
    pub fn hsr_xtion() -> Self {
        Self {
            width: 640,
            height: 480,
            fx: 537.4,
            fy: 537.4,
            cx: 319.5,
            cy: 239.5,
        }
    }

    /// Builds intrinsics from a row-major 3×3 K matrix (BOP's `cam_K`).
    pub fn from_k_row_major(k: &[f64; 9], width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            fx: k[0],
            fy: k[4],
            cx: k[2],
            cy: k[5],
        }
    }

    /// The K matrix, row-major (BOP's `cam_K`).
    pub fn k_row_major(&self) -> [f64; 9] {
        [self.fx, 0.0, self.cx, 0.0, self.fy, self.cy, 0.0, 0.0, 1.0]
    }

    /// The K matrix.
    pub fn matrix(&self) -> Matrix3<f64> {
        Matrix3::from_row_slice(&self.k_row_major())
    }

    /// Continuous image coordinates of a camera-frame point; `None` behind the camera.
    pub fn project(&self, p: &Point3<f64>) -> Option<Point2<f64>> {
        (p.z > 0.0)
            .then(|| Point2::new(self.fx * p.x / p.z + self.cx, self.fy * p.y / p.z + self.cy))
    }

    /// The pixel a camera-frame point falls in, if inside the image.
    pub fn pixel_of(&self, p: &Point3<f64>) -> Option<(u32, u32)> {
        let uv = self.project(p)?;
        let (u, v) = (uv.x.round(), uv.y.round());
        (u >= 0.0 && v >= 0.0 && u < f64::from(self.width) && v < f64::from(self.height))
            .then_some((u as u32, v as u32))
    }

    /// Camera-frame point at pixel centre (u, v) with metric depth z.
    pub fn back_project(&self, u: f64, v: f64, z: f64) -> Point3<f64> {
        Point3::new((u - self.cx) * z / self.fx, (v - self.cy) * z / self.fy, z)
    }

    /// Intrinsics of the same camera after resizing the image by `scale`.
    pub fn scaled(&self, scale: f64) -> Self {
        Self {
            width: (f64::from(self.width) * scale).round() as u32,
            height: (f64::from(self.height) * scale).round() as u32,
            fx: self.fx * scale,
            fy: self.fy * scale,
            cx: (self.cx + 0.5) * scale - 0.5,
            cy: (self.cy + 0.5) * scale - 0.5,
        }
    }

    /// Largest image side accepted, pixels: beyond any RGB-D sensor (8K), and it bounds the
    /// buffers a config can ask for.
    pub const MAX_SIDE: u32 = 8192;
    /// Fields of view accepted, degrees: a pinhole model stops describing lenses past
    /// ~170°, and below 1° a focal length is most likely a typo (e.g. `fx: 1e308`).
    const FOV_DEG: (f64, f64) = (1.0, 170.0);

    /// Pixels in one image.
    pub fn pixel_count(&self) -> usize {
        self.width as usize * self.height as usize
    }
}

impl Validate for CameraIntrinsics {
    /// Checks that the values describe a usable camera.
    fn validate(&self) -> Result<(), FieldError> {
        let finite_positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(FieldError::new(
                    name,
                    format!("must be finite and > 0, got {v}"),
                ))
            }
        };
        finite_positive("fx", self.fx)?;
        finite_positive("fy", self.fy)?;
        for (name, side) in [("width", self.width), ("height", self.height)] {
            if side == 0 || side > Self::MAX_SIDE {
                return Err(FieldError::new(
                    name,
                    format!(
                        "image size {}x{} is outside 1..={} pixels a side",
                        self.width,
                        self.height,
                        Self::MAX_SIDE
                    ),
                ));
            }
        }
        for (name, focal, side) in [("fx", self.fx, self.width), ("fy", self.fy, self.height)] {
            let fov_deg = 2.0 * (f64::from(side) / (2.0 * focal)).atan().to_degrees();
            if !(Self::FOV_DEG.0..=Self::FOV_DEG.1).contains(&fov_deg) {
                return Err(FieldError::new(
                    name,
                    format!(
                        "{focal} px gives a {fov_deg:.3}° field of view over {side} px, outside \
                         the {}°..{}° a pinhole RGB-D camera has",
                        Self::FOV_DEG.0,
                        Self::FOV_DEG.1
                    ),
                ));
            }
        }
        for (name, v, limit) in [("cx", self.cx, self.width), ("cy", self.cy, self.height)] {
            if !v.is_finite() || v < 0.0 || v > f64::from(limit) {
                return Err(FieldError::new(
                    name,
                    format!("principal point {v} lies outside the image (0..{limit})"),
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn xtion() -> CameraIntrinsics {
        CameraIntrinsics::hsr_xtion()
    }

    #[test]
    fn project_then_back_project_is_identity() {
        let cam = xtion();
        let p = Point3::new(0.12, -0.07, 0.83);
        let uv = cam.project(&p).unwrap();
        let q = cam.back_project(uv.x, uv.y, p.z);
        assert!((p - q).norm() < 1e-12);
    }

    #[test]
    fn principal_point_maps_to_optical_axis() {
        let cam = xtion();
        let p = cam.back_project(cam.cx, cam.cy, 2.0);
        assert_eq!((p.x, p.y, p.z), (0.0, 0.0, 2.0));
        assert_eq!(cam.pixel_of(&Point3::new(0.0, 0.0, 1.0)), Some((320, 240)));
    }

    #[test]
    fn invalid_intrinsics_name_the_field() {
        let mut cam = xtion();
        cam.fx = f64::NAN;
        let err = cam.validate().unwrap_err();
        assert_eq!(err.field, "fx");
        assert!(err.within("camera").to_string().contains("camera.fx"));
        let mut cam = xtion();
        cam.cx = 900.0;
        assert_eq!(cam.validate().unwrap_err().field, "cx");
    }

    #[test]
    fn sizes_and_focal_lengths_are_bounded() {
        let mut cam = xtion();
        cam.width = 4_000_000_000;
        assert_eq!(cam.validate().unwrap_err().field, "width");
        let mut cam = xtion();
        cam.fy = 1e308;
        let err = cam.validate().unwrap_err();
        assert!(
            err.field == "fy" && err.to_string().contains("field of view"),
            "{err}"
        );
        // The Xtion's 62° and a 2° telephoto are cameras; 0.5° is not.
        assert!(xtion().validate().is_ok());
        let mut cam = xtion();
        cam.fx = 640.0 / (2.0 * 1f64.to_radians().tan());
        assert!(cam.validate().is_ok());
        cam.fx *= 4.0;
        assert_eq!(cam.validate().unwrap_err().field, "fx");
    }
}
