//! Perception: RGB-D frames in, object poses out. DenseFusion on ONNX Runtime (segmentation,
//! per-pixel fusion of colour and geometry, the most confident pixel's pose, iterative
//! refinement) and the depth fit after it; the pose metrics of the field (ADD, ADD-S, the
//! YCB-Video AUC); and the readers and writers of meshes and datasets (BOP, YCB-Video).
//!
//! The value types it works on (camera, frame, object model, pose) are `densegrasp_core`'s.

#![warn(missing_docs)]

pub mod bop;
pub mod mesh_io;
pub mod metrics;
pub mod raster;
pub mod runtime;
pub mod ycbv;
