//! DenseFusion on ONNX Runtime: load a model folder (docs/model-contract.md), check its
//! tensors against the manifest, and run segmentation → per-object crops and points → one
//! batched estimator call → K refinement iterations → optionally a fit to the observed depth.

pub mod depth_fit;
pub mod library;
pub mod manifest;
pub mod masks;
pub mod model;
pub mod pipeline;
pub mod preprocess;

pub use depth_fit::DepthFitConfig;
pub use library::{find_onnxruntime, ORT_DYLIB_VAR};
pub use manifest::Manifest;
pub use model::{DenseFusionModel, RuntimeConfig};
pub use pipeline::{Detection, FoundPose, FrameEstimate, PoseEstimator, StageTimings};
