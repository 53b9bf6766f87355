//! Grasp planning: from an object's estimated pose to ranked grasps that close the fingers
//! across the object's narrowest graspable extent (the paper's rule), checked for hand
//! collisions, contacts, force closure under friction and whole-body reach.
//!
//! Frames: the planner works in the world frame (z up, the table's top plane in the
//! scene); plans give `hand_palm_link` poses in the robot's base frame. Units: metres,
//! radians, kilograms, newtons. It depends on `densegrasp_core` and `robot_model` only.

#![warn(missing_docs)]

pub mod bench;
mod candidates;
mod closing;
mod config;
mod contacts;
mod error;
mod force_closure;
mod hand;
mod loads;
mod model;
mod obb;
mod obstacles;
mod overlap;
mod plan;
mod planner;
mod reach;
mod robust;
mod scene;
mod sections;
mod support;
mod world_pose;

pub use candidates::Candidate;
pub use config::{
    CandidateConfig, CheckConfig, PlannerConfig, ReachConfig, RobustConfig, ScoreConfig,
    SectionConfig,
};
pub use contacts::{find_contacts, ContactPair};
pub use error::{GraspError, Result};
pub use force_closure::{Contact, Friction};
pub use hand::HandModel;
pub use loads::{required_grip_force, shake_loads, HeldBody, Load};
pub use model::PreparedModel;
pub use obstacles::{HandPart, ObstacleKind};
pub use plan::{
    BodyPose, GraspPlan, PlanReport, PlanTiming, RejectReason, Rejection, ScoreTerms, Stage,
};
pub use planner::GraspPlanner;
pub use reach::{HsrReach, ReachEnvironment, ReachRequest};
pub use scene::PlanningScene;
pub use world_pose::WorldObjectPose;
