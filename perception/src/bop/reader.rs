//! Reading a BOP dataset: splits, scenes, annotations, frames (depth in metres) and models.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use super::camera::{read_scene_camera, CameraInfo, SceneCamera};
use super::gt::{read_scene_gt, read_scene_gt_info, GtInfo, GtInstance};
use super::images::{read_depth, read_mask, read_rgb};
use super::layout;
use super::models::{load_models, ModelLoading, ModelsInfo};
use super::writer::InstanceMasks;
use densegrasp_core::ObjectModel;
use densegrasp_core::RgbdFrame;
use densegrasp_core::{DataError, Result};

/// A dataset folder: `camera.json`, `models/`, and split folders of six-digit scene folders.
#[derive(Clone, Debug)]
pub struct BopDataset {
    root: PathBuf,
    camera: Option<CameraInfo>,
    /// Split name → its scene ids, ascending.
    splits: BTreeMap<String, Vec<u32>>,
}

impl BopDataset {
    /// Lists the dataset: a split is a folder holding scene folders (six digits). `camera.json` is read when present.
    pub fn open(root: impl AsRef<Path>) -> Result<Self> {
        let root = root.as_ref().to_path_buf();
        let camera_path = root.join("camera.json");
        let camera = camera_path
            .exists()
            .then(|| CameraInfo::read(&camera_path))
            .transpose()?;
        let mut splits = BTreeMap::new();
        for dir in subfolders(&root)? {
            // Every six-digit folder is a scene: one without its `scene_camera.json` is then
            // reported by name when read, rather than hiding the split.
            let mut scenes: Vec<u32> = subfolders(&dir)?
                .iter()
                .filter_map(|s| six_digit_id(s))
                .collect();
            if !scenes.is_empty() {
                scenes.sort_unstable();
                let name = dir
                    .file_name()
                    .unwrap_or_default()
                    .to_string_lossy()
                    .into_owned();
                splits.insert(name, scenes);
            }
        }
        Ok(Self {
            root,
            camera,
            splits,
        })
    }

    /// The dataset folder given to [`BopDataset::open`].
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// `camera.json`, if the dataset has one.
    pub fn camera(&self) -> Option<&CameraInfo> {
        self.camera.as_ref()
    }

    /// The split names (folders holding at least one scene), in ascending order.
    pub fn splits(&self) -> impl Iterator<Item = &str> {
        self.splits.keys().map(String::as_str)
    }

    /// The scene ids of `split`, ascending; an error when the dataset has no such split.
    pub fn scene_ids(&self, split: &str) -> Result<&[u32]> {
        self.splits.get(split).map(Vec::as_slice).ok_or_else(|| {
            DataError::invalid(
                "split",
                format!(
                    "{} has no split `{split}` with scenes (six-digit folders); it has: {}",
                    self.root.display(),
                    if self.splits.is_empty() {
                        "none".to_string()
                    } else {
                        self.splits.keys().cloned().collect::<Vec<_>>().join(", ")
                    }
                ),
            )
        })
    }

    /// Reads a scene's JSON files.
    pub fn scene(&self, split: &str, scene_id: u32) -> Result<BopScene> {
        BopScene::open(self.root.join(split).join(layout::scene_dir_name(scene_id)))
    }

    /// `ROOT/models`, where `models_info.json` and the PLY files live.
    pub fn models_dir(&self) -> PathBuf {
        self.root.join("models")
    }

    /// Reads `models/models_info.json` (metres).
    pub fn models_info(&self) -> Result<ModelsInfo> {
        ModelsInfo::read(&self.models_dir().join("models_info.json"))
    }

    /// Loads every model `models/models_info.json` lists (see [`load_models`]).
    pub fn load_models(&self, loading: &ModelLoading) -> Result<Vec<ObjectModel>> {
        load_models(self.models_dir(), loading)
    }
}

/// One scene folder's annotations; images are loaded on demand.
#[derive(Clone, Debug)]
pub struct BopScene {
    dir: PathBuf,
    /// `scene_camera.json`, per image id.
    pub cameras: BTreeMap<u32, SceneCamera>,
    /// `scene_gt.json` (empty when the scene has no ground truth file).
    pub gt: BTreeMap<u32, Vec<GtInstance>>,
    /// `scene_gt_info.json` (empty when absent).
    pub gt_info: BTreeMap<u32, Vec<GtInfo>>,
}

impl BopScene {
    /// Reads `scene_camera.json` (required) and `scene_gt.json` / `scene_gt_info.json` (when
    /// present; test splits without public ground truth lack them).
    pub fn open(dir: impl AsRef<Path>) -> Result<Self> {
        let dir = dir.as_ref().to_path_buf();
        let cameras = read_scene_camera(&dir.join(layout::SCENE_CAMERA))?;
        let optional = |name: &str| {
            let path = dir.join(name);
            Ok::<_, DataError>(path.exists().then_some(path))
        };
        let gt = match optional(layout::SCENE_GT)? {
            Some(p) => read_scene_gt(&p)?,
            None => BTreeMap::new(),
        };
        let gt_info = match optional(layout::SCENE_GT_INFO)? {
            Some(p) => read_scene_gt_info(&p)?,
            None => BTreeMap::new(),
        };
        Ok(Self {
            dir,
            cameras,
            gt,
            gt_info,
        })
    }

    /// The scene folder (`ROOT/SPLIT/SCENEID`).
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The image ids of `scene_camera.json`, ascending.
    pub fn image_ids(&self) -> impl Iterator<Item = u32> + '_ {
        self.cameras.keys().copied()
    }

    fn camera(&self, im_id: u32) -> Result<&SceneCamera> {
        self.cameras.get(&im_id).ok_or_else(|| {
            DataError::format(
                self.dir.join(layout::SCENE_CAMERA),
                im_id.to_string(),
                "no entry for this image",
            )
        })
    }

    /// The image's colour and depth (metres: `value · depth_scale / 1000`, 0 = none), with
    /// intrinsics from `cam_K` and the image size.
    pub fn load_frame(&self, im_id: u32) -> Result<RgbdFrame> {
        let camera = self.camera(im_id)?;
        let name = layout::image_file_name(im_id);
        let rgb_path = self.dir.join("rgb").join(&name);
        let depth_path = self.dir.join("depth").join(&name);
        let rgb = read_rgb(&rgb_path)?;
        let depth = read_depth(&depth_path)?;
        crate::raster::check_size(
            &depth_path,
            (depth.width, depth.height),
            &rgb_path,
            (rgb.width, rgb.height),
        )?;
        let metres_per_unit = camera.depth_scale * 1e-3;
        let depth_m = depth
            .data
            .iter()
            .map(|&d| (f64::from(d) * metres_per_unit) as f32)
            .collect();
        let intrinsics = camera.intrinsics(rgb.width, rgb.height);
        RgbdFrame::new(intrinsics, rgb.data, depth_m)
            .map_err(|e| e.in_file(self.dir.join(layout::SCENE_CAMERA)))
    }

    /// The image's evaluation targets as `(GT index, instance)`, in GT order: the instances
    /// at least `min_visib_fract` visible by `scene_gt_info.json`, every one when it is 0.
    pub fn targets(&self, im_id: u32, min_visib_fract: f64) -> Result<Vec<(usize, &GtInstance)>> {
        let instances = self.gt.get(&im_id).map_or(&[][..], Vec::as_slice);
        if min_visib_fract <= 0.0 {
            return Ok(instances.iter().enumerate().collect());
        }
        let infos = self.gt_info.get(&im_id).map_or(&[][..], Vec::as_slice);
        let mut targets = Vec::new();
        for (k, instance) in instances.iter().enumerate() {
            let info = infos.get(k).ok_or_else(|| {
                DataError::format(
                    self.dir.join(layout::SCENE_GT_INFO),
                    format!("{im_id}[{k}].visib_fract"),
                    "missing: it selects the evaluation targets (0 scores every instance)",
                )
            })?;
            if info.visib_fract >= min_visib_fract {
                targets.push((k, instance));
            }
        }
        Ok(targets)
    }

    /// The full and visible masks of each GT instance of the image, in GT order.
    pub fn load_masks(&self, im_id: u32) -> Result<Vec<InstanceMasks>> {
        let count = self.gt.get(&im_id).map_or(0, Vec::len);
        (0..count)
            .map(|gt_id| {
                let name = layout::mask_file_name(im_id, gt_id);
                let full = read_mask(&self.dir.join("mask").join(&name))?;
                let visible_path = self.dir.join("mask_visib").join(&name);
                let visible = read_mask(&visible_path)?;
                if (full.width, full.height) != (visible.width, visible.height) {
                    return Err(DataError::format(
                        visible_path,
                        "image",
                        "size differs from mask/",
                    ));
                }
                Ok(InstanceMasks {
                    full: full.data,
                    visible: visible.data,
                })
            })
            .collect()
    }
}

fn subfolders(dir: &Path) -> Result<Vec<PathBuf>> {
    let entries = std::fs::read_dir(dir).map_err(|e| DataError::io(dir, e))?;
    let mut out = Vec::new();
    for entry in entries {
        let path = entry.map_err(|e| DataError::io(dir, e))?.path();
        if path.is_dir() {
            out.push(path);
        }
    }
    Ok(out)
}

fn six_digit_id(dir: &Path) -> Option<u32> {
    let name = dir.file_name()?.to_str()?;
    (name.len() == 6 && name.bytes().all(|b| b.is_ascii_digit()))
        .then(|| name.parse().ok())
        .flatten()
}
