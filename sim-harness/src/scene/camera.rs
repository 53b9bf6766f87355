//! The head camera's pose: world-from-camera, OpenCV optical axes (x right, y down, z forward).

use densegrasp_core::{CameraIntrinsics, FieldError};
use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};

use super::config::CameraConfig;
use super::SceneError;

/// One choice of the camera's free parameters (angles in radians).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraChoice {
    /// The point looked at, world frame, metres.
    pub target: Point3<f64>,
    /// Distance from the camera to `target`, metres.
    pub distance: f64,
    /// Angle of the optical axis below the horizontal, radians (0 < tilt < π/2 looks down).
    pub tilt: f64,
    /// Horizontal direction the camera looks along, radians about world z (0: along +x,
    /// from the robot's side).
    pub azimuth: f64,
    /// Turn of the camera about the world vertical after aiming at `target`, radians
    /// (0: `target` at the image centre).
    pub pan_offset: f64,
}

impl CameraChoice {
    /// World-from-camera pose: the camera sits `distance` from `target`, looking down at it
    /// with `tilt` below the horizon from direction `azimuth` (0: from −x, the robot's side),
    /// then turned by `pan_offset` about the world vertical.
    pub fn world_from_camera(&self) -> Isometry3<f64> {
        let horizontal = Vector3::new(self.azimuth.cos(), self.azimuth.sin(), 0.0);
        let towards_target = horizontal * self.tilt.cos() - Vector3::z() * self.tilt.sin();
        let position = self.target - towards_target * self.distance;
        let pan = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), self.pan_offset);
        let forward = pan * towards_target;
        let right = forward.cross(&Vector3::z()).normalize();
        let down = forward.cross(&right);
        let rotation =
            Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[right, down, forward]));
        Isometry3::from_parts(
            Translation3::from(position.coords),
            UnitQuaternion::from_rotation_matrix(&rotation),
        )
    }
}

/// Checks that every camera the config allows sees the table: the look-at point (the table
/// centre at the extremes of the pan offset) must fall inside the image.
pub fn check_camera_sees_table(
    config: &CameraConfig,
    intrinsics: &CameraIntrinsics,
    table_centre: Point3<f64>,
) -> Result<(), SceneError> {
    for pan_deg in config.pan_offset_deg {
        for tilt_deg in config.tilt_deg {
            let choice = CameraChoice {
                target: table_centre,
                distance: config.distance[0],
                tilt: tilt_deg.to_radians(),
                azimuth: 0.0,
                pan_offset: pan_deg.to_radians(),
            };
            let in_camera = choice.world_from_camera().inverse() * table_centre;
            if intrinsics.pixel_of(&in_camera).is_none() {
                return Err(SceneError::from(FieldError::new(
                    "camera.pan_offset_deg",
                    format!(
                        "a head turned {pan_deg}° away from the table centre cannot see the table \
                         (the centre falls outside the {}×{} image)",
                        intrinsics.width, intrinsics.height
                    ),
                )));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn camera_looks_at_its_target_from_its_distance_and_tilt() {
        let target = Point3::new(0.9, 0.1, 0.72);
        let choice = CameraChoice {
            target,
            distance: 0.8,
            tilt: 40f64.to_radians(),
            azimuth: 0.3,
            pan_offset: 0.0,
        };
        let pose = choice.world_from_camera();
        let in_camera = pose.inverse() * target;
        assert!(in_camera.x.abs() < 1e-12 && in_camera.y.abs() < 1e-12);
        assert!((in_camera.z - 0.8).abs() < 1e-12);
        let height = pose.translation.z - target.z;
        assert!((height - 0.8 * 40f64.to_radians().sin()).abs() < 1e-12);
        // Image "down" (camera y) has a downward world component; "right" is horizontal.
        let r = pose.rotation.to_rotation_matrix();
        assert!(r.matrix().column(1).z < 0.0);
        assert!(r.matrix().column(0).z.abs() < 1e-12);
        assert!((r.matrix().determinant() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_head_turned_away_is_rejected_naming_the_field() {
        let mut config = crate::scene::SceneConfig::default().camera;
        let centre = Point3::new(0.9, 0.0, 0.72);
        check_camera_sees_table(&config, &CameraIntrinsics::hsr_xtion(), centre).unwrap();
        config.pan_offset_deg = [-5.0, 90.0];
        let err = check_camera_sees_table(&config, &CameraIntrinsics::hsr_xtion(), centre)
            .unwrap_err()
            .to_string();
        assert!(err.contains("camera.pan_offset_deg"), "{err}");
    }
}
