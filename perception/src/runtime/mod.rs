//! DenseFusion on ONNX Runtime: load a model folder (docs/model-contract.md), check its
//! tensors against the manifest, and run segmentation → per-object crops and points → one
//! batched estimator call → K refinement iterations → optionally a fit to the observed depth;
//! optionally the depth's regions in place of the network's masks (`regions`).

mod class_scores;
mod decide;
mod depth_fit;
mod detection;
mod library;
mod manifest;
mod masks;
mod model;
mod not_found;
mod pipeline;
mod preprocess;
mod regions;
mod support;
mod uncertainty;

pub use depth_fit::{fit_to_depth, DepthFitConfig, FitModel, DEFAULT_REJECT_ABOVE};
pub use detection::{Detection, FoundPose};
pub use library::{find_onnxruntime, ORT_DYLIB_VAR};
pub use manifest::Manifest;
pub use model::{DenseFusionModel, RuntimeConfig};
pub use not_found::NotFound;
pub use pipeline::{FrameEstimate, PoseEstimator, StageTimings};
pub use regions::{Proposal, RegionConfig, Regions};
pub use support::mask_support;
