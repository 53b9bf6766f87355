//! Writing a BOP dataset: everything goes into `ROOT.partial` and is renamed to `ROOT` by
//! [`DatasetWriter::finish`], so an interrupted run never leaves a dataset that looks whole.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use nalgebra::Isometry3;

use super::camera::{validate_depth_scale, write_scene_camera, CameraInfo, SceneCamera};
use super::gt::{write_scene_gt, write_scene_gt_info, GtInfo, GtInstance};
use super::images::{write_depth, write_mask, write_rgb};
use super::layout;
use super::models::write_models;
use densegrasp_core::ObjectModel;
use densegrasp_core::ObjectPose;
use densegrasp_core::RgbdFrame;
use densegrasp_core::{sibling_path, DataError, Result};

/// What to do when the dataset folder already exists and is not empty.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IfExists {
    /// Fail at [`DatasetWriter::create`] when the folder exists and is not empty.
    Refuse,
    /// Replace it (at `finish`, after the new dataset is complete).
    Overwrite,
}

/// An instance's silhouettes, row-major on the image grid.
#[derive(Clone, Debug, PartialEq)]
pub struct InstanceMasks {
    /// The whole object as if nothing occluded it (`mask/`).
    pub full: Vec<bool>,
    /// The part that is visible (`mask_visib/`).
    pub visible: Vec<bool>,
}

/// One image and its annotations; `instances`, `infos` and `masks` are parallel (index =
/// BOP's GT id).
#[derive(Clone, Copy, Debug)]
pub struct ImageRecord<'a> {
    /// Colour, depth (metres, 0 = no measurement) and intrinsics of the image.
    pub frame: &'a RgbdFrame,
    /// Millimetres per depth unit in the written PNG (0.1 keeps 0.05 mm precision up to 6.5 m).
    pub depth_scale: f64,
    /// World → camera transform, metres, written as `cam_R_w2c` / `cam_t_w2c`; `None` leaves
    /// them out of `scene_camera.json`.
    pub camera_from_world: Option<Isometry3<f64>>,
    /// Each annotated instance's object id and model → camera pose (`scene_gt.json`).
    pub instances: &'a [GtInstance],
    /// Each instance's boxes and pixel counts (`scene_gt_info.json`).
    pub infos: &'a [GtInfo],
    /// Each instance's silhouettes (`mask/`, `mask_visib/`), image-sized.
    pub masks: &'a [InstanceMasks],
}

/// Scenes opened and not yet finished, shared by the dataset writer and its scene writers.
type OpenScenes = Arc<Mutex<BTreeSet<(String, u32)>>>;

/// Writes a BOP dataset into `ROOT.partial`: `camera.json` at creation, then models and
/// scenes; [`DatasetWriter::finish`] renames it to `ROOT`.
pub struct DatasetWriter {
    root: PathBuf,
    partial: PathBuf,
    if_exists: IfExists,
    open: OpenScenes,
    finished: Arc<Mutex<BTreeSet<(String, u32)>>>,
}

impl DatasetWriter {
    /// Starts a dataset at `root` (refusing an existing non-empty `root` unless told to
    /// overwrite) and writes `camera.json`. A `ROOT.partial` left by an interrupted run is
    /// removed.
    pub fn create(
        root: impl AsRef<Path>,
        camera: &CameraInfo,
        if_exists: IfExists,
    ) -> Result<Self> {
        let root = root.as_ref().to_path_buf();
        if if_exists == IfExists::Refuse && !is_absent_or_empty(&root)? {
            return Err(DataError::invalid(
                "dataset root",
                format!(
                    "{} exists and is not empty; choose another folder or allow overwriting",
                    root.display()
                ),
            ));
        }
        let partial = sibling(&root, "partial")?;
        if partial.exists() {
            tracing::warn!(partial = %partial.display(), "removing the leftovers of an interrupted run");
            std::fs::remove_dir_all(&partial).map_err(|e| DataError::io(&partial, e))?;
        }
        create_dir(&partial)?;
        camera.write(&partial.join("camera.json"))?;
        Ok(Self {
            root,
            partial,
            if_exists,
            open: OpenScenes::default(),
            finished: Arc::default(),
        })
    }

    /// Writes `models/` (see [`write_models`]).
    pub fn write_models(&self, models: &[ObjectModel]) -> Result<()> {
        write_models(self.partial.join("models"), models)
    }

    /// Opens scene `scene_id` of `split` (e.g. `"train_pbr"`, `"test"`); each scene once.
    /// BopScene writers may run on other threads.
    pub fn scene(&self, split: &str, scene_id: u32) -> Result<SceneWriter> {
        if split.is_empty()
            || split.contains(['/', '\\'])
            || split.starts_with('.')
            || split == "models"
        {
            return Err(DataError::invalid(
                "split",
                format!("`{split}` is not a split name"),
            ));
        }
        let key = (split.to_string(), scene_id);
        let fresh = !self.finished.lock().map_err(poisoned)?.contains(&key)
            && self.open.lock().map_err(poisoned)?.insert(key.clone());
        if !fresh {
            return Err(DataError::invalid(
                "scene",
                format!(
                    "{split}/{} was already opened",
                    layout::scene_dir_name(scene_id)
                ),
            ));
        }
        let dir = self
            .partial
            .join(split)
            .join(layout::scene_dir_name(scene_id));
        for sub in ["rgb", "depth", "mask", "mask_visib"] {
            create_dir(&dir.join(sub))?;
        }
        Ok(SceneWriter {
            dir,
            key,
            open: Arc::clone(&self.open),
            finished: Arc::clone(&self.finished),
            cameras: BTreeMap::new(),
            gt: BTreeMap::new(),
            info: BTreeMap::new(),
        })
    }

    /// Checks that every opened scene was finished and moves the dataset into place.
    pub fn finish(self) -> Result<PathBuf> {
        let open = self.open.lock().map_err(poisoned)?;
        if let Some((split, id)) = open.iter().next() {
            return Err(DataError::invalid(
                "scene",
                format!(
                    "{split}/{} was opened but not finished; the dataset stays in {}",
                    layout::scene_dir_name(*id),
                    self.partial.display()
                ),
            ));
        }
        let rename =
            |from: &Path, to: &Path| std::fs::rename(from, to).map_err(|e| DataError::io(to, e));
        if !self.root.exists() {
            rename(&self.partial, &self.root)?;
        } else if is_absent_or_empty(&self.root)? || self.if_exists == IfExists::Overwrite {
            // Move the old folder aside first, so the root is never missing a whole dataset.
            let old = sibling(&self.root, "old")?;
            if old.exists() {
                std::fs::remove_dir_all(&old).map_err(|e| DataError::io(&old, e))?;
            }
            rename(&self.root, &old)?;
            rename(&self.partial, &self.root)?;
            std::fs::remove_dir_all(&old).map_err(|e| DataError::io(&old, e))?;
        } else {
            return Err(DataError::invalid(
                "dataset root",
                format!(
                    "{} was filled by someone else meanwhile",
                    self.root.display()
                ),
            ));
        }
        Ok(self.root)
    }
}

/// Collects a scene's images; `finish` writes its three JSON files.
pub struct SceneWriter {
    dir: PathBuf,
    key: (String, u32),
    open: OpenScenes,
    finished: Arc<Mutex<BTreeSet<(String, u32)>>>,
    cameras: BTreeMap<u32, SceneCamera>,
    gt: BTreeMap<u32, Vec<GtInstance>>,
    info: BTreeMap<u32, Vec<GtInfo>>,
}

impl SceneWriter {
    /// Writes the image's PNGs and keeps its annotations for `finish`.
    ///
    /// Depth is stored as `round(depth_m · 1000 / depth_scale)` (round half away from zero),
    /// so a reader gets it back within `depth_scale / 2` mm; 0 stays 0 ("no measurement").
    /// A depth beyond 65535 units is an error, not silently clipped.
    pub fn add_image(&mut self, im_id: u32, image: &ImageRecord) -> Result<()> {
        let frame = image.frame;
        frame.validate()?;
        validate_depth_scale("depth_scale", image.depth_scale)?;
        if self.cameras.contains_key(&im_id) {
            return Err(DataError::invalid(
                "im_id",
                format!("image {im_id} was already added"),
            ));
        }
        let n = image.instances.len();
        if image.infos.len() != n || image.masks.len() != n {
            return Err(DataError::invalid(
                "image",
                format!(
                    "{n} instances but {} infos and {} masks",
                    image.infos.len(),
                    image.masks.len()
                ),
            ));
        }
        let pixels = frame.intrinsics.pixel_count();
        for (k, (m, g)) in image.masks.iter().zip(image.instances).enumerate() {
            if m.full.len() != pixels || m.visible.len() != pixels {
                return Err(DataError::invalid(
                    format!("masks[{k}]"),
                    format!(
                        "{} / {} pixels for a {pixels}-pixel image",
                        m.full.len(),
                        m.visible.len()
                    ),
                ));
            }
            ObjectPose {
                obj_id: g.obj_id,
                pose: g.pose,
                score: 1.0,
            }
            .validate()?;
        }
        let depth = quantise_depth(&frame.depth, image.depth_scale, frame.width())?;

        let (w, h) = (frame.width(), frame.height());
        let image_name = layout::image_file_name(im_id);
        write_rgb(&self.dir.join("rgb").join(&image_name), w, h, &frame.rgb)?;
        write_depth(&self.dir.join("depth").join(&image_name), w, h, &depth)?;
        for (gt_id, m) in image.masks.iter().enumerate() {
            let name = layout::mask_file_name(im_id, gt_id);
            write_mask(&self.dir.join("mask").join(&name), w, h, &m.full)?;
            write_mask(&self.dir.join("mask_visib").join(&name), w, h, &m.visible)?;
        }
        self.cameras.insert(
            im_id,
            SceneCamera {
                camera_from_world: image.camera_from_world,
                ..SceneCamera::new(&frame.intrinsics, image.depth_scale)
            },
        );
        self.gt.insert(im_id, image.instances.to_vec());
        self.info.insert(im_id, image.infos.to_vec());
        Ok(())
    }

    /// Writes `scene_camera.json`, `scene_gt.json` and `scene_gt_info.json`.
    pub fn finish(self) -> Result<()> {
        write_scene_camera(&self.dir.join(layout::SCENE_CAMERA), &self.cameras)?;
        write_scene_gt(&self.dir.join(layout::SCENE_GT), &self.gt)?;
        write_scene_gt_info(&self.dir.join(layout::SCENE_GT_INFO), &self.info)?;
        self.open.lock().map_err(poisoned)?.remove(&self.key);
        self.finished.lock().map_err(poisoned)?.insert(self.key);
        Ok(())
    }
}

fn quantise_depth(depth: &[f32], depth_scale: f64, width: u32) -> Result<Vec<u16>> {
    let units_per_metre = 1000.0 / depth_scale;
    depth
        .iter()
        .enumerate()
        .map(|(i, &d)| {
            let units = (f64::from(d) * units_per_metre).round();
            if units > f64::from(u16::MAX) {
                return Err(DataError::invalid(
                    format!(
                        "frame.depth[{}, {}]",
                        i % width as usize,
                        i / width as usize
                    ),
                    format!("{d} m exceeds the 16-bit range at depth_scale {depth_scale} mm"),
                ));
            }
            Ok(units as u16)
        })
        .collect()
}

fn is_absent_or_empty(dir: &Path) -> Result<bool> {
    match std::fs::read_dir(dir) {
        Ok(mut entries) => Ok(entries.next().is_none()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(true),
        Err(e) => Err(DataError::io(dir, e)),
    }
}

/// `ROOT.SUFFIX` beside `ROOT`.
fn sibling(root: &Path, suffix: &str) -> Result<PathBuf> {
    if root.file_name().is_none() {
        return Err(DataError::invalid(
            "dataset root",
            format!("{} has no folder name", root.display()),
        ));
    }
    Ok(sibling_path(root, suffix))
}

fn create_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| DataError::io(dir, e))
}

fn poisoned<T>(_: std::sync::PoisonError<T>) -> DataError {
    DataError::invalid("dataset writer", "a thread panicked while writing a scene")
}
