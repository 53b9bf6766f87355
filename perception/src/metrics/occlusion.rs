//! The paper's occlusion measure: the invisible surface percentage of an instance.

use nalgebra::{Isometry3, Point3};

use densegrasp_core::CameraIntrinsics;

/// A model point counts as invisible where its depth under the true pose differs from the
/// measured depth by more than this (the paper: 20 mm).
pub const VISIBILITY_TOLERANCE: f64 = 0.02;

/// Percentage (0–100) of `points` (object frame) that are invisible under `truth`: projected
/// outside the image, onto a pixel without depth, or more than 20 mm from the measured depth.
/// Back-facing points count as invisible too, as in the paper, so an unoccluded object is
/// near 50 %. `depth` is row-major metres on the grid of `intrinsics`; `None` without points.
pub fn invisible_surface_percentage(
    points: &[Point3<f64>],
    truth: &Isometry3<f64>,
    intrinsics: &CameraIntrinsics,
    depth: &[f32],
) -> Option<f64> {
    if points.is_empty() || depth.len() != intrinsics.pixel_count() {
        return None;
    }
    let invisible = points
        .iter()
        .filter(|p| {
            let q = truth * *p;
            match intrinsics.pixel_of(&q) {
                Some((u, v)) => {
                    let measured =
                        f64::from(depth[v as usize * intrinsics.width as usize + u as usize]);
                    measured <= 0.0 || (q.z - measured).abs() > VISIBILITY_TOLERANCE
                }
                None => true,
            }
        })
        .count();
    Some(100.0 * invisible as f64 / points.len() as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    fn camera() -> CameraIntrinsics {
        CameraIntrinsics {
            width: 64,
            height: 48,
            fx: 60.0,
            fy: 60.0,
            cx: 31.5,
            cy: 23.5,
        }
    }

    /// A flat square of points facing the camera at 1 m.
    fn square() -> Vec<Point3<f64>> {
        (0..10)
            .flat_map(|i| {
                (0..10)
                    .map(move |j| Point3::new(-0.1 + 0.02 * i as f64, -0.1 + 0.02 * j as f64, 0.0))
            })
            .collect()
    }

    #[test]
    fn fully_seen_plane_is_visible_and_an_occluder_hides_its_share() {
        let cam = camera();
        let truth = Isometry3::translation(0.0, 0.0, 1.0);
        let mut depth = vec![1.0f32; cam.pixel_count()];
        assert_eq!(
            invisible_surface_percentage(&square(), &truth, &cam, &depth),
            Some(0.0)
        );
        // An occluder 10 cm in front of the left half (x < 0 ⇔ u < 31.5).
        for v in 0..48 {
            for u in 0..32 {
                depth[v * 64 + u] = 0.9;
            }
        }
        assert_eq!(
            invisible_surface_percentage(&square(), &truth, &cam, &depth),
            Some(50.0)
        );
        // Within the 20 mm tolerance the point stays visible.
        let depth = vec![1.015f32; cam.pixel_count()];
        assert_eq!(
            invisible_surface_percentage(&square(), &truth, &cam, &depth),
            Some(0.0)
        );
    }

    #[test]
    fn points_outside_the_image_or_without_depth_are_invisible() {
        let cam = camera();
        let far_right = Isometry3::translation(10.0, 0.0, 1.0);
        let depth = vec![1.0f32; cam.pixel_count()];
        assert_eq!(
            invisible_surface_percentage(&square(), &far_right, &cam, &depth),
            Some(100.0)
        );
        let no_depth = vec![0.0f32; cam.pixel_count()];
        let truth = Isometry3::new(Vector3::new(0.0, 0.0, 1.0), Vector3::zeros());
        assert_eq!(
            invisible_surface_percentage(&square(), &truth, &cam, &no_depth),
            Some(100.0)
        );
        assert_eq!(
            invisible_surface_percentage(&[], &truth, &cam, &depth),
            None
        );
    }
}
