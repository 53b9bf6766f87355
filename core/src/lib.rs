//! The value types every densegrasp stage shares — object model, pose, mesh, camera
//! intrinsics, RGB-D frame, table, placed shape — and the workspace's one YAML config
//! loader, atomic file writer, seed mixer and quantile.
//!
//! Conventions, stated once: metres, radians, seconds and kilograms inside; the camera frame
//! is OpenCV's (x right, y down, z forward); a pose maps model coordinates into the camera
//! frame (BOP's m2c) and poses are named `a_from_b` (b → a); quaternions are serialised
//! (w, x, y, z). Bad input is an error that names the file and the field.

#![warn(missing_docs)]

mod aabb;
mod atomic;
mod camera;
pub mod config;
mod error;
mod frame;
mod mesh;
mod object;
mod placed;
mod pose;
mod resting;
mod seed;
mod staged;
mod stats;
mod table;
pub mod testing;
mod uncertainty;

pub use aabb::Aabb;
pub use atomic::write_atomic;
pub use camera::CameraIntrinsics;
pub use error::{DataError, FieldError, Result};
pub use frame::RgbdFrame;
pub use mesh::{farthest_pair_distance, Mesh, Texture};
pub use object::{check_table_top_scale, ContinuousSymmetry, ObjectModel, Symmetry};
pub use placed::PlacedShape;
pub use pose::{
    isometry_from_rt, isometry_is_finite, quaternion_from_wxyz, quaternion_wxyz,
    rotation_row_major, ObjectPose, PoseRecord,
};
pub use resting::{
    centre_of_mass, convex_hull_2d, plane_axes, stable_faces, strictly_inside, RestingFace,
};
pub use seed::mix;
pub use staged::{check_output_file, sibling_path, StagedDir};
pub use stats::quantile;
pub use table::Table;
pub use uncertainty::{fuse_estimates, PoseUncertainty};
