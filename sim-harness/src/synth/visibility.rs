//! How much of an instance is seen: the paper's invisible surface percentage.

use densegrasp_core::{CameraIntrinsics, ObjectModel};
use nalgebra::Isometry3;

/// A model point counts as invisible when its depth and the measured depth differ by more
/// than this (DenseFusion's occlusion measure), metres.
pub const VISIBILITY_TOLERANCE: f64 = 0.02;

/// Share (in %) of the model's surface points that the frame does not show: projected with
/// the true pose `model_to_camera`, a point is invisible where it falls outside the image or
/// where |its depth − the measured depth| exceeds [`VISIBILITY_TOLERANCE`] (missing depth, 0,
/// counts as a mismatch).
pub fn invisible_surface_percentage(
    model: &ObjectModel,
    model_to_camera: &Isometry3<f64>,
    intrinsics: &CameraIntrinsics,
    measured_depth: &[f32],
) -> f64 {
    if model.points.is_empty() {
        return 100.0;
    }
    let invisible = model
        .points
        .iter()
        .filter(|p| {
            let q = model_to_camera * *p;
            match intrinsics.pixel_of(&q) {
                Some((u, v)) => {
                    let d = measured_depth[v as usize * intrinsics.width as usize + u as usize];
                    (q.z - f64::from(d)).abs() > VISIBILITY_TOLERANCE
                }
                None => true,
            }
        })
        .count();
    100.0 * invisible as f64 / model.points.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog::Catalog;

    fn cam() -> CameraIntrinsics {
        CameraIntrinsics::hsr_xtion()
    }

    #[test]
    fn sphere_against_a_wall_through_its_centre_matches_archimedes() {
        let catalog = Catalog::builtin().unwrap();
        let ball = catalog.by_name("distractor_ball").unwrap();
        let radius = ball.bbox.size().x / 2.0;
        let pose = Isometry3::translation(0.0, 0.0, 0.8);
        // A measured surface at the ball's centre depth: points more than 2 cm in front of or
        // behind it are invisible. On a sphere z is uniform over the surface (Archimedes), so
        // that share is 1 − 0.02 / r.
        let depth = vec![0.8f32; cam().pixel_count()];
        let expected = 100.0 * (1.0 - VISIBILITY_TOLERANCE / radius);
        let got = invisible_surface_percentage(ball, &pose, &cam(), &depth);
        assert!((got - expected).abs() < 3.0, "{got} vs {expected}");
        let far = vec![3.0f32; cam().pixel_count()];
        assert_eq!(
            invisible_surface_percentage(ball, &pose, &cam(), &far),
            100.0
        );
        let outside = Isometry3::translation(5.0, 0.0, 0.8);
        assert_eq!(
            invisible_surface_percentage(ball, &outside, &cam(), &depth),
            100.0
        );
    }
}
