//! Where object poses come from: an oracle in the world frame, or camera-frame estimates
//! (`perception::ObjectPose`) with the camera's world pose. The planner sees one trait.

use nalgebra::Isometry3;
use perception::ObjectPose;

use crate::error::{GraspError, Result};

/// An object's model frame in the world frame (z up), with the estimator's confidence.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldObjectPose {
    pub obj_id: u32,
    /// model → world.
    pub pose: Isometry3<f64>,
    pub score: f64,
}

impl WorldObjectPose {
    /// Rejects NaN or infinite entries and a rotation that is not unit length.
    pub fn validate(&self) -> Result<()> {
        let bad = |field: &str, message: &str| GraspError::InvalidPose {
            obj_id: self.obj_id,
            field: field.to_owned(),
            message: message.to_owned(),
        };
        if !self.pose.translation.vector.iter().all(|v| v.is_finite()) {
            return Err(bad("translation", "contains NaN or infinity"));
        }
        let q = self.pose.rotation.coords;
        if !q.iter().all(|v| v.is_finite()) {
            return Err(bad("rotation", "contains NaN or infinity"));
        }
        if (q.norm() - 1.0).abs() > 1e-6 {
            return Err(bad("rotation", "quaternion is not unit length"));
        }
        if !self.score.is_finite() {
            return Err(bad("score", "is not finite"));
        }
        Ok(())
    }
}

/// A source of object poses in the world frame. Implemented by the oracle here and by the
/// perception pipeline's adapter (in a crate above grasp).
pub trait PoseSource {
    fn poses(&self) -> Result<Vec<WorldObjectPose>>;
}

/// Poses known in the world frame, e.g. the simulator's ground truth.
#[derive(Clone, Debug, Default)]
pub struct OraclePoses(pub Vec<WorldObjectPose>);

impl PoseSource for OraclePoses {
    fn poses(&self) -> Result<Vec<WorldObjectPose>> {
        self.0.iter().try_for_each(WorldObjectPose::validate)?;
        Ok(self.0.clone())
    }
}

/// Camera-frame estimates (BOP's m2c) and the camera's pose in the world.
#[derive(Clone, Debug)]
pub struct CameraFramePoses {
    /// camera → world.
    pub camera_in_world: Isometry3<f64>,
    pub poses: Vec<ObjectPose>,
}

impl PoseSource for CameraFramePoses {
    fn poses(&self) -> Result<Vec<WorldObjectPose>> {
        let camera = WorldObjectPose {
            obj_id: 0,
            pose: self.camera_in_world,
            score: 1.0,
        };
        camera.validate().map_err(|_| {
            GraspError::invalid(
                "camera_in_world",
                "contains NaN, infinity or a non-unit rotation",
            )
        })?;
        self.poses
            .iter()
            .map(|p| {
                p.validate()?;
                let world = WorldObjectPose {
                    obj_id: p.obj_id,
                    pose: self.camera_in_world * p.pose,
                    score: p.score,
                };
                world.validate()?;
                Ok(world)
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Point3, Vector3};

    #[test]
    fn camera_frame_poses_land_where_the_oracle_says() {
        let camera = Isometry3::new(Vector3::new(0.3, -0.1, 1.2), Vector3::new(2.0, 0.1, -0.4));
        let world = Isometry3::new(Vector3::new(0.8, 0.2, 0.75), Vector3::new(0.0, 0.0, 1.1));
        let m2c = camera.inverse() * world;
        let source = CameraFramePoses {
            camera_in_world: camera,
            poses: vec![ObjectPose::new(4, m2c, 0.9).unwrap()],
        };
        let got = source.poses().unwrap();
        let p = Point3::new(0.01, 0.02, 0.03);
        assert_eq!(got[0].obj_id, 4);
        assert!((got[0].pose * p - world * p).norm() < 1e-12);
    }

    #[test]
    fn nan_pose_is_a_typed_error() {
        let mut pose = Isometry3::identity();
        pose.translation.vector.y = f64::NAN;
        let source = OraclePoses(vec![WorldObjectPose {
            obj_id: 7,
            pose,
            score: 1.0,
        }]);
        match source.poses() {
            Err(GraspError::InvalidPose {
                obj_id: 7, field, ..
            }) => assert_eq!(field, "translation"),
            other => panic!("expected InvalidPose, got {other:?}"),
        }
    }
}
