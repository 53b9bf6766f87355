//! The 60-grasp protocol of the paper: table configurations, attempts, judging and the report.

mod config;
mod error;
mod judge;
mod picture;
mod poses;
mod report;
mod runner;
mod table;

pub use config::{PoseNoise, PoseSourceKind, ProtocolConfig};
pub use error::ProtocolError;
pub use judge::{Judge, JudgeConfig, JudgeKind, TrueBody, TrueWorld, Verdict};
pub use poses::{load_estimator, Poses};
pub use report::{AttemptRecord, FailureReason, ProtocolReport};
pub use runner::run_protocol;
pub use table::{best_plan, observe_posture, table_top, world_cloud, Observation, SimTable};
