//! The 60-grasp protocol of the paper: table configurations, attempts, judging and the report.

mod arm_path;
mod config;
mod error;
mod judge;
mod physics_judge;
mod picture;
mod poses;
mod report;
mod runner;
mod second_look;
mod table;
mod true_world;

pub use config::{PoseNoise, PoseSourceKind, ProtocolConfig};
pub use error::ProtocolError;
pub use judge::{Judge, JudgeConfig, JudgeKind, Verdict};
pub use physics_judge::{PhysicsJudge, PhysicsVerdict};
pub use poses::{load_estimator, Poses};
pub use report::{Agreement, AttemptRecord, Disagreement, FailureReason, Opinion, ProtocolReport};
pub use runner::run_protocol;
pub use second_look::{SecondLookConfig, SecondLookRecord};
pub use table::{
    best_plan, observe_posture, table_top, world_cloud, Executed, Observation, SimTable,
};
pub use true_world::{TrueBody, TrueWorld};
