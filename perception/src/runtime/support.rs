//! How much of a posed model the object's mask accounts for. A pose fitted to a small patch of
//! a larger surface explains that patch well; what gives it away is the rest of the model,
//! which faces the camera where the depth shows no such object: beside the mask, at the
//! model's depth or behind it. Model points hidden behind something nearer, or without depth,
//! say nothing.

use nalgebra::Isometry3;

use crate::runtime::depth_fit::FitModel;
use densegrasp_core::RgbdFrame;

/// The share of the posed model's camera-facing points that land inside `mask` (row-major on
/// the frame's grid), among those that land inside it or on pixels the mask leaves out where
/// the depth is not nearer than the model by more than `occlusion_margin` metres; 1 when no
/// model point can be judged.
pub fn mask_support(
    model: &FitModel,
    pose: &Isometry3<f64>,
    frame: &RgbdFrame,
    mask: &[bool],
    occlusion_margin: f64,
) -> f64 {
    let width = frame.width() as usize;
    let centre = pose * model.centroid();
    let (mut inside, mut outside) = (0usize, 0usize);
    for (p, n) in model.points().iter().zip(model.normals()) {
        let c = pose * p;
        // The model's normals are unsigned: outward is away from its centroid.
        let mut normal = pose.rotation * n;
        if normal.dot(&(c - centre)) < 0.0 {
            normal = -normal;
        }
        if normal.dot(&c.coords) >= 0.0 {
            continue; // faces away from the camera
        }
        let Some((u, v)) = frame.intrinsics.pixel_of(&c) else {
            continue;
        };
        let i = v as usize * width + u as usize;
        let depth = f64::from(frame.depth[i]);
        if mask[i] {
            inside += 1;
        } else if depth > 0.0 && depth > c.z - occlusion_margin {
            outside += 1;
        }
    }
    match inside + outside {
        0 => 1.0,
        judged => inside as f64 / judged as f64,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::ModelPoints;
    use densegrasp_core::CameraIntrinsics;
    use nalgebra::{Point3, Translation3, Vector3};

    /// A 6 cm cube's surface, 41 × 41 points per face.
    fn cube() -> FitModel {
        let mut points = Vec::new();
        for axis in 0..3 {
            for side in [-0.03, 0.03] {
                for a in 0..41 {
                    for b in 0..41 {
                        let mut p = Vector3::zeros();
                        p[axis] = side;
                        p[(axis + 1) % 3] = -0.03 + 0.0015 * a as f64;
                        p[(axis + 2) % 3] = -0.03 + 0.0015 * b as f64;
                        points.push(Point3::from(p));
                    }
                }
            }
        }
        points.dedup();
        FitModel::new(ModelPoints::new("cube", points).unwrap())
    }

    /// A flat wall at `wall` metres, and the pixels of the cube's front face at 0.5 m (its
    /// front 3 cm nearer, the mask 0.5 mm wider so that its edge points fall inside), with
    /// the cube drawn into the depth.
    fn scene(wall: f32) -> (RgbdFrame, Vec<bool>, Isometry3<f64>) {
        let cam = CameraIntrinsics::hsr_xtion();
        let (w, h) = (cam.width as usize, cam.height as usize);
        let pose = Isometry3::from_parts(Translation3::new(0.0, 0.0, 0.5), Default::default());
        let mut depth = vec![wall; w * h];
        let mut mask = vec![false; w * h];
        for v in 0..h {
            for u in 0..w {
                let ray = cam.back_project(u as f64, v as f64, 1.0);
                let (x, y) = (ray.x * 0.47, ray.y * 0.47);
                if x.abs() <= 0.0305 && y.abs() <= 0.0305 {
                    depth[v * w + u] = 0.47;
                    mask[v * w + u] = true;
                }
            }
        }
        (
            RgbdFrame::new(cam, vec![0; 3 * w * h], depth).unwrap(),
            mask,
            pose,
        )
    }

    #[test]
    fn a_mask_that_shows_the_whole_visible_face_supports_the_pose() {
        let (frame, mask, pose) = scene(1.0);
        let s = mask_support(&cube(), &pose, &frame, &mask, 0.01);
        assert!(s > 0.95, "support {s}");
    }

    #[test]
    fn a_mask_of_a_quarter_of_the_face_on_a_continuing_surface_does_not() {
        // The cube's face continues as a wall at its own depth: only the mask's quarter of it
        // is the object; the model points beside it meet the wall, not a nearer occluder.
        let (frame, full, pose) = scene(0.47);
        let w = frame.width() as usize;
        let (cx, cy) = (frame.intrinsics.cx, frame.intrinsics.cy);
        let quarter: Vec<bool> = full
            .iter()
            .enumerate()
            .map(|(i, &m)| m && ((i % w) as f64) < cx && ((i / w) as f64) < cy)
            .collect();
        let s = mask_support(&cube(), &pose, &frame, &quarter, 0.01);
        // The front face's points split four ways; the quarter shows about a quarter.
        assert!((0.15..0.4).contains(&s), "support {s}");
    }

    #[test]
    fn model_points_behind_a_nearer_occluder_are_not_held_against_it() {
        let (mut frame, full, pose) = scene(1.0);
        let w = frame.width() as usize;
        let cx = frame.intrinsics.cx;
        // An occluder at 0.3 m covers the left half of the face: the mask keeps the right half.
        let mut half = full.clone();
        for (i, m) in half.iter_mut().enumerate() {
            if ((i % w) as f64) < cx {
                *m = false;
                if full[i] {
                    frame.depth[i] = 0.3;
                }
            }
        }
        let s = mask_support(&cube(), &pose, &frame, &half, 0.01);
        assert!(s > 0.95, "support {s}");
    }
}
