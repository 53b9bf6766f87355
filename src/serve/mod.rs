//! `densegrasp serve`: a ROS 2 node offering the `/densegrasp/pick` action (docs/ros2.md).
//!
//! The ROS layer ([`server`]) drives a [`pipeline::PickPipeline`] stage by stage on one worker
//! thread ([`worker`], [`run`]); world sources implement the pipeline: [`sim`] (the simulated
//! table) and [`topics`] (a real camera's topics in, planned motion out).

pub mod admission;
pub mod camera;
pub mod client;
pub mod codes;
pub mod components;
pub mod config;
pub mod hsr;
pub mod msgs;
pub mod node;
pub mod pipeline;
pub mod run;
pub mod server;
pub mod sim;
pub mod topics;
pub mod worker;
