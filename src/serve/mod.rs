//! `densegrasp serve`: a ROS 2 node offering the `/densegrasp/pick` action (docs/ros2.md).
//!
//! The ROS layer ([`server`]) drives a [`pipeline::PickPipeline`] stage by stage on one worker
//! thread ([`worker`], [`run`]); world sources implement the pipeline: [`sim`] (the simulated
//! table) and [`topics`] (a real camera's topics in, planned motion out). The action protocol
//! ([`action`]) runs over services that answer each RMW in its own convention ([`rpc`]).

mod action;
mod admission;
mod camera;
mod client;
mod codes;
mod components;
mod config;
mod error;
mod hsr;
pub mod msgs;
mod node;
mod pipeline;
pub mod rpc;
mod run;
mod server;
mod sim;
mod topics;
mod visuals;
mod worker;

pub use admission::validate_goal;
pub use client::{PickClient, PickOutcome};
pub use codes::{ErrorCode, Stage};
pub use components::topics_components;
pub use config::{
    BusyPolicy, ServerConfig, ServiceMappingName, SimConfig, TopicsConfig, WorldConfig,
};
pub use error::ServeError;
pub use hsr::hsr;
pub use node::{
    new_context, new_node, node_on, run_node, spin, until_matched, MakePipeline, NodeThread,
};
pub use pipeline::{
    Detection, Detections, GraspPlan, JointMotion, MotionStep, Perceived, Perception, PickPipeline,
    StageError, StageResult, Target,
};
pub use sim::{SimPipeline, WorldError};
pub use topics::{Estimated, FrameEstimator, MotionPlanner, TopicsPipeline};
pub use visuals::{private_topic, DETECTIONS};
