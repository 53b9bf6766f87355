//! The pick pipeline as the server sees it: four stages it calls one at a time, checking for
//! cancel and the time limit between them. A world source (the simulated table, camera topics)
//! implements [`PickPipeline`]; the ROS layer knows nothing else about it.

use std::time::SystemTime;

use densegrasp_core::{Aabb, PoseUncertainty};
use nalgebra::Isometry3;

use super::codes::ErrorCode;

/// What a goal asks for: one named catalog object, or whichever is perceived best.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Target {
    Named(String),
    Any,
}

/// The name a goal uses for [`Target::Any`].
pub const ANY_OBJECT: &str = "any";

impl Target {
    pub fn from_goal_name(name: &str) -> Target {
        if name == ANY_OBJECT {
            Target::Any
        } else {
            Target::Named(name.to_owned())
        }
    }
}

/// One object found in a frame: its catalog name, pose (model → camera frame), confidence in
/// [0, 1], and its model's box (model frame).
#[derive(Clone, Debug, PartialEq)]
pub struct Detection {
    pub object_name: String,
    pub pose: Isometry3<f64>,
    pub score: f64,
    /// The pose's error covariance, camera frame.
    pub uncertainty: PoseUncertainty,
    pub bounds: Aabb,
}

/// Every object one look found, and when the frame was taken.
#[derive(Clone, Debug, PartialEq)]
pub struct Detections {
    pub stamp: SystemTime,
    pub objects: Vec<Detection>,
}

/// What the perceive stage saw (absent when there was no frame to look at) and the goal's
/// target among it, or why not.
#[derive(Clone, Debug, PartialEq)]
pub struct Perceived {
    pub detections: Option<Detections>,
    pub target: StageResult<Perception>,
}

/// The object the perceive stage chose: its name and pose (model → camera frame).
#[derive(Clone, Debug, PartialEq)]
pub struct Perception {
    pub object_name: String,
    pub object_pose: Isometry3<f64>,
    /// The pose's error covariance, camera frame.
    pub uncertainty: PoseUncertainty,
    /// Confidence of the pose, in [0, 1].
    pub confidence: f64,
}

/// The grasp the plan stage chose, with everything execute needs.
#[derive(Clone, Debug, PartialEq)]
pub struct GraspPlan {
    /// Hand pose at the grasp, camera frame.
    pub grasp_pose: Isometry3<f64>,
    /// Candidate quality; higher is better.
    pub score: f64,
    /// Joint names and waypoints of the whole motion (pre-grasp → grasp → lift), if the planner
    /// produced one; `topics` mode publishes it.
    pub motion: Option<JointMotion>,
}

/// A joint-space motion: waypoints (one position per joint) at times from the start.
#[derive(Clone, Debug, PartialEq)]
pub struct JointMotion {
    pub joint_names: Vec<String>,
    pub waypoints: Vec<(f64, Vec<f64>)>,
}

/// The three parts of execution, each one call so a cancel can land between them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MotionStep {
    Approach,
    Close,
    Lift,
}

/// Why a stage failed: a code from the fixed set and a message for people.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StageError {
    pub code: ErrorCode,
    pub message: String,
}

impl StageError {
    pub fn new(code: ErrorCode, message: impl Into<String>) -> Self {
        StageError {
            code,
            message: message.into(),
        }
    }
}

impl std::fmt::Display for StageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:?}: {}", self.code, self.message)
    }
}

pub type StageResult<T> = Result<T, StageError>;

/// A pick pipeline driven stage by stage. Calls run on one worker thread, in order; a call
/// may block for as long as its stage takes.
pub trait PickPipeline: Send {
    /// The catalog names goals may ask for.
    fn object_names(&self) -> Vec<String>;
    /// The camera's pose in the world (z up, the robot's base at the origin) when nothing
    /// else publishes it: the simulated table knows it; a real robot's TF tree has it.
    fn world_from_camera(&self) -> Option<Isometry3<f64>> {
        None
    }
    /// Looks at the scene: everything found, and the target among it.
    fn perceive(&mut self, target: &Target) -> Perceived;
    /// Chooses a grasp for the perceived object.
    fn plan(&mut self, perception: &Perception) -> StageResult<GraspPlan>;
    /// Runs one part of the motion.
    fn execute(&mut self, plan: &GraspPlan, step: MotionStep) -> StageResult<()>;
    /// Judges whether the object is held after the lift.
    fn verify(&mut self, plan: &GraspPlan) -> StageResult<()>;
}
