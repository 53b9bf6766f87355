//! Where the third-person camera stands: looking from a chosen direction at a set of world
//! points, at the smallest distance that keeps every one of them inside the picture.

use densegrasp_core::CameraIntrinsics;
use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};

/// Share of each half-side of the picture left free around the framed points.
const MARGIN: f64 = 0.08;

/// `world_from_camera` (OpenCV axes: x right, y down, z forward) of a camera looking along
/// `-from` (a direction from the scene towards the camera, not vertical) at the points'
/// bounding-box centre, world z up in the picture, as close as `camera` allows while every
/// point stays inside the picture with the margin.
pub fn frame_points(
    camera: &CameraIntrinsics,
    from: &Vector3<f64>,
    points: &[Point3<f64>],
) -> Isometry3<f64> {
    let forward = -from.normalize();
    let right = forward.cross(&Vector3::z()).normalize();
    let down = forward.cross(&right);
    let rotation = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[right, down, forward]));
    let (lo, hi) = points.iter().fold(
        (
            Vector3::repeat(f64::INFINITY),
            Vector3::repeat(f64::NEG_INFINITY),
        ),
        |(lo, hi), p| (lo.inf(&p.coords), hi.sup(&p.coords)),
    );
    let centre = if points.is_empty() {
        Vector3::zeros()
    } else {
        (lo + hi) / 2.0
    };
    // A point a (camera axes, relative to the centre) seen from distance s lies at
    // z = a.z + s; it is inside when |a.x| <= kx·z and |a.y| <= ky·z.
    let kx = (1.0 - MARGIN) * half_side(camera.cx, camera.width) / camera.fx;
    let ky = (1.0 - MARGIN) * half_side(camera.cy, camera.height) / camera.fy;
    let distance = points
        .iter()
        .map(|p| {
            let a = rotation.inverse() * (p.coords - centre);
            (a.x.abs() / kx - a.z).max(a.y.abs() / ky - a.z)
        })
        .fold(0.1, f64::max);
    Isometry3::from_parts(
        Translation3::from(centre - forward * distance),
        UnitQuaternion::from_rotation_matrix(&rotation),
    )
}

/// The distance in pixels from the principal point to the nearer image edge.
fn half_side(principal: f64, side: u32) -> f64 {
    principal.min(f64::from(side) - 1.0 - principal).max(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn framed_points_are_inside_the_picture_and_one_touches_the_margin() {
        let camera = CameraIntrinsics {
            width: 480,
            height: 360,
            fx: 400.0,
            fy: 400.0,
            cx: 239.5,
            cy: 179.5,
        };
        let points = [
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.2, -0.4, 0.7),
            Point3::new(0.3, 0.6, 1.3),
            Point3::new(0.9, 0.5, 0.0),
        ];
        let from = Vector3::new(0.5, -1.0, 0.6);
        let world_from_camera = frame_points(&camera, &from, &points);
        let camera_from_world = world_from_camera.inverse();
        let mut worst: f64 = 0.0;
        for p in &points {
            let px = camera.project(&(camera_from_world * p)).unwrap();
            let (u, v) = (
                (px.x - camera.cx) / camera.cx,
                (px.y - camera.cy) / camera.cy,
            );
            assert!(
                u.abs() <= 1.0 - MARGIN + 1e-9 && v.abs() <= 1.0 - MARGIN + 1e-9,
                "{px}"
            );
            worst = worst.max(u.abs()).max(v.abs());
        }
        assert!((worst - (1.0 - MARGIN)).abs() < 1e-6, "not tight: {worst}");
        // World up is up in the picture: a point above another projects to a smaller row.
        let low = camera
            .project(&(camera_from_world * Point3::new(0.6, 0.1, 0.2)))
            .unwrap();
        let high = camera
            .project(&(camera_from_world * Point3::new(0.6, 0.1, 0.9)))
            .unwrap();
        assert!(high.y < low.y);
        // It looks along -from.
        let axis = world_from_camera.rotation * Vector3::z();
        assert!((axis + from.normalize()).norm() < 1e-12);
    }
}
