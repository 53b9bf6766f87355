//! What the pipeline says of one object: its pose and how it was reached, or why it was not
//! found.

use nalgebra::Isometry3;

use crate::runtime::not_found::NotFound;
use crate::runtime::preprocess::ObjectInput;
use densegrasp_core::{ObjectPose, PoseUncertainty};

/// A found object: the refined pose and what led to it.
#[derive(Clone, Debug, PartialEq)]
pub struct FoundPose {
    /// After the refinement iterations and the depth fit when it is on; `score` is the
    /// per-pixel confidence.
    pub pose: ObjectPose,
    /// The most confident per-pixel pose (before refinement).
    pub per_pixel: Isometry3<f64>,
    /// The pose after each refinement iteration.
    pub iterations: Vec<Isometry3<f64>>,
    /// The depth fit's score of `pose` (metres, lower is better), when the fit is on.
    pub depth_fit_score: Option<f64>,
    /// The share of the fitted model's camera-facing surface that the mask shows (of what the
    /// depth can judge: `mask_support`), when the fit is on.
    pub mask_support: Option<f64>,
    /// The covariance of `pose`'s error, camera frame (docs/robust-grasping.md).
    pub uncertainty: PoseUncertainty,
    /// The estimator's inputs (crop, points, choose) for parity checks.
    pub input: ObjectInput,
}

impl FoundPose {
    /// The networks' pose: after the last refinement iteration, before any depth fit.
    pub fn network_pose(&self) -> Isometry3<f64> {
        self.iterations.last().copied().unwrap_or(self.per_pixel)
    }
}

/// The outcome for one object of a frame: its pose, or why it was not found.
#[derive(Clone, Debug, PartialEq)]
pub struct Detection {
    /// BOP object id (as in the manifest).
    pub obj_id: u32,
    /// The object's name in the manifest.
    pub name: String,
    /// Pixels of the object's mask.
    pub mask_pixels: usize,
    /// The pose, or why the object was not found.
    pub result: std::result::Result<FoundPose, NotFound>,
    /// When the depth fit refused the object (`result` is [`NotFound::RejectedByDepthFit`]):
    /// what it refused, as it would have been found (the fitted pose with the networks'
    /// confidence as its score, the networks' poses, the fit's score); `None` otherwise.
    pub rejected: Option<FoundPose>,
}

impl Detection {
    /// The networks' poses of a found object or of one the depth fit refused; `None` when the
    /// networks gave no pose (no mask, no depth, not a pose).
    pub fn estimated(&self) -> Option<&FoundPose> {
        self.result.as_ref().ok().or(self.rejected.as_ref())
    }

    /// The networks' confidence (at the most confident pixel) of a found or refused object.
    pub fn confidence(&self) -> Option<f64> {
        self.estimated().map(|f| f.pose.score)
    }

    /// The depth fit's score (metres, lower is better) of a found or refused object, when the
    /// fit is on.
    pub fn depth_fit_score(&self) -> Option<f64> {
        self.estimated().and_then(|f| f.depth_fit_score)
    }
}
