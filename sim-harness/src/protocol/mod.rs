//! The 60-grasp protocol of the paper: table configurations, attempts, judging and the report.

pub mod config;
pub mod judge;
pub mod picture;
pub mod report;
pub mod runner;
pub mod table;

pub use config::{PoseNoise, PoseSourceKind, ProtocolConfig};
pub use judge::{Judge, JudgeConfig, TrueBody, TrueWorld, Verdict};
pub use report::{AttemptRecord, FailureReason, ProtocolReport};
pub use runner::{load_estimator, run_protocol, Poses, ProtocolError};
pub use table::{Observation, SimTable};
