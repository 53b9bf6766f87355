//! The 60-grasp protocol of the paper: table configurations, attempts, judging and the report.

mod arm_path;
mod config;
mod error;
mod judge;
mod physics_judge;
mod picture;
mod poses;
mod replay;
mod report;
mod runner;
mod second_look;
mod showcase;
mod story;
mod table;
mod true_world;

pub use config::{LookFrom, PoseNoise, PoseSourceKind, ProtocolConfig, SecondLookConfig};
pub use error::ProtocolError;
pub use judge::{Evidence, Judge, JudgeConfig, JudgeKind, Verdict};
pub use physics_judge::{PhysicsJudge, PhysicsVerdict};
pub use picture::{GraspSketch, Weighed};
pub use poses::{load_estimator, Poses};
pub use replay::{BodyRecord, ExecutedPlan, PadBox, PalmPoses, PlacedObject};
pub use report::{
    Agreement, AttemptRecord, Disagreement, FailureReason, Opinion, ProtocolReport,
    SecondLookRecord, View,
};
pub use runner::run_protocol;
pub use showcase::{Showcase, Showing, Shown, ThirdPerson, Which, ANIMATION_FPS, RECORDING_RATE};
pub use story::{tell, Attempted, Still, Story};
pub use table::{
    best_plan, observe_posture, table_top, world_cloud, ChosenPlan, Executed, Observation, SimTable,
};
pub use true_world::{TrueBody, TrueWorld};
