//! The planner's input pose: an object's model frame in the world frame.

use densegrasp_core::PoseUncertainty;
use nalgebra::Isometry3;

use crate::error::{GraspError, Result};

/// An object's model frame in the world frame (z up), with the estimator's confidence.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldObjectPose {
    /// BOP id of the object; the planner must have its model.
    pub obj_id: u32,
    /// model → world.
    pub pose: Isometry3<f64>,
    /// The estimator's confidence (1 for ground truth); the planner only checks it is finite.
    pub score: f64,
    /// The pose's error covariance, world frame ([`PoseUncertainty::EXACT`] for ground truth).
    pub uncertainty: PoseUncertainty,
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
        if let Err(e) = self.uncertainty.validate() {
            return Err(bad(&format!("uncertainty.{}", e.field), &e.message));
        }
        Ok(())
    }
}
