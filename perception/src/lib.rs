//! Perception: the workspace's shared value types (camera, RGB-D frame, object model, pose),
//! mesh and dataset I/O, and (later) the DenseFusion runtime and pose metrics.
//!
//! Conventions (DESIGN.md §2): metres and radians inside; camera frame is OpenCV's
//! (x right, y down, z forward); a pose maps model coordinates into the camera frame (m2c).

pub mod atomic;
pub mod bop;
pub mod camera;
pub mod error;
pub mod frame;
pub mod linemod;
pub mod mesh;
pub mod mesh_io;
pub mod metrics;
pub mod object;
pub mod pose;
pub mod raster;
pub mod runtime;
pub mod ycbv;

pub use camera::CameraIntrinsics;
pub use error::PerceptionError;
pub use frame::RgbdFrame;
pub use mesh::{Mesh, Texture};
pub use object::{Aabb, ContinuousSymmetry, ObjectModel, Symmetry};
pub use pose::ObjectPose;
