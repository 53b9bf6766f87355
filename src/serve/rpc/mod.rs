//! ROS 2 services on DDS for every RMW at once: requests are read in whichever request/reply
//! convention each one arrives in (Fast DDS, Cyclone DDS, the basic mapping by override) and
//! answered in the same one. Built on RustDDS directly, because ros2-client fixes one
//! convention per service and cannot set a reply's `related_sample_identity` per request.

pub mod convention;
pub mod raw;
pub mod service;

pub use convention::{Convention, Policy};
pub use raw::{RawAdapter, RawSample};
pub use service::{Requester, ServiceError, ServiceNames, ServiceServer};
