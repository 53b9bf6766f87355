//! The BOP dataset format (thodan/bop_toolkit `docs/bop_datasets_format.md`; ARCHITECTURE.md):
//! millimetres in the files, metres in memory. Writers are atomic per file, and a dataset
//! appears under its name only once complete.
//!
//! ```no_run
//! use perception::bop::{
//!     write_models, BopDataset, CameraInfo, DatasetWriter, GtInfo, GtInstance, IfExists,
//!     ImageRecord, InstanceMasks, ModelLoading,
//! };
//! # fn demo(frame: densegrasp_core::RgbdFrame, pose: nalgebra::Isometry3<f64>,
//! #         masks: InstanceMasks, models: Vec<densegrasp_core::ObjectModel>)
//! #         -> densegrasp_core::Result<()> {
//! let camera = CameraInfo { intrinsics: frame.intrinsics, depth_scale: 0.1 };
//! let writer = DatasetWriter::create("data/synth", &camera, IfExists::Refuse)?;
//! writer.write_models(&models)?;
//! let mut scene = writer.scene("train_synt", 0)?;
//! let info = GtInfo::from_masks(&masks.full, &masks.visible, &frame.depth, frame.width());
//! scene.add_image(
//!     0,
//!     &ImageRecord {
//!         frame: &frame,
//!         depth_scale: 0.1,
//!         camera_from_world: None,
//!         instances: &[GtInstance { obj_id: 1, pose }],
//!         infos: &[info],
//!         masks: &[masks],
//!     },
//! )?;
//! scene.finish()?;
//! let root = writer.finish()?; // data/synth.partial → data/synth
//!
//! let dataset = BopDataset::open(&root)?;
//! for split in dataset.splits() {
//!     for &scene_id in dataset.scene_ids(split)? {
//!         let scene = dataset.scene(split, scene_id)?;
//!         for im_id in scene.image_ids() {
//!             let frame = scene.load_frame(im_id)?; // depth in metres
//!             let masks = scene.load_masks(im_id)?;
//!             let gt = &scene.gt[&im_id];
//!         }
//!     }
//! }
//! let models = dataset.load_models(&ModelLoading { n_points: 500, seed: 7, density: 1000.0 })?;
//! # Ok(()) }
//! ```

mod camera;
mod geometry;
mod gt;
mod images;
mod json;
mod layout;
mod models;
mod reader;
mod writer;

pub use camera::{CameraInfo, SceneCamera};
pub use gt::{GtInfo, GtInstance, MIN_VISIB_FRACT};
pub use layout::{image_file_name, mask_file_name, scene_dir_name};
pub use models::{load_models, model_file_name, write_models, ModelInfo, ModelLoading, ModelsInfo};
pub use reader::{BopDataset, BopScene};
pub use writer::{DatasetWriter, IfExists, ImageRecord, InstanceMasks, SceneWriter};

#[cfg(test)]
mod tests;
