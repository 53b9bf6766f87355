//! The ROS 2 action protocol, server side: goals accepted or rejected, executed, canceled and
//! ended as ROS 2 defines it ([`goals`]), over services that answer every RMW ([`server`]).

pub mod goals;
mod server;

pub use server::{ActionQos, ActionServer, NewGoal};
