//! Grasp planning: from an object's estimated pose to ranked grasps that close the fingers
//! across the object's narrowest graspable extent (the paper's rule), checked for hand
//! collisions, contacts, force closure under friction and whole-body reach.
//!
//! Frames: the planner works in the world frame (z up, the table's top plane in the
//! scene); plans give `hand_palm_link` poses in the robot's base frame. Units: metres,
//! radians, kilograms, newtons.

pub mod bench;
pub mod candidates;
pub mod closing;
pub mod config;
pub mod contacts;
pub mod error;
pub mod force_closure;
pub mod hand;
pub mod loads;
pub mod model;
pub mod obb;
pub mod obstacles;
pub mod plan;
pub mod planner;
pub mod pose_source;
pub mod reach;
pub mod scene;
pub mod support;

pub use candidates::Candidate;
pub use config::PlannerConfig;
pub use error::{GraspError, Result};
pub use hand::HandModel;
pub use obstacles::Obstacle;
pub use plan::{
    BodyPose, GraspPlan, PlanReport, PlanTiming, RejectReason, Rejection, ScoreTerms, Stage,
};
pub use planner::GraspPlanner;
pub use pose_source::{CameraFramePoses, OraclePoses, PoseSource, WorldObjectPose};
pub use reach::{HsrReach, ReachEnvironment, ReachRequest};
pub use scene::{Scene, Table};
